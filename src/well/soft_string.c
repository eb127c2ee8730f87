/*
 * The soft-string normal force (soft_string.h; Johancsik, Friesen & Dawson,
 * JPT 1984, in vector form): the axial force T from the bit up in closed
 * form (w times the rise in true vertical depth, section by section), and
 * the contact force n(s) = |T dt/ds + w (e_down - (e_down . t) t)|
 * integrated over each cell, cut at the survey stations and section joints,
 * by adaptive Gauss-Legendre quadrature (10 points, bisected until the
 * halves agree with the whole).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "core/error.h"
#include "stickslip/well/soft_string.h"
#include "well/survey_impl.h"

static const double pi = 3.14159265358979323846;

#define GL_POINTS 10
#define MAX_DEPTH 60

/* Gauss-Legendre nodes and weights on [-1, 1], by Newton on P_n. */
typedef struct gauss_rule {
    double x[GL_POINTS], w[GL_POINTS];
} gauss_rule;

static void gauss_rule_make(gauss_rule *g)
{
    const int n = GL_POINTS;
    for (int i = 0; i < n; i++) {
        double x = cos(pi * (i + 0.75) / (n + 0.5)), dp = 1.0;
        for (int it = 0; it < 100; it++) {
            double p0 = 1.0, p1 = x;
            for (int k = 2; k <= n; k++) {
                double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
                p0 = p1;
                p1 = p2;
            }
            dp = n * (x * p1 - p0) / (x * x - 1.0);
            double dx = p1 / dp;
            x -= dx;
            if (fabs(dx) < 1e-16)
                break;
        }
        g->x[i] = x;
        g->w[i] = 2.0 / ((1.0 - x * x) * dp * dp);
    }
}

/* One piece: a part of one cell on one arc of the path in one section. */
typedef struct piece {
    const ss_survey_arc *arc;
    double w;        /* buoyed weight per metre of the section, N/m */
    double t_bottom; /* T at the section's bottom, N */
    double z_bottom; /* tvd of the section's bottom, m */
} piece;

static double piece_tension(const piece *p, double s)
{
    double r[3];
    ss_survey_arc_position(p->arc, s, r);
    return p->t_bottom + p->w * (p->z_bottom - r[2]);
}

/* n(s), and in *scale the size |T| |dt/ds| + |w| of its terms. */
static double piece_normal(const piece *p, double s, double *scale)
{
    double t[3], dt[3];
    ss_survey_arc_tangent(p->arc, s, t);
    ss_survey_arc_bend(p->arc, s, dt);
    double tension = piece_tension(p, s);
    double a[3];
    for (int k = 0; k < 3; k++)
        a[k] = tension * dt[k] - p->w * t[2] * t[k];
    a[2] += p->w;
    *scale = fabs(tension) * sqrt(dt[0] * dt[0] + dt[1] * dt[1] + dt[2] * dt[2]) + fabs(p->w);
    return sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
}

static double gauss(const gauss_rule *g, const piece *p, double a, double b, double *scale)
{
    double mid = 0.5 * (a + b), half = 0.5 * (b - a), sum = 0.0, ssum = 0.0;
    for (int i = 0; i < GL_POINTS; i++) {
        double sc;
        sum += g->w[i] * piece_normal(p, mid + half * g->x[i], &sc);
        ssum += g->w[i] * sc;
    }
    if (scale)
        *scale = ssum * half;
    return sum * half;
}

/* Integral over [a, b] given the rule's value there; tol for this interval. */
static double adapt(const gauss_rule *g, const piece *p, double a, double b, double whole, double tol, int depth)
{
    double mid = 0.5 * (a + b);
    double left = gauss(g, p, a, mid, NULL), right = gauss(g, p, mid, b, NULL);
    if (fabs(left + right - whole) <= tol || depth >= MAX_DEPTH || !(mid > a && mid < b))
        return left + right;
    return adapt(g, p, a, mid, left, 0.5 * tol, depth + 1) + adapt(g, p, mid, b, right, 0.5 * tol, depth + 1);
}

static double piece_integral(const gauss_rule *g, const piece *p, double a, double b)
{
    if (!(b > a))
        return 0.0;
    double scale;
    double whole = gauss(g, p, a, b, &scale);
    if (scale == 0.0)
        return whole;
    return adapt(g, p, a, b, whole, 1e-13 * scale, 0);
}

