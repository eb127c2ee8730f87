/*
 * The model against a record over a window (include/stickslip/fit/fit.h):
 * the record's samples in [t0, t1], each target channel's measured values
 * (optionally low-passed, zero-phase) and range, the model sampled at the
 * record's own times (linear between the model's samples, each channel
 * shifted by its lag), and from them the residuals of the least squares,
 * each channel's NRMSE = RMS(model - measured) / range(measured), the
 * baseline "the bit turns with the top drive", and the stick-slip figures
 * of the bit speed (stick fraction, period, peak speed).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "fit/fit_compare.h"
#include "stickslip/config/config.h"

void fit_lowpass(double *x, size_t n, double dt, double cutoff)
{
    if (n < 2 || !(cutoff > 0.0) || !(dt > 0.0))
        return;
    /* bilinear transform of the second-order Butterworth, warped at the cutoff */
    double k = tan(3.14159265358979323846 * cutoff * dt), q = 1.0 / (1.0 + 1.41421356237309504880 * k + k * k);
    double b0 = k * k * q, b1 = 2.0 * b0, b2 = b0;
    double a1 = 2.0 * (k * k - 1.0) * q, a2 = (1.0 - 1.41421356237309504880 * k + k * k) * q;
    for (int pass = 0; pass < 2; pass++) {
        /* the filter at rest on the first value (its gain at 0 Hz is 1) */
        size_t first = pass == 0 ? 0 : n - 1;
        double x1 = x[first], x2 = x[first], y1 = x[first], y2 = x[first];
        for (size_t j = 0; j < n; j++) {
            size_t i = pass == 0 ? j : n - 1 - j;
            double y = b0 * x[i] + b1 * x1 + b2 * x2 - a1 * y1 - a2 * y2;
            x2 = x1;
            x1 = x[i];
            y2 = y1;
            y1 = y;
            x[i] = y;
        }
    }
}

double fit_noise_sigma(const double *x, size_t n)
{
    if (n < 3)
        return 0.0;
    /* the median absolute first difference: white noise of sigma gives
     * differences of sigma sqrt(2), whose median magnitude is 0.6745 of that;
     * a smooth signal sampled finely adds little */
    double *d = malloc((n - 1) * sizeof *d);
    if (!d)
        return 0.0;
    for (size_t i = 1; i < n; i++)
        d[i - 1] = fabs(x[i] - x[i - 1]);
    size_t m = n - 1, k = m / 2;
    /* quickselect of the k-th smallest */
    size_t lo = 0, hi = m - 1;
    while (lo < hi) {
        double pivot = d[k];
        size_t i = lo, j = hi;
        while (i <= j) {
            while (d[i] < pivot)
                i++;
            while (d[j] > pivot)
                j--;
            if (i <= j) {
                double tmp = d[i];
                d[i] = d[j];
                d[j] = tmp;
                i++;
                if (j == 0)
                    break;
                j--;
            }
        }
        if (k <= j)
            hi = j;
        else if (k >= i)
            lo = i;
        else
            break;
    }
    double med = d[k];
    free(d);
    return med / (0.6745 * 1.41421356237309504880);
}

ss_fit_stats fit_stats(const double *t, const double *w, size_t n, double stuck_speed)
{
    ss_fit_stats s = {NAN, NAN, NAN, 0};
    if (n < 2)
        return s;
    double stuck_time = 0.0, peak = 0.0, first = NAN, last = NAN;
    /* a breakaway: the bit leaves the band |w| <= stuck_speed and passes
     * 3 stuck_speed before it comes back (noise inside the band, or a
     * sample just over its edge, is no breakaway) */
    int stuck_state = fabs(w[0]) <= stuck_speed;
    for (size_t i = 0; i < n; i++) {
        int stuck = fabs(w[i]) <= stuck_speed;
        if (i + 1 < n && stuck)
            stuck_time += t[i + 1] - t[i];
        if (fabs(w[i]) > peak)
            peak = fabs(w[i]);
        if (stuck) {
            stuck_state = 1;
        } else if (stuck_state && fabs(w[i]) > 3.0 * stuck_speed) {
            stuck_state = 0;
            s.breakaways++;
            if (isnan(first))
                first = t[i];
            last = t[i];
        }
    }
    s.stick_fraction = stuck_time / (t[n - 1] - t[0]);
    s.peak_bit_speed = peak;
    s.period = s.breakaways >= 2 ? (last - first) / (double)(s.breakaways - 1) : NAN;
    return s;
}

