/*
 * Parameter sets drawn for an ensemble under uncertainty (issue 15): a
 * design of n points in the unit cube [0, 1)^d - Sobol' or Niederreiter
 * low-discrepancy points (GSL's gsl_qrng), a Latin hypercube, or plain
 * pseudo-random points - and each coordinate mapped through the quantile of
 * its distribution (uniform, normal, lognormal, triangular). Point i
 * depends on (method, d, seed, i) alone, never on how the work is split:
 * a Latin hypercube's permutations come from the seed, pseudo-random
 * points from a counter-based stream per sample (SplitMix64 of seed, i and
 * the coordinate), and a seed other than 0 shifts Sobol' points by a
 * random vector modulo 1 (Cranley-Patterson), so that repeated designs
 * give an error estimate. GSL is loaded on first use.
 */
#ifndef STICKSLIP_SAMPLING_H
#define STICKSLIP_SAMPLING_H

#include <stddef.h>
#include <stdint.h>

#include "stickslip/core/status.h"

#ifdef __cplusplus
extern "C" {
#endif

enum ss_design { SS_DESIGN_SOBOL = 0, SS_DESIGN_NIEDERREITER = 1, SS_DESIGN_LHS = 2, SS_DESIGN_RANDOM = 3 };
enum ss_distribution { SS_DIST_UNIFORM = 0, SS_DIST_NORMAL = 1, SS_DIST_LOGNORMAL = 2, SS_DIST_TRIANGULAR = 3 };

#define SS_DESIGN_MAX_DIMENSION 40 /* GSL's Sobol' sequences go to 40 */

/* A distribution: uniform(a = lo, b = hi), normal(a = mean, b = sd),
 * lognormal(a = median, b = sd of the log), triangular(a = lo, c = mode,
 * b = hi). */
typedef struct ss_distribution_spec {
    int kind; /* enum ss_distribution */
    double a, b, c;
} ss_distribution_spec;

/* "uniform:LO:HI", "normal:MEAN:SD", "lognormal:MEDIAN:SIGMA",
 * "triangular:LO:MODE:HI" into *d; SS_ERR_INPUT naming `key` otherwise. */
int ss_distribution_parse(const char *text, const char *key, ss_distribution_spec *d, ss_error *err);
/* The name of a design ("sobol", "niederreiter", "lhs", "random") and back (-1). */
const char *ss_design_name(int design);
int ss_design_find(const char *name);

/* n points of dimension d (<= SS_DESIGN_MAX_DIMENSION) into u[i * d + k],
 * each coordinate in (0, 1) (the low-discrepancy sequences skip their
 * first point, the origin). SS_OK, SS_ERR_INPUT, SS_ERR_NOMEM or SS_ERR_IO
 * (GSL missing). */
int ss_design_points(int design, size_t d, size_t n, uint64_t seed, double *u, ss_error *err);
/* The value of distribution d at probability p in (0, 1). */
double ss_distribution_quantile(const ss_distribution_spec *d, double p);

#ifdef __cplusplus
}
#endif
#endif
