/*
 * The exact (modal, closed-form) path of the lumped string, for friction
 * laws whose kinetic torque does not depend on speed (Coulomb).
 *
 * Every phase is then linear with constant forcing, y' = A y + f, on the
 * reduced state of the phase: the twists, the node speeds other than the
 * fixed ones (w_0 under SPEED drive, the bit's in stick) and the PI integral
 * under PI drive; the bit angle is integrated from the bit speed. A and f
 * come from ss_chain_derivative itself (A from unit vectors on a copy of the
 * chain with zero drive speed, torque and friction, so that it is linear and
 * no subtraction loses digits; f from the zero reduced state of the real
 * chain), so this path integrates the CVODE path's model. There are two
 * matrices (stick; slip, both directions) and three forcings.
 *
 * Each A is scaled to energy coordinates (twist sqrt(k_i), speed sqrt(J_i),
 * integral sqrt(k_i) of the PI), where a lightly damped string is nearly
 * normal, and decomposed once per run with LAPACK dgeev: A = V L V^-1
 * (V^-1 by zgesv). In modal coordinates eta = V^-1 y, a phase from eta0 is
 *     eta_k(s) = eta0_k exp(l_k s) + g_k s phi1(l_k s),  g = V^-1 f,
 * phi1(z) = (e^z - 1)/z (by series for |z| < 1). This form needs no
 * particular solution, so singular phases are exact too: a stuck bit under
 * SPEED or PI drive (the total twist grows without bound: A always has a
 * zero eigenvalue), or a TORQUE drive without ground damping (the string
 * accelerates as a whole). Only a non-diagonalisable A is refused. Every
 * output (bit speed, hold torque, torques, drive speed, twist) is affine in
 * y, so it is d + sum_k Re(w_k (alpha_k e^{l_k s} + beta_k s phi1(l_k s)))
 * with w_k = 1 for a real eigenvalue and 2 for the first of a complex pair
 * (the second is not stored): O(m) per output and instant after O(m^2) work
 * at each phase start. The bit angle uses phi2(z) = (e^z - 1 - z)/z^2.
 *
 * Events, never missed and never found by stepping the ODE: in slip in
 * direction s the first time s w_bit <= tol, in stick the first time
 * |H| >= T_S - tol. For F = c0 + sign * output, at a point s_a with F, F'
 * and M2 >= max |F''| on [s_a, s_a + h] (sum w |gamma_k l_k| exp(Re l_k s_a),
 * times exp(Re l_k h) for a growing mode, h then capped at 1/max Re l_k),
 * the quadratic F - tol + F' h - M2 h^2 / 2 is a lower bound of F - tol, so
 * there is no event before its positive root: the search steps by that
 * root. Near a simple crossing the step is a Newton step from the left with
 * a conservative curvature, so the iterates converge quadratically and
 * monotonically to the first crossing; the search stops when the step is
 * below 4 ulps of the time (the event is the last point plus that step).
 * A phase that starts on its own boundary (w_bit = 0 at a breakaway or a
 * reversal, |H| at T_S after a touch) leaves it by the first derivative of
 * order j <= 4 that is not zero within its rounding (computed from the full
 * state by powers of A): the Taylor bound with M_{j+1} proves that the
 * output stays inside on (0, h] with h = (j+1) F^(j) / (2 M_{j+1}), and the
 * search starts there. When that derivative points out (or none is
 * decisive) the phase ends at once.
 *
 * Ties: an output within tol = 32 ulps of the sum of the magnitudes of its
 * modal terms (plus |c0|) of the boundary counts as on it, so a grazing
 * touch whose minimum is zero within rounding ends the slip (as the stick
 * rule of ss_chain_stick_decision, with 32 ulps of the terms of H, holds
 * the bit at |H| = T_S). Where the search reaches tol with a clearly
 * falling F, one Newton step puts the event on F = 0 itself; where F is
 * flat there (a graze), the event is the touch, the minimum of F (Newton on
 * F'), so a touch time is as accurate as a crossing's and does not drift by
 * the sqrt(tol) of the flat minimum. A stick ends with a slip in the
 * direction of H (the rule would hold the bit at the boundary it has just
 * reached). More than 8 phases of zero length in a row are an error
 * (SS_ERR_NUMERIC) rather than a silent loop to max_events.
 *
 * Accuracy: the rounding of the decomposition, of eta0 = V^-1 y0 and of the
 * sums, i.e. a relative error of order m eps cond(V) on the state of each
 * phase (the energy-scaled V has condition 1 for an undamped string and
 * stays small for light damping); errors do not compound between phases
 * beyond that, because every phase restarts from the full state. A run is
 * refused (SS_ERR_NUMERIC, key "solver.method", before any sample, so AUTO
 * turns to CVODE) when cond_1(V) = ||V||_1 ||V^-1||_1 exceeds 1e7 (an error
 * bound of order 1e-9 relative at worst) or LAPACK fails; an exactly
 * defective phase (a critically damped element) computes as about
 * 1/sqrt(eps) ~ 7e7 and is refused with margin, while xi = 1 +- 1e-12
 * (cond ~ 1e6) still runs. Measured (tests/test_chain_exact.c): a 2-node
 * chain matches the pendulum of src/pendulum/solver.c to 1e-9 in event times (times
 * omega_n), bit speeds and torques over 150 cases; multi-node phases agree
 * with Richardson-extrapolated RK4 to ~1e-13.
 *
 * Cost: two m x m eigen-decompositions per run (m <= 2n + 1); per phase an
 * O(m^2) projection; per grid sample and per search step O(m).
 * Workspaces are allocated once per run.
 */
#include <complex.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "chain/chain_path.h"
#include "core/error.h"

/* CMPLX is C11, but glibc defines it for GCC only. A complex number has the
 * representation of two doubles (C11 6.2.5), so a union builds one exactly
 * (re + im * I would turn an infinite part into NaNs). */
static inline double complex complex_of(double re, double im)
{
    union {
        double parts[2];
        double complex z;
    } u = {{re, im}};
    return u.z;
}

/* LAPACK (reference Fortran ABI, hidden character lengths last). */
extern void dgeev_(const char *jobvl, const char *jobvr, const int *n, double *a, const int *lda,
                   double *wr, double *wi, double *vl, const int *ldvl, double *vr, const int *ldvr,
                   double *work, const int *lwork, int *info, size_t len_jobvl, size_t len_jobvr);
