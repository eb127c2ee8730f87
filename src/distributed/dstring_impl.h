/*
 * Internal: the two ends of the distributed string, as the stepping loop
 * (src/distributed/dstring_run.c) calls them (src/distributed/dstring_ends.c).
 * An end with inertia is a first-order system driven by the wave arriving
 * at it, taken linear in time over a step; both are solved in closed form.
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

#endif
