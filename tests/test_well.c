/*
 * The well's geometry (issue 11) against independent references:
 *  - minimum curvature between two stations against the hand formulas
 *    (dogleg cos b = cos(I2 - I1) - sin I1 sin I2 (1 - cos(A2 - A1)), ratio
 *    factor RF = 2/b tan(b/2), dN = D/2 (sin I1 cos A1 + sin I2 cos A2) RF ...)
 *    and the common textbook example (md 3500 ft inc 15 azi 20 to md 3600
 *    ft inc 25 azi 45: dogleg 12.95 deg, dN 27.22, dE 19.45, dTVD 94.01 ft);
 *  - the implied surface station (a circular arc from vertical), the
 *    tangent at stations and its continuity, the position as the integral
 *    of the tangent, vertical and straight-tail cases;
 *  - the soft-string normal force: a vertical well (n = 0, T linear), a
 *    straight hold at inclination a (n = w sin a per metre, two sections),
 *    a build of constant curvature k in a vertical plane, whose closed form
 *    T(s) = T_b + (w/k)(sin a1 - sin a(s)), n(s) = |T(s) k - w sin a(s)| is
 *    integrated exactly per cell (split at the kink where it passes zero),
 *    a 3D survey against an independent Simpson quadrature of the vector
 *    formula with finite-difference dt/ds, and additivity over cells;
 *  - every bad survey and bad CSV: SS_ERR_INPUT (SS_ERR_IO for a missing
 *    file) with one line naming the station or the file's line.
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "temp_file.h"
#include "stickslip.h"

static const double pi = 3.14159265358979323846;

static double deg(double d)
{
    return d / 180.0 * pi;
}

static void direction(double inc, double azi, double t[3])
{
    t[0] = sin(inc) * cos(azi);
    t[1] = sin(inc) * sin(azi);
    t[2] = cos(inc);
}

static double angle_between(const double a[3], const double b[3])
{
    double c[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
    return atan2(sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]), a[0] * b[0] + a[1] * b[1] + a[2] * b[2]);
}

/* The textbook hand formulas for one interval. */
static void hand_interval(const ss_survey_station *a, const ss_survey_station *b, double d[3], double *dogleg)
{
    double cb = cos(b->inc - a->inc) - sin(a->inc) * sin(b->inc) * (1.0 - cos(b->azi - a->azi));
    double beta = acos(cb > 1.0 ? 1.0 : cb);
    double rf = beta > 1e-12 ? 2.0 / beta * tan(beta / 2.0) : 1.0, len = b->md - a->md;
    d[0] = len / 2.0 * (sin(a->inc) * cos(a->azi) + sin(b->inc) * cos(b->azi)) * rf;
    d[1] = len / 2.0 * (sin(a->inc) * sin(a->azi) + sin(b->inc) * sin(b->azi)) * rf;
    d[2] = len / 2.0 * (cos(a->inc) + cos(b->inc)) * rf;
    *dogleg = beta;
}

static void test_textbook_example(void)
{
    /* Feet throughout: minimum curvature is linear in length. */
    const ss_survey_station st[2] = {{3500.0, deg(15), deg(20)}, {3600.0, deg(25), deg(45)}};
    double p1[3], p2[3], t1[3], t2[3], d[3], beta;
    ss_survey_position(st, 2, 3500.0, p1);
    ss_survey_position(st, 2, 3600.0, p2);
    ss_survey_tangent(st, 2, 3500.0, t1);
    ss_survey_tangent(st, 2, 3600.0, t2);
    hand_interval(&st[0], &st[1], d, &beta);
    CHECK_CLOSE(angle_between(t1, t2), beta, 1e-12, "dogleg, textbook example");
    CHECK_CLOSE(beta * 180.0 / pi, 12.95, 0.005, "dogleg 12.95 deg (published)");
    CHECK_CLOSE(2.0 / beta * tan(beta / 2.0), 1.00428, 5e-6, "ratio factor 1.00428 (published)");
    const char *names[3] = {"north", "east", "tvd"};
    const double published[3] = {27.22, 19.45, 94.01};
    for (int k = 0; k < 3; k++) {
        CHECK_CLOSE(p2[k] - p1[k], d[k], 1e-10, names[k]);
        CHECK_CLOSE(p2[k] - p1[k], published[k], 0.005, names[k]);
    }
}

