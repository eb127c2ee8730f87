/*
 * Undamped natural frequencies of the lumped string (ss_chain_natural_frequencies
 * in chain.h): K phi = omega^2 M phi over the nodes that move.
 *
 * M = diag(inertia); K is tridiagonal from the springs: spring i (stiffness
 * k_i, joining nodes i and i+1) adds k_i to K[i][i] and K[i+1][i+1] and -k_i
 * to K[i][i+1] = K[i+1][i]. A fixed end removes its node (top: node 0, the
 * drive turning at constant speed; bit: node n-1, stuck): its row and column
 * go, its spring stays as a spring to the ground. The damping and ground
 * damping arrays are not used (undamped modes).
 *
 * With m = diag(M) of the moving nodes, A = M^-1/2 K M^-1/2 is symmetric
 * tridiagonal with the same eigenvalues lambda = omega^2:
 *     A[i][i]   = K[i][i] / m_i,
 *     A[i][i+1] = -k / sqrt(m_i m_{i+1}),
 * solved by LAPACK dstev (eigenvalues only, ascending).
 *
 * Zero (rigid-body) modes. The chain is connected (every k_i > 0), so K has
 * a null space only when both ends are free: exactly one mode, all nodes
 * turning together. dstev's eigenvalues are exact for a matrix within about
 * eps ||A|| of A, so the rigid mode comes out as some |lambda| of order
 * eps lambda_max, not 0. An eigenvalue is taken as zero when
 *     |lambda| <= ZERO_TOL * m_count * lambda_max,   ZERO_TOL = 16 eps,
 * (m_count the matrix order: a pessimistic bound on the growth of the
 * backward error; measured with dstev on uniform chains and on chains with
 * inertias and stiffnesses spread over a factor 55, of 2 to 10^4 nodes,
 * the rigid mode's |lambda| / lambda_max stayed below 2.2 eps). The number of such eigenvalues
 * must be what the theory says (1 with both ends free, else 0); otherwise
 * the lowest elastic mode is not resolved from zero at double precision (a
 * chain whose stiffness or inertia ratios are extreme, or a free-free
 * uniform chain of more than about 10^5 nodes, where lambda_1 / lambda_max
 * ~ (pi / 2n)^2) and the call fails with SS_ERR_NUMERIC rather than drop or
 * return a meaningless mode. Negative eigenvalues beyond the tolerance
 * cannot occur for a positive semi-definite A and are reported the same way.
 *
 * Checks: this does not call ss_chain_check, which also validates the drive
 * and friction (irrelevant here; a chain fresh from ss_chain_from_sections
 * has them unset). It checks instead: chain with nodes >= 2 and arrays;
 * top and bit each SS_END_FIXED or SS_END_FREE; every stiffness finite and
 * > 0; the inertia of every moving node finite and > 0 (the inertia of a
 * fixed end's node is not used and not checked: under a constant-speed drive
 * inertia[0] may be 0); omega and found not NULL; count >= 1. On error
 * *found = 0 (when found is not NULL). omega[*found .. count-1] are left
 * untouched.
 */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "chain/chain_impl.h"
#include "core/error.h"

/* LAPACK: eigenvalues (JOBZ = 'N') of a symmetric tridiagonal matrix,
 * diagonal d[n], off-diagonal e[n-1] (destroyed); d gets them ascending.
 * The trailing size_t is the hidden length of the CHARACTER argument that
 * gfortran-built LAPACK expects (harmless for other builds). */
extern void dstev_(const char *jobz, const int *n, double *d, double *e, double *z, const int *ldz,
                   double *work, int *info, size_t jobz_len);

#define ZERO_TOL (16.0 * DBL_EPSILON)

