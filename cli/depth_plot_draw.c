/*
 * Drawing the distributed string's depth pictures (depth_plot.h) with PLplot
 * through the plotting module's guarded page (plot_render_drawer):
 *   - profiles: torque and speed against measured depth (md increasing
 *     downwards), one curve per time in the figures' palette, its stuck
 *     stretches drawn again heavy, and a strip beside them with one column
 *     per time, black where the string is stuck;
 *   - time x depth: the speed in SPEED_LEVELS colours (pale yellow slow to
 *     purple fast, none near black) with its colour bar, stuck cells black.
 *     Cells are filled as runs of equal colour down each column, so a file
 *     holds one polygon per run, not per cell.
 * Part of the plotting module (stickslip-plot.so, plot_module.h).
 */
#include "depth_plot.h"

#include <math.h>
#include <plplot/plplot.h>
#include <stdio.h>
#include <stdlib.h>

#define STUCK_CAPTION "heavy: stuck (the node held by its contact friction)"

/* The next run of stuck nodes from *k on: its first node in *k and its last
 * in *e; 0 when there is none. */
static int stuck_run(const unsigned char *stuck, size_t n, size_t *k, size_t *e)
{
    while (*k < n && !stuck[*k])
        ++*k;
    if (*k >= n)
        return 0;
    *e = *k;
    while (*e + 1 < n && stuck[*e + 1])
        ++*e;
    return 1;
}

/* The page's text (title, case set) above the axes, the text scale put back. */
static void titles(const char *caption, const char *title, double text, double y1)
{
    plot_titles(caption, title, text, y1);
    plschr(0.0, text);
}

/* lo .. hi of v[0..n-1] with a margin, never empty. */
static void extent(const double *v, size_t n, double *lo, double *hi)
{
    *lo = INFINITY;
    *hi = -INFINITY;
    for (size_t i = 0; i < n; i++) {
        *lo = fmin(*lo, v[i]);
        *hi = fmax(*hi, v[i]);
    }
    if (!isfinite(*lo))
        *lo = *hi = 0.0;
    plot_widen(lo, hi, 0.05);
}

/* The axis labels in the pictures' units. */
static const char *md_label(int field) { return field ? "measured depth md [ft]" : "measured depth md [m]"; }
static const char *speed_label(int field) { return field ? "speed [rpm]" : "speed [rad/s]"; }

/* The sections' boundaries across the current window (x0 .. x1, md y0 at
 * the bottom .. y1 at the top), dashed, each section's name just below its
 * top at the left when named is set and the section is long enough to hold
 * it (3 % of the depth). */
static void section_marks(const depth_sections *sec, double x0, double x1, double y0, double y1, int named,
                          double text)
{
    plcol0(COL_STICK);
    plot_line_width(1.0);
    pllsty(2);
    for (size_t i = 0; i + 1 < sec->n; i++) {
        PLFLT lx[2] = {x0, x1}, ly[2] = {sec->bottom[i], sec->bottom[i]};
        plline(2, lx, ly);
    }
    pllsty(1);
    if (named) {
        plschr(0.0, 0.8 * text);
        for (size_t i = 0; i < sec->n; i++) {
            if (!(sec->bottom[i] - sec->top[i] > 0.03 * fabs(y0 - y1)))
                continue;
            plptex(x0 + 0.02 * (x1 - x0), sec->top[i] + 0.025 * (y0 - y1), 1.0, 0.0, 0.0, sec->name[i]);
        }
        plschr(0.0, text);
    }
    plcol0(COL_INK);
}

/* ---- profiles ---- */

typedef struct profile_page {
    const depth_profiles *d;
    double width_px, height_px;
} profile_page;

static PLINT profile_colour(size_t p) { return (PLINT)(COL_FIRST_CURVE + p % PLOT_PALETTE_SIZE); }

/* One panel: quantity q[p * nodes + k] of every profile against md, the
 * sections marked (named in the first). */
static int profile_panel(const profile_page *pg, const double *q, double vx0, double vx1, double vy0, double vy1,
                         const char *xlabel, int named, double text)
{
    const depth_profiles *d = pg->d;
    const size_t n = d->nodes;
    double x0, x1;
    extent(q, d->n * n, &x0, &x1);
    double y0 = d->md[n - 1], y1 = d->md[0]; /* md downwards */
    plvpor(vx0, vx1, vy0, vy1);
    plwind(x0, x1, y0, y1);
    plschr(0.0, text);
    plcol0(COL_GRID);
    plot_line_width(1.0);
    plbox("g", 0.0, 0, "g", 0.0, 0);
    double w = (vx1 - vx0) * pg->width_px, h = (vy1 - vy0) * pg->height_px;
    section_marks(&d->sections, x0, x1, y0, y1, named, text);
    int failed = 0;
    for (size_t p = 0; p < d->n; p++) {
        const double *x = q + p * n;
        plcol0(profile_colour(p));
        plot_line_width(1.5);
        failed |= plot_polyline(x, d->md, n, x0, x1, y0, y1, w, h);
        /* the stuck stretches once more, heavy */
        plot_line_width(5.0);
        const unsigned char *stuck = d->stuck + p * n;
        for (size_t k = 0, e; stuck_run(stuck, n, &k, &e); k = e + 1)
            failed |= plot_polyline(x + k, d->md + k, e - k + 1, x0, x1, y0, y1, w, h);
    }
    plot_line_width(1.0);
    plcol0(COL_INK);
    plbox("bcnst", 0.0, 0, "bcnstv", 0.0, 0);
    plmtex("b", 3.0, 0.5, 0.5, xlabel);
    plmtex("l", 5.0, 0.5, 0.5, md_label(d->field));
    return failed;
}

