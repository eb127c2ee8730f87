/*
 * A schedule of changes over a run (issue 13, docs/control.md section 7):
 * the INI's [schedule] lines "TIME = KEY VALUE [over RAMP]" and the CSV of
 * run.schedule (columns time, key, value and, optionally, ramp), each a
 * change of drive.rpm, bit.wob, bit.on_bottom or drive.mode (speed, pi,
 * ztorque: the chain's drive switches, src/config/config_chain.c) at a time, at once or
 * linearly over a ramp (a change that comes while a ramp is under way
 * starts from where the ramp has got to); and what they make of a lumped
 * string: the drive's speed over time (a PI's set point, a speed drive's
 * imposed speed) and the bit's load over time, the factor on its friction
 * torques (W(t) / bit.wob, the torques being mu W Rbar, Eqs. 9 and 11; zero
 * off bottom). Both are piecewise linear (ss_speed_profile, a step where a
 * time is given twice), so the CVODE path stops at their points and
 * integrates exactly in between.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "config/config_impl.h"
#include "config/settings.h"
#include "core/error.h"
#include "stickslip/core/number.h"
#include "stickslip/model/drive.h"
#include "stickslip/model/speed_profile.h"
#include "units/unit_columns.h"
#include "units/units.h"

#define SCHEDULE_KEY "schedule"

/* The keys a schedule changes, and whether they ramp. */
static const struct scheduled {
    const char *key;
    size_t id;
    int ramps;
} scheduled[] = {
    {"drive.rpm", SS_SET_DRIVE_RPM, 1},
    {"bit.wob", SS_SET_BIT_WOB, 1},
    {"bit.on_bottom", SS_SET_BIT_ON_BOTTOM, 0},
    {"drive.mode", SS_SET_DRIVE_MODE, 0},
};

static const struct scheduled *scheduled_key(const char *key)
{
    for (size_t k = 0; k < sizeof scheduled / sizeof scheduled[0]; k++)
        if (strcmp(scheduled[k].key, key) == 0)
            return &scheduled[k];
    return NULL;
}

/* A time with or without a unit (s when none), finite and >= 0. */
static int parse_time(const char *what, const char *text, double *t, ss_error *err)
{
    ss_error perr;
    double raw;
    const char *unit = NULL;
    if (ss_number_parse(text, t, &perr) != SS_OK) {
        if (ss_number_parse_prefix(text, &raw, &unit, &perr) != SS_OK || !*unit)
            return ss_error_set(err, SS_ERR_INPUT, SCHEDULE_KEY, "%s '%.40s': not a time (e.g. 30 or 30 s)", what,
                                text);
        const ss_units *u;
        int st = ss_units_get(&u, err);
        if (!st)
            st = ss_units_convert(u, what, text, raw, unit, "s", t, err);
        if (st && err)
            snprintf(err->key, sizeof err->key, "%s", SCHEDULE_KEY); /* the message names what */
        if (st)
            return st;
    }
    if (!(*t >= 0.0) || !isfinite(*t))
        return ss_error_set(err, SS_ERR_INPUT, SCHEDULE_KEY, "%s '%.40s': must be a finite time >= 0", what, text);
    return SS_OK;
}

