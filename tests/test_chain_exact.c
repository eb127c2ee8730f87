/*
 * The exact (modal) path of the lumped string, src/chain/chain_exact.c:
 *  1. a 2-node chain (drive at SPEED, one spring, the bit) is the library's
 *     exact pendulum (ss_trajectory_run): Kelvin-Voigt <-> damping[0],
 *     viscous-bit <-> ground_damping[1]; the paper's cases and random sets
 *     (xi = 0 to > 1, near-critical, backward slips), to 1e-9;
 *  2. random multi-node chains under each drive: the energy balance by
 *     trapezoidal quadrature of dense samples, with a tolerance from the
 *     quadrature's own error (Richardson: dt against dt/2), continuity of
 *     the state at events, the bit speed exactly 0 in every stick;
 *  3. a long stick and a long slip of a multi-node chain against classical
 *     RK4 (Richardson-extrapolated) on ss_chain_derivative, to ~1e-10;
 *  4. grazing: T_S - T_K = (1 +- 1e-9) ss_critical_torque_difference;
 *  5. error paths: a defective (critically damped) phase is refused with
 *     SS_ERR_NUMERIC before any sample.
 */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "chain/chain_impl.h"
#include "check.h"
#include "stickslip.h"

/* Test entry of src/chain/chain_exact.c (in no header). */
typedef int (*ss_chain_exact_state_fn)(void *user, double t, const double *y, int phase, int event);
int ss_chain_exact_run_states(const ss_chain *c, const ss_chain_options *o, ss_chain_sample_fn fn, void *user,
                              ss_chain_exact_state_fn state_fn, void *state_user, ss_chain_summary *sum,
                              ss_error *err);

static uint64_t rng = 0x9E3779B97F4A7C15ULL;
static double urand(void)
{
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    return (double)(rng >> 11) * (1.0 / 9007199254740992.0);
}
static double uni(double a, double b) { return a + (b - a) * urand(); }
static double logu(double a, double b) { return exp(uni(log(a), log(b))); }

/* ---- recorders ----------------------------------------------------------- */

typedef struct crec {
    ss_chain_sample *s;
    size_t n, cap;
} crec;

static int crec_fn(void *u, const ss_chain_sample *smp)
{
    crec *r = u;
    if (r->n == r->cap) {
        r->cap = r->cap ? 2 * r->cap : 1024;
        r->s = realloc(r->s, r->cap * sizeof *r->s);
        if (!r->s)
            abort();
    }
    r->s[r->n++] = *smp;
    return 0;
}

typedef struct prec {
    ss_sample *s;
    size_t n, cap;
} prec;

static int prec_fn(void *u, const ss_sample *smp)
{
    prec *r = u;
    if (r->n == r->cap) {
        r->cap = r->cap ? 2 * r->cap : 1024;
        r->s = realloc(r->s, r->cap * sizeof *r->s);
        if (!r->s)
            abort();
    }
    r->s[r->n++] = *smp;
    return 0;
}

/* Full states of a run: time, phase, event flag, state. */
typedef struct srec {
    size_t ns, n, cap;
    double *t, *y;
    int *phase, *event;
} srec;

static int srec_fn(void *u, double t, const double *y, int phase, int event)
{
    srec *r = u;
    if (r->n == r->cap) {
        r->cap = r->cap ? 2 * r->cap : 4096;
        r->t = realloc(r->t, r->cap * sizeof *r->t);
        r->y = realloc(r->y, r->cap * r->ns * sizeof *r->y);
        r->phase = realloc(r->phase, r->cap * sizeof *r->phase);
        r->event = realloc(r->event, r->cap * sizeof *r->event);
        if (!r->t || !r->y || !r->phase || !r->event)
            abort();
    }
    r->t[r->n] = t;
    memcpy(r->y + r->n * r->ns, y, r->ns * sizeof *y);
    r->phase[r->n] = phase;
    r->event[r->n] = event;
    r->n++;
    return 0;
}

static void srec_free(srec *r)
{
    free(r->t);
    free(r->y);
    free(r->phase);
    free(r->event);
    memset(r, 0, sizeof *r);
}

/* ---- 1. the pendulum ------------------------------------------------------ */

static long n_pend_cases, n_backward_cases, n_pend_events, n_chain_backward, n_chain_events;

