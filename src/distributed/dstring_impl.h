/*
 * Internal: the two ends of the distributed string, as the stepping loop
 * (src/distributed/dstring_run.c) calls them (src/distributed/dstring_ends.c).
 * An end with inertia is a first-order system driven by the wave arriving
 * at it; its step functions take that wave linear in time over the step
 * (the run holds it constant: see below); both are solved in closed form.
 */
#ifndef STICKSLIP_DSTRING_IMPL_H
#define STICKSLIP_DSTRING_IMPL_H

#include "stickslip/distributed/dstring.h"

/* The top drive's inertia over one step h: its state x = (w0, I), I the
 * integral of (set point - w0) (PI only), obeys x' = M x + f0 + f1 s/h with
 * f0 = ((u - b0)/J, phi_i), f1 = (-(b1 - b0)/J, 0) where b0, b1 are the
 * waves arriving from below at the step's ends, u the constant part of the
 * motor torque (kp phi for PI, the torque for TORQUE) and phi_i the set
 * point (PI) or 0. Then x(h) = E x(0) + h P1 f0 + h P2 f1 with E = e^{Mh},
 * P1 = phi_1(Mh), P2 = phi_2(Mh) (phi_k(A) = sum A^j / (j + k)!). */
typedef struct ss_drive_map {
    double E[2][2], P1[2][2], P2[2][2];
    double h, inertia, u, phi_i;
    double kp, ki, set_point; /* the motor torque at a state: kp (set_point - w) + ki I + u_torque */
    double u_torque;          /* TORQUE: the motor torque; PI: 0 */
} ss_drive_map;

/* The map of the drive of s (TORQUE or PI) over one step s->step. */
void ss_dstring_drive_map(const ss_dstring *s, ss_drive_map *m);
/* One step: x (w0, I) from t_n to t_n + h, b0 and b1 the waves arriving at
 * t_n and t_n + h. */
void ss_dstring_drive_step(const ss_drive_map *m, double x[2], double b0, double b1);
/* One step with the arriving wave held at b over it (b0 = b1 = b); returns
 * the drive's mean speed over the step. */
double ss_dstring_drive_step_held(const ss_drive_map *m, double x[2], double b);
/* The motor torque at state x. */
double ss_dstring_drive_torque(const ss_drive_map *m, const double x[2]);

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
    double drive[2], drive_prev[2]; /* speed and PI integral (SPEED: the speed and 0) */
    double bit_speed, bit_speed_prev;
    int bit_sigma;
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

#endif
