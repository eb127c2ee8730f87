/*
 * Equivalent parameters of a drill string (Sect. 2.2, Eqs. 1-7): each
 * section is a hollow shaft; sections add in inertia (one third of each
 * shaft's polar inertia, Eqs. 1-3) and in series in stiffness (Eqs. 4-6).
 */
#ifndef STICKSLIP_STRING_MODEL_H
#define STICKSLIP_STRING_MODEL_H

#include <stddef.h>

#include "stickslip/core/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct ss_section {
    double length;        /* L, m */
    double od;            /* D, outer diameter, m */
    double id;            /* d, inner diameter, m (0 for a solid shaft) */
    double density;       /* rho, kg/m^3 */
    double shear_modulus; /* G, Pa */
} ss_section;

/* J_i = pi rho L (D^4 - d^4) / 96 (Eqs. 2-3). */
double ss_section_inertia(const ss_section *s);
/* K_i = pi G (D^4 - d^4) / (32 L) (Eqs. 5-6). */
double ss_section_stiffness(const ss_section *s);
/* J_p = pi (D^4 - d^4) / 32, the polar second moment of the cross-section, m^4. */
double ss_section_polar_moment(const ss_section *s);
/* zeta = J_p sqrt(G rho), the section's characteristic torsional impedance
 * (N m s/rad): torque over speed of a wave travelling along it. */
double ss_section_impedance(const ss_section *s);

/* J = sum J_i (Eq. 1), 1/K = sum 1/K_i (Eq. 4), for n >= 1 sections listed
 * top to bottom. Checks every field; on error names "section.N.key". */
int ss_string_equivalent(const ss_section *sections, size_t n, double *inertia, double *stiffness,
                         ss_error *err);

/* Rbar = 2/3 R_B for a bit of radius R_B (Eq. 7). */
double ss_effective_radius(double bit_radius);

#ifdef __cplusplus
}
#endif
#endif
