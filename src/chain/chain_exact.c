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
 * (V^-1 by zgetrf/zgetrs, a block of columns at a time). In modal coordinates eta = V^-1 y, a phase from eta0 is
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
 * O(m^2) projection; per grid sample and per search step O(N_OUT) for each
 * term that has not decayed: real eigenvalues are summed in real
 * arithmetic, in ascending order, so that the terms whose e^{l s} is
 * exactly 0 (a stiff mode long after the switch) are a prefix whose
 * constant contributions (-beta/l) are summed once per phase. Memory: V
 * and V^-1 are kept in real form (a real eigenvalue's row of V^-1 only by
 * its real part: its imaginary part is rounding that no output sees), m^2
 * doubles each per phase, A by its O(m) entries; the decomposition needs
 * 2 m^2 doubles more (the complex V's LU factors; dgeev works on A in
 * the place of V^-1), so a run peaks at about 6 m^2 doubles, 192 n^2
 * bytes. Workspaces are allocated once per run.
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
extern void zgetrf_(const int *m, const int *n, double complex *a, const int *lda, int *ipiv, int *info);
extern void zgetrs_(const char *trans, const int *n, const int *nrhs, const double complex *a, const int *lda,
                    const int *ipiv, double complex *b, const int *ldb, int *info, size_t len_trans);

#define COND_MAX 1e7 /* refused above: cond_1 of the energy-scaled V */
#define TIE_ULPS 32.0      /* tie margin, ulps of the terms */
#define MAX_ORDER 4        /* derivatives tried when a phase starts on its boundary */
#define MAX_SEARCH 50000000L /* search steps per phase before giving up */
#define DEAD_Z (-745.5)    /* exp(z) is exactly 0 below about -745.13: a term decayed to nothing */

enum { O_WB, O_BITTQ, O_W0, O_MOTOR, O_SURF, O_TWIST, O_HOLD, N_OUT };

typedef struct xmode {
    int phase; /* SS_PHASE_STICK or SS_PHASE_SLIP_FORWARD (slip in either direction) */
    int m;     /* reduced size */
    int nr, nc; /* real terms; complex terms (the first of each conjugate pair) */
    int *idx;  /* [m] full-state index of each reduced coordinate */
    double *scale; /* [m] energy scaling */
    int *acs, *ari; /* A by columns, unscaled: column j is entries acs[j] .. acs[j+1]-1 */
    double *av;     /* of rows ari[] and values av[] (A has O(m) of them) */
    double *f[2];   /* [m] forcing: stick / forward slip, backward slip */
    double *c[N_OUT]; /* [m] output rows on the unscaled reduced state */
    double d[N_OUT];  /* output constants (the fixed coordinates) */
    double *V; /* [m*m] right eigenvectors, scaled coordinates, column-major, in dgeev's real form
                  (a pair x +- iy as its columns x and y) */
    double *W; /* [m*m] V^-1 of that real form, row j at W + j*m */
    /* real terms, eigenvalue ascending, so that at any s > 0 the terms decayed to 0 are a prefix */
    int *jr;              /* [nr] column of V */
    double *lr, *ilr;     /* [nr] eigenvalue, 1 / eigenvalue (0 for 0) */
    double *gr[2];        /* [nr] modal forcing */
    double *Rr;           /* [nr*N_OUT] output rows in modal coordinates, term-major */
    /* complex terms (each counts twice: the conjugate is not stored) */
    int *jc;                       /* [nc] first column of the pair */
    double complex *lc, *ilc;      /* [nc] */
    double complex *gc[2];         /* [nc] */
    double complex *Rc;            /* [nc*N_OUT] */
    double grow;                   /* max Re l_k if > 0, else 0 */
} xmode;

typedef struct xrun {
    const ss_chain *c;
    size_t ns; /* full state size */
    xmode mode[2];
    /* phase */
    const xmode *md;
    int phase;
    double t0, friction;
    double *y0; /* [ns] full state at the phase start */
    int ev_out;
    /* real terms: eta0, alpha and beta of every output (term-major), and of
     * the event output gamma = alpha l + beta, |alpha|, |beta|, |gamma l| */
    const double *gr;
    double *er, *alr, *ber, *gar, *aar, *abr, *m2r;
    /* the terms decayed to 0 (a prefix of k terms) as constants: the outputs
     * (kr[k*N_OUT + o]), the bit angle th0[k] + s th1[k], the event
     * output's magnitude mg[k] */
    double *kr, *th0, *th1, *mg;
    /* complex terms, the same (weights 2 included in aac, abc, m2c) */
    const double complex *gc;
    double complex *ec, *alc, *bec, *gac;
    double *aac, *abc, *m2c;
    /* scratch */
    double *w1, *w2, *w3, *w4; /* [mmax] */
    double *y;                 /* [ns] */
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
    if (ss_drive_is_pi(&c->drive))
        idx[m++] = (int)SS_CHAIN_INTEGRAL(c);
    if (ss_drive_has_filters(&c->drive)) {
        idx[m++] = (int)SS_CHAIN_LOWPASS(c);
        idx[m++] = (int)SS_CHAIN_HIGHPASS(c);
    }
    return m;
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
    free(md->ari);
    free(md->av);
    free(md->lc);
    free(md->V);
    free(md->W);
    memset(md, 0, sizeof *md);
}

