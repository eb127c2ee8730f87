/*
 * The lumped pendulum (Fig. 1): validation, the derived quantities of
 * Eqs. 15-16, the torques of the stick rule (Eqs. 8-11) and the paper's
 * closed form of the first slip (Eqs. 14, 17-18; Eqs. 19-28 for its cases).
 */
#include "stickslip/pendulum/system.h"

#include <math.h>

#include "core/error.h"
#include "pendulum/system_inline.h"

static int check_field(double v, int positive, const char *key, const char *unit, ss_error *err)
{
    if (!isfinite(v))
        return ss_error_set(err, SS_ERR_INPUT, key, "%s = %g: must be a finite number (%s)", key, v, unit);
    if (positive ? !(v > 0.0) : !(v >= 0.0))
        return ss_error_set(err, SS_ERR_INPUT, key, "%s = %g: must be %s (%s)", key, v,
                            positive ? "> 0" : ">= 0", unit);
    return SS_OK;
}

int ss_system_check(const ss_system *sys, ss_error *err)
{
    int st;
    if (!sys)
        return ss_error_set(err, SS_ERR_INPUT, "", "no system given");
    if ((st = check_field(sys->inertia, 1, "inertia", "kg m^2", err)) ||
        (st = check_field(sys->stiffness, 1, "stiffness", "N m/rad", err)) ||
        (st = check_field(sys->damping, 0, "damping", "N m s/rad", err)) ||
        (st = check_field(sys->table_speed, 1, "table_speed", "rad/s", err)) ||
        (st = check_field(sys->static_torque, 0, "static_torque", "N m", err)) ||
        (st = check_field(sys->kinetic_torque, 0, "kinetic_torque", "N m", err)))
        return st;
    if (sys->static_torque < sys->kinetic_torque)
        return ss_error_set(err, SS_ERR_INPUT, "static_torque",
                            "static_torque = %g N m is below kinetic_torque = %g N m: T_S >= T_K is required",
                            sys->static_torque, sys->kinetic_torque);
    /* Derived quantities must stay finite (no overflow in K/J, c/2J). */
    double wn = ss_sys_natural_frequency(sys), sigma = sys->damping / (2.0 * sys->inertia);
    if (!isfinite(wn) || !(wn > 0.0) || !isfinite(sigma) || !isfinite(sys->damping * sys->table_speed) ||
        !isfinite(ss_system_damping_ratio(sys)))
        return ss_error_set(err, SS_ERR_INPUT, "inertia",
                            "inertia = %g, stiffness = %g, damping = %g: derived frequencies are not finite",
                            sys->inertia, sys->stiffness, sys->damping);
    /* Stick lasts (T_S - H)/(K phi): that rate must not underflow. */
    double rate = sys->stiffness * sys->table_speed;
    if (!(rate > 0.0 && isfinite(rate)) || !isfinite((sys->static_torque + sys->damping * sys->table_speed) / rate))
        return ss_error_set(err, SS_ERR_INPUT, "table_speed",
                            "table_speed = %g rad/s with stiffness %g N m/rad: the stick phase would not end in "
                            "finite time",
                            sys->table_speed, sys->stiffness);
    return SS_OK;
}

double ss_system_natural_frequency(const ss_system *sys)
{
    return ss_sys_natural_frequency(sys);
}

double ss_system_damping_ratio(const ss_system *sys)
{
    return sys->damping / (2.0 * sqrt(sys->stiffness) * sqrt(sys->inertia));
}

const ss_damping_model *ss_system_model(const ss_system *sys)
{
    return ss_sys_model(sys);
}

double ss_system_hold_torque(const ss_system *sys, double x)
{
    return ss_sys_hold_torque(sys, x);
}

double ss_system_breakaway_angle(const ss_system *sys)
{
    return ss_sys_breakaway_angle(sys);
}

double ss_system_slip_equilibrium(const ss_system *sys, int s)
{
    return ss_sys_slip_equilibrium(sys, s);
}

double ss_system_drive_torque(const ss_system *sys, double x, double xdot)
{
    return ss_sys_drive_torque(sys, x, xdot);
}

int ss_system_slip_form(const ss_system *sys, ss_slip_form *form, ss_error *err)
{
    int st = ss_system_check(sys, err);
    if (st)
        return st;
    double xi = ss_system_damping_ratio(sys), wn = ss_system_natural_frequency(sys);
    if (!(xi < 1.0))
        return ss_error_set(err, SS_ERR_INPUT, "damping",
                            "damping ratio %g: the paper's form of the slip needs 0 <= xi < 1", xi);
    /* Eq. 14 in x = theta_B - phi t: y = x - offset starts at the breakaway
     * angle y0 with y' = -phi. From y = -A e^{-sigma t} sin(w t + psi):
     * A sin(psi) = -y0 and A cos(psi) = (phi - sigma y0) / w (Eqs. 17-18). */
    double sigma = xi * wn, w = wn * sqrt(1.0 - xi * xi);
    double offset = ss_system_slip_equilibrium(sys, +1);
    double y0 = ss_system_breakaway_angle(sys) - offset;
    double s = -y0, c = (sys->table_speed - sigma * y0) / w;
    form->amplitude = hypot(s, c);
    form->phase = atan2(s, c);
    form->decay = sigma;
    form->frequency = w;
    form->offset = offset;
    return SS_OK;
}
