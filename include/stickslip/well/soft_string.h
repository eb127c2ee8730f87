/*
 * The soft-string model of the contact between a drill string and the
 * wellbore (Johancsik, Friesen & Dawson, "Torque and drag in directional
 * wells - prediction and measurement", JPT 1984), in vector form: the
 * string follows the well's minimum-curvature path (survey.h) with no
 * bending stiffness, and the wall carries what its axial force and its
 * buoyed weight do not balance. Per metre, with t the unit tangent, T the
 * axial force (tension positive) and w the buoyed weight,
 *   d(T t)/ds + w e_down + f_wall = 0,
 * and the contact force is the part of -f_wall normal to t:
 *   n(s) = | T(s) dt/ds + w (e_down - (e_down . t) t) |.
 * The string is taken rotating: its sliding velocity at the wall is
 * tangential, so wall friction loads the torque, not the axial force, and
 * dT/ds = -w cos(inc) (no axial friction, the along-hole balance alone).
 */
#ifndef STICKSLIP_SOFT_STRING_H
#define STICKSLIP_SOFT_STRING_H

#include <stddef.h>

#include "stickslip/core/status.h"
#include "stickslip/model/string_model.h"
#include "stickslip/well/survey.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Soft-string normal force over cells of the string.
 *
 * The string: n_sections sections top to bottom (length, od, id, density;
 * shear_modulus unused), in mud of density mud_density (kg/m^3, >= 0),
 * under gravity (m/s^2, >= 0). Its buoyed weight per metre is, section by
 * section, w = (density - mud_density) gravity pi/4 (od^2 - id^2): mud
 * inside and outside the pipe at the same density (buoyancy by Archimedes
 * on the steel's cross-section; w < 0, a string that floats, is allowed).
 * The top is at md 0, the bit at md L = the sum of the section lengths,
 * along the survey st[0 .. n_st - 1] (checked by ss_survey_check with
 * string_length L; n_st == 0: a vertical well).
 *
 * Axial force from the bit up: T(L) = bit_tension (N, tension positive:
 * -WOB on bottom, 0 off bottom) and T(s) = T(L) + integral from s to L of
 * w cos(inc), computed exactly as the sum of w times the rise in true
 * vertical depth of each section's part below s.
 *
 * Cells: md_edges[0 .. n_cells], n_cells >= 1, strictly increasing,
 * md_edges[0] = 0 and md_edges[n_cells] = L (to 1e-9 relative; the last
 * cell then ends at L). Out: normal[k] = integral of n(s) ds over cell k
 * (N, n_cells values), tension[k] = T(md_edges[k]) (N, n_cells + 1 values;
 * tension may be NULL). Each cell is split at the survey stations and the
 * section joints, where n(s) may jump or kink, and each piece integrated by
 * adaptive 10-point Gauss-Legendre quadrature (bisection until two halves
 * agree with the whole to 1e-13 of the integral of |T| |dt/ds| + |w| over the
 * piece, at most 60 levels deep): about 1e-12 relative for a smooth n, and
 * a kink where the vector above passes through zero is bisected down to it.
 * The pieces never straddle a cell edge, so the sum of normal[] is the
 * integral over the string cut at the cell edges (additive by
 * construction: refining the cells changes it only at the quadrature's
 * error).
 *
 * 0, SS_ERR_INPUT naming the offending input ("section.N.od",
 * "mud_density", "gravity", "bit_tension", "md_edges.K", "survey.N.md",
 * ...), or SS_ERR_NOMEM; outputs are untouched on error. */
int ss_soft_string_normal(const ss_section *sections, size_t n_sections, const ss_survey_station *st, size_t n_st,
                          double mud_density, double gravity, double bit_tension, const double *md_edges,
                          size_t n_cells, double *normal, double *tension, ss_error *err);

#ifdef __cplusplus
}
#endif
#endif
