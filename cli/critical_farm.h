/*
 * `critical --param`'s scan spread over threads and MPI ranks
 * (cli/critical_farm.c): ss_param_boundaries' result (include/stickslip/
 * sweep/param_boundary.h), point for point, computed by the block farm.
 */
#ifndef STICKSLIP_CLI_CRITICAL_FARM_H
#define STICKSLIP_CLI_CRITICAL_FARM_H

#include "stickslip.h"

/* As ss_param_boundaries with max_out = scan->points (out holds that many);
 * string_model: one point a block (each a run). On a worker rank it only
 * computes what rank 0 hands out (out and *found untouched). */
int cli_param_boundaries(const ss_config *cfg, const char *key, const ss_param_scan *scan, int string_model,
                         ss_param_boundary *out, int *found, int *sticks_at_lo, ss_error *err);

#endif
