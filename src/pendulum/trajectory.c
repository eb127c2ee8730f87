/*
 * Sampling the exact solution on the grid t = k dt plus the event instants
 * (see include/stickslip/pendulum/trajectory.h). Grid times are computed as k * dt,
 * never accumulated, so long runs keep their spacing exact.
 */
#include "stickslip/pendulum/trajectory.h"

#include <math.h>

#include "core/error.h"

static int emit(const ss_solver *s, const ss_segment *seg, double t, ss_sample_fn fn, void *user,
                ss_run_summary *sum)
{
    ss_sample out;
    ss_segment_sample(s, seg, t, &out);
    sum->rows++;
    sum->t_end = t;
    return fn(user, &out);
}

int ss_trajectory_run(const ss_system *sys, const ss_run_options *opts, ss_sample_fn fn, void *user,
                      ss_run_summary *summary, ss_error *err)
{
    ss_run_summary local;
    ss_run_summary *sum = summary ? summary : &local;
    sum->rows = sum->phases = sum->cycles = 0;
    sum->t_end = 0.0;
    sum->steady = 0;
    sum->steady_from = NAN;
    if (!opts || !fn)
        return ss_error_set(err, SS_ERR_INPUT, "", "no run options or no sample callback");
    double t_end = opts->duration, dt = opts->dt;
    if (!(dt > 0.0) || !isfinite(dt))
        return ss_error_set(err, SS_ERR_INPUT, "dt", "dt = %g: must be a finite number > 0 (s)", dt);
    if (isnan(t_end) || !(t_end > 0.0))
        return ss_error_set(err, SS_ERR_INPUT, "duration", "duration = %g: must be > 0 (s)", t_end);
    if (opts->cycles < 0)
        return ss_error_set(err, SS_ERR_INPUT, "cycles", "cycles = %ld: must be >= 0", opts->cycles);
    if (isinf(t_end) && opts->cycles == 0)
        return ss_error_set(err, SS_ERR_INPUT, "duration", "give a finite duration or a number of cycles");
    long max_phases = opts->max_phases > 0 ? opts->max_phases : 100000000L;
    ss_solver s;
    int st = ss_solver_init(&s, sys, &opts->start, err);
    if (st)
        return st;
    double k = 0.0; /* next grid index, as a double: exact up to 2^53 */
    /* Cycles run from breakaway to breakaway: the paper's start is one. */
    long first_breakaway = (opts->start.kind == SS_START_PAPER) ? 0 : 1;
    for (;;) {
        ss_segment seg;
        if (sum->phases >= max_phases)
            return ss_error_set(err, SS_ERR_EVENT_LIMIT, "", "more than %ld phases before the end of the run",
                                max_phases);
        st = ss_solver_step(&s, &seg, err);
        if (st < 0)
            return st;
        sum->phases++;
        if (st == SS_STEADY_SLIDING && !sum->steady) {
            sum->steady = 1;
            sum->steady_from = seg.t0;
        }
        double t_stop = fmin(seg.t1, t_end);
        if (isinf(t_stop)) {
            /* Steady sliding with no duration: stop where it begins. */
            if ((st = emit(&s, &seg, seg.t0, fn, user, sum)))
                return SS_STOPPED;
            return SS_STEADY_SLIDING;
        }
        if ((st = emit(&s, &seg, seg.t0, fn, user, sum)))
            return SS_STOPPED;
        while (k * dt <= seg.t0)
            k += 1.0;
        for (double t = k * dt; t < t_stop; t = (k += 1.0) * dt)
            if (emit(&s, &seg, t, fn, user, sum))
                return SS_STOPPED;
        if (t_stop > seg.t0 || t_stop == t_end)
            if (emit(&s, &seg, t_stop, fn, user, sum))
                return SS_STOPPED;
        while (k * dt <= t_stop)
            k += 1.0;
        if (s.breakaways > first_breakaway)
            sum->cycles = s.breakaways - first_breakaway;
        if (t_stop >= t_end)
            return SS_OK;
        if (opts->cycles > 0 && sum->cycles >= opts->cycles)
            return SS_OK;
    }
}
