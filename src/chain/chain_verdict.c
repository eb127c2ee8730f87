/*
 * The verdict of a lumped string (ss_chain_decide in chain.h): one run from
 * rest, up to a budget of simulated time, that ends as soon as something is
 * proven. At every breakaway the run hands its full state (twists, speeds,
 * PI integral; not the bit angle) to the model-free return-map detector of
 * src/core/return_map.h, which stops it once a k-cycle (k <= k_max) repeats
 * within the tolerance: stick-slip, with statistics over exactly those k
 * breakaway intervals (each interval's are accumulated from its samples and
 * closed at its breakaway from the switch state itself). The exact path
 * certifies phases that last for ever (chain_exact.c's certified_after:
 * the modal transient bound of a slip whose steady bit speed is positive,
 * or of a stick whose steady hold torque is inside +-T_S): sliding, stuck;
 * the CVODE path by a Lyapunov function of the phase's equilibrium
 * (chain_certify.c: the sublevel set that keeps the bit slipping, or the
 * hold torque inside +-T_S).
 * A budget that runs out with breakaways still coming and no cycle is
 * irregular (statistics over the last 3 k_max intervals) unless the return
 * map still contracts towards a k-cycle (undecided, with that k and an
 * estimate of the time the proof still needs); anything else undecided.
 * A later string model plugs in the same way: its state at breakaways to
 * the return map, its own certificates.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "chain/chain_path.h"
#include "core/error.h"
#include "core/return_map.h"

const char *ss_verdict_name(int verdict)
{
    switch (verdict) {
    case SS_VERDICT_STICK_SLIP:
        return "stick-slip";
    case SS_VERDICT_SLIDING:
        return "sliding";
    case SS_VERDICT_STUCK:
        return "stuck";
    case SS_VERDICT_IRREGULAR:
        return "irregular";
    default:
        return "undecided";
    }
}

/* Statistics of one breakaway interval (from the breakaway before to the
 * one that closes it; the first from t = 0). */
typedef struct segment {
    double t0, t1, angle0, angle1, stuck, torque_integral;
    double w_min, w_max, q_min, q_max;
} segment;

typedef struct vrun {
    const ss_chain *c;
    ss_return_map map;
    int *group;
    segment *ring; /* [map.depth], interval i ends at breakaway i */
    segment cur;
    ss_chain_sample prev;
    int have_prev;
    long breakaways;
    int found;
    ss_return_cycle cycle;
} vrun;

static void segment_start(segment *g, const ss_chain_sample *s)
{
    memset(g, 0, sizeof *g);
    g->t0 = s->t;
    g->angle0 = s->bit_angle;
    g->w_min = g->w_max = s->bit_speed;
    g->q_min = g->q_max = s->surface_torque;
}

static int accumulate(void *user, const ss_chain_sample *s)
{
    vrun *v = user;
    if (!v->have_prev) {
        v->have_prev = 1;
        segment_start(&v->cur, s);
        v->prev = *s;
        return 0;
    }
    double dt = s->t - v->prev.t;
    if (v->prev.phase == SS_PHASE_STICK)
        v->cur.stuck += dt;
    v->cur.torque_integral += 0.5 * dt * (v->prev.surface_torque + s->surface_torque);
    v->cur.w_min = fmin(v->cur.w_min, s->bit_speed);
    v->cur.w_max = fmax(v->cur.w_max, s->bit_speed);
    v->cur.q_min = fmin(v->cur.q_min, s->surface_torque);
    v->cur.q_max = fmax(v->cur.q_max, s->surface_torque);
    v->prev = *s;
    return 0;
}

static int on_switch(void *user, double t, const double *y, int from, int to)
{
    vrun *v = user;
    if (!(from == SS_PHASE_STICK && to != SS_PHASE_STICK))
        return 0;
    /* Close the interval at the breakaway itself, from its state. */
    ss_chain_sample s;
    ss_chain_sample_fill(v->c, t, y, SS_PHASE_STICK, -ss_chain_hold_torque(v->c, y), 1, &s);
    accumulate(v, &s);
    v->cur.t1 = t;
    v->cur.angle1 = s.bit_angle;
    v->ring[v->breakaways % v->map.depth] = v->cur;
    v->breakaways++;
    segment_start(&v->cur, &s);
    v->prev = s;
    if (ss_return_map_push(&v->map, t, y, &v->cycle)) {
        v->found = 1;
        return 1;
    }
    return 0;
}