void fit_window_free(fit_window *w)
{
    for (int c = 0; c < SS_CHANNEL_COUNT; c++) {
        free(w->measured[c]);
        free(w->model[c]);
    }
    memset(w, 0, sizeof *w);
}

static double record_step(const ss_record *r, size_t i0, size_t n, double *min_step, double *max_step)
{
    *min_step = INFINITY;
    *max_step = 0.0;
    for (size_t i = i0 + 1; i < i0 + n; i++) {
        double h = r->t[i] - r->t[i - 1];
        *min_step = h < *min_step ? h : *min_step;
        *max_step = h > *max_step ? h : *max_step;
    }
    return (r->t[i0 + n - 1] - r->t[i0]) / (double)(n - 1);
}

int fit_window_init(fit_window *w, const ss_record *r, const ss_fit_options *o, double t0, double t1, ss_error *err)
{
    memset(w, 0, sizeof *w);
    if (isnan(t0))
        t0 = r->t[0];
    if (isnan(t1))
        t1 = r->t[r->n - 1];
    if (!(t1 > t0))
        return ss_error_set(err, SS_ERR_INPUT, "--window", "--window %g:%g s: its end must be after its start", t0, t1);
    if (t0 < r->t[0] || t1 > r->t[r->n - 1])
        return ss_error_set(err, SS_ERR_INPUT, "--window", "--window %g:%g s lies outside the record (%g to %g s)", t0,
                            t1, r->t[0], r->t[r->n - 1]);
    size_t i0 = 0;
    while (i0 < r->n && r->t[i0] < t0)
        i0++;
    size_t i1 = i0;
    while (i1 < r->n && r->t[i1] <= t1)
        i1++;
    if (i1 - i0 < 3)
        return ss_error_set(err, SS_ERR_INPUT, "--window", "--window %g:%g s holds %zu record sample%s: at least 3 needed",
                            t0, t1, i1 - i0, i1 - i0 == 1 ? "" : "s");
    w->rec = r;
    w->t0 = t0;
    w->t1 = t1;
    w->i0 = i0;
    w->n = i1 - i0;
    double hmin, hmax;
    w->step = record_step(r, i0, w->n, &hmin, &hmax);
    w->cutoff = o->cutoff;
    if (o->cutoff > 0.0) {
        if (hmax > 1.01 * hmin)
            return ss_error_set(err, SS_ERR_INPUT, "--cutoff",
                                "--cutoff %g Hz filters a uniformly sampled record; its steps in the window run "
                                "from %g to %g s",
                                o->cutoff, hmin, hmax);
        if (!(o->cutoff < 0.5 / w->step))
            return ss_error_set(err, SS_ERR_INPUT, "--cutoff", "--cutoff %g Hz: must be below the record's Nyquist "
                                "frequency %g Hz", o->cutoff, 0.5 / w->step);
    }
    int targets = 0;
    for (int c = 0; c < SS_CHANNEL_COUNT; c++) {
        if (!(o->weight[c] > 0.0))
            continue;
        if (c == SS_CHANNEL_WOB)
            return ss_error_set(err, SS_ERR_INPUT, "--target", "--target wob: the model's WOB is the config's "
                                "bit.wob, not a simulated series");
        if (!r->v[c])
            return ss_error_set(err, SS_ERR_INPUT, "--target", "--target %s: the record has no %s column",
                                ss_channel_name(c), ss_channel_name(c));
        w->measured[c] = malloc(w->n * sizeof(double));
        w->model[c] = malloc(w->n * sizeof(double));
        if (!w->measured[c] || !w->model[c])
            return ss_error_set(err, SS_ERR_NOMEM, "", "out of memory");
        memcpy(w->measured[c], r->v[c] + i0, w->n * sizeof(double));
        fit_lowpass(w->measured[c], w->n, w->step, o->cutoff);
        double lo = INFINITY, hi = -INFINITY;
        for (size_t i = 0; i < w->n; i++) {
            lo = w->measured[c][i] < lo ? w->measured[c][i] : lo;
            hi = w->measured[c][i] > hi ? w->measured[c][i] : hi;
        }
        if (!(hi > lo))
            return ss_error_set(err, SS_ERR_INPUT, "--target", "--target %s: the measured %s is constant (%g) over "
                                "the window, so its range cannot scale the error",
                                ss_channel_name(c), ss_channel_name(c), lo);
        w->range[c] = hi - lo;
        w->weight[c] = o->weight[c];
        targets++;
    }
    if (!targets)
        return ss_error_set(err, SS_ERR_INPUT, "--target", "no target: name the record's channels to compare "
                            "(bit_speed, bit_torque, surface_torque, drive_torque, drive_speed)");
    return SS_OK;
}

