/* `stickslip fit`: the model fitted to a measured record (include/stickslip/fit/fit.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "cli.h"
#include "data_plot.h"
#include "output.h"

static const char help[] =
    "usage: stickslip fit -c MODEL.ini --data RECORD.csv --fit KEY[=LO:HI][,KEY...] [OPTIONS]\n"
    "\n"
    "Fits numeric config keys to a measured record by weighted least squares (GSL's trust region,\n"
    "Levenberg-Marquardt with geodesic acceleration): the model runs from rest at the record's first\n"
    "time and is compared at the record's own times over the window, each target series normalised\n"
    "by its measured range there (NRMSE = RMS error / range). The record is a CSV with a header: t\n"
    "(or time) and any of drive_speed, bit_speed, bit_torque, surface_torque, drive_torque, wob, with\n"
    "units in the headings (bit_speed[rpm], surface_torque_kft_lbf) or SI; a simulate CSV is one.\n"
    "Prints the fitted values with standard errors (from the Jacobian at the optimum; a value the\n"
    "data do not determine is flagged), their correlations, the NRMSE of each target beside the\n"
    "baseline \"the bit turns with the top drive\", and the stick fraction, period and peak bit speed\n"
    "of record and model. docs/fit.md derives it all.\n"
    "JSON keys: record, string_model, targets, parameters [{key, value, std_error, start,\n"
    "identified}], correlation, lags_s, fit {window_s, samples, nrmse_<target>,\n"
    "baseline_nrmse_bit_speed, cost, iterations, model_runs, starts, converged, stop_reason,\n"
    "stuck_speed_rad_s, measured {stick_fraction, period_s, peak_bit_speed_rad_s, breakaways},\n"
    "model {...}},\n"
    "validation {the same, without cost and iterations} with --validate.\n"
    "\n"
    "options:\n"
    "  --data FILE           the record (required)\n"
    "  --fit KEYS            the free keys, comma-separated, each with optional bounds KEY=LO:HI\n"
    "                        (friction.mu_s=0.3:1.5); repeatable\n"
    "  --window A:B          the record's times to fit over, s (default: the whole record)\n"
    "  --target CHANNELS     the channels to compare, comma-separated (default: every channel of the\n"
    "                        record the model simulates; drive_speed not under --drive measured)\n"
    "  --drive measured      the record's drive_speed drives the model (default: the config's drive)\n"
    "  --cutoff HZ           low-pass both series (2nd-order Butterworth, zero phase) before comparing\n"
    "  --lag CHANNEL         fit a time shift of that channel (|lag| <= --max-lag, default 0.25 s)\n"
    "  --starts N            optimisations from N starting points (default 4: the config's or a closed\n"
    "                        form's values, then Sobol' points)\n"
    "  --iterations N        per start (default 100)\n"
    "  --method NAME         lmaccel (default), lm or dogleg\n"
    "  --model-dt S          the model's sampling step (default: the record's, at most 1 ms)\n"
    "  --validate A:B        run the fitted model over a second window and report the same measures\n"
    "  --series FILE         CSV of the window's measured and fitted series (t_s, <target>_measured,\n"
    "                        <target>_model)\n"
    "  --image FILE          a figure of the measured and fitted speed over the window (bit_speed,\n"
    "                        else drive_speed, else the first target; .svg, .png or .pdf)\n"
    "  --loop-image FILE     the torque-speed loop: torque (bit_torque, else surface_torque, else\n"
    "                        drive_torque) against bit speed, measured dots, model line\n"
    "  --case N              which friction.mu_s value (default 1)\n"
    "  -o FILE               the fitted config as INI (runs with cycle, simulate, ...)\n"
    "%s";

typedef struct fit_cli {
    const char *data, *series, *image, *loop_image;
    ss_fit_options o;
    double validate[2];
    int targets_given;
} fit_cli;

static int parse_span(const char *opt, const char *text, double span[2])
{
    char *end;
    span[0] = strtod(text, &end);
    if (end == text || *end != ':')
        return cli_fail(CLI_EXIT_INPUT, "%s '%.40s': must be START:END in seconds", opt, text);
    const char *b = end + 1;
    span[1] = strtod(b, &end);
    if (end == b || *end || !isfinite(span[0]) || !isfinite(span[1]) || !(span[1] > span[0]))
        return cli_fail(CLI_EXIT_INPUT, "%s '%.40s': must be START:END in seconds, END after START", opt, text);
    return 0;
}

static int add_param(ss_fit_options *o, const char *item, size_t len, int lag)
{
    if (o->n_params == SS_FIT_MAX_PARAMS)
        return cli_fail(CLI_EXIT_INPUT, "--fit: at most %d free parameters (lags included)", SS_FIT_MAX_PARAMS);
    char text[160];
    if (len == 0 || len >= sizeof text - 8)
        return cli_fail(CLI_EXIT_INPUT, "%s: an empty or over-long name", lag ? "--lag" : "--fit");
    ss_fit_param *p = &o->param[o->n_params];
    p->lo = -INFINITY;
    p->hi = INFINITY;
    p->start = NAN;
    snprintf(text, sizeof text, "%s%.*s", lag ? "lag." : "", (int)len, item);
    char *eq = strchr(text, '=');
    if (eq) {
        *eq = '\0';
        char *end;
        p->lo = strtod(eq + 1, &end);
        char *b = end + 1;
        if (end == eq + 1 || *end != ':' || (p->hi = strtod(b, &end), end == b) || *end || isnan(p->lo) ||
            isnan(p->hi) || !(p->hi > p->lo))
            return cli_fail(CLI_EXIT_INPUT, "--fit %s=%.40s: bounds must be LO:HI with LO < HI", text, eq + 1);
    }
    if (strlen(text) >= SS_FIT_KEY_MAX)
        return cli_fail(CLI_EXIT_INPUT, "--fit %.60s: key too long", text);
    snprintf(p->key, sizeof p->key, "%.*s", SS_FIT_KEY_MAX - 1, text);
    o->n_params++;
    return 0;
}

static int add_list(ss_fit_options *o, const char *list, int lag)
{
    for (const char *s = list;;) {
        const char *comma = strchr(s, ',');
        size_t len = comma ? (size_t)(comma - s) : strlen(s);
        int st = add_param(o, s, len, lag);
        if (st)
            return st;
        if (!comma)
            return 0;
        s = comma + 1;
    }
}

static int parse_targets(ss_fit_options *o, const char *list)
{
    char buf[256];
    snprintf(buf, sizeof buf, "%s", list);
    for (char *tok = strtok(buf, ","); tok; tok = strtok(NULL, ",")) {
        int c = ss_channel_find(tok);
        if (c < 0 || c == SS_CHANNEL_WOB)
            return cli_fail(CLI_EXIT_INPUT, "--target %.40s: no such channel (bit_speed, bit_torque, surface_torque, "
                            "drive_torque, drive_speed)", tok);
        o->weight[c] = 1.0;
    }
    return 0;
}

static int whole(const char *opt, int argc, char **argv, int *i, int lo, int hi, int *v)
{
    double x;
    if (cli_number_option(argc, argv, i, &x))
        return CLI_EXIT_INPUT;
    if (!(x >= lo && x <= hi) || x != floor(x))
        return cli_fail(CLI_EXIT_INPUT, "%s %g: a whole number from %d to %d", opt, x, lo, hi);
    *v = (int)x;
    return 0;
}

static int parse_options(int argc, char **argv, cli_common *c, fit_cli *f)
{
    memset(c, 0, sizeof *c);
    memset(f, 0, sizeof *f);
    ss_fit_options_default(&f->o);
    f->validate[0] = f->validate[1] = NAN;
    for (int i = 1; i < argc; i++) {
        int r = cli_common_option(c, argc, argv, &i);
        if (r < 0)
            return CLI_EXIT_INPUT;
        if (r > 0)
            continue;
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        int st = 0, takes = 1;
        if (strcmp(a, "--data") == 0 && v) {
            f->data = v;
        } else if (strcmp(a, "--fit") == 0 && v) {
            st = add_list(&f->o, v, 0);
        } else if (strcmp(a, "--lag") == 0 && v) {
            st = add_list(&f->o, v, 1);
        } else if (strcmp(a, "--window") == 0 && v) {
            st = parse_span("--window", v, f->o.window);
        } else if (strcmp(a, "--validate") == 0 && v) {
            st = parse_span("--validate", v, f->validate);
        } else if (strcmp(a, "--target") == 0 && v) {
            f->targets_given = 1;
            st = parse_targets(&f->o, v);
        } else if (strcmp(a, "--drive") == 0 && v) {
            if (strcmp(v, "measured") == 0)
                f->o.measured_drive = 1;
            else if (strcmp(v, "config") != 0)
                st = cli_fail(CLI_EXIT_INPUT, "--drive '%.40s': must be measured or config", v);
        } else if (strcmp(a, "--method") == 0 && v) {
            if (strcmp(v, "lmaccel") == 0)
                f->o.method = SS_FIT_LMACCEL;
            else if (strcmp(v, "lm") == 0)
                f->o.method = SS_FIT_LM;
            else if (strcmp(v, "dogleg") == 0)
                f->o.method = SS_FIT_DOGLEG;
            else
                st = cli_fail(CLI_EXIT_INPUT, "--method '%.40s': must be lmaccel, lm or dogleg", v);
        } else if (strcmp(a, "--cutoff") == 0 || strcmp(a, "--max-lag") == 0 || strcmp(a, "--model-dt") == 0) {
            double x;
            if (cli_number_option(argc, argv, &i, &x))
                return CLI_EXIT_INPUT;
            takes = 0;
            if (!(x > 0.0) || !isfinite(x))
                return cli_fail(CLI_EXIT_INPUT, "%s %g: must be a positive number", a, x);
            *(a[2] == 'c' ? &f->o.cutoff : a[3] == 'a' ? &f->o.max_lag : &f->o.model_dt) = x;
        } else if (strcmp(a, "--starts") == 0) {
            st = whole(a, argc, argv, &i, 1, 64, &f->o.starts);
            takes = 0;
        } else if (strcmp(a, "--iterations") == 0) {
            st = whole(a, argc, argv, &i, 1, 100000, &f->o.max_iterations);
            takes = 0;
        } else if (strcmp(a, "--case") == 0) {
            int k = 1;
            st = whole(a, argc, argv, &i, 1, SS_MAX_CASES, &k);
            f->o.case_index = (size_t)(k - 1);
            takes = 0;
        } else if (strcmp(a, "-o") == 0 && v) {
            c->output = v;
        } else if (strcmp(a, "--series") == 0 && v) {
            f->series = v;
        } else if ((strcmp(a, "--image") == 0 || strcmp(a, "--loop-image") == 0) && v) {
            const char *dot = strrchr(v, '.');
            plot_format fmt;
            if (!dot || plot_format_parse(dot + 1, &fmt))
                return cli_fail(CLI_EXIT_INPUT, "%s '%.60s': the name must end in .svg, .png or .pdf", a, v);
            *(a[2] == 'i' ? &f->image : &f->loop_image) = v;
        } else if (!v && a[0] == '-') {
            return cli_fail(CLI_EXIT_INPUT, "option %s needs a value", a);
        } else {
            return cli_fail(CLI_EXIT_INPUT, "fit: unknown argument '%.60s' (stickslip fit --help)", a);
        }
        if (st)
            return st;
        if (takes)
            i++;
    }
    if (c->help)
        return 0;
    if (!f->data)
        return cli_fail(CLI_EXIT_INPUT, "fit: --data RECORD.csv is required (the measured record)");
    if (f->o.n_params == 0)
        return cli_fail(CLI_EXIT_INPUT, "fit: --fit KEY[,KEY...] is required (the keys to fit)");
    return 0;
}

/* The default targets: every channel the record has and the model simulates. */
static void default_targets(ss_fit_options *o, const ss_record *r)
{
    for (int ch = 0; ch < SS_CHANNEL_COUNT; ch++)
        if (r->v[ch] && ch != SS_CHANNEL_WOB && !(ch == SS_CHANNEL_DRIVE_SPEED && o->measured_drive))
            o->weight[ch] = 1.0;
}