typedef struct keyed {
    double key;
    int j;
} keyed;

static int keyed_order(const void *pa, const void *pb)
{
    const keyed *a = pa, *b = pb;
    if (a->key != b->key)
        return a->key < b->key ? -1 : 1;
    return (a->j > b->j) - (a->j < b->j);
}

/* A (by columns), f, the outputs and the energy-scaled A (column-major,
 * into a) from unit vectors on a linear copy of the chain. */
static int mode_matrices(const ss_chain *c, xmode *md, double *a, ss_error *err)
{
    size_t ns = ss_chain_state_size(c);
    int m = md->m, phase = md->phase;
    size_t cap = 8 * (size_t)m + 8, nnz = 0;
    double *y = calloc(ns, sizeof(double)), *dy = malloc(ns * sizeof(double)), out[N_OUT];
    md->ari = malloc(cap * sizeof *md->ari);
    md->av = malloc(cap * sizeof *md->av);
    int st = SS_OK;
    if (!y || !dy || !md->ari || !md->av) {
        st = ss_error_set(err, SS_ERR_NOMEM, "", "exact path: out of memory");
        goto done;
    }
    memset(a, 0, (size_t)m * (size_t)m * sizeof *a);
    ss_chain lin = *c;
    lin.drive.speed = 0.0;
    lin.drive.torque = 0.0;
    for (int j = 0; j < m; j++) {
        memset(y, 0, ns * sizeof *y);
        y[md->idx[j]] = 1.0;
        ss_chain_derivative(&lin, phase, 0.0, y, dy);
        md->acs[j] = (int)nnz;
        for (int i = 0; i < m; i++) {
            double v = dy[md->idx[i]];
            if (v == 0.0)
                continue;
            if (nnz == cap) {
                cap *= 2;
                int *ri = realloc(md->ari, cap * sizeof *ri);
                if (ri)
                    md->ari = ri;
                double *rv = realloc(md->av, cap * sizeof *rv);
                if (rv)
                    md->av = rv;
                if (!ri || !rv) {
                    st = ss_error_set(err, SS_ERR_NOMEM, "", "exact path: out of memory");
                    goto done;
                }
            }
            md->ari[nnz] = i;
            md->av[nnz++] = v;
            a[i + (size_t)j * m] = md->scale[i] * v / md->scale[j];
        }
        outputs_of(&lin, phase, y, out);
        for (int o = 0; o < N_OUT; o++)
            md->c[o][j] = out[o];
    }
    md->acs[m] = (int)nnz;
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
done:
    free(y);
    free(dy);
    return st;
}

static double dot(const double *x, const double *y, int n)
{
    double s = 0.0;
    for (int i = 0; i < n; i++)
        s += x[i] * y[i];
    return s;
}

