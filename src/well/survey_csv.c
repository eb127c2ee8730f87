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
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/csv.h"
#include "core/error.h"
#include "units/unit_columns.h"
#include "well/survey_impl.h"


static const double pi = 3.14159265358979323846;

static const ss_unit_column columns[3] = {
    {{"md", NULL, NULL}, "m"},
    {{"inc", "incl", "inclination"}, "deg"},
    {{"azi", "azim", "azimuth"}, "deg"},
};

typedef struct reader {
    const char *path;
    ss_csv csv;
    ss_survey_station *st;
    size_t *lines; /* file line of each station */
    size_t n, cap;
    ss_unit_header head; /* md, inc, azi (azi may be absent) */
} reader;

static int check_header(reader *r, char *line, ss_error *err)
{
    char copy[SS_CSV_LINE];
    snprintf(copy, sizeof copy, "%s", line);
    int st = ss_unit_header_read(&r->head, columns, 3, line, "survey", r->path, r->csv.line, err);
    if (st)
        return st;
    if (r->head.col[0] < 0 || r->head.col[1] < 0)
        return ss_error_set(err, SS_ERR_INPUT, "survey",
                            "%s:%zu: header '%.60s': needs md and inc columns (and azi), e.g. md_m,inc_deg,azi_deg or "
                            "md[ft],inc[deg],azi[deg]",
                            r->path, r->csv.line, copy);
    return SS_OK;
}

static int add_station(reader *r, char *line, ss_error *err)
{
    char *field[SS_UNIT_FIELDS_MAX];
    size_t n = ss_csv_split(line, field, SS_UNIT_FIELDS_MAX);
    if (n != r->head.fields)
        return ss_error_set(err, SS_ERR_INPUT, "survey", "%s:%zu: %zu field%s, expected %zu as in the header", r->path,
                            r->csv.line, n, n == 1 ? "" : "s", r->head.fields);
    double v[3] = {0.0, 0.0, 0.0};
    for (int i = 0; i < 3; i++) {
        int st = r->head.col[i] < 0 ? SS_OK : ss_unit_header_value(&r->head, i, field, r->csv.line, &v[i], err);
        if (st)
            return st;
    }
    char key[64];
    snprintf(key, sizeof key, "survey.%zu.md", r->n + 1);
    if (v[0] < 0.0)
        return ss_error_set(err, SS_ERR_INPUT, key, "%s:%zu: md = %g m: must be >= 0", r->path, r->csv.line, v[0]);
    if (r->n > 0 && !(v[0] > r->st[r->n - 1].md))
        return ss_error_set(err, SS_ERR_INPUT, key,
                            "%s:%zu: md = %g m: must be greater than %g on line %zu (measured depth strictly increasing)",
                            r->path, r->csv.line, v[0], r->st[r->n - 1].md, r->lines[r->n - 1]);
    if (!(v[1] >= 0.0 && v[1] <= 180.0)) {
        snprintf(key, sizeof key, "survey.%zu.inc", r->n + 1);
        return ss_error_set(err, SS_ERR_INPUT, key, "%s:%zu: inc = %g deg: must be within 0..180", r->path,
                            r->csv.line, v[1]);
    }
    if (r->n == SS_SURVEY_MAX_STATIONS)
        return ss_error_set(err, SS_ERR_INPUT, "survey", "%s:%zu: more than %d stations", r->path, r->csv.line,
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
                                r->csv.line, cap);
        r->lines = lines;
        r->cap = cap;
    }
    /* deg / 180 * pi: 180 deg is pi exactly. */
    ss_survey_station s = {v[0], v[1] / 180.0 * pi, v[2] / 180.0 * pi};
    r->st[r->n] = s;
    r->lines[r->n] = r->csv.line;
    r->n++;
    return SS_OK;
}

static int read_all(reader *r, ss_error *err)
{
    int header = 0, rc;
    char *line;
    while ((rc = ss_csv_next(&r->csv, &line, err)) == 1) {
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
