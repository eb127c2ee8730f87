/*
 * cvode_peer: the map as a researcher would write it with SUNDIALS CVODE
 * (6.x API: SUNContext, serial N_Vector).
 *
 * The first slip, J x'' + c x' + K x + T_K = 0 from the breakaway state, is
 * integrated by CVODE with its root finding on g(t, y) = v = x' + phi
 * (CVodeRootInit), restricted to decreasing crossings (CVodeSetRootDirection
 * -1) because v starts at exactly 0 and rises. The problem is smooth and not
 * stiff, so the default is the variable-order Adams method (--method adams)
 * with Newton iteration on a dense 2x2 Jacobian (SUNDenseMatrix,
 * SUNLinSol_Dense, analytic Jacobian); --method bdf uses BDF instead, and
 * --method adams-fp Adams with fixed-point iteration (no linear solver).
 * Scalar tolerances on both components (x is about 30 rad, x' 4 to
 * 17 rad/s). The horizon is a stop time (peer_common.h); --hmax H caps the
 * step (CVodeSetMaxStep). One CVODE memory serves every cell through
 * CVodeReInit, the cheapest correct way to run many cases.
 *
 * CVODE looks for a sign change of g between consecutive step ends (then
 * refines it by its Illinois-type secant iteration on the interpolant), so
 * in --mode naive (root function v only; rtol 1e-10, atol 1e-12 by
 * default, what a careful user would pick) a dip of v below zero and back within one step goes unseen,
 * like the step-end test of the other peers; its steps are shorter than
 * theirs.
 *
 * --mode fair (the default; cannot miss a stick, peer_common.h) adds a
 * second root function, the acceleration a = x'' with direction +1: a
 * change from a < 0 to a >= 0 between step ends is a trough of v, which
 * CVODE locates on its interpolant as it does v's zero. A second root
 * function rather than a test after each CV_ONE_STEP step: the same sign
 * test, with CVODE's own root location. At that root v > 0 means no
 * stick-slip (stop); v <= 0 means v went through zero within the step
 * without a sign change at a step end, and the zero is located by the
 * Illinois iteration on CVODE's interpolant (CVodeGetDky) between the
 * step's start and the trough (v decreases there). The step is capped at
 * pi/omega_d (peer_max_step) so that it holds at most one zero of a. Default
 * tolerances rtol 1e-7, atol 1e-9: the loosest (in decades, atol = rtol /
 * 100) at which the peer meets the benchmark's equal-accuracy criterion
 * (README.md; tolscan.sh).
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_config.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include "peer_common.h"

typedef struct cvode_peer {
    const peer_case *pc;
    SUNContext ctx;
    N_Vector y;
    SUNMatrix A;
    SUNLinearSolver ls;
    SUNNonlinearSolver nls;
    void *mem;
    int fair;  /* 1: --mode fair (second root function on the acceleration) */
} cvode_peer;

/* y = (x, x'): slip equation of the paper's reading. */
static int rhs(realtype t, N_Vector yv, N_Vector ydot, void *user)
{
    (void)t;
    const cvode_peer *p = user;
    const realtype *y = N_VGetArrayPointer(yv);
    realtype *d = N_VGetArrayPointer(ydot);
    d[0] = y[1];
    d[1] = -(PEER_C * y[1] + PEER_K * y[0] + p->pc->tk) / PEER_J;
    return 0;
}

static int jac(realtype t, N_Vector y, N_Vector fy, SUNMatrix J, void *user, N_Vector t1, N_Vector t2,
               N_Vector t3)
{
    (void)t, (void)y, (void)fy, (void)user, (void)t1, (void)t2, (void)t3;
    SM_ELEMENT_D(J, 0, 0) = 0.0;
    SM_ELEMENT_D(J, 0, 1) = 1.0;
    SM_ELEMENT_D(J, 1, 0) = -PEER_K / PEER_J;
    SM_ELEMENT_D(J, 1, 1) = -PEER_C / PEER_J;
    return 0;
}