/* A 3D survey of five stations from the surface. */
static const ss_survey_station survey3d[5] = {
    {0.0, 0.0, 0.0}, {300.0, 0.2, 0.3}, {700.0, 0.9, 1.4}, {1000.0, 0.8, -2.5}, {1400.0, 1.5, 3.0}};

static void test_stations_against_hand_formulas(void)
{
    double sum[3] = {0.0, 0.0, 0.0};
    for (size_t i = 1; i < 5; i++) {
        double d[3], beta, p[3], ta[3], tb[3];
        hand_interval(&survey3d[i - 1], &survey3d[i], d, &beta);
        for (int k = 0; k < 3; k++)
            sum[k] += d[k];
        ss_survey_position(survey3d, 5, survey3d[i].md, p);
        for (int k = 0; k < 3; k++)
            CHECK_CLOSE(p[k], sum[k], 1e-9, "position at a station, summed hand formulas");
        /* Within the arc: the tangent turns in one plane at a constant rate. */
        double sigma = 0.37, md = survey3d[i - 1].md + sigma * (survey3d[i].md - survey3d[i - 1].md), t[3];
        direction(survey3d[i - 1].inc, survey3d[i - 1].azi, ta);
        direction(survey3d[i].inc, survey3d[i].azi, tb);
        ss_survey_tangent(survey3d, 5, md, t);
        CHECK_CLOSE(angle_between(ta, t), sigma * beta, 1e-12, "tangent's angle from the upper station");
        CHECK_CLOSE(angle_between(t, tb), (1.0 - sigma) * beta, 1e-12, "tangent's angle to the lower station");
        double n[3] = {ta[1] * tb[2] - ta[2] * tb[1], ta[2] * tb[0] - ta[0] * tb[2], ta[0] * tb[1] - ta[1] * tb[0]};
        CHECK_CLOSE(n[0] * t[0] + n[1] * t[1] + n[2] * t[2], 0.0, 1e-14, "tangent in the arc's plane");
    }
}

static void test_tangent_continuity(void)
{
    for (size_t i = 0; i < 5; i++) {
        double want[3], t[3], below[3], above[3];
        direction(survey3d[i].inc, survey3d[i].azi, want);
        ss_survey_tangent(survey3d, 5, survey3d[i].md, t);
        CHECK_CLOSE(angle_between(t, want), 0.0, 1e-14, "tangent at a station is its direction");
        const double eps = 1e-6;
        ss_survey_tangent(survey3d, 5, survey3d[i].md + eps, below);
        CHECK(angle_between(below, want) < 1e-8, "below station %zu: %g", i + 1, angle_between(below, want));
        if (i > 0) {
            ss_survey_tangent(survey3d, 5, survey3d[i].md - eps, above);
            CHECK(angle_between(above, want) < 1e-8, "above station %zu: %g", i + 1, angle_between(above, want));
        }
        double inc, azi;
        ss_survey_angles(t, &inc, &azi);
        CHECK_CLOSE(inc, survey3d[i].inc, 1e-14, "inclination back from the tangent");
        if (survey3d[i].inc > 0.0)
            CHECK_CLOSE(remainder(azi - survey3d[i].azi, 2.0 * pi), 0.0, 1e-14, "azimuth back from the tangent");
    }
}

/* The position is the integral of the tangent (Simpson between the
 * stations, where t is smooth; independent of the arc formulas). */
static void test_position_integrates_tangent(void)
{
    const double cut[5] = {120.0, 300.0, 700.0, 1000.0, 1390.0};
    const int n = 400;
    double sum[3] = {0.0, 0.0, 0.0};
    for (int piece = 0; piece < 4; piece++) {
        double a = cut[piece], h = (cut[piece + 1] - a) / n;
        for (int i = 0; i <= n; i++) {
            double t[3], c = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
            ss_survey_tangent(survey3d, 5, a + i * h, t);
            for (int k = 0; k < 3; k++)
                sum[k] += c * h / 3.0 * t[k];
        }
    }
    double pa[3], pb[3];
    ss_survey_position(survey3d, 5, cut[0], pa);
    ss_survey_position(survey3d, 5, cut[4], pb);
    for (int k = 0; k < 3; k++)
        CHECK_CLOSE(pb[k] - pa[k], sum[k], 1e-9, "position difference = integral of the tangent");
    /* Beyond the last station: straight on. */
    double t[3], p1[3], p2[3];
    ss_survey_tangent(survey3d, 5, 1400.0, t);
    ss_survey_position(survey3d, 5, 1400.0, p1);
    ss_survey_position(survey3d, 5, 1650.0, p2);
    for (int k = 0; k < 3; k++)
        CHECK_CLOSE(p2[k], p1[k] + 250.0 * t[k], 1e-10, "straight tail");
}

