/*
 * Internal: the GNU Scientific Library, loaded when a calculation needs it
 * (src/core/gsl_library.c). Only `fit` (nonlinear least squares) and the
 * quasi-random starting points need GSL, so the program does not load it at
 * every start: the calls are looked up with dlopen/dlsym on first use, their
 * types come from GSL's own headers. GSL's default error handler aborts the
 * process; it is switched off at loading, so every call reports by status.
 */
#ifndef STICKSLIP_GSL_LIBRARY_H
#define STICKSLIP_GSL_LIBRARY_H

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <gsl/gsl_qrng.h>
#include <gsl/gsl_vector.h>

#include "stickslip/core/status.h"

typedef struct ss_gsl_library {
    /* nonlinear least squares (gsl_multifit_nlinear.h) */
    const gsl_multifit_nlinear_type *trust;
    const gsl_multifit_nlinear_trs *trs_lm, *trs_lmaccel, *trs_dogleg;
    const gsl_multifit_nlinear_scale *scale_more;
    gsl_multifit_nlinear_parameters (*default_parameters)(void);
    gsl_multifit_nlinear_workspace *(*alloc)(const gsl_multifit_nlinear_type *T,
                                             const gsl_multifit_nlinear_parameters *params, size_t n, size_t p);
    void (*free)(gsl_multifit_nlinear_workspace *w);
    int (*init)(const gsl_vector *x, gsl_multifit_nlinear_fdf *fdf, gsl_multifit_nlinear_workspace *w);
    int (*driver)(size_t maxiter, double xtol, double gtol, double ftol,
                  void (*callback)(size_t iter, void *params, const gsl_multifit_nlinear_workspace *w),
                  void *callback_params, int *info, gsl_multifit_nlinear_workspace *w);
    gsl_matrix *(*jac)(const gsl_multifit_nlinear_workspace *w);
    gsl_vector *(*position)(const gsl_multifit_nlinear_workspace *w);
    gsl_vector *(*residual)(const gsl_multifit_nlinear_workspace *w);
    size_t (*niter)(const gsl_multifit_nlinear_workspace *w);
    int (*covar)(const gsl_matrix *J, double epsrel, gsl_matrix *covar);
    /* vectors and matrices */
    gsl_vector *(*vector_alloc)(size_t n);
    void (*vector_free)(gsl_vector *v);
    gsl_matrix *(*matrix_alloc)(size_t n1, size_t n2);
    void (*matrix_free)(gsl_matrix *m);
    /* quasi-random sequences (gsl_qrng.h) */
    const gsl_qrng_type *qrng_sobol, *qrng_niederreiter_2;
    gsl_qrng *(*qrng_alloc)(const gsl_qrng_type *T, unsigned int dimension);
    void (*qrng_free)(gsl_qrng *q);
    int (*qrng_get)(const gsl_qrng *q, double x[]);
    const char *(*strerror)(int gsl_errno);
    /* the standard normal's quantile (gsl_cdf.h) */
    double (*ugaussian_pinv)(double p);
} ss_gsl_library;

/* GSL's calls (loaded once per process); SS_ERR_IO when GSL cannot be
 * loaded. */
int ss_gsl_library_get(const ss_gsl_library **out, ss_error *err);

#endif
