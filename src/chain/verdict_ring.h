/*
 * Internal: what every string model's verdict keeps between breakaways
 * (src/chain/verdict_ring.c), for the lumped string's ss_chain_decide and
 * the distributed string's ss_dstring_decide: the statistics of each
 * breakaway interval, accumulated from the run's samples and closed at the
 * breakaway, in a ring as deep as the return map's; the statistics over the
 * last intervals; and the verdict a run comes to when it stops (a cycle
 * found, or the budget out: irregular, or undecided with the cycle still
 * settling).
 */
#ifndef STICKSLIP_VERDICT_RING_H
#define STICKSLIP_VERDICT_RING_H

#include "core/return_map.h"
#include "stickslip/chain/chain.h"

/* One breakaway interval (from the breakaway before, the first from t = 0). */
typedef struct ss_verdict_segment {
    double t0, t1, angle0, angle1, stuck, torque_integral;
    double w_min, w_max, q_min, q_max;
} ss_verdict_segment;

typedef struct ss_verdict_ring {
    int depth;
    ss_verdict_segment *ring; /* [depth], interval i ends at breakaway i */
    ss_verdict_segment cur;
    ss_chain_sample prev;
    int have_prev;
    long breakaways;
} ss_verdict_ring;

/* 0, or -1 when out of memory. */
int ss_verdict_ring_init(ss_verdict_ring *r, int depth);
void ss_verdict_ring_free(ss_verdict_ring *r);
/* A sample; stuck: the string was stuck from the previous sample to it. */
void ss_verdict_ring_add(ss_verdict_ring *r, const ss_chain_sample *s, int stuck);
/* A breakaway at sample s (added as ss_verdict_ring_add does): closes the
 * interval and starts the next from s. */
void ss_verdict_ring_close(ss_verdict_ring *r, const ss_chain_sample *s, int stuck);
/* Statistics over the last `count` closed intervals (count <= depth);
 * period: their span divided by `cycles`. */
void ss_verdict_ring_stats(const ss_verdict_ring *r, long count, long cycles, ss_chain_cycle *cy);
/* Every statistic NAN. */
void ss_verdict_stats_none(ss_chain_cycle *cy);
/* *out set to "nothing yet" (undecided, NAN fields). */
void ss_verdict_clear(ss_chain_verdict *out);

/* The verdict of a run that ended at t_end with a cycle found (found:
 * stick-slip, with statistics over the last `intervals` intervals, a whole
 * number of the cycle's k) or without (the budget ran out: irregular when
 * breakaways were still coming and no cycle was converging, else
 * undecided, with the settling cycle if there is one). tol is the map's
 * tolerance; sets every field of *out but method and exact_until. */
void ss_verdict_conclude(const ss_return_map *map, const ss_verdict_ring *r, int found, const ss_return_cycle *cycle,
                         long intervals, double t_end, ss_chain_verdict *out);

#endif
