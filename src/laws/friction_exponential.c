/*
 * Exponential Stribeck (velocity-weakening) friction:
 *   T(w) = T_K + (T_S - T_K) exp(-|w| / omega_s),
 * continuous at w = 0 with the static limit T_S. This is the law of
 * Navarro-Lopez & Cortes (J. Sound Vib. 2007), whose gamma_b is 1/omega_s.
 */
#include <math.h>

#include "stickslip/laws/friction.h"

static double exponential_kinetic(const ss_friction *f, double abs_speed)
{
    return f->kinetic_torque +
           (f->static_torque - f->kinetic_torque) * exp(-abs_speed / f->stribeck_speed);
}

static double exponential_slope(const ss_friction *f, double abs_speed)
{
    return -(f->static_torque - f->kinetic_torque) / f->stribeck_speed *
           exp(-abs_speed / f->stribeck_speed);
}

const ss_friction_law ss_friction_exponential = {
    .name = "exponential",
    .summary = "T_K + (T_S - T_K) exp(-|w|/omega_s): velocity weakening (friction.stribeck_speed)",
    .speed_dependent = 1,
    .kinetic = exponential_kinetic,
    .kinetic_slope = exponential_slope,
};
