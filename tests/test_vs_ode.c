/*
 * The exact solver against an independent numerical integration.
 *
 * The reference below knows only the equations (from the ss_system fields and
 * the damping model's hold_offset and slip_offset):
 *     slip (s = +1 forward, -1 backward):  J x'' + c x' + K x + s T_K + b = 0
 *     stuck bit: x' = -phi, hold torque H = -K x + a,
 *     a = hold_offset c phi, b = slip_offset c phi,
 * and the stick/slip rule at v = x' + phi = 0 (paper model: a backward
 * breakaway whose acceleration would be >= 0 holds). Slip is integrated by
 * an adaptive Dormand-Prince 5(4) method at rtol 1e-12 (error control on the
 * deviation from the slip equilibrium) with a quintic Hermite dense output
 * (value, first and second derivative of x and of x' at both ends of a
 * step); the end of a slip (v = 0) is located by bisection on the dense
 * output, after searching each quarter of every step for a sign change of v
 * and for an interior extremum of v that reaches zero (a graze between
 * steps). Stick is linear and is solved exactly. Nothing of the library's
 * solver is used for the reference.
 *
 * Compared on a few hundred random parameter sets from a fixed-seed
 * xorshift64 generator: phase sequence, event times (1e-7 / omega_n), states
 * at the events and sampled states (1e-7 of the motion's range). Where the
 * rule's outcome is within the reference's error (a trough of v within
 * 1e-8 of zero, a slip ending with |v'| below 1e-4 of the natural scale,
 * |H| within 1e-8 of T_S), the comparison stops there and the case is
 * listed as grazing. Near the critical friction difference the first trough
 * of the bit speed is compared with ss_breakaway_trough, and the
 * classification on both sides (+-1e-6) with ss_cycle_analyse.
 */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "stickslip.h"

#define N_RANDOM 336 /* random parameter sets */
#define N_NEAR 96    /* near-critical parameter sets */
#define MAX_SEG 12   /* phases compared per case */
#define MAX_SAMPLES 128
#define NSUB 4       /* sub-intervals of a step searched for events */

static const double RTOL = 1e-12; /* reference integrator */
static const double TOL = 1e-7;   /* comparison, relative to natural scales */

/* ---- fixed-seed PRNG ---------------------------------------------------- */

static uint64_t rng = 0x2545F4914F6CDD1DULL;

static uint64_t xorshift64(void)
{
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    return rng;
}

static double urand(void) /* [0, 1) */
{
    return (double)(xorshift64() >> 11) * 0x1.0p-53;
}

static double uniform(double lo, double hi)
{
    return lo + (hi - lo) * urand();
}

static double loguniform(double lo, double hi)
{
    return exp(uniform(log(lo), log(hi)));
}

/* ---- the reference ------------------------------------------------------ */

typedef struct ref_model {
    double J, K, c, phi, TS, TK, a, b;
    double wn, tau; /* natural frequency and time scale */
    double X, V;    /* a priori amplitude scales of angle and speed (for the ambiguity tests) */
} ref_model;

typedef struct ref_seg {
    int phase;
    double t0, t1, x0, xd0; /* t1 = +INFINITY: no event before t_end */
} ref_seg;

typedef struct ref_run {
    ref_seg seg[MAX_SEG + 4];
    int nseg;
    const double *ts; /* sample times, ascending */
    int nts, next;    /* next sample to fill */
    double xs[MAX_SAMPLES], us[MAX_SAMPLES];
    double graze_t;   /* first instant where the rule's outcome is within the ODE error */
    const char *graze_why;
    int exceptions;   /* paper model: backward breakaways held by the acceleration rule */
    double xmin, xmax, umax; /* range of the motion */
} ref_run;

/* u' in slip direction s */
static double slip_accel(const ref_model *m, int s, double x, double u)
{
    return -(m->c * u + m->K * x + s * m->TK + m->b) / m->J;
}

/* quintic Hermite interpolation on [t0, t0 + h] from value, first and second
 * derivative at both ends; value and time derivative at s in [0, 1] */
typedef struct hermite {
    double p0, d0, e0, p1, d1, e1, h;
} hermite;

static void hermite_eval(const hermite *H, double s, double *val, double *der)
{
    double s2 = s * s, s3 = s2 * s, s4 = s3 * s, s5 = s4 * s, h = H->h;
    double h0 = 1.0 - 10.0 * s3 + 15.0 * s4 - 6.0 * s5;
    double h1 = s - 6.0 * s3 + 8.0 * s4 - 3.0 * s5;
    double h2 = 0.5 * (s2 - 3.0 * s3 + 3.0 * s4 - s5);
    double h3 = 10.0 * s3 - 15.0 * s4 + 6.0 * s5;
    double h4 = -4.0 * s3 + 7.0 * s4 - 3.0 * s5;
    double h5 = 0.5 * (s3 - 2.0 * s4 + s5);
    *val = H->p0 * h0 + h * H->d0 * h1 + h * h * H->e0 * h2 + H->p1 * h3 + h * H->d1 * h4 + h * h * H->e1 * h5;
    if (der) {
        double g0 = -30.0 * s2 + 60.0 * s3 - 30.0 * s4;
        double g1 = 1.0 - 18.0 * s2 + 32.0 * s3 - 15.0 * s4;
        double g2 = 0.5 * (2.0 * s - 9.0 * s2 + 12.0 * s3 - 5.0 * s4);
        double g4 = -12.0 * s2 + 28.0 * s3 - 15.0 * s4;
        double g5 = 0.5 * (3.0 * s2 - 8.0 * s3 + 5.0 * s4);
        *der = (H->p0 * g0 + h * H->d0 * g1 + h * h * H->e0 * g2 - H->p1 * g0 + h * H->d1 * g4 +
                h * h * H->e1 * g5) / h;
    }
}

