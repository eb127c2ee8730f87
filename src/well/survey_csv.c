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

#include "core/error.h"
#include "core/grow.h"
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
    ss_survey_station *st;
    size_t *lines; /* file line of each station */
    size_t n, cap;
} reader;

static int check_header(void *user, const ss_unit_header *h, const char *text, ss_error *err)
{
    const reader *r = user;
    if (h->col[0] < 0 || h->col[1] < 0)
        return ss_error_set(err, SS_ERR_INPUT, "survey",
                            "%s:%zu: header '%.60s': needs md and inc columns (and azi), e.g. md_m,inc_deg,azi_deg or "
                            "md[ft],inc[deg],azi[deg]",
                            r->path, h->line, text);
    return SS_OK;
}

static int add_station(void *user, const ss_unit_header *h, char **field, size_t line, ss_error *err)
{
    reader *r = user;
    double v[3] = {0.0, 0.0, 0.0};
    for (int i = 0; i < 3; i++) {
        int st = h->col[i] < 0 ? SS_OK : ss_unit_header_value(h, i, field, line, &v[i], err);
        if (st)
            return st;
    }
    char key[64];
    snprintf(key, sizeof key, "survey.%zu.md", r->n + 1);
    if (v[0] < 0.0)
        return ss_error_set(err, SS_ERR_INPUT, key, "%s:%zu: md = %g m: must be >= 0", r->path, line, v[0]);
    if (r->n > 0 && !(v[0] > r->st[r->n - 1].md))
        return ss_error_set(err, SS_ERR_INPUT, key,
                            "%s:%zu: md = %g m: must be greater than %g on line %zu (measured depth strictly increasing)",
                            r->path, line, v[0], r->st[r->n - 1].md, r->lines[r->n - 1]);
    if (!(v[1] >= 0.0 && v[1] <= 180.0)) {
        snprintf(key, sizeof key, "survey.%zu.inc", r->n + 1);
        return ss_error_set(err, SS_ERR_INPUT, key, "%s:%zu: inc = %g deg: must be within 0..180", r->path, line,
                            v[1]);
    }
    if (r->n == SS_SURVEY_MAX_STATIONS)
        return ss_error_set(err, SS_ERR_INPUT, "survey", "%s:%zu: more than %d stations", r->path, line,
                            SS_SURVEY_MAX_STATIONS);
    size_t cap = r->cap;
    ss_survey_station *st = ss_grow(r->st, &cap, r->n, sizeof *st, 64, SS_SURVEY_MAX_STATIONS);
    if (st)
        r->st = st;
    size_t cap2 = r->cap;
    size_t *lines = st ? ss_grow(r->lines, &cap2, r->n, sizeof *lines, 64, SS_SURVEY_MAX_STATIONS) : NULL;
    if (!lines)
        return ss_error_set(err, SS_ERR_NOMEM, "survey", "%s:%zu: out of memory for %zu stations", r->path, line,
                            r->n + 1);
    r->lines = lines;
    r->cap = cap;
    /* deg / 180 * pi: 180 deg is pi exactly. */
    ss_survey_station s = {v[0], v[1] / 180.0 * pi, v[2] / 180.0 * pi};
    r->st[r->n] = s;
    r->lines[r->n] = line;
    r->n++;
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
    ss_unit_csv spec = {path, "survey", columns, 3, "md_m,inc_deg,azi_deg", check_header, add_station, &r};
    size_t rows, file_lines;
    int rc = ss_unit_csv_read(&spec, &rows, &file_lines, err);
    if (!rc && r.n == 0)
        rc = ss_error_set(err, SS_ERR_INPUT, "survey", "%s: no stations after the header (%zu lines)", path,
                          file_lines);
    size_t bad;
    ss_error cerr;
    if (!rc && ss_survey_check_at(r.st, r.n, 0.0, &bad, &cerr))
        rc = bad < r.n ? ss_error_set(err, cerr.status, cerr.key, "%s:%zu: %s", path, r.lines[bad], cerr.message)
                       : ss_error_set(err, cerr.status, cerr.key, "%s: %s", path, cerr.message);
    free(r.lines);
    if (rc) {
        free(r.st);
        return rc;
    }
    *out = r.st;
    *n = r.n;
    return SS_OK;
}