/* Statistics over the last `count` closed intervals. */
static void stats_over(const vrun *v, long count, ss_chain_cycle *cy)
{
    long last = v->breakaways - 1;
    double stuck = 0.0, tq = 0.0, angle = 0.0;
    double imin = INFINITY, imax = -INFINITY;
    const segment *first = &v->ring[(last - count + 1) % v->map.depth];
    const segment *end = &v->ring[last % v->map.depth];
    cy->bit_speed_min = cy->surface_torque_min = INFINITY;
    cy->bit_speed_max = cy->surface_torque_max = -INFINITY;
    for (long i = last - count + 1; i <= last; i++) {
        const segment *g = &v->ring[i % v->map.depth];
        stuck += g->stuck;
        tq += g->torque_integral;
        angle += g->angle1 - g->angle0;
        imin = fmin(imin, g->t1 - g->t0);
        imax = fmax(imax, g->t1 - g->t0);
        cy->bit_speed_min = fmin(cy->bit_speed_min, g->w_min);
        cy->bit_speed_max = fmax(cy->bit_speed_max, g->w_max);
        cy->surface_torque_min = fmin(cy->surface_torque_min, g->q_min);
        cy->surface_torque_max = fmax(cy->surface_torque_max, g->q_max);
    }
    double span = end->t1 - first->t0;
    cy->breakaways = count;
    cy->period = span;
    cy->period_spread = imax - imin;
    cy->stick_fraction = stuck / span;
    cy->bit_speed_mean = angle / span;
    cy->surface_torque_mean = tq / span;
    cy->ssi_speed = (cy->bit_speed_max - cy->bit_speed_min) / (2.0 * cy->bit_speed_mean);
    cy->ssi_torque = (cy->surface_torque_max - cy->surface_torque_min) / cy->surface_torque_mean;
}

static void stats_none(ss_chain_cycle *cy)
{
    cy->period = cy->period_spread = NAN;
    cy->bit_speed_min = cy->bit_speed_max = cy->bit_speed_mean = NAN;
    cy->surface_torque_min = cy->surface_torque_max = cy->surface_torque_mean = NAN;
    cy->ssi_speed = cy->ssi_torque = NAN;
    cy->stick_fraction = NAN;
}

int ss_chain_verdict_options_check(const ss_chain_verdict_options *vo, ss_error *err)
{
    if (!(vo->max_duration > 0.0) || !isfinite(vo->max_duration))
        return ss_error_set(err, SS_ERR_INPUT, "run.max_duration", "run.max_duration = %g s: must be finite and > 0",
                            vo->max_duration);
    if (!(vo->tolerance >= 0.0 && vo->tolerance < 1.0))
        return ss_error_set(err, SS_ERR_INPUT, "verdict.tolerance",
                            "verdict.tolerance = %g: must be > 0 and < 1 (0 in the options: the default %g)", vo->tolerance,
                            SS_VERDICT_TOLERANCE);
    if (vo->k_max < 0 || vo->k_max > SS_VERDICT_K_LIMIT)
        return ss_error_set(err, SS_ERR_INPUT, "verdict.k_max", "verdict.k_max = %d: must be 0 (default %d) to %d",
                            vo->k_max, SS_VERDICT_K_MAX, SS_VERDICT_K_LIMIT);
    return SS_OK;
}