static double accel(const peer_case *pc, const realtype *y)
{
    return -(PEER_C * y[1] + PEER_K * y[0] + pc->tk) / PEER_J;
}

/* The events: bit speed (g[0]); in the fair mode the acceleration (g[1]). */
static int events(realtype t, N_Vector yv, realtype *g, void *user)
{
    (void)t;
    const cvode_peer *p = user;
    const realtype *y = N_VGetArrayPointer(yv);
    g[0] = y[1] + p->pc->phi;
    if (p->fair)
        g[1] = accel(p->pc, y);
    return 0;
}

/* Bit speed at t on CVODE's interpolant of the last step (state in p->y). */
static double speed_at(cvode_peer *p, double t)
{
    CVodeGetDky(p->mem, t, 0, p->y);
    return N_VGetArrayPointer(p->y)[1] + p->pc->phi;
}

/* The zero of v in [lo, hi] of the last step (v(lo) > 0 >= v(hi) = v_hi),
 * by the Illinois variant of regula falsi on CVODE's interpolant, to
 * 1e-12 s. Returns t with v(t) <= 0; the state there is left in p->y. */
static double speed_zero(cvode_peer *p, double lo, double hi, double v_hi)
{
    double v_lo = speed_at(p, lo), prev = hi;
    int side = 0;
    for (int it = 0; it < 100 && hi - lo > 1e-12; it++) {
        double mid = hi - v_hi * (hi - lo) / (v_hi - v_lo);
        if (!(mid > lo && mid < hi))
            mid = 0.5 * (lo + hi);
        double v = speed_at(p, mid);
        if (v <= 0.0) {
            hi = mid, v_hi = v;
            if (side == 1)
                v_lo *= 0.5;
            side = 1;
        } else {
            lo = mid, v_lo = v;
            if (side == -1)
                v_hi *= 0.5;
            side = -1;
        }
        if (fabs(mid - prev) < 1e-12)
            break;
        prev = mid;
    }
    speed_at(p, hi);
    return hi;
}

static int classify(void *ctx, const peer_case *pc, peer_result *r)
{
    cvode_peer *p = ctx;
    p->pc = pc;
    realtype *y = N_VGetArrayPointer(p->y);
    y[0] = pc->x0;
    y[1] = -pc->phi;
    if (CVodeReInit(p->mem, 0.0, p->y) || CVodeSetStopTime(p->mem, pc->t_end)) {
        fprintf(stderr, "cvode_peer: CVodeReInit failed\n");
        return 1;
    }
    realtype t = 0.0;
    int flag = CVode(p->mem, pc->t_end, p->y, &t, CV_NORMAL);
    if (flag < 0) {
        fprintf(stderr, "cvode_peer: CVode: %s\n", CVodeGetReturnFlagName(flag));
        return 1;
    }
    r->stick_slip = 0;
    r->period = NAN;
    if (flag == CV_ROOT_RETURN) {
        int found[2] = {0, 0};
        CVodeGetRootInfo(p->mem, found);
        if (found[0]) { /* v fell through zero between step ends */
            r->stick_slip = 1;
        } else { /* found[1]: a trough of v (fair mode only) */
            double v_tr = y[1] + pc->phi;
            if (v_tr <= 0.0) { /* v dipped below zero inside the step */
                realtype t_cur = 0.0, h_last = 0.0;
                CVodeGetCurrentTime(p->mem, &t_cur);
                CVodeGetLastStep(p->mem, &h_last);
                t = speed_zero(p, t_cur - h_last, t, v_tr);
                r->stick_slip = 1;
            }
        }
        if (r->stick_slip)
            r->period = peer_period(pc, t, y[0]);
    }
    long steps = 0;
    CVodeGetNumSteps(p->mem, &steps);
    r->work = steps;
    return 0;
}