static void test_implied_surface_and_vertical(void)
{
    const ss_survey_station st[1] = {{800.0, 0.5, 2.0}};
    ss_error err;
    CHECK(ss_survey_check(st, 1, 800.0, &err) == 0, "one station below the surface is a survey");
    double t[3], p[3], r = 800.0 / 0.5;
    ss_survey_tangent(st, 1, 0.0, t);
    CHECK(t[0] == 0.0 && t[1] == 0.0 && t[2] == 1.0, "vertical at the surface: %g %g %g", t[0], t[1], t[2]);
    ss_survey_position(st, 1, 800.0, p);
    CHECK_CLOSE(p[0], r * (1.0 - cos(0.5)) * cos(2.0), 1e-10, "arc from vertical: north");
    CHECK_CLOSE(p[1], r * (1.0 - cos(0.5)) * sin(2.0), 1e-10, "arc from vertical: east");
    CHECK_CLOSE(p[2], r * sin(0.5), 1e-10, "arc from vertical: tvd");
    double inc, azi;
    ss_survey_tangent(st, 1, 400.0, t);
    ss_survey_angles(t, &inc, &azi);
    CHECK_CLOSE(inc, 0.25, 1e-14, "halfway down the arc: half the inclination");
    CHECK_CLOSE(azi, 2.0, 1e-14, "halfway down the arc: the azimuth");
    ss_survey_tangent(NULL, 0, 1234.0, t);
    ss_survey_position(NULL, 0, 1234.0, p);
    CHECK(t[0] == 0.0 && t[1] == 0.0 && t[2] == 1.0 && p[0] == 0.0 && p[1] == 0.0 && p[2] == 1234.0,
          "no survey: vertical");
}

/* Buoyed weight per metre, by hand. */
static double buoyed(const ss_section *s, double mud, double g)
{
    return (s->density - mud) * g * pi / 4.0 * (s->od * s->od - s->id * s->id);
}

static const ss_section drill_pipe = {1800.0, 0.127, 0.1086, 7850.0, 79.3e9};
static const ss_section collar = {400.0, 0.1714, 0.0714, 7850.0, 79.3e9};

static double overlap(double a, double b, double c, double d)
{
    double lo = a > c ? a : c, hi = b < d ? b : d;
    return hi > lo ? hi - lo : 0.0;
}

static void test_vertical_well(void)
{
    const ss_section sec[2] = {drill_pipe, collar};
    const double edges[4] = {0.0, 700.0, 1900.0, 2200.0}, mud = 1300.0, g = 9.81, tb = -50e3;
    double normal[3], tension[4];
    ss_error err;
    int rc = ss_soft_string_normal(sec, 2, NULL, 0, mud, g, tb, edges, 3, normal, tension, &err);
    CHECK(rc == 0, "vertical: %s", err.message);
    double w0 = buoyed(&drill_pipe, mud, g), w1 = buoyed(&collar, mud, g);
    for (size_t k = 0; k < 3; k++)
        CHECK(normal[k] == 0.0, "vertical: no contact, cell %zu: %g", k, normal[k]);
    for (size_t k = 0; k < 4; k++) {
        double want = tb + w0 * overlap(edges[k], 2200.0, 0.0, 1800.0) + w1 * overlap(edges[k], 2200.0, 1800.0, 2200.0);
        CHECK_CLOSE(tension[k], want, 1e-9 * fabs(want) + 1e-9, "vertical: tension");
    }
}

