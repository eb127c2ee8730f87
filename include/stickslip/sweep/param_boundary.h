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

/* ss_config_sticks' answers beside 0 and 1 (the lumped string's verdicts
 * that prove neither), and ss_param_boundary's kind for such grid points. */
#define SS_STICKS_UNDECIDED 2
#define SS_STICKS_IRREGULAR 3

typedef struct ss_param_boundary {
    double value;         /* the key's critical value (kind 0), or the grid point (kinds 2, 3) */
    int stick_slip_above; /* 1: stick-slip for values above it */
    int kind;             /* 0: a boundary; SS_STICKS_UNDECIDED / SS_STICKS_IRREGULAR: a grid point with that
                             verdict, across which no boundary is placed */
    int point;            /* kinds 2, 3: the grid point's index (0 .. points - 1); kind 0: that of the grid
                             point above the boundary */
} ss_param_boundary;

/* 1 in *sticks if case `which` of cfg sticks and slips, else 0; for the
 * lumped string judged by its verdict (no run.duration/run.settle),
 * SS_STICKS_UNDECIDED or SS_STICKS_IRREGULAR when it proves neither.
 * Errors of resolution are returned (SS_ERR_INPUT) with err filled. */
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
    /* optional: called after each grid point (done of total), e.g. for a progress bar */
    void (*progress)(void *user, int done, int total);
    void *progress_user;
} ss_param_scan;

/* The pieces of ss_param_boundaries, for a caller that spreads the work
 * (the CLI over threads and MPI ranks): the scan's i-th grid value (lo
 * and hi exactly at the ends; geometric with log_spacing); the predicate
 * at key = v on work (which it modifies): 0, 1, SS_STICKS_UNDECIDED,
 * SS_STICKS_IRREGULAR, or -1 for a configuration the config refuses (err
 * filled); the friction case the scan judges (a list key: 0); the scan's
 * checks (SS_ERR_INPUT naming key); 1 when grid point i ends a bracket
 * to refine (it and point i - 1 decided, with other answers); and the
 * boundaries from the grid's predicates and each bracket's refined value
 * (refined[i] for a bracket ending at i), in grid order. */
double ss_param_grid_value(const ss_param_scan *scan, int i);
int ss_param_sticks_at(ss_config *work, const char *key, size_t which, double v, ss_error *err);
size_t ss_param_case(const char *key, const ss_param_scan *scan);
int ss_param_scan_check(const char *key, const ss_param_scan *scan, ss_error *err);
int ss_param_bracket(const int *sticks, int i);
void ss_param_assemble(const ss_param_scan *scan, const int *sticks, const double *refined, ss_param_boundary *out,
                       int max_out, int *found, int *sticks_at_lo);

/* Finds the boundaries of stick-slip in key over the scan's range (grid
 * points where the configuration is invalid are skipped). Writes up to
 * max_out into out (boundaries and undecided/irregular points, in grid
 * order), the count found into *found, and in *sticks_at_lo the state at
 * the first decided point (-1 if none was). An error (SS_ERR_INPUT) when
 * no point was valid. */
int ss_param_boundaries(const ss_config *cfg, const char *key, const ss_param_scan *scan, ss_param_boundary *out,
                        int max_out, int *found, int *sticks_at_lo, ss_error *err);

#ifdef __cplusplus
}
#endif
#endif
