/*
 * The LuGre friction law (Canudas de Wit, Olsson, Astrom & Lischinsky, "A new
 * model for control of systems with friction", IEEE Trans. Autom. Control
 * 40(3):419-425, 1995, Eqs. 2-5), in rotational form for the bit: one
 * internal state z, the mean deflection of the contact's bristles (rad), with
 *   z' = w - sigma_0 |w| z / g(w),
 *   T  = sigma_0 z + sigma_1 z' + sigma_2 w,
 *   g(w) = T_K + (T_S - T_K) exp(-(|w|/omega_s)^delta)
 * (the paper's Eq. 5 with delta = 2; omega_s its Stribeck speed v_s). T is
 * the torque resisting the bit; in steady sliding z = g(w) sgn(w) / sigma_0
 * and T = g(w) sgn(w) + sigma_2 w, the memoryless Stribeck curve. The
 * partial derivatives (for CVODE's Jacobian) are analytic: with
 * h(w) = |w| / g(w),  dh/dw = sgn(w) (1/g + (T_S - T_K) e^{-a} delta a / g^2),
 * a = (|w|/omega_s)^delta, finite at w = 0 for every delta > 0.
 */
#include <math.h>

#include "stickslip/laws/friction.h"

static double lugre_g(const ss_friction *f, double abs_speed, double *weak)
{
    double a = pow(abs_speed / f->stribeck_speed, f->stribeck_exponent);
    double e = (f->static_torque - f->kinetic_torque) * exp(-a);
    if (weak) /* (T_S - T_K) e^{-a} delta a = -|w| g'(|w|) */
        *weak = e * f->stribeck_exponent * a;
    return f->kinetic_torque + e;
}

/* The steady-sliding torque g(|w|) (the law's Stribeck curve, without sigma_2). */
static double lugre_kinetic(const ss_friction *f, double abs_speed)
{
    return lugre_g(f, abs_speed, NULL);
}

static double lugre_slope(const ss_friction *f, double abs_speed)
{
    double weak;
    lugre_g(f, abs_speed, &weak);
    return abs_speed > 0.0 ? -weak / abs_speed : 0.0;
}

static double lugre_rate1(const ss_friction *f, double w, double z)
{
    return w - f->bristle_stiffness * fabs(w) * z / lugre_g(f, fabs(w), NULL);
}

static void lugre_rate(const ss_friction *f, double w, const double *z, double *dz)
{
    dz[0] = lugre_rate1(f, w, z[0]);
}

static double lugre_torque(const ss_friction *f, double w, const double *z)
{
    return f->bristle_stiffness * z[0] + f->bristle_damping * lugre_rate1(f, w, z[0]) + f->viscous * w;
}

static void lugre_partials(const ss_friction *f, double w, const double *z, double *dt_dw, double *dt_dz,
                           double *dr_dw, double *dr_dz)
{
    double weak, g = lugre_g(f, fabs(w), &weak);
    double dh = copysign(1.0, w) * (1.0 / g + weak / (g * g));
    dr_dw[0] = 1.0 - f->bristle_stiffness * z[0] * dh;
    dr_dz[0] = -f->bristle_stiffness * fabs(w) / g;
    *dt_dw = f->bristle_damping * dr_dw[0] + f->viscous;
    dt_dz[0] = f->bristle_stiffness + f->bristle_damping * dr_dz[0];
}

const ss_friction_law ss_friction_lugre = {
    .name = "lugre",
    .summary = "LuGre bristle model (Canudas de Wit et al. 1995): frictional memory, no locked stick "
               "(friction.lugre_stiffness, lugre_damping, lugre_viscous, stribeck_speed, stribeck_exponent)",
    .speed_dependent = 1,
    .kinetic = lugre_kinetic,
    .kinetic_slope = lugre_slope,
    .states = 1,
    .state_torque = lugre_torque,
    .state_rate = lugre_rate,
    .state_partials = lugre_partials,
};