static void test_straight_hold(void)
{
    const double a = 0.6;
    const ss_survey_station st[2] = {{0.0, a, 1.1}, {3000.0, a, 1.1}};
    const ss_section sec[2] = {drill_pipe, collar};
    const double edges[6] = {0.0, 333.3, 1000.0, 1795.5, 2010.0, 2200.0}, mud = 1100.0, g = 9.80665, tb = 20e3;
    double normal[5], tension[6];
    ss_error err;
    int rc = ss_soft_string_normal(sec, 2, st, 2, mud, g, tb, edges, 5, normal, tension, &err);
    CHECK(rc == 0, "hold: %s", err.message);
    double w0 = buoyed(&drill_pipe, mud, g), w1 = buoyed(&collar, mud, g);
    for (size_t k = 0; k < 5; k++) {
        double want = sin(a) * (w0 * overlap(edges[k], edges[k + 1], 0.0, 1800.0) +
                                w1 * overlap(edges[k], edges[k + 1], 1800.0, 2200.0));
        CHECK_CLOSE(normal[k], want, 1e-12 * want, "hold: n = w sin a per metre");
    }
    for (size_t k = 0; k < 6; k++) {
        double want = tb + cos(a) * (w0 * overlap(edges[k], 2200.0, 0.0, 1800.0) +
                                     w1 * overlap(edges[k], 2200.0, 1800.0, 2200.0));
        CHECK_CLOSE(tension[k], want, 1e-10 * fabs(want), "hold: tension linear in md");
    }
}

/* Build: vertical to md 500, then inclination 0 -> a1 = 60 deg at constant
 * curvature k to md 1500 (the bit), in the vertical plane of azimuth 0.7. */
#define BUILD_TOP 500.0
#define BUILD_END 1500.0
static const ss_survey_station build_survey[3] = {{0.0, 0.0, 0.0}, {BUILD_TOP, 0.0, 0.7}, {BUILD_END, pi / 3.0, 0.7}};

/* The exact integral of |c - 2 w sin a| da / k over a in [lo, hi] (the
 * build's n(s) ds), split at the zero a* = asin(c / (2w)). */
static double build_integral(double c, double w, double k, double lo, double hi)
{
    double star = asin(c / (2.0 * w));
#define F(a) (c * (a) + 2.0 * w * cos(a))
    if (lo < star && star < hi)
        return (fabs(F(star) - F(lo)) + fabs(F(hi) - F(star))) / k;
    return fabs(F(hi) - F(lo)) / k;
#undef F
}

static void test_build_arc(void)
{
    const double mud = 1200.0, g = 9.81, a1 = pi / 3.0, k = a1 / (BUILD_END - BUILD_TOP);
    ss_section sec = drill_pipe;
    sec.length = BUILD_END;
    double w = buoyed(&sec, mud, g);
    /* On bottom with WOB half the weight's normal component at the bit over
     * the curvature: T k - w sin a changes sign inside the build. */
    double tb = -0.5 * w * sin(a1) / k, c = tb * k + w * sin(a1);
    CHECK(c > 0.0 && c / (2.0 * w) < sin(a1), "the kink lies inside the build");
    enum { N = 29 };
    double edges[N + 1], normal[N], tension[N + 1];
    for (int i = 0; i <= N; i++)
        edges[i] = BUILD_END * pow((double)i / N, 0.8);
    edges[N] = BUILD_END;
    ss_error err;
    int rc = ss_soft_string_normal(&sec, 1, build_survey, 3, mud, g, tb, edges, N, normal, tension, &err);
    CHECK(rc == 0, "build: %s", err.message);
    double total = build_integral(c, w, k, 0.0, a1), sum = 0.0;
    for (int i = 0; i < N; i++) {
        double lo = edges[i] > BUILD_TOP ? k * (edges[i] - BUILD_TOP) : 0.0;
        double hi = edges[i + 1] > BUILD_TOP ? k * (edges[i + 1] - BUILD_TOP) : 0.0;
        double want = hi > lo ? build_integral(c, w, k, lo, hi) : 0.0;
        CHECK_CLOSE(normal[i], want, 1e-9 * want + 1e-12 * total, "build: cell integral of |T k - w sin a|");
        sum += normal[i];
    }
    CHECK_CLOSE(sum, total, 1e-10 * total, "build: whole string");
    for (int i = 0; i <= N; i++) {
        double s = edges[i], a = s > BUILD_TOP ? k * (s - BUILD_TOP) : 0.0;
        double want = tb + w / k * (sin(a1) - sin(a)) + (s < BUILD_TOP ? w * (BUILD_TOP - s) : 0.0);
        CHECK_CLOSE(tension[i], want, 1e-10 * w * BUILD_END, "build: T = T_b + (w/k)(sin a1 - sin a)");
    }
    /* Additive: one cell is the sum of the many. */
    const double one[2] = {0.0, BUILD_END};
    double whole;
    rc = ss_soft_string_normal(&sec, 1, build_survey, 3, mud, g, tb, one, 1, &whole, NULL, &err);
    CHECK(rc == 0, "build, one cell: %s", err.message);
    CHECK_CLOSE(whole, sum, 1e-11 * total, "one cell = sum over cells");
}