extern void zgesv_(const int *n, const int *nrhs, double complex *a, const int *lda, int *ipiv,
                   double complex *b, const int *ldb, int *info);

#define COND_MAX 1e7 /* refused above: cond_1 of the energy-scaled V */
#define TIE_ULPS 32.0      /* tie margin, ulps of the terms */
#define MAX_ORDER 4        /* derivatives tried when a phase starts on its boundary */
#define MAX_SEARCH 50000000L /* search steps per phase before giving up */

enum { O_WB, O_BITTQ, O_W0, O_MOTOR, O_SURF, O_TWIST, O_HOLD, N_OUT };

typedef struct xmode {
    int phase; /* SS_PHASE_STICK or SS_PHASE_SLIP_FORWARD (slip in either direction) */
    int m, nt; /* reduced size; stored modal terms */
    int *idx;  /* [m] full-state index of each reduced coordinate */
    double *scale;           /* [m] energy scaling */
    double *A;               /* [m*m] row-major, unscaled */
    double *f[2];            /* [m] forcing: stick / forward slip, backward slip */
    double complex *lam;     /* [nt] eigenvalues of the terms */
    double complex *inv_lam; /* [nt] 1 / lam (0 for lam = 0), so that sampling does no complex division */
    double *wt;              /* [nt] 1 (real) or 2 (first of a complex pair) */
    double complex *v;       /* [nt*m] V columns of the terms, scaled coordinates */
    double complex *vi;      /* [nt*m] rows of V^-1 of the terms */
    double complex *g[2];    /* [nt] modal forcing */
    double *c[N_OUT];        /* [m] output rows on the unscaled reduced state */
    double d[N_OUT];         /* output constants (the fixed coordinates) */
    double complex *R[N_OUT]; /* [nt] output rows in modal coordinates */
    double grow;             /* max Re l_k if > 0, else 0 */
} xmode;

typedef struct xrun {
    const ss_chain *c;
    size_t ns; /* full state size */
    xmode mode[2];
    /* phase */
    const xmode *md;
    int phase;
    double t0, friction;
    double *y0;             /* [ns] full state at the phase start */
    double complex *eta0;   /* [nt] */
    const double complex *gk;
    double complex *al[N_OUT], *be[N_OUT], *ga[N_OUT]; /* [nt] */
    double *aal, *abe, *m2; /* [nt] |alpha|, |beta| and w|gamma l| of the event output */
    int ev_out;
    /* scratch */
    double complex *E, *P, *Q, *eta; /* [nt] */
    double *ex;                      /* [nt] exp(Re l s) */
    double *w1, *w2, *w3, *w4;       /* [mmax] */
    double *y;                       /* [ns] */
} xrun;

/* ---- the modes ---------------------------------------------------------- */

static int reduced_index(const ss_chain *c, int phase, int *idx)
{
    size_t n = c->nodes, b = n - 1;
    int m = 0;
    for (size_t i = 0; i < b; i++)
        idx[m++] = (int)SS_CHAIN_TWIST(c, i);
    for (size_t i = 0; i < n; i++) {
        if (i == 0 && c->drive.mode == SS_DRIVE_SPEED)
            continue;
        if (i == b && phase == SS_PHASE_STICK)
            continue;
        idx[m++] = (int)SS_CHAIN_SPEED(c, i);
    }
    if (c->drive.mode == SS_DRIVE_PI)
        idx[m++] = (int)SS_CHAIN_INTEGRAL(c);
    return m;
}

static double coordinate_scale(const ss_chain *c, int k)
{
    size_t n = c->nodes;
    if ((size_t)k < n - 1)
        return sqrt(c->stiffness[k]);
    if ((size_t)k < 2 * n - 1)
        return sqrt(c->inertia[k - (n - 1)]);
    return c->drive.ki > 0.0 ? sqrt(c->drive.ki) : 1.0;
}

/* The affine outputs of a full state. */
static void outputs_of(const ss_chain *c, int phase, const double *y, double *out)
{
    ss_chain_sample smp;
    ss_chain_sample_fill(c, 0.0, y, phase, 0.0, 0, &smp);
    out[O_WB] = smp.bit_speed;
    out[O_BITTQ] = smp.bit_torque;
    out[O_W0] = smp.drive_speed;
    out[O_MOTOR] = smp.drive_torque;
    out[O_SURF] = smp.surface_torque;
    out[O_TWIST] = smp.twist;
    out[O_HOLD] = ss_chain_hold_torque(c, y);
}

static void mode_free(xmode *md)
{
    free(md->idx);
    free(md->scale);
    free(md->A);
    free(md->f[0]);
    free(md->lam);
    free(md->v);
    free(md->c[0]);
    memset(md, 0, sizeof *md);
}

