/*
 * Statistics of a distributed string's run over a window (ss_dstring_analyse,
 * the lumped string's ss_chain_analyse for this model): one run from rest,
 * measured over [settle, duration] at its samples. The string sticks while
 * any part that carries friction is stuck: a node along it with contact
 * (static limit > 0), or the bit when it has friction; it breaks away when
 * the last such part starts to move. Off bottom that is how stick-slip shows
 * (the bit is a free end); on bottom it is mostly the bit's. Stick fraction,
 * breakaways and the period (the mean time between breakaways) come from
 * that, to the sampling step; ranges and means by the lumped string's
 * window (src/chain/chain_window.h). A window measures, it proves nothing:
 * no verdict.
 */
#include <math.h>
#include <string.h>

#include "chain/chain_window.h"
#include "core/error.h"
#include "stickslip/distributed/dstring.h"
#include "stickslip/pendulum/solver.h"

typedef struct window {
    ss_window w;
    ss_chain_sample sample; /* the sample of the instant whose view comes next */
    int have_sample;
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

static int measure(void *user, const ss_dstring_view *v)
{
    window *w = user;
    if (!w->have_sample)
        return 0;
    int stuck = string_stuck(v);
    ss_window_add(&w->w, &w->sample, stuck, w->w.started && w->w.prev_stuck && !stuck);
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
    ss_window_start(&w.w, settle, cycle);
    int st = ss_dstring_run(s, opts, keep_sample, &w, measure, &w, NULL, err);
    if (st < 0)
        return st;
    if ((st = ss_window_finish(&w.w, err)))
        return st;
    cycle->method = SS_METHOD_AUTO;
    return SS_OK;
}
