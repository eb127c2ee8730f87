/*
 * Lyapunov certificates for the CVODE path of the lumped string (chain_certify.h):
 * a phase proven to last for ever. In a phase with the friction frozen the
 * equations (ss_chain_derivative) are affine in the reduced state y (all but
 * the bit angle, which is output only; without w_0 under SPEED drive, fixed;
 * without w_bit in stick, locked): y' = A y + f + g F(w_bit), g = e_bit / J_bit,
 * F the rock's torque. A is built column by column from ss_chain_derivative of
 * the chain with its drive's constants zeroed (exact up to rounding), f from
 * the real chain at the reduced origin. The equilibrium y* solves
 * A y* = -f - g F(w*) (dgesv): in a slip w* = drive.speed under SPEED or PI
 * drive (checked against y*'s bit speed), or, Coulomb (F constant), whatever
 * the solve gives in any drive, in the slip's direction; exponential law
 * under TORQUE drive: y*(F) = y0 + F y1 (two solves) and w* the root of
 * w = y0_b + F(w) y1_b that Newton finds from the current bit speed (tried
 * again at later checks when it fails); in a stick g F is
 * absent and H* = H(y*) is the steady hold torque (SPEED and PI drives have
 * no equilibrium in stick: A is singular, no certificate). With
 * A_L = A + g F'(w*) e_bit^T in energy-scaled coordinates (S A_L S^-1,
 * S = diag(ss_chain_coordinate_scale): twists by sqrt(k), speeds by
 * sqrt(J), ZTorque's torques by 1/sqrt(k_0); below, lambda_max and the
 * residual are those of the scaled solution P^, and P = S P^ S is the form
 * of V in the raw state), P^ solves the Lyapunov equation
 * A_L^T P + P A_L = -I by Bartels-Stewart (real Schur form of A_L by dgees,
 * the quasi-triangular equation by dtrsyl, back-transformed by plain products),
 * symmetrised; dpotrf proves P > 0; the residual R = A_L^T P + P A_L + I is
 * computed and eps = ||R||_F + (4m + 12) u ||A_L||_F ||P||_F (u the unit
 * roundoff: the rounding of R and of A) must be < 0.5. Then V = d^T P d
 * (d = y - y*) obeys V' <= -a V + b V^{3/2}, a = (1 - eps)/lambda_max(P)
 * (dsyev's largest eigenvalue plus m u ||P||_F), b = sqrt(g^T P g) M kappa^2,
 * kappa = sqrt(e_bit^T P^-1 e_bit) (|dw| <= kappa sqrt V), M = sup |T''| over
 * |w| >= |w*|/2 = (T_S - T_K)/omega_s^2 e^{-|w*|/(2 omega_s)} (exponential law;
 * 0 for Coulomb): the friction's remainder |F(w* + dw) - F(w*) - F'(w*) dw|
 * <= M dw^2 / 2. So V <= rho is invariant, V -> 0 and the bit never stops,
 * for rho = min((|w*|/(2 kappa))^2, 0.98 (a/b)^2) (Coulomb: (0.9 |w*|/kappa)^2).
 * A stick is linear: V decreases, |H - H*| <= kappa_H sqrt V(t0),
 * kappa_H = sqrt(h^T P^-1 h), h the hold torque's row; proven when
 * |H*| + kappa_H sqrt V(t0) < T_S - 1e-8 (T_S + |H*|). CVODE's state is not
 * exact: its error is taken as e_i = 1000 (atol + rtol |y_i|) per component
 * (its tolerances bound the local error; the global error measured in
 * tests/test_chain_cvode.c is some tens of times larger), so V is used as
 * (sqrt V + sqrt(lambda_max) ||e||_2)^2, and a slip must have it
 * <= rho (1 - 1e-6). This margin is a stated assumption on CVODE's accuracy,
 * not a proven bound. Other speed-dependent laws (no T'' bound known here),
 * unstable or singular phases and reduced systems
 * above CERT_MAX_DIM states (the O(m^3) setup) get no certificate.
 */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "chain/chain_certify.h"
#include "core/error.h"

/* LAPACK (reference Fortran ABI, hidden character lengths last). The
 * library links LAPACK only, not BLAS: the products below are plain loops. */
typedef int (*cert_select_fn)(const double *wr, const double *wi);
extern void dgees_(const char *jobvs, const char *sort, cert_select_fn select, const int *n, double *a, const int *lda,
                   int *sdim, double *wr, double *wi, double *vs, const int *ldvs, double *work, const int *lwork,
                   int *bwork, int *info, size_t len_jobvs, size_t len_sort);