int main(int argc, char **argv)
{
    peer_options o;
    int st = peer_options_parse(argc, argv, &o, "cvode_peer");
    if (st)
        return st == 1 ? 0 : 2;
    const char *name = o.method ? o.method : "adams";
    int lmm = !strcmp(name, "bdf") ? CV_BDF : CV_ADAMS;
    int fixed_point = !strcmp(name, "adams-fp");
    if (strcmp(name, "adams") && strcmp(name, "bdf") && !fixed_point) {
        fprintf(stderr, "cvode_peer: unknown --method %s (adams, bdf, adams-fp)\n", name);
        return 2;
    }
    cvode_peer p;
    memset(&p, 0, sizeof p);
    if (SUNContext_Create(NULL, &p.ctx)) {
        fprintf(stderr, "cvode_peer: SUNContext_Create failed\n");
        return 1;
    }
    p.y = N_VNew_Serial(2, p.ctx);
    p.mem = CVodeCreate(lmm, p.ctx);
    peer_case first;
    peer_case_make(&first, o.mu_lo, o.rpm_lo);
    p.pc = &first;
    peer_default_tolerances(&o, 1e-10, 1e-12, 1e-7, 1e-9);
    p.fair = o.fair;
    int rootdir[2] = {-1, +1}; /* v falling, a rising */
    double cap = o.fair ? peer_max_step() : 0.0;
    if (o.hmax > 0.0)
        cap = cap > 0.0 ? fmin(cap, o.hmax) : o.hmax;
    if (p.y) {
        N_VGetArrayPointer(p.y)[0] = first.x0;
        N_VGetArrayPointer(p.y)[1] = -first.phi;
    }
    int bad = !p.y || !p.mem || CVodeInit(p.mem, rhs, 0.0, p.y) || CVodeSetUserData(p.mem, &p) ||
              CVodeSStolerances(p.mem, o.rtol, o.atol) || CVodeSetMaxNumSteps(p.mem, 1000000) ||
              (cap > 0.0 && CVodeSetMaxStep(p.mem, cap)) || CVodeRootInit(p.mem, o.fair ? 2 : 1, events) ||
              CVodeSetRootDirection(p.mem, rootdir);
    if (!bad && fixed_point) {
        p.nls = SUNNonlinSol_FixedPoint(p.y, 0, p.ctx);
        bad = !p.nls || CVodeSetNonlinearSolver(p.mem, p.nls);
    } else if (!bad) {
        p.A = SUNDenseMatrix(2, 2, p.ctx);
        p.ls = p.A ? SUNLinSol_Dense(p.y, p.A, p.ctx) : NULL;
        bad = !p.ls || CVodeSetLinearSolver(p.mem, p.ls, p.A) || CVodeSetJacFn(p.mem, jac);
    }
    if (bad) {
        fprintf(stderr, "cvode_peer: CVODE set-up failed\n");
        return 1;
    }
    char hmax_text[32] = "";
    if (o.hmax > 0.0)
        snprintf(hmax_text, sizeof hmax_text, " h<=%g s", o.hmax);
    char settings[320];
    snprintf(settings, sizeof settings,
             "\"method\": \"%s%s%s, CVodeRootInit on %s\", \"mode\": \"%s\", \"rtol\": %.3g, "
             "\"atol\": %.3g, \"hmax\": %.3g, \"versions\": \"SUNDIALS %s\"",
             lmm == CV_BDF ? "BDF" : "Adams", fixed_point ? " fixed-point" : " Newton/dense", hmax_text,
             o.fair ? "v (direction -1) and the acceleration (+1)" : "v (direction -1)", o.fair ? "fair" : "naive",
             o.rtol, o.atol, o.hmax, SUNDIALS_VERSION);
    st = peer_run("SUNDIALS CVODE", settings, classify, &p, &o);
    CVodeFree(&p.mem);
    if (p.nls)
        SUNNonlinSolFree(p.nls);
    if (p.ls)
        SUNLinSolFree(p.ls);
    if (p.A)
        SUNMatDestroy(p.A);
    N_VDestroy(p.y);
    SUNContext_Free(&p.ctx);
    return st;
}