/* The change "KEY VALUE" at t over ramp into a row. */
static int make_row(const char *key, const char *value, double t, double ramp, int ramp_given, ss_schedule_row *row,
                    ss_error *err)
{
    const struct scheduled *k = scheduled_key(key);
    if (!k)
        return ss_error_set(err, SS_ERR_INPUT, SCHEDULE_KEY,
                            "schedule: '%.40s' at t = %g s: a schedule changes drive.rpm, drive.mode, bit.wob or "
                            "bit.on_bottom",
                            key, t);
    if (ramp_given && !k->ramps)
        return ss_error_set(err, SS_ERR_INPUT, SCHEDULE_KEY, "schedule: %s at t = %g s changes at once (no ramp)", key,
                            t);
    if (!isfinite(t + ramp))
        return ss_error_set(err, SS_ERR_INPUT, SCHEDULE_KEY, "schedule: %s at t = %g s over %g s: ends at no finite time",
                            key, t, ramp);
    row->t = t;
    row->ramp = ramp;
    row->id = k->id;
    if (k->id == SS_SET_BIT_ON_BOTTOM) {
        if (strcmp(value, "true") != 0 && strcmp(value, "false") != 0)
            return ss_error_set(err, SS_ERR_INPUT, SCHEDULE_KEY,
                                "schedule: bit.on_bottom = '%.40s' at t = %g s: must be true or false", value, t);
        row->value = strcmp(value, "true") == 0;
        return SS_OK;
    }
    if (k->id == SS_SET_DRIVE_MODE) {
        static const struct {
            const char *name;
            int mode;
        } modes[] = {{"speed", SS_DRIVE_SPEED}, {"pi", SS_DRIVE_PI}, {"ztorque", SS_DRIVE_ZTORQUE}};
        for (size_t m = 0; m < sizeof modes / sizeof modes[0]; m++)
            if (strcmp(value, modes[m].name) == 0) {
                row->value = modes[m].mode;
                return SS_OK;
            }
        return ss_error_set(err, SS_ERR_INPUT, SCHEDULE_KEY,
                            "schedule: drive.mode = '%.40s' at t = %g s: a schedule switches to speed, pi or ztorque",
                            value, t);
    }
    int st = ss_config_quantity(key, value, &row->value, err);
    if (st)
        return st;
    if (!(row->value >= 0.0))
        return ss_error_set(err, SS_ERR_INPUT, key, "schedule: %s = %.40s at t = %g s: must be >= 0", key, value, t);
    return SS_OK;
}

int ss_config_schedule_line(ss_config *cfg, const char *time, const char *change, ss_error *err)
{
    char text[256];
    if (strlen(change) >= sizeof text)
        return ss_error_set(err, SS_ERR_INPUT, SCHEDULE_KEY, "[schedule]: a line over %zu characters", sizeof text);
    strcpy(text, change);
    double t, ramp = 0.0;
    int st = parse_time("[schedule] time", time, &t, err);
    if (st)
        return st;
    /* KEY, then VALUE up to " over " */
    char *key = text + strspn(text, " \t");
    char *value = key + strcspn(key, " \t");
    if (*value)
        *value++ = '\0';
    value += strspn(value, " \t");
    char *over = strstr(value, " over ");
    int ramp_given = over != NULL;
    if (over) {
        *over = '\0';
        st = parse_time("[schedule] ramp", over + 6, &ramp, err);
        if (st)
            return st;
    }
    size_t len = strlen(value);
    while (len && (value[len - 1] == ' ' || value[len - 1] == '\t'))
        value[--len] = '\0';
    if (!*key || !*value)
        return ss_error_set(err, SS_ERR_INPUT, SCHEDULE_KEY,
                            "[schedule] %.40s = '%.60s': write TIME = KEY VALUE [over RAMP], e.g. 5 s = drive.rpm 120 "
                            "rpm over 10 s",
                            time, change);
    ss_schedule_row row;
    st = make_row(key, value, t, ramp, ramp_given, &row, err);
    return st ? st : ss_config_schedule_append(cfg, &row, err);
}

/* ---- run.schedule: the CSV ---------------------------------------------- */

static const ss_unit_column csv_columns[4] = {
    {{"t", "time", NULL}, "s"},
    {{"key", NULL, NULL}, ""},
    {{"value", NULL, NULL}, ""},
    {{"ramp", "over", NULL}, "s"},
};

typedef struct csv_reader {
    const char *path;
    ss_schedule_row *rows;
    size_t n, cap;
} csv_reader;

