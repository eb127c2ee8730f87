/*
 * Internal: the pieces of the fit (src/fit/): the model run sampled on a fine
 * grid (fit_model.c), the comparison with a record over a window
 * (fit_compare.c), and the optimiser around them (fit.c).
 */
#ifndef STICKSLIP_FIT_IMPL_H
#define STICKSLIP_FIT_IMPL_H

#include <stddef.h>

#include "stickslip/fit/fit.h"
#include "stickslip/model/drive.h"

/* The model's channels (SS_CHANNEL_DRIVE_SPEED .. SS_CHANNEL_DRIVE_TORQUE)
 * at its sampling times (non-decreasing: an event's two samples share a
 * time), and its phase (stuck: 1). */
#define FIT_MODEL_CHANNELS 5
typedef struct fit_trace {
    size_t n, cap;
    double *t;
    double *v[FIT_MODEL_CHANNELS];
    unsigned char *stuck;
} fit_trace;
void fit_trace_free(fit_trace *tr);

/* Runs friction case `case_index` of cfg from rest at t = 0 for `duration`
 * s sampled every dt (the pendulum, the lumped or the distributed string);
 * with `drive` (t from 0, rad/s) the top drive follows it as an imposed
 * speed (the pendulum refuses it). tr is reset first. SS_OK or the model's
 * error. */
int fit_model_run(const ss_config *cfg, size_t case_index, const ss_speed_profile *drive, double duration, double dt,
                  fit_trace *tr, ss_error *err);

/* A channel of the trace at time t (linear between samples; held outside). */
double fit_trace_at(const fit_trace *tr, int channel, double t, size_t *cursor);

/* Zero-phase low-pass: a second-order Butterworth at `cutoff` Hz run forward
 * and backward over n samples a step dt apart, in place. */
void fit_lowpass(double *x, size_t n, double dt, double cutoff);

/* The standard deviation of white noise on x[0..n), from the median of its
 * first differences (0 when n < 3). */
double fit_noise_sigma(const double *x, size_t n);

/* The stick-slip figures of bit speeds w[0..n) at times t (fit.h). */
ss_fit_stats fit_stats(const double *t, const double *w, size_t n, double stuck_speed);

#endif
