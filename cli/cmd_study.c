/*
 * The paper's study, `stickslip` with no command: equivalent parameters,
 * each friction case beside Table 1, the critical friction difference under
 * every damping model, and one CSV time history per case in the output
 * folder. On another config (-c, -s) it runs the same study on that.
 */
#define _POSIX_C_SOURCE 200809L
#include <cjson/cJSON.h>
#include <errno.h>
#include <math.h>
#include <string.h>
#include <sys/stat.h>

#include "cli.h"
#include "figures.h"

static const char help[] =
    "usage: stickslip [study] [OPTIONS]\n"
    "\n"
    "The paper's study: equivalent parameters, each friction case beside Table 1, the critical\n"
    "friction difference under each damping model, and a CSV time history per case (see\n"
    "'stickslip simulate --help' for its columns), starting at the stick->slip threshold.\n"
    "JSON: {params, cases, critical: {MODEL: {delta_mu, mu_s, delta_torque_Nm}}, files} with the\n"
    "keys of params and cycle; with --units field on the command line the keys in rad_s, Nm and m\n"
    "change suffix (rpm, kft_lbf, ft). Text and CSV histories follow --units or output.units.\n"
    "\n"
    "options:\n"
    "  -o DIR                output folder (default stickslip-out; created if missing)\n"
    "  --duration S          length of each time history in seconds (default 20)\n"
    "  --dt S                sampling step in seconds (default 0.001)\n"
    "  --format pdf          the figures (Figs. 2-6 and a summary sheet, SVG and PNG) also as PDF\n"
    "  --size WxH, --dpi N   the figures' page in px at 96 dpi and the PNGs' resolution\n"
    "%s";

static int make_dir(const char *dir)
{
    struct stat st;
    if (stat(dir, &st) == 0)
        return S_ISDIR(st.st_mode) ? 0 : cli_fail(CLI_EXIT_IO, "output folder %s exists and is not a folder", dir);
    if (mkdir(dir, 0777) != 0)
        return cli_fail(CLI_EXIT_IO, "cannot create output folder %s: %s", dir, strerror(errno));
    return 0;
}

static void case_file(const ss_params *p, size_t i, const char *dir, char *out, size_t size)
{
    if (p->friction_from_torques)
        snprintf(out, size, "%s/case%zu.csv", dir, i + 1);
    else
        snprintf(out, size, "%s/case%zu-mu_s-%.4g.csv", dir, i + 1, p->mu_s[i]);
}

