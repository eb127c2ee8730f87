/*
 * The statistics a verdict keeps between breakaways, and the verdict a run
 * comes to when it stops (src/chain/verdict_ring.h): a ring of breakaway
 * intervals, each accumulated from the run's samples (stuck time, the
 * trapezoidal integral of the surface torque, the bit's rotation, ranges)
 * and closed at its breakaway; statistics over the last intervals; and the
 * conclusion of a run that found a cycle or ran out of budget (irregular:
 * breakaways still coming within twice the longest interval of the last
 * 3 k_max, no cycle converging; undecided otherwise, with the cycle still
 * settling and the time its proof would need). Shared by every string
 * model; it knows nothing of any.
 */
#include "chain/verdict_ring.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

int ss_verdict_ring_init(ss_verdict_ring *r, int depth)
{
    memset(r, 0, sizeof *r);
    r->depth = depth;
    r->ring = malloc((size_t)depth * sizeof *r->ring);
    return r->ring ? 0 : -1;
}

void ss_verdict_ring_free(ss_verdict_ring *r)
{
    free(r->ring);
    r->ring = NULL;
}

static void segment_start(ss_verdict_segment *g, const ss_chain_sample *s)
{
    memset(g, 0, sizeof *g);
    g->t0 = s->t;
    g->angle0 = s->bit_angle;
    g->w_min = g->w_max = s->bit_speed;
    g->q_min = g->q_max = s->surface_torque;
}

void ss_verdict_ring_add(ss_verdict_ring *r, const ss_chain_sample *s, int stuck)
{
    if (!r->have_prev) {
        r->have_prev = 1;
        segment_start(&r->cur, s);
        r->prev = *s;
        return;
    }
    ss_verdict_segment *g = &r->cur;
    double dt = s->t - r->prev.t;
    if (stuck)
        g->stuck += dt;
    g->torque_integral += 0.5 * dt * (r->prev.surface_torque + s->surface_torque);
    g->w_min = fmin(g->w_min, s->bit_speed);
    g->w_max = fmax(g->w_max, s->bit_speed);
    g->q_min = fmin(g->q_min, s->surface_torque);
    g->q_max = fmax(g->q_max, s->surface_torque);
    r->prev = *s;
}

void ss_verdict_ring_close(ss_verdict_ring *r, const ss_chain_sample *s, int stuck)
{
    ss_verdict_ring_add(r, s, stuck);
    r->cur.t1 = s->t;
    r->cur.angle1 = s->bit_angle;
    r->ring[r->breakaways % r->depth] = r->cur;
    r->breakaways++;
    segment_start(&r->cur, s);
    r->prev = *s;
}

void ss_verdict_ring_stats(const ss_verdict_ring *r, long count, long cycles, ss_chain_cycle *cy)
{
    long last = r->breakaways - 1;
    double stuck = 0.0, tq = 0.0, angle = 0.0;
    double imin = INFINITY, imax = -INFINITY;
    const ss_verdict_segment *first = &r->ring[(last - count + 1) % r->depth];
    const ss_verdict_segment *end = &r->ring[last % r->depth];
    cy->bit_speed_min = cy->surface_torque_min = INFINITY;
    cy->bit_speed_max = cy->surface_torque_max = -INFINITY;
    for (long i = last - count + 1; i <= last; i++) {
        const ss_verdict_segment *g = &r->ring[i % r->depth];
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
    cy->period = span / (double)cycles;
    cy->period_spread = imax - imin;
    cy->stick_fraction = stuck / span;
    cy->bit_speed_mean = angle / span;
    cy->surface_torque_mean = tq / span;
    cy->ssi_speed = (cy->bit_speed_max - cy->bit_speed_min) / (2.0 * cy->bit_speed_mean);
    cy->ssi_torque = (cy->surface_torque_max - cy->surface_torque_min) / cy->surface_torque_mean;
}

void ss_verdict_stats_none(ss_chain_cycle *cy)
{
    cy->period = cy->period_spread = NAN;
    cy->bit_speed_min = cy->bit_speed_max = cy->bit_speed_mean = NAN;
    cy->surface_torque_min = cy->surface_torque_max = cy->surface_torque_mean = NAN;
    cy->ssi_speed = cy->ssi_torque = NAN;
    cy->stick_fraction = NAN;
}

void ss_verdict_clear(ss_chain_verdict *out)
{
    memset(out, 0, sizeof *out);
    ss_verdict_stats_none(&out->stats);
    out->contraction = out->tolerance = out->window_start = out->window_end = NAN;
    out->settling_bound = out->settling_contraction = out->settling_more_time = NAN;
}

void ss_verdict_conclude(const ss_return_map *map, const ss_verdict_ring *r, int found, const ss_return_cycle *cycle,
                         long intervals, double t_end, ss_chain_verdict *out)
{
    out->breakaways = r->breakaways;
    out->time = t_end;
    if (found) {
        out->verdict = SS_VERDICT_STICK_SLIP;
        out->time = ss_return_map_time(map, 0);
        out->cycle_breakaways = cycle->k;
        out->tolerance = cycle->bound;
        out->contraction = cycle->contraction;
        ss_verdict_ring_stats(r, intervals, intervals / cycle->k, &out->stats);
        out->window_start = r->ring[(r->breakaways - intervals) % r->depth].t0;
        out->window_end = r->ring[(r->breakaways - 1) % r->depth].t1;
        out->stats.stick_slip = 1;
        return;
    }
    /* The budget ran out. Irregular when every k was tried and breakaways
     * were still coming: the last within twice the longest interval of the
     * window. */
    long w = (long)map->depth - 1;
    out->verdict = SS_VERDICT_UNDECIDED;
    if (r->breakaways <= w)
        return;
    ss_chain_cycle cy;
    memset(&cy, 0, sizeof cy);
    ss_verdict_ring_stats(r, w, 1, &cy);
    double longest = cy.period_spread + 0.0;
    for (long i = r->breakaways - w; i < r->breakaways; i++) {
        const ss_verdict_segment *g = &r->ring[i % r->depth];
        longest = fmax(longest, g->t1 - g->t0);
    }
    double last = r->ring[(r->breakaways - 1) % r->depth].t1;
    if (!(t_end - last <= 2.0 * longest))
        return;
    ss_return_cycle settling;
    if (ss_return_map_settling(map, &settling)) {
        /* Still converging to a k-cycle: undecided, not irregular. The
         * bound shrinks by r every k returns: the returns still needed for
         * it to reach the tolerance, times the period. */
        out->settling_k = settling.k;
        out->settling_bound = settling.bound;
        out->settling_contraction = settling.contraction;
        double returns = ceil(log(map->tol / settling.bound) / log(settling.contraction));
        out->settling_more_time = returns > 0.0 ? returns * settling.period : settling.period;
        return;
    }
    out->verdict = SS_VERDICT_IRREGULAR;
    cy.stick_slip = 1;
    cy.period = NAN; /* no period: the window's span is in window_start .. time */
    out->stats = cy;
    out->window_start = r->ring[(r->breakaways - w) % r->depth].t0;
    out->window_end = last;
}
