/*
 * The LuGre law at the bit of the distributed string (dstring_ends.c's
 * implicit-midpoint step of the bit and its bristle state z; docs/
 * distributed.md, section 3): (0) the bit's step alone against RK4 on the
 * same 2-state ODE written here; (1) it converges to the lumped string under
 * LuGre (CVODE) as the lumped string's elements grow (25, 50, 100), on the
 * vertical 1000 m string of dstring_cases.h (bit speed series; the lumped
 * runs skipped under STICKSLIP_MEMCHECK, as in test_dstring_drive.c), over the
 * first 2 s and as closely as the exponential law's lumped and distributed
 * strings agree; (2, skipped under STICKSLIP_MEMCHECK too) as
 * sigma_0 grows (sigma_1 critical with the bit, sigma_2 = 0, delta = 1) it
 * tends to the distributed string under the exponential law with the same
 * Stribeck curve and exact stick; (3) the energy account closes with the
 * bristle's energy sigma_0 z^2 / 2 among the stored; (4) the carried state
 * holds z: a run resumed from its carry at mid-run equals the whole run bit
 * for bit; (5) the step API refuses lugre on the distributed string, naming
 * friction.law.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "distributed/dstring_impl.h"
#include "stickslip.h"
#include "dstring_cases.h"

enum { ROWS = 4096 };

typedef struct speeds {
    double *w;
    size_t n, cap;
} speeds;

static int on_row(void *user, const ss_chain_sample *s)
{
    speeds *r = user;
    if (r->n < r->cap)
        r->w[r->n++] = s->bit_speed;
    return 0;
}

/* sigma_0 and sigma_1 given (the lumped bit node carries half an element
 * more inertia than bit.inertia: the default sigma_1 would differ) */
static void lugre_keys(const char **kv, double sigma0, char *s0, char *s1)
{
    snprintf(s0, 32, "%.17g", sigma0);
    snprintf(s1, 32, "%.17g", 2.0 * sqrt(sigma0 * 50.0));
    const char *const keys[] = {"friction.law", "lugre", "friction.stribeck_speed", "1", "friction.stribeck_exponent",
                                "1", "friction.lugre_stiffness", s0, "friction.lugre_damping", s1, NULL};
    for (int i = 0; i < 11; i++)
        kv[i] = keys[i];
}

/* The first 2 s (the first slip starts near 0.96 s): over longer windows
 * the stick-slip's phase drifts, and the lumped string's offset from the
 * distributed levels off at about 0.45 of the largest speed over 12 s for
 * the memoryless exponential law as well (measured: 0.52, 0.46, 0.45,
 * 0.45 at 25 .. 200 elements), a difference of the two discretisations'
 * stick-slip, not of the law. Over 2 s both laws converge; LuGre's offsets
 * are held to the exponential law's (the same discretisations) within 25 %. */
static void offsets(const char *const *kv, double out[3])
{
    static double dw[ROWS], lw[ROWS];
    ss_error err;
    const double duration = 2.0, dt = 0.01;
    speeds d = {dw, 0, ROWS};
    ss_config *cfg = model_config(kv, NULL);
    CHECK(run_model(cfg, 0, duration, dt, on_row, &d, &err) == SS_OK, "distributed: %s", err.message);
    ss_config_free(&cfg);
    static const char *const elements[3] = {"25", "50", "100"};
    for (int i = 0; i < 3; i++) {
        speeds l = {lw, 0, ROWS};
        cfg = model_config(kv, elements[i]);
        CHECK(run_model(cfg, 1, duration, dt, on_row, &l, &err) == SS_OK, "lumped: %s", err.message);
        ss_config_free(&cfg);
        size_t n = l.n < d.n ? l.n : d.n;
        CHECK(n + 1 >= (size_t)(duration / dt), "rows %zu, %zu", l.n, d.n);
        out[i] = series_off(lw, dw, n);
    }
}

