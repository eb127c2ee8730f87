/*
 * The lumped string through the config, against independent references:
 *  - Navarro-Lopez & Cortes, J. Sound Vib. 307 (2007) 152-171, Sect. 2 and
 *    their stick-slip operating point (W_ob = 97,347 N, T_m = 10 kN m): the
 *    source reports stick-slip; the run must show it, and its periodic state
 *    must turn the bit at the drive's mean speed;
 *  - [lumped] J, K as a one-element string at constant speed reproduces the
 *    exact pendulum (ss_trajectory_run, rest start) to 1e-9;
 *  - the exact and CVODE paths agree on Coulomb cases of the paper's string;
 *  - the lumping of sections keeps Eq. 4's series stiffness and the total
 *    polar inertia, and the soft PI gain is Z = J_p sqrt(G rho);
 *  - the choice of path: auto takes the exact path for Coulomb chains up to
 *    SS_CHAIN_EXACT_AUTO_NODES nodes and CVODE beyond; exact refuses more
 *    than SS_CHAIN_EXACT_MAX_NODES (chain.h);
 *  - a state far above the friction's scale: exact fails naming
 *    solver.method, auto hands over to CVODE and ends where CVODE from rest
 *    ends, with the same switches.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "stickslip.h"

static const double pi = 3.14159265358979323846;

static ss_config *config_from(const char *const (*kv)[2], size_t n)
{
    ss_config *cfg = ss_config_create();
    ss_error err;
    for (size_t i = 0; i < n; i++)
        if (ss_config_set(cfg, kv[i][0], kv[i][1], &err)) {
            fprintf(stderr, "config %s = %s: %s\n", kv[i][0], kv[i][1], err.message);
            exit(1);
        }
    return cfg;
}

/* Navarro-Lopez & Cortes (2007): J_r, J_p1, J_p2, J_b; k; d between
 * inertias; c_r, c_b to the ground; T = W_ob R_b mu(w). */
static void test_navarro_lopez_cortes(void)
{
    const double wob = 97347.0, rb = 0.155575, mu_s = 0.8, mu_c = 0.5, gamma_b = 0.9;
    char ts[40], tk[40], ws[40];
    snprintf(ts, sizeof ts, "%.17g", wob * rb * mu_s);
    snprintf(tk, sizeof tk, "%.17g", wob * rb * mu_c);
    snprintf(ws, sizeof ws, "%.17g", 1.0 / gamma_b);
    const char *const kv[][2] = {
        {"string.model", "lumped"},
        {"chain.inertia", "930 2782.25 750 471.9698"},
        {"chain.stiffness", "698.063 1080 907.48"},
        {"chain.damping", "139.6126 190 181.49"},
        {"chain.ground_damping", "425 0 0 50"},
        {"drive.mode", "torque"},
        {"drive.torque", "10000"},
        {"friction.law", "exponential"},
        {"friction.static_torque", ts},
        {"friction.kinetic_torque", tk},
        {"friction.stribeck_speed", ws},
        {"run.duration", UNDER_VALGRIND() ? "600" : "1000"},
        {"run.settle", "500"}, /* the transient lasts about 400 s */
    };
    ss_config *cfg = config_from(kv, sizeof kv / sizeof kv[0]);
    ss_chain_cycle cy;
    ss_error err;
    int st = ss_config_chain_cycle(cfg, 0, &cy, &err);
    CHECK(st == SS_OK, "NL&C run: %s", err.message);
    CHECK(cy.method == SS_METHOD_CVODE, "the exponential law goes by CVODE (method %d)", cy.method);
    CHECK(cy.stick_slip, "Navarro-Lopez & Cortes report stick-slip at W_ob = 97347 N, T_m = 10 kN m");
    CHECK(cy.breakaways >= 2, "several cycles measured (%ld breakaways)", cy.breakaways);
    CHECK(cy.bit_speed_min == 0.0, "the bit stops in every cycle (min %g)", cy.bit_speed_min);
    /* Steady rotation would need T_m = (c_r + c_b) w + T(w): w = 5.1 rad/s;
     * the limit cycle's mean speed is below the friction-free bound
     * T_m/(c_r + c_b) = 21 rad/s and above 0. */
    CHECK(cy.bit_speed_mean > 0.0 && cy.bit_speed_mean < 10000.0 / 475.0, "mean bit speed %g", cy.bit_speed_mean);
    CHECK(cy.period_spread < 1e-3 * cy.period, "one settled limit cycle: period %g s, spread %g s", cy.period,
          cy.period_spread);
    printf("Navarro-Lopez & Cortes 4-DOF: stick-slip %s, period %.6g s (spread %.2g), bit speed %.6g .. %.6g "
           "rad/s (mean %.6g), stick fraction %.4g, SSI speed %.4g, SSI torque %.4g\n",
           cy.stick_slip ? "yes" : "no", cy.period, cy.period_spread, cy.bit_speed_min, cy.bit_speed_max,
           cy.bit_speed_mean, cy.stick_fraction, cy.ssi_speed, cy.ssi_torque);
    ss_config_free(&cfg);
}

