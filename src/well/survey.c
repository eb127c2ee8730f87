/*
 * The minimum-curvature path of a well survey (survey.h): consecutive
 * stations joined by the circular arc tangent to both directions. On an arc
 * of dogleg beta from t0 to t1 over the length D = md1 - md0 the tangent
 * turns at the constant rate beta / D about the binormal b = t0 x t1 / |.|:
 * t(sigma) = [sin((1 - sigma) beta) t0 + sin(sigma beta) t1] / sin(beta),
 * sigma = (md - md0) / D, and its integral gives the position, which at
 * sigma = 1 is the textbook D/2 (t0 + t1) RF with the ratio factor
 * RF = 2 / beta tan(beta / 2). Every coefficient is written with
 * sinc(x) = sin(x) / x so that a straight arc (beta -> 0) is exact.
 */
#include <math.h>
#include <stdio.h>

#include "core/error.h"
#include "well/survey_impl.h"

static const double pi = 3.14159265358979323846;

/* sin(x) / x, accurate near 0. */
static double sinc(double x)
{
    if (fabs(x) < 1e-4)
        return 1.0 - x * x / 6.0 * (1.0 - x * x / 20.0);
    return sin(x) / x;
}

static void direction(double inc, double azi, double t[3])
{
    t[0] = sin(inc) * cos(azi);
    t[1] = sin(inc) * sin(azi);
    t[2] = cos(inc);
}