static const char *model_name(const ss_config *cfg)
{
    const char *m = ss_config_name_value(cfg, "string.model");
    return m ? m : "pendulum";
}

static cJSON *stats_json(const ss_fit_stats *s)
{
    cJSON *o = cJSON_CreateObject();
    cli_json_number(o, "stick_fraction", s->stick_fraction);
    cli_json_number(o, "period_s", s->period);
    cli_json_number(o, "peak_bit_speed_rad_s", s->peak_bit_speed);
    cJSON_AddNumberToObject(o, "breakaways", (double)s->breakaways);
    return o;
}

static cJSON *quality_json(const ss_fit_quality *q)
{
    cJSON *o = cJSON_CreateObject();
    cJSON *w = cJSON_AddArrayToObject(o, "window_s");
    cJSON_AddItemToArray(w, cli_json_number_item(q->t0));
    cJSON_AddItemToArray(w, cli_json_number_item(q->t1));
    cJSON_AddNumberToObject(o, "samples", (double)q->samples);
    char key[64];
    for (int c = 0; c < SS_CHANNEL_COUNT; c++)
        if (!isnan(q->nrmse[c])) {
            snprintf(key, sizeof key, "nrmse_%s", ss_channel_name(c));
            cli_json_number(o, key, q->nrmse[c]);
        }
    cli_json_number(o, "baseline_nrmse_bit_speed", q->baseline_nrmse_bit_speed);
    cli_json_number(o, "stuck_speed_rad_s", q->stuck_speed);
    cJSON_AddItemToObject(o, "measured", stats_json(&q->measured));
    cJSON_AddItemToObject(o, "model", stats_json(&q->model));
    return o;
}