/* ---- N = 1 against the exact pendulum ---- */

typedef struct recorder {
    size_t n, cap;
    double *t, *speed, *torque;
    int *event;
} recorder;

static void record(recorder *r, double t, double speed, double torque, int event)
{
    if (r->n == r->cap) {
        r->cap = r->cap ? 2 * r->cap : 4096;
        r->t = realloc(r->t, r->cap * sizeof *r->t);
        r->speed = realloc(r->speed, r->cap * sizeof *r->speed);
        r->torque = realloc(r->torque, r->cap * sizeof *r->torque);
        r->event = realloc(r->event, r->cap * sizeof *r->event);
    }
    r->t[r->n] = t;
    r->speed[r->n] = speed;
    r->torque[r->n] = torque;
    r->event[r->n] = event;
    r->n++;
}

static int record_chain(void *user, const ss_chain_sample *s)
{
    record(user, s->t, s->bit_speed, s->friction_torque, s->event);
    return 0;
}

static int record_pendulum(void *user, const ss_sample *s)
{
    recorder *r = user;
    /* Events come twice at one instant; grid samples once. */
    int event = r->n && r->t[r->n - 1] == s->t;
    if (event)
        r->event[r->n - 1] = 1;
    record(r, s->t, s->bit_speed, s->friction_torque, event);
    return 0;
}

static void recorder_free(recorder *r)
{
    free(r->t);
    free(r->speed);
    free(r->torque);
    free(r->event);
}

