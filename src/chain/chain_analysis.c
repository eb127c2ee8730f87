/*
 * Limit-cycle statistics of the lumped string (ss_chain_analyse): one run
 * through ss_chain_run, measured over [settle, duration] from its samples
 * (grid and events) by the window of src/chain/chain_window.h; an interval
 * between two samples is stuck when its first sample is (at a switch the
 * samples come in pairs at one instant, old phase first), a breakaway is
 * such a pair from stick to slip.
 */
#include <math.h>
#include <string.h>

#include "chain/chain_impl.h"
#include "chain/chain_window.h"
#include "core/error.h"

/* A breakaway is the pair of event samples at one instant, stick then
 * slip; each interval counts as stuck when its first sample is. */
static int accumulate(void *user, const ss_chain_sample *s)
{
    ss_window *w = user;
    const ss_chain_sample *p = &w->prev;
    int breakaway = w->started && s->event && p->event && s->t == p->t && p->phase == SS_PHASE_STICK &&
                    s->phase != SS_PHASE_STICK;
    ss_window_add(w, s, s->phase == SS_PHASE_STICK, breakaway);
    return 0;
}

int ss_chain_analyse(const ss_chain *chain, const ss_chain_options *opts, double settle, ss_chain_cycle *cycle,
                     ss_error *err)
{
    memset(cycle, 0, sizeof *cycle);
    if (!(settle >= 0.0) || !(settle < opts->duration))
        return ss_error_set(err, SS_ERR_INPUT, "settle", "settling time %g s: must be >= 0 and below the duration %g s",
                            settle, opts->duration);
    ss_window w;
    ss_window_start(&w, settle, cycle);
    ss_chain_summary sum;
    int st = ss_chain_run(chain, opts, accumulate, &w, &sum, err);
    if (st < 0)
        return st;
    if ((st = ss_window_finish(&w, err)))
        return st;
    cycle->method = sum.method;
    cycle->exact_until = sum.exact_until;
    return SS_OK;
}
