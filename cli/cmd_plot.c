/*
 * `stickslip plot`: one figure - a single one of the paper's Figs. 2-6 or
 * the summary sheet of all five - drawn either from the configuration (every
 * friction case simulated through the library, like the study) or from CSV
 * files written by `simulate`, overlaid in the order given; for the
 * distributed string also its depth profiles at chosen times and the time x
 * depth picture of its speed (depth_plot.h).
 */
#include <math.h>
#include <string.h>

#include "cli.h"
#include "data_plot.h"
#include "depth_plot.h"
#include "figures.h"
#include "plot.h"

static const char help[] =
    "usage: stickslip plot [OPTIONS] [FILE.csv ...]\n"
    "       stickslip plot --data FILE.csv --x COL --y COL[,COL...] [-o FILE] [--size WxH] [--dpi N]\n"
    "\n"
    "Draws one figure with PLplot: the paper's Figs. 2-6 (relative angular displacement, driving\n"
    "torque, frictional torque, relative angular velocity, phase trajectory with the stick line)\n"
    "or a summary sheet of all five, every friction case overlaid in the paper's colours. The\n"
    "curves come from the configuration (-c, -s: every case simulated, as in the study) or, when\n"
    "files are given, from CSV time histories written by 'stickslip simulate', one curve each.\n"
    "With string.model = lumped (--model lumped, or such a CSV) the bit is measured relative to\n"
    "the top drive instead of the table, each case runs from rest, and the stick line is drawn\n"
    "at minus the drive speed when the drive turns at a constant one (drive.mode = speed).\n"
    "Axes are in the units of --units (or output.units): speeds in rad/s or rpm, torques in N m\n"
    "or kft.lbf. Only the paper's own case carries its figure numbers and its name.\n"
    "The distributed string (--model distributed, or its simulate CSV) draws the same figures as\n"
    "the lumped one, and from the configuration two more of one friction case (--case):\n"
    "  --what profile --at T1,T2,...  torque and speed against measured depth (md downwards) at\n"
    "      those times, one colour each (at most 10), stuck stretches drawn heavy and black in a\n"
    "      strip beside them;\n"
    "  --what depth-time  the speed over time (across) and depth (down), stuck cells black, a\n"
    "      colour bar in rad/s; at most 1000 x 500 cells (every m-th sample, evenly spread nodes).\n"
    "\n"
    "options:\n"
    "  --what W              displacement, torque, friction, velocity, phase, all (the summary\n"
    "                        sheet; the default); the rig's quantities surface-torque,\n"
    "                        drive-speed (top drive or table), bit-speed (both in rpm) and rig\n"
    "                        (the three on one sheet); profile or depth-time (distributed string)\n"
    "  --at T1,T2,...        --what profile: the profiles' times in s, increasing, <= --duration\n"
    "  --case N              --what profile, depth-time: the friction case (1 = first, default)\n"
    "  --format F            svg, png or pdf (default: from -o's extension, else svg)\n"
    "  -o FILE               output file (default: fig2-displacement.svg ... fig6-phase.svg,\n"
    "                        summary.svg, profile.svg or depth-time.svg in the current folder,\n"
    "                        with the format's extension)\n"
    "  --title TEXT          the line naming the case set under the figure's title\n"
    "  --size WxH            the page in px at 96 dpi (default: the figure's own, 1000x700 or\n"
    "                        1500x960), the figure scaled to fit it; SVG and PDF in pt\n"
    "  --dpi N               PNG resolution (default 96): WxH x N/96 pixels, text and lines alike\n"
    "  --data FILE.csv       draw a CSV of your own (a rig log): --x COL against --y COL[,COL...]\n"
    "                        (at most 10), each a header name with or without its unit\n"
    "                        ('bit speed [rpm]', 'torque (kft.lbf)', bit_speed_rpm) or a column\n"
    "                        number; separator ',', ';' or tab; blank, NaN, NA and -999.25 cells\n"
    "                        are gaps; an ISO 8601 time column (2026-12-19T10:00:00Z) becomes\n"
    "                        seconds since its first row; '#' lines are comments\n"
    "  --duration S          simulated time in seconds (default 20; not with CSV files)\n"
    "  --dt S                sampling step in seconds (default 0.001; not with CSV files)\n"
    "%s";

static int text_option(int argc, char **argv, int *i, const char **value, const char *allowed)
{
    if (*i + 1 >= argc)
        return cli_fail(CLI_EXIT_INPUT, "option %s needs a value%s%s", argv[*i], allowed ? ": " : "",
                        allowed ? allowed : "");
    *value = argv[++*i];
    return 0;
}

