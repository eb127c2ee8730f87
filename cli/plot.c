/*
 * Drawing the figures with PLplot (plot.h): each of the paper's Figs. 2-6 on
 * its own page (1000 x 700), every curve overlaid in the paper's colours with
 * a legend beside the axes, or the five as panels of one summary sheet. SVG
 * comes from PLplot's own "svg" device (byte-reproducible, text kept as
 * text), PNG and PDF from the cairo devices. Curves are thinned in device
 * space (Douglas-Peucker, a tenth of a pixel) before drawing: the picture is
 * the same, the files are small. PLplot is handled so that it can never stop
 * the program: the device is checked to exist before plsdev (an unknown one
 * would make plinit show its menu and read stdin), the output file is set
 * before plinit (else it prompts), its error messages go to a buffer
 * (plsError) and its fatal errors, which would call exit(), jump back here
 * (plsexit) and become one "stickslip: " error line. This file is part of the
 * plotting module (stickslip-plot.so, plot_module.h), loaded only when a
 * figure is drawn.
 */
#define _POSIX_C_SOURCE 200809L
#include "plot.h"

#include <math.h>
#include <plplot.h>
#include <errno.h>
#include <setjmp.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "output.h"

/* ---- captions and labels (the names are in plot_names.c) ---- */

/* The unit an axis is drawn in: rig speeds are in rpm in either system. */
typedef enum unit_kind { U_TIME, U_ANGLE, U_SPEED, U_TORQUE, U_RPM } unit_kind;

typedef struct axis_text {
    const char *quantity; /* on a page of its own: "quantity symbol [unit]" */
    const char *symbol;   /* on a panel of a sheet: "symbol [unit]" */
    unit_kind unit;
} axis_text;

typedef struct figure_info {
    const char *caption; /* the page's title */
    const char *panel;   /* the panel's title on a sheet */
    axis_text x, y;
} figure_info;

#define THETA_BR "#gh#dBr#u"
#define OMEGA_BR "#gh#[0x0307]#dBr#u"
#define MINUS " #[0x2212] "
#define THETA_REL "#gh#dbit#u" MINUS "#gh#dtop#u"
#define OMEGA_REL "#gw#dbit#u" MINUS "#gw#dtop#u"
#define TIME_AXIS {"time", "t", U_TIME}
#define NO_AXIS {"", "", U_TIME}

/* The pendulum (the seed's model): the bit relative to the rotary table,
 * in the paper's symbols. The summary's caption names the paper only on
 * the paper's own case (see caption()). */
static const figure_info pendulum_figures[PLOT_N_FIGURES] = {
    {"Angular displacement of the bit relative to the rotary table", "relative angular displacement", TIME_AXIS,
     {"relative angular displacement", THETA_BR, U_ANGLE}},
    {"Driving torque from the drill string to the bit", "driving torque", TIME_AXIS,
     {"driving torque", "K(#gft" MINUS "#gh#dB#u)", U_TORQUE}},
    {"Frictional torque on the bit", "frictional torque on the bit", TIME_AXIS,
     {"frictional torque", "T#df#u", U_TORQUE}},
    {"Relative angular velocity of the bit", "relative angular velocity", TIME_AXIS,
     {"relative angular velocity", OMEGA_BR, U_SPEED}},
    {"Phase trajectory of the relative motion of the bit", "phase trajectory",
     {"relative angular displacement", THETA_BR, U_ANGLE}, {"relative angular velocity", OMEGA_BR, U_SPEED}},
    {"Torsional stick-slip of the bit relative to the rotary table", "", NO_AXIS, NO_AXIS},
    {"Torque in the string at the rotary table", "surface torque", TIME_AXIS,
     {"surface torque", "K(#gft" MINUS "#gh#dB#u)", U_TORQUE}},
    {"Speed of the rotary table", "rotary table speed", TIME_AXIS, {"rotary table speed", "#gf", U_RPM}},
    {"Speed of the bit", "bit speed", TIME_AXIS, {"bit speed", "#gh#[0x0307]#dB#u", U_RPM}},
    {"What the rig sees: surface torque, rotary table speed and bit speed", "", NO_AXIS, NO_AXIS},
};

/* The lumped and distributed strings: the bit relative to the top drive
 * (theta_bit - theta_top = minus the twist), the torque on the bit the last
 * element's (or the pipe's just above it). */
