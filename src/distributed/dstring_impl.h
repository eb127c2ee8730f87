/*
 * Internal: the two ends of the distributed string, as the stepping loop
 * (src/distributed/dstring_run.c) calls them (src/distributed/dstring_ends.c).
 * An end with inertia is a first-order system driven by the wave arriving
 * at it; its step functions take that wave linear in time over the step
 * (the run holds it constant); both are solved in closed form: the drive in
 * src/distributed/dstring_drive.c, the bit in src/distributed/dstring_ends.c.
 */
#ifndef STICKSLIP_DSTRING_IMPL_H
#define STICKSLIP_DSTRING_IMPL_H

#include "stickslip/distributed/dstring.h"

/* The top drive over one step (src/distributed/dstring_drive.c). Its
 * inertia is linear between events: the state x = (w0, z, x_l, x_h), z the
 * integral of (reference - w0) (PI, ZTorque), x_l and x_h ZTorque's filter
 * states (only when the drive carries filters: dim 4, else dim 2), obeys
 * x' = A x + g(s) on each piece of the step with g linear in s (the
 * arriving wave b from below and the set point are linear in time there),
 * so x(d) = E x(0) + d P1 g(0) + d P2 (g(d) - g(0)) with E = e^{Ad},
 * Pk = phi_k(Ad) (phi_k(X) = sum X^j / (j + k)!), and the mean of x over
 * the piece is P1 x(0) + d P2 g(0) + d P3 (g(d) - g(0)). ZTorque's sensed
 * torque is T_m - J w0' = b + R w0 (the string's torque at node 0, b + Z w0,
 * and the drive's damper), linear in the state. A step is cut into pieces
 * at the set point's knots (drive.speed_file under a PI) and at the events
 * of the motor's torque limit: the PI's output reaching +-limit, and, at
 * the limit, the PI's own dynamics turning its output back inside (then A
 * is the torque drive's at +-limit and the integral follows
 * z' = kp/ki (w0' - reference')). The events are roots of the closed-form
 * motion inside the piece. */
#define SS_DRIVE_DIM 4

typedef struct ss_phi_set {
    double E[SS_DRIVE_DIM][SS_DRIVE_DIM], P1[SS_DRIVE_DIM][SS_DRIVE_DIM], P2[SS_DRIVE_DIM][SS_DRIVE_DIM],
        P3[SS_DRIVE_DIM][SS_DRIVE_DIM];
} ss_phi_set;

typedef struct ss_drive_map {
    int mode;       /* enum ss_drive_mode of the string's drive */
    int dim;        /* 2 (w0, z), or 4 with ZTorque's filters (x_l, x_h) */
    double h, inertia, resistance; /* step; J; Z of the top segment + the drive's damper */
    double damping;                /* the drive's damper to the ground */
    double kp, ki, set_point;      /* PI, ZTorque (else 0); set_point the constant one (PI) or the speed (SPEED) */
    double u_torque;               /* TORQUE: the motor torque; else 0 */
    double limit;                  /* PI, ZTorque, SPEED: the motor's torque limit (0: none) */
    double power;                  /* PI, ZTorque, SPEED: the motor's power limit, W (0: none) */
    int nonlinear;                 /* a power limit, or a speed drive's limit: the drive's steps by
                                    * src/distributed/dstring_drive_limit.c */
    double gain;                   /* ZTorque: k / zeta (the reference gives way by gain (x_l - x_h)); else 0 */
    double w_low, w_high;          /* the filters' corners 2 pi / T, rad/s (dim 4) */
    const ss_speed_profile *profile; /* SPEED: the imposed speed over time; PI: the set point; or NULL */
    double A[SS_DRIVE_DIM][SS_DRIVE_DIM], A_sat[SS_DRIVE_DIM][SS_DRIVE_DIM]; /* free (PI, TORQUE), at the limit */
    ss_phi_set full, full_sat;     /* their maps over a whole step */
} ss_drive_map;

/* The drive's state between steps: speed, PI integral, at the limit or not
 * (+1, -1, 0), the cursor into the profile (t[knot] <= t, with the imposed
 * angle turned up to t[knot] under SPEED), ZTorque's filter states. */
typedef struct ss_drive_state {
    double w, z;
    int sat;
    size_t knot;
    double knot_angle;
    double xl, xh;
} ss_drive_state;