static cJSON *result_json(const fit_cli *f, const ss_config *cfg, const ss_fit_result *r, const ss_fit_quality *val)
{
    cJSON *root = cJSON_CreateObject();
    cJSON_AddStringToObject(root, "record", f->data);
    cJSON_AddStringToObject(root, "string_model", model_name(cfg));
    cJSON *t = cJSON_AddArrayToObject(root, "targets");
    for (int c = 0; c < SS_CHANNEL_COUNT; c++)
        if (f->o.weight[c] > 0.0)
            cJSON_AddItemToArray(t, cJSON_CreateString(ss_channel_name(c)));
    cJSON *ps = cJSON_AddArrayToObject(root, "parameters");
    for (size_t j = 0; j < r->n; j++) {
        cJSON *p = cJSON_CreateObject();
        cJSON_AddStringToObject(p, "key", r->key[j]);
        cli_json_number(p, "value", r->value[j]);
        cli_json_number(p, "std_error", r->std_error[j]);
        cli_json_number(p, "start", r->start[j]);
        cJSON_AddBoolToObject(p, "identified", r->identified[j]);
        cJSON_AddItemToArray(ps, p);
    }
    cJSON *cm = cJSON_AddArrayToObject(root, "correlation");
    for (size_t a = 0; a < r->n; a++) {
        cJSON *row = cJSON_CreateArray();
        for (size_t b = 0; b < r->n; b++)
            cJSON_AddItemToArray(row, cli_json_number_item(r->correlation[a][b]));
        cJSON_AddItemToArray(cm, row);
    }
    cJSON *lags = cJSON_AddObjectToObject(root, "lags_s");
    for (size_t j = 0; j < r->n; j++)
        if (strncmp(r->key[j], "lag.", 4) == 0)
            cli_json_number(lags, r->key[j] + 4, r->value[j]);
    cJSON *fit = quality_json(&r->quality);
    cli_json_number(fit, "cost", r->cost);
    cJSON_AddNumberToObject(fit, "iterations", (double)r->iterations);
    cJSON_AddNumberToObject(fit, "model_runs", (double)r->evaluations);
    cJSON_AddNumberToObject(fit, "starts", (double)r->starts_run);
    cJSON_AddBoolToObject(fit, "converged", r->converged);
    cJSON_AddStringToObject(fit, "stop_reason", r->stop_reason);
    cJSON_AddItemToObject(root, "fit", fit);
    if (val)
        cJSON_AddItemToObject(root, "validation", quality_json(val));
    return root;
}