static void test_one_element_is_the_pendulum(const char *model, const char *mu_s)
{
    const char *const kv[][2] = {
        {"lumped.inertia", "124.69"}, {"lumped.stiffness", "335.57"}, {"damping.ratio", "0.1"},
        {"damping.model", model},     {"drive.rpm", "100"},          {"friction.mu_s", mu_s},
        {"friction.mu_k", "0.5"},     {"bit.radius", "0.108"},       {"bit.wob", "160e3"},
    };
    ss_config *cfg = config_from(kv, sizeof kv / sizeof kv[0]);
    ss_params p;
    ss_error err;
    CHECK(ss_config_resolve(cfg, &p, &err) == SS_OK, "%s", err.message);
    ss_system sys = ss_params_system(&p, 0);
    ss_run_options ro;
    memset(&ro, 0, sizeof ro);
    ro.start.kind = SS_START_REST;
    ro.duration = 30.0;
    ro.dt = 0.01;
    recorder want = {0}, got = {0};
    CHECK(ss_trajectory_run(&sys, &ro, record_pendulum, &want, NULL, &err) >= 0, "%s", err.message);
    CHECK(ss_config_set(cfg, "string.model", "lumped", &err) == SS_OK, "%s", err.message);
    ss_chain *ch = NULL;
    CHECK(ss_config_chain(cfg, 0, &ch, &err) == SS_OK, "%s", err.message);
    if (!ch)
        return;
    ss_chain_options co = {SS_METHOD_EXACT, ro.duration, ro.dt, 0.0, 0.0, 0};
    ss_chain_summary sum;
    CHECK(ss_chain_run(ch, &co, record_chain, &got, &sum, &err) == SS_OK, "%s", err.message);
    CHECK(got.n == want.n, "%s: %zu samples, pendulum %zu", model, got.n, want.n);
    double scale_t = 1.0 / p.natural_frequency, worst = 0.0;
    for (size_t i = 0; i < got.n && i < want.n; i++) {
        CHECK(got.event[i] == want.event[i], "%s sample %zu: event %d, pendulum %d", model, i, got.event[i],
              want.event[i]);
        double dt = fabs(got.t[i] - want.t[i]) / scale_t;
        double dv = fabs(got.speed[i] - want.speed[i]) / sys.table_speed;
        double dq = fabs(got.torque[i] - want.torque[i]) / sys.static_torque;
        if (fmax(dt, fmax(dv, dq)) > 1e-9 && worst <= 1e-9)
            fprintf(stderr, "first difference at sample %zu: t %.17g / %.17g, speed %.17g / %.17g, friction %.17g / %.17g\n",
                    i, got.t[i], want.t[i], got.speed[i], want.speed[i], got.torque[i], want.torque[i]);
        worst = fmax(worst, fmax(dt, fmax(dv, dq)));
    }
    CHECK(worst <= 1e-9, "%s, mu_s %s: one element vs pendulum, worst relative difference %.3g", model, mu_s, worst);
    printf("[lumped] as one element, %s, mu_s %s: %zu samples, worst relative difference %.2g\n", model, mu_s, got.n,
           worst);
    ss_chain_free(&ch);
    recorder_free(&want);
    recorder_free(&got);
    ss_config_free(&cfg);
}

/* ---- exact against CVODE on the paper's string ---- */

static void test_exact_and_cvode_agree(const char *drive, const char *tuning, const char *elements)
{
    ss_config *cfg = ss_config_create();
    ss_error err;
    ss_config_load_paper(cfg, &err);
    const char *const kv[][2] = {{"string.model", "lumped"}, {"string.elements", elements}, {"drive.mode", drive},
                                 {"drive.inertia", "500"},   {"drive.tuning", tuning},     {"friction.mu_s", "0.9"},
                                 {"run.duration", "40"},     {"run.settle", "20"}};
    for (size_t i = 0; i < sizeof kv / sizeof kv[0]; i++)
        CHECK(ss_config_set(cfg, kv[i][0], kv[i][1], &err) == SS_OK, "%s", err.message);
    ss_chain_cycle exact, cvode;
    CHECK(ss_config_set(cfg, "solver.method", "exact", &err) == SS_OK, "%s", err.message);
    CHECK(ss_config_chain_cycle(cfg, 0, &exact, &err) == SS_OK, "exact: %s", err.message);
    CHECK(ss_config_set(cfg, "solver.method", "cvode", &err) == SS_OK, "%s", err.message);
    CHECK(ss_config_chain_cycle(cfg, 0, &cvode, &err) == SS_OK, "cvode: %s", err.message);
    CHECK(exact.method == SS_METHOD_EXACT && cvode.method == SS_METHOD_CVODE, "paths %d, %d", exact.method,
          cvode.method);
    CHECK(exact.stick_slip && exact.stick_slip == cvode.stick_slip && exact.breakaways == cvode.breakaways,
          "%s drive, %s elements: exact %d/%ld, cvode %d/%ld breakaways", drive, elements, exact.stick_slip,
          exact.breakaways, cvode.stick_slip, cvode.breakaways);
    /* rtol = atol = 1e-10: event times to ~1e-7 s, so statistics to 1e-6. */
    if (exact.stick_slip && cvode.stick_slip && isfinite(exact.period))
        CHECK_REL(cvode.period, exact.period, 1e-6, "period");
    CHECK_REL(cvode.stick_fraction, exact.stick_fraction, 1e-5, "stick fraction");
    CHECK_REL(cvode.bit_speed_max, exact.bit_speed_max, 1e-6, "peak bit speed");
    CHECK_REL(cvode.surface_torque_max, exact.surface_torque_max, 1e-6, "peak surface torque");
    printf("paper string, %s elements, %s drive: period exact %.10g s, cvode %.10g s; stick fraction %.6g / %.6g\n",
           elements, drive, exact.period, cvode.period, exact.stick_fraction, cvode.stick_fraction);
    ss_config_free(&cfg);
}

