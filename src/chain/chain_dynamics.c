/*
 * The equations of motion of the lumped string, shared by the exact and the
 * CVODE paths (src/chain/chain_impl.h gives the state layout). Node i has inertia
 * J_i; spring i (stiffness k_i, parallel damper c_i) joins nodes i and i+1;
 * node i has a damper d_i to the ground. With u_i = theta_i - theta_{i+1},
 * the torque transmitted by element i is tau_i = k_i u_i + c_i (w_i - w_{i+1}),
 * and  J_i w_i' = tau_{i-1} - tau_i - d_i w_i  (+ motor torque at node 0,
 * + friction at the bit),  u_i' = w_i - w_{i+1},  z' = w_r - w_0 with w_r
 * the PI's reference speed: its set point, or under ZTorque (Dwars et al.,
 * SPE/IADC-173037-MS, 2015; docs/control.md, section 6)
 * w_r = speed - k (x_l - x_h) / zeta with the filters
 * x_l' = w_l (tau_s - x_l) (low-pass) and x_h' = w_h (x_l - x_h) (x_l - x_h
 * its high-pass), tau_s = tau_0 + d_0 w_0 = T_m - J_0 w_0' the string's
 * torque at the top as the drive measures it, w = 2 pi / T their corners.
 * A friction law with memory (friction.h) adds its states z' from the bit
 * speed, and its torque -T(w_bit, z) acts on a bit that is never locked.
 */
#include <float.h>
#include <math.h>
#include <string.h>

#include "chain/chain_impl.h"

static double element_torque(const ss_chain *c, const double *y, size_t i)
{
    const double *w = y + SS_CHAIN_SPEED(c, 0);
    return c->stiffness[i] * y[SS_CHAIN_TWIST(c, i)] + c->damping[i] * (w[i] - w[i + 1]);
}

void ss_chain_initial_state(const ss_chain *c, double *y)
{
    memset(y, 0, ss_chain_state_size(c) * sizeof *y);
    if (c->drive.mode == SS_DRIVE_SPEED)
        y[SS_CHAIN_SPEED(c, 0)] = c->drive.speed;
}

double ss_chain_reference_speed(const ss_chain *c, const double *y)
{
    const ss_drive *d = &c->drive;
    if (d->mode != SS_DRIVE_ZTORQUE)
        return d->speed;
    return d->speed - d->ztorque.gain * (y[SS_CHAIN_LOWPASS(c)] - y[SS_CHAIN_HIGHPASS(c)]) / d->ztorque.impedance;
}

double ss_chain_sensed_torque(const ss_chain *c, const double *y)
{
    return element_torque(c, y, 0) + c->ground_damping[0] * y[SS_CHAIN_SPEED(c, 0)];
}

double ss_chain_coordinate_scale(const ss_chain *c, size_t k)
{
    size_t n = c->nodes;
    if (k < n - 1)
        return sqrt(c->stiffness[k]);
    if (k < 2 * n - 1)
        return sqrt(c->inertia[k - (n - 1)]);
    if (k > 2 * n) /* tau^2 / k_0 is an energy */
        return 1.0 / sqrt(c->stiffness[0]);
    return c->drive.ki > 0.0 ? sqrt(c->drive.ki) : 1.0;
}

double ss_chain_motor_torque(const ss_chain *c, const double *y)
{
    double w0 = y[SS_CHAIN_SPEED(c, 0)];
    switch (c->drive.mode) {
    case SS_DRIVE_TORQUE:
        return c->drive.torque;
    case SS_DRIVE_PI:
    case SS_DRIVE_ZTORQUE:
        return c->drive.kp * (ss_chain_reference_speed(c, y) - w0) + c->drive.ki * y[SS_CHAIN_INTEGRAL(c)];
    default:
        return element_torque(c, y, 0) + c->ground_damping[0] * w0;
    }
}

double ss_chain_hold_torque(const ss_chain *c, const double *y)
{
    size_t b = c->nodes - 1;
    return element_torque(c, y, b - 1) - c->ground_damping[b] * y[SS_CHAIN_SPEED(c, b)];
}

double ss_chain_surface_torque(const ss_chain *c, const double *y)
{
    return element_torque(c, y, 0);
}

double ss_chain_slip_friction(const ss_chain *c, int s, double w)
{
    return -(double)s * ss_friction_kinetic(&c->friction, fabs(w));
}