static int mode_build(const ss_chain *c, int phase, xmode *md, ss_error *err)
{
    size_t ns = ss_chain_state_size(c);
    memset(md, 0, sizeof *md);
    md->phase = phase;
    md->idx = malloc(ns * sizeof *md->idx);
    if (!md->idx)
        return ss_error_set(err, SS_ERR_NOMEM, "", "exact path: out of memory");
    int m = md->m = reduced_index(c, phase, md->idx);
    size_t mm = (size_t)m * (size_t)m;
    md->scale = malloc((size_t)m * sizeof(double));
    md->A = malloc(mm * sizeof(double));
    md->f[0] = malloc(2 * (size_t)m * sizeof(double));
    md->lam = malloc((size_t)m * (sizeof(double complex) * (4 + N_OUT) + sizeof(double)));
    md->v = malloc(2 * mm * sizeof(double complex));
    md->c[0] = malloc((size_t)N_OUT * (size_t)m * sizeof(double));
    /* LAPACK scratch */
    double *a = malloc(mm * sizeof(double)), *vr = malloc(mm * sizeof(double));
    double *wr = malloc(2 * (size_t)m * sizeof(double));
    double complex *V = malloc(mm * sizeof(double complex)), *Vi = malloc(mm * sizeof(double complex));
    int *ipiv = malloc((size_t)m * sizeof(int));
    double *y = calloc(ns, sizeof(double)), *dy = malloc(ns * sizeof(double));
    double *out = malloc(N_OUT * sizeof(double));
    double *work = NULL;
    int st = SS_OK;
    if (!md->scale || !md->A || !md->f[0] || !md->lam || !md->v || !md->c[0] || !a || !vr || !wr || !V ||
        !Vi || !ipiv || !y || !dy || !out) {
        st = ss_error_set(err, SS_ERR_NOMEM, "", "exact path: out of memory");
        goto done;
    }
    md->f[1] = md->f[0] + m;
    for (int o = 1; o < N_OUT; o++)
        md->c[o] = md->c[0] + (size_t)o * (size_t)m;
    for (int i = 0; i < m; i++)
        md->scale[i] = coordinate_scale(c, md->idx[i]);

    /* A from unit vectors on the linear copy of the chain. */
    ss_chain lin = *c;
    lin.drive.speed = 0.0;
    lin.drive.torque = 0.0;
    for (int j = 0; j < m; j++) {
        memset(y, 0, ns * sizeof *y);
        y[md->idx[j]] = 1.0;
        ss_chain_derivative(&lin, phase, 0.0, y, dy);
        for (int i = 0; i < m; i++)
            md->A[(size_t)i * m + j] = dy[md->idx[i]];
        outputs_of(&lin, phase, y, out);
        for (int o = 0; o < N_OUT; o++)
            md->c[o][j] = out[o];
    }
    /* f and the output constants from the fixed coordinates alone. */
    ss_chain_initial_state(c, y);
    for (int dir = 0; dir < 2; dir++) {
        double fr = phase == SS_PHASE_STICK ? 0.0 : ss_chain_slip_friction(c, dir ? -1 : 1, 1.0);
        ss_chain_derivative(c, phase, fr, y, dy);
        for (int i = 0; i < m; i++)
            md->f[dir][i] = dy[md->idx[i]];
    }
    outputs_of(c, phase, y, out);
    for (int o = 0; o < N_OUT; o++)
        md->d[o] = out[o];

    /* Energy-scaled A, column-major, and its eigen-decomposition. */
    for (int i = 0; i < m; i++)
        for (int j = 0; j < m; j++)
            a[i + (size_t)j * m] = md->scale[i] * md->A[(size_t)i * m + j] / md->scale[j];
    int info = 0, lwork = -1, one = 1;
    double wq = 0.0;
    double *wi = wr + m;
    dgeev_("N", "V", &m, a, &m, wr, wi, NULL, &one, vr, &m, &wq, &lwork, &info, 1, 1);
    lwork = info == 0 && wq >= 1.0 ? (int)wq : 4 * m;
    work = malloc((size_t)lwork * sizeof(double));
    if (!work) {
        st = ss_error_set(err, SS_ERR_NOMEM, "", "exact path: out of memory");
        goto done;
    }
    dgeev_("N", "V", &m, a, &m, wr, wi, NULL, &one, vr, &m, work, &lwork, &info, 1, 1);
    if (info != 0) {
        st = ss_error_set(err, SS_ERR_NUMERIC, "solver.method",
                          "exact path: eigenvalues of the %s phase failed (dgeev info %d); use cvode",
                          phase == SS_PHASE_STICK ? "stick" : "slip", info);
        goto done;
    }
    for (int j = 0; j < m; j++) {
        if (wi[j] != 0.0 && j + 1 < m) {
            for (int i = 0; i < m; i++) {
                double re = vr[i + (size_t)j * m], im = vr[i + (size_t)(j + 1) * m];
                V[i + (size_t)j * m] = complex_of(re, im);
                V[i + (size_t)(j + 1) * m] = complex_of(re, -im);
            }
            j++;
        } else {
            for (int i = 0; i < m; i++)
                V[i + (size_t)j * m] = vr[i + (size_t)j * m];
        }
    }
    double vnorm = 0.0, vinorm = 0.0;
    for (int j = 0; j < m; j++) {
        double col = 0.0;
        for (int i = 0; i < m; i++) {
            col += cabs(V[i + (size_t)j * m]);
            Vi[i + (size_t)j * m] = i == j ? 1.0 : 0.0;
        }
        vnorm = fmax(vnorm, col);
    }
    double complex *Vf = (double complex *)malloc(mm * sizeof(double complex));
    if (!Vf) {
        st = ss_error_set(err, SS_ERR_NOMEM, "", "exact path: out of memory");
        goto done;
    }
    memcpy(Vf, V, mm * sizeof *Vf);
    zgesv_(&m, &m, Vf, &m, ipiv, Vi, &m, &info);
    free(Vf);
    for (int j = 0; j < m && info == 0; j++) {
        double col = 0.0;
        for (int i = 0; i < m; i++)
            col += cabs(Vi[i + (size_t)j * m]);
        vinorm = fmax(vinorm, col);
    }
    double cond = vnorm * vinorm;
    if (info != 0 || !(cond <= COND_MAX)) {
        st = ss_error_set(err, SS_ERR_NUMERIC, "solver.method",
                          "exact path: the %s phase is not diagonalisable (eigenvector condition %.3g > %.0e); use cvode",
                          phase == SS_PHASE_STICK ? "stick" : "slip", info != 0 ? INFINITY : cond, COND_MAX);
        goto done;
    }

    /* The stored terms: real eigenvalues and the first of each pair. */
    md->wt = (double *)(md->lam + m);
    double complex *gbuf = (double complex *)(md->wt + m);
    md->g[0] = gbuf;
    md->g[1] = gbuf + m;
    for (int o = 0; o < N_OUT; o++)
        md->R[o] = gbuf + (size_t)(2 + o) * m;
    md->inv_lam = gbuf + (size_t)(2 + N_OUT) * m;
    md->vi = md->v + mm;
    int nt = 0;
    md->grow = 0.0;
    for (int j = 0; j < m; j++) {
        int pair = wi[j] != 0.0 && j + 1 < m;
        md->lam[nt] = complex_of(wr[j], wi[j]);
        md->inv_lam[nt] = wr[j] == 0.0 && wi[j] == 0.0 ? 0.0 : 1.0 / md->lam[nt];
        md->wt[nt] = pair ? 2.0 : 1.0;
        if (wr[j] > md->grow)
            md->grow = wr[j];
        for (int i = 0; i < m; i++) {
            md->v[(size_t)nt * m + i] = V[i + (size_t)j * m];
            md->vi[(size_t)nt * m + i] = Vi[j + (size_t)i * m];
        }
        for (int dir = 0; dir < 2; dir++) {
            double complex s = 0.0;
            for (int i = 0; i < m; i++)
                s += md->vi[(size_t)nt * m + i] * (md->scale[i] * md->f[dir][i]);
            md->g[dir][nt] = s;
        }
        for (int o = 0; o < N_OUT; o++) {
            double complex s = 0.0;
            for (int i = 0; i < m; i++)
                s += md->c[o][i] / md->scale[i] * md->v[(size_t)nt * m + i];
            md->R[o][nt] = s;
        }
        nt++;
        if (pair)
            j++;
    }
    md->nt = nt;
done:
    free(a);
    free(vr);
    free(wr);
    free(V);
    free(Vi);
    free(ipiv);
    free(y);
    free(dy);
    free(out);
    free(work);
    return st;
}

