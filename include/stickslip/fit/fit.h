/*
 * Calibration (issue 14): the model fitted to what a rig or a laboratory
 * measured. A record (ss_record) is a CSV of time series with units: the
 * top drive's speed, and any of the bit's speed and torque, the surface and
 * motor torques and the WOB. ss_fit_run chooses the values of numeric config
 * keys (and, optionally, each channel's time lag) that minimise the weighted
 * least-squares difference between the simulated and the measured target
 * series over a window, each series normalised by its measured range there
 * (so the sum of squares is sum_k w_k^2 NRMSE_k^2), with GSL's trust-region
 * nonlinear least squares (gsl_multifit_nlinear, Levenberg-Marquardt with
 * geodesic acceleration by default), from several starts, bounds kept by a
 * change of variables. The standard errors come from the Jacobian at the
 * optimum (each target's noise estimated from its own residuals: the
 * sandwich form), their correlations beside them. The model starts at rest
 * at the record's first time, under the config's drive or (measured_drive)
 * the record's top-drive speed, and is compared at the record's own times.
 * docs/fit.md derives all of it. GSL is loaded on the first fit, not at the
 * program's start.
 */
#ifndef STICKSLIP_FIT_H
#define STICKSLIP_FIT_H

#include <stddef.h>

#include "stickslip/config/config.h"
#include "stickslip/core/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The channels of a record and of the model. */
enum ss_channel {
    SS_CHANNEL_DRIVE_SPEED = 0,    /* top-drive speed, rad/s */
    SS_CHANNEL_BIT_SPEED = 1,      /* rad/s */
    SS_CHANNEL_BIT_TORQUE = 2,     /* torque of the string on the bit, N m */
    SS_CHANNEL_SURFACE_TORQUE = 3, /* torque in the string at the top, N m */
    SS_CHANNEL_DRIVE_TORQUE = 4,   /* the motor's torque, N m */
    SS_CHANNEL_WOB = 5,            /* weight on bit, N (read, never simulated) */
    SS_CHANNEL_COUNT = 6
};
/* "drive_speed", "bit_speed", ... (NULL out of range); the channel of a
 * name (-1: none). */
const char *ss_channel_name(int channel);
int ss_channel_find(const char *name);

/* A measured record: n samples at strictly increasing times (s, as the
 * file gives them), each channel in SI or NULL when the file has none. */
typedef struct ss_record {
    size_t n;
    double *t;
    double *v[SS_CHANNEL_COUNT];
} ss_record;

/* Reads a CSV with a header: a time column (t or time; s unless its heading
 * gives a unit, "time[ms]", "t_s") and any of drive_speed (top_drive_speed,
 * surface_speed), bit_speed (downhole_speed), bit_torque (downhole_torque,
 * tob), surface_torque (top_drive_torque, torque), drive_torque
 * (motor_torque), wob (weight_on_bit), each in SI unless its heading says
 * ("bit_speed[rpm]", "surface_torque (kft.lbf)", "wob_klbf"); other columns
 * are ignored. A `stickslip simulate` CSV is a record (a time given twice,
 * an event's two rows, keeps its second row). SS_ERR_INPUT
 * "PATH:LINE: ..." (key "--data") for a missing time column, a record with
 * no channel, a unit of another dimension, a field that is no finite
 * number, times decreasing, fewer than 3 rows; SS_ERR_IO when the file
 * cannot be read. Free with ss_record_free. */
int ss_record_read_csv(const char *path, ss_record **out, ss_error *err);
void ss_record_free(ss_record **r);

/* The stick-slip figures of a bit speed series over a window: the bit is
 * counted stuck where |bit speed| <= stuck_speed; a breakaway is the bit
 * leaving that band and passing 3 stuck_speed before it is back in it. */
typedef struct ss_fit_stats {
    double stick_fraction; /* of the window's time */
    double period;         /* mean time between breakaways, s (NAN: fewer than two) */
    double peak_bit_speed; /* rad/s */
    long breakaways;
} ss_fit_stats;

#define SS_FIT_MAX_PARAMS 12
#define SS_FIT_KEY_MAX 64

/* A free parameter: a numeric config key ("friction.mu_s", "lumped.stiffness",
 * "section.2.od") within [lo, hi] (+-INFINITY: that side open; a key's own
 * range applies as well), or a channel's lag "lag.bit_speed" (s: the
 * measured channel at t is the model's at t - lag). */
typedef struct ss_fit_param {
    char key[SS_FIT_KEY_MAX];
    double lo, hi;
    double start; /* NAN: from the config, or a closed form (docs/fit.md) */
} ss_fit_param;