static void compare_pendulum(const ss_system *sys, double duration, double dt, const char *label)
{
    int kv = sys->model == &ss_damping_kelvin_voigt;
    ss_chain *c = ss_chain_create(2);
    c->inertia[0] = 1.0;
    c->inertia[1] = sys->inertia;
    c->stiffness[0] = sys->stiffness;
    if (kv)
        c->damping[0] = sys->damping;
    else
        c->ground_damping[1] = sys->damping;
    c->drive.mode = SS_DRIVE_SPEED;
    c->drive.speed = sys->table_speed;
    c->friction.static_torque = sys->static_torque;
    c->friction.kinetic_torque = sys->kinetic_torque;
    ss_chain_options o = {SS_METHOD_EXACT, duration, dt, 0.0, 0.0, 0};
    crec a = {0};
    prec p = {0};
    ss_error err;
    ss_chain_summary sum;
    int st = ss_chain_run(c, &o, crec_fn, &a, &sum, &err);
    CHECK(st == SS_OK, "%s: chain run status %d (%s)", label, st, err.message);
    ss_run_options ro = {{SS_START_REST, 0.0, 0.0}, duration, 0, dt, 0};
    st = ss_trajectory_run(sys, &ro, prec_fn, &p, NULL, &err);
    CHECK(st == SS_OK, "%s: pendulum run status %d", label, st);
    double wn = ss_system_natural_frequency(sys), phi = sys->table_speed;
    double vscale = phi, tscale = sys->static_torque + sys->kinetic_torque;
    for (size_t i = 0; i < p.n; i++) {
        vscale = fmax(vscale, fabs(p.s[i].bit_speed));
        tscale = fmax(tscale, fabs(p.s[i].drive_torque));
    }
    /* Events: chain pairs (event = 1) and pendulum pairs (equal times). */
    size_t ea = 0, ep = 0;
    double tol_t = 1e-9 / wn;
    int backward = 0;
    for (size_t i = 0; i < a.n; i++)
        if (a.s[i].phase == SS_PHASE_SLIP_BACKWARD)
            backward = 1;
    size_t ip = 1;
    for (size_t i = 0; i + 1 < a.n; i++) {
        if (!a.s[i].event)
            continue;
        CHECK(a.s[i + 1].event && a.s[i + 1].t == a.s[i].t, "%s: events come in pairs", label);
        while (ip < p.n && p.s[ip].t != p.s[ip - 1].t)
            ip++;
        if (ip >= p.n) {
            /* the pendulum may end a hair earlier: only a last event at the end is excused */
            CHECK(duration - a.s[i].t <= 2.0 * tol_t, "%s: chain event at t = %.17g not in the pendulum", label,
                  a.s[i].t);
            ea++;
            break;
        }
        CHECK(fabs(a.s[i].t - p.s[ip].t) * wn <= 1e-9 * fmax(1.0, a.s[i].t * wn),
              "%s: event %zu at t = %.17g, pendulum %.17g (%.3g / omega_n)", label, ea, a.s[i].t, p.s[ip].t,
              (a.s[i].t - p.s[ip].t) * wn);
        CHECK(a.s[i].phase == p.s[ip - 1].phase && a.s[i + 1].phase == p.s[ip].phase,
              "%s: event %zu phases %d->%d, pendulum %d->%d", label, ea, a.s[i].phase, a.s[i + 1].phase,
              p.s[ip - 1].phase, p.s[ip].phase);
        CHECK_CLOSE(a.s[i + 1].bit_torque, p.s[ip].drive_torque, 1e-9 * tscale, "torque at event");
        ea++;
        ep++;
        ip++;
        i++;
    }
    while (ip < p.n) {
        if (p.s[ip].t == p.s[ip - 1].t) {
            CHECK(duration - p.s[ip].t <= 2.0 * tol_t, "%s: pendulum event at t = %.17g missed by the chain",
                  label, p.s[ip].t);
            ep++;
        }
        ip++;
    }
    n_pend_events += (long)ea;
    if (check_failures && !getenv("QUIET_PARAMS")) {
        static int printed = 0;
        if (!printed++)
            fprintf(stderr, "first failing set: J %.17g K %.17g c %.17g phi %.17g T_S %.17g T_K %.17g %s\n",
                    sys->inertia, sys->stiffness, sys->damping, sys->table_speed, sys->static_torque,
                    sys->kinetic_torque, sys->model->name);
    }
    /* Grid samples: those of the pendulum at t == k dt (not an event pair). */
    size_t jp = 0;
    long compared = 0;
    for (size_t i = 0; i < a.n; i++) {
        if (a.s[i].event)
            continue;
        double t = a.s[i].t;
        while (jp < p.n && p.s[jp].t < t)
            jp++;
        if (jp >= p.n || p.s[jp].t != t)
            continue;
        int pair = (jp + 1 < p.n && p.s[jp + 1].t == t) || (jp > 0 && p.s[jp - 1].t == t);
        if (pair)
            continue;
        compared++;
        CHECK_CLOSE(a.s[i].bit_speed, p.s[jp].bit_speed, 1e-9 * vscale, "bit speed");
        CHECK_CLOSE(a.s[i].bit_torque, p.s[jp].drive_torque, 1e-9 * tscale, "bit torque");
        CHECK_CLOSE(a.s[i].friction_torque, p.s[jp].friction_torque, 1e-9 * tscale, "friction torque");
        CHECK_CLOSE(a.s[i].bit_angle - phi * t, p.s[jp].theta_rel, 1e-9 * (tscale / sys->stiffness + phi * t),
                    "bit angle");
        if (check_failures > 20)
            break;
    }
    CHECK(compared > 0, "%s: no grid sample compared", label);
    n_pend_cases++;
    n_backward_cases += backward;
    free(a.s);
    free(p.s);
    ss_chain_free(&c);
}