/* The strip: one column per profile, black where stuck, its colour on top. */
static void stuck_strip(const depth_profiles *d, double vx0, double vx1, double vy0, double vy1, double text)
{
    const size_t n = d->nodes;
    plvpor(vx0, vx1, vy0, vy1);
    plwind(0.0, (double)d->n, d->md[n - 1], d->md[0]);
    plcol0(COL_INK);
    for (size_t p = 0; p < d->n; p++) {
        const unsigned char *stuck = d->stuck + p * n;
        double c0 = (double)p + 0.15, c1 = (double)p + 0.85;
        for (size_t k = 0, e; stuck_run(stuck, n, &k, &e); k = e + 1) {
            /* from halfway to the node above to halfway to the node below */
            double top = k ? 0.5 * (d->md[k - 1] + d->md[k]) : d->md[0];
            double bottom = e + 1 < n ? 0.5 * (d->md[e] + d->md[e + 1]) : d->md[n - 1];
            PLFLT fx[4] = {c0, c1, c1, c0}, fy[4] = {top, top, bottom, bottom};
            plfill(4, fx, fy);
        }
        /* the profile's colour at the top of its column */
        plcol0(profile_colour(p));
        plot_line_width(6.0);
        double top = d->md[0] + 0.006 * (d->md[n - 1] - d->md[0]);
        PLFLT lx[2] = {c0, c1}, ly[2] = {top, top};
        plline(2, lx, ly);
        plot_line_width(1.0);
        plcol0(COL_INK);
    }
    plbox("bc", 0.0, 0, "bc", 0.0, 0);
    plschr(0.0, 0.9 * text);
    plmtex("b", 1.6, 0.5, 0.5, "stuck");
    plmtex("b", 2.8, 0.5, 0.5, "(black)");
    plschr(0.0, text);
}

static int draw_profiles(const void *ctx, double text, double width_px, double height_px)
{
    const depth_profiles *d = ctx;
    profile_page pg = {d, width_px, height_px};
    pladv(0);
    const double y0 = 0.11, y1 = 0.86;
    int failed = profile_panel(&pg, d->torque, 0.085, 0.39, y0, y1,
                               d->field ? "torque in the pipe above the node [kft#[0x00b7]lbf]"
                                        : "torque in the pipe above the node [N m]",
                               1, text);
    failed |= profile_panel(&pg, d->speed, 0.47, 0.775, y0, y1, speed_label(d->field), 0, text);
    stuck_strip(d, 0.79, 0.79 + 0.012 * (double)(d->n + 1), y0, y1, text);
    titles("Depth profiles of the distributed string", d->title, text, y1);
    /* legend: the times, then what heavy means */
    PLINT opt[DEPTH_MAX_PROFILES + 1], text_col[DEPTH_MAX_PROFILES + 1], line_col[DEPTH_MAX_PROFILES + 1],
        line_sty[DEPTH_MAX_PROFILES + 1];
    PLFLT line_w[DEPTH_MAX_PROFILES + 1];
    char labels[DEPTH_MAX_PROFILES][48];
    const char *names[DEPTH_MAX_PROFILES + 1];
    PLINT n = 0;
    for (size_t p = 0; p < d->n; p++, n++) {
        snprintf(labels[p], sizeof labels[p], "t = %.6g s", d->t[p]);
        opt[n] = PL_LEGEND_LINE;
        text_col[n] = COL_INK;
        line_col[n] = profile_colour(p);
        line_sty[n] = 1;
        line_w[n] = 1.5;
        names[n] = labels[p];
    }
    opt[n] = PL_LEGEND_LINE;
    text_col[n] = COL_INK;
    line_col[n] = COL_INK;
    line_sty[n] = 1;
    line_w[n] = 5.0;
    names[n++] = "stuck";
    plvpor(0.86, 0.995, y0, y1);
    plwind(0.0, 1.0, 0.0, 1.0);
    PLFLT lw, lh;
    pllegend(&lw, &lh, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX,
             PL_POSITION_LEFT | PL_POSITION_TOP | PL_POSITION_INSIDE, 0.0, 0.0, 0.25, COL_BACKGROUND, COL_INK, 1, n, 1,
             n, opt, 1.0, 0.9 * text, 2.2, 0.0, text_col, names, NULL, NULL, NULL, NULL, line_col, line_sty, line_w,
             NULL, NULL, NULL, NULL);
    return failed ? -1 : 0;
}

int depth_profiles_render(const depth_profiles *d, plot_format fmt, const char *path)
{
    plot_drawer dr = {1200.0, 800.0, draw_profiles, d};
    return plot_render_drawer(&dr, fmt, path);
}

