/*
 * Kelvin-Voigt string: the damper c sits in parallel with the spring and
 * acts on the twist rate, so slip obeys J x'' + c x' + K x + s T_K = 0 and a
 * stuck bit, whose twist grows at phi, is driven by -K x + c*phi: that sum is
 * what the stick rule compares with T_S, and what the string transmits.
 */
#include "stickslip/laws/damping.h"

const ss_damping_model ss_damping_kelvin_voigt = {
    "kelvin-voigt",
    "damper inside the string on the twist rate; the stick threshold includes its torque",
    1.0, 0.0, 1.0,
};