/* ---- lumping and tuning against closed forms ---- */

/* The paper's case as a lumped string of 37 elements under a PI drive of
 * 500 kg m^2, a 25 kg m^2 bit. */
static ss_config *pi_config(void)
{
    ss_config *cfg = ss_config_create();
    ss_error err;
    ss_config_load_paper(cfg, &err);
    const char *const kv[][2] = {{"string.model", "lumped"}, {"string.elements", "37"}, {"drive.mode", "pi"},
                                 {"drive.inertia", "500"},   {"bit.inertia", "25"}};
    for (size_t i = 0; i < sizeof kv / sizeof kv[0]; i++)
        CHECK(ss_config_set(cfg, kv[i][0], kv[i][1], &err) == SS_OK, "%s", err.message);
    return cfg;
}

static void test_lumping_and_tuning(void)
{
    ss_config *cfg = pi_config();
    ss_error err;
    ss_params p;
    CHECK(ss_config_resolve(cfg, &p, &err) == SS_OK, "%s", err.message);
    ss_chain *ch = NULL;
    CHECK(ss_config_chain(cfg, 0, &ch, &err) == SS_OK, "%s", err.message);
    if (!ch)
        return;
    CHECK(ch->nodes == 38, "nodes %zu", ch->nodes);
    double compliance = 0.0, inertia = 0.0;
    for (size_t i = 0; i + 1 < ch->nodes; i++)
        compliance += 1.0 / ch->stiffness[i];
    for (size_t i = 0; i < ch->nodes; i++)
        inertia += ch->inertia[i];
    CHECK_REL(1.0 / compliance, p.stiffness, 1e-13, "series stiffness = K_D (Eq. 4)");
    /* Polar inertia rho pi (D^4 - d^4)/32 L of both sections (Eqs. 2-3 times 3). */
    double pipe = 7850.0 * pi * (pow(0.127, 4) - pow(0.1086, 4)) / 32.0 * 2800.0;
    double collar = 7850.0 * pi * (pow(0.1651, 4) - pow(0.0572, 4)) / 32.0 * 200.0;
    CHECK_REL(inertia, pipe + collar + 500.0 + 25.0, 1e-13, "total inertia");
    double z = pi * (pow(0.127, 4) - pow(0.1086, 4)) / 32.0 * sqrt(80e9 * 7850.0);
    CHECK_REL(ch->drive.kp, z, 1e-13, "soft kp = Z = J_p sqrt(G rho) of the drill pipe");
    double w1;
    size_t found;
    CHECK(ss_chain_natural_frequencies(ch, SS_END_FIXED, SS_END_FREE, &w1, 1, &found, &err) == SS_OK, "%s",
          err.message);
    CHECK_REL(ch->drive.ki, ch->inertia[0] * w1 * w1, 1e-13, "soft ki = J_td w1^2");
    /* Kelvin-Voigt placement: c_e / k_e = c / K in every element. */
    for (size_t i = 0; i + 1 < ch->nodes; i++)
        CHECK_REL(ch->damping[i] / ch->stiffness[i], p.damping / p.stiffness, 1e-13, "c_e / k_e");
    for (size_t i = 0; i < ch->nodes; i++)
        CHECK(ch->ground_damping[i] == 0.0, "no ground damper at node %zu without mass damping", i);
    ss_chain_free(&ch);
    /* Rayleigh's mass-proportional part: alpha J_i below the drive. */
    CHECK(ss_config_set(cfg, "string.mass_damping", "0.25", &err) == SS_OK, "%s", err.message);
    CHECK(ss_config_chain(cfg, 0, &ch, &err) == SS_OK, "%s", err.message);
    if (ch) {
        CHECK(ch->ground_damping[0] == 0.0, "no mass damping on the drive");
        for (size_t i = 1; i < ch->nodes; i++)
            CHECK_REL(ch->ground_damping[i], 0.25 * ch->inertia[i], 1e-15, "alpha J_i");
        ss_chain_free(&ch);
    }
    CHECK(ss_config_set(cfg, "string.mass_damping", "0", &err) == SS_OK, "%s", err.message);
    CHECK(ss_config_set(cfg, "drive.tuning", "stiff", &err) == SS_OK, "%s", err.message);
    CHECK(ss_config_chain(cfg, 0, &ch, &err) == SS_OK, "%s", err.message);
    if (ch) {
        CHECK_REL(ch->drive.kp, 100.0 * z, 1e-13, "stiff kp = 100 Z");
        CHECK_REL(ch->drive.ki, 100.0 * z * w1, 1e-13, "stiff ki = kp w1");
    }
    ss_chain_free(&ch);
    CHECK(ss_config_set(cfg, "damping.model", "paper", &err) == SS_OK, "%s", err.message);
    CHECK(ss_config_chain(cfg, 0, &ch, &err) == SS_ERR_INPUT && strcmp(err.key, "damping.model") == 0,
          "the paper's reading has no chain form (key %s)", err.key);
    ss_config_free(&cfg);
}