extern void dtrsyl_(const char *trana, const char *tranb, const int *isgn, const int *m, const int *n, const double *a,
                    const int *lda, const double *b, const int *ldb, double *c, const int *ldc, double *scale,
                    int *info, size_t len_trana, size_t len_tranb);
extern void dgesv_(const int *n, const int *nrhs, double *a, const int *lda, int *ipiv, double *b, const int *ldb,
                   int *info);
extern void dpotrf_(const char *uplo, const int *n, double *a, const int *lda, int *info, size_t len_uplo);
extern void dpotrs_(const char *uplo, const int *n, const int *nrhs, const double *a, const int *lda, double *b,
                    const int *ldb, int *info, size_t len_uplo);
extern void dsyev_(const char *jobz, const char *uplo, const int *n, double *a, const int *lda, double *w,
                   double *work, const int *lwork, int *info, size_t len_jobz, size_t len_uplo);

#define CERT_MAX_DIM 1024      /* reduced states; the setup is O(m^3) */
#define CERT_EPS_MAX 0.5       /* largest Lyapunov residual accepted */
#define CERT_CVODE_ERROR 1000.0 /* CVODE's global error, in local tolerances */
#define CERT_RHO_MARGIN 1e-6
#define CERT_INVARIANCE 0.98   /* of the largest rho where V' < 0 */

enum { KIND_STICK, KIND_FORWARD, KIND_BACKWARD, KINDS };

typedef struct cert_kind {
    int state;       /* 0 not prepared, 1 certificate, -1 none */
    int m;           /* reduced size */
    size_t *idx;     /* [m] shared index of reduced component j */
    double *ystar;   /* [m] equilibrium */
    double *p;       /* [m*m] P, column-major */
    double *scale;   /* [m] s_j = ss_chain_coordinate_scale of component j: P = S P^ S */
    double lam;      /* upper bound of lambda_max(P^), P^ the Lyapunov solution in scaled coordinates */
    double rho;      /* slip: the invariant level */
    double hstar;    /* stick: H* */
    double kappa_h;  /* stick: sqrt(h^T P^-1 h) */
} cert_kind;

struct ss_chain_cert {
    const ss_chain *c;
    double rtol, atol;
    cert_kind kind[KINDS];
    double *d; /* [state size] workspace */
};

ss_chain_cert *ss_chain_cert_create(const ss_chain *c, double rtol, double atol)
{
    ss_chain_cert *k = calloc(1, sizeof *k);
    if (!k)
        return NULL;
    k->c = c;
    k->rtol = rtol;
    k->atol = atol;
    k->d = malloc(ss_chain_state_size(c) * sizeof *k->d);
    if (!k->d) {
        free(k);
        return NULL;
    }
    return k;
}

static void kind_free(cert_kind *q)
{
    free(q->idx);
    free(q->ystar);
    free(q->p);
    free(q->scale);
    memset(q, 0, sizeof *q);
}

void ss_chain_cert_free(ss_chain_cert *k)
{
    if (!k)
        return;
    for (int i = 0; i < KINDS; i++)
        kind_free(&k->kind[i]);
    free(k->d);
    free(k);
}

static double frob(const double *a, size_t len)
{
    double s = 0.0;
    for (size_t i = 0; i < len; i++)
        s += a[i] * a[i];
    return sqrt(s);
}

/* c = alpha op(a) b + beta c for m x m column-major matrices, op(a) = a or
 * a^T (ta), and b or b^T (tb). O(m^3), as the Schur form itself. */
static void matmul(int m, int ta, int tb, double alpha, const double *a, const double *b, double beta, double *c)
{
    const size_t n = (size_t)m;
    for (size_t j = 0; j < n; j++)
        for (size_t i = 0; i < n; i++) {
            double s = 0.0;
            for (size_t l = 0; l < n; l++)
                s += (ta ? a[l + i * n] : a[i + l * n]) * (tb ? b[j + l * n] : b[l + j * n]);
            c[i + j * n] = alpha * s + (beta != 0.0 ? beta * c[i + j * n] : 0.0);
        }
}

/* P of A_L^T P + P A_L = -I (Bartels-Stewart), its residual eps, its Cholesky
 * factor (lower, in chol) and lambda_max's bound. 1 done, 0 no certificate
 * (unstable, residual too large, P not positive), -1 out of memory. a is
 * preserved; p and chol are [m*m]. */
