/*
 * Reading a well survey from a CSV file (survey.h): a header naming the
 * columns md, inc and azi (also incl/inclination, azim/azimuth; any case,
 * any order, other columns ignored; azi may be left out: a well in one
 * plane), each with its unit as rig exports write it ("md_m", "md[ft]",
 * "inc (deg)"; none: m and deg), converted by UDUNITS-2 (issue 12); then one
 * station per line, numbers parsed by ss_number_parse (decimal, whatever
 * the locale). Lines as src/core/csv.h reads them; anything else is one
 * SS_ERR_INPUT line "PATH:LINE: what is wrong", the first error only.
 * Stations are then checked as ss_survey_check does, its message prefixed
 * by the station's file and line.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "core/csv.h"
#include "core/error.h"
#include "stickslip/core/number.h"
#include "units/units.h"
#include "well/survey_impl.h"

#define MAX_FIELDS 64

static const double pi = 3.14159265358979323846;
static const char *const field_names[3] = {"md", "inc", "azi"};
static const char *const field_units[3] = {"m", "deg", "deg"};

typedef struct reader {
    const char *path;
    ss_csv csv;
    size_t line;
    ss_survey_station *st;
    size_t *lines; /* file line of each station */
    size_t n, cap;
    int column[3];     /* the field of md, inc, azi (-1: azi left out) */
    double factor[3];  /* to m, deg, deg */
    char heading[3][48];
    size_t fields;     /* in the header */
} reader;

/* Which of md, inc, azi a column name is (-1: none of them). */
static int column_of(const char *name)
{
    static const char *const names[][3] = {{"md", "", ""}, {"inc", "incl", "inclination"}, {"azi", "azim", "azimuth"}};
    for (int c = 0; c < 3; c++)
        for (int k = 0; k < 3; k++)
            if (*names[c][k] && strcasecmp(name, names[c][k]) == 0)
                return c;
    return -1;
}

static int check_header(reader *r, char *line, ss_error *err)
{
    char copy[SS_CSV_LINE];
    snprintf(copy, sizeof copy, "%s", line);
    char *field[MAX_FIELDS];
    size_t n = ss_csv_split(line, field, MAX_FIELDS);
    if (n > MAX_FIELDS)
        return ss_error_set(err, SS_ERR_INPUT, "survey", "%s:%zu: %zu columns; at most %d", r->path, r->line, n,
                            MAX_FIELDS);
    r->fields = n;
    r->column[0] = r->column[1] = r->column[2] = -1;
    char unit[3][48];
    for (size_t i = 0; i < n; i++) {
        char name[48], u[48];
        ss_units_split_heading(field[i], name, sizeof name, u, sizeof u);
        int c = column_of(name);
        if (c < 0)
            continue; /* tvd, dls, ...: not needed */
        if (r->column[c] >= 0)
            return ss_error_set(err, SS_ERR_INPUT, "survey", "%s:%zu: header '%.60s': two %s columns", r->path, r->line,
                                copy, field_names[c]);
        r->column[c] = (int)i;
        snprintf(r->heading[c], sizeof r->heading[c], "%.47s", field[i]);
        snprintf(unit[c], sizeof unit[c], "%s", u);
    }
    if (r->column[0] < 0 || r->column[1] < 0)
        return ss_error_set(err, SS_ERR_INPUT, "survey",
                            "%s:%zu: header '%.60s': needs md and inc columns (and azi), e.g. md_m,inc_deg,azi_deg or "
                            "md[ft],inc[deg],azi[deg]",
                            r->path, r->line, copy);
    const ss_units *units = NULL;
    for (int c = 0; c < 3; c++) {
        r->factor[c] = 1.0;
        if (r->column[c] < 0 || !*unit[c] || strcmp(unit[c], field_units[c]) == 0)
            continue;
        ss_error uerr;
        int st = units ? SS_OK : ss_units_get(&units, err);
        if (st)
            return st;
        char text[96];
        snprintf(text, sizeof text, "%s:%zu: column %s", r->path, r->line, r->heading[c]);
        if (ss_units_factor(units, NULL, text, unit[c], field_units[c], &r->factor[c], &uerr))
            return ss_error_set(err, SS_ERR_INPUT, "survey", "%s", uerr.message);
    }
    return SS_OK;
}