/* What a step of the drive gave: the angle it turned (its mean speed times
 * h), the motor's work and the drive damper's dissipation over it (the
 * trapezoid of each piece), the motor torque at its end, the events. */
typedef struct ss_drive_out {
    double angle, work, damper, motor;
    int events;
} ss_drive_out;

/* The map of the drive of s over one step s->step (every mode). */
void ss_dstring_drive_map(const ss_dstring *s, ss_drive_map *m);
/* The state at t = 0, from rest: at the limit already when the PI's output
 * kp * set point starts beyond it. */
void ss_dstring_drive_start(const ss_drive_map *m, ss_drive_state *x);
/* TORQUE, PI: one step from t0 to t0 + h, the wave arriving from below
 * linear from b0 to b1 over it. SS_OK, or SS_ERR_NUMERIC if the limit
 * switched more often in the step than any motion can. */
int ss_dstring_drive_advance(const ss_drive_map *m, ss_drive_state *x, double t0, double b0, double b1,
                             ss_drive_out *out);
/* The map m over a part d of its step (d <= m->h): the same drive, its
 * step maps for d (a step cut at a switch of the drive). */
void ss_dstring_drive_map_span(const ss_drive_map *m, double d, ss_drive_map *out);
/* The motor torque at state x and time t (TORQUE, PI). */
double ss_dstring_drive_motor(const ss_drive_map *m, const ss_drive_state *x, double t);
/* SPEED: the imposed speed at t (t never decreasing from call to call) and,
 * in *angle, the angle turned from 0 to t (exact: the profile is linear
 * between its points). */
double ss_dstring_imposed_speed(const ss_drive_map *m, ss_drive_state *x, double t, double *angle);
/* The set point (PI) or the imposed speed (SPEED) at t, and its slope. */
double ss_dstring_set_point(const ss_drive_map *m, double t, double *slope);

/* The profile's piece at cursor k: its value at t >= t[k] and slope. */
double ss_dstring_profile_piece(const ss_speed_profile *p, size_t k, double t, double *slope);
/* Moves the cursor past every knot at or before t (adding each piece's
 * exact area to knot_angle). */
void ss_dstring_profile_cursor(const ss_speed_profile *p, ss_drive_state *x, double t);

/* The drive whose motor equation is nonlinear or whose speed is held until
 * a limit (m->nonlinear: a power limit on a PI or ZTorque drive, a speed
 * drive's torque or power limit; src/distributed/dstring_drive_limit.c).
 * The limit at speed w, min(torque limit, P / |w|), and its slope dL/dw. */
double ss_dstring_drive_limit_at(const ss_drive_map *m, double w, double *slope);
void ss_dstring_drive_limit_start(const ss_drive_map *m, ss_drive_state *x);
int ss_dstring_drive_limit_advance(const ss_drive_map *m, ss_drive_state *x, double t0, double b0, double b1,
                                   ss_drive_out *out);
/* The motor torque at x and t with the wave b arriving from below. */
double ss_dstring_drive_limit_motor(const ss_drive_map *m, const ss_drive_state *x, double t, double b);

/* The drives of a run with switches (src/distributed/dstring_switch.c):
 * the string's drive and each switch's, mapped, and the first grid step at
 * which each is in force (the first grid time at or after its time). */
typedef struct ss_drive_plan {
    size_t count;        /* 1 + the string's n_switches */
    ss_drive_map *maps;  /* [count] */
    long *from_step;     /* [count], from_step[0] = 0 */
    double *at;          /* [count]: each switch's time (at[0] = 0) */
    int *inside;         /* [count]: the switch is cut into its step exactly (an inertia's drive to an
                          * inertia's, off the grid); else it acts at the grid time from_step */
    int filters;         /* ZTorque's filters measure under every drive of the run */
    double w_low, w_high; /* their corners, rad/s */
} ss_drive_plan;

/* SS_OK or SS_ERR_NOMEM (nothing to free then). */
int ss_dstring_plan_init(const ss_dstring *s, ss_drive_plan *p);
void ss_dstring_plan_free(ss_drive_plan *p);
/* The step from t0 of the drive in force (index *k of the plan) with the
 * switches inside it cut in exactly (plan->inside): each part of the step
 * under its own drive, the bumpless transfer at the switch's time; *k moves
 * past them. As ss_dstring_drive_advance otherwise (b held over the step). */
