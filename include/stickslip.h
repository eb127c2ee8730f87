/*
 * stickslip: exact torsional stick-slip of a drill string (Tang et al.,
 * Arab J Sci Eng 2015, and beyond). The one header to include; it brings
 * the whole public API. Every exported symbol starts with ss_ / SS_.
 */
#ifndef STICKSLIP_H
#define STICKSLIP_H

#include "stickslip/core/status.h"
#include "stickslip/core/number.h"
#include "stickslip/laws/damping.h"
#include "stickslip/pendulum/system.h"
#include "stickslip/pendulum/solver.h"
#include "stickslip/pendulum/analysis.h"
#include "stickslip/model/string_model.h"
#include "stickslip/model/string_table.h"
#include "stickslip/config/config.h"
#include "stickslip/pendulum/trajectory.h"
#include "stickslip/pendulum/boundary.h"
#include "stickslip/sweep/param_boundary.h"
#include "stickslip/sweep/map_cell.h"
#include "stickslip/sweep/sampling.h"
#include "stickslip/laws/friction.h"
#include "stickslip/chain/chain.h"
#include "stickslip/well/survey.h"
#include "stickslip/well/soft_string.h"
#include "stickslip/model/drive.h"
#include "stickslip/model/speed_profile.h"
#include "stickslip/control/impedance.h"
#include "stickslip/config/drive_facts.h"
#include "stickslip/formats/witsml.h"
#include "stickslip/distributed/dstring.h"
#include "stickslip/sim/sim.h"
#include "stickslip/fit/fit.h"

#endif
