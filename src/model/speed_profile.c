/*
 * A measured drive speed (include/stickslip/model/speed_profile.h): the CSV
 * read through the shared header-with-units reader (src/units/unit_columns.c,
 * UDUNITS-2 factors: "speed[rpm]", "time (min)"), the times taken from the
 * first row's, then evaluated by locating the piece by bisection.
 */
#include "stickslip/model/speed_profile.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/csv.h"
#include "core/error.h"
#include "units/unit_columns.h"

#define PROFILE_MAX_POINTS 10000000 /* 10^7: a day at 100 Hz */

static const ss_unit_column columns[2] = {
    {{"t", "time", NULL}, "s"},
    {{"speed", "rpm", "drive_speed"}, "rad/s"},
};

void ss_speed_profile_free(ss_speed_profile **p)
{
    if (!p || !*p)
        return;
    free((*p)->t);
    free((*p)->speed);
    free(*p);
    *p = NULL;
}

int ss_speed_profile_check(const ss_speed_profile *p, const char *key, ss_error *err)
{
    if (!p || p->n < 2)
        return ss_error_set(err, SS_ERR_INPUT, key, "a measured speed needs at least two points (%zu given)",
                            p ? p->n : 0);
    if (p->t[0] != 0.0)
        return ss_error_set(err, SS_ERR_INPUT, key, "a measured speed starts at t = 0 (its first point: %g s)", p->t[0]);
    for (size_t i = 0; i < p->n; i++) {
        if (!isfinite(p->t[i]) || !isfinite(p->speed[i]))
            return ss_error_set(err, SS_ERR_INPUT, key, "point %zu: t = %g s, speed = %g rad/s: must be finite", i + 1,
                                p->t[i], p->speed[i]);
        if (i && !(p->t[i] > p->t[i - 1]))
            return ss_error_set(err, SS_ERR_INPUT, key, "point %zu: t = %.17g s is not after %.17g s", i + 1, p->t[i],
                                p->t[i - 1]);
    }
    return SS_OK;
}

/* The piece [t_k, t_k+1) holding t: k, or n - 1 after the last point. */
static size_t piece_of(const ss_speed_profile *p, double t)
{
    if (t >= p->t[p->n - 1])
        return p->n - 1;
    size_t lo = 0, hi = p->n - 1; /* t[lo] <= t < t[hi] */
    if (t < p->t[0])
        return 0;
    while (hi - lo > 1) {
        size_t mid = lo + (hi - lo) / 2;
        if (p->t[mid] <= t)
            lo = mid;
        else
            hi = mid;
    }
    return lo;
}

double ss_speed_profile_at(const ss_speed_profile *p, double t, double *slope)
{
    size_t k = piece_of(p, t);
    if (k == p->n - 1) {
        if (slope)
            *slope = 0.0;
        return p->speed[k];
    }
    double s = (p->speed[k + 1] - p->speed[k]) / (p->t[k + 1] - p->t[k]);
    if (slope)
        *slope = s;
    return t <= p->t[k] ? p->speed[k] : p->speed[k] + s * (t - p->t[k]);
}

double ss_speed_profile_next(const ss_speed_profile *p, double t)
{
    size_t k = piece_of(p, t);
    if (t < p->t[0])
        return p->t[0];
    return k + 1 < p->n ? p->t[k + 1] : INFINITY;
}

typedef struct reader {
    const char *path, *key;
    ss_csv csv;
    ss_unit_header head;
    ss_speed_profile *p;
    size_t cap;
} reader;