/* ---- time x depth ---- */

#define SPEED_LEVELS 48

/* The colour level of a speed, 0 .. SPEED_LEVELS - 1. */
static int speed_level(double v, double lo, double hi)
{
    double u = (v - lo) / (hi - lo);
    int k = (int)floor(u * SPEED_LEVELS);
    return k < 0 ? 0 : k >= SPEED_LEVELS ? SPEED_LEVELS - 1 : k;
}

static int draw_depth_time(const void *ctx, double text, double width_px, double height_px)
{
    (void)width_px;
    (void)height_px;
    const depth_time *d = ctx;
    const int gx = d->filled, gy = d->gy;
    const size_t cells = (size_t)gx * (size_t)gy;
    double lo = 0.0, hi = -INFINITY; /* the speeds of the cells not stuck; 0 always in range */
    for (size_t c = 0; c < cells; c++)
        if (!d->stuck[c]) {
            lo = fmin(lo, d->speed[c]);
            hi = fmax(hi, d->speed[c]);
        }
    if (!(hi > lo))
        hi = lo + 1.0;
    /* pale yellow (slow) -> green -> blue -> purple (fast): no colour near black */
    static const PLFLT pos[4] = {0.0, 0.35, 0.7, 1.0}, r[4] = {1.0, 0.42, 0.13, 0.36}, g[4] = {0.97, 0.78, 0.47, 0.15},
                       b[4] = {0.72, 0.42, 0.85, 0.6};
    plscmap1n(SPEED_LEVELS);
    plscmap1l(1, 4, pos, r, g, b, NULL);
    /* cell corners: halfway between the columns' times and the rows' depths */
    PLFLT *xc = malloc(((size_t)gx + 1) * sizeof *xc), *yc = malloc(((size_t)gy + 1) * sizeof *yc);
    if (!xc || !yc) {
        free(xc);
        free(yc);
        return -1;
    }
    xc[0] = d->t[0];
    xc[gx] = d->t[gx - 1];
    for (int i = 1; i < gx; i++)
        xc[i] = 0.5 * (d->t[i - 1] + d->t[i]);
    yc[0] = d->md[0];
    yc[gy] = d->md[gy - 1];
    for (int j = 1; j < gy; j++)
        yc[j] = 0.5 * (d->md[j - 1] + d->md[j]);
    pladv(0);
    const double vx0 = 0.09, vx1 = 0.80, vy0 = 0.11, vy1 = 0.84;
    plvpor(vx0, vx1, vy0, vy1);
    double t1 = xc[gx] > xc[0] ? xc[gx] : xc[0] + 1.0;
    plwind(xc[0], t1, yc[gy], yc[0]); /* md downwards */
    plschr(0.0, text);
    /* runs of one colour down each column (stuck: level -1, black) */
    for (int i = 0; i < gx; i++) {
        const double *v = d->speed + (size_t)i * (size_t)gy;
        const unsigned char *st = d->stuck + (size_t)i * (size_t)gy;
        for (int j = 0; j < gy;) {
            int level = st[j] ? -1 : speed_level(v[j], lo, hi), e = j;
            while (e + 1 < gy && (st[e + 1] ? -1 : speed_level(v[e + 1], lo, hi)) == level)
                e++;
            if (level < 0)
                plcol0(COL_INK);
            else
                plcol1(((double)level + 0.5) / SPEED_LEVELS);
            PLFLT fx[4] = {xc[i], xc[i + 1], xc[i + 1], xc[i]}, fy[4] = {yc[j], yc[j], yc[e + 1], yc[e + 1]};
            plfill(4, fx, fy);
            j = e + 1;
        }
    }
    const double md_bottom = yc[gy], md_top = yc[0];
    free(yc);
    section_marks(&d->sections, xc[0], t1, md_bottom, md_top, 1, text);
    free(xc);
    plcol0(COL_INK);
    plot_line_width(1.0);
    plbox("bcnst", 0.0, 0, "bcnstv", 0.0, 0);
    plmtex("b", 3.0, 0.5, 0.5, "time t [s]");
    plmtex("l", 5.0, 0.5, 0.5, md_label(d->field));
    char sampled[200];
    snprintf(sampled, sizeof sampled, "black: stuck; %d of %zu nodes, every %ld%s sample (%d columns)", gy, d->nodes,
             d->sample_every, d->sample_every == 1 ? "" : d->sample_every == 2 ? "nd" : d->sample_every == 3 ? "rd" : "th",
             gx);
    plschr(0.0, 0.85 * text);
    plmtex("t", 1.0, 0.5, 0.5, sampled);
    titles("Speed of the distributed string over time and depth", d->title, text, vy1 + 0.04);
    plvpor(vx0, vx1, vy0, vy1);
    plwind(0.0, 1.0, 0.0, 1.0);
    plot_colorbar(speed_label(d->field), lo, hi);
    return 0;
}

int depth_time_render(const depth_time *d, plot_format fmt, const char *path)
{
    plot_drawer dr = {1100.0, 720.0, draw_depth_time, d};
    return plot_render_drawer(&dr, fmt, path);
}
