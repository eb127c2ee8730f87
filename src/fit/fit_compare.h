/*
 * Internal: a window of a record set up for comparison with the model
 * (src/fit/fit_compare.c): the measured target series (low-passed when a
 * cutoff is given), their ranges and weights, and the model's values at the
 * same times after each model run.
 */
#ifndef STICKSLIP_FIT_COMPARE_H
#define STICKSLIP_FIT_COMPARE_H

#include "fit/fit_impl.h"

typedef struct fit_window {
    const ss_record *rec;
    double t0, t1;
    size_t i0, n;  /* the record's samples i0 .. i0 + n - 1 */
    double step;   /* their mean step, s */
    double cutoff; /* Hz, 0: none */
    double *measured[SS_CHANNEL_COUNT], *model[SS_CHANNEL_COUNT]; /* [n], NULL: not a target */
    double range[SS_CHANNEL_COUNT], weight[SS_CHANNEL_COUNT];
} fit_window;

/* SS_OK, or SS_ERR_INPUT ("--window", "--target", "--cutoff"). */
int fit_window_init(fit_window *w, const ss_record *r, const ss_fit_options *o, double t0, double t1, ss_error *err);
void fit_window_free(fit_window *w);
/* The model's target channels at the window's times (lags[c] s; NULL: none). */
void fit_window_sample(fit_window *w, const fit_trace *tr, const double *lags);
/* The residuals w_c (model - measured) / (range_c sqrt(n)) of every target
 * channel in turn into f; how many (n times the targets). */
size_t fit_window_residuals(const fit_window *w, double *f);
size_t fit_window_targets(const fit_window *w);
/* The window's NRMSEs, baseline and stick-slip figures (after sampling). */
void fit_window_quality(const fit_window *w, const fit_trace *tr, double config_drive_speed, ss_fit_quality *q);

#endif