typedef struct step_dense {
    double t0, h;
    hermite hx, hu; /* x and u = x' */
} step_dense;

static void make_dense(const ref_model *m, int s, double t0, double h, const double y0[2], const double y1[2],
                       step_dense *D)
{
    double a0 = slip_accel(m, s, y0[0], y0[1]), a1 = slip_accel(m, s, y1[0], y1[1]);
    /* u'' = -(c u' + K u) / J: the forcing is constant */
    double j0 = -(m->c * a0 + m->K * y0[1]) / m->J, j1 = -(m->c * a1 + m->K * y1[1]) / m->J;
    D->t0 = t0;
    D->h = h;
    hermite hx = {y0[0], y0[1], a0, y1[0], y1[1], a1, h};
    hermite hu = {y0[1], a0, j0, y1[1], a1, j1, h};
    D->hx = hx;
    D->hu = hu;
}

static void dense_state(const step_dense *D, double t, double *x, double *u, double *ud)
{
    double s = (t - D->t0) / D->h;
    if (s < 0.0)
        s = 0.0;
    if (s > 1.0)
        s = 1.0;
    hermite_eval(&D->hx, s, x, NULL);
    hermite_eval(&D->hu, s, u, ud);
}

/* g = sign (v) and g' along the dense output */
static void dense_g(const ref_model *m, const step_dense *D, int sign, double t, double *g, double *gd)
{
    double x, u, ud;
    dense_state(D, t, &x, &u, &ud);
    *g = sign * (u + m->phi);
    *gd = sign * ud;
}

/* One Dormand-Prince 5(4) step; returns the scaled error norm. */
static double dp5_step(const ref_model *m, int s, const double y[2], double h, double ynew[2])
{
    static const double a21 = 1.0 / 5.0;
    static const double a31 = 3.0 / 40.0, a32 = 9.0 / 40.0;
    static const double a41 = 44.0 / 45.0, a42 = -56.0 / 15.0, a43 = 32.0 / 9.0;
    static const double a51 = 19372.0 / 6561.0, a52 = -25360.0 / 2187.0, a53 = 64448.0 / 6561.0,
                        a54 = -212.0 / 729.0;
    static const double a61 = 9017.0 / 3168.0, a62 = -355.0 / 33.0, a63 = 46732.0 / 5247.0, a64 = 49.0 / 176.0,
                        a65 = -5103.0 / 18656.0;
    static const double b1 = 35.0 / 384.0, b3 = 500.0 / 1113.0, b4 = 125.0 / 192.0, b5 = -2187.0 / 6784.0,
                        b6 = 11.0 / 84.0;
    static const double e1 = 71.0 / 57600.0, e3 = -71.0 / 16695.0, e4 = 71.0 / 1920.0, e5 = -17253.0 / 339200.0,
                        e6 = 22.0 / 525.0, e7 = -1.0 / 40.0;
    double k[7][2], t[2];
#define RHS(i, Y)                                    \
    do {                                             \
        k[i][0] = (Y)[1];                            \
        k[i][1] = slip_accel(m, s, (Y)[0], (Y)[1]); \
    } while (0)
    RHS(0, y);
    for (int j = 0; j < 2; j++)
        t[j] = y[j] + h * a21 * k[0][j];
    RHS(1, t);
    for (int j = 0; j < 2; j++)
        t[j] = y[j] + h * (a31 * k[0][j] + a32 * k[1][j]);
    RHS(2, t);
    for (int j = 0; j < 2; j++)
        t[j] = y[j] + h * (a41 * k[0][j] + a42 * k[1][j] + a43 * k[2][j]);
    RHS(3, t);
    for (int j = 0; j < 2; j++)
        t[j] = y[j] + h * (a51 * k[0][j] + a52 * k[1][j] + a53 * k[2][j] + a54 * k[3][j]);
    RHS(4, t);
    for (int j = 0; j < 2; j++)
        t[j] = y[j] + h * (a61 * k[0][j] + a62 * k[1][j] + a63 * k[2][j] + a64 * k[3][j] + a65 * k[4][j]);
    RHS(5, t);
    for (int j = 0; j < 2; j++)
        ynew[j] = y[j] + h * (b1 * k[0][j] + b3 * k[2][j] + b4 * k[3][j] + b5 * k[4][j] + b6 * k[5][j]);
    RHS(6, ynew);
#undef RHS
    /* error control on the deviation from the slip equilibrium (the
     * integration is affine invariant, so x itself is integrated) */
    double xeq = -(s * m->TK + m->b) / m->K;
    double dev[2] = {fmax(fabs(y[0] - xeq), fabs(ynew[0] - xeq)), fmax(fabs(y[1]), fabs(ynew[1]))};
    double floor_[2] = {m->phi / m->wn, m->phi}, err = 0.0;
    for (int j = 0; j < 2; j++) {
        double ej = h * (e1 * k[0][j] + e3 * k[2][j] + e4 * k[3][j] + e5 * k[4][j] + e6 * k[5][j] + e7 * k[6][j]);
        double sc = RTOL * (floor_[j] + dev[j]);
        err += (ej / sc) * (ej / sc);
    }
    return sqrt(0.5 * err);
}

