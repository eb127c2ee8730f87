/*
 * The lumped torsional pendulum of the seed paper (Fig. 1): inertia J,
 * stiffness K, damping c, a rotary table turning at constant speed phi and a
 * bit with Coulomb friction (static limit T_S, kinetic torque T_K, Eqs. 8-11).
 * ss_system is a plain value; ss_system_check validates it, and the derived
 * quantities of Eqs. 15-16 are computed from it.
 */
#ifndef STICKSLIP_SYSTEM_H
#define STICKSLIP_SYSTEM_H

#include "stickslip/laws/damping.h"
#include "stickslip/core/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct ss_system {
    double inertia;        /* J, kg m^2 */
    double stiffness;      /* K, N m / rad */
    double damping;        /* c, N m s / rad */
    double table_speed;    /* phi, rad/s, > 0 */
    double static_torque;  /* T_S = mu_S W_B Rbar, N m */
    double kinetic_torque; /* T_K = mu_K W_B Rbar, N m, 0 <= T_K <= T_S */
    const ss_damping_model *model; /* NULL means the paper's reading */
} ss_system;

/* 0 when every field is finite and in range; else SS_ERR_INPUT and err. */
int ss_system_check(const ss_system *sys, ss_error *err);

double ss_system_natural_frequency(const ss_system *sys); /* Eq. 15 */
double ss_system_damping_ratio(const ss_system *sys);     /* Eq. 16 */
/* The model in force (the paper's when sys->model is NULL). */
const ss_damping_model *ss_system_model(const ss_system *sys);

/* Torque needed to hold the bit stuck at relative angle x: H = -K x + a. */
double ss_system_hold_torque(const ss_system *sys, double x);
/* Relative angle at which a stuck bit breaks away forwards (H = T_S). */
double ss_system_breakaway_angle(const ss_system *sys);
/* Equilibrium relative angle of slip in direction s (+1 or -1). */
double ss_system_slip_equilibrium(const ss_system *sys, int s);
/* Drive torque from the string on the bit at state (x, x'). */
double ss_system_drive_torque(const ss_system *sys, double x, double xdot);

/* The first forward slip from the breakaway state in the paper's form
 * (Eqs. 14, 17-18 in relative terms, cf. Eqs. 19-28):
 *   x(t) = -A exp(-sigma t) sin(omega_d t + psi) + offset,  0 < xi < 1. */
typedef struct ss_slip_form {
    double amplitude;  /* A, rad */
    double phase;      /* psi, rad */
    double decay;      /* sigma = xi omega_n, 1/s */
    double frequency;  /* omega_d = omega_n sqrt(1 - xi^2), rad/s */
    double offset;     /* slip equilibrium, rad */
} ss_slip_form;
/* SS_ERR_INPUT unless 0 <= xi < 1. */
int ss_system_slip_form(const ss_system *sys, ss_slip_form *form, ss_error *err);

#ifdef __cplusplus
}
#endif
#endif
