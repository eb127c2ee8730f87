/*
 * The stick-slip boundary in dimensionless form. In slip, y = x - x_eq
 * obeys y'' + 2 xi omega_n y' + omega_n^2 y = 0 from y(0) = y0, y'(0) = -phi.
 * With time in units of 1/omega_n and angles in units of phi/omega_n the
 * problem has two numbers left:
 *   xi     = c / (2 sqrt(K J))                            (Eq. 16)
 *   gamma  = (T_S - T_K - a - b) / (phi sqrt(K J))
 * (gamma = -y0 omega_n / phi: the breakaway's distance from the slip
 * equilibrium; a + b = 0 in the paper's reading, c phi in the consistent
 * models). The bit sticks again exactly when gamma > gamma*(xi), one
 * universal curve: gamma*(0) = 0, increasing, infinite at xi = 1.
 * docs/stability.md derives it.
 */
#ifndef STICKSLIP_BOUNDARY_H
#define STICKSLIP_BOUNDARY_H

#include "stickslip/pendulum/system.h"

#ifdef __cplusplus
extern "C" {
#endif

/* gamma of a system (its static torque included). */
double ss_system_gamma(const ss_system *sys);

/* gamma*(xi), exact to the last bits: bisection on the closed-form trough
 * of the normalised system. +INFINITY for xi >= 1. */
int ss_boundary_gamma_star(double xi, double *gamma_star, ss_error *err);

#ifdef __cplusplus
}
#endif
#endif