int ss_dstring_plan_advance(const ss_drive_plan *p, size_t *k, long step, ss_drive_state *x, double t0, double b,
                            ss_drive_out *out);
/* The index of the drive in force at grid step `step`. */
size_t ss_dstring_plan_at(const ss_drive_plan *p, long step);
/* An imposed speed (a speed drive without a limit: no inertia stepped). */
int ss_dstring_map_imposed(const ss_drive_map *m);
/* The switch to the drive m at time t, the drive turning at w0 under the
 * motor torque `motor`: bumpless (a PI's integral set so that its motor
 * torque goes on, a limit entered with the integral clamped on it; a
 * limited speed drive put on its speed; an imposed speed from the next node
 * time). */
void ss_dstring_switch_to(const ss_drive_map *m, ss_drive_state *x, double t, double w0, double motor);
/* ZTorque's filters over a step of h under a sensed torque tau held (an
 * imposed speed in a run whose drives carry the filters). */
void ss_dstring_filters_held(const ss_drive_plan *p, ss_drive_state *x, double tau, double h);

/* The bit with inertia J > 0 at the lower end of a segment of impedance Z,
 * a damper C to the ground and Coulomb friction (static limit Fs >= kinetic
 * Fk): with a the wave arriving from above, J w' = a - (Z + C) w -
 * Fk sign(w) in slip; stuck while |a| <= Fs (the torque that holds it is
 * the string's, a, at w = 0). resistance is Z + C. */
typedef struct ss_bit_node {
    double inertia, resistance, static_limit, kinetic, h;
    const ss_friction *law; /* a speed-dependent law (T(|w|) in slip, T(0) = Fs), or NULL: Coulomb, Fk */
} ss_bit_node;

typedef struct ss_bit_step {
    double angle;      /* rotation over the step, rad */
    double dissipated; /* work of the friction over it, J */
    int breakaways;    /* stick -> slip switches in it */
} ss_bit_step;

/* One step of the bit from t_n (speed *w, state *sigma: 0 stuck, +-1
 * slipping) to t_n + h with the arriving wave linear from a0 to a1: every
 * slip end and breakaway inside the step is found (Coulomb: slip ends as the
 * root of the closed-form speed; a speed-dependent law: its slip by
 * Runge-Kutta substeps fine against the step's time scales, a slip end by
 * bisection inside the substep where the speed changes sign; breakaways
 * where |a| reaches Fs). SS_OK, or SS_ERR_NUMERIC if the step would need
 * more switches than any physical motion has in one step. */
int ss_dstring_bit_step(const ss_bit_node *b, double *w, int *sigma, double a0, double a1, ss_bit_step *out);
/* The same over a piece of length h (not b->h) with the friction torques
 * (static limit and kinetic, or a speed-dependent law's) scaled by a load
 * factor linear from c0 to c1 over it (a schedule's, ss_dstring.load):
 * exact, as the friction then enters the slip's forcing and the stick
 * rule's bound linearly. ss_dstring_bit_step is h = b->h, c0 = c1 = 1. */
int ss_dstring_bit_piece(const ss_bit_node *b, double h, double c0, double c1, double *w, int *sigma, double a0,
                         double a1, ss_bit_step *out);

/* One step of length b->h of the bit under a law with memory (b->law,
 * LuGre: states z, here one): J w' = a - R w - T(w, z), z' = r(w, z) with
 * the arriving wave a held over the step, by the implicit midpoint rule in
 * substeps that resolve the bristle's time scales (dstring_ends.c). The bit
 * is never locked: *sigma is the label (0 while |w| < stick_speed, else
 * the sign of w) at the step's end, out->breakaways its stuck -> slipping
 * changes at the substeps, out->angle the angle turned (the mean speed
 * times h, sent back up the string), out->dissipated the friction's work
 * less the change of the bristle's energy sigma_0 z^2 / 2. SS_OK, or
 * SS_ERR_NUMERIC if Newton fails even on tiny substeps. */
int ss_dstring_bit_memory(const ss_bit_node *b, double *w, double *z, int *sigma, double a, ss_bit_step *out);

/* What the verdict (src/distributed/dstring_verdict.c) sees of a run at
 * every step, t = 0 included: the sample of the step, whether the string
 * is stuck (a part with friction is: a node with contact or the bit with
 * friction), and the whole state with the memory the ends keep (the waves
 * that reached them the step before). a, b are the invariants each node
 * sent at this step, a_prev, b_prev those of the step before; drive_prev
 * and bit_speed_prev the ends' state the step before. */