static int check_section(const ss_section *s, size_t i, ss_error *err)
{
    char key[64];
    const char *name = NULL;
    double v = 0.0;
    if (!(isfinite(s->length) && s->length > 0.0))
        name = "length", v = s->length;
    else if (!(isfinite(s->od) && s->od > 0.0))
        name = "od", v = s->od;
    else if (!(isfinite(s->density) && s->density > 0.0))
        name = "density", v = s->density;
    if (name) {
        snprintf(key, sizeof key, "section.%zu.%s", i + 1, name);
        return ss_error_set(err, SS_ERR_INPUT, key, "%s = %g: must be a finite number > 0 (%s)", key, v,
                            name[0] == 'd' ? "kg/m^3" : "m");
    }
    if (!(isfinite(s->id) && s->id >= 0.0 && s->id < s->od)) {
        snprintf(key, sizeof key, "section.%zu.id", i + 1);
        return ss_error_set(err, SS_ERR_INPUT, key, "%s = %g: must be >= 0 and below od = %g (m)", key, s->id, s->od);
    }
    return SS_OK;
}

static int check_inputs(const ss_section *sections, size_t n_sections, double mud_density, double gravity,
                        double bit_tension, const double *md_edges, size_t n_cells, const double *normal,
                        double length, ss_error *err)
{
    if (!(isfinite(mud_density) && mud_density >= 0.0))
        return ss_error_set(err, SS_ERR_INPUT, "mud_density", "mud_density = %g: must be a finite number >= 0 (kg/m^3)",
                            mud_density);
    if (!(isfinite(gravity) && gravity >= 0.0))
        return ss_error_set(err, SS_ERR_INPUT, "gravity", "gravity = %g: must be a finite number >= 0 (m/s^2)", gravity);
    if (!isfinite(bit_tension))
        return ss_error_set(err, SS_ERR_INPUT, "bit_tension",
                            "bit_tension = %g: must be a finite number (N, tension positive, -WOB on bottom)",
                            bit_tension);
    if (!(isfinite(length) && length > 0.0))
        return ss_error_set(err, SS_ERR_INPUT, "section", "string length %g m (%zu sections): must be finite and > 0",
                            length, n_sections);
    if (n_cells == 0 || !md_edges || !normal)
        return ss_error_set(err, SS_ERR_INPUT, "md_edges", "md_edges: need n_cells >= 1 (got %zu) and the arrays",
                            n_cells);
    if (md_edges[0] != 0.0)
        return ss_error_set(err, SS_ERR_INPUT, "md_edges.0", "md_edges.0 = %g: must be 0 (the string's top)",
                            md_edges[0]);
    char key[64];
    for (size_t k = 1; k <= n_cells; k++) {
        if (!(isfinite(md_edges[k]) && md_edges[k] > md_edges[k - 1])) {
            snprintf(key, sizeof key, "md_edges.%zu", k);
            return ss_error_set(err, SS_ERR_INPUT, key, "%s = %g: must be finite and above md_edges.%zu = %g (m)", key,
                                md_edges[k], k - 1, md_edges[k - 1]);
        }
    }
    if (!(fabs(md_edges[n_cells] - length) <= 1e-9 * length)) {
        snprintf(key, sizeof key, "md_edges.%zu", n_cells);
        return ss_error_set(err, SS_ERR_INPUT, key, "%s = %.17g: must be the string's length %.17g (m), the bit", key,
                            md_edges[n_cells], length);
    }
    (void)sections;
    return SS_OK;
}

/* Index of the arc holding md in arcs[0 .. count - 1] (the last one open-ended). */
static size_t arc_find(const ss_survey_arc *arcs, size_t count, double md)
{
    size_t lo = 0, hi = count - 1;
    if (arcs[hi].md0 <= md)
        return hi;
    while (hi - lo > 1) {
        size_t mid = lo + (hi - lo) / 2;
        if (arcs[mid].md0 <= md)
            lo = mid;
        else
            hi = mid;
    }
    return lo;
}

static double tvd_at(const ss_survey_arc *arcs, size_t count, double md)
{
    double r[3];
    ss_survey_arc_position(&arcs[arc_find(arcs, count, md)], md, r);
    return r[2];
}

