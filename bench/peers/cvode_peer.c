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
 * Tolerances a careful user would pick: rtol 1e-10, atol 1e-12 on both
 * components (x is about 30 rad, x' 4 to 17 rad/s). The horizon is a stop
 * time (peer_common.h); --hmax H caps the step (CVodeSetMaxStep). One CVODE memory serves every cell through
 * CVodeReInit, the cheapest correct way to run many cases.
 *
 * CVODE looks for a sign change of g between consecutive step ends (then
 * refines it by its Illinois-type secant iteration on the interpolant), so
 * a dip of v below zero and back within one step goes unseen, like the
 * step-end test of the other peers; its steps are shorter than theirs.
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

/* The event: bit speed. */
static int bit_speed(realtype t, N_Vector yv, realtype *g, void *user)
{
    (void)t;
    const cvode_peer *p = user;
    g[0] = N_VGetArrayPointer(yv)[1] + p->pc->phi;
    return 0;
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
    r->stick_slip = flag == CV_ROOT_RETURN;
    r->period = r->stick_slip ? peer_period(pc, t, y[0]) : NAN;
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
    int rootdir = -1;
    if (p.y) {
        N_VGetArrayPointer(p.y)[0] = first.x0;
        N_VGetArrayPointer(p.y)[1] = -first.phi;
    }
    int bad = !p.y || !p.mem || CVodeInit(p.mem, rhs, 0.0, p.y) || CVodeSetUserData(p.mem, &p) ||
              CVodeSStolerances(p.mem, o.rtol, o.atol) || CVodeSetMaxNumSteps(p.mem, 1000000) ||
              (o.hmax > 0.0 && CVodeSetMaxStep(p.mem, o.hmax)) ||
              CVodeRootInit(p.mem, 1, bit_speed) || CVodeSetRootDirection(p.mem, &rootdir);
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
             "\"method\": \"%s%s%s, CVodeRootInit on v (direction -1)\", \"rtol\": %.3g, \"atol\": %.3g, "
             "\"hmax\": %.3g, \"versions\": \"SUNDIALS %s\"",
             lmm == CV_BDF ? "BDF" : "Adams", fixed_point ? " fixed-point" : " Newton/dense", hmax_text, o.rtol,
             o.atol, o.hmax, SUNDIALS_VERSION);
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
