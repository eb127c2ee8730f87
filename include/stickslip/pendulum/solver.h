/*
 * The exact event-driven solver. The motion is a sequence of phases (stick,
 * forward slip, backward slip), each solved in closed form; a phase ends at
 * an event found between analytic extrema of the bit speed (never by
 * stepping), and the stick rule of Eqs. 8-11 picks the next phase. The
 * solver is a caller-owned value: no allocation, no global state, so any
 * number may run at once in different threads.
 */
#ifndef STICKSLIP_SOLVER_H
#define STICKSLIP_SOLVER_H

#include "stickslip/pendulum/system.h"

#ifdef __cplusplus
extern "C" {
#endif

enum ss_phase {
    SS_PHASE_STICK = 0,
    SS_PHASE_SLIP_FORWARD = 1,
    SS_PHASE_SLIP_BACKWARD = -1
};

/* The phase's name as written in CSV: "stick", "slip", "back-slip". */
const char *ss_phase_name(int phase);

enum ss_start_kind {
    SS_START_PAPER, /* t = 0 at the stick->slip threshold (Sect. 2.4) */
    SS_START_REST,  /* string untwisted, bit at rest, table at phi */
    SS_START_STATE  /* given relative angle and bit speed */
};

typedef struct ss_start {
    int kind;         /* enum ss_start_kind */
    double theta_rel; /* SS_START_STATE: x(0), rad */
    double bit_speed; /* SS_START_STATE: theta_B'(0), rad/s */
} ss_start;

/* One phase, with its closed form. */
typedef struct ss_segment {
    int phase;        /* enum ss_phase */
    double t0, t1;    /* start and end; t1 = +INFINITY if it never ends */
    double x0, xdot0; /* relative angle and relative speed at t0 */
    double x1;        /* relative angle at t1 (the speed there is -phi); NAN if t1 is infinite */
    double offset;    /* slip: equilibrium angle; stick: unused (0) */
    double p, q;      /* slip: coefficients of x - offset (see src/pendulum/oscillator.h) */
} ss_segment;

/* The state of the motion at one instant. */
typedef struct ss_sample {
    double t;               /* s */
    double theta_rel;       /* x = theta_B - phi t, rad */
    double omega_rel;       /* x', rad/s */
    double bit_speed;       /* theta_B' = x' + phi, rad/s */
    double drive_torque;    /* torque of the string on the bit, N m */
    double friction_torque; /* torque of the rock on the bit, N m */
    int phase;              /* enum ss_phase */
} ss_sample;

typedef struct ss_solver {
    ss_system sys;
    double sigma, omega_n, delta, w; /* oscillator constants (Eqs. 15-16) */
    int regime;
    ss_segment next; /* the phase that ss_solver_step returns next */
    long segments;   /* phases returned so far */
    long breakaways; /* stick->slip transitions after t = 0 */
    int steady;      /* the returned phase lasts for ever */
} ss_solver;

/* Checks sys and start and prepares the first phase. */
int ss_solver_init(ss_solver *s, const ss_system *sys, const ss_start *start, ss_error *err);

/* Returns the next phase in *seg, with its end t1 and the event that ends it
 * resolved. SS_OK, or SS_STEADY_SLIDING when *seg lasts for ever (no later
 * call is useful), or an error (SS_ERR_NUMERIC) with err filled. */
int ss_solver_step(ss_solver *s, ss_segment *seg, ss_error *err);

/* The state at time t (t0 <= t <= t1) within a phase. */
void ss_segment_sample(const ss_solver *s, const ss_segment *seg, double t, ss_sample *out);

/* Extremes of the bit speed, of x and of the drive torque over a phase
 * (over [t0, t1], or [t0, infinity) for a phase that never ends). */
typedef struct ss_segment_range {
    double bit_speed_min, bit_speed_max;
    double theta_min, theta_max;
    double torque_min, torque_max;
} ss_segment_range;
void ss_segment_range_get(const ss_solver *s, const ss_segment *seg, ss_segment_range *r);

#ifdef __cplusplus
}
#endif
#endif