static const figure_info string_figures[PLOT_N_FIGURES] = {
    {"Angle of the bit relative to the top drive", "bit angle relative to the top drive", TIME_AXIS,
     {"bit angle relative to the top drive", THETA_REL, U_ANGLE}},
    {"Torque from the drill string to the bit", "torque on the bit", TIME_AXIS,
     {"torque of the string on the bit", "T#dbit#u", U_TORQUE}},
    {"Frictional torque on the bit", "frictional torque on the bit", TIME_AXIS,
     {"frictional torque", "T#df#u", U_TORQUE}},
    {"Speed of the bit relative to the top drive", "bit speed relative to the top drive", TIME_AXIS,
     {"bit speed relative to the top drive", OMEGA_REL, U_SPEED}},
    {"Phase trajectory of the bit relative to the top drive", "phase trajectory",
     {"bit angle relative to the top drive", THETA_REL, U_ANGLE},
     {"bit speed relative to the top drive", OMEGA_REL, U_SPEED}},
    {"Torsional stick-slip of the bit relative to the top drive", "", NO_AXIS, NO_AXIS},
    {"Torque at the top of the string", "surface torque", TIME_AXIS, {"surface torque", "T#dsurf#u", U_TORQUE}},
    {"Speed of the top drive", "top-drive speed", TIME_AXIS, {"top-drive speed", "#gw#dtop#u", U_RPM}},
    {"Speed of the bit", "bit speed", TIME_AXIS, {"bit speed", "#gw#dbit#u", U_RPM}},
    {"What the rig sees: surface torque, top-drive speed and bit speed", "", NO_AXIS, NO_AXIS},
};

static const figure_info *figure_of(const plot_set *set, plot_figure f)
{
    return set->lumped ? &string_figures[f] : &pendulum_figures[f];
}

/* The page's title: on the paper's own case the summary names the paper. */
static const char *caption(const plot_set *set, plot_figure f)
{
    if (set->paper && f == PLOT_SUMMARY)
        return "Torsional stick-slip of the bit: the quantities of Figs. 2-6 (Tang et al. 2015)";
    return figure_of(set, f)->caption;
}

/* A panel's title: the paper's figure number first on its own case. */
static void panel_title(const plot_set *set, plot_figure f, char *out, size_t size)
{
    if (set->paper && f <= PLOT_PHASE)
        snprintf(out, size, "Fig. %d  %s", (int)f + 2, figure_of(set, f)->panel);
    else
        snprintf(out, size, "%s", figure_of(set, f)->panel);
}

static const double pi = 3.14159265358979323846;
#define KFT_LBF 1355.8179483314004 /* N m: 1000 x 0.3048 m x 0.45359237 kg x 9.80665 m/s^2 */

/* The unit's name (PLplot text) and the factor from the curve's SI value. */
static const char *unit_name(const plot_set *set, unit_kind u)
{
    switch (u) {
    case U_TIME: return "s";
    case U_ANGLE: return "rad";
    case U_SPEED: return set->field ? "rpm" : "rad/s";
    case U_TORQUE: return set->field ? "kft#[0x00b7]lbf" : "N m";
    default: return "rpm";
    }
}

static double unit_scale(const plot_set *set, unit_kind u)
{
    if (u == U_RPM || (u == U_SPEED && set->field))
        return 60.0 / (2.0 * pi);
    if (u == U_TORQUE && set->field)
        return 1.0 / KFT_LBF;
    return 1.0;
}

/* An axis label: "quantity symbol [unit]" on a page, "symbol [unit]" on a panel. */
static void axis_label(const plot_set *set, const axis_text *a, int panel, char *out, size_t size)
{
    if (panel)
        snprintf(out, size, "%s [%s]", a->symbol, unit_name(set, a->unit));
    else
        snprintf(out, size, "%s %s [%s]", a->quantity, a->symbol, unit_name(set, a->unit));
}

/* The stick line's name in Fig. 6: the paper's, or the bit at rest. */
static const char *stick_label(const plot_set *set)
{
    return set->lumped ? "stick: #gw#dbit#u = 0" : "stick: " OMEGA_BR " = #[0x2212]#gf";
}

static const char *const format_devices[PLOT_N_FORMATS] = {"svg", "pngcairo", "pdfcairo"};

/* ---- colours (cmap0 indices) ---- */


/* The paper's order (blue 0.85, brown 0.80, green 0.75, black 0.70, red
 * 0.65), then more distinct colours; other sets cycle through them. */
static const unsigned char palette[][3] = {
    {31, 90, 200}, {140, 81, 25}, {30, 140, 50}, {0, 0, 0},     {215, 30, 30},
    {235, 130, 0}, {125, 60, 165}, {0, 150, 155}, {205, 50, 150}, {120, 120, 120},
};
#define PALETTE_SIZE (sizeof palette / sizeof palette[0])
_Static_assert(PALETTE_SIZE == PLOT_PALETTE_SIZE, "plot.h's palette size");

static PLINT curve_colour(size_t i) { return (PLINT)(COL_FIRST_CURVE + i % PALETTE_SIZE); }

static void set_colours(void)
{
    plscmap0n((PLINT)(COL_FIRST_CURVE + PALETTE_SIZE));
    plscol0(COL_BACKGROUND, 255, 255, 255);
    plscol0(COL_INK, 0, 0, 0);
    plscol0(COL_GRID, 225, 225, 225);
    plscol0(COL_STICK, 90, 90, 90);
    for (size_t i = 0; i < PALETTE_SIZE; i++)
        plscol0(curve_colour(i), palette[i][0], palette[i][1], palette[i][2]);
}

/* ---- data ---- */