enum ss_fit_method { SS_FIT_LMACCEL = 0, SS_FIT_LM = 1, SS_FIT_DOGLEG = 2 };

typedef struct ss_fit_options {
    ss_fit_param param[SS_FIT_MAX_PARAMS];
    size_t n_params;
    double weight[SS_CHANNEL_COUNT]; /* > 0: a target, compared with that weight; 0: not */
    double window[2];                /* record times, s; NAN: the record's first / last time */
    int measured_drive;              /* 1: the record's drive_speed drives the model */
    double cutoff;                   /* Hz: both series low-passed before comparison; 0: none */
    double max_lag;                  /* s: a lag's default bound, |lag| <= it */
    int starts;                      /* >= 1: optimisations from different starting points */
    int max_iterations;              /* per start */
    int method;                      /* enum ss_fit_method */
    double model_dt;                 /* the model's sampling step, s; 0: the record's median step, at most 1 ms */
    size_t case_index;               /* which friction.mu_s value */
} ss_fit_options;

/* Defaults: no parameters, the targets the record will tell (none set
 * here), the whole record, the config's drive, no cutoff, max_lag 0.25 s,
 * 4 starts, 100 iterations, SS_FIT_LMACCEL. */
void ss_fit_options_default(ss_fit_options *o);

/* How well a model explains a record over a window. */
typedef struct ss_fit_quality {
    double t0, t1;                  /* the window */
    size_t samples;                 /* record samples in it */
    double nrmse[SS_CHANNEL_COUNT]; /* RMS error / measured range, each target; NAN: not a target */
    double baseline_nrmse_bit_speed; /* "the bit turns with the top drive": NAN without a bit speed */
    ss_fit_stats measured, model;   /* of the bit speed (measured: NAN fields without one) */
    double stuck_speed;             /* rad/s: the stats' threshold (2 % of the mean drive speed, or 3 sigma of
                                     * the measured bit speed's noise when more) */
} ss_fit_quality;

typedef struct ss_fit_result {
    size_t n; /* free parameters (the lags among them) */
    char key[SS_FIT_MAX_PARAMS][SS_FIT_KEY_MAX];
    double value[SS_FIT_MAX_PARAMS];
    double std_error[SS_FIT_MAX_PARAMS]; /* INFINITY: the data do not determine it */
    double start[SS_FIT_MAX_PARAMS];     /* the first start's value */
    double correlation[SS_FIT_MAX_PARAMS][SS_FIT_MAX_PARAMS];
    int identified[SS_FIT_MAX_PARAMS]; /* 0: error above half the value (a lag: a quarter of its bounds'
                                        * width), or part of a combination the data determine alone (an
                                        * eigenvalue of the correlation matrix below 1e-3) */
    double cost;                       /* sum of squares at the optimum: sum_k w_k^2 NRMSE_k^2 */
    size_t iterations, evaluations;    /* of the best start; model runs over all starts */
    int starts_run, converged;         /* converged: GSL's test met by the best start */
    char stop_reason[80];              /* GSL's word on how the best start ended ("success", "...") */
    double lag[SS_CHANNEL_COUNT];      /* the fitted lags, s (0 when not fitted) */
    ss_fit_quality quality;            /* over the fitting window */
    ss_config *fitted;                 /* the config with the fitted values (lags are no config key) */
} ss_fit_result;

/* Fits; *out filled (free with ss_fit_result_free). SS_ERR_INPUT naming the
 * option ("--fit", "--window", "--target", "--lag", "--drive") or the
 * record for a fit that cannot be posed, a model error at the start point;
 * SS_ERR_IO when GSL cannot be loaded. */
int ss_fit_run(const ss_config *cfg, const ss_record *rec, const ss_fit_options *o, ss_fit_result *out,
               ss_error *err);
void ss_fit_result_free(ss_fit_result *r);

/* The model of cfg against the record over window [t0, t1] with the lags
 * given (NULL: none), under o's targets, drive, cutoff and model step. If
 * series is not NULL it gets, per target channel c, the window's times and
 * the measured and model values (3 arrays of q->samples each, malloc'd,
 * NULL for channels not compared; free with ss_fit_series_free). */
typedef struct ss_fit_series {
    size_t n;
    double *t;
    double *measured[SS_CHANNEL_COUNT], *model[SS_CHANNEL_COUNT];
} ss_fit_series;
int ss_fit_evaluate(const ss_config *cfg, const ss_record *rec, const ss_fit_options *o, double t0, double t1,
                    const double *lags, ss_fit_quality *q, ss_fit_series *series, ss_error *err);
void ss_fit_series_free(ss_fit_series *s);

#ifdef __cplusplus
}
#endif
#endif
