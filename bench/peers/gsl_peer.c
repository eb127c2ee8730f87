/*
 * gsl_peer: the map as a researcher would write it with GSL odeiv2.
 *
 * The first slip, J x'' + c x' + K x + T_K = 0 from the breakaway state, is
 * integrated with an adaptive explicit Runge-Kutta stepper (default rk8pd,
 * Prince-Dormand 8(9); --method rkf45 or rkck for others) under the standard
 * step-size control gsl_odeiv2_control_y_new(atol, rtol).
 * gsl_odeiv2_evolve_apply advances one accepted step at a time up to the
 * horizon (peer_common.h). --hmax H caps the step (the end time of each
 * evolve_apply call is at most H ahead); by default there is no cap, as a
 * user would leave it. The stepper, control and evolve objects are
 * allocated once and reset per cell, as GSL intends. Events inside a step
 * are located on the step length from the saved state at the step's start
 * (one stepper call per trial), to 1e-12 s.
 *
 * --mode naive (step-end sign test): after each step the bit speed
 * v = x' + phi is tested; a change from v > 0 to v <= 0 ends the slip,
 * located by bisection.
 * Tolerances a careful user would pick: rtol 1e-10, atol 1e-12 (x is about
 * 30 rad and x' about phi, 4 to 17 rad/s, so rtol governs). Known weakness,
 * kept on purpose because it is the usual way: a step-end sign test cannot
 * see v dipping below zero and back within one step.
 *
 * --mode fair (the default; cannot miss a stick, peer_common.h): after each
 * step the sign of the acceleration a = x'' is tested too; a change from
 * a < 0 to a >= 0 is a trough of v inside the step, located on the sign of
 * a. v > 0 there: no stick-slip, stop; v <= 0: stick-slip, the zero of v is
 * located between the step's start and the trough. Both are bracketed
 * zeros, refined by the Illinois variant of regula falsi on the step
 * length (stepper calls), which needs a few calls where bisection needs 38:
 * the strongest peer is the fair one. Every step is capped at pi/omega_d
 * (peer_max_step), so that it holds at most one zero of a. Default
 * tolerances rtol 1e-6, atol 1e-8: the loosest (in decades, atol =
 * rtol / 100) at which the peer meets the benchmark's equal-accuracy
 * criterion (README.md; tolscan.sh).
 */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <stdio.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include <gsl/gsl_version.h>

#include "peer_common.h"

typedef struct gsl_peer {
    const peer_case *pc;  /* the cell being integrated (for the RHS) */
    double hmax;          /* step cap, s (0: none) */
    int fair;             /* 1: --mode fair (trough test on the acceleration) */
    gsl_odeiv2_system sys;
    gsl_odeiv2_step *step;
    gsl_odeiv2_control *control;
    gsl_odeiv2_evolve *evolve;
    long rhs_calls;
} gsl_peer;

/* y = (x, x'): slip equation of the paper's reading. */
static int rhs(double t, const double y[], double dydt[], void *params)
{
    (void)t;
    gsl_peer *g = params;
    g->rhs_calls++;
    dydt[0] = y[1];
    dydt[1] = -(PEER_C * y[1] + PEER_K * y[0] + g->pc->tk) / PEER_J;
    return GSL_SUCCESS;
}

static double accel(const peer_case *pc, const double y[2])
{
    return -(PEER_C * y[1] + PEER_K * y[0] + pc->tk) / PEER_J;
}

/* Past the end of the slip: v <= 0. */
static int speed_past(const peer_case *pc, const double y[2])
{
    return y[1] + pc->phi <= 0.0;
}

/* Past a trough of v: a >= 0 (while a < 0 before it). */
static int accel_past(const peer_case *pc, const double y[2])
{
    return accel(pc, y) >= 0.0;
}

/* Bisection on the step length from (t, y): past(state after lo) is false,
 * past(state after hi) true. Narrows [lo, hi] to 1e-12 s (one stepper call
 * per trial) and returns hi, with the state there in y_hi (which holds the
 * state after hi on entry). The naive mode's event location. */