static int add_point(reader *r, char *line, ss_error *err)
{
    char *field[SS_UNIT_FIELDS_MAX];
    size_t n = ss_csv_split(line, field, SS_UNIT_FIELDS_MAX);
    if (n != r->head.fields)
        return ss_error_set(err, SS_ERR_INPUT, r->key, "%s:%zu: %zu field%s, expected %zu as in the header", r->path,
                            r->csv.line, n, n == 1 ? "" : "s", r->head.fields);
    double t, w;
    int st = ss_unit_header_value(&r->head, 0, field, r->csv.line, &t, err);
    if (!st)
        st = ss_unit_header_value(&r->head, 1, field, r->csv.line, &w, err);
    if (st)
        return st;
    ss_speed_profile *p = r->p;
    if (p->n == PROFILE_MAX_POINTS)
        return ss_error_set(err, SS_ERR_INPUT, r->key, "%s:%zu: more than %d points", r->path, r->csv.line,
                            PROFILE_MAX_POINTS);
    if (p->n == r->cap) {
        size_t cap = r->cap ? 2 * r->cap : 256;
        double *a = realloc(p->t, cap * sizeof *a);
        if (a)
            p->t = a;
        double *b = a ? realloc(p->speed, cap * sizeof *b) : NULL;
        if (!b)
            return ss_error_set(err, SS_ERR_NOMEM, r->key, "%s:%zu: out of memory for %zu points", r->path, r->csv.line,
                                cap);
        p->speed = b;
        r->cap = cap;
    }
    p->t[p->n] = t;
    p->speed[p->n] = w;
    if (p->n && !(t > p->t[p->n - 1]))
        return ss_error_set(err, SS_ERR_INPUT, r->key, "%s:%zu: t = %.17g s is not after the line before's %.17g s "
                            "(times strictly increasing)", r->path, r->csv.line, t, p->t[p->n - 1]);
    p->n++;
    return SS_OK;
}

static int read_all(reader *r, ss_error *err)
{
    int header = 0, rc;
    char *line;
    while ((rc = ss_csv_next(&r->csv, &line, err)) == 1) {
        if (header) {
            rc = add_point(r, line, err);
        } else {
            char copy[SS_CSV_LINE];
            snprintf(copy, sizeof copy, "%s", line);
            rc = ss_unit_header_read(&r->head, columns, 2, line, r->key, r->path, r->csv.line, err);
            if (!rc && (r->head.col[0] < 0 || r->head.col[1] < 0))
                rc = ss_error_set(err, SS_ERR_INPUT, r->key,
                                  "%s:%zu: header '%.60s': needs a time and a speed column, e.g. t[s],speed[rpm]",
                                  r->path, r->csv.line, copy);
        }
        if (rc)
            return rc;
        header = 1;
    }
    if (rc)
        return rc;
    if (!header)
        return ss_error_set(err, SS_ERR_INPUT, r->key, "%s: empty: no header (t[s],speed[rpm])", r->path);
    if (r->p->n < 2)
        return ss_error_set(err, SS_ERR_INPUT, r->key, "%s: %zu point%s after the header: a measured speed needs two",
                            r->path, r->p->n, r->p->n == 1 ? "" : "s");
    /* the run's t = 0 is the first row */
    double t0 = r->p->t[0];
    for (size_t i = 0; i < r->p->n; i++)
        r->p->t[i] -= t0;
    return ss_speed_profile_check(r->p, r->key, err);
}

int ss_speed_profile_read_csv(const char *path, const char *key, ss_speed_profile **out, ss_error *err)
{
    *out = NULL;
    if (!path)
        return ss_error_set(err, SS_ERR_INPUT, key, "no speed file name");
    reader r;
    memset(&r, 0, sizeof r);
    r.path = path;
    r.key = key;
    r.p = calloc(1, sizeof *r.p);
    if (!r.p)
        return ss_error_set(err, SS_ERR_NOMEM, key, "out of memory");
    int rc = ss_csv_open(&r.csv, path, key, err);
    if (!rc) {
        rc = read_all(&r, err);
        ss_csv_close(&r.csv);
    }
    if (rc) {
        ss_speed_profile_free(&r.p);
        return rc;
    }
    *out = r.p;
    return SS_OK;
}
