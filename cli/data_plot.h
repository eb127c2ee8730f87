/*
 * Any CSV a user has - a rig's log, a spreadsheet's export - drawn as
 * curves (stickslip plot --data FILE --x COL --y COL[,COL...]): one x
 * column against up to ten y columns on one set of axes, labelled with the
 * names and units of the file's header ("bit speed [rpm]", "torque (kft.lbf)"
 * or the suffixes simulate writes, bit_speed_rpm). The program reads the
 * file (data_plot_read.c); the plotting module draws it (data_plot_draw.c,
 * plot_module.h). Blank cells and the usual nulls (NaN, NA, -999.25) are
 * gaps in a curve; an ISO 8601 time column becomes seconds since its first
 * row.
 */
#ifndef STICKSLIP_CLI_DATA_PLOT_H
#define STICKSLIP_CLI_DATA_PLOT_H

#include <stddef.h>

#include "plot.h"

#define DATA_PLOT_MAX_SERIES PLOT_PALETTE_SIZE /* one colour each */

typedef struct data_series {
    char label[160]; /* legend entry, PLplot text: the column's name and unit */
    double *y;       /* [n]; NAN where the cell is a gap */
    const double *x; /* [n] its own x (a loop: torque against speed), or NULL: the plot's */
    int dots;        /* 1: points (a measured record), 0: a line */
} data_series;

typedef struct data_plot {
    size_t n, cap;   /* rows kept */
    double *x;       /* [n]; NAN where the cell is a gap */
    data_series series[DATA_PLOT_MAX_SERIES];
    size_t n_series;
    char xlabel[200], ylabel[200]; /* PLplot text */
    char caption[256], title[256]; /* the page's title and the line under it */
} data_plot;

/* Reads columns x_col and y_cols (names separated by commas; a name is the
 * header's text, its name without the unit, or a 1-based column number) of
 * the CSV at path (separator ',', ';' or tab, taken from the header). Exit
 * status: 1 when the file cannot be read, 2 when it is malformed or a
 * column is not there (the error names the file, line and column). */
int data_plot_read(data_plot *d, const char *path, const char *x_col, const char *y_cols);
void data_plot_free(data_plot *d);

/* Draws it (plotting module). Exit status. */
int data_plot_render(const data_plot *d, plot_format fmt, const char *path);

#endif