static double bisect_step(gsl_peer *g, double t, const double y[2], double lo, double hi, double y_hi[2],
                          int (*past)(const peer_case *, const double[2]))
{
    while (hi - lo > 1e-12) {
        double mid = 0.5 * (lo + hi), y_mid[2] = {y[0], y[1]}, yerr[2];
        gsl_odeiv2_step_apply(g->step, t, mid, y_mid, yerr, NULL, NULL, &g->sys);
        if (past(g->pc, y_mid))
            hi = mid, y_hi[0] = y_mid[0], y_hi[1] = y_mid[1];
        else
            lo = mid;
    }
    return hi;
}

/* The fair mode's event location: the Illinois variant of regula falsi on
 * the step length from (t, y), for a zero of f (the bit speed or the
 * acceleration) bracketed by [0, hi] (f(0) = f0 and f(hi) = f_hi of
 * opposite signs, the state after hi in y_hi on entry). f is smooth in the
 * step length (a polynomial of the stepper), so the iteration converges in a
 * few stepper calls where bisection needs 38; it stops when the bracket or
 * the last correction is below 1e-12 s. Returns a step length h at which
 * past(state after h) holds, with that state in y_hi. */
static double illinois_step(gsl_peer *g, double t, const double y[2], double f0, double hi, double f_hi,
                            double y_hi[2], double (*f)(const peer_case *, const double[2]),
                            int (*past)(const peer_case *, const double[2]))
{
    double lo = 0.0, f_lo = f0, prev = hi;
    int side = 0; /* which end moved last: -1 lo, +1 hi */
    for (int it = 0; it < 100 && hi - lo > 1e-12; it++) {
        double mid = hi - f_hi * (hi - lo) / (f_hi - f_lo);
        if (!(mid > lo && mid < hi))
            mid = 0.5 * (lo + hi);
        double y_mid[2] = {y[0], y[1]}, yerr[2];
        gsl_odeiv2_step_apply(g->step, t, mid, y_mid, yerr, NULL, NULL, &g->sys);
        double f_mid = f(g->pc, y_mid);
        int moved_hi = past(g->pc, y_mid);
        if (moved_hi) {
            hi = mid, f_hi = f_mid, y_hi[0] = y_mid[0], y_hi[1] = y_mid[1];
            if (side == 1)
                f_lo *= 0.5;
            side = 1;
        } else {
            lo = mid, f_lo = f_mid;
            if (side == -1)
                f_hi *= 0.5;
            side = -1;
        }
        if (fabs(mid - prev) < 1e-12)
            break;
        prev = mid;
    }
    return hi;
}

static double speed(const peer_case *pc, const double y[2])
{
    return y[1] + pc->phi;
}

