/*
 * The plotting module's entry (plot_module.h): built into stickslip-plot.so
 * with plot.c, plot_names.c, map_image_draw.c, depth_plot_draw.c, data_plot_draw.c and
 * drive_plot_draw.c, every symbol hidden but the entry. The error reporter and the output files the drawing code calls
 * (cli.h, output.h) are the program's, reached through the host it passes.
 */
#include "plot_module.h"

#include <stdarg.h>
#include <stdio.h>

#include "cli.h"

static const plot_host *host; /* set once, when the program loads the module */

int cli_fail(int status, const char *fmt, ...)
{
    char msg[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    return host->fail(status, "%s", msg);
}

int cli_output_open(cli_output *out, const char *path) { return host->output_open(out, path); }
int cli_output_commit(cli_output *out) { return host->output_commit(out); }
void cli_output_abort(cli_output *out) { host->output_abort(out); }
const plot_page *plot_page_in_use(void) { return host->page; }

static const plot_module functions = {plot_render, map_image_render, depth_profiles_render, depth_time_render,
                                      data_plot_render, drive_plot_render};

__attribute__((visibility("default"))) plot_module_entry stickslip_plot_module;

const plot_module *stickslip_plot_module(const plot_host *h)
{
    if (!h || h->abi != PLOT_MODULE_ABI || h->set_size != sizeof(plot_set) || h->map_size != sizeof(map_image) ||
        h->output_size != sizeof(cli_output) || h->profiles_size != sizeof(depth_profiles) ||
        h->depth_time_size != sizeof(depth_time) || h->data_size != sizeof(data_plot) ||
        h->drive_size != sizeof(drive_plot))
        return NULL;
    host = h;
    return &functions;
}
