/*
 * Drawing the top drive's reflection and impedance (drive_plot.h) with
 * PLplot through the plotting module's guarded page (plot_render_drawer):
 * two panels against frequency on a log axis, |r| above (0 to 1, the line
 * |r| = 1 dashed: full reflection) and |Z| / zeta below (log; the line 1
 * dashed: the matched drive), the string's first modes as labelled
 * vertical dashed lines through both. Part of the plotting module
 * (stickslip-plot.so, plot_module.h).
 */
#include "drive_plot.h"

#include <math.h>
#include <plplot/plplot.h>
#include <stdio.h>
#include <stdlib.h>

/* The finite positive extent of v[0..n-1] as log10, or 0 when there is none. */
static int log_extent(const double *v, size_t n, double *lo, double *hi)
{
    *lo = INFINITY;
    *hi = -INFINITY;
    for (size_t i = 0; i < n; i++)
        if (isfinite(v[i]) && v[i] > 0.0) {
            *lo = fmin(*lo, log10(v[i]));
            *hi = fmax(*hi, log10(v[i]));
        }
    return isfinite(*lo);
}

/* Dashed verticals at the modes, labelled (right of each line, upwards) when label is set. */
static void draw_modes(const drive_plot *d, double x0, double x1, double y0, double y1, int label, double text)
{
    plcol0(COL_INK);
    plot_line_width(1.0);
    pllsty(2);
    for (size_t k = 0; k < d->n_modes; k++) {
        double x = log10(d->modes_hz[k]);
        pljoin(x, y0, x, y1);
    }
    pllsty(1);
    if (!label)
        return;
    plschr(0.0, 0.8 * text);
    for (size_t k = 0; k < d->n_modes; k++) {
        char t[64];
        snprintf(t, sizeof t, "mode %zu, %.3g Hz", k + 1, d->modes_hz[k]);
        plptex(log10(d->modes_hz[k]) + 0.012 * (x1 - x0), y0 + 0.05 * (y1 - y0), 0.0, 1.0, 0.0, t);
    }
    plschr(0.0, text);
}

static int draw_drive(const void *ctx, double text, double width_px, double height_px)
{
    const drive_plot *d = ctx;
    size_t n = d->n ? d->n : 1;
    double *lx = malloc(n * sizeof *lx), *ly = malloc(n * sizeof *ly);
    if (!lx || !ly) {
        free(lx);
        free(ly);
        return -1;
    }
    double x0, x1;
    if (!log_extent(d->frequency_hz, d->n, &x0, &x1)) {
        x0 = -2.0;
        x1 = 1.0;
    }
    plot_widen(&x0, &x1, 0.0);
    for (size_t i = 0; i < d->n; i++)
        lx[i] = log10(d->frequency_hz[i]);
    const double vx0 = 0.11, vx1 = 0.96, w = (vx1 - vx0) * width_px;
    int failed = 0;
    pladv(0);
    plschr(0.0, text);

    /* |r|, 0 to 1 */
    const double ty0 = 0.52, ty1 = 0.83, ry0 = 0.0, ry1 = 1.08;
    plvpor(vx0, vx1, ty0, ty1);
    plwind(x0, x1, ry0, ry1);
    plot_line_width(1.0);
    plcol0(COL_GRID);
    plbox("gl", 0.0, 0, "g", 0.0, 0);
    plcol0(COL_INK);
    pllsty(2);
    pljoin(x0, 1.0, x1, 1.0);
    pllsty(1);
    draw_modes(d, x0, x1, ry0, ry1, 1, text);
    plot_line_width(2.0);
    plcol0(COL_FIRST_CURVE);
    failed = plot_polyline_gaps(lx, d->reflection, d->n, x0, x1, ry0, ry1, w, (ty1 - ty0) * height_px);
    plot_line_width(1.0);
    plcol0(COL_INK);
    plbox("bclst", 0.0, 0, "bcnstv", 0.0, 0);
    plmtex("l", 4.6, 0.5, 0.5, "reflection |r|");

    /* |Z| / zeta, log */
    const double by0 = 0.11, by1 = 0.42;
    for (size_t i = 0; i < d->n; i++)
        ly[i] = isfinite(d->impedance_ratio[i]) && d->impedance_ratio[i] > 0.0 ? log10(d->impedance_ratio[i]) : NAN;
    double zy0, zy1;
    int finite = log_extent(d->impedance_ratio, d->n, &zy0, &zy1);
    if (!finite) {
        zy0 = -1.0;
        zy1 = 1.0;
    }
    zy0 = fmin(zy0, 0.0); /* the matched line |Z| = zeta in view */
    zy1 = fmax(zy1, 0.0);
    plot_widen(&zy0, &zy1, 0.06);
    plvpor(vx0, vx1, by0, by1);
    plwind(x0, x1, zy0, zy1);
    plcol0(COL_GRID);
    plbox("gl", 0.0, 0, "gl", 0.0, 0);
    plcol0(COL_INK);
    pllsty(2);
    if (finite)
        pljoin(x0, 0.0, x1, 0.0);
    pllsty(1);
    draw_modes(d, x0, x1, zy0, zy1, 0, text);
    if (!failed && finite) {
        plot_line_width(2.0);
        plcol0(COL_FIRST_CURVE + 1);
        failed = plot_polyline_gaps(lx, ly, d->n, x0, x1, zy0, zy1, w, (by1 - by0) * height_px);
    } else if (!finite) {
        plptex(0.5 * (x0 + x1), 0.5 * (zy0 + zy1), 1.0, 0.0, 0.5, "|Z| infinite: the drive holds its speed");
    }
    plot_line_width(1.0);
    plcol0(COL_INK);
    plbox("bclnst", 0.0, 0, "bclnstv", 0.0, 0);
    plmtex("l", 4.6, 0.5, 0.5, "impedance |Z| / #gz");
    plmtex("b", 3.0, 0.5, 0.5, "frequency f [Hz]");

    plvpor(0.0, 1.0, ty1, 1.0);
    plwind(0.0, 1.0, 0.0, 1.0);
    plschr(0.0, 1.15 * text);
    plmtex("t", -1.7, 0.5, 0.5, d->title);
    plschr(0.0, 0.9 * text);
    plmtex("t", -4.2, 0.5, 0.5, d->caption);
    free(lx);
    free(ly);
    return failed;
}

int drive_plot_render(const drive_plot *d, plot_format fmt, const char *path)
{
    plot_drawer drawer = {1000.0, 800.0, draw_drive, d};
    return plot_render_drawer(&drawer, fmt, path);
}
