/*
 * The LuGre friction law on the lumped string's CVODE path (friction_lugre.c,
 * chain_cvode.c; docs/lumped.md, section 4). (1) The example of Canudas de
 * Wit, Olsson, Astrom & Lischinsky (IEEE TAC 40(3), 1995) in rotational form
 * (J = 1, K = 2 pulled at 0.1 rad/s, sigma_0 = 1e5, sigma_1 = sqrt(1e5),
 * sigma_2 = 0.4, T_K = 1, T_S = 1.5, omega_s = 1e-3, delta = 2) against an
 * independent fixed-step RK4 on the 3-state ODE written here, its
 * convergence shown by step halving (Richardson); the stick's creep speed
 * against its quasi-static value K (Omega - w) / (sigma_0 (1 - sigma_0 z /
 * g)); the breakaway torque against T_S. (2) The Coulomb limit: as sigma_0
 * grows (sigma_1 critical, sigma_2 = 0) LuGre with delta = 1 tends to the
 * exponential law with exact stick, and with T_S = T_K to Coulomb; the
 * errors of the first peaks of the bit speed shrink with every decade, and
 * the last one is held to what the measured rate predicts; the same on the
 * seed's string (10 elements) under a ZTorque drive. (3) Hysteresis
 * (frictional lag): below |w| = T_K / sigma_1 the torque on the
 * accelerating branch of a slip exceeds that on the decelerating one at the
 * same speed (derivation in the comment of hysteresis()). Also: the law's
 * analytic partial derivatives (CVODE's Jacobian) against central
 * differences, and its steady sliding on the Stribeck curve. (4) The
 * pendulum under LuGre runs as its one-element chain: it is the [lumped]
 * chain of its J, K, c bit for bit, and tends to the exact Coulomb pendulum
 * (ss_trajectory_run) as sigma_0 grows.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "stickslip/chain/chain.h"
#include "stickslip/config/config.h"
#include "stickslip/core/status.h"
#include "stickslip/pendulum/solver.h"
#include "stickslip/pendulum/trajectory.h"
#include "stickslip/sim/sim.h"

typedef struct lugre_case {
    double J, K, c, W; /* bit inertia, spring, parallel damper, drive speed */
    double ts, tk, vs, delta, s0, s1, s2;
} lugre_case;

/* The 1995 example, rotational. */
static lugre_case canudas(void)
{
    lugre_case p = {1.0, 2.0, 0.0, 0.1, 1.5, 1.0, 1e-3, 2.0, 1e5, sqrt(1e5), 0.4};
    return p;
}

static ss_chain *make_chain(const lugre_case *p, const ss_friction_law *law)
{
    ss_chain *c = ss_chain_create(2);
    if (!c)
        return NULL;
    c->inertia[0] = 1.0;
    c->inertia[1] = p->J;
    c->stiffness[0] = p->K;
    c->damping[0] = p->c;
    c->drive.mode = SS_DRIVE_SPEED;
    c->drive.speed = p->W;
    ss_friction *f = &c->friction;
    f->law = law;
    f->static_torque = p->ts;
    f->kinetic_torque = p->tk;
    f->stribeck_speed = p->vs;
    f->stribeck_exponent = p->delta;
    f->bristle_stiffness = p->s0;
    f->bristle_damping = p->s1;
    f->viscous = p->s2;
    f->stick_speed = p->vs;
    return c;
}

/* ---------------------------------------------------------------- samples */
typedef struct trace {
    size_t n, cap;
    double *t, *w, *tb, *tf; /* time, bit speed, string torque on the bit, friction torque */
    int *phase;
    int grid_only;
} trace;

static int on_sample(void *user, const ss_chain_sample *s)
{
    trace *r = user;
    if (r->grid_only && s->event)
        return 0;
    if (r->n == r->cap) {
        size_t cap = r->cap ? 2 * r->cap : 4096;
        double *t = realloc(r->t, cap * sizeof *t), *w = t ? realloc(r->w, cap * sizeof *w) : NULL;
        if (t)
            r->t = t;
        if (w)
            r->w = w;
        double *tb = w ? realloc(r->tb, cap * sizeof *tb) : NULL;
        if (tb)
            r->tb = tb;
        double *tf = tb ? realloc(r->tf, cap * sizeof *tf) : NULL;
        if (tf)
            r->tf = tf;
        int *ph = tf ? realloc(r->phase, cap * sizeof *ph) : NULL;
        if (!ph)
            return 1;
        r->phase = ph;
        r->cap = cap;
    }
    r->t[r->n] = s->t;
    r->w[r->n] = s->bit_speed;
    r->tb[r->n] = s->bit_torque;
    r->tf[r->n] = s->friction_torque;
    r->phase[r->n] = s->phase;
    r->n++;
    return 0;
}

static void trace_free(trace *r)
{
    free(r->t);
    free(r->w);
    free(r->tb);
    free(r->tf);
    free(r->phase);
    memset(r, 0, sizeof *r);
}

static int run_chain(const ss_chain *c, double duration, double dt, double tol, trace *r)
{
    ss_chain_options o = {SS_METHOD_CVODE, duration, dt, tol, tol, 0};
    ss_error err;
    memset(r, 0, sizeof *r);
    r->grid_only = 1;
    int st = ss_chain_run(c, &o, on_sample, r, NULL, &err);
    if (st)
        fprintf(stderr, "run failed: %s\n", err.message);
    return st;
}

/* ---------------------------------------------------------------- the independent integrator */
/* State (u, w, z): the spring's twist u = W t - theta, the bit speed, the
 * bristle deflection. The law written out again from the paper, not
 * through the library. */
static void ode(const lugre_case *p, const double *y, double *dy)
{
    double w = y[1], z = y[2];
    double g = p->tk + (p->ts - p->tk) * exp(-pow(fabs(w) / p->vs, p->delta));
    double zd = w - p->s0 * fabs(w) * z / g;
    double T = p->s0 * z + p->s1 * zd + p->s2 * w;
    dy[0] = p->W - w;
    dy[1] = (p->K * y[0] + p->c * (p->W - w) - T) / p->J;
    dy[2] = zd;
}

