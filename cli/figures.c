/*
 * The study's figures (figures.h): the cases of the configuration simulated
 * once more through the library into curves, then Figs. 2-6 and the summary
 * sheet drawn into the output folder, each in every requested format, under
 * fixed names (fig2-displacement.svg ... fig6-phase.png, summary.svg); and
 * the titles that name the case set.
 */
#include "figures.h"

#include <math.h>
#include <string.h>

/* Figure points per curve at most: far more than a page has pixels. */
#define FIGURE_MAX_POINTS 200000.0

void cli_figures_title(const cli_common *c, const ss_params *p, char *out, size_t size)
{
    char source[200], friction[64];
    cli_figures_source(c, source, sizeof source);
    if (p->friction_from_torques)
        snprintf(friction, sizeof friction, "T#dK#u = %.6g N m", p->kinetic_torque);
    else
        snprintf(friction, sizeof friction, "#gm#dK#u = %.6g", p->mu_k);
    snprintf(out, size, "%s: %s, %.6g rpm, #gc = %.3g, damping model %s", source, friction, p->rpm,
             p->damping_ratio, p->model ? p->model->name : "paper");
}

static void figure_path(const cli_figures *figs, int f, int fmt, char *out, size_t size)
{
    snprintf(out, size, "%s/%s.%s", figs->dir, plot_figure_file((plot_figure)f), plot_format_name((plot_format)fmt));
}

int cli_figures_write(cli_figures *figs, const char *dir, const ss_params *p, const ss_run_options *opts,
                      const char *title, int paper, unsigned formats)
{
    memset(figs, 0, sizeof *figs);
    snprintf(figs->dir, sizeof figs->dir, "%s", dir);
    if (!formats)
        formats = 1u << PLOT_SVG | 1u << PLOT_PNG;
    ss_run_options run = *opts;
    if (isfinite(run.duration) && run.duration / run.dt > FIGURE_MAX_POINTS)
        run.dt = run.duration / FIGURE_MAX_POINTS;
    plot_set set;
    plot_set_init(&set, title);
    set.paper = paper;
    set.field = cli_units_in_use()->field;
    int st = plot_set_simulate(&set, p, &run);
    for (int f = 0; !st && f < PLOT_N_STUDY_FIGURES; f++)
        for (int fmt = 0; !st && fmt < PLOT_N_FORMATS; fmt++) {
            if (!(formats & 1u << fmt))
                continue;
            char path[4200];
            figure_path(figs, f, fmt, path, sizeof path);
            st = plot_render(&set, (plot_figure)f, (plot_format)fmt, path);
        }
    plot_set_free(&set);
    if (!st)
        figs->formats = formats;
    return st;
}

void cli_figures_print(const cli_figures *figs)
{
    if (!figs->formats)
        return;
    static const char *const names[PLOT_N_FORMATS] = {"SVG", "PNG", "PDF"};
    printf("\nFigures: the paper's Figs. 2-6 and a summary sheet (");
    for (int fmt = 0, first = 1; fmt < PLOT_N_FORMATS; fmt++)
        if (figs->formats & 1u << fmt) {
            printf("%s%s", first ? "" : ", ", names[fmt]);
            first = 0;
        }
    printf("):\n");
    for (int f = 0; f < PLOT_N_STUDY_FIGURES; f++) {
        printf(" ");
        for (int fmt = 0; fmt < PLOT_N_FORMATS; fmt++)
            if (figs->formats & 1u << fmt) {
                char path[4200];
                figure_path(figs, f, fmt, path, sizeof path);
                printf(" %s", path);
            }
        printf("\n");
    }
}
