/*
 * gsl_peer: the map as a researcher would write it with GSL odeiv2.
 *
 * The first slip, J x'' + c x' + K x + T_K = 0 from the breakaway state, is
 * integrated with an adaptive explicit Runge-Kutta stepper (default rk8pd,
 * Prince-Dormand 8(9); --method rkf45 or rkck for others) under the standard
 * step-size control gsl_odeiv2_control_y_new(atol, rtol): the tolerances a
 * careful user would pick are rtol 1e-10, atol 1e-12 (x is about 30 rad and
 * x' about phi, 4 to 17 rad/s, so rtol governs). gsl_odeiv2_evolve_apply
 * advances one accepted step at a time up to the horizon (peer_common.h).
 * --hmax H caps the step (the end time of each evolve_apply call is at most
 * H ahead); by default there is no cap, as a user would leave it.
 * After each step the bit speed v = x' + phi is tested: a change from v > 0
 * to v <= 0 is the end of the slip, located by bisection on the step length
 * from the saved state at the step's start (one stepper call per trial),
 * to 1e-12 s. The stepper, control and evolve objects are allocated once
 * and reset per cell, as GSL intends.
 *
 * Known weakness, kept on purpose because it is the usual way: a step-end
 * sign test cannot see v dipping below zero and back within one step.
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

/* Bit speed after a step of length h from (t, y): one stepper call. */
static double speed_after(gsl_peer *g, double t, const double y[2], double h, double y_out[2])
{
    double yerr[2];
    y_out[0] = y[0];
    y_out[1] = y[1];
    gsl_odeiv2_step_apply(g->step, t, h, y_out, yerr, NULL, NULL, &g->sys);
    return y_out[1] + g->pc->phi;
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
    long steps = 0;
    r->stick_slip = 0;
    r->period = NAN;
    while (t < pc->t_end) {
        double t_prev = t, y_prev[2] = {y[0], y[1]}, v_prev = v;
        double t_to = g->hmax > 0.0 ? fmin(t + g->hmax, pc->t_end) : pc->t_end;
        int st = gsl_odeiv2_evolve_apply(g->evolve, g->control, g->step, &g->sys, &t, t_to, &h, y);
        if (st != GSL_SUCCESS) {
            fprintf(stderr, "gsl_peer: evolve_apply: %s\n", gsl_strerror(st));
            return 1;
        }
        steps++;
        v = y[1] + pc->phi;
        if (v_prev > 0.0 && v <= 0.0) {
            /* Bisection on the step length: v(lo) > 0, v(hi) <= 0. */
            double lo = 0.0, hi = t - t_prev, y_hi[2] = {y[0], y[1]}, y_mid[2];
            while (hi - lo > 1e-12) {
                double mid = 0.5 * (lo + hi);
                if (speed_after(g, t_prev, y_prev, mid, y_mid) > 0.0)
                    lo = mid;
                else
                    hi = mid, y_hi[0] = y_mid[0], y_hi[1] = y_mid[1];
            }
            r->stick_slip = 1;
            r->period = peer_period(pc, t_prev + hi, y_hi[0]);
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
    gsl_set_error_handler_off(); /* report through return codes instead of abort() */
    gsl_peer g;
    memset(&g, 0, sizeof g);
    g.sys.function = rhs;
    g.sys.jacobian = NULL; /* explicit steppers need none */
    g.sys.dimension = 2;
    g.sys.params = &g;
    g.hmax = o.hmax;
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
             "\"method\": \"%s%s, step-end sign test + bisection\", \"rtol\": %.3g, \"atol\": %.3g, "
             "\"hmax\": %.3g, \"versions\": \"GSL %s\"",
             name, hmax_text, o.rtol, o.atol, o.hmax, GSL_VERSION);
    st = peer_run("GSL odeiv2", settings, classify, &g, &o);
    gsl_odeiv2_evolve_free(g.evolve);
    gsl_odeiv2_control_free(g.control);
    gsl_odeiv2_step_free(g.step);
    return st;
}