/* ---- closed forms -------------------------------------------------------- */

/* e^z, s phi1(z s / s) = (e^{l s} - 1)/l and (e^{l s} - 1 - l s)/l^2 for
 * z = l s; Q only when wanted. */
static void basis(const xmode *md, double s, double complex *E, double complex *P, double complex *Q,
                  double *ex)
{
    for (int t = 0; t < md->nt; t++) {
        double complex lam = md->lam[t];
        double complex z = lam * s;
        double re = creal(z), im = cimag(z);
        double e = exp(re);
        double complex ez = im == 0.0 ? complex_of(e, 0.0) : complex_of(e * cos(im), e * sin(im));
        E[t] = ez;
        ex[t] = e;
        if (fabs(re) + fabs(im) < 1.0) {
            /* Horner on the factorial series: phi1 = 1 + z/2 (1 + z/3 (1 + ...)) */
            double complex h1 = 1.0, h2 = 1.0;
            for (int k = 20; k >= 2; k--) {
                h1 = 1.0 + z * h1 / (double)k;
                h2 = 1.0 + z * h2 / (double)(k + 1);
            }
            /* h1 = phi1(z) = 1 + z/2! + z^2/3! + ...; h2 = 2 phi2(z) */
            P[t] = s * h1;
            if (Q)
                Q[t] = 0.5 * s * s * h2;
        } else {
            /* |z| >= 1, so lam != 0: P = s phi1(z) = (e^z - 1) / lam,
             * Q = s^2 phi2(z) = s (phi1(z) - 1) / lam */
            double complex il = md->inv_lam[t];
            P[t] = (ez - 1.0) * il;
            if (Q)
                Q[t] = s * (P[t] / s - 1.0) * il;
        }
    }
}

static double modal_sum(const xrun *r, const double complex *al, const double complex *be)
{
    double acc = 0.0;
    const xmode *md = r->md;
    for (int t = 0; t < md->nt; t++)
        acc += md->wt[t] * (creal(al[t] * r->E[t]) + creal(be[t] * r->P[t]));
    return acc;
}

/* Starts a phase at t0 from the full state y0. */
static void phase_setup(xrun *r, int phase, double t0, const double *y0)
{
    const ss_chain *c = r->c;
    const xmode *md = &r->mode[phase == SS_PHASE_STICK ? 0 : 1];
    int m = md->m, nt = md->nt;
    r->md = md;
    r->phase = phase;
    r->t0 = t0;
    memcpy(r->y0, y0, r->ns * sizeof *y0);
    r->friction = phase == SS_PHASE_STICK ? 0.0 : ss_chain_slip_friction(c, phase, 1.0);
    r->gk = md->g[phase == SS_PHASE_SLIP_BACKWARD ? 1 : 0];
    for (int i = 0; i < m; i++)
        r->w1[i] = md->scale[i] * y0[md->idx[i]];
    for (int t = 0; t < nt; t++) {
        double complex s = 0.0;
        const double complex *row = md->vi + (size_t)t * m;
        for (int i = 0; i < m; i++)
            s += row[i] * r->w1[i];
        r->eta0[t] = s;
    }
    for (int o = 0; o < N_OUT; o++)
        for (int t = 0; t < nt; t++) {
            r->al[o][t] = md->R[o][t] * r->eta0[t];
            r->be[o][t] = md->R[o][t] * r->gk[t];
            r->ga[o][t] = r->al[o][t] * md->lam[t] + r->be[o][t];
        }
    int o = r->ev_out = phase == SS_PHASE_STICK ? O_HOLD : O_WB;
    for (int t = 0; t < nt; t++) {
        r->aal[t] = md->wt[t] * cabs(r->al[o][t]);
        r->abe[t] = md->wt[t] * cabs(r->be[o][t]);
        r->m2[t] = md->wt[t] * cabs(r->ga[o][t] * md->lam[t]);
    }
}

/* The full state at s into the phase (r->y). */
static void state_at(xrun *r, double s)
{
    const xmode *md = r->md;
    int m = md->m, nt = md->nt;
    basis(md, s, r->E, r->P, r->Q, r->ex);
    memcpy(r->y, r->y0, r->ns * sizeof *r->y);
    for (int t = 0; t < nt; t++)
        r->eta[t] = r->eta0[t] * r->E[t] + r->gk[t] * r->P[t];
    for (int i = 0; i < m; i++) {
        double acc = 0.0;
        for (int t = 0; t < nt; t++)
            acc += md->wt[t] * creal(md->v[(size_t)t * m + i] * r->eta[t]);
        r->y[md->idx[i]] = acc / md->scale[i];
    }
    if (r->phase != SS_PHASE_STICK) {
        double th = 0.0;
        for (int t = 0; t < nt; t++)
            th += md->wt[t] * creal(r->al[O_WB][t] * r->P[t] + r->be[O_WB][t] * r->Q[t]);
        r->y[SS_CHAIN_BIT_ANGLE(r->c)] = r->y0[SS_CHAIN_BIT_ANGLE(r->c)] + th;
    }
}