/* The x and y columns of figure f, and the factors into their units. */
static void columns(const plot_set *set, const plot_curve *c, plot_figure f, const double **x, const double **y,
                    double *xs, double *ys)
{
    const figure_info *fi = figure_of(set, f);
    *x = f == PLOT_PHASE ? c->theta : c->t;
    switch (f) {
    case PLOT_DISPLACEMENT: *y = c->theta; break;
    case PLOT_TORQUE: *y = c->drive; break;
    case PLOT_FRICTION: *y = c->friction; break;
    case PLOT_SURFACE_TORQUE: *y = c->surface; break;
    case PLOT_DRIVE_SPEED: *y = c->drive_speed; break;
    case PLOT_BIT_SPEED: *y = c->bit_speed; break;
    default: *y = c->omega; break;
    }
    *xs = unit_scale(set, fi->x.unit);
    *ys = unit_scale(set, fi->y.unit);
}

typedef struct range {
    double x0, x1, y0, y1;
} range;

void plot_widen(double *lo, double *hi, double margin)
{
    /* a flat curve (a constant table speed up to rounding) gets a range of
     * its own: PLplot would otherwise tick a span of 1e-13 */
    if (!(*hi - *lo > 1e-9 * fmax(fabs(*lo), fabs(*hi)))) {
        *lo = *hi = 0.5 * (*lo + *hi);
        double d = fabs(*lo) > 0.0 ? 0.05 * fabs(*lo) : 1.0;
        *lo -= d;
        *hi += d;
        return;
    }
    double d = margin * (*hi - *lo);
    *lo -= d;
    *hi += d;
}

/* The data's extent with a margin (none along time: it runs edge to edge). */
static range data_range(const plot_set *set, plot_figure f)
{
    range r = {INFINITY, -INFINITY, INFINITY, -INFINITY};
    double stick = INFINITY; /* the lowest stick line, Fig. 6 */
    for (size_t k = 0; k < set->n; k++) {
        const double *x, *y;
        double xs, ys;
        columns(set, &set->curves[k], f, &x, &y, &xs, &ys);
        const double *sp = f == PLOT_DRIVE_SPEED ? set->curves[k].set_point : NULL;
        for (size_t i = 0; i < set->curves[k].n; i++) {
            r.x0 = fmin(r.x0, xs * x[i]);
            r.x1 = fmax(r.x1, xs * x[i]);
            r.y0 = fmin(r.y0, ys * y[i]);
            r.y1 = fmax(r.y1, ys * y[i]);
            if (sp && isfinite(sp[i])) { /* the set point, drawn beside */
                r.y0 = fmin(r.y0, ys * sp[i]);
                r.y1 = fmax(r.y1, ys * sp[i]);
            }
        }
        if (f == PLOT_PHASE && isfinite(set->curves[k].table_speed)) {
            stick = fmin(stick, -ys * set->curves[k].table_speed);
            r.y1 = fmax(r.y1, -ys * set->curves[k].table_speed);
        }
    }
    if (!isfinite(r.x0)) {
        r.x0 = r.y0 = 0.0;
        r.x1 = r.y1 = 1.0;
    }
    plot_widen(&r.x0, &r.x1, f == PLOT_PHASE ? 0.04 : 0.0);
    r.y0 = fmin(r.y0, stick);
    plot_widen(&r.y0, &r.y1, 0.06);
    if (isfinite(stick)) /* room under the stick line for its name */
        r.y0 = fmin(r.y0, stick - 0.15 * (r.y1 - r.y0));
    return r;
}

/* Douglas-Peucker on (u, v) = device pixels: marks in keep[] the points a
 * polyline needs so that none left out is farther than tol from it. An
 * explicit stack, so that a million points cannot overflow the C stack. */
static void simplify(const double *u, const double *v, size_t n, double tol, unsigned char *keep, size_t *stack)
{
    memset(keep, 0, n);
    if (n == 0)
        return;
    keep[0] = keep[n - 1] = 1;
    size_t top = 0;
    stack[top++] = 0;
    stack[top++] = n - 1;
    while (top) {
        size_t b = stack[--top], a = stack[--top];
        if (b <= a + 1)
            continue;
        double dx = u[b] - u[a], dy = v[b] - v[a], len = hypot(dx, dy), worst = -1.0;
        size_t at = a;
        for (size_t i = a + 1; i < b; i++) {
            double d = len > 0.0 ? fabs(dy * (u[i] - u[a]) - dx * (v[i] - v[a])) / len
                                 : hypot(u[i] - u[a], v[i] - v[a]);
            if (d > worst) {
                worst = d;
                at = i;
            }
        }
        if (worst > tol) {
            keep[at] = 1;
            stack[top++] = a;
            stack[top++] = at;
            stack[top++] = at;
            stack[top++] = b;
        }
    }
}

/* ---- drawing ---- */

typedef struct page {
    double width_px, height_px; /* the device's size */
    double text;                /* character height scale: ~16 px digits */
    int failed;                 /* out of memory while thinning */
} page;