/* Classical RK4 at step h from rest; bit speed and string torque at every
 * multiple of dt (dt a multiple of h) into w[], tb[] (count samples). */
static void rk4(const lugre_case *p, double h, double dt, size_t count, double *w, double *tb)
{
    double y[3] = {0.0, 0.0, 0.0}, k1[3], k2[3], k3[3], k4[3], q[3];
    long per = lround(dt / h);
    for (size_t i = 0; i < count; i++) {
        w[i] = y[1];
        tb[i] = p->K * y[0] + p->c * (p->W - y[1]);
        for (long s = 0; s < per && i + 1 < count; s++) {
            ode(p, y, k1);
            for (int j = 0; j < 3; j++)
                q[j] = y[j] + 0.5 * h * k1[j];
            ode(p, q, k2);
            for (int j = 0; j < 3; j++)
                q[j] = y[j] + 0.5 * h * k2[j];
            ode(p, q, k3);
            for (int j = 0; j < 3; j++)
                q[j] = y[j] + h * k3[j];
            ode(p, q, k4);
            for (int j = 0; j < 3; j++)
                y[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
        }
    }
}

static double max_diff(const double *a, const double *b, size_t n)
{
    double m = 0.0;
    for (size_t i = 0; i < n; i++)
        m = fmax(m, fabs(a[i] - b[i]));
    return m;
}

static double range_of(const double *a, size_t n)
{
    double lo = a[0], hi = a[0];
    for (size_t i = 1; i < n; i++) {
        lo = fmin(lo, a[i]);
        hi = fmax(hi, a[i]);
    }
    return hi - lo;
}

/* Local maxima of w over `level` (parabola through three grid samples):
 * times and values, at most max of them. */
static size_t peaks(const trace *r, double level, double *tp, double *wp, size_t max)
{
    size_t k = 0;
    for (size_t i = 1; i + 1 < r->n && k < max; i++) {
        double a = r->w[i - 1], b = r->w[i], c = r->w[i + 1];
        if (b > level && b >= a && b > c) {
            double den = a - 2.0 * b + c, h = r->t[i + 1] - r->t[i];
            double s = den != 0.0 ? 0.5 * (a - c) / den : 0.0;
            tp[k] = r->t[i] + s * h;
            wp[k] = b - 0.25 * (a - c) * s;
            k++;
        }
    }
    return k;
}

/* ---------------------------------------------------------------- (1) the 1995 example */
static void paper_example(void)
{
    lugre_case p = canudas();
    const double duration = UNDER_VALGRIND() ? 16.0 : 30.0, dt = 0.01; /* valgrind: two slips */
    const size_t n = (size_t)lround(duration / dt) + 1;
    double *w[3], *tb[3];
    const double h[3] = {4e-5, 2e-5, 1e-5};
    for (int k = 0; k < 3; k++) {
        w[k] = malloc(n * sizeof *w[k]);
        tb[k] = malloc(n * sizeof *tb[k]);
        if (!w[k] || !tb[k]) {
            CHECK(0, "out of memory");
            return;
        }
        rk4(&p, h[k], dt, n, w[k], tb[k]);
    }
    /* RK4's convergence: the differences between successive halvings. */
    double d01 = max_diff(w[0], w[1], n), d12 = max_diff(w[1], w[2], n);
    double e01 = max_diff(tb[0], tb[1], n), e12 = max_diff(tb[1], tb[2], n);
    printf("RK4 at h = 4e-5, 2e-5, 1e-5: bit speed differences %.3g, %.3g (ratio %.3g); torque %.3g, %.3g (ratio %.3g)\n",
           d01, d12, d01 / d12, e01, e12, e01 / e12);
    /* RK4 converges here at the first order only (ratio 2 per halving,
     * measured), which we attribute to the kink of |w| in z' where the bit
     * speed crosses zero (the recoil after each slip); the finest step's
     * error by Richardson at the observed order q: d12 / (2^q - 1). The
     * string torque's differences are at rounding level. */
    double ratio = d01 / d12;
    CHECK(ratio > 1.85, "RK4 speed not converging: ratio %g per halving", ratio);
    double rk_w = d12 / (ratio - 1.0), rk_t = e12;
    CHECK(e12 < 1e-9 * range_of(tb[2], n), "RK4 torque differences %g", e12);

    ss_chain *c = make_chain(&p, &ss_friction_lugre);
    trace r[2];
    const double tols[2] = {1e-10, 1e-12};
    for (int k = 0; k < 2; k++) {
        CHECK(run_chain(c, duration, dt, tols[k], &r[k]) == 0, "cvode run");
        CHECK(r[k].n == n, "grid samples %zu, want %zu", r[k].n, n);
    }
    if (r[0].n != n || r[1].n != n) {
        ss_chain_free(&c);
        return;
    }
    double wr = range_of(w[2], n), tr = range_of(tb[2], n);
    for (int k = 0; k < 2; k++) {
        double dw = max_diff(r[k].w, w[2], n), dtq = max_diff(r[k].tb, tb[2], n);
        printf("CVODE rtol = atol = %g against RK4 (h = 1e-5, its error ~%.2g, %.2g): bit speed %.3g (%.3g of its range "
               "%.4g), torque %.3g (%.3g of %.4g)\n",
               tols[k], rk_w, rk_t, dw, dw / wr, wr, dtq, dtq / tr, tr);
    }
    /* The reference is good enough, and CVODE converges on it. */
    double dev[2];
    for (int k = 0; k < 2; k++)
        dev[k] = max_diff(r[k].w, w[2], n) / wr;
    CHECK(rk_w < 0.2 * dev[1] * wr, "RK4's own error %g is not far below CVODE's deviation %g", rk_w, dev[1] * wr);
    CHECK(dev[1] < dev[0] / 10.0, "CVODE at rtol 1e-12 not 10x closer to RK4 than at 1e-10: %g, %g", dev[1], dev[0]);
    CHECK(dev[1] < 1e-7, "CVODE at rtol 1e-12: %g of the range off RK4 (documented Coulomb level 1e-7)", dev[1]);
    CHECK(max_diff(r[1].tb, tb[2], n) < 1e-7 * tr, "torque off RK4");

    /* Features. Period: between the maxima of the bit speed; the same in both. */
    double tp[2][16], wp[2][16];
    size_t np = peaks(&r[1], 0.5 * p.W, tp[0], wp[0], 16);
    trace rk = {n, n, r[1].t, w[2], tb[2], NULL, NULL, 1};
    size_t nq = peaks(&rk, 0.5 * p.W, tp[1], wp[1], 16);
    CHECK(np >= (UNDER_VALGRIND() ? 2u : 4u) && np == nq, "peaks: %zu and %zu", np, nq);
    if (np >= 2 && np == nq) {
        double per = tp[0][np - 1] - tp[0][np - 2], per_rk = tp[1][np - 1] - tp[1][np - 2];
        printf("period %.9g s (RK4 %.9g), peak bit speed %.9g rad/s (RK4 %.9g), %zu slips\n", per, per_rk,
               wp[0][np - 1], wp[1][np - 1], np);
        CHECK_REL(per, per_rk, 1e-6, "period against RK4");
        CHECK_REL(wp[0][np - 1], wp[1][np - 1], 1e-6, "peak speed against RK4");
        /* for comparison, the memoryless slip: Coulomb T_K with sigma_2 as
         * the bit's viscous damper (exact stick), which the LuGre slip tends
         * to as sigma_0 grows and omega_s shrinks */
        ss_chain *cc = make_chain(&p, &ss_friction_coulomb);
        cc->ground_damping[1] = p.s2;
        trace q;
        CHECK(run_chain(cc, duration, 1e-3, 1e-12, &q) == 0, "coulomb run");
        double tq[16], wq[16];
        size_t nc = peaks(&q, 0.5 * p.W, tq, wq, 16);
        if (nc >= 2) {
            double perc = tq[nc - 1] - tq[nc - 2];
            printf("memoryless Coulomb + viscous sigma_2: period %.9g s (LuGre off by %.3g), peak %.9g rad/s (off %.3g)\n",
                   perc, per / perc - 1.0, wq[nc - 1], wp[0][np - 1] / wq[nc - 1] - 1.0);
            /* printed, not asserted: at sigma_0 = 1e5 the bristles' time
             * scale keeps LuGre a few 1e-3 to 1e-2 off (the convergence is
             * measured in coulomb_limit) */
        }
        trace_free(&q);
        ss_chain_free(&cc);
    }
    /* The breakaway torque: the largest string torque, T_S plus at most the
     * loading K (Omega - w) during the bit's acceleration to the drive's
     * speed (about J Omega / (T_S - T_K)): K J Omega^2 / (T_S - T_K). */
    double tmax = 0.0;
    for (size_t i = 0; i < n; i++)
        tmax = fmax(tmax, r[1].tb[i]);
    double over = p.K * p.J * p.W * p.W / (p.ts - p.tk);
    printf("largest string torque %.9g N m: T_S + %.3g (bound %.3g)\n", tmax, tmax - p.ts, over);
    CHECK(tmax > p.ts - 1e-3 * p.ts && tmax < p.ts + over, "breakaway torque %g", tmax);
    /* The stick's creep: quasi-static (J w' and the change of sigma_1 z' +
     * sigma_2 w neglected) T = sigma_0 z, z' = K Omega / sigma_0, so
     * w = z' / (1 - sigma_0 z / g) = K Omega / (sigma_0 (1 - T / T_S)),
     * within the neglected relative terms sigma_1 z' / (T_S - T), w / Omega
     * and (w / omega_s)^delta (T_S - T_K) / (T_S - T). */
    size_t checked = 0;
    double worst = 0.0;
    for (size_t i = 0; i < n; i++) {
        double T = r[1].tb[i], v = r[1].w[i];
        if (r[1].t[i] < 0.5 || r[1].phase[i] != SS_PHASE_STICK || T < 0.9 || T > 1.3 || v <= 0.0)
            continue;
        double zd = p.K * p.W / p.s0, v0 = zd / (1.0 - T / p.ts);
        double rel = p.s1 * zd / (p.ts - T) + v / p.W + pow(v / p.vs, p.delta) * (p.ts - p.tk) / (p.ts - T);
        worst = fmax(worst, fabs(v / v0 - 1.0) / rel);
        CHECK(fabs(v - v0) <= 3.0 * rel * v0, "creep at t = %g: %g, quasi-static %g (rel bound %g)", r[1].t[i], v, v0,
              rel);
        checked++;
    }
    printf("creep in %zu stick samples: within %.3g of the neglected terms' size\n", checked, worst);
    CHECK(checked > 100, "stick samples %zu", checked);
    for (int k = 0; k < 3; k++) {
        free(w[k]);
        free(tb[k]);
    }
    trace_free(&r[0]);
    trace_free(&r[1]);
    ss_chain_free(&c);
}

/* ---------------------------------------------------------------- (2) the Coulomb limit */
/* First two maxima of the bit speed from rest: the first slip's peak speed
 * and the time between the two (the first period). */
static int first_peaks(const ss_chain *c, double duration, double level, double *w1, double *t1, double *per)
{
    trace r;
    int st = run_chain(c, duration, 1e-3, 1e-10, &r);
    double tp[4], wp[4];
    size_t k = st ? 0 : peaks(&r, level, tp, wp, 4);
    trace_free(&r);
    if (k < 2)
        return 1;
    *w1 = wp[0];
    *t1 = tp[0];
    *per = tp[1] - tp[0];
    return 0;
}

static void coulomb_limit(void)
{
    /* sigma_0 = 1e4 .. 1e7 (J = 1: bristle frequencies 100 to 3162 rad/s),
     * sigma_1 = 2 sqrt(sigma_0 J) (critical), sigma_2 = 0 */
    const int decades = UNDER_VALGRIND() ? 3 : 4;
    for (int limit = 0; limit < 2; limit++) {
        /* limit 0: delta = 1 against the exponential law (omega_s = 0.05);
         * limit 1: T_S = T_K against Coulomb (exact path) */
        lugre_case p = {1.0, 2.0, 0.1, 0.1, 1.5, 1.0, 0.05, 1.0, 0.0, 0.0, 0.0};
        if (limit == 1)
            p.tk = p.ts;
        ss_chain *ref = make_chain(&p, limit == 0 ? &ss_friction_exponential : &ss_friction_coulomb);
        double w_ref, t_ref, per_ref, e_w[4], e_p[4];
        int bad = first_peaks(ref, 20.0, 0.5 * p.W, &w_ref, &t_ref, &per_ref);
        CHECK(!bad, "reference run");
        ss_chain_free(&ref);
        if (bad)
            continue;
        for (int d = 0; d < decades; d++) {
            p.s0 = pow(10.0, 4 + d);
            p.s1 = 2.0 * sqrt(p.s0 * p.J);
            ss_chain *c = make_chain(&p, &ss_friction_lugre);
            double w1 = NAN, t1 = NAN, per = NAN;
            CHECK(!first_peaks(c, 20.0, 0.5 * p.W, &w1, &t1, &per), "lugre run at sigma_0 = %g", p.s0);
            /* the exponential law: the first period; Coulomb with T_S = T_K
             * slides on after the first breakaway (the time between peaks is
             * the damped period whatever the friction): the time of the
             * first peak, relative to the breakaway time T_S / (K Omega) */
            e_w[d] = fabs(w1 / w_ref - 1.0);
            e_p[d] = limit ? fabs(t1 - t_ref) / (p.ts / (p.K * p.W)) : fabs(per / per_ref - 1.0);
            printf("%s limit, sigma_0 = %g: first peak %.9g rad/s (%s %.9g, off %.3g), %s %.9g s (%.9g, off %.3g)\n",
                   limit ? "Coulomb" : "exponential", p.s0, w1, limit ? "Coulomb" : "exponential", w_ref, e_w[d],
                   limit ? "first peak at" : "first period", limit ? t1 : per, limit ? t_ref : per_ref, e_p[d]);
            ss_chain_free(&c);
        }
        /* Each decade shrinks both errors by a factor (the measured rate is
         * about sqrt(10): the bristles' time scale sqrt(J / sigma_0)); the
         * last error within 1.5 times what the two before it predict at
         * their own rate. */
        for (int d = 1; d < decades; d++) {
            CHECK(e_w[d] < e_w[d - 1] / 2.0, "peak speed error not shrinking: %g then %g", e_w[d - 1], e_w[d]);
            CHECK(e_p[d] < e_p[d - 1] / 2.0, "period (peak time) error not shrinking: %g then %g", e_p[d - 1], e_p[d]);
        }
        int L = decades - 1;
        CHECK(e_w[L] <= 1.5 * e_w[L - 1] * e_w[L - 1] / e_w[L - 2], "last peak error %g above the rate's %g", e_w[L],
              e_w[L - 1] * e_w[L - 1] / e_w[L - 2]);
        CHECK(e_p[L] <= 1.5 * e_p[L - 1] * e_p[L - 1] / e_p[L - 2], "last period error %g above the rate's %g", e_p[L],
              e_p[L - 1] * e_p[L - 1] / e_p[L - 2]);
        printf("  rates per decade: peak %.3g, period %.3g\n", e_w[L - 1] / e_w[L], e_p[L - 1] / e_p[L]);
    }
}

/* The same limit on the seed's string cut into 10 elements under a ZTorque
 * drive (its two filter states ahead in CVODE's band, the PI integral, the
 * bristle state after the bit angle): the largest bit speed of the first
 * 12 s and its time against the exponential law (delta = 1), sigma_0 =
 * T_S / presliding angle from 1e-2 to 1e-5 rad, sigma_1 the default
 * (critical with the bit node). */
static double string_peak(const char *law, double angle, double *t_peak)
{
    static const char base[] =
        "[section.1]\nlength = 2800\nod = 0.127\nid = 0.1086\n[section.2]\nlength = 200\nod = 0.1651\n"
        "id = 0.0572\n[bit]\nradius = 0.108\nwob = 160e3\n[drive]\nrpm = 100\nmode = ztorque\ninertia = 500\n"
        "[friction]\nmu_s = 1.0\nmu_k = 0.5\nstribeck_speed = 1\nstribeck_exponent = 1\n[damping]\nratio = 0.1\n"
        "model = kelvin-voigt\n[string]\nmodel = lumped\nelements = 10\n";
    ss_error err;
    ss_config *cfg = ss_config_create();
    ss_chain *c = NULL;
    char num[32];
    snprintf(num, sizeof num, "%.17g", angle);
    double peak = NAN;
    if (cfg && ss_config_load_string(cfg, base, "string", &err) == 0 &&
        ss_config_set(cfg, "friction.law", law, &err) == 0 &&
        ss_config_set(cfg, "friction.presliding_angle", num, &err) == 0 && ss_config_chain(cfg, 0, &c, &err) == 0) {
        trace r;
        if (run_chain(c, 12.0, 1e-3, 1e-10, &r) == 0 && r.n > 0) {
            size_t k = 0;
            for (size_t i = 1; i < r.n; i++)
                if (r.w[i] > r.w[k])
                    k = i;
            peak = r.w[k];
            *t_peak = r.t[k];
        }
        trace_free(&r);
    } else {
        fprintf(stderr, "string_peak: %s\n", err.message);
    }
    ss_chain_free(&c);
    ss_config_free(&cfg);
    return peak;
}

static void string_limit(void)
{
    double t_ref = NAN, w_ref = string_peak("exponential", 1.0, &t_ref), e[4], et[4];
    const int decades = UNDER_VALGRIND() ? 3 : 4;
    CHECK(isfinite(w_ref), "exponential run on the string");
    for (int d = 0; d < decades; d++) {
        double angle = pow(10.0, -2 - d), tp = NAN, wp = string_peak("lugre", angle, &tp);
        CHECK(isfinite(wp), "lugre run on the string at angle %g", angle);
        e[d] = fabs(wp / w_ref - 1.0);
        et[d] = fabs(tp - t_ref) / t_ref;
        printf("string, ZTorque, presliding angle %g rad: peak bit speed %.9g rad/s at %.6g s (exponential %.9g at %.6g; "
               "off %.3g, %.3g)\n",
               angle, wp, tp, w_ref, t_ref, e[d], et[d]);
    }
    for (int d = 1; d < decades; d++) {
        CHECK(e[d] < e[d - 1] / 2.0, "string: peak error not shrinking: %g then %g", e[d - 1], e[d]);
        CHECK(et[d] < et[d - 1] / 2.0, "string: peak time error not shrinking: %g then %g", et[d - 1], et[d]);
    }
    int L = decades - 1;
    CHECK(e[L] <= 1.5 * e[L - 1] * e[L - 1] / e[L - 2], "string: last peak error %g above the rate's %g", e[L],
          e[L - 1] * e[L - 1] / e[L - 2]);
}

/* ---------------------------------------------------------------- (3) hysteresis */
/* T at bit speed v on the branch i0..i1 (w monotone there), by linear
 * interpolation; NAN when v is outside it. */
static double torque_at(const trace *r, size_t i0, size_t i1, double v)
{
    for (size_t i = i0; i < i1; i++) {
        double a = r->w[i], b = r->w[i + 1];
        if ((a - v) * (b - v) <= 0.0 && a != b)
            return r->tf[i] + (r->tf[i + 1] - r->tf[i]) * (v - a) / (b - a);
    }
    return NAN;
}

/* The derivation. For w > 0, z' = (sigma_0 w / g)(g / sigma_0 - z): z
 * relaxes towards z_ss = g(w) / sigma_0, and T - T_ss = (sigma_0 z - g)
 * (1 - sigma_1 w / g), T_ss = g + sigma_2 w the steady curve. Accelerating
 * out of a stick (z near T_S / sigma_0 >= z_ss, z_ss falling with g), z
 * lags above z_ss; decelerating into the stick (z_ss rising), below. So
 * while w < g / sigma_1 (at least below T_K / sigma_1) the torque is higher
 * accelerating than decelerating at the same speed: the loop T(w) runs
 * clockwise, with positive area int (T_acc - T_dec) dw, as the paper's
 * frictional lag (friction lower for decreasing speed). Above g / sigma_1
 * the sigma_1 z' term reverses the sign of T - T_ss, where, outside the
 * Stribeck region, z has nearly caught up with z_ss anyway. */
static void hysteresis(void)
{
    lugre_case p = canudas();
    ss_chain *c = make_chain(&p, &ss_friction_lugre);
    trace r;
    const double dt = 1e-4;
    if (run_chain(c, 20.0, dt, 1e-11, &r)) {
        CHECK(0, "hysteresis run");
        ss_chain_free(&c);
        return;
    }
    /* the last full slip: its peak, the accelerating branch back to w <= 0,
     * the decelerating one on to w <= 0 */
    size_t top = 0;
    for (size_t i = r.n / 2; i < r.n; i++)
        if (r.w[i] > r.w[top] || top < r.n / 2)
            top = i;
    size_t a0 = top, d1 = top;
    while (a0 > 0 && r.w[a0] > 0.0)
        a0--;
    while (d1 + 1 < r.n && r.w[d1] > 0.0)
        d1++;
    CHECK(a0 > 0 && d1 + 1 < r.n, "no whole slip around t = %g", r.t[top]);
    const double vmax = p.tk / p.s1; /* below this the sign is derived */
    double area = 0.0, prev = NAN, least = INFINITY;
    int levels = 0;
    for (int j = 1; j <= 19; j++) {
        double v = 0.05 * j * vmax;
        double ta = torque_at(&r, a0, top, v), td = torque_at(&r, top, d1, v);
        CHECK(isfinite(ta) && isfinite(td), "speed %g not on both branches", v);
        if (!isfinite(ta) || !isfinite(td))
            continue;
        double dT = ta - td;
        least = fmin(least, dT);
        CHECK(dT > 0.0, "at w = %g rad/s: accelerating %.9g N m, decelerating %.9g N m", v, ta, td);
        if (isfinite(prev))
            area += 0.5 * (prev + dT) * 0.05 * vmax;
        prev = dT;
        levels++;
    }
    printf("hysteresis below T_K / sigma_1 = %.3g rad/s (slip at t = %.4g s): T_acc - T_dec >= %.3g N m at %d speeds, "
           "loop area %.3g N m rad/s\n",
           vmax, r.t[top], least, levels, area);
    CHECK(area > 0.0, "loop area %g", area);
    for (double f = 2.0; f <= 20.0; f *= 10.0) /* information: above g / sigma_1 */
        printf("  at %g T_K / sigma_1: T_acc - T_dec = %.3g N m\n", f,
               torque_at(&r, a0, top, f * vmax) - torque_at(&r, top, d1, f * vmax));
    trace_free(&r);
    ss_chain_free(&c);
}

/* ---------------------------------------------------------------- the law's partials */
/* The analytic partial derivatives that CVODE's Jacobian takes (friction_
 * lugre.c) against central differences, and steady sliding: at z = g(w)
 * sgn(w) / sigma_0, z' = 0 and T = g(w) sgn(w) + sigma_2 w. */
static void partials(void)
{
    const ss_friction_law *law = &ss_friction_lugre;
    CHECK(law->states == 1 && law->speed_dependent, "lugre's table");
    unsigned seed = 12345u;
    double worst = 0.0;
    for (int i = 0; i < 3000; i++) {
        seed = seed * 1103515245u + 12345u;
        double u1 = (double)(seed >> 8) / 16777216.0;
        seed = seed * 1103515245u + 12345u;
        double u2 = (double)(seed >> 8) / 16777216.0;
        seed = seed * 1103515245u + 12345u;
        double u3 = (double)(seed >> 8) / 16777216.0;
        ss_friction f = {.law = law, .static_torque = 1.5, .kinetic_torque = 1.0, .stribeck_speed = 1e-3,
                         .bristle_stiffness = 1e5, .bristle_damping = 316.0, .viscous = 0.4,
                         .stribeck_exponent = i % 3 == 0 ? 1.0 : i % 3 == 1 ? 2.0 : 0.5, .stick_speed = 1e-3};
        double w = (u1 < 0.5 ? -1.0 : 1.0) * f.stribeck_speed * pow(10.0, -3.0 + 5.0 * u2);
        double z = (2.4 * u3 - 1.2) * f.static_torque / f.bristle_stiffness;
        double dtw, dtz, drw, drz;
        law->state_partials(&f, w, &z, &dtw, &dtz, &drw, &drz);
        double hw = 1e-6 * fabs(w), hz = 1e-6 * f.static_torque / f.bristle_stiffness;
        double zp = z + hz, zm = z - hz, rp, rm;
        double ndtw = (law->state_torque(&f, w + hw, &z) - law->state_torque(&f, w - hw, &z)) / (2.0 * hw);
        double ndtz = (law->state_torque(&f, w, &zp) - law->state_torque(&f, w, &zm)) / (2.0 * hz);
        law->state_rate(&f, w + hw, &z, &rp);
        law->state_rate(&f, w - hw, &z, &rm);
        double ndrw = (rp - rm) / (2.0 * hw);
        law->state_rate(&f, w, &zp, &rp);
        law->state_rate(&f, w, &zm, &rm);
        double ndrz = (rp - rm) / (2.0 * hz);
        /* scales: a partial's size against the terms it is made of */
        double e1 = fabs(dtw - ndtw) / (fabs(ndtw) + f.bristle_damping);
        double e2 = fabs(dtz - ndtz) / (fabs(ndtz) + f.bristle_stiffness);
        double e3 = fabs(drw - ndrw) / (fabs(ndrw) + 1.0);
        double e4 = fabs(drz - ndrz) / (fabs(ndrz) + f.bristle_stiffness * fabs(w) / f.kinetic_torque);
        double e = fmax(fmax(e1, e2), fmax(e3, e4));
        worst = fmax(worst, e);
        CHECK(e < 1e-6, "partials at w = %g, z = %g, delta = %g: %g %g %g %g", w, z, f.stribeck_exponent, e1, e2, e3,
              e4);
        /* steady sliding */
        double g = law->kinetic(&f, fabs(w)), zs = copysign(g, w) / f.bristle_stiffness, r;
        law->state_rate(&f, w, &zs, &r);
        CHECK(fabs(r) <= 1e-12 * fabs(w), "z' = %g at steady sliding, w = %g", r, w);
        CHECK_CLOSE(law->state_torque(&f, w, &zs), copysign(g, w) + f.viscous * w, 1e-12 * g, "steady torque");
    }
    printf("analytic partials against central differences: worst scaled difference %.3g (3000 points)\n", worst);
}

/* ---------------------------------------------------------------- the config */
/* The keys' defaults (src/config/config_chain.c): sigma_0 = T_S / presliding
 * angle, sigma_1 = 2 sqrt(sigma_0 J_bit), sigma_2 = 0, delta = 2, stuck
 * below omega_s; given values win; the models that refuse lugre name
 * friction.law. */
static void config_keys(void)
{
    static const char ini[] = "[string]\nmodel = lumped\n[lumped]\ninertia = 124.7\nstiffness = 335.6\n"
                              "[drive]\nrpm = 100\n[friction]\nlaw = lugre\nstatic_torque = 9792\n"
                              "kinetic_torque = 5760\nstribeck_speed = 1\n[damping]\nratio = 0.1\n"
                              "model = kelvin-voigt\n";
    ss_error err;
    ss_config *cfg = ss_config_create();
    ss_chain *c = NULL;
    CHECK(cfg && ss_config_load_string(cfg, ini, "lugre", &err) == 0, "load");
    CHECK(ss_config_chain(cfg, 0, &c, &err) == 0, "chain: %s", err.message);
    if (c) {
        const ss_friction *f = &c->friction;
        CHECK(f->law == &ss_friction_lugre, "law");
        CHECK_REL(f->bristle_stiffness, 9792.0 / 1e-3, 1e-15, "sigma_0 default");
        CHECK_REL(f->bristle_damping, 2.0 * sqrt(f->bristle_stiffness * c->inertia[c->nodes - 1]), 1e-15,
                  "sigma_1 default");
        CHECK(f->viscous == 0.0 && f->stribeck_exponent == 2.0 && f->stick_speed == 1.0, "sigma_2, delta, stick speed");
        ss_chain_free(&c);
    }
    CHECK(ss_config_set(cfg, "friction.presliding_angle", "2e-3", &err) == 0, "set");
    CHECK(ss_config_chain(cfg, 0, &c, &err) == 0, "chain");
    if (c) {
        CHECK_REL(c->friction.bristle_stiffness, 9792.0 / 2e-3, 1e-15, "sigma_0 from the angle");
        ss_chain_free(&c);
    }
    CHECK(ss_config_set(cfg, "friction.lugre_stiffness", "3e6", &err) == 0 &&
              ss_config_set(cfg, "friction.lugre_damping", "7", &err) == 0 &&
              ss_config_set(cfg, "friction.lugre_viscous", "0.5", &err) == 0 &&
              ss_config_set(cfg, "friction.stribeck_exponent", "1", &err) == 0 &&
              ss_config_set(cfg, "friction.stick_speed", "0.01", &err) == 0,
          "set");
    CHECK(ss_config_chain(cfg, 0, &c, &err) == 0, "chain");
    if (c) {
        const ss_friction *f = &c->friction;
        CHECK(f->bristle_stiffness == 3e6 && f->bristle_damping == 7.0 && f->viscous == 0.5 &&
                  f->stribeck_exponent == 1.0 && f->stick_speed == 0.01,
              "given values");
        ss_chain_free(&c);
    }
    ss_sim *sim = NULL;
    CHECK(ss_sim_create(cfg, 0, &sim, &err) == SS_ERR_INPUT && strcmp(err.key, "friction.law") == 0,
          "the step API refuses lugre naming friction.law");
    ss_sim_free(&sim);
    CHECK(ss_config_set(cfg, "string.model", "pendulum", &err) == 0, "set");
    ss_params p;
    CHECK(ss_config_resolve(cfg, &p, &err) == SS_OK && p.string_model == SS_STRING_LUMPED && p.pendulum_chain == 1 &&
              p.nodes == 2,
          "the pendulum under lugre runs as its one-element chain");
    ss_config_free(&cfg);
}

/* ---------------------------------------------------------------- (4) the pendulum */
/* string.model = pendulum under LuGre runs as its one-element chain
 * (ss_params.pendulum_chain; docs/lumped.md section 4). (a) It is the
 * [lumped] one-element string given the pendulum's resolved J, K and c:
 * the chains agree field by field and their runs bit for bit, for the
 * seed's string of two sections (J and K from Eqs. 1-6) under each
 * damping.model (paper and kelvin-voigt put c on the spring, viscous-bit at
 * the bit). (b) As sigma_0 grows (T_S = T_K, sigma_1 critical, sigma_2 = 0)
 * it tends to the pendulum's exact Coulomb solution (ss_trajectory_run,
 * from rest) with the physical damper: kelvin-voigt (the damper's torque
 * in the breakaway threshold, as in the chain) and viscous-bit. */
typedef struct pend_trace {
    trace r;
    double dt;
} pend_trace;

static int on_exact(void *user, const ss_sample *s)
{
    pend_trace *p = user;
    double k = s->t / p->dt;
    if (fabs(k - nearbyint(k)) > 1e-6) /* grid samples only (peaks() wants an even grid) */
        return 0;
    ss_chain_sample c;
    memset(&c, 0, sizeof c);
    c.t = s->t;
    c.bit_speed = s->bit_speed;
    c.bit_torque = s->drive_torque;
    c.friction_torque = s->friction_torque;
    c.phase = s->phase;
    return on_sample(&p->r, &c);
}

static ss_config *config_of(const char *text, ss_error *err)
{
    ss_config *cfg = ss_config_create();
    if (cfg && ss_config_load_string(cfg, text, "pendulum", err) != 0)
        ss_config_free(&cfg);
    return cfg;
}

static void pendulum_as_chain(void)
{
    static const char *const models[] = {"paper", "kelvin-voigt", "viscous-bit"};
    for (int m = 0; m < 3; m++) {
        char ini[1024];
        snprintf(ini, sizeof ini,
                 "[section.1]\nlength = 2800\nod = 0.127\nid = 0.1086\n[section.2]\nlength = 200\nod = 0.1651\n"
                 "id = 0.0572\n[bit]\nradius = 0.108\nwob = 160e3\n[drive]\nrpm = 100\n[friction]\nmu_s = 0.85\n"
                 "mu_k = 0.5\nlaw = lugre\nstribeck_speed = 1\n[damping]\nratio = 0.1\nmodel = %s\n",
                 models[m]);
        ss_error err;
        ss_config *pc = config_of(ini, &err);
        ss_params p;
        CHECK(pc && ss_config_resolve(pc, &p, &err) == 0, "pendulum config (%s)", models[m]);
        if (!pc)
            continue;
        char lumped[1024];
        snprintf(lumped, sizeof lumped,
                 "[string]\nmodel = lumped\n[lumped]\ninertia = %.17g\nstiffness = %.17g\n[drive]\nrpm = 100\n"
                 "[friction]\nstatic_torque = %.17g\nkinetic_torque = %.17g\nlaw = lugre\nstribeck_speed = 1\n"
                 "[damping]\ncoefficient = %.17g\nmodel = %s\n",
                 p.inertia, p.stiffness, p.static_torque[0], p.kinetic_torque, p.damping,
                 m == 2 ? "viscous-bit" : "kelvin-voigt");
        ss_config *lc = config_of(lumped, &err);
        ss_chain *a = NULL, *b = NULL;
        CHECK(ss_config_chain(pc, 0, &a, &err) == 0, "pendulum chain: %s", err.message);
        CHECK(lc && ss_config_chain(lc, 0, &b, &err) == 0, "[lumped] chain: %s", err.message);
        if (a && b) {
            int same = a->nodes == 2 && b->nodes == 2;
            for (size_t i = 0; same && i < 2; i++)
                same = a->inertia[i] == b->inertia[i] && a->ground_damping[i] == b->ground_damping[i];
            same = same && a->stiffness[0] == b->stiffness[0] && a->damping[0] == b->damping[0] &&
                   a->drive.mode == b->drive.mode && a->drive.speed == b->drive.speed;
            const ss_friction *fa = &a->friction, *fb = &b->friction;
            same = same && fa->law == fb->law && fa->static_torque == fb->static_torque &&
                   fa->kinetic_torque == fb->kinetic_torque && fa->stribeck_speed == fb->stribeck_speed &&
                   fa->stribeck_exponent == fb->stribeck_exponent && fa->bristle_stiffness == fb->bristle_stiffness &&
                   fa->bristle_damping == fb->bristle_damping && fa->viscous == fb->viscous &&
                   fa->stick_speed == fb->stick_speed;
            CHECK(same, "damping.model = %s: the pendulum's chain is the [lumped] one-element chain", models[m]);
            CHECK(m == 2 ? a->ground_damping[1] == p.damping && a->damping[0] == 0.0
                         : a->damping[0] == p.damping && a->ground_damping[1] == 0.0,
                  "damping.model = %s: c on the %s", models[m], m == 2 ? "bit" : "spring");
            trace ra, rb;
            int sa = run_chain(a, 12.0, 1e-3, 1e-10, &ra), sb = run_chain(b, 12.0, 1e-3, 1e-10, &rb);
            CHECK(!sa && !sb && ra.n == rb.n && ra.n > 0, "runs");
            int bits = !sa && !sb && ra.n == rb.n;
            for (size_t i = 0; bits && i < ra.n; i++)
                bits = ra.t[i] == rb.t[i] && ra.w[i] == rb.w[i] && ra.tb[i] == rb.tb[i] && ra.tf[i] == rb.tf[i] &&
                       ra.phase[i] == rb.phase[i];
            CHECK(bits, "damping.model = %s: the runs agree bit for bit", models[m]);
            double tp[2], wp[2];
            CHECK(peaks(&ra, 0.5 * p.table_speed, tp, wp, 2) == 2, "damping.model = %s: stick-slip", models[m]);
            trace_free(&ra);
            trace_free(&rb);
        }
        ss_chain_free(&a);
        ss_chain_free(&b);
        ss_config_free(&pc);
        ss_config_free(&lc);
    }
}

static void pendulum_limit(void)
{
    const int decades = UNDER_VALGRIND() ? 3 : 4;
    static const char *const models[] = {"kelvin-voigt", "viscous-bit"};
    const double rpm = 0.1 * 60.0 / (2.0 * 3.14159265358979323846); /* Omega = 0.1 rad/s */
    for (int m = 0; m < 2; m++) {
        /* J = 1, K = 2, c = 0.1, T_S = T_K = 1.5 (Coulomb), as in coulomb_limit() */
        char ini[1024];
        snprintf(ini, sizeof ini,
                 "[lumped]\ninertia = 1\nstiffness = 2\n[drive]\nrpm = %.17g\n[friction]\nstatic_torque = 1.5\n"
                 "kinetic_torque = 1.5\nstribeck_speed = 0.05\nstribeck_exponent = 1\n[damping]\ncoefficient = 0.1\n"
                 "model = %s\n",
                 rpm, models[m]);
        ss_error err;
        ss_config *cfg = config_of(ini, &err);
        ss_params p;
        CHECK(cfg && ss_config_resolve(cfg, &p, &err) == 0 && p.string_model == SS_STRING_PENDULUM, "Coulomb pendulum");
        if (!cfg)
            continue;
        /* the exact pendulum from rest */
        ss_system sys = ss_params_system(&p, 0);
        pend_trace ex = {{0}, 1e-3};
        ss_run_options ro = {{SS_START_REST, 0.0, 0.0}, 20.0, 0, 1e-3, 0};
        CHECK(ss_trajectory_run(&sys, &ro, on_exact, &ex, NULL, &err) == 0, "exact run: %s", err.message);
        double tp[2], wp[2];
        int ok = peaks(&ex.r, 0.5 * p.table_speed, tp, wp, 2) >= 1;
        CHECK(ok, "exact first peak");
        trace_free(&ex.r);
        if (!ok) {
            ss_config_free(&cfg);
            continue;
        }
        double e_w[4], e_t[4], ts = p.static_torque[0] / (p.stiffness * p.table_speed);
        CHECK(ss_config_set(cfg, "friction.law", "lugre", &err) == 0, "set");
        for (int d = 0; d < decades; d++) {
            char num[32];
            snprintf(num, sizeof num, "%.17g", pow(10.0, 4 + d));
            ss_chain *c = NULL;
            CHECK(ss_config_set(cfg, "friction.lugre_stiffness", num, &err) == 0 && ss_config_chain(cfg, 0, &c, &err) == 0,
                  "lugre pendulum at sigma_0 = %s: %s", num, err.message);
            double w1 = NAN, t1 = NAN, per = NAN;
            CHECK(c && !first_peaks(c, 20.0, 0.5 * p.table_speed, &w1, &t1, &per), "lugre pendulum run at %s", num);
            e_w[d] = fabs(w1 / wp[0] - 1.0);
            e_t[d] = fabs(t1 - tp[0]) / ts;
            printf("pendulum (%s), sigma_0 = %s: first peak %.9g rad/s at %.9g s (exact Coulomb %.9g at %.9g; off "
                   "%.3g, %.3g)\n",
                   models[m], num, w1, t1, wp[0], tp[0], e_w[d], e_t[d]);
            ss_chain_free(&c);
        }
        for (int d = 1; d < decades; d++) {
            CHECK(e_w[d] < e_w[d - 1] / 2.0, "pendulum: peak error not shrinking: %g then %g", e_w[d - 1], e_w[d]);
            CHECK(e_t[d] < e_t[d - 1] / 2.0, "pendulum: peak time error not shrinking: %g then %g", e_t[d - 1],
                  e_t[d]);
        }
        int L = decades - 1;
        CHECK(e_w[L] <= 1.5 * e_w[L - 1] * e_w[L - 1] / e_w[L - 2], "pendulum: last peak error %g above the rate's %g",
              e_w[L], e_w[L - 1] * e_w[L - 1] / e_w[L - 2]);
        CHECK(e_t[L] <= 1.5 * e_t[L - 1] * e_t[L - 1] / e_t[L - 2], "pendulum: last peak time error %g above the rate's %g",
              e_t[L], e_t[L - 1] * e_t[L - 1] / e_t[L - 2]);
        ss_config_free(&cfg);
    }
}

int main(void)
{
    config_keys();
    partials();
    paper_example();
    coulomb_limit();
    string_limit();
    hysteresis();
    pendulum_as_chain();
    pendulum_limit();
    return check_report("test_lugre");
}