static int lyapunov(int m, const double *a, double *p, double *chol, double *lam)
{
    size_t mm = (size_t)m * (size_t)m;
    double *t = malloc(mm * sizeof *t), *q = malloc(mm * sizeof *q), *x = malloc(mm * sizeof *x);
    double *wr = malloc((size_t)m * sizeof *wr), *wi = malloc((size_t)m * sizeof *wi);
    double *work = NULL;
    int res = -1, info = 0, sdim = 0, lwork = -1, bwork = 0, isgn = 1;
    if (!t || !q || !x || !wr || !wi)
        goto out;
    memcpy(t, a, mm * sizeof *t);
    double wq = 0.0;
    dgees_("V", "N", NULL, &m, t, &m, &sdim, wr, wi, q, &m, &wq, &lwork, &bwork, &info, 1, 1);
    lwork = info == 0 ? (int)wq : 3 * m;
    if (lwork < 3 * m)
        lwork = 3 * m;
    if (!(work = malloc((size_t)lwork * sizeof *work)))
        goto out;
    dgees_("V", "N", NULL, &m, t, &m, &sdim, wr, wi, q, &m, work, &lwork, &bwork, &info, 1, 1);
    res = 0;
    if (info != 0)
        goto out;
    double na = frob(a, mm);
    for (int i = 0; i < m; i++)
        if (!(wr[i] < -1e-12 * na))
            goto out; /* not stable with a margin */
    /* T^T X + X T = scale (-I), P = Q X Q^T / scale */
    memset(x, 0, mm * sizeof *x);
    for (int i = 0; i < m; i++)
        x[(size_t)i * (size_t)m + (size_t)i] = -1.0;
    double scale = 1.0;
    dtrsyl_("T", "N", &isgn, &m, &m, t, &m, t, &m, x, &m, &scale, &info, 1, 1);
    if (info != 0 || !(scale > 0.0))
        goto out;
    double inv = 1.0 / scale;
    matmul(m, 0, 0, inv, q, x, 0.0, t);
    matmul(m, 0, 1, 1.0, t, q, 0.0, p);
    for (int j = 0; j < m; j++)
        for (int i = 0; i < j; i++) {
            double s = 0.5 * (p[(size_t)i + (size_t)j * m] + p[(size_t)j + (size_t)i * m]);
            p[(size_t)i + (size_t)j * m] = p[(size_t)j + (size_t)i * m] = s;
        }
    /* R = A^T P + P A + I */
    matmul(m, 1, 0, 1.0, a, p, 0.0, x);
    matmul(m, 0, 0, 1.0, p, a, 1.0, x);
    for (int i = 0; i < m; i++)
        x[(size_t)i * (size_t)m + (size_t)i] += 1.0;
    double np = frob(p, mm);
    double eps = frob(x, mm) + (4.0 * m + 12.0) * DBL_EPSILON * na * np;
    if (!(eps < CERT_EPS_MAX) || !isfinite(np))
        goto out;
    memcpy(chol, p, mm * sizeof *chol);
    dpotrf_("L", &m, chol, &m, &info, 1);
    if (info != 0)
        goto out;
    /* lambda_max(P): dsyev's largest eigenvalue plus its rounding */
    memcpy(t, p, mm * sizeof *t);
    lwork = -1;
    dsyev_("N", "L", &m, t, &m, wr, &wq, &lwork, &info, 1, 1);
    lwork = info == 0 && (int)wq > 3 * m ? (int)wq : 3 * m;
    free(work);
    if (!(work = malloc((size_t)lwork * sizeof *work))) {
        res = -1;
        goto out;
    }
    dsyev_("N", "L", &m, t, &m, wr, work, &lwork, &info, 1, 1);
    double lmax = info == 0 ? wr[m - 1] + (double)m * DBL_EPSILON * np : np;
    *lam = fmin(lmax, np) / (1.0 - eps); /* a = (1 - eps) / lambda_max, folded in */
    res = 1;
out:
    free(t);
    free(q);
    free(x);
    free(wr);
    free(wi);
    free(work);
    return res;
}

/* u^T P^-1 u by the Cholesky factor (u [m], overwritten). */
static double inverse_form(int m, const double *chol, double *u)
{
    double *v = malloc((size_t)m * sizeof *v);
    if (!v)
        return NAN;
    memcpy(v, u, (size_t)m * sizeof *v);
    int one = 1, info = 0;
    dpotrs_("L", &m, &one, chol, &m, u, &m, &info, 1);
    double s = 0.0;
    for (int i = 0; i < m; i++)
        s += v[i] * u[i];
    free(v);
    return info == 0 && s >= 0.0 ? s : NAN;
}