/* The format named by the extension of path, or -1. */
static int format_of(const char *path)
{
    const char *dot = path ? strrchr(path, '.') : NULL;
    plot_format fmt;
    if (dot && !strchr(dot, '/') && plot_format_parse(dot + 1, &fmt) == 0)
        return (int)fmt;
    return -1;
}

/* The format: --format, else -o's extension, else SVG; an extension that
 * names no format we draw is a mistake, not an SVG by another name. 0, or
 * an exit status (reported). */
static int output_format(const char *format, const char *output, const char *dpi, plot_format *fmt)
{
    *fmt = PLOT_SVG;
    if (format) {
        if (plot_format_parse(format, fmt))
            return cli_fail(CLI_EXIT_INPUT, "--format '%.40s': must be svg, png or pdf", format);
    } else if (format_of(output) >= 0) {
        *fmt = (plot_format)format_of(output);
    } else if (output) {
        const char *base = strrchr(output, '/') ? strrchr(output, '/') + 1 : output;
        const char *dot = strrchr(base, '.');
        if (dot && dot != base)
            return cli_fail(CLI_EXIT_INPUT, "-o '%.60s': %.10s is not a format plot draws: .svg, .png or .pdf (or "
                                            "--format F)",
                            output, dot);
    }
    if (dpi && *fmt != PLOT_PNG)
        return cli_fail(CLI_EXIT_INPUT, "--dpi %.20s: the resolution of a PNG; %s is drawn to scale (--size sets "
                        "its page)", dpi, plot_format_name(*fmt));
    return 0;
}

/* plot --data FILE --x COL --y COL[,COL]: a user's CSV as curves. The
 * options of the other figures do not apply. Exit status. */
static int data_figure(const cli_common *c, const char *data, const char *x_col, const char *y_cols, size_t n_files,
                       int figure_options, const char *format, const char *dpi, const char *title)
{
    if (!x_col || !y_cols)
        return cli_fail(CLI_EXIT_INPUT, "--data %.60s needs --x COL and --y COL[,COL...] (columns of its header)",
                        data);
    if (n_files || c->config_path || c->n_overrides || c->model_override[0] || c->elements_override[0])
        return cli_fail(CLI_EXIT_INPUT, "--data: draws the file's own columns; give no configuration (-c, -s, "
                        "--model) and no simulate CSV with it");
    if (figure_options)
        return cli_fail(CLI_EXIT_INPUT, "--data: --what, --at, --case, --duration and --dt are options of the "
                        "simulated figures, not of --data");
    plot_format fmt;
    if (output_format(format, c->output, dpi, &fmt))
        return CLI_EXIT_INPUT;
    data_plot d;
    int st = data_plot_read(&d, data, x_col, y_cols);
    if (st)
        return st;
    const char *base = strrchr(data, '/') ? strrchr(data, '/') + 1 : data;
    char name[200];
    cli_figures_escape(base, name, sizeof name);
    snprintf(d.caption, sizeof d.caption, "%s", name);
    if (title)
        cli_figures_escape(title, d.title, sizeof d.title);
    else
        snprintf(d.title, sizeof d.title, "%zu rows", d.n);
    char output[4200];
    snprintf(output, sizeof output, "%s", c->output ? c->output : "");
    if (!c->output)
        snprintf(output, sizeof output, "data.%s", plot_format_name(fmt));
    st = data_plot_render(&d, fmt, output);
    data_plot_free(&d);
    return st;
}

#define WHAT_ALLOWED                                                                                       \
    "displacement, torque, friction, velocity, phase, all, surface-torque, drive-speed, bit-speed, rig, "    \
    "profile or depth-time"

/* The figures beyond plot_figure: the distributed string's along the depth. */
enum { DEPTH_NONE, DEPTH_PROFILE, DEPTH_TIME };

/* --what profile or depth-time from the config: friction case case_no's run
 * into its picture. Exit status. */