/* pi_config's chain with the pairs given on top: ss_config_chain's status,
 * the chain in *out (or NULL), the error's key in key. */
static int pi_chain(const char *const (*pairs)[2], size_t n, ss_chain **out, char *key, size_t key_size)
{
    ss_config *cfg = pi_config();
    ss_error err;
    for (size_t i = 0; i < n; i++)
        CHECK(ss_config_set(cfg, pairs[i][0], pairs[i][1], &err) == SS_OK, "%s", err.message);
    *out = NULL;
    int st = ss_config_chain(cfg, 0, out, &err);
    snprintf(key, key_size, "%s", st ? err.key : "");
    ss_config_free(&cfg);
    return st;
}

/* SoftSpeed with its target explicit (docs/control.md): kp = a Z, ki =
 * J_td w_t^2 with w_t = 2 pi f, so that the drive's impedance kp + i (w J -
 * ki / w) is the real a Z at w_t; and the soft keys refused where nothing
 * soft is tuned. */
static void test_softspeed_tuning(void)
{
    const double z = pi * (pow(0.127, 4) - pow(0.1086, 4)) / 32.0 * sqrt(80e9 * 7850.0), wt = 2.0 * pi * 0.2;
    char key[64];
    ss_chain *ch;
    const char *const soft[][2] = {{"drive.tuning", "softspeed"}, {"drive.tune_frequency", "0.2 Hz"},
                                   {"drive.impedance_fraction", "0.5"}};
    CHECK(pi_chain(soft, 3, &ch, key, sizeof key) == SS_OK, "softspeed: %s", key);
    if (ch) {
        CHECK_REL(ch->drive.kp, 0.5 * z, 1e-13, "softspeed kp = a Z");
        CHECK_REL(ch->drive.ki, ch->inertia[0] * wt * wt, 1e-13, "softspeed ki = J_td w_t^2 (the drive node's inertia)");
        CHECK(fabs(wt * ch->inertia[0] - ch->drive.ki / wt) <= 1e-12 * ch->drive.ki / wt,
              "the drive's reactance vanishes at w_t");
    }
    ss_chain_free(&ch);
    const char *const mhz[][2] = {{"drive.tune_frequency", "200 mHz"}};
    CHECK(pi_chain(mhz, 1, &ch, key, sizeof key) == SS_OK, "soft, 200 mHz: %s", key);
    if (ch) {
        CHECK_REL(ch->drive.kp, z, 1e-13, "soft kp = Z (a = 1)");
        CHECK_REL(ch->drive.ki, ch->inertia[0] * wt * wt, 1e-13, "soft ki at 200 mHz = 0.2 Hz");
    }
    ss_chain_free(&ch);
    const char *const kp_given[][2] = {{"drive.kp", "1000"}, {"drive.tune_frequency", "0.2"}};
    CHECK(pi_chain(kp_given, 2, &ch, key, sizeof key) == SS_OK, "kp given, ki tuned: %s", key);
    if (ch) {
        CHECK(ch->drive.kp == 1000.0, "kp as given");
        CHECK_REL(ch->drive.ki, ch->inertia[0] * wt * wt, 1e-13, "ki = J_td w_t^2 beside a given kp");
    }
    ss_chain_free(&ch);
    const struct {
        const char *const pairs[2][2];
        size_t n;
        const char *key;
    } refused[] = {
        {{{"drive.tuning", "stiff"}, {"drive.tune_frequency", "0.2"}}, 2, "drive.tune_frequency"},
        {{{"drive.kp", "1000"}, {"drive.impedance_fraction", "0.5"}}, 2, "drive.impedance_fraction"},
        {{{"drive.ki", "1000"}, {"drive.tune_frequency", "0.2"}}, 2, "drive.tune_frequency"},
    };
    for (size_t i = 0; i < sizeof refused / sizeof refused[0]; i++) {
        int st = pi_chain(refused[i].pairs, refused[i].n, &ch, key, sizeof key);
        CHECK(st == SS_ERR_INPUT && strcmp(key, refused[i].key) == 0, "refused case %zu: status %d key %s", i, st,
              key);
        ss_chain_free(&ch);
    }
}