static int check_inputs(const ss_chain *c, int top, int bit, const double *omega, size_t count,
                        const size_t *found, ss_error *err)
{
    if (!c || c->nodes < 2 || !c->inertia || !c->stiffness)
        return ss_error_set(err, SS_ERR_INPUT, "chain", "the string needs at least two nodes (drive and bit)");
    if (top != SS_END_FIXED && top != SS_END_FREE)
        return ss_error_set(err, SS_ERR_INPUT, "top", "top end %d: must be fixed (%d) or free (%d)", top,
                            SS_END_FIXED, SS_END_FREE);
    if (bit != SS_END_FIXED && bit != SS_END_FREE)
        return ss_error_set(err, SS_ERR_INPUT, "bit", "bit end %d: must be fixed (%d) or free (%d)", bit,
                            SS_END_FIXED, SS_END_FREE);
    if (!found || !omega)
        return ss_error_set(err, SS_ERR_INPUT, "", "natural frequencies: %s is NULL", found ? "omega" : "found");
    if (count == 0)
        return ss_error_set(err, SS_ERR_INPUT, "count", "count = 0: ask for at least one frequency");
    size_t n = c->nodes;
    if (n > (size_t)1 << 24)
        return ss_error_set(err, SS_ERR_INPUT, "chain", "%zu nodes: at most %zu", n, (size_t)1 << 24);
    char key[64];
    for (size_t i = 0; i + 1 < n; i++) {
        double k = c->stiffness[i];
        if (!isfinite(k) || !(k > 0.0)) {
            snprintf(key, sizeof key, "chain.stiffness.%zu", i + 1);
            return ss_error_set(err, SS_ERR_INPUT, key, "%s = %g: must be finite and > 0", key, k);
        }
    }
    size_t first = top == SS_END_FIXED ? 1 : 0, last = bit == SS_END_FIXED ? n - 2 : n - 1;
    for (size_t i = first; i <= last && i < n; i++) {
        double j = c->inertia[i];
        if (!isfinite(j) || !(j > 0.0)) {
            snprintf(key, sizeof key, "chain.inertia.%zu", i + 1);
            return ss_error_set(err, SS_ERR_INPUT, key, "%s = %g: must be finite and > 0 (node %zu moves%s)", key,
                                j, i + 1, i == 0 ? " with the top free" : "");
        }
    }
    return SS_OK;
}

int ss_chain_natural_frequencies(const ss_chain *c, int top, int bit, double *omega, size_t count, size_t *found,
                                 ss_error *err)
{
    if (found)
        *found = 0;
    int st = check_inputs(c, top, bit, omega, count, found, err);
    if (st)
        return st;
    size_t n = c->nodes;
    size_t first = top == SS_END_FIXED ? 1 : 0;
    size_t last = bit == SS_END_FIXED ? n - 2 : n - 1;
    if (last + 1 <= first) /* two nodes, both fixed: nothing moves */
        return SS_OK;
    size_t m = last - first + 1;
    double *d = malloc(m * sizeof *d);
    double *e = malloc((m > 1 ? m - 1 : 1) * sizeof *e);
    if (!d || !e) {
        free(d);
        free(e);
        return ss_error_set(err, SS_ERR_NOMEM, "", "out of memory for the modes of %zu nodes", m);
    }
    for (size_t r = 0; r < m; r++) {
        size_t i = first + r;
        double kii = (i > 0 ? c->stiffness[i - 1] : 0.0) + (i + 1 < n ? c->stiffness[i] : 0.0);
        d[r] = kii / c->inertia[i];
        if (r + 1 < m)
            e[r] = -c->stiffness[i] / sqrt(c->inertia[i] * c->inertia[i + 1]);
    }
    int order = (int)m, ldz = 1, info = 0;
    double z = 0.0, work = 0.0; /* not referenced with JOBZ = 'N' */
    dstev_("N", &order, d, e, &z, &ldz, &work, &info, 1);
    free(e);
    if (info != 0) {
        free(d);
        return ss_error_set(err, SS_ERR_NUMERIC, "",
                            "natural frequencies: LAPACK dstev failed (info %d) for %zu nodes", info, m);
    }
    double lmax = fabs(d[m - 1]) > fabs(d[0]) ? fabs(d[m - 1]) : fabs(d[0]);
    double tol = ZERO_TOL * (double)m * lmax;
    size_t zeros = 0;
    while (zeros < m && fabs(d[zeros]) <= tol)
        zeros++;
    size_t rigid = (top == SS_END_FREE && bit == SS_END_FREE) ? 1 : 0;
    /* zeros == rigid leaves at least one eigenvalue (m >= 2 when both ends are free). */
    if (zeros != rigid || !(d[zeros] > 0.0) || !isfinite(lmax)) {
        double low = d[0];
        free(d);
        return ss_error_set(err, SS_ERR_NUMERIC, "",
                            "natural frequencies: %zu eigenvalue(s) within %.3g of zero (expected %zu; lowest "
                            "%.17g, largest %.17g): the lowest mode is not resolved at double precision",
                            zeros, tol, rigid, low, lmax);
    }
    size_t k = 0;
    for (size_t r = zeros; r < m && k < count; r++)
        omega[k++] = sqrt(d[r]);
    free(d);
    *found = k;
    return SS_OK;
}