static int kind_of(int phase)
{
    return phase == SS_PHASE_STICK ? KIND_STICK : phase > 0 ? KIND_FORWARD : KIND_BACKWARD;
}

/* Prepare the phase kind's certificate (header comment): q->state 1 or -1;
 * returns -1 out of memory, else 0. */
static int prepare(ss_chain_cert *k, int phase, const double *yguess)
{
    const ss_chain *c = k->c;
    cert_kind *q = &k->kind[kind_of(phase)];
    const size_t n = c->nodes, b = n - 1, ns = ss_chain_state_size(c);
    const int stick = phase == SS_PHASE_STICK, s = stick ? 0 : phase;
    const ss_friction_law *law = ss_friction_law_of(&c->friction);
    const int speed_law = law->speed_dependent != 0;
    q->state = -1;
    if (!stick && speed_law && law != &ss_friction_exponential)
        return 0;
    /* exponential slip under TORQUE drive: the equilibrium speed is a root
     * found from the current state; another try at the next check if none */
    const int torque_slip = !stick && speed_law && c->drive.mode == SS_DRIVE_TORQUE;
    if (stick && c->drive.mode != SS_DRIVE_TORQUE)
        return 0; /* no equilibrium: the twist grows */
    size_t cap = ns;
    q->idx = malloc(cap * sizeof *q->idx);
    if (!q->idx)
        return -1;
    int m = 0;
    for (size_t i = 0; i + 1 < n; i++)
        q->idx[m++] = SS_CHAIN_TWIST(c, i);
    for (size_t i = 0; i < n; i++)
        if (!(i == 0 && c->drive.mode == SS_DRIVE_SPEED) && !(i == b && stick))
            q->idx[m++] = SS_CHAIN_SPEED(c, i);
    if (ss_drive_is_pi(&c->drive))
        q->idx[m++] = SS_CHAIN_INTEGRAL(c);
    if (ss_drive_has_filters(&c->drive)) {
        q->idx[m++] = SS_CHAIN_LOWPASS(c);
        q->idx[m++] = SS_CHAIN_HIGHPASS(c);
    }
    q->m = m;
    if (m < 1 || m > CERT_MAX_DIM)
        return 0;
    int ib = -1; /* w_bit's reduced index (slip) */
    for (int j = 0; j < m; j++)
        if (q->idx[j] == SS_CHAIN_SPEED(c, b))
            ib = j;
    size_t mm = (size_t)m * (size_t)m;
    double *a = malloc(mm * sizeof *a), *chol = malloc(mm * sizeof *chol), *rhs = malloc(2 * (size_t)m * sizeof *rhs);
    double *x = malloc(ns * sizeof *x), *dx = malloc(ns * sizeof *dx), *x0 = malloc(ns * sizeof *x0);
    int *ipiv = malloc((size_t)m * sizeof *ipiv);
    q->ystar = malloc((size_t)m * sizeof *q->ystar);
    q->p = malloc(mm * sizeof *q->p);
    q->scale = malloc((size_t)m * sizeof *q->scale);
    int res = -1;
    if (!a || !chol || !rhs || !x || !dx || !x0 || !ipiv || !q->ystar || !q->p || !q->scale)
        goto out;
    res = 0;
    const int dphase = stick ? SS_PHASE_STICK : s;
    /* the linear part: the chain with its drive's constants zeroed */
    ss_chain lin = *c;
    lin.drive.speed = 0.0;
    lin.drive.torque = 0.0;
    memset(x, 0, ns * sizeof *x);
    for (int j = 0; j < m; j++) {
        x[q->idx[j]] = 1.0;
        ss_chain_derivative(&lin, dphase, 0.0, x, dx);
        x[q->idx[j]] = 0.0;
        for (int i = 0; i < m; i++)
            a[(size_t)i + (size_t)j * m] = dx[q->idx[i]];
    }
    /* f at the reduced origin (w_0 = speed under SPEED drive) */
    ss_chain_initial_state(c, x0);
    ss_chain_derivative(c, dphase, 0.0, x0, dx);
    double fstar = 0.0, wstar = 0.0;
    int one = 1, two = 2, info = 0;
    if (torque_slip && ib >= 0) {
        /* y*(F) = y0 + F y1: A y0 = -f, A y1 = -g; its bit speed w(F) must
         * give F = F(w): Newton on w - y0_b - F(w) y1_b from the state's w_bit */
        for (int i = 0; i < m; i++) {
            rhs[i] = -dx[q->idx[i]];
            rhs[m + i] = i == ib ? -1.0 / c->inertia[b] : 0.0;
        }
        memcpy(chol, a, mm * sizeof *chol);
        dgesv_(&m, &two, chol, &m, ipiv, rhs, &m, &info);
        if (info != 0)
            goto out;
        double y0b = rhs[ib], y1b = rhs[m + ib], w = yguess[SS_CHAIN_SPEED(c, b)];
        int conv = 0;
        for (int it = 0; it < 100 && (double)s * w > 0.0 && !conv; it++) {
            double phi = w - y0b - ss_chain_slip_friction(c, s, w) * y1b;
            double dphi = 1.0 + law->kinetic_slope(&c->friction, fabs(w)) * y1b;
            double step = phi / dphi;
            if (!isfinite(step))
                break;
            w -= step;
            conv = fabs(step) <= 1e-14 * fabs(w);
        }
        if (!conv || !((double)s * w > 0.0))
            goto out;
        wstar = w;
        fstar = ss_chain_slip_friction(c, s, wstar);
        for (int i = 0; i < m; i++)
            q->ystar[i] = rhs[i] + fstar * rhs[m + i];
    } else if (!stick) {
        if (ib < 0)
            goto out;
        wstar = speed_law ? c->drive.speed : (double)s; /* Coulomb: F does not depend on it */
        if (!((double)s * wstar > 0.0))
            goto out;
        fstar = ss_chain_slip_friction(c, s, wstar);
    }
    if (!torque_slip) {
        for (int i = 0; i < m; i++)
            rhs[i] = -dx[q->idx[i]] - (i == ib ? fstar / c->inertia[b] : 0.0);
        memcpy(chol, a, mm * sizeof *chol);
        dgesv_(&m, &one, chol, &m, ipiv, rhs, &m, &info);
        if (info != 0)
            goto out;
        memcpy(q->ystar, rhs, (size_t)m * sizeof *rhs);
    }
    for (int i = 0; i < m; i++)
        if (!isfinite(q->ystar[i]))
            goto out;
    double M = 0.0;
    if (!stick) {
        if (speed_law) {
            if (!(fabs(q->ystar[ib] - wstar) <= 1e-8 * fabs(wstar)))
                goto out;
            /* A_L = A + g F'(w*) e_bit^T, F' = -T'(|w*|) */
            a[(size_t)ib + (size_t)ib * m] -= law->kinetic_slope(&c->friction, fabs(wstar)) / c->inertia[b];
            const ss_friction *fr = &c->friction;
            double om = fr->stribeck_speed;
            M = (fr->static_torque - fr->kinetic_torque) / (om * om) * exp(-0.5 * fabs(wstar) / om);
        } else {
            wstar = q->ystar[ib];
            if (!((double)s * wstar > 0.0))
                goto out;
        }
    }
    /* in energy-scaled coordinates y^ = S y (twists, speeds and torques of
     * very different sizes otherwise make P's rounding bound fail) */
    for (int j = 0; j < m; j++)
        q->scale[j] = ss_chain_coordinate_scale(c, q->idx[j]);
    for (int j = 0; j < m; j++)
        for (int i = 0; i < m; i++)
            a[(size_t)i + (size_t)j * m] *= q->scale[i] / q->scale[j];
    int ly = lyapunov(m, a, q->p, chol, &q->lam);
    if (ly < 0) {
        res = -1;
        goto out;
    }
    if (ly == 0)
        goto out;
    /* P = S P^ S; chol stays P^'s (u^T P^-1 u = (S^-1 u)^T P^-1 (S^-1 u)) */
    for (int j = 0; j < m; j++)
        for (int i = 0; i < m; i++)
            q->p[(size_t)i + (size_t)j * m] *= q->scale[i] * q->scale[j];
    /* kappa^2 = u^T P^-1 u of the output row u */
    for (int i = 0; i < m; i++)
        rhs[i] = 0.0;
    if (stick) {
        memset(x, 0, ns * sizeof *x);
        for (int j = 0; j < m; j++) {
            x[q->idx[j]] = 1.0;
            rhs[j] = ss_chain_hold_torque(&lin, x) / q->scale[j];
            x[q->idx[j]] = 0.0;
        }
        double kh2 = inverse_form(m, chol, rhs);
        if (!isfinite(kh2))
            goto out;
        memcpy(x, x0, ns * sizeof *x);
        for (int j = 0; j < m; j++)
            x[q->idx[j]] += q->ystar[j];
        q->hstar = ss_chain_hold_torque(c, x);
        q->kappa_h = sqrt(kh2) * (1.0 + 1e-12);
        if (!(fabs(q->hstar) < c->friction.static_torque))
            goto out;
    } else {
        rhs[ib] = 1.0 / q->scale[ib];
        double k2 = inverse_form(m, chol, rhs);
        if (!(k2 > 0.0) || !isfinite(k2))
            goto out;
        double kappa = sqrt(k2) * (1.0 + 1e-12), ws = fabs(wstar);
        if (M > 0.0) {
            double gpg = q->p[(size_t)ib + (size_t)ib * m] / (c->inertia[b] * c->inertia[b]);
            double alpha = 1.0 / q->lam, beta = sqrt(gpg) * M * k2 * (1.0 + 1e-12);
            double r1 = alpha / beta, rw = 0.5 * ws / kappa;
            q->rho = fmin(rw * rw, CERT_INVARIANCE * r1 * r1);
        } else {
            double rw = 0.9 * ws / kappa;
            q->rho = rw * rw;
        }
        if (!(q->rho > 0.0) || !isfinite(q->rho))
            goto out;
    }
    q->state = 1;
out:
    free(a);
    free(chol);
    free(rhs);
    free(x);
    free(dx);
    free(x0);
    free(ipiv);
    if (q->state != 1) {
        int m_keep = q->m;
        kind_free(q);
        q->m = m_keep;
        q->state = torque_slip && res == 0 ? 0 : -1;
    }
    return res;
}