static void emit_samples(ref_run *R, double t_upto, int inclusive, const step_dense *D, int stick, double t0,
                         double x0, double phi)
{
    while (R->next < R->nts && (R->ts[R->next] < t_upto || (inclusive && R->ts[R->next] == t_upto))) {
        double t = R->ts[R->next], x, u, ud;
        if (stick) {
            x = x0 - phi * (t - t0);
            u = -phi;
        } else {
            dense_state(D, t, &x, &u, &ud);
        }
        R->xs[R->next] = x;
        R->us[R->next] = u;
        R->next++;
    }
}

static double bisect_root(const ref_model *m, const step_dense *D, int sign, double lo, double hi)
{
    /* g(lo) > 0 >= g(hi) */
    for (int it = 0; it < 200 && hi - lo > 4.0 * DBL_EPSILON * fmax(fabs(hi), DBL_MIN); it++) {
        double mid = 0.5 * (lo + hi), g, gd;
        dense_g(m, D, sign, mid, &g, &gd);
        if (g > 0.0)
            lo = mid;
        else
            hi = mid;
    }
    return 0.5 * (lo + hi);
}

static double bisect_trough(const ref_model *m, const step_dense *D, int sign, double lo, double hi)
{
    /* g'(lo) < 0 <= g'(hi) */
    for (int it = 0; it < 200 && hi - lo > 4.0 * DBL_EPSILON * fmax(fabs(hi), DBL_MIN); it++) {
        double mid = 0.5 * (lo + hi), g, gd;
        dense_g(m, D, sign, mid, &g, &gd);
        if (gd < 0.0)
            lo = mid;
        else
            hi = mid;
    }
    return 0.5 * (lo + hi);
}

/* Integrates a slip from (t0, x0, u0) until v = 0 or t_end. Returns 1 with
 * the event in *te, *xe, or 0 at t_end. If trough_only, does not stop at
 * v = 0 but at the first interior minimum of sign*v after a maximum, whose
 * value (of v) goes to *trough (the paper start's first trough). */
static int ref_slip(const ref_model *m, ref_run *R, int sign, double t0, double x0, double u0, double t_end,
                    double *te, double *xe, int trough_only, double *trough)
{
    double y[2] = {x0, u0}, t = t0, h = 1e-3 * m->tau, hmax = 0.25 * m->tau;
    int at_start = 1, seen_peak = 0;
    const double graze_g = 1e-8 * m->V;          /* trough this close to 0: ambiguous */
    const double graze_slope = 1e-4 * m->V / m->tau; /* crossing this flat: ambiguous */
    long steps = 0;
    while (t < t_end) {
        if (++steps > 50000000L) {
            fprintf(stderr, "reference: too many steps\n");
            abort();
        }
        double hh = fmin(h, hmax), ynew[2];
        int last = 0;
        if (t + hh >= t_end) {
            hh = t_end - t;
            last = 1;
        }
        double err = dp5_step(m, sign, y, hh, ynew);
        if (!(err <= 1.0)) {
            h = hh * fmax(0.2, 0.9 * pow(err, -0.2));
            continue;
        }
        step_dense D;
        make_dense(m, sign, t, hh, y, ynew, &D);
        /* search the step for the end of the slip */
        double ta = t, ga, gda;
        dense_g(m, &D, sign, ta, &ga, &gda);
        if (at_start)
            ga = fmax(ga, 0.0); /* v = 0 exactly at the phase start: not an event */
        for (int k = 1; k <= NSUB; k++) {
            double tb = (k == NSUB) ? t + hh : t + hh * k / NSUB, gb, gdb;
            dense_g(m, &D, sign, tb, &gb, &gdb);
            if (trough_only) {
                if (gda > 0.0 && gdb <= 0.0)
                    seen_peak = 1;
                if (seen_peak && gda < 0.0 && gdb >= 0.0) {
                    double tm = bisect_trough(m, &D, sign, ta, tb), gm, gdm;
                    dense_g(m, &D, sign, tm, &gm, &gdm);
                    *trough = sign * gm;
                    *te = tm;
                    return 1;
                }
            } else {
                double troot = NAN;
                if (gb <= 0.0 && (ga > 0.0 || (at_start && ta == t0))) {
                    troot = bisect_root(m, &D, sign, ta, tb);
                } else if (gda < 0.0 && gdb > 0.0 && !(at_start && k == 1)) {
                    /* (not in the first quarter step of a phase: v = 0
                     * there with v' = 0 up to rounding when T_S = T_K) */
                    double tm = bisect_trough(m, &D, sign, ta, tb), gm, gdm;
                    dense_g(m, &D, sign, tm, &gm, &gdm);
                    if (fabs(gm) < graze_g && tm < R->graze_t) {
                        R->graze_t = tm;
                        R->graze_why = "trough of the bit speed at zero";
                    }
                    if (gm <= 0.0)
                        troot = bisect_root(m, &D, sign, ta, tm);
                }
                if (!isnan(troot)) {
                    double x, u, ud;
                    dense_state(&D, troot, &x, &u, &ud);
                    if (fabs(ud) < graze_slope && troot < R->graze_t) {
                        R->graze_t = troot;
                        R->graze_why = "tangential end of slip";
                    }
                    emit_samples(R, troot, 1, &D, 0, 0.0, 0.0, 0.0);
                    *te = troot;
                    *xe = x;
                    return 1;
                }
            }
            ta = tb;
            ga = gb;
            gda = gdb;
        }
        at_start = 0;
        R->xmin = fmin(R->xmin, fmin(y[0], ynew[0]));
        R->xmax = fmax(R->xmax, fmax(y[0], ynew[0]));
        R->umax = fmax(R->umax, fmax(fabs(y[1]), fabs(ynew[1])));
        if (!trough_only)
            emit_samples(R, t + hh, 1, &D, 0, 0.0, 0.0, 0.0);
        t = last ? t_end : t + hh;
        y[0] = ynew[0];
        y[1] = ynew[1];
        h = hh * fmin(5.0, fmax(0.2, 0.9 * pow(fmax(err, 1e-300), -0.2)));
    }
    return 0;
}

