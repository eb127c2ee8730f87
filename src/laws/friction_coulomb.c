/*
 * Coulomb friction with a static and a kinetic coefficient (the seed's
 * Eqs. 8-11): a slipping bit feels the constant torque T_K.
 */
#include "stickslip/laws/friction.h"

static double coulomb_kinetic(const ss_friction *f, double abs_speed)
{
    (void)abs_speed;
    return f->kinetic_torque;
}

static double coulomb_slope(const ss_friction *f, double abs_speed)
{
    (void)f;
    (void)abs_speed;
    return 0.0;
}

const ss_friction_law ss_friction_coulomb = {
    .name = "coulomb",
    .summary = "static limit T_S, constant sliding torque T_K (the seed, Eqs. 8-11)",
    .speed_dependent = 0,
    .kinetic = coulomb_kinetic,
    .kinetic_slope = coulomb_slope,
};
