/*
 * The universal stick-slip boundary gamma*(xi) (see boundary.h): the exact
 * value from the normalised system (J = K = phi = 1, so gamma equals the
 * torque difference T_S - T_K of the paper's reading).
 */
#include "stickslip/pendulum/boundary.h"

#include <math.h>

#include "core/error.h"
#include "stickslip/pendulum/analysis.h"

double ss_system_gamma(const ss_system *sys)
{
    const ss_damping_model *m = ss_system_model(sys);
    double shift = (m->hold_offset + m->slip_offset) * sys->damping * sys->table_speed;
    return (sys->static_torque - sys->kinetic_torque - shift) /
           (sys->table_speed * sqrt(sys->stiffness) * sqrt(sys->inertia));
}

int ss_boundary_gamma_star(double xi, double *gamma_star, ss_error *err)
{
    if (!(xi >= 0.0) || isinf(xi))
        return ss_error_set(err, SS_ERR_INPUT, "damping_ratio", "damping ratio %g: must be a finite number >= 0", xi);
    ss_system unit = {1.0, 1.0, 2.0 * xi, 1.0, 0.0, 0.0, &ss_damping_paper};
    return ss_critical_torque_difference(&unit, gamma_star, err);
}
