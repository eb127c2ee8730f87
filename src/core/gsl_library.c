/*
 * GSL on first use (src/core/gsl_library.h): dlopen of its shared library
 * under its Debian soname (libgsl.so.27 brings libgslcblas.so.0 with it),
 * dlsym of the calls and type tables stickslip uses, and GSL's abort-on-
 * error handler switched off, once (pthread_once) before any caller uses
 * it. The handle stays open for the life of the process: a table loaded
 * late, never changed after.
 */
#include "core/gsl_library.h"

#include <dlfcn.h>
#include <pthread.h>
#include <stdio.h>
#include <string.h>

#include "core/error.h"

static pthread_once_t gsl_once = PTHREAD_ONCE_INIT;
static ss_gsl_library gsl_calls; /* written once by load_gsl, before any caller sees it */
static int gsl_ready;
static char gsl_why[200];

/* a function's address from dlsym into a function pointer (POSIX's documented use) */
#define CALL(field, name) (*(void **)&gsl_calls.field = dlsym(h, name), gsl_calls.field != NULL)
/* a GSL_VAR table pointer: dlsym gives the variable's address */
#define TABLE(field, type, name) (var = dlsym(h, name), gsl_calls.field = var ? *(const type *const *)var : NULL, \
                                  gsl_calls.field != NULL)

static void load_gsl(void)
{
    static const char *const names[] = {"libgsl.so.27", "libgsl.so.28", "libgsl.so.25", "libgsl.so"};
    void *h = NULL;
    for (size_t i = 0; !h && i < sizeof names / sizeof names[0]; i++)
        h = dlopen(names[i], RTLD_NOW | RTLD_LOCAL);
    if (!h) {
        const char *e = dlerror();
        snprintf(gsl_why, sizeof gsl_why, "%.180s", e ? e : "not found");
        return;
    }
    void *var;
    void *(*handler_off)(void) = NULL;
    *(void **)&handler_off = dlsym(h, "gsl_set_error_handler_off");
    int ok = handler_off != NULL && TABLE(trust, gsl_multifit_nlinear_type, "gsl_multifit_nlinear_trust") &&
             TABLE(trs_lm, gsl_multifit_nlinear_trs, "gsl_multifit_nlinear_trs_lm") &&
             TABLE(trs_lmaccel, gsl_multifit_nlinear_trs, "gsl_multifit_nlinear_trs_lmaccel") &&
             TABLE(trs_dogleg, gsl_multifit_nlinear_trs, "gsl_multifit_nlinear_trs_dogleg") &&
             TABLE(scale_more, gsl_multifit_nlinear_scale, "gsl_multifit_nlinear_scale_more") &&
             CALL(default_parameters, "gsl_multifit_nlinear_default_parameters") &&
             CALL(alloc, "gsl_multifit_nlinear_alloc") && CALL(free, "gsl_multifit_nlinear_free") &&
             CALL(init, "gsl_multifit_nlinear_init") && CALL(driver, "gsl_multifit_nlinear_driver") &&
             CALL(jac, "gsl_multifit_nlinear_jac") && CALL(position, "gsl_multifit_nlinear_position") &&
             CALL(residual, "gsl_multifit_nlinear_residual") && CALL(niter, "gsl_multifit_nlinear_niter") &&
             CALL(covar, "gsl_multifit_nlinear_covar") && CALL(vector_alloc, "gsl_vector_alloc") &&
             CALL(vector_free, "gsl_vector_free") && CALL(matrix_alloc, "gsl_matrix_alloc") &&
             CALL(matrix_free, "gsl_matrix_free") &&
             TABLE(qrng_sobol, gsl_qrng_type, "gsl_qrng_sobol") &&
             TABLE(qrng_niederreiter_2, gsl_qrng_type, "gsl_qrng_niederreiter_2") &&
             CALL(qrng_alloc, "gsl_qrng_alloc") && CALL(qrng_free, "gsl_qrng_free") &&
             CALL(qrng_get, "gsl_qrng_get") && CALL(strerror, "gsl_strerror") &&
             CALL(ugaussian_pinv, "gsl_cdf_ugaussian_Pinv");
    if (!ok) {
        snprintf(gsl_why, sizeof gsl_why, "a GSL without gsl_multifit_nlinear or gsl_qrng (GSL 2.2 or later needed)");
        return;
    }
    handler_off();
    gsl_ready = 1;
}

int ss_gsl_library_get(const ss_gsl_library **out, ss_error *err)
{
    pthread_once(&gsl_once, load_gsl);
    *out = gsl_ready ? &gsl_calls : NULL;
    if (!gsl_ready)
        return ss_error_set(err, SS_ERR_IO, "", "cannot load GSL (%s; Debian: libgsl27)", gsl_why);
    return SS_OK;
}