static void lumped_limit(void)
{
    const char *kv[11];
    char s0[32], s1[32];
    lugre_keys(kv, 5e6, s0, s1);
    static const char *const ex[] = {"friction.law", "exponential", "friction.stribeck_speed", "1", NULL};
    double off[3], off_e[3];
    offsets(kv, off);
    offsets(ex, off_e);
    printf("lumped (25/50/100 elements) vs distributed, bit speed over 2 s: lugre %.3g %.3g %.3g, exponential %.3g %.3g "
           "%.3g\n",
           off[0], off[1], off[2], off_e[0], off_e[1], off_e[2]);
    CHECK(off[2] < off[1] && off[1] < off[0], "lugre: the lumped string converges to the distributed (%.3g %.3g %.3g)",
          off[0], off[1], off[2]);
    for (int i = 0; i < 3; i++)
        CHECK(off[i] < 1.25 * off_e[i], "lugre's offset %.3g within 25 %% of the exponential law's %.3g", off[i],
              off_e[i]);
}

static void coulomb_limit(void)
{
    static double ew[ROWS], lw[ROWS];
    const double duration = 12.0, dt = 0.01;
    ss_error err;
    /* the exponential law: T_K + (T_S - T_K) e^{-|w|/omega_s}, LuGre's g at delta = 1 */
    static const char *const ex[] = {"friction.law", "exponential", "friction.stribeck_speed", "1", NULL};
    speeds e = {ew, 0, ROWS};
    ss_config *cfg = model_config(ex, NULL);
    CHECK(run_model(cfg, 0, duration, dt, on_row, &e, &err) == SS_OK, "distributed exponential: %s", err.message);
    ss_config_free(&cfg);
    double err_short[3], err_long[3];
    for (int dcd = 0; dcd < 3; dcd++) {
        const char *kv[11];
        char s0[32], s1[32];
        lugre_keys(kv, 5e5 * pow(10.0, dcd), s0, s1);
        speeds l = {lw, 0, ROWS};
        cfg = model_config(kv, NULL);
        CHECK(run_model(cfg, 0, duration, dt, on_row, &l, &err) == SS_OK, "distributed lugre: %s", err.message);
        ss_config_free(&cfg);
        size_t n = l.n < e.n ? l.n : e.n;
        err_short[dcd] = series_off(lw, ew, n < 200 ? n : 200);
        err_long[dcd] = series_off(lw, ew, n);
        printf("distributed, sigma_0 = %s: bit speed off the exponential law's by %.3g (first 2 s), %.3g (12 s)\n", s0,
               err_short[dcd], err_long[dcd]);
    }
    for (int dcd = 1; dcd < 3; dcd++) {
        /* measured: 1.7 and 2.3 a decade (the same at a fifth of the bit's
         * substep, MEMORY_THETA 0.02: not the integrator's error) */
        CHECK(err_short[dcd] < err_short[dcd - 1] / 1.5, "2 s error not shrinking by 1.5 a decade: %g then %g",
              err_short[dcd - 1], err_short[dcd]);
        CHECK(err_long[dcd] < err_long[dcd - 1], "12 s error not shrinking: %g then %g", err_long[dcd - 1],
              err_long[dcd]);
    }
}

/* (0) The bit's step alone (ss_dstring_bit_memory) against a classical RK4
 * on the same 2-state ODE written out here from the paper (J w' = a - R w -
 * T, z' = w - sigma_0 |w| z / g(w), T = sigma_0 z + sigma_1 z' + sigma_2 w),
 * at steps far finer than the bristle's time scales: from rest under a
 * constant arriving wave a above T_S, the breakaway, the creep before it and
 * the slide after. */
typedef struct bit_case {
    double J, R, a, ts, tk, vs, delta, s0, s1, s2;
} bit_case;

static void bit_ode(const bit_case *c, const double y[2], double dy[2])
{
    double w = y[0], z = y[1];
    double g = c->tk + (c->ts - c->tk) * exp(-pow(fabs(w) / c->vs, c->delta));
    double zd = w - c->s0 * fabs(w) * z / g;
    dy[0] = (c->a - c->R * w - (c->s0 * z + c->s1 * zd + c->s2 * w)) / c->J;
    dy[1] = zd;
}

