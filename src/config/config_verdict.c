/*
 * The verdict's options of a config (ss_config_verdict_options in
 * config.h): run.max_duration, verdict.tolerance and verdict.k_max with
 * their defaults, for every string model's verdict.
 */
#include <math.h>

#include "config/config_impl.h"
#include "config/settings.h"
#include "core/error.h"
#include "stickslip/chain/chain.h"

int ss_config_verdict_options(const ss_config *cfg, ss_chain_verdict_options *vo, ss_error *err)
{
    vo->max_duration = ss_config_value_or(cfg, SS_SET_RUN_MAX_DURATION, SS_VERDICT_MAX_DURATION);
    vo->tolerance = ss_config_value_or(cfg, SS_SET_VERDICT_TOLERANCE, SS_VERDICT_TOLERANCE);
    double k = ss_config_value_or(cfg, SS_SET_VERDICT_K_MAX, SS_VERDICT_K_MAX);
    if (!(k >= 1.0 && k <= SS_VERDICT_K_LIMIT && k == floor(k)))
        return ss_error_set(err, SS_ERR_INPUT, "verdict.k_max", "verdict.k_max = %g: must be a whole number from 1 to %d",
                            k, SS_VERDICT_K_LIMIT);
    vo->k_max = (int)k;
    return SS_OK;
}