/* A uniform chain of n nodes turned at 1 rad/s against a Coulomb bit. */
static ss_chain *uniform_chain(size_t n)
{
    ss_chain *ch = ss_chain_create(n);
    CHECK(ch != NULL, "chain of %zu nodes", n);
    if (!ch)
        return NULL;
    for (size_t i = 0; i < n; i++)
        ch->inertia[i] = 1.0;
    for (size_t i = 0; i + 1 < n; i++) {
        ch->stiffness[i] = 1e4;
        ch->damping[i] = 1.0;
    }
    ch->drive.mode = SS_DRIVE_SPEED;
    ch->drive.speed = 1.0;
    ch->friction.static_torque = 10.0;
    ch->friction.kinetic_torque = 8.0;
    return ch;
}

static void test_path_choice(void)
{
    ss_chain_options o = {SS_METHOD_AUTO, 0.05, 0.05, 0.0, 0.0, 0};
    ss_chain_summary sum;
    ss_error err;
    ss_chain *small = uniform_chain(20), *large = uniform_chain(SS_CHAIN_EXACT_AUTO_NODES + 1),
             *huge = uniform_chain(SS_CHAIN_EXACT_MAX_NODES + 1);
    if (small && large && huge) {
        CHECK(ss_chain_run(small, &o, NULL, NULL, &sum, &err) >= 0 && sum.method == SS_METHOD_EXACT,
              "auto, 20 nodes: the exact path (method %d)", sum.method);
        CHECK(ss_chain_run(large, &o, NULL, NULL, &sum, &err) >= 0 && sum.method == SS_METHOD_CVODE,
              "auto, %d nodes: CVODE (method %d)", SS_CHAIN_EXACT_AUTO_NODES + 1, sum.method);
        o.method = SS_METHOD_EXACT;
        CHECK(ss_chain_run(huge, &o, NULL, NULL, &sum, &err) == SS_ERR_INPUT && strcmp(err.key, "solver.method") == 0,
              "exact refuses %d nodes (key %s)", SS_CHAIN_EXACT_MAX_NODES + 1, err.key);
        o.method = SS_METHOD_CVODE;
        CHECK(ss_chain_run(huge, &o, NULL, NULL, &sum, &err) >= 0 && sum.method == SS_METHOD_CVODE,
              "CVODE takes %d nodes: %s", SS_CHAIN_EXACT_MAX_NODES + 1, err.message);
    }
    ss_chain_free(&small);
    ss_chain_free(&large);
    ss_chain_free(&huge);
}

