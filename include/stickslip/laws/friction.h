/*
 * Bit friction laws for the lumped string (src/chain_*.c): the torque of the
 * rock on a slipping bit as a function of its speed, and the static limit
 * that holds a stuck bit. Each law is a constant table in its own file
 * (src/friction_<name>.c) plus one line in src/laws/friction_registry.c. The
 * stick itself is exact in every law: a stuck bit is locked (its degree of
 * freedom removed) until the torque needed to hold it exceeds T_S; no law is
 * regularised.
 */
#ifndef STICKSLIP_FRICTION_H
#define STICKSLIP_FRICTION_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

struct ss_friction;

typedef struct ss_friction_law {
    const char *name;    /* registry name, e.g. "coulomb" */
    const char *summary; /* one line for --help and docs */
    /* 0: the kinetic torque does not depend on speed, so every phase of a
     * linear string is linear and the exact (modal) path applies. */
    int speed_dependent;
    /* Magnitude of the friction torque on a bit slipping at |speed| > 0, N m. */
    double (*kinetic)(const struct ss_friction *f, double abs_speed);
    /* Its derivative with respect to |speed|, N m s/rad. */
    double (*kinetic_slope)(const struct ss_friction *f, double abs_speed);
} ss_friction_law;

/* The friction of one case. */
typedef struct ss_friction {
    const ss_friction_law *law; /* NULL means Coulomb */
    double static_torque;       /* T_S, N m: limit of the holding torque */
    double kinetic_torque;      /* T_K, N m: sliding torque (its limit at high speed) */
    double stribeck_speed;      /* omega_s, rad/s, > 0, for laws that use it */
} ss_friction;

/* Coulomb with static and kinetic coefficients (the seed, Eqs. 8-11). */
extern const ss_friction_law ss_friction_coulomb;
/* T(w) = T_K + (T_S - T_K) exp(-|w|/omega_s): exponential Stribeck
 * weakening (Navarro-Lopez & Cortes 2007 write gamma_b = 1/omega_s). */
extern const ss_friction_law ss_friction_exponential;

size_t ss_friction_law_count(void);
const ss_friction_law *ss_friction_law_at(size_t i);
const ss_friction_law *ss_friction_law_find(const char *name);
/* The law in force (Coulomb when f->law is NULL). */
const ss_friction_law *ss_friction_law_of(const ss_friction *f);
/* Friction torque magnitude at |speed| > 0 under f's law. */
double ss_friction_kinetic(const ss_friction *f, double abs_speed);

#ifdef __cplusplus
}
#endif
#endif
