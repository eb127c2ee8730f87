/*
 * Eq. 12/13 as written: the damper c acts on the absolute bit speed (a drag
 * of the mud and the hole on the bit). In relative terms slip obeys
 * J x'' + c x' + K x + s T_K + c*phi = 0; a stuck bit feels no damper torque,
 * so the stick rule compares the spring torque -K x with T_S.
 */
#include "stickslip/laws/damping.h"

const ss_damping_model ss_damping_viscous_bit = {
    "viscous-bit",
    "Eq. 13 solved exactly: viscous drag c on the bit speed",
    0.0, 1.0, 0.0,
};