static int csv_header(void *user, const ss_unit_header *h, const char *text, ss_error *err)
{
    csv_reader *r = user;
    for (int c = 0; c < 3; c++)
        if (h->col[c] < 0)
            return ss_error_set(err, SS_ERR_INPUT, "run.schedule",
                                "%s:%zu: no %s column in '%.80s' (run.schedule wants time, key, value and optionally "
                                "ramp, e.g. time[s],key,value,ramp[s])",
                                r->path, h->line, csv_columns[c].names[0], text);
    return SS_OK;
}

static int csv_row(void *user, const ss_unit_header *h, char **fields, size_t line, ss_error *err)
{
    csv_reader *r = user;
    double t, ramp = 0.0;
    int st = ss_unit_header_value(h, 0, fields, line, &t, err);
    int ramp_given = h->col[3] >= 0 && fields[h->col[3]][0];
    if (!st && ramp_given)
        st = ss_unit_header_value(h, 3, fields, line, &ramp, err);
    if (!st && (!(t >= 0.0) || !(ramp >= 0.0)))
        st = ss_error_set(err, SS_ERR_INPUT, "run.schedule", "%s:%zu: time %g s, ramp %g s: must be >= 0", r->path,
                          line, t, ramp);
    if (st)
        return st;
    if (r->n == SS_MAX_SCHEDULE)
        return ss_error_set(err, SS_ERR_INPUT, "run.schedule", "%s: more than %d changes", r->path, SS_MAX_SCHEDULE);
    if (r->n == r->cap) {
        size_t cap = r->cap ? 2 * r->cap : 16;
        if (cap > SS_MAX_SCHEDULE)
            cap = SS_MAX_SCHEDULE;
        ss_schedule_row *rows = realloc(r->rows, cap * sizeof *rows);
        if (!rows)
            return ss_error_set(err, SS_ERR_NOMEM, "run.schedule", "out of memory");
        r->rows = rows;
        r->cap = cap;
    }
    st = make_row(fields[h->col[1]], fields[h->col[2]], t, ramp, ramp_given, &r->rows[r->n], err);
    if (st) {
        /* "PATH:LINE: " before the row's message */
        char msg[sizeof err->message];
        snprintf(msg, sizeof msg, "%.100s:%zu: %.180s", r->path, line, err->message);
        return ss_error_set(err, SS_ERR_INPUT, "run.schedule", "%s", msg);
    }
    r->n++;
    return SS_OK;
}

/* A row's time and its place in the order given. */
typedef struct ordered {
    double t;
    size_t at;
} ordered;

static int by_time(const void *a, const void *b)
{
    const ordered *x = a, *y = b;
    if (x->t != y->t)
        return x->t < y->t ? -1 : 1;
    return (x->at > y->at) - (x->at < y->at);
}

int ss_config_schedule_all(const ss_config *cfg, ss_schedule_row **rows, size_t *n, ss_error *err)
{
    *rows = NULL;
    *n = 0;
    size_t ni;
    const ss_schedule_row *inline_rows = ss_config_schedule_rows(cfg, &ni);
    csv_reader r = {ss_config_text(cfg, SS_SET_RUN_SCHEDULE), NULL, 0, 0};
    if (r.path) {
        ss_unit_csv spec = {r.path, "run.schedule", csv_columns, 4, "time[s],key,value,ramp[s]", csv_header, csv_row,
                            &r};
        size_t read, lines;
        int st = ss_unit_csv_read(&spec, &read, &lines, err);
        if (st) {
            free(r.rows);
            return st;
        }
    }
    size_t total = ni + r.n;
    if (!total) {
        free(r.rows);
        return SS_OK;
    }
    /* the order given, [schedule] first, kept among equal times: sorted by
     * (time, place given), so qsort's instability does not matter */
    ss_schedule_row *given = malloc(total * sizeof *given);
    ordered *order = malloc(total * sizeof *order);
    if (!given || !order) {
        free(given);
        free(order);
        free(r.rows);
        return ss_error_set(err, SS_ERR_NOMEM, SCHEDULE_KEY, "out of memory");
    }
    if (ni)
        memcpy(given, inline_rows, ni * sizeof *given);
    if (r.n)
        memcpy(given + ni, r.rows, r.n * sizeof *given);
    free(r.rows);
    for (size_t i = 0; i < total; i++)
        order[i] = (ordered){given[i].t, i};
    qsort(order, total, sizeof *order, by_time);
    ss_schedule_row *all = malloc(total * sizeof *all);
    for (size_t i = 0; all && i < total; i++)
        all[i] = given[order[i].at];
    free(given);
    free(order);
    if (!all)
        return ss_error_set(err, SS_ERR_NOMEM, SCHEDULE_KEY, "out of memory");
    *rows = all;
    *n = total;
    return SS_OK;
}