/* n(s) of the vector formula from the survey's tangent alone: dt/ds by
 * central differences, T by Simpson of w cos(inc) from s to the bit. */
static void test_3d_against_quadrature(void)
{
    const ss_section sec[2] = {{1000.0, 0.127, 0.1086, 7850.0, 79.3e9}, {300.0, 0.1714, 0.0714, 7850.0, 79.3e9}};
    const double mud = 1150.0, g = 9.81, tb = -30e3, L = 1300.0;
    const double edges[4] = {0.0, 450.0, 1111.0, L};
    double normal[3];
    ss_error err;
    int rc = ss_soft_string_normal(sec, 2, survey3d, 5, mud, g, tb, edges, 3, normal, NULL, &err);
    CHECK(rc == 0, "3d: %s", err.message);
    const int n = 26000; /* h = 0.05 m: every station, joint and edge on the grid */
    const double h = L / n, e = 1e-4;
    double *tension = malloc((n + 1) * sizeof *tension), want[3] = {0.0, 0.0, 0.0};
    tension[n] = tb;
    for (int i = n; i > 0; i--) {
        /* Simpson on [s - h, s] with its midpoint. */
        double s = i * h, t0[3], tm[3], t1[3];
        double wgt = buoyed(&sec[s - 0.5 * h < 1000.0 ? 0 : 1], mud, g);
        ss_survey_tangent(survey3d, 5, s - h, t0);
        ss_survey_tangent(survey3d, 5, s - 0.5 * h, tm);
        ss_survey_tangent(survey3d, 5, s, t1);
        tension[i - 1] = tension[i] + wgt * h / 6.0 * (t0[2] + 4.0 * tm[2] + t1[2]);
    }
    for (int i = 0; i < n; i++) {
        /* Midpoint rule per step: n is smooth within a step (no station inside). */
        double s = (i + 0.5) * h, t[3], tp[3], tm[3];
        double wgt = buoyed(&sec[s < 1000.0 ? 0 : 1], mud, g);
        ss_survey_tangent(survey3d, 5, s, t);
        ss_survey_tangent(survey3d, 5, s + e, tp);
        ss_survey_tangent(survey3d, 5, s - e, tm);
        double ts = 0.5 * (tension[i] + tension[i + 1]), a[3];
        for (int k = 0; k < 3; k++)
            a[k] = ts * (tp[k] - tm[k]) / (2.0 * e) - wgt * t[2] * t[k];
        a[2] += wgt;
        int cell = s < 450.0 ? 0 : (s < 1111.0 ? 1 : 2);
        want[cell] += h * sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    }
    free(tension);
    for (int k = 0; k < 3; k++)
        CHECK_CLOSE(normal[k], want[k], 1e-8 * want[k], "3d: cell integral against the independent quadrature");
}

static int one_line(const char *s)
{
    return s[0] != '\0' && strchr(s, '\n') == NULL;
}

/* A bad survey: SS_ERR_INPUT, key as given, message one line containing it. */
static void expect_bad(const ss_survey_station *st, size_t n, double length, const char *key, const char *what)
{
    ss_error err;
    memset(&err, 0, sizeof err);
    int rc = ss_survey_check(st, n, length, &err);
    CHECK(rc == SS_ERR_INPUT && err.status == SS_ERR_INPUT, "%s: status %d", what, rc);
    CHECK(strcmp(err.key, key) == 0, "%s: key '%s', want '%s'", what, err.key, key);
    CHECK(one_line(err.message) && strstr(err.message, key), "%s: message '%s'", what, err.message);
}