static int mode_build(const ss_chain *c, int phase, xmode *md, ss_error *err)
{
    size_t ns = ss_chain_state_size(c);
    memset(md, 0, sizeof *md);
    md->phase = phase;
    md->idx = malloc((ns + 3 * ns + 2) * sizeof *md->idx);
    if (!md->idx)
        return ss_error_set(err, SS_ERR_NOMEM, "", "exact path: out of memory");
    int m = md->m = reduced_index(c, phase, md->idx);
    size_t mm = (size_t)m * (size_t)m;
    md->jr = md->idx + ns;
    md->jc = md->jr + ns;
    md->acs = md->jc + ns;
    md->scale = malloc((size_t)m * (7 + 2 * N_OUT) * sizeof(double));
    md->lc = malloc((size_t)m * (4 + N_OUT) * sizeof(double complex));
    md->V = malloc(mm * sizeof(double));
    md->W = malloc(mm * sizeof(double));
    double *wr = malloc(3 * (size_t)m * sizeof(double));
    int *ipiv = malloc((size_t)m * sizeof(int));
    keyed *order = malloc((size_t)m * sizeof *order);
    double *work = NULL;
    int st = SS_OK;
    if (!md->scale || !md->lc || !md->V || !md->W || !wr || !ipiv || !order) {
        st = ss_error_set(err, SS_ERR_NOMEM, "", "exact path: out of memory");
        goto done;
    }
    md->f[0] = md->scale + m;
    md->f[1] = md->f[0] + m;
    for (int o = 0; o < N_OUT; o++)
        md->c[o] = md->f[1] + m + (size_t)o * m;
    md->lr = md->c[N_OUT - 1] + m;
    md->ilr = md->lr + m;
    md->gr[0] = md->ilr + m;
    md->gr[1] = md->gr[0] + m;
    md->Rr = md->gr[1] + m;
    md->ilc = md->lc + m;
    md->gc[0] = md->ilc + m;
    md->gc[1] = md->gc[0] + m;
    md->Rc = md->gc[1] + m;
    for (int i = 0; i < m; i++)
        md->scale[i] = ss_chain_coordinate_scale(c, (size_t)md->idx[i]);
    /* W holds the energy-scaled A for dgeev (destroyed there), then V^-1. */
    double *a = md->W, *vr = md->V;
    st = mode_matrices(c, md, a, err);
    if (st)
        goto done;
    int info = 0, lwork = -1, one = 1;
    double wq = 0.0;
    double *wi = wr + m, *colsum = wi + m;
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
    /* The complex V (column j + 1 of a pair the conjugate of column j),
     * its LU factors, and V^-1 by blocks of columns of the identity (the
     * solve treats each column alone, so this is V^-1 of one zgesv). Kept
     * of V^-1: the real part of the row of a real eigenvalue (its imaginary
     * part is rounding, which no output sees: its column of V and its
     * output rows are real), the row of the first of each pair as its real
     * part (row j of W) and imaginary part (row j + 1). */
    double complex *Vf = malloc(mm * sizeof *Vf), *B = NULL;
    int nb = m < 64 ? m : 64;
    if (Vf)
        B = malloc((size_t)m * (size_t)nb * sizeof *B);
    if (!Vf || !B) {
        free(Vf);
        st = ss_error_set(err, SS_ERR_NOMEM, "", "exact path: out of memory");
        goto done;
    }
    for (int j = 0; j < m; j++) {
        if (wi[j] != 0.0 && j + 1 < m) {
            for (int i = 0; i < m; i++) {
                double re = vr[i + (size_t)j * m], im = vr[i + (size_t)(j + 1) * m];
                Vf[i + (size_t)j * m] = complex_of(re, im);
                Vf[i + (size_t)(j + 1) * m] = complex_of(re, -im);
            }
            j++;
        } else {
            for (int i = 0; i < m; i++)
                Vf[i + (size_t)j * m] = vr[i + (size_t)j * m];
        }
    }
    double vnorm = 0.0, vinorm = 0.0;
    for (int j = 0; j < m; j++) {
        double col = 0.0;
        for (int i = 0; i < m; i++)
            col += cabs(Vf[i + (size_t)j * m]);
        vnorm = fmax(vnorm, col);
    }
    zgetrf_(&m, &m, Vf, &m, ipiv, &info);
    double *W = md->W;
    for (int c0 = 0; c0 < m && info == 0; c0 += nb) {
        int w = m - c0 < nb ? m - c0 : nb;
        memset(B, 0, (size_t)m * (size_t)w * sizeof *B);
        for (int k = 0; k < w; k++)
            B[c0 + k + (size_t)k * m] = 1.0;
        zgetrs_("N", &m, &w, Vf, &m, ipiv, B, &m, &info, 1);
        for (int k = 0; k < w && info == 0; k++) {
            const double complex *col = B + (size_t)k * m;
            double sum = 0.0;
            for (int i = 0; i < m; i++)
                sum += cabs(col[i]);
            vinorm = fmax(vinorm, sum);
            for (int i = 0; i < m; i++) {
                W[(size_t)i * m + c0 + k] = creal(col[i]);
                if (wi[i] != 0.0 && i + 1 < m) {
                    W[(size_t)(i + 1) * m + c0 + k] = cimag(col[i]);
                    i++;
                }
            }
        }
    }
    free(Vf);
    free(B);
    double cond = vnorm * vinorm;
    if (info != 0 || !(cond <= COND_MAX)) {
        st = ss_error_set(err, SS_ERR_NUMERIC, "solver.method",
                          "exact path: the %s phase is not diagonalisable (eigenvector condition %.3g > %.0e); use cvode",
                          phase == SS_PHASE_STICK ? "stick" : "slip", info != 0 ? INFINITY : cond, COND_MAX);
        goto done;
    }

    /* The terms: real eigenvalues, ascending, and the first of each pair. */
    int nr = 0, nc = 0;
    md->grow = 0.0;
    for (int j = 0; j < m; j++) {
        if (wr[j] > md->grow)
            md->grow = wr[j];
        if (wi[j] != 0.0 && j + 1 < m) {
            md->jc[nc] = j;
            md->lc[nc] = complex_of(wr[j], wi[j]);
            md->ilc[nc] = 1.0 / md->lc[nc];
            nc++;
            j++;
        } else {
            order[nr++] = (keyed){wr[j], j};
        }
    }
    qsort(order, (size_t)nr, sizeof *order, keyed_order);
    md->nr = nr;
    md->nc = nc;
    double *sf = colsum, *cs = wr + m; /* scaled forcing; output row over scale (wi is no longer needed) */
    for (int t = 0; t < nr; t++) {
        md->jr[t] = order[t].j;
        md->lr[t] = order[t].key;
        /* as the complex division of the general term, so that 1/l rounds alike */
        double complex lam = complex_of(order[t].key, 0.0);
        md->ilr[t] = order[t].key == 0.0 ? 0.0 : creal(1.0 / lam);
    }
    for (int dir = 0; dir < 2; dir++) {
        for (int i = 0; i < m; i++)
            sf[i] = md->scale[i] * md->f[dir][i];
        for (int t = 0; t < nr; t++)
            md->gr[dir][t] = dot(md->W + (size_t)md->jr[t] * m, sf, m);
        for (int t = 0; t < nc; t++) {
            const double *wj = md->W + (size_t)md->jc[t] * m;
            md->gc[dir][t] = complex_of(dot(wj, sf, m), dot(wj + m, sf, m));
        }
    }
    for (int o = 0; o < N_OUT; o++) {
        for (int i = 0; i < m; i++)
            cs[i] = md->c[o][i] / md->scale[i];
        for (int t = 0; t < nr; t++)
            md->Rr[(size_t)t * N_OUT + o] = dot(cs, md->V + (size_t)md->jr[t] * m, m);
        for (int t = 0; t < nc; t++) {
            const double *vj = md->V + (size_t)md->jc[t] * m;
            md->Rc[(size_t)t * N_OUT + o] = complex_of(dot(cs, vj, m), dot(cs, vj + m, m));
        }
    }
done:
    free(wr);
    free(ipiv);
    free(order);
    free(work);
    return st;
}