void plot_colorbar(const char *label, double lo, double hi)
{
    PLFLT cw, ch;
    PLINT label_opts[1] = {PL_COLORBAR_LABEL_RIGHT};
    const char *labels[1] = {label};
    const char *axis_opts[1] = {"bcvtm"};
    PLFLT ticks[1] = {0.0};
    PLINT sub_ticks[1] = {0};
    PLINT n_values[1] = {2};
    PLFLT span[2] = {lo, hi};
    const PLFLT *values[1] = {span};
    plcolorbar(&cw, &ch, PL_COLORBAR_IMAGE, PL_POSITION_RIGHT | PL_POSITION_OUTSIDE | PL_POSITION_VIEWPORT, 0.03, 0.0,
               0.04, 1.0, 0, COL_INK, 0, 0.0, 0.0, 0, 0.0, 1, label_opts, labels, 1, axis_opts, ticks, sub_ticks,
               n_values, values);
}

int plot_polyline(const double *x, const double *y, size_t n, double x0, double x1, double y0, double y1, double w,
                  double h)
{
    double *u = malloc(n * sizeof *u), *v = malloc(n * sizeof *v);
    unsigned char *keep = malloc(n ? n : 1);
    size_t *stack = malloc(2 * (n ? n : 1) * sizeof *stack);
    int failed = 0;
    if (!u || !v || !keep || !stack) {
        failed = -1;
    } else {
        for (size_t i = 0; i < n; i++) {
            u[i] = (x[i] - x0) / (x1 - x0) * w;
            v[i] = (y[i] - y0) / (y1 - y0) * h;
        }
        simplify(u, v, n, 0.1, keep, stack);
        size_t m = 0;
        for (size_t i = 0; i < n; i++)
            if (keep[i]) {
                u[m] = x[i];
                v[m] = y[i];
                m++;
            }
        if (m == 1)
            plpoin(1, u, v, 1);
        else if (m > 1)
            plline((PLINT)m, u, v);
    }
    free(u);
    free(v);
    free(keep);
    free(stack);
    return failed;
}

int plot_polyline_gaps(const double *x, const double *y, size_t n, double x0, double x1, double y0, double y1,
                       double w, double h)
{
    double *bx = malloc((n ? n : 1) * sizeof *bx), *by = malloc((n ? n : 1) * sizeof *by);
    int failed = !bx || !by ? -1 : 0;
    size_t m = 0;
    for (size_t i = 0; !failed && i <= n; i++) {
        if (i < n && isfinite(x[i]) && isfinite(y[i])) {
            bx[m] = x[i];
            by[m++] = y[i];
        } else if (m) {
            failed = plot_polyline(bx, by, m, x0, x1, y0, y1, w, h);
            m = 0;
        }
    }
    free(bx);
    free(by);
    return failed;
}

/* Draws one curve's rows in order, each coordinate times its factor into
 * the axes' units, thinned for a plot area of w x h px. */
static void draw_curve(page *pg, const double *x, const double *y, size_t n, double xs, double ys, const range *r,
                       double w, double h)
{
    double *sx = NULL, *sy = NULL;
    if (xs != 1.0 || ys != 1.0) {
        sx = malloc((n ? n : 1) * sizeof *sx);
        sy = malloc((n ? n : 1) * sizeof *sy);
        if (!sx || !sy) {
            free(sx);
            free(sy);
            pg->failed = 1;
            return;
        }
        for (size_t i = 0; i < n; i++) {
            sx[i] = xs * x[i];
            sy[i] = ys * y[i];
        }
        x = sx;
        y = sy;
    }
    if (plot_polyline(x, y, n, r->x0, r->x1, r->y0, r->y1, w, h))
        pg->failed = 1;
    free(sx);
    free(sy);
}

/* The distinct stick lines of a set: -phi of each curve that knows phi. */
static size_t stick_speeds(const plot_set *set, double *phi)
{
    size_t n = 0;
    for (size_t k = 0; k < set->n; k++) {
        double s = set->curves[k].table_speed;
        if (!isfinite(s))
            continue;
        size_t j = 0;
        while (j < n && fabs(phi[j] - s) > 1e-9 * fabs(s))
            j++;
        if (j == n)
            phi[n++] = s;
    }
    return n;
}

/* How far left of the axis the y label goes, in character heights: clear
 * of the widest tick label (PLplot's digits are ~0.65 of a height wide). */
static double label_offset(const range *r)
{
    double big = fmax(fmax(fabs(r->y0), fabs(r->y1)), 1.0);
    double chars = floor(log10(big)) + 1.0 + (r->y0 < 0.0 ? 1.0 : 0.0) + (r->y1 - r->y0 < 5.0 ? 2.0 : 0.0);
    return 2.4 + 0.65 * chars;
}

/* One set of axes in viewport (x0, x1, y0, y1) (normalized device
 * coordinates): grid, curves, stick line, box, tick labels, axis labels. */