static int depth_figure(int kind, const cli_common *c, const ss_config *cfg, const ss_params *p, double case_no,
                        double duration, double dt, const double *times, size_t n_times, const char *title,
                        plot_format fmt, const char *output)
{
    if (p->string_model != SS_STRING_DISTRIBUTED)
        return cli_fail(CLI_EXIT_INPUT, "--what %s: drawn for the distributed string only (--model "
                        "distributed or string.model = distributed)", kind == DEPTH_PROFILE ? "profile" :
                        "depth-time");
    if (isnan(case_no))
        case_no = 1.0;
    if (!(case_no >= 1.0 && case_no <= (double)p->n_cases && case_no == floor(case_no)))
        return cli_fail(CLI_EXIT_INPUT, "--case %g: must be a whole number from 1 to %zu (friction cases)", case_no,
                        p->n_cases);
    size_t i = (size_t)case_no - 1;
    int st;
    if (kind == DEPTH_PROFILE) {
        depth_profiles d;
        st = depth_profiles_simulate(&d, c, cfg, p, i, duration, dt, times, n_times);
        if (!st && title)
            cli_figures_escape(title, d.title, sizeof d.title);
        if (!st)
            st = depth_profiles_render(&d, fmt, output);
        depth_profiles_free(&d);
    } else {
        depth_time d;
        st = depth_time_simulate(&d, c, cfg, p, i, duration, dt);
        if (!st && title)
            cli_figures_escape(title, d.title, sizeof d.title);
        if (!st)
            st = depth_time_render(&d, fmt, output);
        depth_time_free(&d);
    }
    return st;
}

