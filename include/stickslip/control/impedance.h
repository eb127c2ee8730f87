/*
 * The top drive seen from the string, frequency by frequency: its
 * mechanical impedance Z(omega), the torque per unit speed it presents at
 * the top of the string to a small oscillation exp(i omega t), and the
 * reflection coefficient r = (zeta - Z) / (zeta + Z) of a torsional wave
 * coming up a string of characteristic impedance zeta (a wave meeting an
 * end of impedance Z; zeta = Z absorbs it, Z infinite or zero reflects it
 * whole). Each drive mode's Z is one function in one table
 * (src/control/drive_impedance.c), so a new controller adds one row.
 * The closed forms (docs/lumped.md, section 3; Kyllingstad and Nessjoen,
 * SPE/IADC 119660, 2009):
 *   speed:  Z infinite (the top is held at its speed): r = -1;
 *   torque: Z = i omega J (a free inertia): |r| = 1 at every omega;
 *   PI:     Z = kp + i (omega J - ki / omega) (torque kp e + ki int e on J);
 *   ZTorque: Z = (i omega J + C) / (1 + C k F / zeta), C = kp - i ki / omega
 *           the inner PI, F = HP LP = (i omega / (i omega + w_h))
 *           (w_l / (i omega + w_l)) its filters (docs/control.md, section 6);
 *           a stiff inner loop (C large) makes it zeta / (k F): the damper
 *           zeta / k between the corners.
 */
#ifndef STICKSLIP_CONTROL_IMPEDANCE_H
#define STICKSLIP_CONTROL_IMPEDANCE_H

#include "stickslip/core/status.h"
#include "stickslip/model/drive.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Z(omega) of drive d on an inertia drive_inertia (kg m^2) at angular
 * frequency omega (rad/s, finite and > 0): *re + i *im in N m s/rad. A
 * speed drive's impedance is infinite: *re = +INFINITY, *im = 0 (SS_OK).
 * SS_ERR_INPUT (err filled, outputs untouched) when omega or the inertia
 * is out of range or the mode unknown. err may be NULL. */
int ss_drive_impedance(const ss_drive *d, double drive_inertia, double omega, double *re, double *im,
                       ss_error *err);

/* r(omega) = (zeta - Z) / (zeta + Z) for a string of characteristic
 * impedance zeta (N m s/rad, finite and > 0): *re + i *im, and |r| in
 * *magnitude (any output may be NULL). A speed drive gives r = -1 exactly;
 * a torque drive |r| = 1 exactly. Errors as ss_drive_impedance's. */
int ss_drive_reflection(const ss_drive *d, double drive_inertia, double zeta, double omega, double *re, double *im,
                        double *magnitude, ss_error *err);

/* The mode's name ("speed", "torque", "pi", "ztorque"), or NULL for an unknown mode. */
const char *ss_drive_mode_name(int mode);

#ifdef __cplusplus
}
#endif
#endif
