/*
 * Internal: what src/config/config_chain.c needs of the config's storage (kept in
 * src/config/config.c): the sections as ss_section values, list values and names.
 */
#ifndef STICKSLIP_CONFIG_IMPL_H
#define STICKSLIP_CONFIG_IMPL_H

#include "stickslip/config/config.h"
#include "stickslip/model/string_model.h"

/* The sections with material defaults applied; *out malloc'd (free it). */
int ss_config_sections(const ss_config *cfg, ss_section **out, ss_error *err);
/* The values of list or number key `id` (enum ss_setting_id), NULL if unset. */
const double *ss_config_list(const ss_config *cfg, size_t id, size_t *n);
/* The name of NAME key `id`, or its default. */
const char *ss_config_name(const ss_config *cfg, size_t id);

#endif
