/*
 * Internal: the stick rule's torques and angles of a system (Eqs. 8-11 in
 * relative terms, see system.h) as inline functions. The public
 * ss_system_* functions of the same names return these; the solver calls
 * them for every phase, and without link-time optimisation a call into
 * another file is never inlined.
 */
#ifndef STICKSLIP_PENDULUM_SYSTEM_INLINE_H
#define STICKSLIP_PENDULUM_SYSTEM_INLINE_H

#include <math.h>

#include "stickslip/laws/damping.h"
#include "stickslip/pendulum/system.h"

/* ss_system_natural_frequency (Eq. 15) */
static inline double ss_sys_natural_frequency(const ss_system *sys)
{
    return sqrt(sys->stiffness / sys->inertia);
}

/* ss_system_model */
static inline const ss_damping_model *ss_sys_model(const ss_system *sys)
{
    return sys->model ? sys->model : &ss_damping_paper;
}

/* ss_system_hold_torque: H = -K x + a. */
static inline double ss_sys_hold_torque(const ss_system *sys, double x)
{
    const ss_damping_model *m = ss_sys_model(sys);
    return -sys->stiffness * x + m->hold_offset * sys->damping * sys->table_speed;
}

/* ss_system_breakaway_angle: where H = T_S. */
static inline double ss_sys_breakaway_angle(const ss_system *sys)
{
    const ss_damping_model *m = ss_sys_model(sys);
    return (m->hold_offset * sys->damping * sys->table_speed - sys->static_torque) / sys->stiffness;
}

/* ss_system_slip_equilibrium */
static inline double ss_sys_slip_equilibrium(const ss_system *sys, int s)
{
    const ss_damping_model *m = ss_sys_model(sys);
    return -(s * sys->kinetic_torque + m->slip_offset * sys->damping * sys->table_speed) / sys->stiffness;
}

/* ss_system_drive_torque: -K x - d c x'. */
static inline double ss_sys_drive_torque(const ss_system *sys, double x, double xdot)
{
    const ss_damping_model *m = ss_sys_model(sys);
    return -sys->stiffness * x - m->drive_damper * sys->damping * xdot;
}

#endif