/* The rule at v = 0, relative angle x: +1, -1 or 0 (stick). exact: x is
 * an input, not integrated (no ambiguity from the ODE error). */
static int ref_decide(const ref_model *m, ref_run *R, double t, double x, int exact)
{
    double H = -m->K * x + m->a;
    double Tscale = m->K * m->X;
    if (!exact && (fabs(H - m->TS) < 1e-8 * Tscale || fabs(H + m->TS) < 1e-8 * Tscale) && t < R->graze_t) {
        R->graze_t = t;
        R->graze_why = "|H| = T_S at rest";
    }
    if (H > m->TS)
        return +1;
    if (H < -m->TS) {
        /* acceleration of a backward slip from rest */
        double acc = (-m->K * x + m->c * m->phi - m->b + m->TK) / m->J;
        if (!exact && fabs(acc) < 1e-9 * m->V / m->tau && t < R->graze_t) {
            R->graze_t = t;
            R->graze_why = "zero acceleration of a backward breakaway";
        }
        if (acc < 0.0)
            return -1;
        R->exceptions++;
    }
    return 0;
}

static void ref_push(ref_run *R, int phase, double t0, double x0, double xd0)
{
    ref_seg *s = &R->seg[R->nseg++];
    s->phase = phase;
    s->t0 = t0;
    s->x0 = x0;
    s->xd0 = xd0;
    s->t1 = INFINITY;
}

/* Runs the reference from a start until t_end (or MAX_SEG + 3 phases). */
static void ref_solve(const ref_model *m, int kind, double theta_rel, double bit_speed, double t_end,
                      ref_run *R)
{
    double phi = m->phi, t = 0.0, x, u;
    int phase;
    R->nseg = 0;
    R->next = 0;
    R->graze_t = INFINITY;
    R->exceptions = 0;
    R->xmin = INFINITY;
    R->xmax = -INFINITY;
    R->umax = phi;
    if (kind == SS_START_PAPER) {
        phase = +1;
        x = (m->a - m->TS) / m->K;
        u = -phi;
    } else {
        x = (kind == SS_START_REST) ? 0.0 : theta_rel;
        double v = (kind == SS_START_REST) ? 0.0 : bit_speed;
        u = v - phi;
        phase = v > 0.0 ? 1 : v < 0.0 ? -1 : ref_decide(m, R, 0.0, x, 1);
        if (v == 0.0)
            u = -phi;
    }
    while (R->nseg < MAX_SEG + 3) {
        ref_push(R, phase, t, x, u);
        R->xmin = fmin(R->xmin, x);
        R->xmax = fmax(R->xmax, x);
        ref_seg *s = &R->seg[R->nseg - 1];
        if (phase == 0) {
            double H = -m->K * x + m->a;
            double t1 = t + fmax((m->TS - H) / (m->K * phi), 0.0);
            if (t1 >= t_end) {
                emit_samples(R, t_end, 1, NULL, 1, t, x, phi);
                R->xmin = fmin(R->xmin, x - phi * (t_end - t));
                return;
            }
            emit_samples(R, t1, 0, NULL, 1, t, x, phi);
            s->t1 = t1;
            t = t1;
            x = (m->a - m->TS) / m->K; /* H = T_S */
            u = -phi;
            phase = +1;
        } else {
            double te, xe, dummy;
            if (!ref_slip(m, R, phase, t, x, u, t_end, &te, &xe, 0, &dummy))
                return;
            s->t1 = te;
            t = te;
            x = xe;
            u = -phi;
            phase = ref_decide(m, R, te, xe, 0);
        }
    }
}

