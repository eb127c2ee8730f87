/*
 * Bit friction laws for the lumped string (src/chain/chain_*.c): the torque of the
 * rock on a slipping bit as a function of its speed, and the static limit
 * that holds a stuck bit. Each law is a constant table in its own file
 * (src/laws/friction_<name>.c) plus one line in src/laws/friction_registry.c. In a
 * memoryless law (states = 0) the stick is exact: a stuck bit is locked (its
 * degree of freedom removed) until the torque needed to hold it exceeds T_S;
 * no such law is regularised. A law with memory (states > 0, e.g. LuGre)
 * has internal states z of its own, integrated with the string's: its
 * torque T(w, z) is smooth, the bit is never locked, and "stuck" is only a
 * label for the statistics (|w| below ss_friction.stick_speed).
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
    /* Laws with memory: the number of internal states (0: memoryless, and
     * the three functions below are NULL). At most SS_FRICTION_MAX_STATES. */
    size_t states;
    /* The friction torque T(w, z) resisting the bit at signed speed w with
     * internal states z (the rock's torque on the bit is -T), N m. */
    double (*state_torque)(const struct ss_friction *f, double speed, const double *z);
    /* dz/dt at (w, z), into dz[states]. */
    void (*state_rate)(const struct ss_friction *f, double speed, const double *z, double *dz);
    /* Partial derivatives at (w, z): dT/dw (*dt_dw), dT/dz_j (dt_dz[j]),
     * d(dz_i/dt)/dw (dr_dw[i]) and d(dz_i/dt)/dz_j (dr_dz[i * states + j]). */
    void (*state_partials)(const struct ss_friction *f, double speed, const double *z, double *dt_dw,
                           double *dt_dz, double *dr_dw, double *dr_dz);
} ss_friction_law;

#define SS_FRICTION_MAX_STATES 4

/* The friction of one case. */
typedef struct ss_friction {
    const ss_friction_law *law; /* NULL means Coulomb */
    double static_torque;       /* T_S, N m: limit of the holding torque */
    double kinetic_torque;      /* T_K, N m: sliding torque (its limit at high speed) */
    double stribeck_speed;      /* omega_s, rad/s, > 0, for laws that use it */
    /* LuGre (friction_lugre.c; 0 for the other laws): */
    double bristle_stiffness;  /* sigma_0, N m/rad, > 0 */
    double bristle_damping;    /* sigma_1, N m s/rad, >= 0 */
    double viscous;            /* sigma_2, N m s/rad, >= 0 */
    double stribeck_exponent;  /* delta in g(w) = T_K + (T_S - T_K) exp(-(|w|/omega_s)^delta), > 0 */
    /* Laws with memory: |bit speed| below this counts as stuck in the
     * statistics and the phase labels (rad/s, > 0). */
    double stick_speed;
} ss_friction;

/* Coulomb with static and kinetic coefficients (the seed, Eqs. 8-11). */
extern const ss_friction_law ss_friction_coulomb;
/* T(w) = T_K + (T_S - T_K) exp(-|w|/omega_s): exponential Stribeck
 * weakening (Navarro-Lopez & Cortes 2007 write gamma_b = 1/omega_s). */
extern const ss_friction_law ss_friction_exponential;
/* LuGre (Canudas de Wit, Olsson, Astrom & Lischinsky, IEEE TAC 40(3), 1995),
 * rotational: z' = w - sigma_0 |w| z / g(w), T = sigma_0 z + sigma_1 z' +
 * sigma_2 w, g(w) = T_K + (T_S - T_K) exp(-(|w|/omega_s)^delta); one state z
 * (the bristles' mean deflection, rad). */
extern const ss_friction_law ss_friction_lugre;

size_t ss_friction_law_count(void);
const ss_friction_law *ss_friction_law_at(size_t i);
const ss_friction_law *ss_friction_law_find(const char *name);
/* The law in force (Coulomb when f->law is NULL). */
const ss_friction_law *ss_friction_law_of(const ss_friction *f);
/* Friction torque magnitude at |speed| > 0 under f's law. */
double ss_friction_kinetic(const ss_friction *f, double abs_speed);
/* The number of internal states of f's law (0: memoryless). */
size_t ss_friction_states(const ss_friction *f);

#ifdef __cplusplus
}
#endif
#endif
