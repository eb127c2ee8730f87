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

#include "core/error.h"
#include "core/grow.h"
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
        /* a time given twice is a step (a schedule's); three times, nothing */
        if (i && !(p->t[i] > p->t[i - 1]) && !(p->t[i] == p->t[i - 1] && (i < 2 || p->t[i - 2] < p->t[i])))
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

double ss_drive_set_point(const ss_drive *d, double t)
{
    if (d->mode == SS_DRIVE_TORQUE)
        return NAN;
    return d->profile ? ss_speed_profile_at(d->profile, t, NULL) : d->speed;
}

double ss_speed_profile_next(const ss_speed_profile *p, double t)
{
    size_t k = piece_of(p, t);
    if (t < p->t[0])
        return p->t[0];
    return k + 1 < p->n ? p->t[k + 1] : INFINITY;
}

/* Appends (t, w) to q unless it is at q's last time (then it replaces it). */
static void append(ss_speed_profile *q, double t, double w)
{
    if (q->n && t <= q->t[q->n - 1]) {
        q->speed[q->n - 1] = w;
        return;
    }
    q->t[q->n] = t;
    q->speed[q->n] = w;
    q->n++;
}

ss_speed_profile *ss_speed_profile_slew(const ss_speed_profile *p, double constant, double y0, double rate)
{
    /* the input: p, or the constant as a held pair of points */
    double ct[2] = {0.0, 1.0}, cw[2] = {constant, constant};
    ss_speed_profile in = p ? *p : (ss_speed_profile){2, ct, cw};
    ss_speed_profile *q = calloc(1, sizeof *q);
    size_t room = 2 * in.n + 4;
    if (q) {
        q->t = calloc(room, sizeof *q->t);
        q->speed = calloc(room, sizeof *q->speed);
    }
    if (!q || !q->t || !q->speed) {
        ss_speed_profile_free(&q);
        return NULL;
    }
    double t = 0.0, y = y0;
    append(q, t, y);
    /* each piece of the input, then its last value held (a piece to infinity) */
    for (size_t i = 0; i < in.n; i++) {
        if (i + 1 < in.n && in.t[i + 1] == in.t[i])
            continue; /* a step of the input: the next piece starts after it */
        double t1 = i + 1 < in.n ? in.t[i + 1] : INFINITY;
        double s = i + 1 < in.n ? (in.speed[i + 1] - in.speed[i]) / (in.t[i + 1] - in.t[i]) : 0.0;
        while (t < t1) {
            double target = in.speed[i] + s * (t - in.t[i]);
            double gap = target - y;
            if (gap == 0.0 && fabs(s) <= rate) { /* following it */
                if (!isfinite(t1))
                    break;
                t = t1;
                y = in.speed[i + 1];
                append(q, t, y);
                continue;
            }
            /* behind it (or it runs away faster than rate): towards it at rate */
            double d = gap > 0.0 || (gap == 0.0 && s > 0.0) ? 1.0 : -1.0;
            double closing = d * rate - s; /* the gap (target - y) shrinks as gap - closing x time */
            double catch_up = gap != 0.0 && d * closing > 0.0 ? gap / closing : INFINITY;
            if (catch_up < t1 - t) {
                t += catch_up;
                y = in.speed[i] + s * (t - in.t[i]); /* on it again */
                append(q, t, y);
                continue;
            }
            if (!isfinite(t1))
                break; /* never caught up: cannot be, rate > 0 on a held value */
            y += d * rate * (t1 - t);
            t = t1;
            append(q, t, y);
        }
    }
    if (q->n < 2) /* already on a held value: hold it */
        append(q, 1.0, y);
    return q;
}

typedef struct reader {
    const char *path, *key;
    ss_speed_profile *p;
    size_t cap;
} reader;

static int check_header(void *user, const ss_unit_header *h, const char *text, ss_error *err)
{
    const reader *r = user;
    if (h->col[0] < 0 || h->col[1] < 0)
        return ss_error_set(err, SS_ERR_INPUT, r->key,
                            "%s:%zu: header '%.60s': needs a time and a speed column, e.g. t[s],speed[rpm]", r->path,
                            h->line, text);
    return SS_OK;
}

static int add_point(void *user, const ss_unit_header *h, char **field, size_t line, ss_error *err)
{
    reader *r = user;
    double t, w;
    int st = ss_unit_header_value(h, 0, field, line, &t, err);
    if (!st)
        st = ss_unit_header_value(h, 1, field, line, &w, err);
    if (st)
        return st;
    ss_speed_profile *p = r->p;
    if (p->n && !(t > p->t[p->n - 1]))
        return ss_error_set(err, SS_ERR_INPUT, r->key, "%s:%zu: t = %.17g s is not after the line before's %.17g s "
                            "(times strictly increasing)", r->path, line, t, p->t[p->n - 1]);
    size_t cap = r->cap;
    double *a = ss_grow(p->t, &cap, p->n, sizeof *a, 256, PROFILE_MAX_POINTS);
    if (a)
        p->t = a;
    size_t cap2 = r->cap;
    double *b = a ? ss_grow(p->speed, &cap2, p->n, sizeof *b, 256, PROFILE_MAX_POINTS) : NULL;
    if (!b)
        return p->n >= PROFILE_MAX_POINTS
                   ? ss_error_set(err, SS_ERR_INPUT, r->key, "%s:%zu: more than %d points", r->path, line,
                                  PROFILE_MAX_POINTS)
                   : ss_error_set(err, SS_ERR_NOMEM, r->key, "%s:%zu: out of memory", r->path, line);
    p->speed = b;
    r->cap = cap;
    p->t[p->n] = t;
    p->speed[p->n] = w;
    p->n++;
    return SS_OK;
}

int ss_speed_profile_read_csv(const char *path, const char *key, ss_speed_profile **out, ss_error *err)
{
    *out = NULL;
    if (!path)
        return ss_error_set(err, SS_ERR_INPUT, key, "no speed file name");
    reader r = {path, key, calloc(1, sizeof *r.p), 0};
    if (!r.p)
        return ss_error_set(err, SS_ERR_NOMEM, key, "out of memory");
    ss_unit_csv spec = {path, key, columns, 2, "t[s],speed[rpm]", check_header, add_point, &r};
    size_t rows, lines;
    int rc = ss_unit_csv_read(&spec, &rows, &lines, err);
    if (!rc && r.p->n < 2)
        rc = ss_error_set(err, SS_ERR_INPUT, key, "%s: %zu point%s after the header: a measured speed needs two", path,
                          r.p->n, r.p->n == 1 ? "" : "s");
    if (!rc) {
        /* the run's t = 0 is the first row */
        double t0 = r.p->t[0];
        for (size_t i = 0; i < r.p->n; i++)
            r.p->t[i] -= t0;
        rc = ss_speed_profile_check(r.p, key, err);
    }
    if (rc) {
        ss_speed_profile_free(&r.p);
        return rc;
    }
    *out = r.p;
    return SS_OK;
}