static int add_station(reader *r, char *line, ss_error *err)
{
    char *field[MAX_FIELDS];
    size_t n = ss_csv_split(line, field, MAX_FIELDS);
    if (n != r->fields)
        return ss_error_set(err, SS_ERR_INPUT, "survey", "%s:%zu: %zu field%s, expected %zu as in the header", r->path,
                            r->line, n, n == 1 ? "" : "s", r->fields);
    double v[3] = {0.0, 0.0, 0.0};
    for (size_t i = 0; i < 3; i++) {
        if (r->column[i] < 0)
            continue;
        ss_error perr;
        const char *f = field[r->column[i]];
        if (ss_number_parse(f, &v[i], &perr))
            return ss_error_set(err, SS_ERR_INPUT, "survey", "%s:%zu: %s = '%.40s': %s", r->path, r->line,
                                r->heading[i], f, f[0] ? "not a finite decimal number" : "empty");
        v[i] *= r->factor[i];
        if (!isfinite(v[i]))
            return ss_error_set(err, SS_ERR_INPUT, "survey", "%s:%zu: %s = '%.40s': out of range in %s", r->path,
                                r->line, r->heading[i], f, field_units[i]);
    }
    char key[64];
    snprintf(key, sizeof key, "survey.%zu.md", r->n + 1);
    if (v[0] < 0.0)
        return ss_error_set(err, SS_ERR_INPUT, key, "%s:%zu: md = %g m: must be >= 0", r->path, r->line, v[0]);
    if (r->n > 0 && !(v[0] > r->st[r->n - 1].md))
        return ss_error_set(err, SS_ERR_INPUT, key,
                            "%s:%zu: md = %g m: must be greater than %g on line %zu (measured depth strictly increasing)",
                            r->path, r->line, v[0], r->st[r->n - 1].md, r->lines[r->n - 1]);
    if (!(v[1] >= 0.0 && v[1] <= 180.0)) {
        snprintf(key, sizeof key, "survey.%zu.inc", r->n + 1);
        return ss_error_set(err, SS_ERR_INPUT, key, "%s:%zu: inc = %g deg: must be within 0..180", r->path,
                            r->line, v[1]);
    }
    if (r->n == SS_SURVEY_MAX_STATIONS)
        return ss_error_set(err, SS_ERR_INPUT, "survey", "%s:%zu: more than %d stations", r->path, r->line,
                            SS_SURVEY_MAX_STATIONS);
    if (r->n == r->cap) {
        size_t cap = r->cap ? 2 * r->cap : 64;
        if (cap > SS_SURVEY_MAX_STATIONS)
            cap = SS_SURVEY_MAX_STATIONS;
        ss_survey_station *st = realloc(r->st, cap * sizeof *st);
        if (st)
            r->st = st;
        size_t *lines = st ? realloc(r->lines, cap * sizeof *lines) : NULL;
        if (!lines)
            return ss_error_set(err, SS_ERR_NOMEM, "survey", "%s:%zu: out of memory for %zu stations", r->path,
                                r->line, cap);
        r->lines = lines;
        r->cap = cap;
    }
    /* deg / 180 * pi: 180 deg is pi exactly. */
    ss_survey_station s = {v[0], v[1] / 180.0 * pi, v[2] / 180.0 * pi};
    r->st[r->n] = s;
    r->lines[r->n] = r->line;
    r->n++;
    return SS_OK;
}

static int read_all(reader *r, ss_error *err)
{
    int header = 0, rc;
    char *line;
    while ((rc = ss_csv_next(&r->csv, &line, err)) == 1) {
        r->line = r->csv.line;
        rc = header ? add_station(r, line, err) : check_header(r, line, err);
        if (rc)
            return rc;
        header = 1;
    }
    if (rc)
        return rc;
    if (!header)
        return ss_error_set(err, SS_ERR_INPUT, "survey", "%s: empty: no header (md_m,inc_deg,azi_deg)", r->path);
    if (r->n == 0)
        return ss_error_set(err, SS_ERR_INPUT, "survey", "%s: no stations after the header (%zu lines)", r->path,
                            r->csv.line);
    size_t bad;
    ss_error cerr;
    if (ss_survey_check_at(r->st, r->n, 0.0, &bad, &cerr)) {
        if (bad < r->n)
            return ss_error_set(err, cerr.status, cerr.key, "%s:%zu: %s", r->path, r->lines[bad], cerr.message);
        return ss_error_set(err, cerr.status, cerr.key, "%s: %s", r->path, cerr.message);
    }
    return SS_OK;
}

int ss_survey_read_csv(const char *path, ss_survey_station **out, size_t *n, ss_error *err)
{
    *out = NULL;
    *n = 0;
    if (!path)
        return ss_error_set(err, SS_ERR_INPUT, "survey", "no survey file name");
    reader r;
    memset(&r, 0, sizeof r);
    r.path = path;
    int rc = ss_csv_open(&r.csv, path, "survey", err);
    if (rc)
        return rc;
    rc = read_all(&r, err);
    ss_csv_close(&r.csv);
    free(r.lines);
    if (rc) {
        free(r.st);
        return rc;
    }
    *out = r.st;
    *n = r.n;
    return SS_OK;
}