int ss_chain_decide(const ss_chain *c, const ss_chain_options *opts, const ss_chain_verdict_options *vo,
                    ss_chain_verdict *out, ss_error *err)
{
    memset(out, 0, sizeof *out);
    stats_none(&out->stats);
    out->contraction = out->tolerance = out->window_start = out->window_end = NAN;
    out->settling_bound = out->settling_contraction = out->settling_more_time = NAN;
    int st = ss_chain_verdict_options_check(vo, err);
    if (st)
        return st;
    ss_chain_options o = *opts;
    o.duration = vo->max_duration;
    if ((st = ss_chain_options_check(c, &o, err)))
        return st;
    int k_max = vo->k_max > 0 ? vo->k_max : SS_VERDICT_K_MAX;
    double tol = vo->tolerance > 0.0 ? vo->tolerance : SS_VERDICT_TOLERANCE;
    vrun v;
    memset(&v, 0, sizeof v);
    v.c = c;
    size_t n = c->nodes, m = 2 * n; /* twists, speeds, integral: all but the bit angle */
    v.group = malloc(m * sizeof *v.group);
    if (!v.group || ss_return_map_init(&v.map, m, v.group, k_max, tol) ||
        !(v.ring = malloc((size_t)v.map.depth * sizeof *v.ring))) {
        free(v.group);
        ss_return_map_free(&v.map);
        return ss_error_set(err, SS_ERR_NOMEM, "", "verdict: out of memory");
    }
    for (size_t i = 0; i < m; i++)
        v.group[i] = i < n - 1 ? 0 : i < 2 * n - 1 ? 1 : 2;
    ss_chain_hooks hooks = {on_switch, &v, 1, NULL};
    ss_chain_summary sum;
    st = ss_chain_run_hooked(c, &o, accumulate, &v, &hooks, &sum, err);
    out->method = sum.method;
    out->exact_until = sum.exact_until;
    out->breakaways = v.breakaways;
    out->time = sum.t_end;
    out->stats.method = sum.method;
    out->stats.exact_until = sum.exact_until;
    if (st < 0 && st != SS_ERR_EVENT_LIMIT) {
        /* a failure, not a budget */
    } else if (st == SS_STOPPED && v.found) {
        out->verdict = SS_VERDICT_STICK_SLIP;
        out->time = ss_return_map_time(&v.map, 0);
        out->cycle_breakaways = v.cycle.k;
        out->tolerance = v.cycle.bound;
        out->contraction = v.cycle.contraction;
        stats_over(&v, v.cycle.k, &out->stats);
        out->window_start = v.ring[(v.breakaways - v.cycle.k) % v.map.depth].t0;
        out->window_end = v.ring[(v.breakaways - 1) % v.map.depth].t1;
        out->stats.stick_slip = 1;
        st = SS_OK;
    } else if (st == SS_STEADY_SLIDING || st == SS_STEADY_STUCK) {
        out->verdict = st == SS_STEADY_SLIDING ? SS_VERDICT_SLIDING : SS_VERDICT_STUCK;
        out->stats.stuck = st == SS_STEADY_STUCK;
        out->stats.stick_fraction = st == SS_STEADY_STUCK ? 1.0 : 0.0;
        st = SS_OK;
    } else {
        /* The budget ran out (or the event limit). Irregular when every k
         * was tried and breakaways were still coming: the last within twice
         * the longest interval of the window. */
        long w = (long)v.map.depth - 1;
        out->verdict = SS_VERDICT_UNDECIDED;
        if (st == SS_OK)
            out->time = vo->max_duration;
        if (v.breakaways > w) {
            ss_chain_cycle cy;
            memset(&cy, 0, sizeof cy);
            stats_over(&v, w, &cy);
            double longest = cy.period_spread + 0.0;
            for (long i = v.breakaways - w; i < v.breakaways; i++) {
                const segment *g = &v.ring[i % v.map.depth];
                longest = fmax(longest, g->t1 - g->t0);
            }
            double last = v.ring[(v.breakaways - 1) % v.map.depth].t1;
            ss_return_cycle settling;
            int converging = ss_return_map_settling(&v.map, &settling);
            if (converging && sum.t_end - last <= 2.0 * longest) {
                /* Still converging to a k-cycle: undecided, not irregular. The
                 * bound shrinks by r every k returns: the returns still needed
                 * for it to reach the tolerance, times the period. */
                out->settling_k = settling.k;
                out->settling_bound = settling.bound;
                out->settling_contraction = settling.contraction;
                double returns = ceil(log(tol / settling.bound) / log(settling.contraction));
                out->settling_more_time = returns > 0.0 ? returns * settling.period : settling.period;
            } else if (sum.t_end - last <= 2.0 * longest) {
                out->verdict = SS_VERDICT_IRREGULAR;
                cy.method = sum.method;
                cy.exact_until = sum.exact_until;
                cy.stick_slip = 1;
                cy.period = NAN; /* no period: the window's span is in window_start .. time */
                out->stats = cy;
                out->window_start = v.ring[(v.breakaways - w) % v.map.depth].t0;
                out->window_end = last;
            }
        }
        st = SS_OK;
    }
    free(v.group);
    free(v.ring);
    ss_return_map_free(&v.map);
    return st;
}