/* The first trough of the bit speed after the paper start, by the reference. */
static double ref_trough(const ref_model *m)
{
    ref_run R;
    memset(&R, 0, sizeof R);
    R.graze_t = INFINITY;
    double te, xe, trough = NAN;
    if (!ref_slip(m, &R, +1, 0.0, (m->a - m->TS) / m->K, -m->phi, 1e3 * m->tau, &te, &xe, 1, &trough))
        return INFINITY;
    return trough;
}

static ref_model ref_setup(const ss_system *sys, double x_start)
{
    const ss_damping_model *mod = sys->model ? sys->model : &ss_damping_paper;
    ref_model m;
    m.J = sys->inertia;
    m.K = sys->stiffness;
    m.c = sys->damping;
    m.phi = sys->table_speed;
    m.TS = sys->static_torque;
    m.TK = sys->kinetic_torque;
    m.a = mod->hold_offset * m.c * m.phi;
    m.b = mod->slip_offset * m.c * m.phi;
    m.wn = sqrt(m.K / m.J);
    double xi = m.c / (2.0 * sqrt(m.K * m.J));
    m.tau = fmax(1.0, 2.0 * xi) / m.wn;
    double xeq = -(m.TK + m.b) / m.K;
    m.X = m.phi / m.wn + (m.TS - m.TK + 2.0 * m.c * m.phi) / m.K + (isnan(x_start) ? 0.0 : fabs(x_start - xeq));
    m.V = m.phi + m.wn * m.X;
    return m;
}

/* ---- the comparison ----------------------------------------------------- */

/* CHECK_CLOSE with the case's label and the phase or sample index */
#define CLOSE(label, idx, what, got, want, tol)                                                           \
    do {                                                                                                 \
        double g_ = (got), w_ = (want), t_ = (tol);                                                      \
        CHECK(fabs(g_ - w_) <= t_, "%s [%d]: %s: got %.17g, want %.17g (tol %.3g, off %.3g)", label, idx, \
              what, g_, w_, t_, fabs(g_ - w_));                                                          \
    } while (0)

typedef struct stats {
    int cases, regime[4], models[3], starts[3];
    int steady, stick_slip_cases, backward_cases, backward_phases, exceptions, grazing;
    int near_full, near_trough_only, near_sides, failed_cases;
    long events, samples;
    double max_dt, max_dx, max_dv, max_sx, max_sv, max_trough;
} stats;

static stats S;

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* A case with failed checks: named with the library's damping regime. */
static void note_failed(const char *label, const ss_solver *s, int failures_before)
{
    static const char *const names[] = {"underdamped", "critical", "overdamped"};
    S.failed_cases++;
    printf("  FAILED %s: %d checks; library regime %s, omega_n^2 - sigma^2 = %.3g\n", label,
           check_failures - failures_before, names[s->regime], s->delta);
}

static int count_before(const ss_segment *seg, int n, double t)
{
    int k = 0;
    while (k < n && seg[k].t0 < t)
        k++;
    return k;
}

/* Runs the library and the reference on one case and compares them.
 * Returns 1 if the comparison ran in full (no graze). */