/* A grid sample at s into the phase, from the modal outputs. */
static void sample_at(xrun *r, double t, double s, ss_chain_sample *out)
{
    const xmode *md = r->md;
    basis(md, s, r->E, r->P, r->Q, r->ex);
    double v[N_OUT];
    for (int o = 0; o < N_OUT; o++)
        v[o] = md->d[o] + modal_sum(r, r->al[o], r->be[o]);
    double theta = r->y0[SS_CHAIN_BIT_ANGLE(r->c)];
    if (r->phase != SS_PHASE_STICK) {
        double th = 0.0;
        for (int t2 = 0; t2 < md->nt; t2++)
            th += md->wt[t2] * creal(r->al[O_WB][t2] * r->P[t2] + r->be[O_WB][t2] * r->Q[t2]);
        theta += th;
    }
    out->t = t;
    out->bit_angle = theta;
    out->bit_speed = r->phase == SS_PHASE_STICK ? 0.0 : v[O_WB];
    out->bit_torque = v[O_BITTQ];
    out->friction_torque = r->phase == SS_PHASE_STICK ? v[O_HOLD] : -r->friction; /* T_f, as ss_chain_sample_fill */
    out->drive_speed = v[O_W0];
    out->drive_torque = v[O_MOTOR];
    out->surface_torque = v[O_SURF];
    out->twist = v[O_TWIST];
    out->phase = r->phase;
    out->event = 0;
}

/* ---- events -------------------------------------------------------------- */

typedef struct side {
    double c0, sg; /* F = c0 + sg * output */
    double from;   /* the side is proven off its boundary before this (a departure) */
} side;

/* The first derivative of side F at the phase start, of order 1..MAX_ORDER,
 * that is not zero within its rounding: returns its order and value in
 * *val, or 0. Powers of the unscaled A on the full start state. */
static int departure(xrun *r, const side *sd, double *val)
{
    const xmode *md = r->md;
    int m = md->m;
    const double *f = md->f[r->phase == SS_PHASE_SLIP_BACKWARD ? 1 : 0], *cr = md->c[r->ev_out];
    double *v = r->w1, *mag = r->w2, *nv = r->w3, *nmag = r->w4;
    for (int i = 0; i < m; i++) {
        double acc = f[i], ab = fabs(f[i]);
        for (int j = 0; j < m; j++) {
            double a = md->A[(size_t)i * m + j] * r->y0[md->idx[j]];
            acc += a;
            ab += fabs(a);
        }
        v[i] = acc;
        mag[i] = ab;
    }
    for (int order = 1; order <= MAX_ORDER; order++) {
        double d = 0.0, tol = 0.0;
        for (int i = 0; i < m; i++) {
            d += cr[i] * v[i];
            tol += fabs(cr[i]) * (mag[i] + fabs(v[i]));
        }
        d *= sd->sg;
        if (fabs(d) > TIE_ULPS * DBL_EPSILON * tol) {
            *val = d;
            return order;
        }
        /* the next derivative, A v, with the magnitudes carried along */
        for (int i = 0; i < m; i++) {
            double acc = 0.0, ab = 0.0;
            for (int j = 0; j < m; j++) {
                double a = md->A[(size_t)i * m + j];
                acc += a * v[j];
                ab += fabs(a) * mag[j];
            }
            nv[i] = acc;
            nmag[i] = ab;
        }
        double *sw = v;
        v = nv;
        nv = sw;
        sw = mag;
        mag = nmag;
        nmag = sw;
    }
    return 0;
}

/* Bound of |F^(k)| on [0, h] (k >= 2) for the phase's event output. */
static double deriv_bound(const xrun *r, int k, double h)
{
    const xmode *md = r->md;
    const double complex *ga = r->ga[r->ev_out];
    double acc = 0.0;
    for (int t = 0; t < md->nt; t++) {
        double complex lam = md->lam[t];
        double lk = pow(cabs(lam), k - 1);
        double re = creal(lam);
        acc += md->wt[t] * cabs(ga[t]) * lk * (re > 0.0 ? exp(re * h) : 1.0);
    }
    return acc;
}

/* How far a phase that starts on boundary side sd is proven to stay off it:
 * 0 when it leaves at once. */
static double departure_length(xrun *r, const side *sd)
{
    double d = 0.0;
    int j = departure(r, sd, &d);
    if (j == 0 || !(d > 0.0))
        return 0.0;
    double hcap = r->md->grow > 0.0 ? 1.0 / r->md->grow : INFINITY;
    double M = deriv_bound(r, j + 1, isinf(hcap) ? 0.0 : hcap);
    double h = M > 0.0 ? 0.5 * (j + 1) * d / M : INFINITY;
    return fmin(h, hcap);
}

/* From a point where F is within tol of zero to the crossing of zero: a
 * Newton step when F falls clearly (its curvature, at most M2, changes F
 * by less than 1% over the step), none at a tie with a flat F (a graze). */
static double crossing_step(double F, double F1, double M2)
{
    if (!(F > 0.0) || !(F1 < 0.0))
        return 0.0;
    double step = F / -F1;
    return 100.0 * M2 * step * step <= F ? step : 0.0;
}

/* The event output and its first two derivatives at s. */
static void event_output(xrun *r, double s, double *L, double *L1, double *L2)
{
    const xmode *md = r->md;
    int o = r->ev_out;
    basis(md, s, r->E, r->P, NULL, r->ex);
    double a = md->d[o], a1 = 0.0, a2 = 0.0;
    for (int t = 0; t < md->nt; t++) {
        double w = md->wt[t];
        double complex gE = r->ga[o][t] * r->E[t];
        a += w * (creal(r->al[o][t] * r->E[t]) + creal(r->be[o][t] * r->P[t]));
        a1 += w * creal(gE);
        a2 += w * creal(gE * md->lam[t]);
    }
    *L = a;
    *L1 = a1;
    *L2 = a2;
}

/* A tie found at s where F is flat (a graze): the touch is the minimum of
 * F next to it (Newton on F', which may step back a little: the minimum is
 * within rounding of s), unless F dips below -tol there: then the crossing
 * before it (safeguarded Newton in [s, minimum]). */