double ss_chain_friction_at(const ss_chain *c, int phase, const double *y)
{
    if (ss_chain_smooth(c))
        return -ss_friction_law_of(&c->friction)->state_torque(&c->friction, y[SS_CHAIN_SPEED(c, c->nodes - 1)],
                                                                y + SS_CHAIN_FRICTION_STATE(c, 0));
    return phase == SS_PHASE_STICK ? 0.0 : ss_chain_slip_friction(c, phase, y[SS_CHAIN_SPEED(c, c->nodes - 1)]);
}

void ss_chain_derivative(const ss_chain *c, int phase, double friction, const double *y, double *dy)
{
    size_t n = c->nodes, b = n - 1;
    const double *w = y + SS_CHAIN_SPEED(c, 0);
    double *dw = dy + SS_CHAIN_SPEED(c, 0);
    double below = 0.0; /* torque of the element above the current node */
    for (size_t i = 0; i + 1 < n; i++)
        dy[SS_CHAIN_TWIST(c, i)] = w[i] - w[i + 1];
    for (size_t i = 0; i < n; i++) {
        double above = below;
        below = i < b ? element_torque(c, y, i) : 0.0;
        double net = above - below - c->ground_damping[i] * w[i];
        if (i == 0)
            net += c->drive.mode == SS_DRIVE_SPEED ? 0.0 : ss_chain_motor_torque(c, y);
        if (i == b)
            net += friction;
        dw[i] = net / c->inertia[i];
    }
    if (c->drive.mode == SS_DRIVE_SPEED)
        dw[0] = 0.0;
    if (phase == SS_PHASE_STICK && !ss_chain_smooth(c))
        dw[b] = 0.0;
    dy[SS_CHAIN_INTEGRAL(c)] = ss_drive_is_pi(&c->drive) ? ss_chain_reference_speed(c, y) - w[0] : 0.0;
    dy[SS_CHAIN_BIT_ANGLE(c)] = w[b];
    if (ss_drive_has_filters(&c->drive)) {
        const double two_pi = 6.283185307179586;
        double xl = y[SS_CHAIN_LOWPASS(c)], xh = y[SS_CHAIN_HIGHPASS(c)];
        dy[SS_CHAIN_LOWPASS(c)] = two_pi / c->drive.ztorque.lowpass * (ss_chain_sensed_torque(c, y) - xl);
        dy[SS_CHAIN_HIGHPASS(c)] = two_pi / c->drive.ztorque.highpass * (xl - xh);
    }
    if (ss_chain_smooth(c))
        ss_friction_law_of(&c->friction)->state_rate(&c->friction, w[b], y + SS_CHAIN_FRICTION_STATE(c, 0),
                                                     dy + SS_CHAIN_FRICTION_STATE(c, 0));
}

void ss_chain_sample_fill(const ss_chain *c, double t, const double *y, int phase, double friction,
                          int event, ss_chain_sample *out)
{
    size_t b = c->nodes - 1;
    double twist = 0.0;
    for (size_t i = 0; i < b; i++)
        twist += y[SS_CHAIN_TWIST(c, i)];
    out->t = t;
    out->bit_angle = y[SS_CHAIN_BIT_ANGLE(c)];
    out->bit_speed = y[SS_CHAIN_SPEED(c, b)];
    out->bit_torque = element_torque(c, y, b - 1);
    out->friction_torque = -friction; /* reported as T_f, the pendulum's sign */
    out->drive_speed = y[SS_CHAIN_SPEED(c, 0)];
    out->drive_torque = ss_chain_motor_torque(c, y);
    out->surface_torque = element_torque(c, y, 0);
    out->twist = twist;
    out->phase = phase;
    out->event = event;
}

double ss_chain_hold_tie(const ss_chain *c, const double *y)
{
    size_t b = c->nodes - 1;
    return 32.0 * DBL_EPSILON *
           (fabs(c->stiffness[b - 1] * y[SS_CHAIN_TWIST(c, b - 1)]) +
            fabs(c->damping[b - 1] * y[SS_CHAIN_SPEED(c, b - 1)]) + c->friction.static_torque);
}

int ss_chain_stick_decision(const ss_chain *c, const double *y)
{
    double hold = ss_chain_hold_torque(c, y);
    double tol = ss_chain_hold_tie(c, y);
    if (hold > c->friction.static_torque + tol)
        return SS_PHASE_SLIP_FORWARD;
    if (hold < -c->friction.static_torque - tol)
        return SS_PHASE_SLIP_BACKWARD;
    return SS_PHASE_STICK;
}
