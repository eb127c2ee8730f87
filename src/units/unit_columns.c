/*
 * The header of a CSV file with units (src/units/unit_columns.h). A heading
 * names a wanted column when it starts with one of the column's names
 * (case ignored) followed by its end, '_', '[', '(' or a blank; the longest
 * such name wins, so names may hold a '_' of their own (shear_modulus).
 * What follows is the unit, split off by ss_units_split_heading.
 */
#include "units/unit_columns.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>

#include "core/csv.h"
#include "core/error.h"
#include "stickslip/core/number.h"
#include "units/units.h"

/* The unit suffixes stickslip's own CSVs write (simulate, map, fit's
 * series: bit_speed_rad_s, surface_torque_kft_lbf), as UDUNITS-2 reads them;
 * NULL for any other text. */
static const char *own_suffix(const char *unit)
{
    static const char *const table[][2] = {
        {"rad_s", "rad/s"}, {"Nm", "N m"},           {"kft_lbf", "kft.lbf"},       {"kg_m2", "kg m2"},
        {"Nm_per_rad", "N m/rad"}, {"Nms_per_rad", "N m s/rad"}, {"m_s", "m/s"},
    };
    for (size_t i = 0; i < sizeof table / sizeof table[0]; i++)
        if (strcmp(unit, table[i][0]) == 0)
            return table[i][1];
    return NULL;
}

/* The wanted column heading h names (-1: none), and where its unit begins. */
static int column_of(const ss_unit_column *wanted, int n, const char *h, const char **rest)
{
    int best = -1;
    size_t best_len = 0;
    for (int c = 0; c < n; c++)
        for (int k = 0; k < 3 && wanted[c].names[k]; k++) {
            size_t len = strlen(wanted[c].names[k]);
            if (len <= best_len || strncasecmp(h, wanted[c].names[k], len) != 0)
                continue;
            char next = h[len]; /* h holds the name whole: at most its NUL */
            if (next == '\0' || next == '_' || next == '[' || next == '(' || isspace((unsigned char)next)) {
                best = c;
                best_len = len;
            }
        }
    *rest = h + best_len;
    return best;
}

int ss_unit_header_read(ss_unit_header *h, const ss_unit_column *wanted, int n, char *line, const char *key,
                        const char *path, size_t line_no, ss_error *err)
{
    memset(h, 0, sizeof *h);
    h->key = key;
    h->path = path;
    h->line = line_no;
    char copy[SS_CSV_LINE];
    snprintf(copy, sizeof copy, "%s", line);
    char *field[SS_UNIT_FIELDS_MAX], unit[SS_UNIT_COLUMNS_MAX][48];
    size_t fields = ss_csv_split(line, field, SS_UNIT_FIELDS_MAX);
    if (fields > SS_UNIT_FIELDS_MAX)
        return ss_error_set(err, SS_ERR_INPUT, key, "%s:%zu: %zu columns; at most %d", path, line_no, fields,
                            SS_UNIT_FIELDS_MAX);
    h->fields = fields;
    for (int c = 0; c < n; c++)
        h->col[c] = -1;
    for (size_t i = 0; i < fields; i++) {
        const char *rest;
        int c = column_of(wanted, n, field[i], &rest);
        if (c < 0)
            continue; /* a column the reader does not need */
        if (h->col[c] >= 0)
            return ss_error_set(err, SS_ERR_INPUT, key, "%s:%zu: header '%.60s': two %s columns", path, line_no, copy,
                                wanted[c].names[0]);
        h->col[c] = (int)i;
        snprintf(h->heading[c], sizeof h->heading[c], "%.47s", field[i]);
        char name[48], tail[SS_CSV_LINE];
        snprintf(tail, sizeof tail, "x%s", rest); /* a one-letter name before the unit */
        ss_units_split_heading(tail, name, sizeof name, unit[c], sizeof unit[c]);
        const char *own = rest[0] == '_' ? own_suffix(unit[c]) : NULL;
        if (own)
            snprintf(unit[c], sizeof unit[c], "%s", own);
    }
    const ss_units *units = NULL;
    for (int c = 0; c < n; c++) {
        h->factor[c] = 1.0;
        if (h->col[c] < 0 || !*wanted[c].unit || !*unit[c] || strcmp(unit[c], wanted[c].unit) == 0)
            continue;
        int st = units ? SS_OK : ss_units_get(&units, err);
        if (st)
            return st;
        char text[96];
        ss_error uerr;
        snprintf(text, sizeof text, "%s:%zu: column %s", path, line_no, h->heading[c]);
        if (ss_units_factor(units, NULL, text, unit[c], wanted[c].unit, &h->factor[c], &uerr))
            return ss_error_set(err, SS_ERR_INPUT, key, "%s", uerr.message);
    }
    return SS_OK;
}

int ss_unit_header_value(const ss_unit_header *h, int c, char **fields, size_t line_no, double *v, ss_error *err)
{
    ss_error perr;
    const char *f = fields[h->col[c]];
    if (ss_number_parse(f, v, &perr))
        return ss_error_set(err, SS_ERR_INPUT, h->key, "%s:%zu: %s = '%.40s': %s", h->path, line_no, h->heading[c], f,
                            f[0] ? "not a finite decimal number" : "empty");
    *v *= h->factor[c];
    if (!isfinite(*v))
        return ss_error_set(err, SS_ERR_INPUT, h->key, "%s:%zu: %s = '%.40s': out of range", h->path, line_no,
                            h->heading[c], f);
    return SS_OK;
}

int ss_unit_csv_read(const ss_unit_csv *spec, size_t *rows, size_t *lines, ss_error *err)
{
    *rows = *lines = 0;
    ss_csv csv;
    int rc = ss_csv_open(&csv, spec->path, spec->key, err);
    if (rc)
        return rc;
    ss_unit_header head;
    int have_header = 0;
    char *line;
    while ((rc = ss_csv_next(&csv, &line, err)) == 1) {
        if (!have_header) {
            char copy[SS_CSV_LINE];
            snprintf(copy, sizeof copy, "%s", line);
            rc = ss_unit_header_read(&head, spec->wanted, spec->n_wanted, line, spec->key, spec->path, csv.line, err);
            if (!rc)
                rc = spec->header(spec->user, &head, copy, err);
            if (rc)
                break;
            have_header = 1;
            continue;
        }
        char *field[SS_UNIT_FIELDS_MAX];
        size_t n = ss_csv_split(line, field, SS_UNIT_FIELDS_MAX);
        if (n != head.fields) {
            rc = ss_error_set(err, SS_ERR_INPUT, spec->key, "%s:%zu: %zu field%s, expected %zu as in the header",
                              spec->path, csv.line, n, n == 1 ? "" : "s", head.fields);
            break;
        }
        if ((rc = spec->row(spec->user, &head, field, csv.line, err)))
            break;
        ++*rows;
    }
    *lines = csv.line;
    ss_csv_close(&csv);
    if (!rc && !have_header)
        rc = ss_error_set(err, SS_ERR_INPUT, spec->key, "%s: empty: no header (%s)", spec->path, spec->example);
    return rc;
}