static int compare_case(const ss_system *sys, int kind, double theta_rel, double bit_speed, const char *label)
{
    ss_error err;
    ss_solver s;
    ss_start start = {kind, theta_rel, bit_speed};
    int failures_before = check_failures;
    int st = ss_solver_init(&s, sys, &start, &err);
    CHECK(st == SS_OK, "%s: init: %s", label, err.message);
    if (st)
        return 0;
    ss_segment seg[MAX_SEG];
    int n = 0, steady = 0;
    while (n < MAX_SEG) {
        st = ss_solver_step(&s, &seg[n], &err);
        CHECK(st >= 0, "%s: step %d: %s", label, n, err.message);
        if (st < 0) {
            note_failed(label, &s, failures_before);
            return 0;
        }
        n++;
        if (st == SS_STEADY_SLIDING) {
            steady = 1;
            break;
        }
    }
    ref_model m = ref_setup(sys, kind == SS_START_STATE ? theta_rel : NAN);
    double t_end = steady ? seg[n - 1].t0 + 30.0 * m.tau : seg[n - 1].t0 + 0.5 * (seg[n - 1].t1 - seg[n - 1].t0);

    /* sample times: a grid and three instants inside each phase */
    double ts[MAX_SAMPLES];
    int nts = 0;
    for (int k = 0; k < 40; k++)
        ts[nts++] = t_end * (k + 0.5) / 40.0;
    for (int i = 0; i < n; i++) {
        double a = seg[i].t0, b = fmin(seg[i].t1, t_end);
        for (int k = 1; k <= 3; k++)
            ts[nts++] = a + (b - a) * k / 4.0;
    }
    qsort(ts, (size_t)nts, sizeof ts[0], cmp_double);

    static ref_run R;
    R.ts = ts;
    R.nts = nts;
    ref_solve(&m, kind, theta_rel, bit_speed, t_end, &R);

    /* statistics */
    S.cases++;
    S.regime[s.regime]++;
    S.starts[kind]++;
    int back = 0;
    for (int i = 0; i < n; i++)
        back += seg[i].phase == SS_PHASE_SLIP_BACKWARD;
    S.backward_phases += back;
    S.backward_cases += back > 0;
    S.steady += steady;
    for (int i = 0; i < n; i++)
        if (seg[i].phase == SS_PHASE_STICK) {
            S.stick_slip_cases++;
            break;
        }
    S.exceptions += R.exceptions;

    double tg = R.graze_t;
    int full = isinf(tg);
    if (!full) {
        S.grazing++;
        printf("  %s: compared up to t = %.6g (%s; %d of %d library phases before it)\n", label, tg, R.graze_why,
               count_before(seg, n, tg), n);
    }
    /* comparison scales: the range of the motion */
    double X = m.phi / m.wn + (R.xmax - R.xmin), V = m.phi + R.umax;
    double tol_t = TOL / m.wn, tol_v = TOL * V; /* 1e-7 of 1/omega_n */
    double cmax_dt = 0.0, cmax_dx = 0.0, cmax_dv = 0.0, cmax_sx = 0.0, cmax_sv = 0.0;
#define TOL_X(x) (TOL * X + 1e-14 * fabs(x))

    /* phases: the library's, up to t_end, against the reference's */
    int nl = n, nr = R.nseg;
    if (full) {
        CHECK(nl == nr, "%s: %d phases, reference %d (steady %d)", label, nl, nr, steady);
    }
    int nc = nl < nr ? nl : nr;
    for (int i = 0; i < nc; i++) {
        const ss_segment *L = &seg[i];
        const ref_seg *F = &R.seg[i];
        if (F->t0 > tg - 10.0 * tol_t)
            break;
        double tt = tol_t + 1e-13 * fabs(L->t0);
        CHECK(L->phase == F->phase, "%s: phase %d is %s, reference %s", label, i, ss_phase_name(L->phase),
              ss_phase_name(F->phase));
        CLOSE(label, i, "event time", L->t0, F->t0, tt);
        CLOSE(label, i, "theta_rel at event", L->x0, F->x0, TOL_X(F->x0));
        CLOSE(label, i, "omega_rel at event", L->xdot0, F->xd0, tol_v);
        if (i > 0) {
            S.events++;
            cmax_dt = fmax(cmax_dt, fabs(L->t0 - F->t0) * m.wn);
            cmax_dx = fmax(cmax_dx, fabs(L->x0 - F->x0) / X);
            cmax_dv = fmax(cmax_dv, fabs(L->xdot0 - F->xd0) / V);
        }
        if (i == nc - 1 && full) {
            /* the last phase: neither ends before t_end */
            double lt1 = L->t1 >= t_end ? INFINITY : L->t1;
            CHECK(lt1 == F->t1 || fabs(lt1 - F->t1) <= tt, "%s: last phase ends at %.17g, reference %.17g", label,
                  L->t1, F->t1);
        } else if (F->t1 < tg - 10.0 * tol_t) {
            CLOSE(label, i, "phase end", L->t1, F->t1, tol_t + 1e-13 * fabs(L->t1));
            if (i + 1 < nr)
                CLOSE(label, i, "theta_rel at phase end (x1)", L->x1, R.seg[i + 1].x0, TOL_X(L->x1));
        }
    }
    if (full && nl != nr) {
        for (int i = 0; i < (nl > nr ? nl : nr); i++)
            fprintf(stderr, "   %2d lib %s [%.10g, %.10g] ref %s [%.10g, %.10g]\n", i,
                    i < nl ? ss_phase_name(seg[i].phase) : "-", i < nl ? seg[i].t0 : NAN, i < nl ? seg[i].t1 : NAN,
                    i < nr ? ss_phase_name(R.seg[i].phase) : "-", i < nr ? R.seg[i].t0 : NAN,
                    i < nr ? R.seg[i].t1 : NAN);
    }

    /* sampled states */
    CHECK(R.next == nts || !full, "%s: reference filled %d of %d samples", label, R.next, nts);
    for (int k = 0; k < R.next; k++) {
        double t = ts[k];
        if (t > tg - 10.0 * tol_t)
            break;
        int i = 0;
        while (i < n - 1 && t > seg[i].t1)
            i++;
        ss_sample out;
        ss_segment_sample(&s, &seg[i], t, &out);
        CLOSE(label, k, "sampled theta_rel", out.theta_rel, R.xs[k], TOL_X(R.xs[k]));
        CLOSE(label, k, "sampled omega_rel", out.omega_rel, R.us[k], tol_v);
        CHECK_CLOSE(out.bit_speed, out.omega_rel + m.phi, 1e-15 * V, "bit speed = omega_rel + phi");
        S.samples++;
        cmax_sx = fmax(cmax_sx, fabs(out.theta_rel - R.xs[k]) / X);
        cmax_sv = fmax(cmax_sv, fabs(out.omega_rel - R.us[k]) / V);
    }
    if (check_failures == failures_before) {
        S.max_dt = fmax(S.max_dt, cmax_dt);
        S.max_dx = fmax(S.max_dx, cmax_dx);
        S.max_dv = fmax(S.max_dv, cmax_dv);
        S.max_sx = fmax(S.max_sx, cmax_sx);
        S.max_sv = fmax(S.max_sv, cmax_sv);
    } else {
        note_failed(label, &s, failures_before);
    }
    return full;
}