static void bit_rk4(const bit_case *c, double h, long steps, double y[2])
{
    double k1[2], k2[2], k3[2], k4[2], t[2];
    for (long i = 0; i < steps; i++) {
        bit_ode(c, y, k1);
        for (int j = 0; j < 2; j++)
            t[j] = y[j] + 0.5 * h * k1[j];
        bit_ode(c, t, k2);
        for (int j = 0; j < 2; j++)
            t[j] = y[j] + 0.5 * h * k2[j];
        bit_ode(c, t, k3);
        for (int j = 0; j < 2; j++)
            t[j] = y[j] + h * k3[j];
        bit_ode(c, t, k4);
        for (int j = 0; j < 2; j++)
            y[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
    }
}

static void bit_step_alone(void)
{
    const double s0 = 5e6;
    bit_case c = {50.0, 400.0, 6000.0, 16000.0 / 3.0, 10000.0 / 3.0, 1.0, 1.0, s0, 2.0 * sqrt(s0 * 50.0), 0.0};
    ss_friction f;
    memset(&f, 0, sizeof f);
    f.law = &ss_friction_lugre;
    f.static_torque = c.ts;
    f.kinetic_torque = c.tk;
    f.stribeck_speed = c.vs;
    f.stribeck_exponent = c.delta;
    f.bristle_stiffness = c.s0;
    f.bristle_damping = c.s1;
    f.viscous = c.s2;
    f.stick_speed = c.vs;
    const double h = 1e-3;
    ss_bit_node b = {c.J, c.R, c.ts, c.tk, h, &f};
    double w = 0.0, z = 0.0, y[2] = {0.0, 0.0}, worst = 0.0, worst_z = 0.0, angle = 0.0;
    int sigma = 0, ok = 1;
    long breakaways = 0;
    for (int i = 0; i < 600 && ok; i++) {
        ss_bit_step out;
        ok = ss_dstring_bit_memory(&b, &w, &z, &sigma, c.a, &out) == SS_OK;
        angle += out.angle;
        breakaways += out.breakaways;
        bit_rk4(&c, h / 4000.0, 4000, y);
        worst = fmax(worst, fabs(w - y[0]));
        worst_z = fmax(worst_z, fabs(z - y[1]));
    }
    double w_end = (c.a - c.tk) / c.R; /* the slide's speed where g(w) ~ T_K (e^{-w} below 1e-3) */
    printf("the bit's LuGre step alone (h = 1 ms, 0.6 s): off RK4 (h/4000) by %.3g rad/s in speed (end %.9g, RK4 "
           "%.9g, slide ~%.4g), %.3g rad in z (T_S/sigma_0 = %.3g); %ld breakaway\n",
           worst, w, y[0], w_end, worst_z, c.ts / c.s0, breakaways);
    CHECK(ok, "the step converges");
    /* the midpoint rule's global error at substeps d = theta / lambda:
     * about (d lambda)^2 / 12 = theta^2 / 12 of each state's scale (measured:
     * 7.7e-7 of the slide's speed, 8.9e-6 of T_S / sigma_0) */
    const double bound = 0.1 * 0.1 / 12.0;
    CHECK(worst < bound * w_end, "speed within theta^2/12 of the slide's speed off RK4 (%.3g)", worst);
    CHECK(worst_z < bound * c.ts / c.s0, "z within theta^2/12 of T_S / sigma_0 off RK4 (%.3g)", worst_z);
    CHECK(breakaways == 1 && sigma == 1, "one breakaway, slipping at the end");
}

static void energy_and_carry(void)
{
    const char *kv[11];
    char s0[32], s1[32];
    lugre_keys(kv, 5e6, s0, s1);
    ss_config *cfg = model_config(kv, NULL);
    ss_dstring *s = NULL;
    ss_error err;
    CHECK(ss_config_dstring(cfg, 0, 0.01, &s, &err) == SS_OK, "dstring: %s", err.message);
    if (!s) {
        ss_config_free(&cfg);
        return;
    }
    /* (3) the energy account */
    ss_dstring_summary m;
    ss_dstring_options o = {12.0, 1};
    CHECK(ss_dstring_run(s, &o, NULL, NULL, NULL, NULL, &m, &err) == SS_OK, "run: %s", err.message);
    double out = m.dissipated_contact + m.dissipated_drag + m.dissipated_bit + m.dissipated_drive + m.stored;
    double res = (m.work_in - out) / fmax(fabs(m.work_in), 1e-300);
    printf("lugre energy: work in %.9g J, friction dissipated %.9g J, residual %.3g; breakaways %ld\n", m.work_in,
           m.dissipated_bit, res, m.breakaways);
    CHECK(fabs(res) < 1e-3, "the energy balance closes (residual %.3g)", res);
    CHECK(m.breakaways > 0, "stick-slip (%ld breakaways)", m.breakaways);
    /* (4) the carry: the whole run against two halves */
    size_t n = s->nodes;
    double *buf = calloc(18 * n, sizeof *buf);
    ss_dstring_carry c[3];
    for (int i = 0; i < 3; i++) {
        double *p = buf + (size_t)i * 6 * n;
        c[i].a = p;
        c[i].b = p + n;
        c[i].a_prev = p + 2 * n;
        c[i].b_prev = p + 3 * n;
        c[i].w = p + 4 * n;
        c[i].state = p + 5 * n;
    }
    long end = (long)floor(12.0 / s->step), mid = end / 2;
    ss_dstring_carry_start(s, &c[0]);
    CHECK(ss_dstring_run_carry(s, &c[0], end, NULL, NULL, &c[1], &err) == SS_OK, "whole: %s", err.message);
    CHECK(ss_dstring_run_carry(s, &c[0], mid, NULL, NULL, &c[2], &err) == SS_OK, "first half: %s", err.message);
    ss_dstring_carry half = c[2];
    double *copy = calloc(6 * n, sizeof *copy);
    memcpy(copy, half.a, 6 * n * sizeof *copy);
    half.a = copy;
    half.b = copy + n;
    half.a_prev = copy + 2 * n;
    half.b_prev = copy + 3 * n;
    half.w = copy + 4 * n;
    half.state = copy + 5 * n;
    CHECK(half.bit_z != 0.0, "z carried (%g)", half.bit_z);
    CHECK(ss_dstring_run_carry(s, &half, end, NULL, NULL, &c[2], &err) == SS_OK, "second half: %s", err.message);
    CHECK(c[1].bit_speed == c[2].bit_speed && c[1].bit_z == c[2].bit_z && c[1].bit_angle == c[2].bit_angle &&
              memcmp(c[1].a, c[2].a, n * sizeof *c[1].a) == 0,
          "resumed from the carry at mid-run: the same state bit for bit (w %.17g %.17g, z %.17g %.17g)",
          c[1].bit_speed, c[2].bit_speed, c[1].bit_z, c[2].bit_z);
    free(copy);
    free(buf);
    ss_dstring_free(&s);
    /* (5) the step API */
    ss_sim *sim = NULL;
    CHECK(ss_sim_create(cfg, 0, &sim, &err) == SS_ERR_INPUT && strcmp(err.key, "friction.law") == 0,
          "the step API refuses lugre on the distributed string naming friction.law");
    ss_sim_free(&sim);
    ss_config_free(&cfg);
}

int main(void)
{
    setvbuf(stdout, NULL, _IONBF, 0);
    bit_step_alone();
    energy_and_carry();
    /* the limits run the string for minutes under valgrind (the lumped
     * string's CVODE too): their code is the runs' above */
    if (!getenv("STICKSLIP_MEMCHECK")) {
        coulomb_limit();
        lumped_limit();
    }
    return check_report("test_dstring_lugre");
}