static double graze_point(xrun *r, const side *sd, double s, double tol)
{
    double L, L1, L2, sm = s;
    for (int it = 0; it < 30; it++) {
        event_output(r, sm, &L, &L1, &L2);
        double F1 = sd->sg * L1, F2 = sd->sg * L2;
        if (!(F2 > 0.0))
            break;
        double step = -F1 / F2; /* either way: the tie point may lie past the minimum by rounding */
        if (!(fabs(step) <= 1e-4 * sm))
            return s; /* not a nearby minimum: keep the tie point */
        sm += step;
        if (fabs(step) <= 2.0 * DBL_EPSILON * sm)
            break;
    }
    event_output(r, sm, &L, &L1, &L2);
    double Fm = sd->c0 + sd->sg * L;
    if (!(Fm < -tol))
        return sm; /* a touch, within the tie margin */
    if (!(sm > s))
        return sm;
    double lo = s, hi = sm, x = 0.5 * (lo + hi);
    for (int it = 0; it < 200 && hi - lo > 2.0 * DBL_EPSILON * hi; it++) {
        event_output(r, x, &L, &L1, &L2);
        double F = sd->c0 + sd->sg * L, F1 = sd->sg * L1;
        if (F > 0.0)
            lo = x;
        else
            hi = x;
        double nx = F1 != 0.0 ? x - F / F1 : NAN;
        x = (nx > lo && nx < hi) ? nx : 0.5 * (lo + hi);
    }
    return hi;
}

/* The first event of the current phase in [s, s_max]: 1 with *s_ev, 0 when
 * there is none, SS_ERR_NUMERIC when the search does not end. */
static int search(xrun *r, const side *sd, int nsd, double s, double s_max, double *s_ev)
{
    const xmode *md = r->md;
    int nt = md->nt, o = r->ev_out;
    double hcap = md->grow > 0.0 ? 1.0 / md->grow : INFINITY;
    const double complex *al = r->al[o], *be = r->be[o], *ga = r->ga[o];
    for (long it = 0; it < MAX_SEARCH; it++) {
        double L = md->d[o], L1 = 0.0, mag = fabs(md->d[o]), M2 = 0.0;
        basis(md, s, r->E, r->P, NULL, r->ex);
        for (int t = 0; t < nt; t++) {
            double complex E = r->E[t], P = r->P[t];
            double w = md->wt[t];
            L += w * (creal(al[t] * E) + creal(be[t] * P));
            L1 += w * creal(ga[t] * E);
            mag += r->aal[t] * r->ex[t] + r->abe[t] * (fabs(creal(P)) + fabs(cimag(P)));
            double re = creal(md->lam[t]);
            M2 += r->m2[t] * r->ex[t] * (re > 0.0 ? exp(re * hcap) : 1.0);
        }
        double h = INFINITY;
        int kmin = -1;
        for (int k = 0; k < nsd; k++) {
            if (s < sd[k].from) {
                h = fmin(h, sd[k].from - s); /* not checked before it: do not pass it */
                continue;
            }
            double F = sd[k].c0 + sd[k].sg * L, F1 = sd[k].sg * L1;
            double tol = TIE_ULPS * DBL_EPSILON * (fabs(sd[k].c0) + mag);
            if (!(F > tol)) {
                if (isnan(F))
                    return SS_ERR_NUMERIC;
                double step = crossing_step(F, F1, M2);
                *s_ev = step > 0.0 || it == 0 ? s + step : graze_point(r, &sd[k], s, tol);
                return 1;
            }
            double D = F - tol, disc = sqrt(F1 * F1 + 2.0 * M2 * D), hk;
            if (F1 <= 0.0)
                hk = 2.0 * D / (disc - F1);
            else
                hk = M2 > 0.0 ? (F1 + disc) / M2 : INFINITY;
            if (hk < h) {
                h = hk;
                kmin = k;
            }
        }
        h = fmin(h, hcap);
        if (s + h > s_max)
            return 0;
        if (kmin >= 0 && (h <= 4.0 * DBL_EPSILON * s || h < DBL_MIN)) {
            /* converged on the first point where F reaches tol: the crossing
             * of F = 0 itself is one Newton step on (a tie: no step). */
            double F = sd[kmin].c0 + sd[kmin].sg * L, F1 = sd[kmin].sg * L1;
            double step = crossing_step(F, F1, M2);
            double tol = TIE_ULPS * DBL_EPSILON * (fabs(sd[kmin].c0) + mag);
            *s_ev = step > 0.0 ? s + fmax(h, step) : graze_point(r, &sd[kmin], s + h, tol);
            return 1;
        }
        s += h;
    }
    return SS_ERR_NUMERIC;
}

/* ---- certificates (src/chain/chain_verdict.c asks for them) ---------------- */

/* When every mode of the phase decays (Re l_k < 0), its event output is
 *     F(s) = F* + sum_k Re(w_k c_k e^{l_k s}),  c_k = alpha_k + beta_k / l_k,
 *     F* = d - sum_k Re(w_k beta_k / l_k),
 * so |F(s) - F*| <= B(s) = sum_k w_k |c_k| e^{Re l_k s}, decreasing in s. A
 * slip in direction sg never ends after s_c if sg F* - B(s_c) > margin; a
 * stick never ends after s_c if T_S - |F*| - B(s_c) > margin. The margin
 * covers the rounding of the modal coefficients (relative m eps cond(V) <=
 * about 1e-9 under the path's condition limit, taken as 1e-8 of the terms)
 * and the tie margin of the events. Returns the smallest such s_c (by
 * bisection on B, to 1e-6 relative), or INFINITY: a mode that does not decay,
 * a steady value on the wrong side, or a proof later than 1e12 s. */
static double certified_after(const xrun *r)
{
    const xmode *md = r->md;
    int o = r->ev_out;
    double fstar = md->d[o], terms = fabs(md->d[o]), b0 = 0.0, sigma = INFINITY;
    for (int t = 0; t < md->nt; t++) {
        double re = creal(md->lam[t]);
        if (!(re < 0.0))
            return INFINITY;
        double complex bl = r->be[o][t] * md->inv_lam[t];
        double w = md->wt[t];
        fstar -= w * creal(bl);
        double ck = w * cabs(r->al[o][t] + bl);
        b0 += ck;
        terms += w * (cabs(r->al[o][t]) + cabs(bl));
        sigma = fmin(sigma, -re);
    }
    double margin = 1e-8 * terms + TIE_ULPS * DBL_EPSILON * terms;
    double gap;
    if (r->phase == SS_PHASE_STICK)
        gap = r->c->friction.static_torque - fabs(fstar) - margin;
    else
        gap = (double)r->phase * fstar - margin;
    if (!(gap > 0.0))
        return INFINITY;
    if (b0 < gap)
        return 0.0;
    /* B(s) <= b0 e^{-sigma s}: an upper end of the bracket. */
    double hi = log(b0 / gap) / sigma * 1.0000001, lo = 0.0;
    if (!(hi < 1e12))
        return INFINITY;
    for (int it = 0; it < 200 && hi - lo > 1e-6 * hi; it++) {
        double mid = 0.5 * (lo + hi), b = 0.0;
        for (int t = 0; t < md->nt; t++)
            b += md->wt[t] * cabs(r->al[o][t] + r->be[o][t] * md->inv_lam[t]) * exp(creal(md->lam[t]) * mid);
        if (b < gap)
            hi = mid;
        else
            lo = mid;
    }
    return hi;
}

