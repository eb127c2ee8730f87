/*
 * WITSML 1.4.1.1 (Energistics) objects a rig's data store exports, read
 * with libxml2 (src/formats/witsml.c; libxml2 is loaded only when a file is
 * read). Elements are matched by local name (any namespace), unknown ones
 * ignored; measures are converted from their uom attributes by UDUNITS-2
 * (WITSML's "dega" included). Malformed XML and missing required elements
 * are one SS_ERR_INPUT line naming file, line and element; a file that
 * cannot be read, SS_ERR_IO.
 *   tubular: the first <tubular>'s <tubularComponent>s, each with len, od,
 *     id (required), wtPerLen (optional: the section's density, as in a
 *     string table), typeTubularComp and description (its name). WITSML
 *     numbers them in the order of assembly, <sequence> 1 at the bit: they
 *     are returned top to bottom (highest sequence first); the bit itself
 *     (typeTubularComp "bit") is not a section of the string and is left out.
 *   trajectory: the first <trajectory>'s <trajectoryStation>s, each with md
 *     and incl (required) and azi (0 when absent), in the order of md.
 */
#ifndef STICKSLIP_WITSML_H
#define STICKSLIP_WITSML_H

#include <stddef.h>

#include "stickslip/core/status.h"
#include "stickslip/model/string_table.h"
#include "stickslip/well/survey.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The string of a tubular object (rows malloc'd; free() them). */
int ss_witsml_read_tubular(const char *path, ss_string_row **rows, size_t *n, ss_error *err);
/* The stations of a trajectory object (malloc'd; free() them), checked as
 * ss_survey_check does. */
int ss_witsml_read_trajectory(const char *path, ss_survey_station **stations, size_t *n, ss_error *err);

#ifdef __cplusplus
}
#endif
#endif
