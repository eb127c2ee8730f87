/*
 * Stick-slip boundaries in any scalar input: the values of one config key
 * (friction.mu_s, drive.rpm, bit.wob, damping.ratio, section.2.length, ...)
 * at which stick-slip appears or disappears, all else fixed. The exact
 * criterion (the first trough of the bit speed after a breakaway reaches
 * zero, see analysis.h) is evaluated on a grid over the range, and every
 * change of it is refined by bisection to adjacent doubles.
 */
#ifndef STICKSLIP_PARAM_BOUNDARY_H
#define STICKSLIP_PARAM_BOUNDARY_H

#include "stickslip/config/config.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct ss_param_boundary {
    double value;         /* the key's critical value */
    int stick_slip_above; /* 1: stick-slip for values above it */
} ss_param_boundary;

/* 1 in *sticks if case `which` of cfg sticks and slips, else 0. Errors of
 * resolution are returned (SS_ERR_INPUT) with err filled. */
int ss_config_sticks(const ss_config *cfg, size_t which, int *sticks, ss_error *err);

/* Bisects key between lo and hi (the predicate is sticks_at_lo at lo and
 * the other at hi) down to adjacent doubles, on a working configuration
 * that it modifies; *value is the end of the final bracket that sticks. */
void ss_param_refine(ss_config *work, const char *key, size_t which, double lo, double hi, int sticks_at_lo,
                     double *value);

typedef struct ss_param_scan {
    double lo, hi;   /* range of the key, lo < hi */
    int points;      /* grid points, >= 2 */
    int log_spacing; /* 1: geometric grid (needs lo > 0) */
    size_t which;    /* friction case; list keys (mu_s, static_torque) use case 0 */
} ss_param_scan;

/* Finds the boundaries of stick-slip in key over the scan's range (grid
 * points where the configuration is invalid are skipped). Writes up to
 * max_out into out, the count found into *found, and in *sticks_at_lo the
 * state at the first valid point (-1 if none was valid). */
int ss_param_boundaries(const ss_config *cfg, const char *key, const ss_param_scan *scan, ss_param_boundary *out,
                        int max_out, int *found, int *sticks_at_lo, ss_error *err);

#ifdef __cplusplus
}
#endif
#endif