static void test_bad_surveys(void)
{
    const ss_survey_station down[2] = {{0.0, 0.1, 0.0}, {0.0, 0.2, 0.0}};
    expect_bad(down, 2, 0.0, "survey.2.md", "md not increasing");
    const ss_survey_station neg[1] = {{-1.0, 0.1, 0.0}};
    expect_bad(neg, 1, 0.0, "survey.1.md", "md < 0");
    const ss_survey_station inc[2] = {{0.0, 0.1, 0.0}, {100.0, deg(181), 0.0}};
    expect_bad(inc, 2, 0.0, "survey.2.inc", "inc above 180 deg");
    const ss_survey_station incneg[1] = {{10.0, -0.01, 0.0}};
    expect_bad(incneg, 1, 0.0, "survey.1.inc", "inc below 0");
    const ss_survey_station nan_azi[3] = {{0.0, 0.1, 0.0}, {100.0, 0.2, 0.0}, {200.0, 0.3, NAN}};
    expect_bad(nan_azi, 3, 0.0, "survey.3.azi", "azi NaN");
    const ss_survey_station nan_md[2] = {{0.0, 0.1, 0.0}, {NAN, 0.2, 0.0}};
    expect_bad(nan_md, 2, 0.0, "survey.2.md", "md NaN");
    const ss_survey_station inf_inc[1] = {{5.0, INFINITY, 0.0}};
    expect_bad(inf_inc, 1, 0.0, "survey.1.inc", "inc inf");
    const ss_survey_station shortw[2] = {{0.0, 0.0, 0.0}, {1000.0, 0.3, 0.0}};
    expect_bad(shortw, 2, 1000.5, "survey", "survey shorter than the string");
    ss_error err;
    CHECK(ss_survey_check(shortw, 2, 1000.0, &err) == 0, "survey reaching the bit exactly");
    CHECK(ss_survey_check(shortw, 2, 0.0, &err) == 0, "length check skipped");
    CHECK(ss_survey_check(NULL, 0, 5000.0, &err) == 0, "no stations: vertical");
    const ss_survey_station flip[2] = {{100.0, 0.0, 0.0}, {200.0, pi, 0.0}};
    expect_bad(flip, 2, 0.0, "survey.2.inc", "opposite directions");
    const ss_survey_station up[1] = {{100.0, pi, 0.0}};
    expect_bad(up, 1, 0.0, "survey.1.inc", "opposite to the implied surface station");
}

static void test_bad_soft_string_inputs(void)
{
    const ss_section sec[1] = {drill_pipe};
    const double edges[2] = {0.0, 1800.0}, bad_end[2] = {0.0, 1799.0}, flat[3] = {0.0, 900.0, 900.0};
    double normal[2], tension[3];
    ss_error err;
    CHECK(ss_soft_string_normal(sec, 1, NULL, 0, -1.0, 9.81, 0.0, edges, 1, normal, tension, &err) == SS_ERR_INPUT &&
              strcmp(err.key, "mud_density") == 0,
          "negative mud density: %s", err.message);
    CHECK(ss_soft_string_normal(sec, 1, NULL, 0, 1000.0, 9.81, 0.0, bad_end, 1, normal, tension, &err) ==
                  SS_ERR_INPUT &&
              strcmp(err.key, "md_edges.1") == 0,
          "edges not reaching the bit: %s", err.message);
    CHECK(ss_soft_string_normal(sec, 1, NULL, 0, 1000.0, 9.81, 0.0, flat, 2, normal, tension, &err) == SS_ERR_INPUT &&
              strcmp(err.key, "md_edges.2") == 0,
          "edges not increasing: %s", err.message);
    const ss_survey_station st[2] = {{0.0, 0.0, 0.0}, {1000.0, 0.3, 0.0}};
    CHECK(ss_soft_string_normal(sec, 1, st, 2, 1000.0, 9.81, 0.0, edges, 1, normal, tension, &err) == SS_ERR_INPUT &&
              strcmp(err.key, "survey") == 0 && one_line(err.message),
          "survey above the bit: %s", err.message);
    ss_section bad = drill_pipe;
    bad.id = bad.od;
    CHECK(ss_soft_string_normal(&bad, 1, NULL, 0, 1000.0, 9.81, 0.0, edges, 1, normal, tension, &err) ==
                  SS_ERR_INPUT &&
              strcmp(err.key, "section.1.id") == 0,
          "id = od: %s", err.message);
}

/* Writes text to a fresh temporary file; its path in path. */
static void write_temp(const char *text, size_t len, char path[64])
{
    write_temp_file("test_well", text, len, path);
}

