/*
 * Internal: statistics of a run over a window [settle, end], from its
 * samples, for every string model's window measure (the lumped string's
 * ss_chain_analyse, the distributed string's ss_dstring_analyse). The
 * caller says of each sample whether the string is stuck from it on and
 * whether it is a breakaway; the window keeps the ranges, the trapezoidal
 * mean of the surface torque, the stuck time, and the intervals between
 * breakaways.
 */
#ifndef STICKSLIP_CHAIN_WINDOW_H
#define STICKSLIP_CHAIN_WINDOW_H

#include "stickslip/chain/chain.h"

typedef struct ss_window {
    double settle;
    int started, prev_stuck;
    ss_chain_sample first, prev; /* the window's first sample and the last one added */
    double stuck_time, torque_integral;
    double last_breakaway, interval_sum, interval_min, interval_max;
    long breakaways, intervals;
    ss_chain_cycle *out;
} ss_window;

/* A window from `settle` on, filling *out (zeroed here). */
void ss_window_start(ss_window *w, double settle, ss_chain_cycle *out);
/* Adds sample s (ignored before settle): stuck says the string is stuck
 * from s to the next sample, breakaway that it breaks away at s. */
void ss_window_add(ss_window *w, const ss_chain_sample *s, int stuck, int breakaway);
/* Completes *out: breakaways, stick_slip (at least one), stuck (the whole
 * span), stick fraction, period and spread, means and severity indices.
 * SS_ERR_INPUT when no span followed the settling time. */
int ss_window_finish(ss_window *w, ss_error *err);

#endif