static void test_pendulum(int n_random)
{
    ss_config *cfg = ss_config_create();
    ss_error err;
    ss_params par;
    CHECK(cfg && ss_config_load_paper(cfg, &err) == SS_OK && ss_config_resolve(cfg, &par, &err) == SS_OK,
          "paper case");
    for (size_t i = 0; i < par.n_cases; i++) {
        ss_system sys = ss_params_system(&par, i);
        double wn = ss_system_natural_frequency(&sys);
        sys.model = &ss_damping_kelvin_voigt;
        compare_pendulum(&sys, 60.0 * 6.283 / wn, 0.02 / wn, "paper kelvin-voigt");
        sys.model = &ss_damping_viscous_bit;
        compare_pendulum(&sys, 60.0 * 6.283 / wn, 0.02 / wn, "paper viscous-bit");
    }
    ss_config_free(&cfg);
    for (int k = 0; k < n_random; k++) {
        ss_system sys;
        sys.inertia = logu(0.1, 1e3);
        sys.stiffness = logu(10.0, 1e5);
        double wn = sqrt(sys.stiffness / sys.inertia), xi;
        switch (k % 6) {
        case 0:
            xi = 0.0;
            break;
        case 1:
            xi = uni(0.0, 0.1);
            break;
        case 2:
            xi = uni(0.1, 0.95);
            break;
        case 3:
            xi = 1.0 + (urand() < 0.5 ? -1.0 : 1.0) * logu(1e-6, 1e-2);
            break;
        case 4:
            xi = uni(1.02, 3.0);
            break;
        default:
            xi = logu(1e-3, 0.05);
            break;
        }
        sys.damping = 2.0 * xi * sqrt(sys.stiffness * sys.inertia);
        sys.table_speed = logu(0.3, 20.0);
        double tq = sys.stiffness * sys.table_speed / wn;
        sys.kinetic_torque = urand() < 0.2 ? 0.0 : tq * logu(0.01, 3.0);
        sys.static_torque = sys.kinetic_torque + (urand() < 0.1 ? 0.0 : tq * logu(0.01, 5.0));
        sys.model = (k / 6) % 2 ? &ss_damping_viscous_bit : &ss_damping_kelvin_voigt;
        char label[96];
        snprintf(label, sizeof label, "random %d (xi %.6g, %s)", k, xi, sys.model->name);
        compare_pendulum(&sys, 40.0 * 6.283 / wn, 0.05 / wn, label);
    }
}

/* ---- 2. energy balance ---------------------------------------------------- */

static ss_chain *random_chain(size_t n, int drive)
{
    ss_chain *c = ss_chain_create(n);
    for (size_t i = 0; i < n; i++) {
        c->inertia[i] = logu(0.5, 2.0);
        c->ground_damping[i] = urand() < 0.5 ? 0.0 : logu(1e-3, 0.3);
    }
    c->inertia[0] = logu(1.0, 5.0);
    for (size_t i = 0; i + 1 < n; i++) {
        c->stiffness[i] = logu(300.0, 3000.0) * (double)(n - 1);
        c->damping[i] = urand() < 0.3 ? 0.0 : logu(1e-3, 1.0);
    }
    c->drive.mode = drive;
    c->friction.kinetic_torque = logu(5.0, 20.0);
    c->friction.static_torque = c->friction.kinetic_torque * (1.0 + uni(0.0, 1.0));
    switch (drive) {
    case SS_DRIVE_SPEED:
        c->drive.speed = logu(0.5, 5.0);
        break;
    case SS_DRIVE_TORQUE:
        c->drive.torque = c->friction.static_torque * uni(1.0, 1.5);
        if (urand() < 0.5)
            c->ground_damping[n - 1] = 2.0;
        break;
    default:
        c->drive.speed = logu(0.5, 5.0);
        c->drive.kp = logu(1.0, 50.0);
        c->drive.ki = urand() < 0.2 ? 0.0 : logu(1.0, 100.0);
        break;
    }
    return c;
}

