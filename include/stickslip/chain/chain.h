/*
 * The lumped drill string (issue 6): a chain of n point inertias from the
 * top drive (node 0) to the bit (node n-1), joined by torsional springs with
 * dampers in parallel, with dampers to the ground at any node, a top drive
 * (constant speed, constant motor torque, or an inertia under a PI speed
 * controller) and a friction law at the bit with exact stick: a stuck bit is
 * locked until the torque needed to hold it exceeds the static limit (a law
 * with memory, LuGre, is smooth instead: the bit is never locked, "stuck"
 * is |w| below friction.stick_speed). Runs go by one of two paths: the exact
 * modal path (Coulomb friction: each phase is linear and solved in closed
 * form) or SUNDIALS CVODE (any law), both with the same events and outputs.
 * docs/lumped.md derives the model.
 */
#ifndef STICKSLIP_CHAIN_H
#define STICKSLIP_CHAIN_H

#include <stddef.h>

#include "stickslip/laws/friction.h"
#include "stickslip/core/status.h"
#include "stickslip/model/drive.h"
#include "stickslip/model/speed_profile.h"
#include "stickslip/model/string_model.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A switch of the drive at time t (a schedule's drive.mode): from t on the
 * drive is `drive` (its speed and profile those of the chain's drive), the
 * PI's integral set so that the motor torque does not jump (bumpless), a
 * speed drive's node put at its speed. */
typedef struct ss_drive_switch {
    double t;
    ss_drive drive;
} ss_drive_switch;

/* The string. Arrays are owned by the chain (ss_chain_create). */
typedef struct ss_chain {
    size_t nodes;           /* n >= 2 */
    double *inertia;        /* [n] kg m^2; [0] the top drive's (unused under SPEED), [n-1] the bit's */
    double *stiffness;      /* [n-1] N m/rad, spring i joins node i and i+1 */
    double *damping;        /* [n-1] N m s/rad, damper in parallel with spring i */
    double *ground_damping; /* [n] N m s/rad, damper from node i to the ground */
    ss_drive drive;
    ss_friction friction;
    ss_speed_profile *speed_profile; /* owned (freed by ss_chain_free), or NULL: what drive.profile
                                      * points to when the chain keeps its measured speed itself */
    ss_speed_profile *load; /* owned, or NULL: the bit's load over time (a schedule's bit.wob and
                             * bit.on_bottom), the factor on the friction's static and kinetic
                             * torques at time t (values >= 0); CVODE path only */
    ss_drive_switch *switches; /* owned, [n_switches], times increasing and > 0: the drive's switches
                                * (a schedule's drive.mode); CVODE path only */
    size_t n_switches;
} ss_chain;

/* A chain of `nodes` nodes with every array zeroed; NULL if nodes < 2 or
 * out of memory. Free with ss_chain_free, which sets *chain to NULL. */
ss_chain *ss_chain_create(size_t nodes);
void ss_chain_free(ss_chain **chain);
/* 0 when every value is finite and in range; else SS_ERR_INPUT naming the
 * field ("chain.stiffness.3", "drive.kp", ...). */
int ss_chain_check(const ss_chain *chain, ss_error *err);

/* The chain of a string of sections (listed top to bottom) cut into
 * `elements` elements in all: each section gets a share proportional to its
 * wave travel time L sqrt(rho/G) (largest remainders, at least one each, so
 * elements >= n_sections). An element of length l and polar second moment
 * J_p = pi (D^4 - d^4)/32 has stiffness G J_p / l and inertia rho J_p l,
 * half lumped at each of its two nodes. Node 0 also gets drive_inertia
 * (the top drive's), the bit node bit_inertia (bit and any BHA not given as
 * a section). Dampers are zero, drive and friction unset: the caller fills
 * them. *out is freed with ss_chain_free. */
int ss_chain_from_sections(const ss_section *sections, size_t n_sections, size_t elements,
                           double drive_inertia, double bit_inertia, ss_chain **out, ss_error *err);

/* Boundary conditions for the natural frequencies. */
enum ss_chain_end {
    SS_END_FIXED = 0, /* top: the drive turns at constant speed; bit: stuck */
    SS_END_FREE = 1   /* top: the drive inertia is free; bit: free */
};
/* The lowest `count` undamped natural frequencies (rad/s, ascending) with
 * the given end conditions, rigid-body (zero) modes left out. *found gets
 * how many were written (fewer when the chain has fewer modes). */
int ss_chain_natural_frequencies(const ss_chain *chain, int top, int bit, double *omega,
                                 size_t count, size_t *found, ss_error *err);

/* The exact path decomposes each phase's matrix (2 states a node) once per
 * run, O(nodes^3) time and O(nodes^2) memory: AUTO takes it up to
 * SS_CHAIN_EXACT_AUTO_NODES nodes (about 2 s of decomposition there; CVODE,
 * O(nodes) a step, is faster beyond), and EXACT refuses chains of more than
 * SS_CHAIN_EXACT_MAX_NODES (minutes of decomposition, a few hundred MB). */
#define SS_CHAIN_EXACT_AUTO_NODES 256
#define SS_CHAIN_EXACT_MAX_NODES 1024

enum ss_chain_method {
    SS_METHOD_AUTO = 0,  /* exact when the law is not speed dependent, the chain has at most
                            SS_CHAIN_EXACT_AUTO_NODES nodes and the phases are diagonalisable, else CVODE */
    SS_METHOD_EXACT = 1, /* modal closed form per phase (Coulomb only, at most SS_CHAIN_EXACT_MAX_NODES nodes) */
    SS_METHOD_CVODE = 2  /* SUNDIALS CVODE, BDF, restarted at every switch */
};

typedef struct ss_chain_options {
    int method;       /* enum ss_chain_method */
    double duration;  /* s, > 0 and finite */
    double dt;        /* sampling step, s, > 0 (events are written as well) */
    double rtol;      /* CVODE relative tolerance; 0: 1e-10 */
    double atol;      /* CVODE absolute tolerance on speeds (rad/s); 0: 1e-10 */
    long max_events;  /* bound on mode switches; 0: 10^7 */
} ss_chain_options;

/* The state of the string at one instant. Start: untwisted, at rest, the
 * bit stuck; the drive's speed, torque or set point applies from t = 0. */
typedef struct ss_chain_sample {
    double t;               /* s */
    double bit_angle;       /* rad, 0 at t = 0 */
    double bit_speed;       /* rad/s */
    double bit_torque;      /* torque of the string on the bit (last spring and damper), N m */
    double friction_torque; /* T_f resisting the bit, N m, signed as the pendulum's (Eqs. 8-11): T(w) sign(w) in slip, H in stick
                               (a law with memory: its T(w, z) in every phase) */
    double drive_speed;     /* top drive speed w_0, rad/s */
    double drive_torque;    /* motor torque (SPEED: the torque that keeps the speed), N m */
    double surface_torque;  /* torque in the top spring and damper, N m */
    double twist;           /* theta_0 - theta_bit, rad */
    int phase;              /* enum ss_phase (stick, slip, back-slip) */
    int event;              /* 1: one of the two samples written at a mode switch */
} ss_chain_sample;

typedef int (*ss_chain_sample_fn)(void *user, const ss_chain_sample *sample);

typedef struct ss_chain_summary {
    long rows;       /* samples written */
    long events;     /* mode switches */
    long breakaways; /* stick -> slip switches */
    double t_end;    /* time of the last sample */
    int method;      /* the path that ended the run: SS_METHOD_EXACT or SS_METHOD_CVODE */
    double exact_until; /* AUTO: when the exact path handed the run to CVODE, because its rounding could no
                           longer resolve the bit's speed (a state far above the friction's scale); 0: no
                           hand-over */
} ss_chain_summary;

/* The checks ss_chain_run makes before it starts: the chain, the options,
 * and that the method applies. SS_OK or SS_ERR_INPUT. */
int ss_chain_options_check(const ss_chain *chain, const ss_chain_options *opts, ss_error *err);

/* Runs from the rest start to opts->duration, writing samples on the grid
 * t = k dt and twice at every switch (end of the old phase, start of the
 * new one). SS_OK, SS_STOPPED (callback returned non-zero) or an error;
 * fn and summary may be NULL. */
int ss_chain_run(const ss_chain *chain, const ss_chain_options *opts, ss_chain_sample_fn fn,
                 void *user, ss_chain_summary *summary, ss_error *err);

/* Statistics of a run after a settling time: the stick-slip limit cycle. */
typedef struct ss_chain_cycle {
    int stick_slip;          /* the bit broke away (so had stuck) after the settling time */
    int stuck;               /* the bit stayed stuck through the whole measured span */
    long breakaways;         /* stick -> slip switches after it */
    double period;           /* mean time between those breakaways, s (NAN if < 2) */
    double period_spread;    /* largest minus smallest of those intervals, s */
    double stick_fraction;   /* time stuck / time, after settling */
    double bit_speed_min, bit_speed_max, bit_speed_mean;         /* rad/s */
    double surface_torque_min, surface_torque_max, surface_torque_mean; /* N m */
    double ssi_speed;        /* (max - min) / (2 mean) of the bit speed */
    double ssi_torque;       /* (max - min) / mean of the surface torque */
    int method;              /* path that ended the run */
    double exact_until;      /* as ss_chain_summary's: CVODE from then on; 0: no hand-over */
} ss_chain_cycle;

/* Runs as ss_chain_run and measures over [settle, duration]: ranges from
 * every sample (grid and events), means as time averages (the bit speed's
 * exactly, from its angle). */
int ss_chain_analyse(const ss_chain *chain, const ss_chain_options *opts, double settle,
                     ss_chain_cycle *cycle, ss_error *err);

/* The verdict of a run from rest (src/chain/chain_verdict.c, docs/lumped.md
 * "Verdicts"): the run goes on until one of these is proven, or the budget
 * of simulated time runs out. */
enum ss_verdict {
    SS_VERDICT_UNDECIDED = 0,  /* the budget ran out before anything was proven */
    SS_VERDICT_STICK_SLIP = 1, /* the state at breakaways repeats: a k-cycle within the tolerance */
    SS_VERDICT_SLIDING = 2,    /* a slip proven never to end (exact path: modal transient bound) */
    SS_VERDICT_STUCK = 3,      /* a stick proven never to end (exact path: modal transient bound) */
    SS_VERDICT_IRREGULAR = 4   /* breakaways kept coming, no k-cycle (k <= k_max) repeated */
};
/* "stick-slip", "sliding", "stuck", "irregular", "undecided". */
const char *ss_verdict_name(int verdict);

#define SS_VERDICT_TOLERANCE 1e-8 /* default: scaled distance of the last breakaway state from the cycle */
#define SS_VERDICT_K_MAX 16       /* default: longest cycle looked for, in breakaways */
#define SS_VERDICT_K_LIMIT 256
#define SS_VERDICT_MAX_DURATION 5000.0 /* default budget, s of simulated time */

typedef struct ss_chain_verdict_options {
    double max_duration; /* budget of simulated time, s, > 0 */
    double tolerance;    /* relative, < 1; 0: SS_VERDICT_TOLERANCE */
    int k_max;           /* 0: SS_VERDICT_K_MAX; at most SS_VERDICT_K_LIMIT */
} ss_chain_verdict_options;

typedef struct ss_chain_verdict {
    int verdict;          /* enum ss_verdict */
    int cycle_breakaways; /* stick-slip: k, the breakaways in one period of the cycle; else 0 */
    double time;          /* simulated time it took: when the proof was complete, or the budget */
    double tolerance;     /* stick-slip: bound on the scaled distance of the last breakaway state from the
                             cycle (see src/core/return_map.h); else NAN */
    double contraction;   /* stick-slip: observed contraction of the k-th return map; NAN at the rounding floor */
    int at_grid_resolution; /* stick-slip on a time grid (the distributed string): 1 when the cycle repeats to
                               the grid's resolution (returns up to a step apart in phase), not the tolerance */
    double window_start;  /* start of the statistics' span (the cycle's first breakaway; irregular: the
                             window of the last 3 k_max intervals); NAN when there are none */
    double window_end;    /* its end: the last breakaway of the cycle or window; NAN when there are none */
    long breakaways;      /* in the whole run */
    /* undecided with breakaways still coming whose return map contracts towards a cycle not yet settled
     * within the tolerance (a longer budget would prove it): its k (0: none such), the scaled distance
     * bound and the contraction per return, and an estimate of the simulated time still needed */
    int settling_k;
    double settling_bound, settling_contraction, settling_more_time;
    int method;           /* path that ended the run */
    double exact_until;   /* as ss_chain_summary's */
    /* stick-slip: over exactly the k intervals of the cycle (period: their sum); irregular: over the window
     * (period NAN, period_spread the spread of its intervals); sliding/stuck/undecided: NAN but for
     * stick_fraction (0 sliding, 1 stuck) and stuck. stick_slip: 1 for stick-slip and irregular. */
    ss_chain_cycle stats;
} ss_chain_verdict;

int ss_chain_verdict_options_check(const ss_chain_verdict_options *vo, ss_error *err);
/* Runs from rest (opts as for ss_chain_run; its duration is replaced by
 * the budget vo->max_duration) until a verdict is proven. SS_OK with *out
 * filled (undecided included), or an error of the run. */
int ss_chain_decide(const ss_chain *chain, const ss_chain_options *opts, const ss_chain_verdict_options *vo,
                    ss_chain_verdict *out, ss_error *err);

#ifdef __cplusplus
}
#endif
#endif