static void draw_axes(page *pg, const plot_set *set, plot_figure f, double vx0, double vx1, double vy0, double vy1,
                      int panel)
{
    range r = data_range(set, f);
    plvpor(vx0, vx1, vy0, vy1);
    plwind(r.x0, r.x1, r.y0, r.y1);
    plschr(0.0, pg->text);
    plot_line_width(1.0);
    pllsty(1);
    plcol0(COL_GRID);
    plbox("g", 0.0, 0, "g", 0.0, 0);
    double w = (vx1 - vx0) * pg->width_px, h = (vy1 - vy0) * pg->height_px;
    plot_line_width(2.0);
    double xs = 1.0, ys = 1.0;
    for (size_t k = 0; k < set->n; k++) {
        const double *x, *y;
        columns(set, &set->curves[k], f, &x, &y, &xs, &ys);
        plcol0(curve_colour(k));
        draw_curve(pg, x, y, set->curves[k].n, xs, ys, &r, w, h);
    }
    if (f == PLOT_DRIVE_SPEED) {
        /* the set point beside the response, dashed in the curve's colour,
         * where it is not the drive speed itself (a speed drive's) */
        int shown = 0;
        for (size_t k = 0; k < set->n; k++) {
            const plot_curve *c = &set->curves[k];
            int differs = 0;
            for (size_t i = 0; c->set_point && i < c->n && !differs; i++)
                differs = isfinite(c->set_point[i]) && c->set_point[i] != c->drive_speed[i];
            if (!differs)
                continue;
            plcol0(curve_colour(k));
            plot_line_width(1.2);
            pllsty(2);
            draw_curve(pg, c->t, c->set_point, c->n, xs, ys, &r, w, h);
            pllsty(1);
            plot_line_width(2.0);
            shown = 1;
        }
        if (shown) {
            plcol0(COL_INK);
            plschr(0.0, 0.9 * pg->text);
            plptex(r.x1 - 0.02 * (r.x1 - r.x0), r.y0 + 0.06 * (r.y1 - r.y0), 1.0, 0.0, 1.0, "dashed: set point");
            plschr(0.0, pg->text);
        }
    }
    if (f == PLOT_PHASE) {
        /* On top of the curves, dashed: stuck states lie on it. Named in the
         * empty band below the lowest one (the margin under -phi). */
        double phi[SS_MAX_CASES], top = -INFINITY;
        size_t n = stick_speeds(set, phi);
        plcol0(COL_STICK);
        plot_line_width(1.2);
        pllsty(2);
        for (size_t j = 0; j < n; j++) {
            PLFLT lx[2] = {r.x0, r.x1}, ly[2] = {-ys * phi[j], -ys * phi[j]};
            plline(2, lx, ly);
            top = fmax(top, ys * phi[j]);
        }
        pllsty(1);
        if (n) {
            plschr(0.0, 0.9 * pg->text);
            plptex(r.x0 + 0.04 * (r.x1 - r.x0), -top + 0.33 * (r.y0 + top), 1.0, 0.0, 0.0, stick_label(set));
            plschr(0.0, pg->text);
        }
    }
    plot_line_width(1.0);
    plcol0(COL_INK);
    plbox("bcnst", 0.0, 0, "bcnstv", 0.0, 0);
    const figure_info *fi = figure_of(set, f);
    char label[200];
    axis_label(set, &fi->x, panel, label, sizeof label);
    plmtex("b", 3.0, 0.5, 0.5, label);
    axis_label(set, &fi->y, panel, label, sizeof label);
    plmtex("l", label_offset(&r), 0.5, 0.5, label);
}

void plot_legend(const char *const *labels, size_t count, int position, double x, double y, double line_length,
                 double text_scale)
{
    PLINT opt[SS_MAX_CASES], text_col[SS_MAX_CASES], line_col[SS_MAX_CASES], line_sty[SS_MAX_CASES];
    PLFLT line_w[SS_MAX_CASES];
    const char *text[SS_MAX_CASES];
    PLINT n = 0;
    for (size_t k = 0; k < count && k < SS_MAX_CASES; k++, n++) {
        opt[n] = PL_LEGEND_LINE;
        text_col[n] = COL_INK;
        line_col[n] = curve_colour(k);
        line_sty[n] = 1;
        line_w[n] = 2.0;
        text[n] = labels[k];
    }
    if (n == 0)
        return;
    PLINT rows = n <= 16 ? n : 16, cols = (n + rows - 1) / rows;
    PLFLT lw, lh;
    pllegend(&lw, &lh, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX, position, x, y, line_length, COL_BACKGROUND,
             COL_INK, 1, rows, cols, n, opt, 1.0, text_scale, 2.4, 0.0, text_col, text, NULL, NULL, NULL, NULL,
             line_col, line_sty, line_w, NULL, NULL, NULL, NULL);
}

/* The set's legend, one entry per curve. */
static void draw_legend(const plot_set *set, PLINT position, double x, double y, double line_length,
                        double text_scale)
{
    const char *labels[SS_MAX_CASES];
    for (size_t k = 0; k < set->n; k++)
        labels[k] = set->curves[k].label;
    plot_legend(labels, set->n, position, x, y, line_length, text_scale);
}