/* Energy residual of a recorded run: int (motor + friction - dissipation)
 * dt - (kinetic + spring)(end) + (...)(start), trapezoidal over all samples;
 * *scale gets int |terms| dt. */
static double energy_residual(const ss_chain *c, const srec *r, double *scale)
{
    size_t n = c->nodes, b = n - 1;
    double res = 0.0, sc = 0.0, prev_p = 0.0, prev_a = 0.0;
    double e0 = 0.0, e1 = 0.0;
    for (size_t j = 0; j < r->n; j++) {
        const double *y = r->y + j * r->ns;
        const double *w = y + SS_CHAIN_SPEED(c, 0);
        double motor = ss_chain_motor_torque(c, y) * w[0];
        double fr = r->phase[j] == SS_PHASE_STICK ? 0.0 : ss_chain_slip_friction(c, r->phase[j], 1.0) * w[b];
        double diss = 0.0, e = 0.0;
        for (size_t i = 0; i < n; i++) {
            diss += c->ground_damping[i] * w[i] * w[i];
            e += 0.5 * c->inertia[i] * w[i] * w[i];
        }
        for (size_t i = 0; i < b; i++) {
            double dw = w[i] - w[i + 1];
            diss += c->damping[i] * dw * dw;
            e += 0.5 * c->stiffness[i] * y[i] * y[i];
        }
        double pw = motor + fr - diss, ab = fabs(motor) + fabs(fr) + fabs(diss);
        if (j == 0)
            e0 = e;
        else {
            double h = r->t[j] - r->t[j - 1];
            res += 0.5 * h * (pw + prev_p);
            sc += 0.5 * h * (ab + prev_a);
        }
        e1 = e;
        prev_p = pw;
        prev_a = ab;
    }
    *scale = sc + e0 + e1;
    return res - (e1 - e0);
}

static void check_continuity(const ss_chain *c, const srec *r, const crec *a, const char *label)
{
    size_t ns = r->ns, b = c->nodes - 1;
    double *dy = malloc(ns * sizeof *dy), *dy2 = malloc(ns * sizeof *dy2);
    CHECK(r->n == a->n, "%s: %zu states for %zu samples", label, r->n, a->n);
    for (size_t j = 0; j < r->n; j++) {
        const double *y = r->y + j * ns;
        if (r->phase[j] == SS_PHASE_STICK) {
            CHECK(y[SS_CHAIN_SPEED(c, b)] == 0.0, "%s: bit speed %g in stick at t = %g", label,
                  y[SS_CHAIN_SPEED(c, b)], r->t[j]);
            CHECK(a->s[j].bit_speed == 0.0, "%s: sampled bit speed %g in stick", label, a->s[j].bit_speed);
        }
        if (!r->event[j] || j == 0 || r->event[j - 1])
            continue;
        /* first of a pair: the second has the same state; the grid sample
         * before lies within a derivative bound */
        CHECK(j + 1 < r->n && r->event[j + 1] && memcmp(y, r->y + (j + 1) * ns, ns * sizeof *y) == 0,
              "%s: state differs across the event at t = %g", label, r->t[j]);
        const double *yp = r->y + (j - 1) * ns;
        double fr = r->phase[j] == SS_PHASE_STICK ? 0.0 : ss_chain_slip_friction(c, r->phase[j], 1.0);
        ss_chain_derivative(c, r->phase[j], fr, y, dy);
        ss_chain_derivative(c, r->phase[j], fr, yp, dy2);
        double h = r->t[j] - r->t[j - 1];
        for (size_t i = 0; i < ns; i++) {
            double bound = 1.5 * h * fmax(fabs(dy[i]), fabs(dy2[i])) + 2.0 * h * h * 1e4 + 1e-12;
            CHECK(fabs(y[i] - yp[i]) <= bound, "%s: jump %g of state %zu at the event t = %g", label,
                  fabs(y[i] - yp[i]), i, r->t[j]);
        }
    }
    free(dy);
    free(dy2);
}

