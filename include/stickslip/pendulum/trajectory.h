/*
 * Time histories: the exact solution sampled on a uniform grid t = k dt,
 * with every event instant written as well (twice: the state at the end of
 * the old phase, then at the start of the new one, so that the friction
 * torque's jump at a breakaway is vertical). Samples go to a caller's
 * callback; nothing is stored, so memory does not grow with the run.
 */
#ifndef STICKSLIP_TRAJECTORY_H
#define STICKSLIP_TRAJECTORY_H

#include "stickslip/pendulum/solver.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct ss_run_options {
    ss_start start;
    double duration; /* s; +INFINITY: until `cycles` complete */
    long cycles;     /* stop after this many breakaway-to-breakaway cycles; 0: no limit */
    double dt;       /* sampling step, s, > 0 */
    long max_phases; /* bound on phases; 0: 10^8 */
} ss_run_options;

typedef struct ss_run_summary {
    long rows;      /* samples written */
    long phases;    /* phases entered */
    long cycles;    /* completed cycles */
    double t_end;   /* time of the last sample */
    int steady;     /* 1: ended in steady sliding */
    double steady_from; /* start of the steady sliding, or NAN */
} ss_run_summary;

/* Return 0 to go on, anything else to stop the run (SS_STOPPED). */
typedef int (*ss_sample_fn)(void *user, const ss_sample *sample);

/* Runs to opts->duration or opts->cycles, whichever comes first. Returns
 * SS_OK; SS_STEADY_SLIDING when no duration was given and the bit slides
 * for ever (samples stop where the sliding begins); SS_STOPPED; or an
 * error. summary may be NULL. */
int ss_trajectory_run(const ss_system *sys, const ss_run_options *opts, ss_sample_fn fn, void *user,
                      ss_run_summary *summary, ss_error *err);

#ifdef __cplusplus
}
#endif
#endif