void plot_titles(const char *caption, const char *title, double text, double y1)
{
    plvpor(0.0, 1.0, y1, 1.0);
    plwind(0.0, 1.0, 0.0, 1.0);
    plschr(0.0, 1.15 * text);
    plmtex("t", -1.7, 0.5, 0.5, caption);
    plschr(0.0, 0.9 * text);
    plmtex("t", -3.6, 0.5, 0.5, title);
}

/* The page's title and, under it, the case set, in the band above y1. */
static void page_titles(const page *pg, const plot_set *set, plot_figure f, double y1)
{
    plot_titles(caption(set, f), set->title, pg->text, y1);
}

/* The legend right of axes ending at x1, from y1 down (never over a curve). */
static void legend_beside(const page *pg, const plot_set *set, double x1, double y0, double y1)
{
    plvpor(x1 + 0.015, 0.995, y0, y1);
    plwind(0.0, 1.0, 0.0, 1.0);
    draw_legend(set, PL_POSITION_LEFT | PL_POSITION_TOP | PL_POSITION_INSIDE, 0.0, 0.0, 0.2, 0.95 * pg->text);
}

/* A figure on a page of its own: titles above, legend right of the axes. */
static void draw_single(page *pg, const plot_set *set, plot_figure f)
{
    pladv(0);
    const double x0 = 0.095, x1 = 0.775, y0 = 0.105, y1 = 0.875;
    draw_axes(pg, set, f, x0, x1, y0, y1, 0);
    page_titles(pg, set, f, y1);
    legend_beside(pg, set, x1, y0, y1);
}

/* The summary sheet: the five figures as panels in two rows of three, the
 * legend in the sixth cell. */
static void draw_summary(page *pg, const plot_set *set)
{
    pladv(0);
    const double col_x[3] = {0.06, 0.39, 0.72}, width = 0.255;
    const double row_y[2] = {0.525, 0.075}, height = 0.33;
    for (int i = 0; i < 5; i++) {
        double x0 = col_x[i % 3], y0 = row_y[i / 3];
        draw_axes(pg, set, (plot_figure)i, x0, x0 + width, y0, y0 + height, 1);
        plschr(0.0, pg->text);
        char title[120];
        panel_title(set, (plot_figure)i, title, sizeof title);
        plmtex("t", 1.2, 0.5, 0.5, title);
    }
    plvpor(0.0, 1.0, row_y[0] + height, 1.0);
    plwind(0.0, 1.0, 0.0, 1.0);
    plschr(0.0, 1.25 * pg->text);
    plmtex("t", -1.8, 0.5, 0.5, caption(set, PLOT_SUMMARY));
    plschr(0.0, 0.95 * pg->text);
    plmtex("t", -3.8, 0.5, 0.5, set->title);
    plvpor(col_x[2], col_x[2] + width, row_y[1], row_y[1] + height);
    plwind(0.0, 1.0, 0.0, 1.0);
    draw_legend(set, PL_POSITION_LEFT | PL_POSITION_TOP | PL_POSITION_INSIDE, 0.08, 0.0, 0.15, pg->text);
}

/* The rig's sheet: surface torque, top-drive speed and bit speed one above
 * the other over the same time, the legend right of the top panel. */
static void draw_rig(page *pg, const plot_set *set)
{
    pladv(0);
    const double x0 = 0.09, x1 = 0.79, height = 0.215, gap = 0.08, bottom = 0.07;
    static const plot_figure panels[3] = {PLOT_SURFACE_TORQUE, PLOT_DRIVE_SPEED, PLOT_BIT_SPEED};
    for (int i = 0; i < 3; i++) {
        double y0 = bottom + (2 - i) * (height + gap);
        draw_axes(pg, set, panels[i], x0, x1, y0, y0 + height, 1);
        plschr(0.0, pg->text);
        char title[120];
        panel_title(set, panels[i], title, sizeof title);
        plmtex("t", 1.0, 0.5, 0.5, title);
    }
    double top = bottom + 2 * (height + gap) + height;
    page_titles(pg, set, PLOT_RIG, top);
    legend_beside(pg, set, x1, top - height, top);
}

/* ---- PLplot, kept from exiting or prompting ---- */

static jmp_buf plplot_jump;
static int plplot_active = 0; /* 1 while a PLplot call that may plexit runs */
static int plplot_broken = 0; /* a fatal PLplot error left its state undefined */
static char plplot_message[256];
static PLINT plplot_errcode;    /* plsError: set by PLplot's recoverable errors */
static char plplot_errmsg[1024]; /* and their text, instead of stderr */

/* PLplot's fatal errors (plexit): would print and call exit(). */
static int on_plplot_exit(const char *message)
{
    snprintf(plplot_message, sizeof plplot_message, "%s", message && *message ? message : "fatal error");
    if (plplot_active) {
        plplot_active = 0;
        longjmp(plplot_jump, 1);
    }
    return CLI_EXIT_IO;
}