/* ---- the profiles --------------------------------------------------------- */

typedef struct knots {
    size_t n, cap;
    double *t, *v;
} knots;

static int knots_add(knots *k, double t, double v)
{
    if (k->n == k->cap) {
        size_t cap = k->cap ? 2 * k->cap : 16;
        double *nt = realloc(k->t, cap * sizeof *nt);
        if (nt)
            k->t = nt;
        double *nv = nt ? realloc(k->v, cap * sizeof *nv) : NULL;
        if (nv)
            k->v = nv;
        if (!nt || !nv)
            return -1;
        k->cap = cap;
    }
    k->t[k->n] = t;
    k->v[k->n] = v;
    k->n++;
    return 0;
}

/* The first of knots k at or after t (k->n when none): a binary search. */
static size_t knots_first_at(const knots *k, double t)
{
    size_t lo = 0, hi = k->n;
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        if (k->t[mid] < t)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo;
}

/* The value at t of knots k, from the right (after a step at t), the last held. */
static double knots_right(const knots *k, double t)
{
    size_t i = knots_first_at(k, t); /* then past every knot at t */
    while (i < k->n && k->t[i] == t)
        i++;
    if (i == 0)
        return k->v[0];
    if (i == k->n || k->t[i - 1] == t)
        return k->v[i - 1];
    return k->v[i - 1] + (k->v[i] - k->v[i - 1]) * (t - k->t[i - 1]) / (k->t[i] - k->t[i - 1]);
}

/* From the left (before a step at t). */
static double knots_left(const knots *k, double t)
{
    size_t i = knots_first_at(k, t);
    if (i == k->n)
        return k->v[k->n - 1];
    if (k->t[i] == t || i == 0)
        return k->v[i];
    return k->v[i - 1] + (k->v[i] - k->v[i - 1]) * (t - k->t[i - 1]) / (k->t[i] - k->t[i - 1]);
}

/* The knots of key id from v0 at t = 0 under the rows (sorted by time). */
static int build_knots(const ss_schedule_row *rows, size_t n, size_t id, double scale, double v0, knots *k)
{
    if (knots_add(k, 0.0, v0))
        return -1;
    for (size_t i = 0; i < n; i++) {
        if (rows[i].id != id)
            continue;
        double t = rows[i].t, v = rows[i].value * scale;
        double now = knots_right(k, t);
        while (k->n > 1 && k->t[k->n - 1] > t) /* a ramp under way stops at t */
            k->n--;
        if (k->t[k->n - 1] < t && knots_add(k, t, now))
            return -1;
        if (rows[i].ramp > 0.0) {
            if (knots_add(k, t + rows[i].ramp, v))
                return -1;
        } else if (k->n >= 2 && k->t[k->n - 2] == t) {
            k->v[k->n - 1] = v; /* a second step at the same time: the last one wins */
        } else if (k->v[k->n - 1] != v && knots_add(k, t, v)) {
            return -1;
        }
    }
    /* a step at t = 0 is where the run starts */
    if (k->n >= 2 && k->t[1] == 0.0) {
        memmove(k->t, k->t + 1, (k->n - 1) * sizeof *k->t);
        memmove(k->v, k->v + 1, (k->n - 1) * sizeof *k->v);
        k->n--;
    }
    return 0;
}

