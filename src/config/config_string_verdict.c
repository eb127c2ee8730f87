/*
 * The verdict of a string model's case from a config (ss_config_verdict in
 * config.h): the lumped string's (ss_config_chain_verdict) or the
 * distributed string's (ss_config_dstring_verdict), by string.model. What
 * cycle, map and critical call for either.
 */
#include "config/config_impl.h"
#include "core/error.h"
#include "stickslip/chain/chain.h"

int ss_config_verdict(const ss_config *cfg, size_t i, ss_chain_verdict *v, ss_error *err)
{
    ss_params p;
    int st = ss_config_resolve(cfg, &p, err);
    if (st)
        return st;
    if (p.string_model == SS_STRING_DISTRIBUTED)
        return ss_config_dstring_verdict(cfg, i, v, err);
    if (p.string_model == SS_STRING_LUMPED)
        return ss_config_chain_verdict(cfg, i, v, err);
    return ss_error_set(err, SS_ERR_INPUT, "string.model", "a verdict needs a string model (lumped or distributed)");
}