static double norm3(const double v[3])
{
    return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

/* The dogleg angle between unit vectors, accurate at every angle. */
static double dogleg(const double a[3], const double b[3])
{
    double d[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    double s[3] = {b[0] + a[0], b[1] + a[1], b[2] + a[2]};
    return 2.0 * atan2(norm3(d), norm3(s));
}

size_t ss_survey_station_count(const ss_survey_station *st, size_t n)
{
    return n == 0 ? 0 : n + (st[0].md > 0.0);
}

ss_survey_station ss_survey_station_at(const ss_survey_station *st, size_t n, size_t i)
{
    if (st[0].md > 0.0) {
        if (i == 0) {
            ss_survey_station surface = {0.0, 0.0, st[0].azi};
            return surface;
        }
        i--;
    }
    (void)n;
    return st[i];
}

void ss_survey_arc_make(const ss_survey_station *st, size_t n, size_t i, const double r0[3], ss_survey_arc *arc)
{
    size_t m = ss_survey_station_count(st, n);
    ss_survey_station a = ss_survey_station_at(st, n, i);
    arc->md0 = a.md;
    direction(a.inc, a.azi, arc->t0);
    for (int k = 0; k < 3; k++) {
        arc->r0[k] = r0[k];
        arc->t1[k] = arc->t0[k];
        arc->b[k] = 0.0;
    }
    arc->beta = 0.0;
    if (i + 1 >= m) {
        arc->md1 = INFINITY;
        return;
    }
    ss_survey_station z = ss_survey_station_at(st, n, i + 1);
    arc->md1 = z.md;
    direction(z.inc, z.azi, arc->t1);
    const double *p = arc->t0, *q = arc->t1;
    double c[3] = {p[1] * q[2] - p[2] * q[1], p[2] * q[0] - p[0] * q[2], p[0] * q[1] - p[1] * q[0]};
    double len = norm3(c);
    if (len > 0.0) {
        arc->beta = dogleg(p, q);
        for (int k = 0; k < 3; k++)
            arc->b[k] = c[k] / len;
    }
}

void ss_survey_arc_tangent(const ss_survey_arc *arc, double md, double t[3])
{
    if (arc->beta == 0.0) {
        for (int k = 0; k < 3; k++)
            t[k] = arc->t0[k];
        return;
    }
    double beta = arc->beta, sigma = (md - arc->md0) / (arc->md1 - arc->md0);
    double s = sinc(beta);
    double ca = (1.0 - sigma) * sinc((1.0 - sigma) * beta) / s, cb = sigma * sinc(sigma * beta) / s;
    for (int k = 0; k < 3; k++)
        t[k] = ca * arc->t0[k] + cb * arc->t1[k];
    double len = norm3(t);
    for (int k = 0; k < 3; k++)
        t[k] /= len;
}

void ss_survey_arc_position(const ss_survey_arc *arc, double md, double xyz[3])
{
    double ds = md - arc->md0;
    if (arc->beta == 0.0) {
        for (int k = 0; k < 3; k++)
            xyz[k] = arc->r0[k] + ds * arc->t0[k];
        return;
    }
    /* D / (beta sin beta) [(cos((1 - sigma) beta) - cos beta) t0 + (1 - cos(sigma beta)) t1],
     * the integral of t(sigma) D d sigma, in sinc form. */
    double beta = arc->beta, len = arc->md1 - arc->md0, sigma = ds / len;
    double s = sinc(beta), h = sinc(0.5 * sigma * beta);
    double ca = 0.5 * (2.0 - sigma) * sigma * sinc(0.5 * (2.0 - sigma) * beta) * h / s;
    double cb = 0.5 * sigma * sigma * h * h / s;
    for (int k = 0; k < 3; k++)
        xyz[k] = arc->r0[k] + len * (ca * arc->t0[k] + cb * arc->t1[k]);
}

void ss_survey_arc_bend(const ss_survey_arc *arc, double md, double dt[3])
{
    if (arc->beta == 0.0) {
        dt[0] = dt[1] = dt[2] = 0.0;
        return;
    }
    /* The tangent turns about b at the rate beta / D: dt/ds = (beta / D) b x t. */
    double t[3];
    ss_survey_arc_tangent(arc, md, t);
    double kappa = arc->beta / (arc->md1 - arc->md0);
    const double *b = arc->b;
    dt[0] = kappa * (b[1] * t[2] - b[2] * t[1]);
    dt[1] = kappa * (b[2] * t[0] - b[0] * t[2]);
    dt[2] = kappa * (b[0] * t[1] - b[1] * t[0]);
}

int ss_survey_check_at(const ss_survey_station *st, size_t n, double string_length, size_t *bad, ss_error *err)
{
    *bad = n;
    if (n == 0)
        return SS_OK;
    if (!st)
        return ss_error_set(err, SS_ERR_INPUT, "survey", "survey: %zu stations announced but none given", n);
    char key[64];
    for (size_t i = 0; i < n; i++) {
        const ss_survey_station *s = &st[i];
        *bad = i;
        if (!(isfinite(s->md) && s->md >= 0.0)) {
            snprintf(key, sizeof key, "survey.%zu.md", i + 1);
            return ss_error_set(err, SS_ERR_INPUT, key, "%s = %g: must be a finite number >= 0 (m)", key, s->md);
        }
        if (i > 0 && !(s->md > st[i - 1].md)) {
            snprintf(key, sizeof key, "survey.%zu.md", i + 1);
            return ss_error_set(err, SS_ERR_INPUT, key,
                                "%s = %g: must be greater than survey.%zu.md = %g (measured depth strictly increasing)",
                                key, s->md, i, st[i - 1].md);
        }
        if (!(isfinite(s->inc) && s->inc >= 0.0 && s->inc <= pi)) {
            snprintf(key, sizeof key, "survey.%zu.inc", i + 1);
            return ss_error_set(err, SS_ERR_INPUT, key, "%s = %g rad (%g deg): must be within [0, pi] rad (0..180 deg)",
                                key, s->inc, s->inc * 180.0 / pi);
        }
        if (!isfinite(s->azi)) {
            snprintf(key, sizeof key, "survey.%zu.azi", i + 1);
            return ss_error_set(err, SS_ERR_INPUT, key, "%s = %g: must be a finite number (rad)", key, s->azi);
        }
    }
    /* Opposite directions (the implied surface station included): no unique arc. */
    size_t m = ss_survey_station_count(st, n), implied = m - n;
    const double zero[3] = {0.0, 0.0, 0.0};
    for (size_t i = 0; i + 1 < m; i++) {
        ss_survey_arc arc;
        ss_survey_arc_make(st, n, i, zero, &arc);
        double c = arc.t0[0] * arc.t1[0] + arc.t0[1] * arc.t1[1] + arc.t0[2] * arc.t1[2];
        if (c < 0.0 && pi - dogleg(arc.t0, arc.t1) < 1e-6) {
            size_t lower = i + 1 - implied; /* 0-based index into st of the lower station */
            *bad = lower;
            snprintf(key, sizeof key, "survey.%zu.inc", lower + 1);
            return ss_error_set(err, SS_ERR_INPUT, key,
                                "%s: points opposite to %s (dogleg 180 deg): no minimum-curvature arc joins them", key,
                                lower == 0 ? "the surface (vertical down)" : "the station above");
        }
    }
    if (string_length > 0.0 && !(st[n - 1].md >= string_length)) {
        *bad = n - 1;
        return ss_error_set(err, SS_ERR_INPUT, "survey",
                            "survey ends at md %g m (survey.%zu.md), above the bit at md %g m: it must reach the bit",
                            st[n - 1].md, n, string_length);
    }
    *bad = n;
    return SS_OK;
}

int ss_survey_check(const ss_survey_station *st, size_t n, double string_length, ss_error *err)
{
    size_t bad;
    return ss_survey_check_at(st, n, string_length, &bad, err);
}

/* The arc holding md (the tail beyond the last station included), without
 * its start position; md >= 0, n > 0. */
static size_t arc_index(const ss_survey_station *st, size_t n, double md)
{
    size_t m = ss_survey_station_count(st, n);
    size_t lo = 0, hi = m - 1; /* station lo's md <= md; answer in [lo, hi] */
    if (ss_survey_station_at(st, n, hi).md <= md)
        return hi;
    while (hi - lo > 1) {
        size_t mid = lo + (hi - lo) / 2;
        if (ss_survey_station_at(st, n, mid).md <= md)
            lo = mid;
        else
            hi = mid;
    }
    return lo;
}

void ss_survey_tangent(const ss_survey_station *st, size_t n, double md, double t[3])
{
    if (isnan(md)) {
        t[0] = t[1] = t[2] = md;
        return;
    }
    if (n == 0) {
        t[0] = t[1] = 0.0;
        t[2] = 1.0;
        return;
    }
    const double zero[3] = {0.0, 0.0, 0.0};
    ss_survey_arc arc;
    ss_survey_arc_make(st, n, md < 0.0 ? 0 : arc_index(st, n, md), zero, &arc);
    ss_survey_arc_tangent(&arc, md < 0.0 ? 0.0 : md, t);
}

void ss_survey_angles(const double t[3], double *inc, double *azi)
{
    double h = sqrt(t[0] * t[0] + t[1] * t[1]);
    *inc = atan2(h, t[2]);
    *azi = h > 0.0 ? atan2(t[1], t[0]) : 0.0;
}

void ss_survey_position(const ss_survey_station *st, size_t n, double md, double xyz[3])
{
    if (n == 0 || isnan(md) || md < 0.0) {
        double t[3];
        ss_survey_tangent(st, n, 0.0, t);
        for (int k = 0; k < 3; k++)
            xyz[k] = isnan(md) ? md : md * t[k];
        return;
    }
    size_t last = arc_index(st, n, md);
    double r[3] = {0.0, 0.0, 0.0};
    ss_survey_arc arc;
    for (size_t i = 0;; i++) {
        ss_survey_arc_make(st, n, i, r, &arc);
        if (i == last)
            break;
        ss_survey_arc_position(&arc, arc.md1, r);
    }
    ss_survey_arc_position(&arc, md, xyz);
}