static int classify(void *ctx, const peer_case *pc, peer_result *r)
{
    gsl_peer *g = ctx;
    g->pc = pc;
    g->rhs_calls = 0;
    gsl_odeiv2_evolve_reset(g->evolve);
    gsl_odeiv2_step_reset(g->step);
    double t = 0.0, h = 1e-3;
    double y[2] = {pc->x0, -pc->phi};
    double v = 0.0; /* exactly 0 at the breakaway; rises at once */
    double a = accel(pc, y); /* > 0 at the breakaway */
    double cap = g->fair ? peer_max_step() : 0.0;
    if (g->hmax > 0.0)
        cap = cap > 0.0 ? fmin(cap, g->hmax) : g->hmax;
    long steps = 0;
    r->stick_slip = 0;
    r->period = NAN;
    while (t < pc->t_end) {
        double t_prev = t, y_prev[2] = {y[0], y[1]}, v_prev = v, a_prev = a;
        double t_to = cap > 0.0 ? fmin(t + cap, pc->t_end) : pc->t_end;
        int st = gsl_odeiv2_evolve_apply(g->evolve, g->control, g->step, &g->sys, &t, t_to, &h, y);
        if (st != GSL_SUCCESS) {
            fprintf(stderr, "gsl_peer: evolve_apply: %s\n", gsl_strerror(st));
            return 1;
        }
        steps++;
        v = y[1] + pc->phi;
        a = accel(pc, y);
        double y_end[2] = {y[0], y[1]};
        if (!g->fair) {
            if (v_prev > 0.0 && v <= 0.0) {
                double h1 = bisect_step(g, t_prev, y_prev, 0.0, t - t_prev, y_end, speed_past);
                r->stick_slip = 1;
                r->period = peer_period(pc, t_prev + h1, y_end[0]);
                break;
            }
            continue;
        }
        double h_end = -1.0, v_end = v;
        if (a_prev < 0.0 && a >= 0.0) {
            /* A trough of v inside the step: its speed decides. */
            double h_tr = illinois_step(g, t_prev, y_prev, a_prev, t - t_prev, a, y_end, accel, accel_past);
            v_end = speed(pc, y_end);
            if (v_end > 0.0)
                break; /* the first trough stays above zero: no stick-slip */
            h_end = h_tr; /* v falls through zero before the trough */
        } else if (v_prev > 0.0 && v <= 0.0) {
            h_end = t - t_prev;
        }
        if (h_end > 0.0) {
            double h1 = illinois_step(g, t_prev, y_prev, v_prev, h_end, v_end, y_end, speed, speed_past);
            r->stick_slip = 1;
            r->period = peer_period(pc, t_prev + h1, y_end[0]);
            break;
        }
    }
    r->work = steps;
    return 0;
}

int main(int argc, char **argv)
{
    peer_options o;
    int st = peer_options_parse(argc, argv, &o, "gsl_peer");
    if (st)
        return st == 1 ? 0 : 2;
    const char *name = o.method ? o.method : "rk8pd";
    const gsl_odeiv2_step_type *type = !strcmp(name, "rk8pd")   ? gsl_odeiv2_step_rk8pd
                                       : !strcmp(name, "rkf45") ? gsl_odeiv2_step_rkf45
                                       : !strcmp(name, "rkck")  ? gsl_odeiv2_step_rkck
                                                                : NULL;
    if (!type) {
        fprintf(stderr, "gsl_peer: unknown --method %s (rk8pd, rkf45, rkck)\n", name);
        return 2;
    }
    peer_default_tolerances(&o, 1e-10, 1e-12, 1e-6, 1e-8);
    gsl_set_error_handler_off(); /* report through return codes instead of abort() */
    gsl_peer g;
    memset(&g, 0, sizeof g);
    g.sys.function = rhs;
    g.sys.jacobian = NULL; /* explicit steppers need none */
    g.sys.dimension = 2;
    g.sys.params = &g;
    g.hmax = o.hmax;
    g.fair = o.fair;
    g.step = gsl_odeiv2_step_alloc(type, 2);
    g.control = gsl_odeiv2_control_y_new(o.atol, o.rtol);
    g.evolve = gsl_odeiv2_evolve_alloc(2);
    if (!g.step || !g.control || !g.evolve) {
        fprintf(stderr, "gsl_peer: out of memory\n");
        return 1;
    }
    char hmax_text[32] = "";
    if (o.hmax > 0.0)
        snprintf(hmax_text, sizeof hmax_text, " h<=%g s", o.hmax);
    char settings[320];
    snprintf(settings, sizeof settings,
             "\"method\": \"%s%s, %s + bisection\", \"mode\": \"%s\", \"rtol\": %.3g, \"atol\": %.3g, "
             "\"hmax\": %.3g, \"versions\": \"GSL %s\"",
             name, hmax_text,
             o.fair ? "sign tests on v and the acceleration, Illinois" : "step-end sign test on v, bisection",
             o.fair ? "fair" : "naive", o.rtol, o.atol, o.hmax, GSL_VERSION);
    st = peer_run("GSL odeiv2", settings, classify, &g, &o);
    gsl_odeiv2_evolve_free(g.evolve);
    gsl_odeiv2_control_free(g.control);
    gsl_odeiv2_step_free(g.step);
    return st;
}