/* ---- closed forms -------------------------------------------------------- */

/* phi1(z) = sum_j z^j / (j+1)! and 2 phi2(z) = sum_j 2 z^j / (j+2)!, j < 20
 * (|z| < 1: the first term left out is below 1e-19 of the sum), as
 * correctly rounded coefficients for Horner's rule. */
static const double PHI1[20] = {1.0, 0.5, 0.16666666666666666, 0.041666666666666664, 0.008333333333333333,
                                0.001388888888888889, 0.0001984126984126984, 2.48015873015873e-05,
                                2.7557319223985893e-06, 2.755731922398589e-07, 2.505210838544172e-08,
                                2.08767569878681e-09, 1.6059043836821613e-10, 1.1470745597729725e-11,
                                7.647163731819816e-13, 4.779477332387385e-14, 2.8114572543455206e-15,
                                1.5619206968586225e-16, 8.22063524662433e-18, 4.110317623312165e-19};
static const double PHI2[20] = {1.0, 0.3333333333333333, 0.08333333333333333, 0.016666666666666666,
                                0.002777777777777778, 0.0003968253968253968, 4.96031746031746e-05,
                                5.5114638447971785e-06, 5.511463844797178e-07, 5.010421677088344e-08,
                                4.17535139757362e-09, 3.2118087673643227e-10, 2.294149119545945e-11,
                                1.5294327463639633e-12, 9.55895466477477e-14, 5.622914508691041e-15,
                                3.123841393717245e-16, 1.644127049324866e-17, 8.22063524662433e-19,
                                3.9145882126782525e-20};

/* For one term, z = l s: E = e^z, P = s phi1(z) = (e^z - 1)/l and, when Q is
 * not NULL, Q = s^2 phi2(z) = (e^z - 1 - z)/l^2 (by series for |z| < 1). */