static void test_energy(int per_drive, double duration)
{
    for (int drive = 0; drive < 3; drive++)
        for (int k = 0; k < per_drive; k++) {
            size_t n = 2 + (size_t)(urand() * 19.0);
            ss_chain *c = random_chain(n, drive);
            char label[64];
            snprintf(label, sizeof label, "energy drive %d n %zu #%d", drive, n, k);
            double res[2] = {0, 0}, scale = 0.0;
            long events = 0;
            for (int pass = 0; pass < 2; pass++) {
                double dt = pass ? 1e-3 : 2e-3;
                ss_chain_options o = {SS_METHOD_EXACT, duration, dt, 0.0, 0.0, 0};
                srec r = {0};
                crec a = {0};
                r.ns = ss_chain_state_size(c);
                ss_chain_summary sum;
                ss_error err;
                int st = ss_chain_exact_run_states(c, &o, crec_fn, &a, srec_fn, &r, &sum, &err);
                CHECK(st == SS_OK, "%s: status %d (%s)", label, st, err.message);
                res[pass] = energy_residual(c, &r, &scale);
                events = sum.events;
                if (pass) {
                    check_continuity(c, &r, &a, label);
                    for (size_t j = 0; j < a.n; j++)
                        if (a.s[j].phase == SS_PHASE_SLIP_BACKWARD) {
                            n_chain_backward++;
                            break;
                        }
                    n_chain_events += sum.events;
                }
                srec_free(&r);
                free(a.s);
            }
            /* trapezoid: error ~ dt^2, so res(dt/2) ~ (res(dt) - res(dt/2)) / 3 */
            double est = fabs(res[0] - res[1]) / 3.0;
            double tol = 2.0 * est + 1e-10 * scale;
            CHECK(fabs(res[1]) <= tol, "%s: energy residual %.3g > tol %.3g (dt: %.3g, scale %.3g, %ld events)",
                  label, res[1], tol, res[0], scale, events);
            CHECK(fabs(res[1]) <= 1e-4 * scale, "%s: energy residual %.3g of %.3g", label, res[1], scale);
            ss_chain_free(&c);
        }
}

/* ---- 3. against RK4 -------------------------------------------------------- */