/* ---- random cases ------------------------------------------------------- */

static const ss_damping_model *const MODELS[3] = {&ss_damping_paper, &ss_damping_viscous_bit,
                                                  &ss_damping_kelvin_voigt};

static ss_system random_system(int xi_kind, int no_degenerate, double *xi_out)
{
    ss_system sys;
    sys.inertia = loguniform(1e-2, 1e3);
    sys.stiffness = loguniform(1e-1, 1e4);
    sys.table_speed = loguniform(0.1, 40.0);
    double xi;
    switch (xi_kind) {
    case 0:
        xi = 0.0;
        break;
    case 1:
        xi = urand() < 0.3 ? loguniform(1e-3, 0.05) : uniform(0.05, 0.98);
        break;
    case 2:
        xi = 1.0;
        break;
    default:
        xi = uniform(1.0, 5.0);
        break;
    }
    sys.damping = (xi == 1.0) ? 2.0 * sqrt(sys.stiffness * sys.inertia) : 2.0 * xi * sqrt(sys.stiffness * sys.inertia);
    int mi = (int)(urand() * 3.0);
    sys.model = MODELS[mi];
    S.models[mi]++;
    double wn = sqrt(sys.stiffness / sys.inertia);
    double T0 = sys.stiffness * sys.table_speed / wn; /* spring torque of a twist phi / omega_n */
    sys.kinetic_torque = urand() < 0.2 ? 0.0 : T0 * loguniform(1e-2, 1e2);
    double delta = urand() < 0.1 ? 0.0 : T0 * loguniform(1e-3, 1e2);
    if (xi == 0.0 && no_degenerate) {
        /* xi = 0 with T_S = T_K is the critical point itself (every trough
         * touches zero), and xi = 0 with T_K = 0 puts every rest point on
         * |H| = T_S: both are ties decided by rounding, left to
         * test_closed_forms */
        if (sys.kinetic_torque == 0.0)
            sys.kinetic_torque = T0 * loguniform(1e-2, 1e2);
        if (delta == 0.0)
            delta = T0 * loguniform(1e-3, 1e2);
    }
    sys.static_torque = sys.kinetic_torque + delta;
    *xi_out = xi;
    return sys;
}

static void random_cases(int *per_xi)
{
    for (int c = 0; c < N_RANDOM; c++) {
        int xi_kind = c % 8 == 0 ? 0 : c % 8 == 1 ? 2 : c % 8 < 6 ? 1 : 3; /* 1/8, 1/8, 4/8, 2/8 */
        double xi;
        ss_system sys = random_system(xi_kind, 1, &xi);
        per_xi[xi_kind]++;
        double r = urand();
        int kind;
        double x0 = 0.0, v0 = 0.0;
        const ss_damping_model *mod = sys.model;
        double a = mod->hold_offset * sys.damping * sys.table_speed;
        double T0 = sys.stiffness * sys.table_speed / sqrt(sys.stiffness / sys.inertia);
        if (r < 0.55) {
            kind = SS_START_PAPER;
        } else if (r < 0.65) {
            kind = SS_START_REST;
        } else {
            /* a large positive twist: H = -K x + a well below -T_S */
            kind = SS_START_STATE;
            x0 = (a + sys.static_torque + T0 * loguniform(0.1, 30.0)) / sys.stiffness;
            double q = urand();
            v0 = q < 0.2 ? 0.0 : sys.table_speed * uniform(-0.5, 0.3);
        }
        char label[96];
        snprintf(label, sizeof label, "case %d (%s, xi %.3g, start %d)", c, mod->name, xi, kind);
        compare_case(&sys, kind, x0, v0, label);
    }
}

/* ---- near-critical cases ------------------------------------------------ */