static void print_stats(const char *what, const ss_fit_stats *s)
{
    char sf[32], per[32], peak[32];
    const cli_units *u = cli_units_in_use();
    snprintf(sf, sizeof sf, "%.1f", s->stick_fraction * 100.0);
    if (isnan(s->period))
        snprintf(per, sizeof per, "-");
    else
        snprintf(per, sizeof per, "%.4g s", s->period);
    snprintf(peak, sizeof peak, "%.4g %s", s->peak_bit_speed * u->speed, u->speed_label);
    printf("    %-9s stuck %s %% of the time, period %s, peak bit speed %s\n", what, isnan(s->stick_fraction) ? "-" : sf,
           per, isnan(s->peak_bit_speed) ? "-" : peak);
}

static void print_quality(const char *title, const ss_fit_quality *q)
{
    printf("%s %.6g to %.6g s (%zu samples):\n", title, q->t0, q->t1, q->samples);
    for (int c = 0; c < SS_CHANNEL_COUNT; c++)
        if (!isnan(q->nrmse[c]))
            printf("    NRMSE %-15s %.4f\n", ss_channel_name(c), q->nrmse[c]);
    if (!isnan(q->baseline_nrmse_bit_speed))
        printf("    NRMSE of \"the bit turns with the top drive\" (bit_speed): %.4f\n", q->baseline_nrmse_bit_speed);
    if (!isnan(q->measured.stick_fraction))
        print_stats("record:", &q->measured);
    print_stats("model:", &q->model);
}

