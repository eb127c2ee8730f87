/*
 * stickslip: exact torsional stick-slip of a drill string (Tang et al.,
 * Arab J Sci Eng 2015, and beyond). The one header to include; it brings
 * the whole public API. Every exported symbol starts with ss_ / SS_.
 */
#ifndef STICKSLIP_H
#define STICKSLIP_H

#include "stickslip/status.h"
#include "stickslip/damping.h"
#include "stickslip/system.h"
#include "stickslip/solver.h"
#include "stickslip/analysis.h"
#include "stickslip/string_model.h"
#include "stickslip/config.h"
#include "stickslip/trajectory.h"
#include "stickslip/boundary.h"
#include "stickslip/param_boundary.h"
#include "stickslip/friction.h"
#include "stickslip/chain.h"

#endif
