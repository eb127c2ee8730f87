/*
 * Internal: what the two integration paths of the lumped string share. The
 * state layout, the equations of motion (one function, used by both paths so
 * that they integrate the same model), the torque that holds a stuck bit and
 * the sample built from a state. The two paths (src/chain/chain_path.h) build
 * on it: src/chain/chain_exact.c (modal closed form, Coulomb) and
 * src/chain/chain_cvode.c.
 *
 * State y (size ss_chain_state_size = 2n + 1) for n nodes:
 *   y[0 .. n-2]    twists u_i = theta_i - theta_{i+1} of the springs
 *   y[n-1 .. 2n-2] node speeds w_0 .. w_{n-1} (w_{n-1} the bit's)
 *   y[2n-1]        PI integral z = integral of (speed - w_0) dt (0 unless PI)
 *   y[2n]          bit angle theta_{n-1}
 *   y[2n+1]        ZTorque's low-passed string torque x_l (drive with filters only)
 *   y[2n+2]        its high-pass filter's state x_h: the filtered torque is x_l - x_h
 *   then           the friction law's internal states (laws with memory, LuGre's z)
 * Under SPEED drive w_0 = speed for ever; in stick w_{n-1} = 0 (memoryless
 * laws; under a law with memory the bit is never locked and "stick" is a
 * label: |w_{n-1}| < friction.stick_speed).
 */
#ifndef STICKSLIP_CHAIN_IMPL_H
#define STICKSLIP_CHAIN_IMPL_H

#include "stickslip/chain/chain.h"
#include "stickslip/pendulum/solver.h"

#define SS_CHAIN_TWIST(c, i) (i)
#define SS_CHAIN_SPEED(c, i) ((c)->nodes - 1 + (i))
#define SS_CHAIN_INTEGRAL(c) (2 * (c)->nodes - 1)
#define SS_CHAIN_BIT_ANGLE(c) (2 * (c)->nodes)
#define SS_CHAIN_LOWPASS(c) (2 * (c)->nodes + 1)
#define SS_CHAIN_HIGHPASS(c) (2 * (c)->nodes + 2)

#define SS_CHAIN_FRICTION_STATE(c, j) (2 * (c)->nodes + 1 + (ss_drive_has_filters(&(c)->drive) ? 2 : 0) + (j))

static inline size_t ss_chain_state_size(const ss_chain *c)
{
    return 2 * c->nodes + 1 + (ss_drive_has_filters(&c->drive) ? 2 : 0) + ss_friction_states(&c->friction);
}

/* The friction law has internal states: the bit is never locked. */
static inline int ss_chain_smooth(const ss_chain *c)
{
    return ss_friction_states(&c->friction) > 0;
}

/* The rest start: zero twists and speeds, w_0 = speed under SPEED drive. */
void ss_chain_initial_state(const ss_chain *c, double *y);
/* Motor torque on node 0 at state y. Under SPEED drive: the torque that
 * keeps w_0 constant (the top spring and damper plus node 0's ground damper). */
double ss_chain_motor_torque(const ss_chain *c, const double *y);
/* Torque of the string on the bit (last spring and damper) minus the bit's
 * ground damper: the net torque on the bit other than friction. In stick it
 * is the torque the rock must hold, H. */
double ss_chain_hold_torque(const ss_chain *c, const double *y);
/* Torque in the top spring and damper (the surface torque). */
double ss_chain_surface_torque(const ss_chain *c, const double *y);
/* The speed a PI drive follows at state y: its set point drive.speed, and
 * under ZTORQUE that less k (x_l - x_h) / zeta. */
double ss_chain_reference_speed(const ss_chain *c, const double *y);
/* The string's torque at the top as the drive measures it, the motor
 * torque less J_0 w_0': the top element's torque plus node 0's damper. */
double ss_chain_sensed_torque(const ss_chain *c, const double *y);
/* The size of state component k in units of energy: sqrt(k_i) for a
 * twist, sqrt(J_i) for a speed, sqrt(ki) for the PI integral (1 without
 * ki), 1/sqrt(k_0) for ZTorque's filtered torques; the exact path and the
 * certificates scale their matrices by it. */
double ss_chain_coordinate_scale(const ss_chain *c, size_t k);
/* dy/dt in the given phase, with friction torque `friction` on the bit (the
 * rock's torque, signed; ignored in stick, where the bit is locked). */
void ss_chain_derivative(const ss_chain *c, int phase, double friction, const double *y,
                         double *dy);
/* The friction torque on a slipping bit in direction s (+1/-1) at speed w. */
double ss_chain_slip_friction(const ss_chain *c, int s, double w);
/* The rock's torque on the bit at state y in `phase`: 0 in a (locked)
 * stick, the slip friction in a slip; under a law with memory -T(w, z)
 * from the state whatever the phase label. */
double ss_chain_friction_at(const ss_chain *c, int phase, const double *y);
/* The sample of state y at time t in `phase`; friction is the rock's torque
 * (the sample reports T_f = -friction, the pendulum's sign). */
void ss_chain_sample_fill(const ss_chain *c, double t, const double *y, int phase, double friction,
                          int event, ss_chain_sample *out);
/* The tie margin of the hold torque H: 32 ulps of its terms (the last
 * element's spring and damper torques) and of T_S. */
double ss_chain_hold_tie(const ss_chain *c, const double *y);
/* The phase a stuck bit enters at hold torque H: stick while |H| <= T_S
 * (within a tie margin of 32 ulps of the terms of H, as the pendulum), else
 * slip in the direction of H. */
int ss_chain_stick_decision(const ss_chain *c, const double *y);

#endif
