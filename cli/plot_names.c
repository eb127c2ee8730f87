/*
 * The figures' and formats' names (plot.h): what --what, --format and the
 * output files' names are parsed from and built with. Here and not in plot.c
 * because the program parses them before it draws anything: this file is in
 * the program and in the plotting module, plot.c only in the module.
 */
#include "plot.h"

#include <string.h>

static const struct {
    const char *name; /* --what */
    const char *file; /* base file name */
} figure_names[PLOT_N_FIGURES] = {
    {"displacement", "fig2-displacement"}, {"torque", "fig3-torque"}, {"friction", "fig4-friction"},
    {"velocity", "fig5-velocity"},         {"phase", "fig6-phase"},   {"all", "summary"},
    {"surface-torque", "surface-torque"},  {"drive-speed", "drive-speed"}, {"bit-speed", "bit-speed"},
    {"rig", "rig"},
};

static const char *const format_names[PLOT_N_FORMATS] = {"svg", "png", "pdf"};

const char *plot_figure_name(plot_figure f) { return figure_names[f].name; }
const char *plot_figure_file(plot_figure f) { return figure_names[f].file; }
const char *plot_format_name(plot_format fmt) { return format_names[fmt]; }

int plot_figure_parse(const char *text, plot_figure *f)
{
    for (int i = 0; i < PLOT_N_FIGURES; i++)
        if (strcmp(text, figure_names[i].name) == 0) {
            *f = (plot_figure)i;
            return 0;
        }
    return -1;
}

int plot_format_parse(const char *text, plot_format *fmt)
{
    for (int i = 0; i < PLOT_N_FORMATS; i++)
        if (strcmp(text, format_names[i]) == 0) {
            *fmt = (plot_format)i;
            return 0;
        }
    return -1;
}