void fit_window_sample(fit_window *w, const fit_trace *tr, const double *lags)
{
    const ss_record *r = w->rec;
    for (int c = 0; c < FIT_MODEL_CHANNELS; c++) {
        if (!w->model[c])
            continue;
        size_t cursor = 0;
        double lag = lags ? lags[c] : 0.0;
        for (size_t i = 0; i < w->n; i++)
            w->model[c][i] = fit_trace_at(tr, c, r->t[w->i0 + i] - r->t[0] - lag, &cursor);
        fit_lowpass(w->model[c], w->n, w->step, w->cutoff);
    }
}

size_t fit_window_residuals(const fit_window *w, double *f)
{
    size_t k = 0;
    double scale = 1.0 / sqrt((double)w->n);
    for (int c = 0; c < SS_CHANNEL_COUNT; c++) {
        if (!w->model[c])
            continue;
        double s = w->weight[c] * scale / w->range[c];
        for (size_t i = 0; i < w->n; i++)
            f[k++] = s * (w->model[c][i] - w->measured[c][i]);
    }
    return k;
}

size_t fit_window_targets(const fit_window *w)
{
    size_t k = 0;
    for (int c = 0; c < SS_CHANNEL_COUNT; c++)
        k += w->model[c] != NULL;
    return k;
}

/* NRMSE of the model's channel c over the window */
static double nrmse(const fit_window *w, int c)
{
    double ss = 0.0;
    for (size_t i = 0; i < w->n; i++) {
        double e = w->model[c][i] - w->measured[c][i];
        ss += e * e;
    }
    return sqrt(ss / (double)w->n) / w->range[c];
}

void fit_window_quality(const fit_window *w, const fit_trace *tr, double config_drive_speed, ss_fit_quality *q)
{
    const ss_record *r = w->rec;
    memset(q, 0, sizeof *q);
    q->t0 = w->t0;
    q->t1 = w->t1;
    q->samples = w->n;
    for (int c = 0; c < SS_CHANNEL_COUNT; c++)
        q->nrmse[c] = w->model[c] ? nrmse(w, c) : NAN;
    const double *tm = r->t + w->i0;
    /* the stats' threshold: 2 % of the mean measured (else the model's) drive speed */
    double mean_drive = 0.0;
    const double *drive = r->v[SS_CHANNEL_DRIVE_SPEED];
    size_t cursor = 0;
    for (size_t i = 0; i < w->n; i++)
        mean_drive += fabs(drive ? drive[w->i0 + i]
                                 : fit_trace_at(tr, SS_CHANNEL_DRIVE_SPEED, tm[i] - r->t[0], &cursor));
    mean_drive /= (double)w->n;
    /* 2 % of the mean drive speed, or three times the measured bit speed's
     * noise when that is more (docs/fit.md, section 4) */
    q->stuck_speed = 0.02 * mean_drive > 0.0 ? 0.02 * mean_drive : 1e-6;
    if (r->v[SS_CHANNEL_BIT_SPEED]) {
        double noise = 3.0 * fit_noise_sigma(r->v[SS_CHANNEL_BIT_SPEED] + w->i0, w->n);
        q->stuck_speed = noise > q->stuck_speed ? noise : q->stuck_speed;
    }
    double *model_w = malloc(w->n * sizeof *model_w);
    ss_fit_stats none = {NAN, NAN, NAN, 0};
    q->measured = q->model = none;
    if (model_w) {
        cursor = 0;
        for (size_t i = 0; i < w->n; i++)
            model_w[i] = fit_trace_at(tr, SS_CHANNEL_BIT_SPEED, tm[i] - r->t[0], &cursor);
        q->model = fit_stats(tm, model_w, w->n, q->stuck_speed);
        free(model_w);
    }
    q->baseline_nrmse_bit_speed = NAN;
    const double *bit = r->v[SS_CHANNEL_BIT_SPEED];
    if (bit) {
        q->measured = fit_stats(tm, bit + w->i0, w->n, q->stuck_speed);
        double lo = INFINITY, hi = -INFINITY, ss = 0.0;
        for (size_t i = 0; i < w->n; i++) {
            double b = bit[w->i0 + i], guess = drive ? drive[w->i0 + i] : config_drive_speed;
            lo = b < lo ? b : lo;
            hi = b > hi ? b : hi;
            ss += (guess - b) * (guess - b);
        }
        if (hi > lo)
            q->baseline_nrmse_bit_speed = sqrt(ss / (double)w->n) / (hi - lo);
    }
}