static void test_csv_good(void)
{
    char path[64];
    const char *text = "# a survey\r\n\n  md_m , inc_deg,azi_deg  \r\n# tie-on\n0,0,0\n 500 , 12.5 , 350\r\n\n1500,180,-20\n";
    write_temp(text, strlen(text), path);
    ss_survey_station *st = NULL;
    size_t n = 0;
    ss_error err;
    int rc = ss_survey_read_csv(path, &st, &n, &err);
    remove(path);
    CHECK(rc == 0 && n == 3, "good CSV: rc %d, %zu stations: %s", rc, n, rc ? err.message : "");
    if (rc == 0 && n == 3) {
        CHECK(st[1].md == 500.0 && st[2].md == 1500.0, "md as given");
        CHECK_CLOSE(st[1].inc, 12.5 * pi / 180.0, 1e-16, "inc in rad");
        CHECK_CLOSE(st[1].azi, 350.0 * pi / 180.0, 1e-15, "azi in rad");
        CHECK(st[2].inc == pi, "180 deg is pi exactly: %.17g", st[2].inc);
        CHECK_CLOSE(st[2].azi, -20.0 * pi / 180.0, 1e-16, "negative azimuth kept");
    }
    free(st);
}

/* Headers with units as rig exports write them (issue 12): any order, other
 * columns ignored, azi optional; values converted by the units' exact
 * factors (1 ft = 0.3048 m). */
static void test_csv_units(void)
{
    char path[64];
    const char *text = "TVD[ft], MD [ft] ,Inc (deg),azi_rad,DLS[deg/100ft]\n0,0,0,0,0\n1000,1000,2.5,0.5,0.25\n"
                       "3000,3280.84,30,1,3\n";
    write_temp(text, strlen(text), path);
    ss_survey_station *st = NULL;
    size_t n = 0;
    ss_error err;
    int rc = ss_survey_read_csv(path, &st, &n, &err);
    remove(path);
    CHECK(rc == 0 && n == 3, "CSV with units: rc %d, %zu stations: %s", rc, n, rc ? err.message : "");
    if (rc == 0 && n == 3) {
        CHECK_CLOSE(st[1].md, 1000 * 0.3048, 1e-12, "md in ft");
        CHECK_CLOSE(st[2].md, 3280.84 * 0.3048, 1e-12, "md in ft");
        CHECK_CLOSE(st[1].inc, 2.5 * pi / 180.0, 1e-15, "inc in deg");
        CHECK_CLOSE(st[1].azi, 0.5, 1e-15, "azi in rad");
        CHECK_CLOSE(st[2].azi, 1.0, 1e-15, "azi in rad");
    }
    free(st);
    const char *plane = "md,inc\n0,0\n500,10\n";
    write_temp(plane, strlen(plane), path);
    rc = ss_survey_read_csv(path, &st, &n, &err);
    remove(path);
    CHECK(rc == 0 && n == 2 && st[1].md == 500.0 && st[1].azi == 0.0, "no azi: a well in one plane (rc %d)", rc);
    free(st);
}

/* A bad CSV: the status, *out NULL, one line naming the file and containing want. */
static void expect_bad_csv_n(const char *text, size_t len, int status, const char *want)
{
    char path[64];
    write_temp(text, len, path);
    ss_survey_station *st = (ss_survey_station *)&st;
    size_t n = 7;
    ss_error err;
    memset(&err, 0, sizeof err);
    int rc = ss_survey_read_csv(path, &st, &n, &err);
    remove(path);
    CHECK(rc == status && err.status == status && st == NULL && n == 0, "CSV '%s': rc %d", want, rc);
    CHECK(one_line(err.message) && strstr(err.message, path) && strstr(err.message, want), "CSV: '%s', want '%s'",
          err.message, want);
}

static void expect_bad_csv(const char *text, int status, const char *want)
{
    expect_bad_csv_n(text, strlen(text), status, want);
}