typedef struct last_sample {
    ss_chain_sample s;
    long rows;
    int ordered; /* sample times never decrease, and only switches repeat a time */
} last_sample;

static int keep_last(void *user, const ss_chain_sample *s)
{
    last_sample *l = user;
    if (l->rows > 0 && (s->t < l->s.t || (s->t == l->s.t && !(s->event && l->s.event))))
        l->ordered = 0;
    l->s = *s;
    l->rows++;
    return 0;
}

/* A torque drive 1e10 times the bit's static limit: the string's speeds
 * dwarf the bit's, whose slip speed is then below the rounding of the exact
 * path's modal sums. exact must say so; auto must hand over to CVODE and
 * end where a CVODE run from rest ends. */
static void test_handover(void)
{
    ss_chain *ch = uniform_chain(5);
    if (!ch)
        return;
    ch->drive.mode = SS_DRIVE_TORQUE;
    ch->drive.torque = 1e11;
    ss_chain_options o = {SS_METHOD_EXACT, 0.5, 0.01, 0.0, 0.0, 0};
    ss_chain_summary sum;
    ss_error err;
    int st = ss_chain_run(ch, &o, NULL, NULL, &sum, &err);
    CHECK(st == SS_ERR_NUMERIC && strcmp(err.key, "solver.method") == 0 && strstr(err.message, "use cvode"),
          "exact says its rounding cannot follow the bit (status %d: %s)", st, err.message);
    last_sample a = {.ordered = 1}, b = {.ordered = 1};
    o.method = SS_METHOD_AUTO;
    st = ss_chain_run(ch, &o, keep_last, &a, &sum, &err);
    CHECK(st == SS_OK && sum.method == SS_METHOD_CVODE && sum.exact_until > 0.0 && sum.exact_until < o.duration,
          "auto hands over to CVODE (status %d, method %d, at t = %g s)", st, sum.method, sum.exact_until);
    CHECK(a.ordered && a.rows == 51 + 2 * sum.events, "auto: %ld rows in order (%ld switches)", a.rows, sum.events);
    o.method = SS_METHOD_CVODE;
    ss_chain_summary sc;
    CHECK(ss_chain_run(ch, &o, keep_last, &b, &sc, &err) == SS_OK && sc.exact_until == 0.0, "cvode: %s",
          err.message);
    CHECK(sc.events == sum.events && sc.breakaways == sum.breakaways, "switches: auto %ld, cvode %ld", sum.events,
          sc.events);
    CHECK(a.s.t == b.s.t && a.s.phase == b.s.phase, "both end at t = %g s", b.s.t);
    CHECK_REL(a.s.bit_speed, b.s.bit_speed, 1e-6, "bit speed at the end, auto against cvode");
    CHECK_REL(a.s.drive_speed, b.s.drive_speed, 1e-6, "drive speed at the end, auto against cvode");
    ss_chain_free(&ch);
}

int main(void)
{
    test_path_choice();
    test_handover();
    test_lumping_and_tuning();
    test_softspeed_tuning();
    test_one_element_is_the_pendulum("kelvin-voigt", "0.85");
    test_one_element_is_the_pendulum("kelvin-voigt", "0.65");
    test_one_element_is_the_pendulum("viscous-bit", "0.8");
    test_exact_and_cvode_agree("speed", "soft", "20");
    test_exact_and_cvode_agree("pi", "stiff", "20");
    test_navarro_lopez_cortes();
    return check_report("test_chain_validation");
}