int ss_soft_string_normal(const ss_section *sections, size_t n_sections, const ss_survey_station *st, size_t n_st,
                          double mud_density, double gravity, double bit_tension, const double *md_edges,
                          size_t n_cells, double *normal, double *tension, ss_error *err)
{
    if (n_sections == 0 || !sections)
        return ss_error_set(err, SS_ERR_INPUT, "section.1", "no string sections");
    double length = 0.0;
    for (size_t i = 0; i < n_sections; i++) {
        int rc = check_section(&sections[i], i, err);
        if (rc)
            return rc;
        length += sections[i].length;
    }
    int rc = check_inputs(sections, n_sections, mud_density, gravity, bit_tension, md_edges, n_cells, normal, length,
                          err);
    if (rc)
        return rc;
    rc = ss_survey_check(st, n_st, length, err);
    if (rc)
        return rc;

    /* The path as arcs, the last one the straight tail; a vertical well is one tail. */
    static const ss_survey_station vertical = {0.0, 0.0, 0.0};
    if (n_st == 0) {
        st = &vertical;
        n_st = 1;
    }
    size_t count = ss_survey_station_count(st, n_st);
    ss_survey_arc *arcs = malloc(count * sizeof *arcs);
    /* Per section: buoyed weight, bottom md, tvd and tension there. */
    double *sec = malloc(4 * n_sections * sizeof *sec);
    if (!arcs || !sec) {
        free(arcs);
        free(sec);
        return ss_error_set(err, SS_ERR_NOMEM, "", "out of memory for %zu survey arcs and %zu sections", count,
                            n_sections);
    }
    double r[3] = {0.0, 0.0, 0.0};
    for (size_t i = 0; i < count; i++) {
        ss_survey_arc_make(st, n_st, i, r, &arcs[i]);
        if (i + 1 < count)
            ss_survey_arc_position(&arcs[i], arcs[i].md1, r);
    }
    double *w = sec, *md_bottom = sec + n_sections, *z_bottom = sec + 2 * n_sections, *t_bottom = sec + 3 * n_sections;
    double md = 0.0;
    for (size_t i = 0; i < n_sections; i++) {
        const ss_section *s = &sections[i];
        w[i] = (s->density - mud_density) * gravity * 0.25 * pi * (s->od * s->od - s->id * s->id);
        md += s->length;
        md_bottom[i] = i + 1 == n_sections ? length : md;
        z_bottom[i] = tvd_at(arcs, count, md_bottom[i]);
    }
    t_bottom[n_sections - 1] = bit_tension;
    for (size_t i = n_sections - 1; i > 0; i--)
        t_bottom[i - 1] = t_bottom[i] + w[i] * (z_bottom[i] - z_bottom[i - 1]);

    gauss_rule g;
    gauss_rule_make(&g);
    size_t a = 0, j = 0;
    for (size_t k = 0; k < n_cells; k++) {
        double lo = md_edges[k], hi = k + 1 == n_cells ? length : md_edges[k + 1], sum = 0.0;
        while (lo < hi) {
            while (a + 1 < count && arcs[a].md1 <= lo)
                a++;
            while (j + 1 < n_sections && md_bottom[j] <= lo)
                j++;
            double end = hi;
            if (arcs[a].md1 < end)
                end = arcs[a].md1;
            if (md_bottom[j] < end)
                end = md_bottom[j];
            piece p = {&arcs[a], w[j], t_bottom[j], z_bottom[j]};
            sum += piece_integral(&g, &p, lo, end);
            lo = end;
        }
        normal[k] = sum;
    }
    if (tension) {
        a = 0;
        j = 0;
        for (size_t k = 0; k <= n_cells; k++) {
            double s = k == n_cells ? length : md_edges[k];
            while (a + 1 < count && arcs[a].md1 <= s)
                a++;
            while (j + 1 < n_sections && md_bottom[j] < s)
                j++;
            piece p = {&arcs[a], w[j], t_bottom[j], z_bottom[j]};
            tension[k] = k == n_cells ? bit_tension : piece_tension(&p, s);
        }
    }
    free(arcs);
    free(sec);
    return SS_OK;
}
