/*
 * Window statistics of a run (src/chain/chain_window.h): ranges over the
 * samples, the bit speed's mean exact from its angle, the surface torque's
 * as the trapezoidal time average, each interval between two samples stuck
 * when the caller said so of its first, the period the mean time between
 * the breakaways and its spread whether the motion has settled on one cycle.
 */
#include <math.h>
#include <string.h>

#include "chain/chain_window.h"
#include "core/error.h"

static void note_range(double v, double *lo, double *hi)
{
    if (v < *lo)
        *lo = v;
    if (v > *hi)
        *hi = v;
}

void ss_window_start(ss_window *w, double settle, ss_chain_cycle *out)
{
    memset(w, 0, sizeof *w);
    memset(out, 0, sizeof *out);
    w->settle = settle;
    w->out = out;
}

void ss_window_add(ss_window *w, const ss_chain_sample *s, int stuck, int breakaway)
{
    if (s->t < w->settle)
        return;
    ss_chain_cycle *c = w->out;
    if (!w->started) {
        w->started = 1;
        w->first = w->prev = *s;
        w->prev_stuck = stuck;
        c->bit_speed_min = c->bit_speed_max = s->bit_speed;
        c->surface_torque_min = c->surface_torque_max = s->surface_torque;
        return;
    }
    double dt = s->t - w->prev.t;
    if (w->prev_stuck)
        w->stuck_time += dt;
    w->torque_integral += 0.5 * dt * (w->prev.surface_torque + s->surface_torque);
    note_range(s->bit_speed, &c->bit_speed_min, &c->bit_speed_max);
    note_range(s->surface_torque, &c->surface_torque_min, &c->surface_torque_max);
    if (breakaway) {
        if (w->breakaways > 0) {
            double interval = s->t - w->last_breakaway;
            w->interval_sum += interval;
            w->interval_min = w->intervals ? fmin(w->interval_min, interval) : interval;
            w->interval_max = w->intervals ? fmax(w->interval_max, interval) : interval;
            w->intervals++;
        }
        w->breakaways++;
        w->last_breakaway = s->t;
    }
    w->prev = *s;
    w->prev_stuck = stuck;
}

int ss_window_finish(ss_window *w, ss_error *err)
{
    ss_chain_cycle *c = w->out;
    double span = w->prev.t - w->first.t;
    if (!w->started || !(span > 0.0))
        return ss_error_set(err, SS_ERR_INPUT, "settle", "no samples after the settling time %g s: use a longer run",
                            w->settle);
    c->breakaways = w->breakaways;
    c->stick_slip = w->breakaways > 0;
    c->stuck = w->stuck_time == span;
    c->stick_fraction = w->stuck_time / span;
    c->period = w->intervals ? w->interval_sum / (double)w->intervals : NAN;
    c->period_spread = w->intervals ? w->interval_max - w->interval_min : NAN;
    c->bit_speed_mean = (w->prev.bit_angle - w->first.bit_angle) / span;
    c->surface_torque_mean = w->torque_integral / span;
    c->ssi_speed = (c->bit_speed_max - c->bit_speed_min) / (2.0 * c->bit_speed_mean);
    c->ssi_torque = (c->surface_torque_max - c->surface_torque_min) / c->surface_torque_mean;
    return SS_OK;
}
