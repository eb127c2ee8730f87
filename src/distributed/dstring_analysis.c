/*
 * Statistics of a distributed string's run over a window (ss_dstring_analyse,
 * the lumped string's ss_chain_analyse for this model): one run from rest,
 * measured over [settle, duration] at its samples. The string sticks while
 * any part that carries friction is stuck: a node along it with contact
 * (static limit > 0), or the bit when it has friction; it breaks away when
 * the last such part starts to move. Off bottom that is how stick-slip shows
 * (the bit is a free end); on bottom it is mostly the bit's. Stick fraction,
 * breakaways and the period (the mean time between breakaways) come from
 * that, to the sampling step; ranges and means of the bit speed and the
 * surface torque as the lumped string's (the bit speed's mean from its
 * angle, exactly). A window measures, it proves nothing: no verdict.
 */
#include <math.h>
#include <string.h>

#include "core/error.h"
#include "stickslip/distributed/dstring.h"
#include "stickslip/pendulum/solver.h"

typedef struct window {
    double settle;
    int started, have_sample, prev_stuck;
    ss_chain_sample sample, first, prev;
    double stuck_time, torque_integral;
    double last_breakaway, interval_sum, interval_min, interval_max;
    long breakaways, intervals;
    ss_chain_cycle *out;
} window;

static int keep_sample(void *user, const ss_chain_sample *s)
{
    window *w = user;
    w->sample = *s;
    w->have_sample = 1;
    return 0;
}

static int string_stuck(const ss_dstring_view *v)
{
    const ss_dstring *s = v->string;
    size_t n = s->nodes;
    if (s->bit.static_torque > 0.0 && v->state[n - 1] == 0)
        return 1;
    for (size_t k = 1; k + 1 < n; k++)
        if (s->contact_static[k] > 0.0 && v->state[k] == 0)
            return 1;
    return 0;
}

static void note_range(double v, double *lo, double *hi)
{
    if (v < *lo)
        *lo = v;
    if (v > *hi)
        *hi = v;
}

static int measure(void *user, const ss_dstring_view *v)
{
    window *w = user;
    const ss_chain_sample *s = &w->sample;
    if (!w->have_sample || s->t < w->settle)
        return 0;
    int stuck = string_stuck(v);
    ss_chain_cycle *c = w->out;
    if (!w->started) {
        w->started = 1;
        w->first = w->prev = *s;
        w->prev_stuck = stuck;
        c->bit_speed_min = c->bit_speed_max = s->bit_speed;
        c->surface_torque_min = c->surface_torque_max = s->surface_torque;
        return 0;
    }
    double dt = s->t - w->prev.t;
    if (w->prev_stuck)
        w->stuck_time += dt;
    w->torque_integral += 0.5 * dt * (w->prev.surface_torque + s->surface_torque);
    note_range(s->bit_speed, &c->bit_speed_min, &c->bit_speed_max);
    note_range(s->surface_torque, &c->surface_torque_min, &c->surface_torque_max);
    if (w->prev_stuck && !stuck) {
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
    return 0;
}

int ss_dstring_analyse(const ss_dstring *s, const ss_dstring_options *opts, double settle, ss_chain_cycle *cycle,
                       ss_error *err)
{
    memset(cycle, 0, sizeof *cycle);
    if (!opts || !(settle >= 0.0) || !(settle < opts->duration))
        return ss_error_set(err, SS_ERR_INPUT, "run.settle", "settling time %g s: must be >= 0 and below the duration %g s",
                            settle, opts ? opts->duration : NAN);
    window w;
    memset(&w, 0, sizeof w);
    w.settle = settle;
    w.out = cycle;
    int st = ss_dstring_run(s, opts, keep_sample, &w, measure, &w, NULL, err);
    if (st < 0)
        return st;
    double span = w.prev.t - w.first.t;
    if (!w.started || !(span > 0.0))
        return ss_error_set(err, SS_ERR_INPUT, "run.settle", "no samples after the settling time %g s: use a longer run",
                            settle);
    cycle->breakaways = w.breakaways;
    cycle->stick_slip = w.breakaways > 0;
    cycle->stuck = w.stuck_time == span;
    cycle->stick_fraction = w.stuck_time / span;
    cycle->period = w.intervals ? w.interval_sum / (double)w.intervals : NAN;
    cycle->period_spread = w.intervals ? w.interval_max - w.interval_min : NAN;
    cycle->bit_speed_mean = (w.prev.bit_angle - w.first.bit_angle) / span;
    cycle->surface_torque_mean = w.torque_integral / span;
    cycle->ssi_speed = (cycle->bit_speed_max - cycle->bit_speed_min) / (2.0 * cycle->bit_speed_mean);
    cycle->ssi_torque = (cycle->surface_torque_max - cycle->surface_torque_min) / cycle->surface_torque_mean;
    cycle->method = SS_METHOD_AUTO;
    return SS_OK;
}