/* ---- the run ------------------------------------------------------------- */

static int emit(ss_chain_sample_fn fn, void *user, ss_chain_summary *sum, const ss_chain_sample *smp)
{
    sum->rows++;
    sum->t_end = smp->t;
    return fn && fn(user, smp) ? SS_STOPPED : SS_OK;
}

int ss_chain_exact_applies(const ss_chain *c)
{
    return ss_friction_law_of(&c->friction)->speed_dependent == 0;
}

static void run_free(xrun *r)
{
    mode_free(&r->mode[0]);
    mode_free(&r->mode[1]);
    free(r->y0);
}

/* For tests only (declared by tests/test_chain_exact.c, in no header): the
 * run of ss_chain_run_exact that also hands the full state of every sample
 * to state_fn (O(m^2) per grid sample then). */
typedef int (*ss_chain_exact_state_fn)(void *user, double t, const double *y, int phase, int event);
int ss_chain_exact_run_states(const ss_chain *c, const ss_chain_options *o, ss_chain_sample_fn fn, void *user,
                              ss_chain_exact_state_fn state_fn, void *state_user, ss_chain_summary *sum,
                              ss_error *err);

static int exact_run(const ss_chain *c, const ss_chain_options *o, ss_chain_sample_fn fn, void *user,
                     ss_chain_exact_state_fn state_fn, void *state_user, ss_chain_summary *sum,
                     ss_chain_resume *handover, const ss_chain_hooks *hooks, ss_error *err);

int ss_chain_run_exact(const ss_chain *c, const ss_chain_options *o, ss_chain_sample_fn fn, void *user,
                       ss_chain_summary *sum, ss_chain_resume *handover, const ss_chain_hooks *hooks,
                       ss_error *err)
{
    return exact_run(c, o, fn, user, NULL, NULL, sum, handover, hooks, err);
}

int ss_chain_exact_run_states(const ss_chain *c, const ss_chain_options *o, ss_chain_sample_fn fn, void *user,
                              ss_chain_exact_state_fn state_fn, void *state_user, ss_chain_summary *sum,
                              ss_error *err)
{
    return exact_run(c, o, fn, user, state_fn, state_user, sum, NULL, NULL, err);
}

/* False stops: slips that end at w_bit = 0 with the bit still driven on,
 * s H > T_K (+ a margin of 1e-6 T_S and the tie margin), so accelerating in
 * its direction. In exact arithmetic there are none: H is continuous, and a
 * bit that decelerates to zero has s H <= T_K there. The slip goes on from
 * w_bit = 0 (no switch is written, as on CVODE's path); FALSE_STOPS_MAX of
 * them in a row mean that the bit's speed is below the rounding of its
 * modal sum (a state many orders of magnitude above the friction's scale),
 * and the run is handed over. */
#define FALSE_STOPS_MAX 16

