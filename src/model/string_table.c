/*
 * Reading a drill string from a table (include/stickslip/model/string_table.h):
 * the header's columns found by name (any case, any order), their units
 * turned into factors by UDUNITS-2 once, then one section a row with every
 * value checked (positive length and od, 0 <= id < od, positive density
 * and modulus); the first error is one line "PATH:LINE: column ...". Lines
 * as src/core/csv.h reads them.
 */
#include "stickslip/model/string_table.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/csv.h"
#include "core/error.h"
#include "core/grow.h"
#include "units/unit_columns.h"

#define MAX_ROWS 10000

static const double pi = 3.14159265358979323846;

enum { COL_NAME, COL_LENGTH, COL_OD, COL_ID, COL_WEIGHT, COL_DENSITY, COL_SHEAR, COL_COUNT };

static const ss_unit_column columns[COL_COUNT] = {
    {{"component", "name", "description"}, ""},
    {{"length", "len", NULL}, "m"},
    {{"od", NULL, NULL}, "m"},
    {{"id", NULL, NULL}, "m"},
    {{"weight", "mass", "wtperlen"}, "kg/m"},
    {{"density", NULL, NULL}, "kg/m^3"},
    {{"shear_modulus", "g", NULL}, "Pa"},
};

typedef struct table {
    ss_csv csv;
    ss_unit_header head;
} table;

static int read_header(table *t, char *line, ss_error *err)
{
    char copy[SS_CSV_LINE];
    snprintf(copy, sizeof copy, "%s", line);
    int st = ss_unit_header_read(&t->head, columns, COL_COUNT, line, "string.file", t->csv.path, t->csv.line, err);
    if (st)
        return st;
    const int *col = t->head.col;
    if (col[COL_LENGTH] < 0 || col[COL_OD] < 0 || col[COL_ID] < 0)
        return ss_error_set(err, SS_ERR_INPUT, "string.file",
                            "%s:%zu: header '%.60s': needs length, od and id columns, e.g. "
                            "component,length[ft],od[in],id[in],weight[lbm/ft]",
                            t->csv.path, t->csv.line, copy);
    if (col[COL_WEIGHT] >= 0 && col[COL_DENSITY] >= 0)
        return ss_error_set(err, SS_ERR_INPUT, "string.file",
                            "%s:%zu: header '%.60s': weight and density both given: one sets the other", t->csv.path,
                            t->csv.line, copy);
    return SS_OK;
}

/* Column c of the row as a number in the library's unit; SS_OK or an error. */
static int value_at(const table *t, char **field, int c, double *v, ss_error *err)
{
    return ss_unit_header_value(&t->head, c, field, t->csv.line, v, err);
}

static int bad_value(const table *t, int c, double v, const char *rule, ss_error *err)
{
    return ss_error_set(err, SS_ERR_INPUT, "string.file", "%s:%zu: %s = %g %s: must be %s", t->csv.path, t->csv.line,
                        t->head.heading[c], v, columns[c].unit, rule);
}

static int read_row(table *t, char *line, ss_string_row *row, ss_error *err)
{
    char *field[SS_UNIT_FIELDS_MAX];
    size_t n = ss_csv_split(line, field, SS_UNIT_FIELDS_MAX);
    if (n != t->head.fields)
        return ss_error_set(err, SS_ERR_INPUT, "string.file", "%s:%zu: %zu field%s, expected %zu as in the header",
                            t->csv.path, t->csv.line, n, n == 1 ? "" : "s", t->head.fields);
    memset(row, 0, sizeof *row);
    row->line = t->csv.line;
    if (t->head.col[COL_NAME] >= 0)
        snprintf(row->name, sizeof row->name, "%.63s", field[t->head.col[COL_NAME]]);
    int st = value_at(t, field, COL_LENGTH, &row->length, err);
    if (!st)
        st = value_at(t, field, COL_OD, &row->od, err);
    if (!st)
        st = value_at(t, field, COL_ID, &row->id, err);
    if (st)
        return st;
    if (!(row->length > 0.0))
        return bad_value(t, COL_LENGTH, row->length, "> 0", err);
    if (!(row->od > 0.0))
        return bad_value(t, COL_OD, row->od, "> 0", err);
    if (!(row->id >= 0.0 && row->id < row->od))
        return bad_value(t, COL_ID, row->id, ">= 0 and below od", err);
    row->density = row->shear_modulus = NAN;
    if (t->head.col[COL_WEIGHT] >= 0) {
        double w;
        if ((st = value_at(t, field, COL_WEIGHT, &w, err)))
            return st;
        if (!(w > 0.0))
            return bad_value(t, COL_WEIGHT, w, "> 0", err);
        row->density = w / (0.25 * pi * (row->od * row->od - row->id * row->id));
    }
    if (t->head.col[COL_DENSITY] >= 0) {
        if ((st = value_at(t, field, COL_DENSITY, &row->density, err)))
            return st;
        if (!(row->density > 0.0))
            return bad_value(t, COL_DENSITY, row->density, "> 0", err);
    }
    if (t->head.col[COL_SHEAR] >= 0) {
        if ((st = value_at(t, field, COL_SHEAR, &row->shear_modulus, err)))
            return st;
        if (!(row->shear_modulus > 0.0))
            return bad_value(t, COL_SHEAR, row->shear_modulus, "> 0", err);
    }
    return SS_OK;
}

int ss_string_table_read(const char *path, ss_string_row **rows, size_t *n, ss_error *err)
{
    *rows = NULL;
    *n = 0;
    table t;
    memset(&t, 0, sizeof t);
    int st = ss_csv_open(&t.csv, path, "string.file", err);
    if (st)
        return st;
    ss_string_row *out = NULL;
    size_t count = 0, cap = 0;
    int header = 0, rc;
    char *line;
    while ((rc = ss_csv_next(&t.csv, &line, err)) == 1) {
        if (!header) {
            if ((rc = read_header(&t, line, err)))
                break;
            header = 1;
            continue;
        }
        if (count == MAX_ROWS) {
            rc = ss_error_set(err, SS_ERR_INPUT, "string.file", "%s:%zu: more than %d components", path, t.csv.line,
                              MAX_ROWS);
            break;
        }
        void *grown = ss_grow(out, &cap, count, sizeof *out, 16, MAX_ROWS);
        if (!grown) {
            rc = ss_error_set(err, SS_ERR_NOMEM, "string.file", "%s: out of memory", path);
            break;
        }
        out = grown;
        if ((rc = read_row(&t, line, &out[count], err)))
            break;
        count++;
    }
    ss_csv_close(&t.csv);
    if (!rc && !header)
        rc = ss_error_set(err, SS_ERR_INPUT, "string.file", "%s: empty: no header (length, od, id)", path);
    if (!rc && count == 0)
        rc = ss_error_set(err, SS_ERR_INPUT, "string.file", "%s: no components after the header", path);
    if (rc) {
        free(out);
        return rc;
    }
    *rows = out;
    *n = count;
    return SS_OK;
}
