/*
 * The plotting module's boundary (issue 10 §2). Everything that calls
 * PLplot - plot.c, map_image_draw.c, depth_plot_draw.c - is built into a module,
 * stickslip-plot.so, that the program loads with dlopen only when it draws
 * a figure (plot, study, map --image): the commands that draw nothing never
 * load PLplot and its dozen libraries. The program finds the module beside
 * itself (the build tree) or at STICKSLIP_PLOT_MODULE_REL from its folder
 * (after cmake --install: ${prefix}/bin/../lib/stickslip/), and reports one
 * line (exit status 1) when it is missing or of another build.
 *
 * The program hands the module its error reporter and atomic output files
 * (one copy of their state: output.c's interrupted-write cleanup); the
 * module hands back its drawing functions. The structures passed across are
 * those of plot.h, map_image.h and output.h, checked by size.
 */
#ifndef STICKSLIP_CLI_PLOT_MODULE_H
#define STICKSLIP_CLI_PLOT_MODULE_H

#include <stddef.h>

#include "data_plot.h"
#include "depth_plot.h"
#include "drive_plot.h"
#include "map_image.h"
#include "output.h"
#include "plot.h"

#define PLOT_MODULE_ABI 6
#define PLOT_MODULE_FILE "stickslip-plot.so"
#define PLOT_MODULE_ENTRY "stickslip_plot_module"

/* What the program gives the module. */
typedef struct plot_host {
    int abi;                                         /* PLOT_MODULE_ABI */
    size_t set_size, map_size, output_size;          /* sizeof plot_set, map_image, cli_output */
    size_t profiles_size, depth_time_size;           /* sizeof depth_profiles, depth_time */
    size_t data_size;                                /* sizeof data_plot */
    size_t drive_size;                               /* sizeof drive_plot */
    int (*fail)(int status, const char *fmt, ...);   /* cli_fail */
    int (*output_open)(cli_output *out, const char *path);
    int (*output_commit)(cli_output *out);
    void (*output_abort)(cli_output *out);
    const plot_page *page;                           /* cli_page_options(): --size, --dpi */
} plot_host;

/* What the module gives back: plot_render, map_image_render,
 * depth_profiles_render, depth_time_render, data_plot_render and drive_plot_render. */
typedef struct plot_module {
    int (*render)(const plot_set *set, plot_figure f, plot_format fmt, const char *path);
    int (*render_map)(const map_image *m, plot_format fmt, const char *path);
    int (*render_profiles)(const depth_profiles *d, plot_format fmt, const char *path);
    int (*render_depth_time)(const depth_time *d, plot_format fmt, const char *path);
    int (*render_data)(const data_plot *d, plot_format fmt, const char *path);
    int (*render_drive)(const drive_plot *d, plot_format fmt, const char *path);
} plot_module;

/* The module's one exported function (PLOT_MODULE_ENTRY): its drawing
 * functions, or NULL when host is not of its build (ABI or sizes differ). */
typedef const plot_module *plot_module_entry(const plot_host *host);

/* The program's side (plot_loader.c): loads the module if it is not yet
 * loaded; 0, or CLI_EXIT_IO with the one error line reported. The drawing
 * functions of plot.h and map_image.h call it themselves; main.c calls it
 * first for the commands that will draw, so a missing module is reported
 * before their work rather than after it. */
int cli_plot_module_require(void);

#endif