static int to_profile(const knots *k, ss_speed_profile **out)
{
    ss_speed_profile *p = calloc(1, sizeof *p);
    size_t n = k->n < 2 ? 2 : k->n;
    if (p) {
        p->t = malloc(n * sizeof *p->t);
        p->speed = malloc(n * sizeof *p->speed);
    }
    if (!p || !p->t || !p->speed) {
        ss_speed_profile_free(&p);
        return -1;
    }
    memcpy(p->t, k->t, k->n * sizeof *p->t);
    memcpy(p->speed, k->v, k->n * sizeof *p->speed);
    p->n = k->n;
    if (p->n < 2) { /* held */
        p->t[1] = p->t[0] + 1.0;
        p->speed[1] = p->speed[0];
        p->n = 2;
    }
    *out = p;
    return 0;
}

static int has_key(const ss_schedule_row *rows, size_t n, size_t id)
{
    for (size_t i = 0; i < n; i++)
        if (rows[i].id == id)
            return 1;
    return 0;
}

int ss_config_schedule_profiles(const ss_config *cfg, const ss_schedule_row *rows, size_t n, const ss_params *p,
                                double speed0, ss_speed_profile **speed, ss_speed_profile **load, ss_error *err)
{
    *speed = *load = NULL;
    int st = SS_OK;
    if (!n)
        return st;
    knots a = {0}, w = {0}, b = {0}, f = {0};
    int mem = 0;
    if (has_key(rows, n, SS_SET_DRIVE_RPM)) {
        mem = build_knots(rows, n, SS_SET_DRIVE_RPM, 2.0 * 3.14159265358979323846 / 60.0, speed0, &a) ||
              to_profile(&a, speed);
    }
    int wob = has_key(rows, n, SS_SET_BIT_WOB), bottom = has_key(rows, n, SS_SET_BIT_ON_BOTTOM);
    if (!mem && wob && (p->friction_from_torques || !(p->wob > 0.0))) {
        st = ss_error_set(err, SS_ERR_INPUT, "bit.wob",
                          "a bit.wob schedule scales the friction torques mu W Rbar: give friction.mu_s, friction.mu_k "
                          "and bit.wob, not the torques");
        goto done;
    }
    if (!mem && (wob || bottom)) {
        double w0 = wob ? p->wob : 1.0;
        int on0 = strcmp(ss_config_name(cfg, SS_SET_BIT_ON_BOTTOM), "false") != 0;
        mem = build_knots(rows, n, SS_SET_BIT_WOB, 1.0, w0, &w) || build_knots(rows, n, SS_SET_BIT_ON_BOTTOM, 1.0, on0, &b);
        /* the factor on(t) W(t) / W0 at the union of both sets of points
         * (linear between them), a step where either steps */
        size_t iw = 0, ib = 0;
        while (!mem && (iw < w.n || ib < b.n)) {
            double t = ib >= b.n || (iw < w.n && w.t[iw] <= b.t[ib]) ? w.t[iw] : b.t[ib];
            while (iw < w.n && w.t[iw] == t)
                iw++;
            while (ib < b.n && b.t[ib] == t)
                ib++;
            double before = knots_left(&b, t) * knots_left(&w, t) / w0;
            double after = knots_right(&b, t) * knots_right(&w, t) / w0;
            if (f.n) /* t = 0 is where the run starts: its value after any step */
                mem = knots_add(&f, t, before);
            if (!mem && (!f.n || after != before))
                mem = knots_add(&f, t, after);
        }
        mem = mem || to_profile(&f, load);
    }
    if (mem)
        st = ss_error_set(err, SS_ERR_NOMEM, SCHEDULE_KEY, "out of memory for the schedule");
done:
    if (st) {
        ss_speed_profile_free(speed);
        ss_speed_profile_free(load);
    }
    free(a.t), free(a.v), free(w.t), free(w.v), free(b.t), free(b.v), free(f.t), free(f.v);
    return st;
}