static inline void real_basis(double l, double il, double s, double *E, double *P, double *Q)
{
    double z = l * s;
    double e = z < DEAD_Z ? 0.0 : exp(z);
    *E = e;
    if (fabs(z) < 1.0) {
        double h1 = PHI1[19];
        for (int j = 18; j >= 0; j--)
            h1 = h1 * z + PHI1[j];
        *P = s * h1;
        if (Q) {
            double h2 = PHI2[19];
            for (int j = 18; j >= 0; j--)
                h2 = h2 * z + PHI2[j];
            *Q = 0.5 * s * s * h2;
        }
    } else {
        *P = (e - 1.0) * il;
        if (Q)
            *Q = (*P - s) * il;
    }
}

static inline void complex_basis(double complex l, double complex il, double s, double complex *E,
                                 double complex *P, double complex *Q, double *ex)
{
    double complex z = l * s;
    double re = creal(z), im = cimag(z);
    double e = re < DEAD_Z ? 0.0 : exp(re);
    double complex ez = e == 0.0 ? 0.0 : complex_of(e * cos(im), e * sin(im));
    *E = ez;
    *ex = e;
    if (fabs(re) + fabs(im) < 1.0) {
        double h1r = PHI1[19], h1i = 0.0;
        for (int j = 18; j >= 0; j--) {
            double t = h1r * re - h1i * im + PHI1[j];
            h1i = h1r * im + h1i * re;
            h1r = t;
        }
        *P = s * complex_of(h1r, h1i);
        if (Q) {
            double h2r = PHI2[19], h2i = 0.0;
            for (int j = 18; j >= 0; j--) {
                double t = h2r * re - h2i * im + PHI2[j];
                h2i = h2r * im + h2i * re;
                h2r = t;
            }
            *Q = 0.5 * s * s * complex_of(h2r, h2i);
        }
    } else {
        *P = (ez - 1.0) * il;
        if (Q)
            *Q = (*P - s) * il;
    }
}

/* Re(a b) without the C99 Annex G checks of a full complex product. */
static inline double re_mul(double complex a, double complex b)
{
    return creal(a) * creal(b) - cimag(a) * cimag(b);
}

