/*
 * The picture of `stickslip drive --image` (issue 13): against frequency
 * on a log axis, the reflection coefficient |r| of the top drive (0 to 1,
 * the line |r| = 1 dashed) over its impedance |Z| / zeta (log), the
 * string's first modes as labelled vertical dashed lines. The program
 * fills it (cmd_drive.c); the plotting module draws it
 * (drive_plot_draw.c, plot_module.h).
 */
#ifndef STICKSLIP_CLI_DRIVE_PLOT_H
#define STICKSLIP_CLI_DRIVE_PLOT_H

#include <stddef.h>

#include "plot.h"

#define DRIVE_PLOT_MAX_MODES 3

typedef struct drive_plot {
    size_t n;
    const double *frequency_hz;    /* [n], increasing, > 0 */
    const double *reflection;      /* [n] |r| */
    const double *impedance_ratio; /* [n] |Z| / zeta; +INFINITY for a speed drive (not drawn) */
    double modes_hz[DRIVE_PLOT_MAX_MODES];
    size_t n_modes;
    char title[256], caption[256]; /* PLplot text: the controller; the case */
} drive_plot;

/* Draws it (plotting module). Exit status. */
int drive_plot_render(const drive_plot *d, plot_format fmt, const char *path);

#endif