/* PLplot's recoverable errors (plabort): the text also goes to plsError's buffer. */
static void on_plplot_abort(const char *message)
{
    if (!plplot_message[0])
        snprintf(plplot_message, sizeof plplot_message, "%s", message ? message : "error");
}

/* Before any PLplot call: its errors to our handlers and buffer. */
static void plplot_guard(void)
{
    plplot_errcode = 0;
    plplot_errmsg[0] = '\0';
    plplot_message[0] = '\0';
    plsexit(on_plplot_exit);
    plsabort(on_plplot_abort);
    plsError(&plplot_errcode, plplot_errmsg);
}

/* 1 when PLplot has the device, 0 when not, -1 on a fatal PLplot error
 * (no drivers at all: plexit, caught). */
static int device_exists(const char *name)
{
    enum { MAX_DEVICES = 128 };
    const char *menu[MAX_DEVICES], *devs[MAX_DEVICES];
    const char **pm = menu, **pd = devs;
    int n = MAX_DEVICES;
    if (setjmp(plplot_jump)) {
        plplot_broken = 1;
        return -1;
    }
    plplot_active = 1;
    plgDevs(&pm, &pd, &n);
    plplot_active = 0;
    for (int i = 0; i < n && i < MAX_DEVICES; i++)
        if (devs[i] && strcmp(devs[i], name) == 0)
            return 1;
    return 0;
}

static void copy_text(char *dst, size_t size, const char *src)
{
    size_t n = strlen(src);
    if (n >= size)
        n = size - 1;
    memcpy(dst, src, n);
    dst[n] = '\0';
}

/* PLplot's message as one line: its banner ("*** PLPLOT ERROR ... ***")
 * and the trailing ", aborting operation" dropped. */
static void trim(char *s)
{
    char *line = s;
    for (char *q = s; *q; q++)
        if (*q == '\n' && q[1] && q[1] != '\n')
            line = q + 1; /* the last non-empty line */
    while (*line == '\n' || *line == ' ')
        line++;
    memmove(s, line, strlen(line) + 1);
    size_t n = strcspn(s, "\n");
    s[n] = '\0';
    const char *tail = ", aborting operation";
    size_t t = strlen(tail);
    if (n >= t && strcmp(s + n - t, tail) == 0)
        s[n - t] = '\0';
}

/* The study's figures as a drawer (see plot.h). */
typedef struct figure_job {
    const plot_set *set;
    plot_figure f;
} figure_job;

static int draw_figure(const void *ctx, double text_scale, double width_px, double height_px)
{
    const figure_job *job = ctx;
    static page pg;
    pg.width_px = width_px;
    pg.height_px = height_px;
    pg.text = text_scale;
    pg.failed = 0;
    if (job->f == PLOT_SUMMARY)
        draw_summary(&pg, job->set);
    else if (job->f == PLOT_RIG)
        draw_rig(&pg, job->set);
    else
        draw_single(&pg, job->set, job->f);
    return pg.failed ? -1 : 0;
}

/* The raster's scale of the page being drawn (--dpi / 96; 1 for SVG and
 * PDF): line widths grow with it as the text does. */
static double line_scale = 1.0;

void plot_line_width(double width) { plwidth(width * line_scale); }

/* Runs PLplot from plinit to plend on device dev into file target. 0, or -1
 * with plplot_message set. */
static int draw_page(const char *dev, const char *target, const plot_drawer *d, plot_format fmt)
{
    /* The layout's size (the figure's own, or --size) and the raster's
     * scale (--dpi): a PNG at 192 dpi has twice the pixels and the same
     * look, its text and lines twice as large. */
    const plot_page *asked = plot_page_in_use();
    double width = asked && asked->width_px > 0.0 ? asked->width_px : d->width_px;
    double height = asked && asked->height_px > 0.0 ? asked->height_px : d->height_px;
    double scale = fmt == PLOT_PNG && asked && asked->dpi > 0.0 ? asked->dpi / 96.0 : 1.0;
    /* PLplot's default height grows with the page: the layout's text stays
     * ~16 px on the figure's own page and scales with the raster; on a page
     * of another size (--size) with the figure, so that it fits the bands
     * its layout keeps for it (in fractions of the page) */
    double fit = fmin(width / d->width_px, height / d->height_px);
    double text = 0.8 * 700.0 / height * fit;
    line_scale = fmax(scale * fit, 0.25);
    int failed = 0;
    plplot_guard();
    if (setjmp(plplot_jump)) {
        plplot_broken = 1;
        return -1;
    }
    plplot_active = 1;
    plsdev(dev);
    plsfnam(target);
    char geometry[32];
    snprintf(geometry, sizeof geometry, "%.0fx%.0f", round(width * scale), round(height * scale));
    plsetopt("geometry", geometry);
    plspause(0);
    set_colours();
    plinit();
    plsyax(6, 0);
    plsxax(6, 0);
    failed = d->draw(d->ctx, text, width * scale, height * scale);
    plend();
    plplot_active = 0;
    if (failed) {
        snprintf(plplot_message, sizeof plplot_message, "out of memory");
        return -1;
    }
    if (plplot_errcode) {
        copy_text(plplot_message, sizeof plplot_message, plplot_errmsg);
        trim(plplot_message);
        return -1;
    }
    return 0;
}