/* V(y) and sqrt(lambda_max) ||e||_2, the margin of CVODE's error. */
static double level_of(ss_chain_cert *k, const cert_kind *q, const double *y, double *err_root)
{
    const int m = q->m;
    double *d = k->d, e2 = 0.0;
    for (int i = 0; i < m; i++) {
        double yi = y[q->idx[i]];
        d[i] = yi - q->ystar[i];
        double e = CERT_CVODE_ERROR * (k->atol + k->rtol * fabs(yi)) * q->scale[i];
        e2 += e * e;
    }
    double v = 0.0;
    for (int j = 0; j < m; j++) {
        const double *pj = q->p + (size_t)j * (size_t)m;
        double s = 0.0;
        for (int i = 0; i < m; i++)
            s += pj[i] * d[i];
        v += d[j] * s;
    }
    /* lam holds lambda_max(P^) / (1 - eps): e^T P e <= lam ||S e||^2 */
    *err_root = sqrt(q->lam * e2);
    return fmax(v, 0.0);
}

/* The phase's certificate, prepared on first use (*q set in every case):
 * 1 when it has one, 0 when not, or the error of the preparation. */
static int prepared(ss_chain_cert *k, int phase, const double *y, const cert_kind **q, ss_error *err)
{
    cert_kind *kind = &k->kind[kind_of(phase)];
    *q = kind;
    if (kind->state == 0 && prepare(k, phase, y) < 0) {
        kind->state = 0;
        return ss_error_set(err, SS_ERR_NOMEM, "", "cvode path: out of memory (certificate of %d states)", kind->m);
    }
    return kind->state == 1;
}

int ss_chain_cert_check(ss_chain_cert *k, int phase, const double *y, ss_error *err)
{
    const cert_kind *q;
    int st = prepared(k, phase, y, &q, err);
    if (st != 1)
        return st;
    double er, v = level_of(k, q, y, &er);
    double root = sqrt(v) + er;
    if (phase == SS_PHASE_STICK) {
        double ts = k->c->friction.static_torque;
        return fabs(q->hstar) + q->kappa_h * root < ts - 1e-8 * (ts + fabs(q->hstar));
    }
    return root * root <= q->rho * (1.0 - CERT_RHO_MARGIN);
}

int ss_chain_cert_level(ss_chain_cert *k, int phase, const double *y, double *v, double *level, ss_error *err)
{
    const cert_kind *q;
    int st = prepared(k, phase, y, &q, err);
    if (st != 1)
        return st;
    double er;
    *v = level_of(k, q, y, &er);
    *level = phase == SS_PHASE_STICK ? INFINITY : q->rho;
    return 1;
}
