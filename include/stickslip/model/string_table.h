/*
 * A drill string from a table (issue 12, src/model/string_table.c): a CSV
 * file, top to bottom, one component a line, as rig and BHA spreadsheets
 * keep them. The header names the columns, each with its unit
 * ("length[ft]", "od (in)", "id_mm"; none: SI):
 *   length, od, id                   required (m)
 *   component (or name)              optional label
 *   weight (or mass)                 optional mass per length (kg/m; lbm/ft),
 *                                    giving the section's density
 *                                    weight / (pi/4 (od^2 - id^2)): the
 *                                    nominal weight carries the tool joints
 *   density, shear_modulus           optional (kg/m^3, Pa)
 * Other columns are ignored. Consecutive rows stay separate sections.
 */
#ifndef STICKSLIP_STRING_TABLE_H
#define STICKSLIP_STRING_TABLE_H

#include <stddef.h>

#include "stickslip/core/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct ss_string_row {
    char name[64];        /* "" when the table has no component column */
    double length, od, id; /* m */
    double density;       /* kg/m^3 from the density or weight column; NAN when neither */
    double shear_modulus; /* Pa; NAN when not given */
    size_t line;          /* in the file */
} ss_string_row;

/* Reads the table at path into *rows (malloc'd, free()d by the caller) and
 * *n rows. SS_ERR_INPUT naming "PATH:LINE" and the column for a bad table,
 * SS_ERR_IO when it cannot be read. */
int ss_string_table_read(const char *path, ss_string_row **rows, size_t *n, ss_error *err);

#ifdef __cplusplus
}
#endif
#endif
