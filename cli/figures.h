/*
 * The study's figures: the paper's Figs. 2-6 and a summary sheet for every
 * friction case of a configuration, written into the study's output folder
 * as SVG and PNG (and PDF on request), and the case-set titles the figures
 * carry. Built on the plotting module (plot.h).
 */
#ifndef STICKSLIP_CLI_FIGURES_H
#define STICKSLIP_CLI_FIGURES_H

#include <stddef.h>

#include "cli.h"
#include "plot.h"

/* What cli_figures_write wrote: every figure in every format of the mask. */
typedef struct cli_figures {
    char dir[4096];
    unsigned formats; /* bit (1u << plot_format) per format written */
} cli_figures;

/* The case set in PLplot text: where the configuration comes from (the
 * paper's case, or the config file and the -s overrides), then mu_K (or
 * T_K), the table speed, xi and the damping model. */
void cli_figures_title(const cli_common *c, const ss_params *p, char *out, size_t size);

/* Where the configuration comes from, for a title: the paper's case, or
 * the config file and the -s overrides (shortened), in PLplot text. */
void cli_figures_source(const cli_common *c, char *out, size_t size);

/* Text shown literally by PLplot (its escape character '#' doubled). */
void cli_figures_escape(const char *text, char *out, size_t size);

/* Simulates every case of p over opts (thinned to at most 200000 grid points
 * per curve) and draws all figures into dir in the formats of the mask
 * (default svg and png); paper: the seed paper's own case, whose figures
 * carry its figure numbers. Exit status. */
int cli_figures_write(cli_figures *figs, const char *dir, const ss_params *p, const ss_run_options *opts,
                      const char *title, int paper, unsigned formats);

/* Where they are: the study's text lines. */
void cli_figures_print(const cli_figures *figs);

#endif
