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
    const char *path;
    ss_string_row *rows;
    size_t n, cap;
} table;

static int check_header(void *user, const ss_unit_header *h, const char *text, ss_error *err)
{
    const table *t = user;
    const int *col = h->col;
    if (col[COL_LENGTH] < 0 || col[COL_OD] < 0 || col[COL_ID] < 0)
        return ss_error_set(err, SS_ERR_INPUT, "string.file",
                            "%s:%zu: header '%.60s': needs length, od and id columns, e.g. "
                            "component,length[ft],od[in],id[in],weight[lbm/ft]",
                            t->path, h->line, text);
    if (col[COL_WEIGHT] >= 0 && col[COL_DENSITY] >= 0)
        return ss_error_set(err, SS_ERR_INPUT, "string.file",
                            "%s:%zu: header '%.60s': weight and density both given: one sets the other", t->path,
                            h->line, text);
    return SS_OK;
}

static int bad_value(const table *t, const ss_unit_header *h, size_t line, int c, double v, const char *rule,
                     ss_error *err)
{
    return ss_error_set(err, SS_ERR_INPUT, "string.file", "%s:%zu: %s = %g %s: must be %s", t->path, line,
                        h->heading[c], v, columns[c].unit, rule);
}

/* One component: its sizes, then whichever of weight, density and shear
 * modulus the table gives, each checked. */
static int read_row(const table *t, const ss_unit_header *h, char **field, size_t line, ss_string_row *row,
                    ss_error *err)
{
    memset(row, 0, sizeof *row);
    row->line = line;
    if (h->col[COL_NAME] >= 0)
        snprintf(row->name, sizeof row->name, "%.63s", field[h->col[COL_NAME]]);
    int st = ss_unit_header_value(h, COL_LENGTH, field, line, &row->length, err);
    if (!st)
        st = ss_unit_header_value(h, COL_OD, field, line, &row->od, err);
    if (!st)
        st = ss_unit_header_value(h, COL_ID, field, line, &row->id, err);
    if (st)
        return st;
    if (!(row->length > 0.0))
        return bad_value(t, h, line, COL_LENGTH, row->length, "> 0", err);
    if (!(row->od > 0.0))
        return bad_value(t, h, line, COL_OD, row->od, "> 0", err);
    if (!(row->id >= 0.0 && row->id < row->od))
        return bad_value(t, h, line, COL_ID, row->id, ">= 0 and below od", err);
    row->density = row->shear_modulus = NAN;
    if (h->col[COL_WEIGHT] >= 0) {
        double w;
        if ((st = ss_unit_header_value(h, COL_WEIGHT, field, line, &w, err)))
            return st;
        if (!(w > 0.0))
            return bad_value(t, h, line, COL_WEIGHT, w, "> 0", err);
        row->density = w / (0.25 * pi * (row->od * row->od - row->id * row->id));
    }
    if (h->col[COL_DENSITY] >= 0) {
        if ((st = ss_unit_header_value(h, COL_DENSITY, field, line, &row->density, err)))
            return st;
        if (!(row->density > 0.0))
            return bad_value(t, h, line, COL_DENSITY, row->density, "> 0", err);
    }
    if (h->col[COL_SHEAR] >= 0) {
        if ((st = ss_unit_header_value(h, COL_SHEAR, field, line, &row->shear_modulus, err)))
            return st;
        if (!(row->shear_modulus > 0.0))
            return bad_value(t, h, line, COL_SHEAR, row->shear_modulus, "> 0", err);
    }
    return SS_OK;
}

static int add_row(void *user, const ss_unit_header *h, char **field, size_t line, ss_error *err)
{
    table *t = user;
    if (t->n == MAX_ROWS)
        return ss_error_set(err, SS_ERR_INPUT, "string.file", "%s:%zu: more than %d components", t->path, line,
                            MAX_ROWS);
    void *grown = ss_grow(t->rows, &t->cap, t->n, sizeof *t->rows, 16, MAX_ROWS);
    if (!grown)
        return ss_error_set(err, SS_ERR_NOMEM, "string.file", "%s: out of memory", t->path);
    t->rows = grown;
    int st = read_row(t, h, field, line, &t->rows[t->n], err);
    if (!st)
        t->n++;
    return st;
}

int ss_string_table_read(const char *path, ss_string_row **rows, size_t *n, ss_error *err)
{
    *rows = NULL;
    *n = 0;
    table t = {path, NULL, 0, 0};
    ss_unit_csv spec = {path, "string.file", columns, COL_COUNT, "length, od, id", check_header, add_row, &t};
    size_t count, lines;
    int rc = ss_unit_csv_read(&spec, &count, &lines, err);
    if (!rc && t.n == 0)
        rc = ss_error_set(err, SS_ERR_INPUT, "string.file", "%s: no components after the header", path);
    if (rc) {
        free(t.rows);
        return rc;
    }
    *rows = t.rows;
    *n = t.n;
    return SS_OK;
}