static void test_csv_bad(void)
{
    const char *h = "md_m,inc_deg,azi_deg\n";
    char text[256];
    expect_bad_csv("", SS_ERR_INPUT, "empty");
    expect_bad_csv("\n# only a comment\n  \n", SS_ERR_INPUT, "empty");
    expect_bad_csv("depth,inc,azi\n0,0,0\n", SS_ERR_INPUT, ":1: header 'depth,inc,azi': needs md and inc");
    expect_bad_csv("md_m,azi_deg\n0,0\n", SS_ERR_INPUT, ":1: header");
    expect_bad_csv("md_m,md[ft],inc_deg\n", SS_ERR_INPUT, ":1: header 'md_m,md[ft],inc_deg': two md columns");
    expect_bad_csv("md[kg],inc,azi\n0,0,0\n", SS_ERR_INPUT, ":1: column md[kg]: 'kg' is not a length (in m)");
    expect_bad_csv("md,inc[blorg],azi\n0,0,0\n", SS_ERR_INPUT, "unknown unit 'blorg'");
    expect_bad_csv(h, SS_ERR_INPUT, "no stations");
    snprintf(text, sizeof text, "%s0,0,0\n100,abc,0\n", h);
    expect_bad_csv(text, SS_ERR_INPUT, ":3: inc_deg = 'abc'");
    snprintf(text, sizeof text, "%s0,0,0\n\n100,5,nan\n", h);
    expect_bad_csv(text, SS_ERR_INPUT, ":4: azi_deg = 'nan'");
    snprintf(text, sizeof text, "%s0,0,0\n100,5\n", h);
    expect_bad_csv(text, SS_ERR_INPUT, ":3: 2 fields");
    snprintf(text, sizeof text, "%s0,0,0\n100,1,5,0\n", h);
    expect_bad_csv(text, SS_ERR_INPUT, ":3: 4 fields");
    snprintf(text, sizeof text, "%s0,0,0\n100,1,\n", h);
    expect_bad_csv(text, SS_ERR_INPUT, ":3: azi_deg = '': empty");
    snprintf(text, sizeof text, "%s0,0,0\n100,2,0\n100,3,0\n", h);
    expect_bad_csv(text, SS_ERR_INPUT, ":4: md = 100 m: must be greater than 100 on line 3");
    snprintf(text, sizeof text, "%s0,0,0\n100,190,0\n", h);
    expect_bad_csv(text, SS_ERR_INPUT, ":3: inc = 190 deg");
    snprintf(text, sizeof text, "%s-5,0,0\n", h);
    expect_bad_csv(text, SS_ERR_INPUT, ":2: md = -5 m");
    snprintf(text, sizeof text, "%s0,0,0\n100,1e999,0\n", h);
    expect_bad_csv(text, SS_ERR_INPUT, ":3: inc_deg = '1e999'");
    snprintf(text, sizeof text, "%s# tie\n100,0,0\n200,180,0\n", h);
    expect_bad_csv(text, SS_ERR_INPUT, ":4: survey.2.inc: points opposite");
    const char nul[] = "md_m,inc_deg,azi_deg\n0,0,0\n10,0\0,0\n";
    expect_bad_csv_n(nul, sizeof nul - 1, SS_ERR_INPUT, ":3: a NUL byte");
    expect_bad_csv("md_m,inc_deg,azi_deg\n0,0,0\n10,\xff\xfe,0\n", SS_ERR_INPUT, ":3: inc_deg = '\xff\xfe'");
    char *longline = malloc(2000);
    snprintf(longline, 2000, "%s%0900d,0,0\n", h, 1);
    expect_bad_csv(longline, SS_ERR_INPUT, ":2: line longer than");
    free(longline);

    ss_survey_station *st = NULL;
    size_t n = 3;
    ss_error err;
    int rc = ss_survey_read_csv("/nonexistent/folder/survey.csv", &st, &n, &err);
    CHECK(rc == SS_ERR_IO && err.status == SS_ERR_IO && st == NULL && n == 0 && one_line(err.message) &&
              strstr(err.message, "/nonexistent/folder/survey.csv"),
          "missing file: rc %d '%s'", rc, err.message);
}

int main(void)
{
    test_textbook_example();
    test_stations_against_hand_formulas();
    test_tangent_continuity();
    test_position_integrates_tangent();
    test_implied_surface_and_vertical();
    test_vertical_well();
    test_straight_hold();
    test_build_arc();
    test_3d_against_quadrature();
    test_bad_surveys();
    test_bad_soft_string_inputs();
    test_csv_good();
    test_csv_bad();
    test_csv_units();
    return check_report("test_well");
}