/* How many real terms have decayed to exactly 0 at s (a prefix). */
static int dead_prefix(const xmode *md, double s)
{
    if (!(s > 0.0))
        return 0;
    int lo = 0, hi = md->nr; /* lr[t] s < DEAD_Z for t < lo; not for t >= hi */
    while (lo < hi) {
        int mid = lo + (hi - lo) / 2;
        if (md->lr[mid] * s < DEAD_Z)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo;
}

/* Starts a phase at t0 from the full state y0. */
static void phase_setup(xrun *r, int phase, double t0, const double *y0)
{
    const ss_chain *c = r->c;
    const xmode *md = &r->mode[phase == SS_PHASE_STICK ? 0 : 1];
    int m = md->m, nr = md->nr, nc = md->nc, back = phase == SS_PHASE_SLIP_BACKWARD;
    r->md = md;
    r->phase = phase;
    r->t0 = t0;
    memcpy(r->y0, y0, r->ns * sizeof *y0);
    r->friction = phase == SS_PHASE_STICK ? 0.0 : ss_chain_slip_friction(c, phase, 1.0);
    r->gr = md->gr[back];
    r->gc = md->gc[back];
    int ev = r->ev_out = phase == SS_PHASE_STICK ? O_HOLD : O_WB;
    for (int i = 0; i < m; i++)
        r->w1[i] = md->scale[i] * y0[md->idx[i]];
    for (int o = 0; o < N_OUT; o++)
        r->kr[o] = 0.0;
    r->th0[0] = r->th1[0] = r->mg[0] = 0.0;
    for (int t = 0; t < nr; t++) {
        double e0 = r->er[t] = dot(md->W + (size_t)md->jr[t] * m, r->w1, m), g = r->gr[t];
        const double *R = md->Rr + (size_t)t * N_OUT;
        double *al = r->alr + (size_t)t * N_OUT, *be = r->ber + (size_t)t * N_OUT;
        double *k0 = r->kr + (size_t)t * N_OUT, *k1 = k0 + N_OUT;
        double il = md->ilr[t];
        for (int o = 0; o < N_OUT; o++) {
            al[o] = R[o] * e0;
            be[o] = R[o] * g;
            k1[o] = k0[o] + be[o] * -il; /* decayed: E = 0, P = -1/l */
        }
        r->gar[t] = al[ev] * md->lr[t] + be[ev];
        r->aar[t] = fabs(al[ev]);
        r->abr[t] = fabs(be[ev]);
        r->m2r[t] = fabs(r->gar[t] * md->lr[t]);
        /* decayed, the bit angle's term is al P + be Q with P = -1/l, Q = -(1/l + s)/l */
        r->th0[t + 1] = r->th0[t] + (al[O_WB] * -il + be[O_WB] * (-il * il));
        r->th1[t + 1] = r->th1[t] + be[O_WB] * -il;
        r->mg[t + 1] = r->mg[t] + r->abr[t] * fabs(il);
    }
    for (int t = 0; t < nc; t++) {
        const double *wj = md->W + (size_t)md->jc[t] * m;
        double complex e0 = r->ec[t] = complex_of(dot(wj, r->w1, m), dot(wj + m, r->w1, m));
        double complex g = r->gc[t];
        const double complex *R = md->Rc + (size_t)t * N_OUT;
        double complex *al = r->alc + (size_t)t * N_OUT, *be = r->bec + (size_t)t * N_OUT;
        for (int o = 0; o < N_OUT; o++) {
            al[o] = R[o] * e0;
            be[o] = R[o] * g;
        }
        r->gac[t] = al[ev] * md->lc[t] + be[ev];
        r->aac[t] = 2.0 * cabs(al[ev]);
        r->abc[t] = 2.0 * cabs(be[ev]);
        r->m2c[t] = 2.0 * cabs(r->gac[t] * md->lc[t]);
    }
}

/* The full state at s into the phase (r->y). */
static void state_at(xrun *r, double s)
{
    const xmode *md = r->md;
    int m = md->m, slip = r->phase != SS_PHASE_STICK;
    double *ys = r->w2, th = 0.0;
    memset(ys, 0, (size_t)m * sizeof *ys);
    for (int t = 0; t < md->nr; t++) {
        double E, P, Q;
        real_basis(md->lr[t], md->ilr[t], s, &E, &P, &Q);
        double eta = r->er[t] * E + r->gr[t] * P;
        const double *v = md->V + (size_t)md->jr[t] * m;
        for (int i = 0; i < m; i++)
            ys[i] += v[i] * eta;
        if (slip)
            th += r->alr[(size_t)t * N_OUT + O_WB] * P + r->ber[(size_t)t * N_OUT + O_WB] * Q;
    }
    for (int t = 0; t < md->nc; t++) {
        double complex E, P, Q;
        double ex;
        complex_basis(md->lc[t], md->ilc[t], s, &E, &P, &Q, &ex);
        double complex eta = r->ec[t] * E + r->gc[t] * P;
        double er = 2.0 * creal(eta), ei = 2.0 * cimag(eta);
        const double *x = md->V + (size_t)md->jc[t] * m, *yv = x + m;
        for (int i = 0; i < m; i++)
            ys[i] += x[i] * er - yv[i] * ei;
        if (slip)
            th += 2.0 * (re_mul(r->alc[(size_t)t * N_OUT + O_WB], P) + re_mul(r->bec[(size_t)t * N_OUT + O_WB], Q));
    }
    memcpy(r->y, r->y0, r->ns * sizeof *r->y);
    for (int i = 0; i < m; i++)
        r->y[md->idx[i]] = ys[i] / md->scale[i];
    if (slip)
        r->y[SS_CHAIN_BIT_ANGLE(r->c)] = r->y0[SS_CHAIN_BIT_ANGLE(r->c)] + th;
}

/* A grid sample at s into the phase, from the modal outputs: the terms
 * decayed to 0 by their constants, the others O(N_OUT) each. */
static void sample_at(xrun *r, double t, double s, ss_chain_sample *out)
{
    const xmode *md = r->md;
    int slip = r->phase != SS_PHASE_STICK, k0 = dead_prefix(md, s);
    double v[N_OUT], th = r->th0[k0] + s * r->th1[k0];
    for (int o = 0; o < N_OUT; o++)
        v[o] = r->kr[(size_t)k0 * N_OUT + o];
    for (int k = k0; k < md->nr; k++) {
        double E, P, Q = 0.0;
        real_basis(md->lr[k], md->ilr[k], s, &E, &P, slip ? &Q : NULL);
        const double *al = r->alr + (size_t)k * N_OUT, *be = r->ber + (size_t)k * N_OUT;
        for (int o = 0; o < N_OUT; o++)
            v[o] += al[o] * E + be[o] * P;
        th += al[O_WB] * P + be[O_WB] * Q;
    }
    for (int k = 0; k < md->nc; k++) {
        double complex E, P, Q = 0.0;
        double ex;
        complex_basis(md->lc[k], md->ilc[k], s, &E, &P, slip ? &Q : NULL, &ex);
        const double complex *al = r->alc + (size_t)k * N_OUT, *be = r->bec + (size_t)k * N_OUT;
        for (int o = 0; o < N_OUT; o++)
            v[o] += 2.0 * (re_mul(al[o], E) + re_mul(be[o], P));
        th += 2.0 * (re_mul(al[O_WB], P) + re_mul(be[O_WB], Q));
    }
    for (int o = 0; o < N_OUT; o++)
        v[o] += md->d[o];
    out->t = t;
    out->bit_angle = r->y0[SS_CHAIN_BIT_ANGLE(r->c)] + (slip ? th : 0.0);
    out->bit_speed = slip ? v[O_WB] : 0.0;
    out->bit_torque = v[O_BITTQ];
    out->friction_torque = slip ? -r->friction : v[O_HOLD]; /* T_f, as ss_chain_sample_fill */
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
        v[i] = f[i];
        mag[i] = fabs(f[i]);
    }
    for (int j = 0; j < m; j++) {
        double yj = r->y0[md->idx[j]];
        for (int q = md->acs[j]; q < md->acs[j + 1]; q++) {
            double a = md->av[q] * yj;
            v[md->ari[q]] += a;
            mag[md->ari[q]] += fabs(a);
        }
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
        memset(nv, 0, (size_t)m * sizeof *nv);
        memset(nmag, 0, (size_t)m * sizeof *nmag);
        for (int j = 0; j < m; j++)
            for (int q = md->acs[j]; q < md->acs[j + 1]; q++) {
                nv[md->ari[q]] += md->av[q] * v[j];
                nmag[md->ari[q]] += fabs(md->av[q]) * mag[j];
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
    double acc = 0.0;
    for (int t = 0; t < md->nr; t++) {
        double re = md->lr[t];
        acc += fabs(r->gar[t]) * pow(fabs(re), k - 1) * (re > 0.0 ? exp(re * h) : 1.0);
    }
    for (int t = 0; t < md->nc; t++) {
        double complex lam = md->lc[t];
        double re = creal(lam);
        acc += 2.0 * cabs(r->gac[t]) * pow(cabs(lam), k - 1) * (re > 0.0 ? exp(re * h) : 1.0);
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
    double a = md->d[o], a1 = 0.0, a2 = 0.0;
    for (int t = 0; t < md->nr; t++) {
        double E, P;
        real_basis(md->lr[t], md->ilr[t], s, &E, &P, NULL);
        double gE = r->gar[t] * E;
        a += r->alr[(size_t)t * N_OUT + o] * E + r->ber[(size_t)t * N_OUT + o] * P;
        a1 += gE;
        a2 += gE * md->lr[t];
    }
    for (int t = 0; t < md->nc; t++) {
        double complex E, P;
        double ex;
        complex_basis(md->lc[t], md->ilc[t], s, &E, &P, NULL, &ex);
        double complex gE = r->gac[t] * E;
        a += 2.0 * (re_mul(r->alc[(size_t)t * N_OUT + o], E) + re_mul(r->bec[(size_t)t * N_OUT + o], P));
        a1 += 2.0 * creal(gE);
        a2 += 2.0 * re_mul(gE, md->lc[t]);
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
    int o = r->ev_out;
    double hcap = md->grow > 0.0 ? 1.0 / md->grow : INFINITY;
    for (long it = 0; it < MAX_SEARCH; it++) {
        int k0 = dead_prefix(md, s);
        double L = md->d[o] + r->kr[(size_t)k0 * N_OUT + o], L1 = 0.0, mag = fabs(md->d[o]) + r->mg[k0], M2 = 0.0;
        for (int t = k0; t < md->nr; t++) {
            double E, P, re = md->lr[t];
            real_basis(re, md->ilr[t], s, &E, &P, NULL);
            L += r->alr[(size_t)t * N_OUT + o] * E + r->ber[(size_t)t * N_OUT + o] * P;
            L1 += r->gar[t] * E;
            mag += r->aar[t] * E + r->abr[t] * fabs(P);
            M2 += r->m2r[t] * E * (re > 0.0 ? exp(re * hcap) : 1.0);
        }
        for (int t = 0; t < md->nc; t++) {
            double complex E, P;
            double ex, re = creal(md->lc[t]);
            complex_basis(md->lc[t], md->ilc[t], s, &E, &P, NULL, &ex);
            L += 2.0 * (re_mul(r->alc[(size_t)t * N_OUT + o], E) + re_mul(r->bec[(size_t)t * N_OUT + o], P));
            L1 += 2.0 * re_mul(r->gac[t], E);
            mag += r->aac[t] * ex + r->abc[t] * (fabs(creal(P)) + fabs(cimag(P)));
            M2 += r->m2c[t] * ex * (re > 0.0 ? exp(re * hcap) : 1.0);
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
/* The bound B(s) of the comment above, over the real terms (weight 1) and
 * the complex ones (weight 2: the conjugate is not stored). */
static double transient_bound(const xrun *r, double s)
{
    const xmode *md = r->md;
    int o = r->ev_out;
    double b = 0.0;
    for (int t = 0; t < md->nr; t++) {
        size_t k = (size_t)t * N_OUT + o;
        b += fabs(r->alr[k] + r->ber[k] * md->ilr[t]) * exp(md->lr[t] * s);
    }
    for (int t = 0; t < md->nc; t++) {
        size_t k = (size_t)t * N_OUT + o;
        b += 2.0 * cabs(r->alc[k] + r->bec[k] * md->ilc[t]) * exp(creal(md->lc[t]) * s);
    }
    return b;
}

static double certified_after(const xrun *r)
{
    const xmode *md = r->md;
    int o = r->ev_out;
    double fstar = md->d[o], terms = fabs(md->d[o]), sigma = INFINITY;
    for (int t = 0; t < md->nr; t++) {
        if (!(md->lr[t] < 0.0))
            return INFINITY;
        size_t k = (size_t)t * N_OUT + o;
        double bl = r->ber[k] * md->ilr[t];
        fstar -= bl;
        terms += fabs(r->alr[k]) + fabs(bl);
        sigma = fmin(sigma, -md->lr[t]);
    }
    for (int t = 0; t < md->nc; t++) {
        double re = creal(md->lc[t]);
        if (!(re < 0.0))
            return INFINITY;
        size_t k = (size_t)t * N_OUT + o;
        double complex bl = r->bec[k] * md->ilc[t];
        fstar -= 2.0 * creal(bl);
        terms += 2.0 * (cabs(r->alc[k]) + cabs(bl));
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
    double b0 = transient_bound(r, 0.0);
    if (b0 < gap)
        return 0.0;
    /* B(s) <= b0 e^{-sigma s}: an upper end of the bracket. */
    double hi = log(b0 / gap) / sigma * 1.0000001, lo = 0.0;
    if (!(hi < 1e12))
        return INFINITY;
    for (int it = 0; it < 200 && hi - lo > 1e-6 * hi; it++) {
        double mid = 0.5 * (lo + hi);
        if (transient_bound(r, mid) < gap)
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
    /* a measured drive speed changes the forcing at every point: CVODE's */
    /* and a PI at its torque limit is a phase of another kind: CVODE's too */
    /* so is a bit's load over time (a schedule's) */
    return ss_friction_law_of(&c->friction)->speed_dependent == 0 && !c->load && !c->n_switches &&
           (c->drive.mode == SS_DRIVE_TORQUE || !c->drive.profile) &&
           !ss_drive_limited(&c->drive);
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
    /* doubles: y0, y; w1..w4; real terms er, alr, ber, gar, aar, abr, m2r,
     * kr, th0, th1, mg; complex terms aac, abc, m2c. Complex: ec, alc, bec, gac. */
    size_t nd = 2 * r.ns + 4 * mmax + (8 + 3 * N_OUT) * mmax + N_OUT + 3 + 3 * mmax;
    size_t nc = (2 + 2 * N_OUT) * mmax;
    r.y0 = malloc(nd * sizeof(double) + nc * sizeof(double complex));
    if (!r.y0) {
        run_free(&r);
        return ss_error_set(err, SS_ERR_NOMEM, "", "exact path: out of memory");
    }
    double complex *cb = (double complex *)(r.y0 + nd);
    r.ec = cb;
    r.alc = r.ec + mmax;
    r.bec = r.alc + (size_t)N_OUT * mmax;
    r.gac = r.bec + (size_t)N_OUT * mmax;
    r.y = r.y0 + r.ns;
    r.w1 = r.y + r.ns;
    r.w2 = r.w1 + mmax;
    r.w3 = r.w2 + mmax;
    r.w4 = r.w3 + mmax;
    r.er = r.w4 + mmax;
    r.alr = r.er + mmax;
    r.ber = r.alr + (size_t)N_OUT * mmax;
    r.gar = r.ber + (size_t)N_OUT * mmax;
    r.aar = r.gar + mmax;
    r.abr = r.aar + mmax;
    r.m2r = r.abr + mmax;
    r.kr = r.m2r + mmax;
    r.th0 = r.kr + (size_t)N_OUT * (mmax + 1);
    r.th1 = r.th0 + mmax + 1;
    r.mg = r.th1 + mmax + 1;
    r.aac = r.mg + mmax + 1;
    r.abc = r.aac + mmax;
    r.m2c = r.abc + mmax;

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