int cli_cmd_plot(int argc, char **argv)
{
    cli_common c;
    memset(&c, 0, sizeof c);
    double duration = 20.0, dt = 1e-3;
    int timing = 0;
    double case_no = NAN;
    const char *what = NULL, *format = NULL, *title = NULL, *at = NULL;
    const char *data = NULL, *x_col = NULL, *y_cols = NULL, *dpi = NULL;
    const char *files[SS_MAX_CASES];
    size_t n_files = 0;
    for (int i = 1; i < argc; i++) {
        int r = cli_common_option(&c, argc, argv, &i);
        if (r < 0)
            return CLI_EXIT_INPUT;
        if (r == 1)
            continue;
        const char *a = argv[i];
        int st = 0;
        if (strcmp(a, "--duration") == 0) {
            st = cli_number_option(argc, argv, &i, &duration);
            timing = 1;
        } else if (strcmp(a, "--dt") == 0) {
            st = cli_number_option(argc, argv, &i, &dt);
            timing = 1;
        } else if (strcmp(a, "--case") == 0) {
            st = cli_number_option(argc, argv, &i, &case_no);
        } else if (strcmp(a, "--what") == 0)
            st = text_option(argc, argv, &i, &what, WHAT_ALLOWED);
        else if (strcmp(a, "--at") == 0)
            st = text_option(argc, argv, &i, &at, "times in s separated by commas");
        else if (strcmp(a, "--format") == 0)
            st = text_option(argc, argv, &i, &format, "svg, png or pdf");
        else if (strcmp(a, "--title") == 0)
            st = text_option(argc, argv, &i, &title, NULL);
        else if (strcmp(a, "--data") == 0)
            st = text_option(argc, argv, &i, &data, "a CSV file with a header");
        else if (strcmp(a, "--x") == 0)
            st = text_option(argc, argv, &i, &x_col, "a column of --data's header (name or number)");
        else if (strcmp(a, "--y") == 0)
            st = text_option(argc, argv, &i, &y_cols, "columns of --data's header, separated by commas");
        else if (strcmp(a, "--size") == 0 || strcmp(a, "--dpi") == 0) {
            if (strcmp(a, "--dpi") == 0 && i + 1 < argc)
                dpi = argv[i + 1];
            if (cli_page_option(argc, argv, &i) < 0)
                return CLI_EXIT_INPUT;
        }
        else if (a[0] == '-' && a[1] != '\0')
            return cli_fail(CLI_EXIT_INPUT, "plot: unknown option '%.40s' (see stickslip plot --help)", a);
        else if (n_files == SS_MAX_CASES)
            return cli_fail(CLI_EXIT_INPUT, "plot: more than %d CSV files", SS_MAX_CASES);
        else
            files[n_files++] = a;
        if (st)
            return st;
    }
    if (c.help)
        return cli_print_help(help, cli_config_help);
    if (c.json)
        return cli_fail(CLI_EXIT_INPUT, "plot: --json is not an option of plot (it draws a figure)");
    if ((x_col || y_cols) && !data)
        return cli_fail(CLI_EXIT_INPUT, "--%s: the column of --data FILE (a CSV of your own)", x_col ? "x" : "y");
    if (data)
        return data_figure(&c, data, x_col, y_cols, n_files, what || at || !isnan(case_no) || timing, format, dpi,
                           title);
    if (!what)
        what = "all";
    plot_figure fig = PLOT_SUMMARY;
    int depth = strcmp(what, "profile") == 0 ? DEPTH_PROFILE : strcmp(what, "depth-time") == 0 ? DEPTH_TIME : DEPTH_NONE;
    if (!depth && plot_figure_parse(what, &fig))
        return cli_fail(CLI_EXIT_INPUT, "--what '%.40s': must be " WHAT_ALLOWED, what);
    double times[DEPTH_MAX_PROFILES];
    size_t n_times = 0;
    if (at && depth != DEPTH_PROFILE)
        return cli_fail(CLI_EXIT_INPUT, "--at: the times of --what profile (depth profiles), not of --what %.40s", what);
    if (depth == DEPTH_PROFILE && !at)
        return cli_fail(CLI_EXIT_INPUT, "--what profile needs --at T1,T2,... (the profiles' times in s)");
    if (at && cli_parse_times("--at", at, times, DEPTH_MAX_PROFILES, &n_times))
        return CLI_EXIT_INPUT;
    if (!isnan(case_no) && !depth)
        return cli_fail(CLI_EXIT_INPUT, "--case: picks the friction case of --what profile or depth-time (the time "
                        "series draw every case)");
    if (depth && n_files)
        return cli_fail(CLI_EXIT_INPUT, "--what %s: drawn from the configuration (the distributed string), not from "
                        "CSV files", what);
    plot_format fmt;
    if (output_format(format, c.output, dpi, &fmt))
        return CLI_EXIT_INPUT;
    if (n_files && (c.config_path || c.n_overrides))
        return cli_fail(CLI_EXIT_INPUT, "plot: give CSV files or a configuration (-c, -s), not both");
    if (n_files && timing)
        return cli_fail(CLI_EXIT_INPUT, "plot: --duration and --dt apply to a simulation, not to CSV files");
    if (!(duration > 0.0) || !isfinite(duration))
        return cli_fail(CLI_EXIT_INPUT, "--duration %g: must be a finite number > 0 (s)", duration);
    if (!(dt > 0.0) || dt > duration)
        return cli_fail(CLI_EXIT_INPUT, "--dt %g: must be > 0 and at most --duration %g (s)", dt, duration);
    if (n_times && times[n_times - 1] > duration)
        return cli_fail(CLI_EXIT_INPUT, "--at %g s is after the end of the run (--duration %g)", times[n_times - 1],
                        duration);

    char output[4200];
    if (c.output)
        snprintf(output, sizeof output, "%s", c.output);
    else
        snprintf(output, sizeof output, "%s.%s", depth ? what : plot_figure_file(fig), plot_format_name(fmt));

    plot_set set;
    plot_set_init(&set, "");
    int st = 0;
    if (n_files) {
        /* no configuration to name output.units: --units alone */
        cli_units_select(c.units ? c.units : "si", c.units != NULL);
        for (size_t i = 0; !st && i < n_files; i++)
            st = plot_set_read_csv(&set, files[i]);
        if (!st && !title) {
            char raw[80];
            int k = snprintf(raw, sizeof raw, "from ");
            for (size_t i = 0; i < n_files && (size_t)k < sizeof raw; i++)
                k += snprintf(raw + k, sizeof raw - (size_t)k, "%s%s", i ? ", " : "", files[i]);
            if ((size_t)k >= sizeof raw)
                snprintf(raw + sizeof raw - 4, 4, "...");
            cli_figures_escape(raw, set.title, sizeof set.title);
        }
    } else {
        ss_params p;
        ss_config *cfg = NULL;
        st = cli_load_config(&c, &cfg);
        if (!st)
            st = cli_resolve(&c, cfg, &p);
        if (!st && depth) {
            st = depth_figure(depth, &c, cfg, &p, case_no, duration, dt, times, n_times, title, fmt, output);
            ss_config_free(&cfg);
            return st;
        }
        if (!st && p.string_model != SS_STRING_PENDULUM) {
            /* From rest (the chain's only start), titled by the chain or
             * the distributed string. */
            st = plot_set_simulate_chain(&set, &c, cfg, &p, duration, dt);
        } else if (!st) {
            ss_run_options opts;
            memset(&opts, 0, sizeof opts);
            opts.start.kind = SS_START_PAPER;
            opts.duration = duration;
            opts.dt = dt;
            st = plot_set_simulate(&set, &p, &opts);
            set.paper = cli_is_paper_default(&c);
            if (!st && !title)
                cli_figures_title(&c, &p, set.title, sizeof set.title);
        }
        ss_config_free(&cfg);
    }
    if (!st && title)
        cli_figures_escape(title, set.title, sizeof set.title);
    set.field = cli_units_in_use()->field; /* chosen by then: --units, else the config's output.units */
    if (!st)
        st = plot_render(&set, fig, fmt, output);
    plot_set_free(&set);
    return st;
}