static void rk4(const ss_chain *c, int phase, double fr, double *y, double t0, double t1, long steps)
{
    size_t ns = ss_chain_state_size(c);
    double *k1 = malloc(4 * ns * sizeof *k1), *k2 = k1 + ns, *k3 = k2 + ns, *k4 = k3 + ns;
    double *tmp = malloc(ns * sizeof *tmp);
    double h = (t1 - t0) / (double)steps;
    for (long s = 0; s < steps; s++) {
        ss_chain_derivative(c, phase, fr, y, k1);
        for (size_t i = 0; i < ns; i++)
            tmp[i] = y[i] + 0.5 * h * k1[i];
        ss_chain_derivative(c, phase, fr, tmp, k2);
        for (size_t i = 0; i < ns; i++)
            tmp[i] = y[i] + 0.5 * h * k2[i];
        ss_chain_derivative(c, phase, fr, tmp, k3);
        for (size_t i = 0; i < ns; i++)
            tmp[i] = y[i] + h * k3[i];
        ss_chain_derivative(c, phase, fr, tmp, k4);
        for (size_t i = 0; i < ns; i++)
            y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    free(k1);
    free(tmp);
}

static void test_rk(int drive, long steps)
{
    size_t n = 8;
    ss_chain *c = NULL;
    size_t ns = 0, b = n - 1;
    ss_chain_options o = {SS_METHOD_EXACT, 20.0, 0.05, 0.0, 0.0, 0};
    srec r = {0};
    crec a = {0};
    ss_error err;
    /* the longest stick and the longest slip between two events, of the
     * first random chain that has both */
    size_t best[2] = {0, 0};
    double len[2] = {0.0, 0.0};
    for (int tries = 0; tries < 40 && !(len[0] > 0.0 && len[1] > 0.0); tries++) {
    ss_chain_free(&c);
    srec_free(&r);
    free(a.s);
    memset(&a, 0, sizeof a);
    len[0] = len[1] = 0.0;
    c = random_chain(n, drive);
    if (drive == SS_DRIVE_TORQUE) {
        /* a motor torque just above T_S on a heavy drive: the bit swings
         * back to rest before the string as a whole speeds up */
        c->drive.torque = c->friction.static_torque * 1.02;
        c->inertia[0] = 100.0;
    }
    ns = ss_chain_state_size(c);
    r.ns = ns;
    int st = ss_chain_exact_run_states(c, &o, crec_fn, &a, srec_fn, &r, NULL, &err);
    CHECK(st == SS_OK, "rk: status %d (%s)", st, err.message);
    size_t last = SIZE_MAX;
    for (size_t j = 0; j < r.n; j++) {
        if (!r.event[j])
            continue;
        if (j + 1 < r.n && r.event[j + 1] && r.t[j + 1] == r.t[j] && (j == 0 || !r.event[j - 1] || r.t[j - 1] != r.t[j])) {
            /* j: end of old phase; j+1: start of new */
            if (last != SIZE_MAX) {
                int kind = r.phase[last] == SS_PHASE_STICK ? 0 : 1;
                double l = r.t[j] - r.t[last];
                if (l > len[kind]) {
                    len[kind] = l;
                    best[kind] = last;
                }
            }
            last = j + 1;
        }
    }
    }
    for (int kind = 0; kind < 2; kind++) {
        if (!(len[kind] > 0.0)) {
            CHECK(0, "rk drive %d: no complete %s phase", drive, kind ? "slip" : "stick");
            continue;
        }
        size_t j0 = best[kind], j1 = j0 + 1;
        while (!r.event[j1])
            j1++;
        int phase = r.phase[j0];
        double fr = phase == SS_PHASE_STICK ? 0.0 : ss_chain_slip_friction(c, phase, 1.0);
        double *y1 = malloc(ns * sizeof *y1), *y2 = malloc(ns * sizeof *y2);
        memcpy(y1, r.y + j0 * ns, ns * sizeof *y1);
        memcpy(y2, y1, ns * sizeof *y2);
        /* Enough RK4 steps for the chain's fastest rate: h (omega_max + c/J)
         * <= 1/200, so that the extrapolated reference is far below 1e-10. */
        double rate = 0.0;
        for (size_t i = 0; i + 1 < n; i++) {
            double jmin = fmin(c->inertia[i] > 0.0 ? c->inertia[i] : INFINITY, c->inertia[i + 1]);
            rate = fmax(rate, 2.0 * sqrt(c->stiffness[i] / jmin) + 2.0 * c->damping[i] / jmin);
        }
        long need = (long)ceil((r.t[j1] - r.t[j0]) * rate * 200.0);
        long use = need > steps ? need : steps;
        rk4(c, phase, fr, y1, r.t[j0], r.t[j1], use);
        rk4(c, phase, fr, y2, r.t[j0], r.t[j1], 2 * use);
        const double *ye = r.y + j1 * ns;
        double scale[3] = {0, 0, 0}; /* twists, speeds, the rest */
        for (size_t j = j0; j <= j1; j++)
            for (size_t i = 0; i < ns; i++) {
                int g = i < b ? 0 : i < 2 * n - 1 ? 1 : 2;
                scale[g] = fmax(scale[g], fabs(r.y[j * ns + i]));
            }
        double worst = 0.0, conv = 0.0;
        for (size_t i = 0; i < ns; i++) {
            int g = i < b ? 0 : i < 2 * n - 1 ? 1 : 2;
            double ext = (16.0 * y2[i] - y1[i]) / 15.0;
            if (i == SS_CHAIN_BIT_ANGLE(c))
                scale[g] = fmax(fabs(ext), 1.0);
            double sc = scale[g] > 0.0 ? scale[g] : 1.0;
            worst = fmax(worst, fabs(ext - ye[i]) / sc);
            conv = fmax(conv, fabs(y2[i] - y1[i]) / sc);
        }
        printf("rk drive %d %s of %.3f s (t %.3f..%.3f): exact vs RK4 %.2e (RK4 step halving changes %.2e)\n",
               drive, kind ? "slip" : "stick", len[kind], r.t[j0], r.t[j1], worst, conv);
        CHECK(worst <= 1e-10, "rk drive %d %s: deviation %.3g", drive, kind ? "slip" : "stick", worst);
        free(y1);
        free(y2);
    }
    srec_free(&r);
    free(a.s);
    ss_chain_free(&c);
}

/* ---- 4. grazing -------------------------------------------------------------- */

static void test_grazing(int count)
{
    int done = 0;
    for (int k = 0; done < count && k < 10 * count; k++) {
        ss_system sys;
        sys.inertia = logu(0.5, 500.0);
        sys.stiffness = logu(100.0, 1e4);
        double wn = sqrt(sys.stiffness / sys.inertia), xi = logu(0.01, 0.5);
        sys.damping = 2.0 * xi * sqrt(sys.stiffness * sys.inertia);
        sys.table_speed = logu(0.5, 10.0);
        sys.kinetic_torque = sys.stiffness * sys.table_speed / wn * logu(0.1, 3.0);
        sys.static_torque = sys.kinetic_torque;
        sys.model = &ss_damping_kelvin_voigt;
        double dT = 0.0;
        ss_error err;
        if (ss_critical_torque_difference(&sys, &dT, &err) != SS_OK || !isfinite(dT))
            continue;
        done++;
        for (int side = -1; side <= 1; side += 2) {
            ss_chain *c = ss_chain_create(2);
            c->inertia[0] = 1.0;
            c->inertia[1] = sys.inertia;
            c->stiffness[0] = sys.stiffness;
            c->damping[0] = sys.damping;
            c->drive.speed = sys.table_speed;
            c->friction.kinetic_torque = sys.kinetic_torque;
            c->friction.static_torque = sys.kinetic_torque + (1.0 + side * 1e-9) * dT;
            ss_chain_options o = {SS_METHOD_EXACT, 30.0 * 6.283 / wn, 0.1 / wn, 0.0, 0.0, 0};
            crec a = {0};
            int st = ss_chain_run(c, &o, crec_fn, &a, NULL, &err);
            CHECK(st == SS_OK, "grazing: status %d", st);
            /* the phases after each event */
            int seq[4] = {9, 9, 9, 9}, ne = 0;
            for (size_t i = 0; i + 1 < a.n && ne < 4; i++)
                if (a.s[i].event && a.s[i + 1].event && a.s[i + 1].t == a.s[i].t) {
                    seq[ne++] = a.s[i + 1].phase;
                    i++;
                }
            CHECK(ne >= 1 && seq[0] == SS_PHASE_SLIP_FORWARD, "grazing %d: first event %d", k, seq[0]);
            if (side > 0)
                CHECK(ne >= 2 && seq[1] == SS_PHASE_STICK,
                      "grazing %d (xi %.3g): above the critical difference the bit must stick again (events %d)", k,
                      xi, ne);
            else
                CHECK(ne == 1, "grazing %d (xi %.3g): below the critical difference: %d events, second -> %d", k, xi,
                      ne, seq[1]);
            free(a.s);
            ss_chain_free(&c);
        }
    }
    CHECK(done == count, "grazing: %d cases", done);
}

/* ---- 5. error paths ----------------------------------------------------------- */

static int count_fn(void *u, const ss_chain_sample *s)
{
    (void)s;
    ++*(long *)u;
    return 0;
}

static int stop_fn(void *u, const ss_chain_sample *s)
{
    (void)s;
    return ++*(long *)u >= 5;
}

static void test_errors(void)
{
    /* critically damped element: J x'' + 2 sqrt(KJ) x' + K x, a double
     * eigenvalue with one eigenvector in slip */
    ss_chain *c = ss_chain_create(2);
    c->inertia[0] = 1.0;
    c->inertia[1] = 4.0;
    c->stiffness[0] = 9.0;
    c->damping[0] = 2.0 * sqrt(36.0);
    c->drive.speed = 1.0;
    c->friction.static_torque = 20.0;
    c->friction.kinetic_torque = 10.0;
    ss_chain_options o = {SS_METHOD_EXACT, 10.0, 0.01, 0.0, 0.0, 0};
    long rows = 0;
    ss_error err;
    ss_chain_summary sum;
    int st = ss_chain_run(c, &o, count_fn, &rows, &sum, &err);
    CHECK(st == SS_ERR_NUMERIC && rows == 0 && sum.rows == 0 && strcmp(err.key, "solver.method") == 0,
          "defective phase: status %d, %ld rows, key '%s' (%s)", st, rows, err.key, err.message);
    printf("defective: %s\n", err.message);
    /* the stuck phase of a TORQUE drive with no ground damping is singular
     * in slip (rigid rotation): exact, with the string accelerating */
    ss_chain_free(&c);
    c = ss_chain_create(3);
    for (int i = 0; i < 3; i++)
        c->inertia[i] = 1.0;
    c->stiffness[0] = c->stiffness[1] = 100.0;
    c->damping[0] = c->damping[1] = 0.5;
    c->drive.mode = SS_DRIVE_TORQUE;
    c->drive.torque = 30.0;
    c->friction.static_torque = 20.0;
    c->friction.kinetic_torque = 10.0;
    crec a = {0};
    st = ss_chain_run(c, &o, crec_fn, &a, &sum, &err);
    CHECK(st == SS_OK && sum.method == SS_METHOD_EXACT, "torque drive: status %d", st);
    /* (30 - 10) N m on 3 kg m^2: the speeds grow at 20/3 rad/s^2 on average */
    if (a.n) {
        const ss_chain_sample *e = &a.s[a.n - 1];
        double t_b = 0.0;
        for (size_t i = 0; i < a.n; i++)
            if (a.s[i].event) {
                t_b = a.s[i].t;
                break;
            }
        CHECK(e->phase == SS_PHASE_SLIP_FORWARD && fabs(e->bit_speed - 20.0 / 3.0 * (e->t - t_b)) < 2.0,
              "torque drive: bit speed %g at t = %g", e->bit_speed, e->t);
    }
    free(a.s);
    /* stop and event limit */
    rows = 0;
    st = ss_chain_run(c, &o, stop_fn, &rows, &sum, &err);
    CHECK(st == SS_STOPPED && sum.rows == 5, "stop: status %d rows %ld", st, sum.rows);
    ss_chain_free(&c);
    c = random_chain(5, SS_DRIVE_SPEED);
    o.duration = 50.0;
    o.max_events = 1;
    st = ss_chain_run(c, &o, count_fn, &rows, &sum, &err);
    CHECK(st == SS_ERR_EVENT_LIMIT && sum.events == 1, "event limit: status %d events %ld", st, sum.events);
    ss_chain_free(&c);
}

/* ---- 6. grid samples against the full state ------------------------------- */

/* A stiff string with strong Kelvin-Voigt damping: its fast overdamped modes
 * decay to exactly 0 (e^{l s} underflows) within milliseconds of a switch,
 * so most grid samples take those terms as the per-phase constants of the
 * output rows. Every grid sample's outputs must agree with the outputs of
 * the full state at that instant (ss_chain_sample_fill on the state that
 * the run hands to the state hook, which sums every modal term into the
 * state first), to rounding. */
static void test_outputs(int count)
{
    for (int k = 0; k < count; k++) {
        int drive = k % 3;
        size_t n = 10 + (size_t)(urand() * 30.0);
        ss_chain *c = random_chain(n, drive);
        for (size_t i = 0; i + 1 < n; i++) {
            c->stiffness[i] *= logu(10.0, 1000.0);
            c->damping[i] = 0.05 * c->stiffness[i];
        }
        char label[64];
        snprintf(label, sizeof label, "outputs drive %d n %zu #%d", drive, n, k);
        ss_chain_options o = {SS_METHOD_EXACT, 5.0, 1e-3, 0.0, 0.0, 0};
        srec r = {0};
        crec a = {0};
        r.ns = ss_chain_state_size(c);
        ss_error err;
        int st = ss_chain_exact_run_states(c, &o, crec_fn, &a, srec_fn, &r, NULL, &err);
        CHECK(st == SS_OK, "%s: status %d (%s)", label, st, err.message);
        CHECK(a.n == r.n, "%s: %zu samples, %zu states", label, a.n, r.n);
        double scale[7] = {0};
        for (size_t j = 0; j < a.n; j++) {
            const ss_chain_sample *p = &a.s[j];
            double v[7] = {p->bit_angle, p->bit_speed, p->bit_torque, p->drive_speed,
                           p->drive_torque, p->surface_torque, p->twist};
            for (int q = 0; q < 7; q++)
                scale[q] = fmax(scale[q], fabs(v[q]));
        }
        double worst = 0.0;
        for (size_t j = 0; st == SS_OK && j < a.n && j < r.n; j++) {
            if (r.event[j])
                continue;
            const double *y = r.y + j * r.ns;
            ss_chain_sample ref;
            ss_chain_sample_fill(c, r.t[j], y, r.phase[j], 0.0, 0, &ref);
            const ss_chain_sample *p = &a.s[j];
            double v[7] = {p->bit_angle, p->bit_speed, p->bit_torque, p->drive_speed,
                           p->drive_torque, p->surface_torque, p->twist};
            double w[7] = {ref.bit_angle, ref.bit_speed, ref.bit_torque, ref.drive_speed,
                           ref.drive_torque, ref.surface_torque, ref.twist};
            for (int q = 0; q < 7; q++)
                worst = fmax(worst, fabs(v[q] - w[q]) / (scale[q] + 1e-300));
            CHECK(p->t == r.t[j] && p->phase == r.phase[j], "%s: sample %zu at %g, state at %g", label, j, p->t,
                  r.t[j]);
        }
        CHECK(worst <= 1e-9, "%s: grid outputs differ from the full state's by %.3g of their range", label, worst);
        srec_free(&r);
        free(a.s);
        ss_chain_free(&c);
    }
}

int main(void)
{
    int vg = UNDER_VALGRIND();
    test_pendulum(vg ? 12 : 144);
    printf("pendulum: %ld cases (%ld with backward slips), %ld events compared\n", n_pend_cases,
           n_backward_cases, n_pend_events);
    test_energy(vg ? 1 : 6, vg ? 3.0 : 10.0);
    printf("energy: %ld events, %ld chains with backward slips\n", n_chain_events, n_chain_backward);
    /* From rest a 2-node string never slips backwards (H at a slip end is at
     * least 2 T_K - T_S); multi-node strings do. */
    CHECK(n_chain_backward > 0 || vg, "no multi-node chain had a backward slip");
    for (int drive = 0; drive < 3; drive++)
        test_rk(drive, vg ? 2000 : 40000);
    test_grazing(vg ? 2 : 20);
    test_outputs(vg ? 2 : 12);
    test_errors();
    return check_report("test_chain_exact");
}