int cli_cmd_study(int argc, char **argv)
{
    cli_common c;
    memset(&c, 0, sizeof c);
    double duration = 20.0, dt = 1e-3;
    unsigned figure_formats = 1u << PLOT_SVG | 1u << PLOT_PNG;
    for (int i = 1; i < argc; i++) {
        int r = cli_common_option(&c, argc, argv, &i);
        if (r < 0)
            return CLI_EXIT_INPUT;
        if (r == 1)
            continue;
        int pg = cli_page_option(argc, argv, &i);
        if (pg < 0)
            return CLI_EXIT_INPUT;
        if (pg == 1)
            continue;
        int st;
        if (strcmp(argv[i], "--duration") == 0)
            st = cli_number_option(argc, argv, &i, &duration);
        else if (strcmp(argv[i], "--dt") == 0)
            st = cli_number_option(argc, argv, &i, &dt);
        else if (strcmp(argv[i], "--format") == 0) {
            plot_format fmt;
            if (i + 1 >= argc || plot_format_parse(argv[++i], &fmt))
                return cli_fail(CLI_EXIT_INPUT,
                                "--format: svg, png or pdf (figures are always SVG and PNG; pdf adds PDF)");
            figure_formats |= 1u << fmt;
            st = 0;
        }
        else
            return cli_fail(CLI_EXIT_INPUT, "unknown option '%.40s' (see stickslip --help)", argv[i]);
        if (st)
            return st;
    }
    if (c.help) {
        return cli_print_help(help, cli_common_help);
    }
    if (!(duration > 0.0) || !isfinite(duration))
        return cli_fail(CLI_EXIT_INPUT, "--duration %g: must be a finite number > 0 (s)", duration);
    if (!(dt > 0.0) || dt > duration)
        return cli_fail(CLI_EXIT_INPUT, "--dt %g: must be > 0 and at most --duration %g (s)", dt, duration);
    ss_run_options opts;
    memset(&opts, 0, sizeof opts);
    opts.start.kind = SS_START_PAPER;
    opts.duration = duration;
    opts.dt = dt;
    if (cli_history_grid_rows(&opts) > CLI_MAX_ROWS)
        return cli_fail(CLI_EXIT_INPUT, "--duration %g with --dt %g would write more than %.0e rows per case",
                        duration, dt, CLI_MAX_ROWS);

    ss_params p;
    ss_cycle cycles[SS_MAX_CASES];
    double critical[8];
    size_t n_models = ss_damping_model_count();
    int st = cli_load_params(&c, &p);
    if (!st && p.string_model == SS_STRING_DISTRIBUTED)
        return cli_fail(CLI_EXIT_INPUT, "study: the paper's study is of the pendulum (string.model = pendulum); for "
                        "the distributed string use simulate and params with --model distributed");
    if (!st && p.string_model == SS_STRING_LUMPED)
        return cli_fail(CLI_EXIT_INPUT, "study: the paper's study is of the pendulum (string.model = pendulum); for "
                        "the lumped string use cycle, simulate, plot, map or critical with --model lumped");
    if (!st)
        st = cli_cycles_compute(&p, cycles);
    for (size_t m = 0; !st && m < n_models && m < 8; m++)
        st = cli_critical_compute(&p, ss_damping_model_at(m), &critical[m]);
    if (st)
        return st;

    const char *dir = c.output ? c.output : "stickslip-out";
    if ((st = make_dir(dir)))
        return st;
    char files[SS_MAX_CASES][4200];
    for (size_t i = 0; i < p.n_cases; i++) {
        case_file(&p, i, dir, files[i], sizeof files[i]);
        ss_system sys = ss_params_system(&p, i);
        if ((st = cli_history_write(files[i], &sys, &opts)))
            return st;
    }
    char title[256];
    cli_figures figs;
    cli_figures_title(&c, &p, title, sizeof title);
    if ((st = cli_figures_write(&figs, dir, &p, &opts, title, cli_is_paper_default(&c), figure_formats)))
        return st;

    double arm = p.friction_from_torques ? NAN : p.wob * p.effective_radius;
    if (c.json) {
        cJSON *root = cJSON_CreateObject();
        cJSON_AddItemToObject(root, "params", cli_params_json(&p));
        cJSON *cy = cli_cycles_json(&p, cycles);
        cJSON_AddItemToObject(root, "cases", cJSON_DetachItemFromObject(cy, "cases"));
        cJSON_Delete(cy);
        cJSON *crit = cJSON_AddObjectToObject(root, "critical");
        for (size_t m = 0; m < n_models && m < 8; m++) {
            cJSON *o = cJSON_AddObjectToObject(crit, ss_damping_model_at(m)->name);
            cli_json_number(o, "delta_mu", critical[m] / arm);
            cli_json_number(o, "mu_s", p.mu_k + critical[m] / arm);
            cli_json_quantity(o, "delta_torque", CLI_Q_TORQUE, critical[m]);
        }
        cJSON *fl = cJSON_AddArrayToObject(root, "files");
        for (size_t i = 0; i < p.n_cases; i++)
            cJSON_AddItemToArray(fl, cJSON_CreateString(files[i]));
        return cli_json_print(root);
    }

    int paper = cli_is_paper_default(&c);
    printf("stickslip %s: %s\n\n", STICKSLIP_VERSION,
           paper ? "the study of Tang et al. (Arab J Sci Eng 2015) on its own case (Sect. 3.1)"
                 : "the study on the given configuration");
    cli_params_print(&p, paper);
    printf("\n");
    cli_cycles_print(&p, cycles, paper);
    printf("\nCritical friction difference (Sect. 4): stick-slip above it\n");
    for (size_t m = 0; m < n_models && m < 8; m++) {
        const ss_damping_model *model = ss_damping_model_at(m);
        printf("  %-14s", model->name);
        if (!isfinite(critical[m]))
            printf("none: no stick-slip at any difference (damping ratio >= 1)");
        else if (p.friction_from_torques)
            printf("T_S - T_K = %.6g %s", cli_units_value(cli_units_in_use(), CLI_Q_TORQUE, critical[m]),
                   cli_units_label(cli_units_in_use(), CLI_Q_TORQUE));
        else
            printf("mu_S - mu_K = %.5g", critical[m] / arm);
        if (paper && strcmp(model->name, "paper") == 0)
            printf("   (paper: 0.236)");
        if (model == p.model)
            printf("   <- model in use");
        printf("\n");
    }
    printf("  (paper: the published solution's reading of Eq. 13; viscous-bit, kelvin-voigt: the\n"
           "  consistent readings. docs/model.md explains why they differ.)\n");
    printf("\nTime histories, t = 0 to %g s every %g s (CSV):\n", duration, dt);
    for (size_t i = 0; i < p.n_cases; i++)
        printf("  %s\n", files[i]);
    cli_figures_print(&figs);
    return cli_finish_stdout();
}
