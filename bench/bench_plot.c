/*
 * bench_plot: time to draw the study's figures. Simulates the paper's five
 * friction cases (Sect. 3.1; 20 s every 1 ms, as the study does) once, then
 * draws all six figures (Figs. 2-6 and the summary sheet) as SVG and PNG into
 * a temporary folder, REPS times; reports the median of each figure and of
 * the whole set (target: under a second for all twelve files). Also the
 * simulation's own time. A benchmark, not a test: exit 0 unless drawing
 * fails. Run as ./build/bench/bench_plot.
 */
#define _POSIX_C_SOURCE 200809L

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "bench_timing.h"
#include "cli.h"
#include "plot.h"

#define REPS 5

int main(void)
{
    char dir[] = "/tmp/bench_plot-XXXXXX";
    if (!mkdtemp(dir)) {
        perror("bench_plot: mkdtemp");
        return 1;
    }
    cli_common c;
    memset(&c, 0, sizeof c);
    ss_params p;
    if (cli_load_params(&c, &p))
        return 1;
    ss_run_options opts;
    memset(&opts, 0, sizeof opts);
    opts.start.kind = SS_START_PAPER;
    opts.duration = 20.0;
    opts.dt = 1e-3;

    double sim[REPS], fig[PLOT_N_STUDY_FIGURES][PLOT_N_FORMATS][REPS], total[REPS];
    plot_set set;
    size_t points = 0;
    for (int r = 0; r < REPS; r++) {
        double t0 = now_s();
        plot_set_init(&set, "bench");
        if (plot_set_simulate(&set, &p, &opts))
            return 1;
        sim[r] = now_s() - t0;
        points = 0;
        for (size_t k = 0; k < set.n; k++)
            points += set.curves[k].n;
        total[r] = 0.0;
        for (int f = 0; f < PLOT_N_STUDY_FIGURES; f++)
            for (int fmt = 0; fmt < PLOT_N_FORMATS; fmt++) {
                if (fmt == PLOT_PDF)
                    continue;
                char path[sizeof dir + 64];
                snprintf(path, sizeof path, "%s/%s.%s", dir, plot_figure_file((plot_figure)f),
                         plot_format_name((plot_format)fmt));
                double t1 = now_s();
                if (plot_render(&set, (plot_figure)f, (plot_format)fmt, path))
                    return 1;
                fig[f][fmt][r] = now_s() - t1;
                total[r] += fig[f][fmt][r];
                if (r == REPS - 1)
                    unlink(path);
            }
        plot_set_free(&set);
    }
    rmdir(dir);

    printf("bench_plot: the paper's 5 cases, 20 s every 1 ms (%zu points), median of %d runs\n", points, REPS);
    printf("  simulation of the 5 cases            %8.1f ms\n", 1e3 * median(sim, REPS));
    for (int f = 0; f < PLOT_N_STUDY_FIGURES; f++) {
        printf("  %-18s", plot_figure_file((plot_figure)f));
        for (int fmt = 0; fmt < PLOT_N_FORMATS; fmt++)
            if (fmt != PLOT_PDF)
                printf("  %s %6.1f ms", plot_format_name((plot_format)fmt), 1e3 * median(fig[f][fmt], REPS));
        printf("\n");
    }
    double all = median(total, REPS);
    printf("  all 12 files (SVG + PNG)             %8.1f ms   (target < 1000 ms: %s)\n", 1e3 * all,
           all < 1.0 ? "met" : "NOT met");
    return 0;
}
