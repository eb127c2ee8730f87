/*
 * Analysis of one friction case: the stick-slip limit cycle (Table 1) and
 * the critical friction difference at which stick-slip appears (Sect. 4).
 */
#ifndef STICKSLIP_ANALYSIS_H
#define STICKSLIP_ANALYSIS_H

#include "stickslip/pendulum/solver.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct ss_cycle {
    int stick_slip;        /* 1: the bit sticks once per cycle (a limit cycle) */
    double slip_time;      /* s, per cycle (NAN without stick-slip) */
    double stick_time;     /* s, per cycle (NAN without stick-slip) */
    double period;         /* s (NAN without stick-slip) */
    double peak_bit_speed; /* rad/s: over the cycle, or over the transient */
    double theta_min, theta_max;   /* relative angle range, rad (same span) */
    double torque_min, torque_max; /* drive torque range, N m (same span) */
    double steady_twist;   /* rad: slip equilibrium when there is no stick-slip, else NAN */
    int backward_slips;    /* backward slips per cycle */
    int phases;            /* phases per cycle (or in the transient) */
} ss_cycle;

/* Characterises the motion from the paper's start (the breakaway state).
 * The breakaway state recurs exactly at the end of every stick, so the
 * first cycle is the limit cycle. max_phases bounds the phases of a cycle
 * (0: 10000). */
int ss_cycle_analyse(const ss_system *sys, long max_phases, ss_cycle *cycle, ss_error *err);

/* The critical static-minus-kinetic torque T_S - T_K (N m) above which the
 * system sticks, for the other inputs of sys (its static_torque is
 * ignored): the value at which the first trough of the bit speed after a
 * breakaway grazes zero. +INFINITY when stick-slip never occurs (xi >= 1,
 * or xi so close to 1 that the boundary lies beyond the range of doubles).
 * Divide by W_B * Rbar for the friction difference mu_S - mu_K. */
int ss_critical_torque_difference(const ss_system *sys, double *delta_torque, ss_error *err);

/* The first trough of the bit speed after a breakaway (rad/s) for the
 * torque difference delta_torque; +INFINITY when the bit speed has none.
 * Stick-slip occurs exactly when it is <= 0. */
double ss_breakaway_trough(const ss_system *sys, double delta_torque);

#ifdef __cplusplus
}
#endif
#endif
