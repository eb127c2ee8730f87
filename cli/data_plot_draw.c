/*
 * Drawing a user's CSV (data_plot.h) with PLplot through the plotting
 * module's guarded page (plot_render_drawer): one set of axes, each y
 * column a curve in the palette's colours, broken at its gaps (a blank or
 * null cell leaves a hole, not a straight line across it), the legend right
 * of the axes, the axes labelled from the header. Part of the plotting
 * module (stickslip-plot.so, plot_module.h).
 */
#include "data_plot.h"

#include <math.h>
#include <plplot/plplot.h>
#include <stdlib.h>

/* The finite extent of the x column and of every y column. */
static void extent(const data_plot *d, double *x0, double *x1, double *y0, double *y1)
{
    *x0 = *y0 = INFINITY;
    *x1 = *y1 = -INFINITY;
    for (size_t i = 0; i < d->n; i++) {
        for (size_t k = 0; k < d->n_series; k++) {
            const double *xs = d->series[k].x ? d->series[k].x : d->x;
            double y = d->series[k].y[i];
            if (!isfinite(y) || !isfinite(xs[i]))
                continue;
            *x0 = fmin(*x0, xs[i]);
            *x1 = fmax(*x1, xs[i]);
            *y0 = fmin(*y0, y);
            *y1 = fmax(*y1, y);
        }
    }
    if (!isfinite(*x0)) { /* nothing to draw: an empty frame */
        *x0 = *y0 = 0.0;
        *x1 = *y1 = 1.0;
    }
}

static int draw_data(const void *ctx, double text, double width_px, double height_px)
{
    const data_plot *d = ctx;
    double x0, x1, y0, y1;
    extent(d, &x0, &x1, &y0, &y1);
    plot_widen(&x0, &x1, 0.0);
    plot_widen(&y0, &y1, 0.06);
    /* one curve: its name is the axis's, no legend beside it */
    const double vx0 = 0.1, vx1 = d->n_series > 1 ? 0.775 : 0.96, vy0 = 0.12, vy1 = 0.875;
    pladv(0);
    plvpor(vx0, vx1, vy0, vy1);
    plwind(x0, x1, y0, y1);
    plschr(0.0, text);
    plot_line_width(1.0);
    plcol0(COL_GRID);
    plbox("g", 0.0, 0, "g", 0.0, 0);
    plot_line_width(2.0);
    int failed = 0;
    for (size_t k = 0; !failed && k < d->n_series; k++) {
        const data_series *s = &d->series[k];
        const double *xs = s->x ? s->x : d->x;
        plcol0((PLINT)(COL_FIRST_CURVE + k % PLOT_PALETTE_SIZE));
        if (s->dots) {
            /* finite points only, one PLplot dot each */
            for (size_t i = 0; i < d->n; i++)
                if (isfinite(xs[i]) && isfinite(s->y[i])) {
                    PLFLT px = xs[i], py = s->y[i];
                    plpoin(1, &px, &py, 1);
                }
        } else {
            failed = plot_polyline_gaps(xs, s->y, d->n, x0, x1, y0, y1, (vx1 - vx0) * width_px,
                                        (vy1 - vy0) * height_px);
        }
    }
    plot_line_width(1.0);
    plcol0(COL_INK);
    plbox("bcnst", 0.0, 0, "bcnstv", 0.0, 0);
    plmtex("b", 3.0, 0.5, 0.5, d->xlabel);
    double big = fmax(fmax(fabs(y0), fabs(y1)), 1.0);
    plmtex("l", 3.0 + 0.65 * (floor(log10(big)) + (y0 < 0.0 ? 1.0 : 0.0)), 0.5, 0.5, d->ylabel);
    plot_titles(d->caption, d->title, text, vy1);
    plvpor(vx1 + 0.015, 0.995, vy0, vy1);
    plwind(0.0, 1.0, 0.0, 1.0);
    const char *labels[DATA_PLOT_MAX_SERIES];
    for (size_t k = 0; k < d->n_series; k++)
        labels[k] = d->series[k].label;
    if (d->n_series > 1)
        plot_legend(labels, d->n_series, PL_POSITION_LEFT | PL_POSITION_TOP | PL_POSITION_INSIDE, 0.0, 0.0, 0.2,
                    0.95 * text);
    return failed;
}

int data_plot_render(const data_plot *d, plot_format fmt, const char *path)
{
    plot_drawer drawer = {1000.0, 700.0, draw_data, d};
    return plot_render_drawer(&drawer, fmt, path);
}