static int contains(const unsigned char *buf, size_t n, const char *word)
{
    size_t w = strlen(word);
    for (size_t i = 0; i + w <= n; i++)
        if (memcmp(buf + i, word, w) == 0)
            return 1;
    return 0;
}

/* Whether the file PLplot wrote ends as a complete file of its format (a
 * full disk would otherwise go unnoticed: PLplot does not check writes). */
static int file_complete(const char *path, plot_format fmt)
{
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return 0;
    unsigned char tail[16];
    size_t n = 0;
    if (fseek(fp, -(long)sizeof tail, SEEK_END) == 0)
        n = fread(tail, 1, sizeof tail, fp);
    fclose(fp);
    if (n != sizeof tail)
        return 0;
    static const unsigned char png_end[12] = {0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xAE, 0x42, 0x60, 0x82};
    switch (fmt) {
    case PLOT_PNG: return memcmp(tail + 4, png_end, 12) == 0;
    case PLOT_SVG: return contains(tail, n, "</svg>");
    default: return contains(tail, n, "%%EOF");
    }
}

/* Appends the file at path to fp and removes it (as soon as it is open, so
 * that a SIGPIPE while copying leaves nothing behind); 0, or -1 when it
 * cannot be read. Write errors stay in fp for cli_output_commit to report. */
static int move_file(const char *path, FILE *fp)
{
    FILE *in = fopen(path, "rb");
    unlink(path);
    if (!in)
        return -1;
    char buf[65536];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, in)) > 0)
        if (fwrite(buf, 1, n, fp) != n)
            break;
    int bad = ferror(in);
    fclose(in);
    return bad ? -1 : 0;
}

int plot_render_drawer(const plot_drawer *d, plot_format fmt, const char *path)
{
    const char *dev = format_devices[fmt];
    if (plplot_broken)
        return cli_fail(CLI_EXIT_IO, "cannot draw %s: the plotting library failed earlier (%s)", path, plplot_message);
    plplot_guard();
    int found = device_exists(dev);
    if (found < 0)
        return cli_fail(CLI_EXIT_IO, "cannot draw %s: PLplot: %s", path, plplot_message);
    if (!found) {
        copy_text(plplot_message, sizeof plplot_message, plplot_errcode ? plplot_errmsg : "");
        trim(plplot_message);
        return cli_fail(CLI_EXIT_IO, "cannot draw %s: PLplot has no '%s' device (Debian: install %s)%s%s", path, dev,
                        fmt == PLOT_SVG ? "libplplot17" : "plplot-driver-cairo", plplot_message[0] ? "; " : "",
                        plplot_message);
    }
    cli_output out;
    int st = cli_output_open(&out, path);
    if (st)
        return st;
    /* PLplot always writes a regular file, checked before it counts: the
     * temporary beside the target (renamed over it), or for standard output,
     * a device or a pipe a private one in TMPDIR, then copied with checked
     * writes (PLplot does not check its own). */
    char scratch[4200] = "";
    if (!out.tmp_path[0]) {
        const char *tmpdir = getenv("TMPDIR");
        snprintf(scratch, sizeof scratch, "%s/stickslip-plot-XXXXXX", tmpdir && *tmpdir ? tmpdir : "/tmp");
        int fd = mkstemp(scratch);
        if (fd < 0) {
            cli_output_abort(&out);
            return cli_fail(CLI_EXIT_IO, "cannot draw %s: no temporary file in %s", path,
                            tmpdir && *tmpdir ? tmpdir : "/tmp");
        }
        close(fd);
    }
    const char *target = scratch[0] ? scratch : out.tmp_path;
    if (draw_page(dev, target, d, fmt))
        st = cli_fail(CLI_EXIT_IO, "cannot draw %s: PLplot: %s", path, plplot_message);
    else if (!file_complete(target, fmt))
        st = cli_fail(CLI_EXIT_IO, "cannot write %s: the file came out incomplete (disk full?)", path);
    else if (scratch[0])
        st = move_file(scratch, out.fp) ? cli_fail(CLI_EXIT_IO, "cannot draw %s: cannot read back %s", path, scratch)
                                        : 0;
    if (scratch[0]) {
        int e = errno; /* the write error cli_output_commit reports */
        unlink(scratch);
        errno = e;
    }
    if (st) {
        cli_output_abort(&out);
        return st;
    }
    return cli_output_commit(&out);
}

int plot_render(const plot_set *set, plot_figure f, plot_format fmt, const char *path)
{
    figure_job job = {set, f};
    plot_drawer d = {f == PLOT_SUMMARY ? 1500.0 : 1000.0,
                     f == PLOT_SUMMARY ? 960.0 : f == PLOT_RIG ? 960.0 : 700.0, draw_figure, &job};
    return plot_render_drawer(&d, fmt, path);
}