typedef struct ss_dstring_probe {
    long step;
    const ss_chain_sample *sample;
    int stuck;
    const double *a, *b, *a_prev, *b_prev;
    const double *state; /* [n] +1, 0, -1 of the nodes along the string (1 .. n-2) */
    double drive[4], drive_prev[4]; /* speed, PI integral, ZTorque's x_l, x_h (SPEED: the speed and 0s) */
    double bit_speed, bit_speed_prev;
    int bit_sigma;
    double bit_z, bit_z_prev; /* a law with memory: the bit's bristle state now and the step before (else 0) */
} ss_dstring_probe;

/* Non-zero stops the run (SS_STOPPED). */
typedef int (*ss_dstring_probe_fn)(void *user, const ss_dstring_probe *p);

/* The sliding certificate (src/distributed/dstring_certify.c): the steady
 * sliding state and the energy level below which nothing sticks again. */
typedef struct ss_dstring_certificate {
    int ready;           /* 0: this string gets no certificate (see the file) */
    size_t nodes;
    double speed;        /* the steady speed W of every node, rad/s */
    double *tau;         /* [n-1] steady torque of each segment, N m */
    int speed_drive;
    double integral;     /* the drive's steady PI integral */
    double drive_ki;
    double level;        /* J: below it nothing sticks */
} ss_dstring_certificate;

/* 0 (ready or not), or -1 out of memory. */
int ss_dstring_certificate_init(const ss_dstring *s, ss_dstring_certificate *c);
void ss_dstring_certificate_free(ss_dstring_certificate *c);
/* 1 when the state at probe p is proven to slide for ever. */
int ss_dstring_certified(const ss_dstring *s, const ss_dstring_certificate *c, const ss_dstring_probe *p);

/* ss_dstring_run with a probe at every step (NULL: none). */
int ss_dstring_run_probed(const ss_dstring *s, const ss_dstring_options *opts, ss_chain_sample_fn fn, void *user,
                          ss_dstring_view_fn view_fn, void *view_user, ss_dstring_probe_fn probe, void *probe_user,
                          ss_dstring_summary *summary, ss_error *err);

/* A run's whole state at a step, to start a run from and to hand back its
 * end (the step API, src/sim/sim.c): the waves every node sent at the step
 * and the step before, the speeds (the band rule's memory), the nodes'
 * states (+1, 0, -1), the drive's state (under an imposed speed w0 is the
 * drive's speed, and drive.w follows it), the bit's (with LuGre's z), the angles, the step
 * count and the sums so far (summary.stored unused). pending is the work
 * and the damper's dissipation an imposed speed has counted already for
 * the coming step (its packets are sent at the step; 0 for an inertia). */
typedef struct ss_dstring_carry {
    double *a, *b, *a_prev, *b_prev, *w, *state; /* [n] each, the caller's */
    ss_drive_state drive;
    double w0, motor, top_angle, bit_angle, bit_speed, bit_friction;
    int bit_sigma;
    double bit_z; /* a law with memory (LuGre): the bit's bristle deflection, rad (else 0) */
    long step;
    ss_dstring_summary sum;
    double pending_work, pending_damper;
} ss_dstring_carry;

/* The state at t = 0, from rest, as ss_dstring_run starts (its arrays the
 * caller's, of s->nodes each). */
void ss_dstring_carry_start(const ss_dstring *s, ss_dstring_carry *c);
/* The sample of the state (as ss_dstring_run writes it). */
void ss_dstring_carry_sample(const ss_dstring *s, const ss_dstring_carry *c, ss_chain_sample *out);
/* Runs s (checked by the caller: ss_dstring_check; its drive that of the
 * interval, a torque drive's torque of either sign) from the state *from to step
 * end_step (> from->step), a sample through fn at every step after the
 * first (end included), and writes the state reached into *to (arrays of
 * its own; to may not be from): at end_step (SS_OK), at the sample fn
 * stopped on (SS_STOPPED), untouched on an error. */
int ss_dstring_run_carry(const ss_dstring *s, const ss_dstring_carry *from, long end_step, ss_chain_sample_fn fn,
                         void *user, ss_dstring_carry *to, ss_error *err);

#endif