static void print_result(const fit_cli *f, const ss_config *cfg, const ss_fit_result *r, const ss_fit_quality *val)
{
    printf("fit of %zu parameter%s to %s (%s model)\n", r->n, r->n == 1 ? "" : "s", f->data, model_name(cfg));
    for (size_t j = 0; j < r->n; j++) {
        char err[48];
        if (isfinite(r->std_error[j]))
            snprintf(err, sizeof err, "+- %.3g", r->std_error[j]);
        else
            snprintf(err, sizeof err, "+- inf");
        printf("  %-28s %-14.6g %-14s%s\n", r->key[j], r->value[j], err,
               r->identified[j] ? "" : "  not determined by these data");
    }
    for (size_t a = 0; a < r->n; a++)
        for (size_t b = a + 1; b < r->n; b++)
            if (fabs(r->correlation[a][b]) > 0.9)
                printf("  correlation %s / %s: %.4f\n", r->key[a], r->key[b], r->correlation[a][b]);
    char how[120];
    snprintf(how, sizeof how, "stopped (GSL: %.80s)", r->stop_reason);
    printf("  %s after %zu iterations (best of %d start%s, %zu model runs), cost %.4g\n",
           r->converged ? "converged" : how, r->iterations, r->starts_run,
           r->starts_run == 1 ? "" : "s", r->evaluations, r->cost);
    print_quality("fit window", &r->quality);
    if (val)
        print_quality("validation window", val);
}

static int write_ini(const char *path, const ss_config *fitted)
{
    char *text;
    ss_error err;
    if (ss_config_format_ini(fitted, &text, &err))
        return cli_fail(CLI_EXIT_IO, "%s", err.message);
    cli_output out;
    int st = cli_output_open(&out, path);
    if (!st) {
        fputs("; stickslip fit: the fitted config\n", out.fp);
        fputs(text, out.fp);
        st = cli_output_commit(&out);
    }
    free(text);
    return st;
}

static const char *const channel_label[SS_CHANNEL_COUNT] = {"top-drive speed", "bit speed", "bit torque",
                                                              "surface torque", "motor torque", "WOB"};

