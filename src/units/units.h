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

#include "stickslip/core/status.h"

typedef struct ss_units ss_units;

/* The unit system: UDUNITS-2's database (UDUNITS2_XML_PATH, else its
 * installed one) with the oilfield names, read on the first call. SS_OK,
 * or SS_ERR_IO when the database cannot be read. */
int ss_units_get(const ss_units **out, ss_error *err);

/* value in unit `from` (UTF-8 text, as a user wrote it) to the unit `to`
 * (a key's unit as the key table writes it; "" for a plain number). For
 * key = text messages: SS_ERR_INPUT for an unknown unit or one of another
 * dimension (naming the key, the unit and the dimension wanted). */
int ss_units_convert(const ss_units *u, const char *key, const char *text, double value, const char *from, const char *to,
                     double *out, ss_error *err);

/* The oilfield names (oilfield.c): symbol and its definition in units
 * UDUNITS-2 knows, in a table ending with NULL. */
typedef struct ss_unit_name {
    const char *symbol, *definition, *meaning;
} ss_unit_name;
extern const ss_unit_name ss_oilfield_units[];

#endif
