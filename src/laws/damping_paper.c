/*
 * The paper's reading (default): the published solution, Eqs. 19-28 and
 * Table 1, is  J x'' + c x' + K x + T_K = 0  in slip (Eq. 13 without its
 * c*phi term), started at x = -T_S/K with x' = -phi, and the stick rule
 * compares the spring torque alone, -K x, with T_S. In physical terms the
 * damper acts on the twist rate in slip but is left out of the stick
 * threshold, which is why this reading is not self-consistent.
 */
#include "stickslip/laws/damping.h"

const ss_damping_model ss_damping_paper = {
    "paper",
    "the published solution (Eqs. 19-28, Table 1): slip without the c*phi term, stick threshold on the spring torque",
    0.0, 0.0, 0.0,
};