static int first_of(const ss_fit_series *s, const int *order, int n)
{
    for (int k = 0; k < n; k++)
        if (s->model[order[k]])
            return order[k];
    return -1;
}

static int render(const data_plot *d, const char *path)
{
    plot_format fmt;
    const char *dot = strrchr(path, '.');
    plot_format_parse(dot + 1, &fmt); /* checked when parsed */
    return data_plot_render(d, fmt, path);
}

/* The measured and fitted series of one channel against time. */
static int draw_series(const fit_cli *f, const ss_fit_series *s, const char *path)
{
    static const int order[] = {SS_CHANNEL_BIT_SPEED, SS_CHANNEL_DRIVE_SPEED, SS_CHANNEL_BIT_TORQUE,
                                SS_CHANNEL_SURFACE_TORQUE, SS_CHANNEL_DRIVE_TORQUE};
    int c = first_of(s, order, 5);
    const cli_units *u = cli_units_in_use();
    int speed = c == SS_CHANNEL_BIT_SPEED || c == SS_CHANNEL_DRIVE_SPEED;
    double scale = speed ? u->speed : u->torque;
    double *buf = malloc(2 * s->n * sizeof *buf);
    if (!buf)
        return cli_fail(CLI_EXIT_IO, "out of memory for the figure");
    data_plot d;
    memset(&d, 0, sizeof d);
    d.n = s->n;
    d.x = s->t;
    for (size_t i = 0; i < s->n; i++) {
        buf[i] = s->measured[c][i] * scale;
        buf[s->n + i] = s->model[c][i] * scale;
    }
    const char *unit = speed ? u->speed_label : u->torque_label;
    snprintf(d.series[0].label, sizeof d.series[0].label, "measured");
    d.series[0].y = buf;
    d.series[0].dots = 1;
    snprintf(d.series[1].label, sizeof d.series[1].label, "fitted model");
    d.series[1].y = buf + s->n;
    d.n_series = 2;
    snprintf(d.xlabel, sizeof d.xlabel, "time [s]");
    snprintf(d.ylabel, sizeof d.ylabel, "%s [%s]", channel_label[c], unit);
    snprintf(d.title, sizeof d.title, "Fit: measured and fitted %s", channel_label[c]);
    snprintf(d.caption, sizeof d.caption, "%.200s", f->data);
    int st = render(&d, path);
    free(buf);
    return st;
}

/* Torque against bit speed: the loop a memoryless friction law cannot open. */
static int draw_loop(const fit_cli *f, const ss_fit_series *s, const char *path)
{
    static const int torques[] = {SS_CHANNEL_BIT_TORQUE, SS_CHANNEL_SURFACE_TORQUE, SS_CHANNEL_DRIVE_TORQUE};
    int tq = first_of(s, torques, 3);
    if (tq < 0 || !s->model[SS_CHANNEL_BIT_SPEED])
        return cli_fail(CLI_EXIT_INPUT, "--loop-image: needs bit_speed and a torque (bit_torque, surface_torque or "
                        "drive_torque) among the targets");
    const cli_units *u = cli_units_in_use();
    double *buf = malloc(4 * s->n * sizeof *buf);
    if (!buf)
        return cli_fail(CLI_EXIT_IO, "out of memory for the figure");
    data_plot d;
    memset(&d, 0, sizeof d);
    d.n = s->n;
    d.x = buf;
    for (size_t i = 0; i < s->n; i++) {
        buf[i] = s->measured[SS_CHANNEL_BIT_SPEED][i] * u->speed;
        buf[s->n + i] = s->measured[tq][i] * u->torque;
        buf[2 * s->n + i] = s->model[SS_CHANNEL_BIT_SPEED][i] * u->speed;
        buf[3 * s->n + i] = s->model[tq][i] * u->torque;
    }
    snprintf(d.series[0].label, sizeof d.series[0].label, "measured");
    d.series[0].y = buf + s->n;
    d.series[0].dots = 1;
    snprintf(d.series[1].label, sizeof d.series[1].label, "fitted model");
    d.series[1].x = buf + 2 * s->n;
    d.series[1].y = buf + 3 * s->n;
    d.n_series = 2;
    snprintf(d.xlabel, sizeof d.xlabel, "bit speed [%s]", u->speed_label);
    snprintf(d.ylabel, sizeof d.ylabel, "%s [%s]", channel_label[tq], u->torque_label);
    snprintf(d.title, sizeof d.title, "Fit: %s against bit speed", channel_label[tq]);
    snprintf(d.caption, sizeof d.caption, "%.200s", f->data);
    int st = render(&d, path);
    free(buf);
    return st;
}

