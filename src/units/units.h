/*
 * Internal: values with units (issue 12), by UDUNITS-2 (Unidata). The unit
 * system is read only when a value first carries a unit (reading the
 * database costs about 15 ms), once per process, and never changes after:
 * a constant table loaded late, not state (every call into UDUNITS-2 holds
 * one lock, since its parser is not re-entrant). The oilfield names
 * UDUNITS-2 lacks are added in one place (src/units/oilfield.c).
 */
#ifndef STICKSLIP_UNITS_H
#define STICKSLIP_UNITS_H

#include <stddef.h>

#include "stickslip/core/status.h"

typedef struct ss_units ss_units;

/* The unit system: UDUNITS-2's database (UDUNITS2_XML_PATH, else its
 * installed one) with the oilfield names, read on the first call. SS_OK,
 * or SS_ERR_IO when the database cannot be read. */
int ss_units_get(const ss_units **out, ss_error *err);

/* value in unit `from` (UTF-8 text, as a user wrote it) to the unit `to`
 * (a key's unit as the key table writes it; "" for a plain number). For
 * key = text messages (key NULL: text alone, e.g. "FILE:LINE: column md[kg]"):
 * SS_ERR_INPUT for an unknown unit or one of another dimension (naming the
 * key, the unit and the dimension wanted). */
int ss_units_convert(const ss_units *u, const char *key, const char *text, double value, const char *from, const char *to,
                     double *out, ss_error *err);

/* The oilfield names (oilfield.c): symbol and its definition in units
 * UDUNITS-2 knows, in a table ending with NULL. */
typedef struct ss_unit_name {
    const char *symbol, *definition, *meaning;
} ss_unit_name;
extern const ss_unit_name ss_oilfield_units[];

#endif

/* A column heading with its unit, as rig exports write them: "md[ft]",
 * "md [ft]", "md (ft)" or "md_ft" (the name ends at the first '_', '[' or
 * '(' ; a name alone has no unit). Splits heading into name and unit (both
 * trimmed, NUL-terminated in the caller's buffers; unit "" when none). */
void ss_units_split_heading(const char *heading, char *name, size_t name_size, char *unit, size_t unit_size);
/* The factor f with value_in_to = f * value_in_from for the linear unit
 * `from` (no offset: not degC) to `to`; for `key = text` messages as
 * ss_units_convert. */
int ss_units_factor(const ss_units *u, const char *key, const char *text, const char *from, const char *to,
                    double *factor, ss_error *err);
