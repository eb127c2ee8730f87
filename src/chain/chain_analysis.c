/*
 * Limit-cycle statistics of the lumped string (ss_chain_analyse): one run
 * through ss_chain_run, measured over [settle, duration] from its samples.
 * Ranges are over the samples (grid and events); the bit speed's mean is
 * exact, (theta_bit(end) - theta_bit(start)) / time; the surface torque's
 * mean is the trapezoidal time average of the samples; each interval between
 * two samples counts as stuck when its first sample is (at a switch the
 * samples come in pairs at one instant, old phase first). The period is the
 * mean time between the breakaways after settling; its spread says whether
 * the motion has settled on one cycle.
 */
#include <math.h>
#include <string.h>

#include "chain/chain_impl.h"
#include "core/error.h"

typedef struct accumulator {
    double settle;
    int started;
    ss_chain_sample first, prev;
    double stuck_time, torque_integral;
    double last_breakaway, interval_sum, interval_min, interval_max;
    long breakaways, intervals;
    ss_chain_cycle *out;
} accumulator;

static void note_range(double v, double *lo, double *hi)
{
    if (v < *lo)
        *lo = v;
    if (v > *hi)
        *hi = v;
}

static int accumulate(void *user, const ss_chain_sample *s)
{
    accumulator *a = user;
    if (s->t < a->settle)
        return 0;
    ss_chain_cycle *c = a->out;
    if (!a->started) {
        a->started = 1;
        a->first = a->prev = *s;
        c->bit_speed_min = c->bit_speed_max = s->bit_speed;
        c->surface_torque_min = c->surface_torque_max = s->surface_torque;
        return 0;
    }
    double dt = s->t - a->prev.t;
    if (a->prev.phase == SS_PHASE_STICK)
        a->stuck_time += dt;
    a->torque_integral += 0.5 * dt * (a->prev.surface_torque + s->surface_torque);
    note_range(s->bit_speed, &c->bit_speed_min, &c->bit_speed_max);
    note_range(s->surface_torque, &c->surface_torque_min, &c->surface_torque_max);
    if (s->event && a->prev.event && dt == 0.0 && a->prev.phase == SS_PHASE_STICK && s->phase != SS_PHASE_STICK) {
        if (a->breakaways > 0) {
            double interval = s->t - a->last_breakaway;
            a->interval_sum += interval;
            a->interval_min = a->intervals ? fmin(a->interval_min, interval) : interval;
            a->interval_max = a->intervals ? fmax(a->interval_max, interval) : interval;
            a->intervals++;
        }
        a->breakaways++;
        a->last_breakaway = s->t;
    }
    a->prev = *s;
    return 0;
}

int ss_chain_analyse(const ss_chain *chain, const ss_chain_options *opts, double settle, ss_chain_cycle *cycle,
                     ss_error *err)
{
    memset(cycle, 0, sizeof *cycle);
    if (!(settle >= 0.0) || !(settle < opts->duration))
        return ss_error_set(err, SS_ERR_INPUT, "settle", "settling time %g s: must be >= 0 and below the duration %g s",
                            settle, opts->duration);
    accumulator a;
    memset(&a, 0, sizeof a);
    a.settle = settle;
    a.out = cycle;
    ss_chain_summary sum;
    int st = ss_chain_run(chain, opts, accumulate, &a, &sum, err);
    if (st < 0)
        return st;
    cycle->method = sum.method;
    cycle->exact_until = sum.exact_until;
    double span = a.prev.t - a.first.t;
    if (!a.started || !(span > 0.0))
        return ss_error_set(err, SS_ERR_INPUT, "settle", "no samples after the settling time %g s: use a longer run",
                            settle);
    cycle->breakaways = a.breakaways;
    cycle->stick_slip = a.breakaways > 0;
    cycle->stuck = a.stuck_time == span;
    cycle->stick_fraction = a.stuck_time / span;
    cycle->period = a.intervals ? a.interval_sum / (double)a.intervals : NAN;
    cycle->period_spread = a.intervals ? a.interval_max - a.interval_min : NAN;
    cycle->bit_speed_mean = (a.prev.bit_angle - a.first.bit_angle) / span;
    cycle->surface_torque_mean = a.torque_integral / span;
    cycle->ssi_speed = (cycle->bit_speed_max - cycle->bit_speed_min) / (2.0 * cycle->bit_speed_mean);
    cycle->ssi_torque = (cycle->surface_torque_max - cycle->surface_torque_min) / cycle->surface_torque_mean;
    return SS_OK;
}