static int write_series(const char *path, const ss_fit_series *s)
{
    cli_output out;
    int st = cli_output_open(&out, path);
    if (st)
        return st;
    fputs("t_s", out.fp);
    static const char *const units[SS_CHANNEL_COUNT] = {"rad_s", "rad_s", "Nm", "Nm", "Nm", "N"};
    for (int c = 0; c < SS_CHANNEL_COUNT; c++)
        if (s->model[c])
            fprintf(out.fp, ",%s_measured_%s,%s_model_%s", ss_channel_name(c), units[c], ss_channel_name(c),
                    units[c]);
    fputc('\n', out.fp);
    char num[32];
    for (size_t i = 0; i < s->n; i++) {
        cli_format_double(num, sizeof num, s->t[i]);
        fputs(num, out.fp);
        for (int c = 0; c < SS_CHANNEL_COUNT; c++) {
            if (!s->model[c])
                continue;
            cli_format_double(num, sizeof num, s->measured[c][i]);
            fprintf(out.fp, ",%s", num);
            cli_format_double(num, sizeof num, s->model[c][i]);
            fprintf(out.fp, ",%s", num);
        }
        fputc('\n', out.fp);
    }
    return cli_output_commit(&out);
}

int cli_cmd_fit(int argc, char **argv)
{
    cli_common c;
    fit_cli f;
    int st = parse_options(argc, argv, &c, &f);
    if (c.help)
        return cli_print_help(help, cli_common_help);
    if (st)
        return st;
    ss_config *cfg = NULL;
    if ((st = cli_load_config(&c, &cfg)))
        return st;
    ss_record *rec = NULL;
    ss_error err;
    if (ss_record_read_csv(f.data, &rec, &err)) {
        st = cli_fail(err.status == SS_ERR_IO ? CLI_EXIT_IO : CLI_EXIT_INPUT, "%s", err.message);
        ss_config_free(&cfg);
        return st;
    }
    if (!f.targets_given)
        default_targets(&f.o, rec);
    ss_fit_result r;
    ss_fit_quality val;
    int validated = 0;
    ss_fit_series series;
    memset(&series, 0, sizeof series);
    if (ss_fit_run(cfg, rec, &f.o, &r, &err)) {
        st = cli_config_fail(&c, &err);
    } else {
        if (!isnan(f.validate[0])) {
            if (ss_fit_evaluate(r.fitted, rec, &f.o, f.validate[0], f.validate[1], r.lag, &val, NULL, &err))
                st = cli_config_fail(&c, &err);
            else
                validated = 1;
        }
        int want_series = f.series || f.image || f.loop_image;
        if (!st && want_series &&
            ss_fit_evaluate(r.fitted, rec, &f.o, r.quality.t0, r.quality.t1, r.lag, &r.quality, &series, &err))
            st = cli_config_fail(&c, &err);
        if (!st && f.series)
            st = write_series(f.series, &series);
        if (!st && f.image)
            st = draw_series(&f, &series, f.image);
        if (!st && f.loop_image)
            st = draw_loop(&f, &series, f.loop_image);
        if (!st && c.output)
            st = write_ini(c.output, r.fitted);
        if (!st) {
            if (c.json)
                st = cli_json_print(result_json(&f, cfg, &r, validated ? &val : NULL));
            else
                print_result(&f, cfg, &r, validated ? &val : NULL);
        }
        ss_fit_result_free(&r);
    }
    ss_fit_series_free(&series);
    ss_record_free(&rec);
    ss_config_free(&cfg);
    return st ? st : cli_finish_stdout();
}
