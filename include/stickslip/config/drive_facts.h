/*
 * The top drive of a config as the impedance analysis needs it
 * (include/stickslip/control/impedance.h, `stickslip drive`): the string
 * model, the string's characteristic impedance zeta at the top, the drive
 * with its gains in force (tunings applied), the drive's inertia and the
 * string's first natural frequencies with the drive held and the bit free
 * (the frequencies the PI tunings use).
 */
#ifndef STICKSLIP_CONFIG_DRIVE_FACTS_H
#define STICKSLIP_CONFIG_DRIVE_FACTS_H

#include <stddef.h>

#include "stickslip/config/config.h"
#include "stickslip/model/drive.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SS_DRIVE_FACTS_MODES 3

typedef struct ss_drive_facts {
    int string_model;     /* enum ss_string_model */
    double impedance;     /* zeta, N m s/rad: J_p sqrt(G rho) of the top section; sqrt(k0 J1) for
                             [chain]; sqrt(K J) for [lumped] and for the pendulum's equivalents */
    ss_drive drive;       /* the pendulum's: always SS_DRIVE_SPEED (its rotary table) */
    double drive_inertia; /* kg m^2: the lumped chain's top node (drive.inertia and the top
                             element's share), the distributed string's drive.inertia; NAN
                             for the pendulum (it has none) */
    double modes[SS_DRIVE_FACTS_MODES]; /* rad/s, ascending, drive held and bit free: the lumped
                             chain's (ss_chain_natural_frequencies), the sections'
                             (ss_sections_natural_frequencies), or the pendulum's omega_n */
    size_t n_modes;       /* how many of modes are set (the rest NAN) */
} ss_drive_facts;

/* The facts of friction case case_index of cfg (the drive does not depend
 * on the case but the string is built for one). Errors as
 * ss_config_chain's or ss_config_dstring's. */
int ss_config_drive_facts(const ss_config *cfg, size_t case_index, ss_drive_facts *out, ss_error *err);

#ifdef __cplusplus
}
#endif
#endif