static void near_critical_cases(void)
{
    ss_error err;
    for (int c = 0; c < N_NEAR; c++) {
        double xi;
        ss_system sys = random_system(1, 1, &xi);
        double dc;
        int st = ss_critical_torque_difference(&sys, &dc, &err);
        CHECK(st == SS_OK && isfinite(dc) && dc > 0.0, "near %d: critical difference %g (%s)", c, dc,
              st ? err.message : "");
        if (st || !(dc > 0.0) || !isfinite(dc))
            continue;
        /* the reference's trough at the critical value itself is zero */
        sys.static_torque = sys.kinetic_torque + dc;
        ref_model m0 = ref_setup(&sys, NAN);
        double tr0 = ref_trough(&m0);
        CHECK_CLOSE(tr0, 0.0, 1e-8 * m0.V, "reference trough at the critical difference");
        /* both sides, +-1e-6 relative: the library's classification, and the
         * reference's trough sign when it is well above the ODE error */
        for (int side = -1; side <= 1; side += 2) {
            double d = dc * (1.0 + side * 1e-6);
            sys.static_torque = sys.kinetic_torque + d;
            ss_cycle cy;
            st = ss_cycle_analyse(&sys, 0, &cy, &err);
            CHECK(st == SS_OK && cy.stick_slip == (side > 0), "near %d: critical %+g: stick_slip %d", c,
                  side * 1e-6, cy.stick_slip);
            double tl = ss_breakaway_trough(&sys, d);
            CHECK(side > 0 ? tl <= 0.0 : tl > 0.0, "near %d: critical %+g: library trough %g", c, side * 1e-6, tl);
            m0 = ref_setup(&sys, NAN);
            double tr = ref_trough(&m0);
            if (fabs(tl) > 1e-9 * m0.V) {
                CHECK(side > 0 ? tr <= 0.0 : tr > 0.0, "near %d: critical %+g: reference trough %g", c,
                      side * 1e-6, tr);
                S.near_sides++;
            }
        }

        /* a few percent off critical, on either side */
        double rel = (c % 2 ? 1.0 : -1.0) * loguniform(1e-3, 5e-2);
        double delta = dc * (1.0 + rel);
        sys.static_torque = sys.kinetic_torque + delta;
        ref_model m = ref_setup(&sys, NAN);
        double tr_ref = ref_trough(&m), tr_lib = ss_breakaway_trough(&sys, delta);
        CHECK_CLOSE(tr_lib, tr_ref, 1e-8 * m.V, "first trough of the bit speed");
        S.max_trough = fmax(S.max_trough, fabs(tr_lib - tr_ref) / m.V);
        CHECK((tr_lib <= 0.0) == (rel > 0.0), "near %d: trough %g on the wrong side (rel %g)", c, tr_lib, rel);
        ss_cycle cy;
        st = ss_cycle_analyse(&sys, 0, &cy, &err);
        CHECK(st == SS_OK && cy.stick_slip == (rel > 0.0), "near %d: stick_slip %d at rel %g", c, cy.stick_slip,
              rel);
        char label[96];
        snprintf(label, sizeof label, "near %d (%s, xi %.3g, rel %+.3g)", c, sys.model->name, xi, rel);
        if (fabs(tr_ref) > 1e-7 * m.V) {
            if (compare_case(&sys, SS_START_PAPER, 0.0, 0.0, label))
                S.near_full++;
        } else {
            S.near_trough_only++;
        }
    }
}

int main(void)
{
    int per_xi[4] = {0, 0, 0, 0};
    random_cases(per_xi);
    stats random_stats = S;
    near_critical_cases();

    printf("random cases: %d (xi = 0: %d, 0 < xi < 1: %d, xi = 1: %d, xi > 1: %d)\n", N_RANDOM, per_xi[0],
           per_xi[1], per_xi[2], per_xi[3]);
    printf("  library regime: underdamped %d, critical %d, overdamped %d (all compared cases)\n", S.regime[0],
           S.regime[1], S.regime[2]);
    printf("  models: paper %d, viscous-bit %d, kelvin-voigt %d; starts: paper %d, rest %d, state %d\n",
           S.models[0], S.models[1], S.models[2], S.starts[0], S.starts[1], S.starts[2]);
    printf("  with a stick: %d, ending in steady sliding: %d, grazing (compared up to the graze): %d\n",
           S.stick_slip_cases, S.steady, S.grazing);
    printf("  backward slip: %d cases in the random set (%d in all), %d phases; paper-model held backward "
           "breakaways: %d\n",
           random_stats.backward_cases, S.backward_cases, S.backward_phases, S.exceptions);
    printf("near-critical cases: %d (full comparison %d, trough only %d; +-1e-6 sides resolved by the "
           "reference %d)\n",
           N_NEAR, S.near_full, S.near_trough_only, S.near_sides);
    printf("events compared %ld, samples %ld; cases with failed checks: %d\n", S.events, S.samples,
           S.failed_cases);
    printf("max error / scale (cases without failures): event t %.2g, x %.2g, x' %.2g; samples x %.2g, x' %.2g; trough %.2g\n", S.max_dt,
           S.max_dx, S.max_dv, S.max_sx, S.max_sv, S.max_trough);
    CHECK(random_stats.backward_cases >= 20, "only %d random cases with a backward slip", random_stats.backward_cases);
    CHECK(S.regime[1] > 0, "no case solved in the critical regime");
    CHECK(S.stick_slip_cases >= 50, "only %d cases with a stick", S.stick_slip_cases);
    CHECK(S.grazing <= 5, "%d grazing cases", S.grazing);
    return check_report("test_vs_ode");
}