static int exact_run(const ss_chain *c, const ss_chain_options *o, ss_chain_sample_fn fn, void *user,
                     ss_chain_exact_state_fn state_fn, void *state_user, ss_chain_summary *sum,
                     ss_chain_resume *handover, const ss_chain_hooks *hooks, ss_error *err)
{
    ss_chain_summary local = {0};
    if (!sum)
        sum = &local;
    *sum = (ss_chain_summary){0};
    sum->method = SS_METHOD_EXACT;
    xrun r;
    memset(&r, 0, sizeof r);
    r.c = c;
    r.ns = ss_chain_state_size(c);
    int st = mode_build(c, SS_PHASE_STICK, &r.mode[0], err);
    if (!st)
        st = mode_build(c, SS_PHASE_SLIP_FORWARD, &r.mode[1], err);
    if (st) {
        run_free(&r);
        return st;
    }
    size_t mmax = (size_t)r.mode[1].m > (size_t)r.mode[0].m ? (size_t)r.mode[1].m : (size_t)r.mode[0].m;
    size_t nc = (size_t)(3 * N_OUT + 5) * mmax, nd = 2 * r.ns + 8 * mmax;
    r.y0 = malloc(nd * sizeof(double) + nc * sizeof(double complex));
    if (!r.y0) {
        run_free(&r);
        return ss_error_set(err, SS_ERR_NOMEM, "", "exact path: out of memory");
    }
    double complex *cb = (double complex *)(r.y0 + nd);
    for (int k = 0; k < N_OUT; k++) {
        r.al[k] = cb + (size_t)(3 * k) * mmax;
        r.be[k] = cb + (size_t)(3 * k + 1) * mmax;
        r.ga[k] = cb + (size_t)(3 * k + 2) * mmax;
    }
    cb += (size_t)(3 * N_OUT) * mmax;
    r.eta0 = cb;
    r.E = cb + mmax;
    r.P = cb + 2 * mmax;
    r.Q = cb + 3 * mmax;
    r.eta = cb + 4 * mmax;
    r.y = r.y0 + r.ns;
    r.aal = r.y + r.ns;
    r.abe = r.aal + mmax;
    r.m2 = r.abe + mmax;
    r.ex = r.m2 + mmax;
    r.w1 = r.ex + mmax;
    r.w2 = r.w1 + mmax;
    r.w3 = r.w2 + mmax;
    r.w4 = r.w3 + mmax;

    long max_events = o->max_events > 0 ? o->max_events : 10000000L;
    const size_t b = c->nodes - 1;
    const double ts = c->friction.static_torque;
    double *y = malloc(r.ns * sizeof *y);
    if (!y) {
        run_free(&r);
        return ss_error_set(err, SS_ERR_NOMEM, "", "exact path: out of memory");
    }
    ss_chain_initial_state(c, y);
    int phase = ss_chain_stick_decision(c, y);
    double t0 = 0.0;
    long k = 0, zero_run = 0, false_stops = 0;
    ss_chain_sample smp;
    st = SS_OK;
    for (;;) {
        phase_setup(&r, phase, t0, y);
        /* Where the event search starts, and the sides of the boundary. */
        side sd[2];
        int nsd;
        double s_start = 0.0;
        int immediate = 0;
        if (phase == SS_PHASE_STICK) {
            sd[0] = (side){ts, -1.0, 0.0};
            sd[1] = (side){ts, 1.0, 0.0};
            nsd = 2;
            double hold = ss_chain_hold_torque(c, y);
            double tol = ss_chain_hold_tie(c, y);
            for (int q = 0; q < 2; q++) {
                if (sd[q].c0 + sd[q].sg * hold > tol)
                    continue;
                sd[q].from = departure_length(&r, &sd[q]);
                if (sd[q].from == 0.0)
                    immediate = 1;
            }
        } else {
            sd[0] = (side){0.0, (double)phase, 0.0};
            nsd = 1;
            s_start = sd[0].from = departure_length(&r, &sd[0]);
            immediate = s_start == 0.0;
        }
        double t_stop = o->duration, s_ev = 0.0;
        /* A phase proven to last for ever (certified_after, below) ends the
         * run once it has passed the time of its proof without an event. */
        double s_cert = hooks && hooks->certify && !immediate ? certified_after(&r) : INFINITY;
        int proven = t0 + s_cert < t_stop;
        if (proven)
            t_stop = t0 + s_cert;
        double s_max = t_stop - t0;
        int found;
        if (immediate) {
            found = 1;
        } else if (s_start >= s_max) {
            found = 0;
        } else {
            found = search(&r, sd, nsd, s_start, s_max, &s_ev);
            if (found < 0) {
                st = ss_error_set(err, SS_ERR_NUMERIC, "", "exact path: event search of the %s phase at t = %g s did not end",
                                  ss_phase_name(phase), t0);
                break;
            }
        }
        double t_ev = t0 + s_ev;
        if (found && t_ev > t_stop)
            found = 0;
        double t_last = found ? t_ev : t_stop;
        /* Grid samples of this phase. */
        for (;; k++) {
            double tk = (double)k * o->dt;
            if (!(tk <= t_last))
                break;
            sample_at(&r, tk, tk - t0, &smp);
            if (state_fn) {
                state_at(&r, tk - t0);
                if (state_fn(state_user, tk, r.y, phase, 0)) {
                    st = SS_STOPPED;
                    goto out;
                }
            }
            st = emit(fn, user, sum, &smp);
            if (st) {
                k++;
                goto out;
            }
        }
        if (!found) {
            if (proven) {
                sum->t_end = t_stop;
                st = phase == SS_PHASE_STICK ? SS_STEADY_STUCK : SS_STEADY_SLIDING;
            }
            break;
        }
        zero_run = s_ev == 0.0 ? zero_run + 1 : 0;
        if (zero_run > 8) {
            st = ss_error_set(err, SS_ERR_NUMERIC, "", "exact path: phases of zero length repeat at t = %.17g s", t_ev);
            break;
        }
        if (sum->events >= max_events) {
            st = ss_error_set(err, SS_ERR_EVENT_LIMIT, "solver.max_events",
                              "exact path: more than %ld mode switches by t = %g s", max_events, t_ev);
            break;
        }
        /* The switch. */
        state_at(&r, s_ev);
        memcpy(y, r.y, r.ns * sizeof *y);
        int next;
        double fr_old;
        if (phase == SS_PHASE_STICK) {
            double hold = ss_chain_hold_torque(c, y);
            fr_old = -hold;
            next = ss_chain_stick_decision(c, y);
            if (next == SS_PHASE_STICK)
                next = hold >= 0.0 ? SS_PHASE_SLIP_FORWARD : SS_PHASE_SLIP_BACKWARD;
        } else {
            y[SS_CHAIN_SPEED(c, b)] = 0.0;
            fr_old = r.friction;
            next = ss_chain_stick_decision(c, y);
            double margin = 1e-6 * ts + ss_chain_hold_tie(c, y);
            int driven_on = (double)phase * ss_chain_hold_torque(c, y) - c->friction.kinetic_torque > margin;
            if (driven_on || next == phase) {
                if (++false_stops < FALSE_STOPS_MAX) {
                    t0 = t_ev;
                    continue;
                }
                if (handover) {
                    handover->t = t_ev;
                    memcpy(handover->y, y, r.ns * sizeof *y);
                    handover->phase = phase;
                    handover->grid = k;
                    st = SS_CHAIN_HANDOVER;
                } else {
                    st = ss_error_set(err, SS_ERR_NUMERIC, "solver.method",
                                      "exact path: at t = %.9g s the bit's speed is below the rounding of its modal "
                                      "sum (%d slips in a row ended with the bit driven on); use cvode or auto",
                                      t_ev, FALSE_STOPS_MAX);
                }
                break;
            }
            false_stops = 0;
        }
        ss_chain_sample_fill(c, t_ev, y, phase, fr_old, 1, &smp);
        if (hooks && hooks->on_switch && hooks->on_switch(hooks->user, t_ev, y, phase, next)) {
            st = SS_STOPPED;
            break;
        }
        if (state_fn && (state_fn(state_user, t_ev, y, phase, 1) || state_fn(state_user, t_ev, y, next, 1))) {
            st = SS_STOPPED;
            break;
        }
        st = emit(fn, user, sum, &smp);
        if (st)
            break;
        double fr_new = next == SS_PHASE_STICK ? -ss_chain_hold_torque(c, y) : ss_chain_slip_friction(c, next, 1.0);
        ss_chain_sample_fill(c, t_ev, y, next, fr_new, 1, &smp);
        sum->events++;
        if (phase == SS_PHASE_STICK && next != SS_PHASE_STICK)
            sum->breakaways++;
        st = emit(fn, user, sum, &smp);
        if (st)
            break;
        phase = next;
        t0 = t_ev;
    }
out:
    free(y);
    run_free(&r);
    return st;
}
