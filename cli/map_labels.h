/*
 * The words of the stability map's picture (stickslip map --image, issue
 * 12): each swept key's axis label (quantity, symbol and the unit of the
 * library's key table, in PLplot text) and the caption that names the
 * fixed parameters of the case, those the map does not sweep. Part of the
 * program (cli/map_labels.c); the plotting module only draws the texts.
 */
#ifndef STICKSLIP_CLI_MAP_LABELS_H
#define STICKSLIP_CLI_MAP_LABELS_H

#include <stddef.h>

#include "cli.h"

/* The axis label of a swept numeric key in PLplot text, e.g. "static
 * friction coefficient #gm#dS#u", "rotary speed [rpm]", "outer diameter of
 * section 2 (drill collars) [m]"; a key the table does not name is "KEY
 * [unit]". The values on the axis are the key's own, in its SI unit. */
void cli_map_axis_label(const ss_config *cfg, const char *key, char *out, size_t size);

/* One line in PLplot text naming the case's fixed parameters: where the
 * config comes from (file, -s overrides other than of the swept keys), the
 * string model (and nodes), the drive and its set point, W_B, mu_S and mu_K
 * of friction case `which` (or T_S, T_K), the damping and the friction law;
 * never a value of swept[0] or swept[1]. */
void cli_map_caption(const cli_common *c, const ss_config *cfg, const ss_params *p, size_t which,
                     const char *const swept[2], char *out, size_t size);

#endif
