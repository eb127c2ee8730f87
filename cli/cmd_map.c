/*
 * `stickslip map`: a 2-D stability map. Two config keys are swept over
 * uniform grids; each cell gets the exact limit cycle of its parameters
 * (ss_cycle_analyse): stick-slip or not, period, stick fraction, peak bit
 * speed, drive-torque range and the stick-slip severity index
 * ssi = (max - min) / (2 mean) of the bit speed over the limit cycle (the
 * mean is phi exactly, the minimum 0 when the bit sticks; 0 for steady
 * sliding). Rows are computed in parallel (OpenMP) one grid row at a time
 * and streamed, so memory does not grow with the number of cells.
 */
#include <cjson/cJSON.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "cli.h"
#include "map_image.h"
#include "output.h"

static const char help[] =
    "usage: stickslip map --x KEY=LO:HI:N --y KEY=LO:HI:N [OPTIONS]\n"
    "\n"
    "Stability map over two config keys (e.g. --x friction.mu_s=0.5:1:200 --y drive.rpm=20:200:200),\n"
    "N points each from LO to HI inclusive. CSV, one row per cell (y outer, x inner): the two keys,\n"
    "then stick_slip (0/1), period_s, stick_fraction, peak_bit_speed_rad_s, torque_range_Nm, ssi.\n"
    "Each cell is the exact limit cycle from the breakaway; without stick-slip the period is empty,\n"
    "the peak bit speed is phi and the torque range and ssi are 0 (steady sliding). ssi, the\n"
    "stick-slip severity index, is (max - min) / (2 mean) of the bit speed over the limit cycle.\n"
    "Cells whose parameters are invalid (e.g. mu_s below mu_k) have empty fields.\n"
    "With string.model = lumped each cell is judged from rest by its verdict (stickslip cycle --model\n"
    "lumped; docs/lumped.md, Verdicts), and three columns follow ssi: measure (verdict), verdict\n"
    "(stick-slip, sliding, stuck, irregular or undecided) and cycle_breakaways (k: the breakaways in\n"
    "one period of the proven cycle; empty otherwise). stick_slip is 1 for stick-slip and irregular,\n"
    "0 for sliding and stuck, empty for undecided (run.max_duration ran out: raise it); period_s is\n"
    "the proven cycle's (its k breakaway intervals), and stick_fraction, peak, torque range (of the\n"
    "surface torque) and ssi are over exactly that cycle (irregular: over its last intervals, no\n"
    "period). Sliding has torque range and ssi 0 (the limit is steady), stuck stick_fraction 1.\n"
    "With run.duration or run.settle given (-s or the config), each cell is instead a run of\n"
    "run.duration seconds measured after run.settle, as before: measure is window, verdict and\n"
    "cycle_breakaways are empty, and stick_slip is a breakaway after settling. The boundary is\n"
    "bisected on the same classification; none is placed next to an undecided or irregular cell.\n"
    "With --image, the boundary drawn is exact: every change between neighbouring cells is refined\n"
    "by bisection on the criterion (see stickslip critical --param).\n"
    "Runs on all cores (OpenMP; OMP_NUM_THREADS to change).\n"
    "\n"
    "options:\n"
    "  --x KEY=LO:HI:N       first swept key and its grid\n"
    "  --y KEY=LO:HI:N       second swept key and its grid\n"
    "  --case N              friction case when neither key is a friction list (default 1)\n"
    "  -o FILE               output CSV (default -: standard output)\n"
    "  --image FILE          also draw the map as a heat map with the exact boundary (.svg, .png, .pdf)\n"
    "  --field NAME          what the heat map shows: ssi (default), period, stick_fraction, peak,\n"
    "                        torque_range; lumped undecided cells are grey, irregular ones blue\n"
    "  --quiet               no progress bar on stderr\n"
    "%s";

typedef struct axis {
    char key[128];
    double lo, hi;
    long n;
} axis;

static int parse_axis(const char *opt, const char *text, axis *a)
{
    const char *eq = strchr(text, '=');
    if (!eq || eq == text || (size_t)(eq - text) >= sizeof a->key)
        return cli_fail(CLI_EXIT_INPUT, "%s '%.60s': expected KEY=LO:HI:N", opt, text);
    snprintf(a->key, sizeof a->key, "%.*s", (int)(eq - text), text);
    const ss_setting *s = ss_setting_find(a->key);
    if (!s || (s->kind != SS_VALUE_NUMBER && s->kind != SS_VALUE_LIST) || strcmp(s->section, "start") == 0)
        return cli_fail(CLI_EXIT_INPUT, "%s: '%.60s' is not a numeric key of the model (see stickslip keys)", opt,
                        a->key);
    char part[3][64];
    const char *p = eq + 1;
    for (int k = 0; k < 3; k++) {
        const char *end = (k < 2) ? strchr(p, ':') : p + strlen(p);
        if (!end || (size_t)(end - p) >= sizeof part[k])
            return cli_fail(CLI_EXIT_INPUT, "%s '%.60s': expected KEY=LO:HI:N", opt, text);
        snprintf(part[k], sizeof part[k], "%.*s", (int)(end - p), p);
        p = end + 1;
    }
    double n;
    ss_error err;
    if (ss_number_parse(part[0], &a->lo, &err) || ss_number_parse(part[1], &a->hi, &err) ||
        ss_number_parse(part[2], &n, &err))
        return cli_fail(CLI_EXIT_INPUT, "%s '%.60s': %s; expected KEY=LO:HI:N", opt, text, err.message);
    if (!(n >= 1 && n <= 1e6 && n == floor(n)))
        return cli_fail(CLI_EXIT_INPUT, "%s '%.60s': N must be a whole number from 1 to 1e6", opt, text);
    if (!(a->lo <= a->hi) || (n > 1 && a->lo == a->hi))
        return cli_fail(CLI_EXIT_INPUT, "%s '%.60s': LO must be below HI (equal only with N = 1)", opt, text);
    a->n = (long)n;
    return 0;
}

static double axis_value(const axis *a, long i)
{
    if (a->n == 1)
        return a->lo;
    if (i == a->n - 1)
        return a->hi;
    return a->lo + (a->hi - a->lo) * ((double)i / (double)(a->n - 1));
}

/* The map is of the lumped string: its rows have the verdict columns. Set
 * before any cell is computed, read-only after. */
static int map_lumped;

typedef struct cell {
    int valid, stick_slip;
    int open;    /* lumped: undecided or irregular, no boundary placed next to it */
    int verdict; /* lumped: enum ss_verdict, or -1 measured over the run.duration window */
    int k;       /* lumped stick-slip: cycle_breakaways */
    double period, stick_fraction, peak, torque_range, ssi;
    char text[256]; /* the CSV row, formatted by the thread that computed it */
} cell;

/* A lumped-string cell: its verdict from rest (ss_config_chain_verdict), or
 * with run.duration/run.settle set a run measured after run.settle. */
static void compute_lumped_cell(const ss_config *work, size_t which, cell *out)
{
    ss_error err;
    out->verdict = -1;
    out->period = out->stick_fraction = out->peak = out->torque_range = out->ssi = NAN;
    if (ss_config_chain_windowed(work)) {
        ss_chain_cycle cy;
        if (ss_config_chain_cycle(work, which, &cy, &err))
            return;
        out->valid = 1;
        out->stick_slip = cy.stick_slip;
        out->period = cy.stick_slip ? cy.period : NAN;
        out->stick_fraction = cy.stick_fraction;
        out->peak = cy.bit_speed_max;
        out->torque_range = cy.surface_torque_max - cy.surface_torque_min;
        out->ssi = cy.ssi_speed;
        return;
    }
    ss_chain_verdict v;
    if (ss_config_chain_verdict(work, which, &v, &err))
        return;
    const ss_chain_cycle *cy = &v.stats;
    out->valid = 1;
    out->verdict = v.verdict;
    out->stick_slip = v.verdict == SS_VERDICT_STICK_SLIP || v.verdict == SS_VERDICT_IRREGULAR;
    out->open = v.verdict == SS_VERDICT_UNDECIDED || v.verdict == SS_VERDICT_IRREGULAR;
    out->stick_fraction = cy->stick_fraction;
    if (v.verdict == SS_VERDICT_STICK_SLIP || v.verdict == SS_VERDICT_IRREGULAR) {
        out->k = v.cycle_breakaways;
        out->period = cy->period; /* NAN when irregular */
        out->peak = cy->bit_speed_max;
        out->torque_range = cy->surface_torque_max - cy->surface_torque_min;
        out->ssi = cy->ssi_speed;
    } else if (v.verdict == SS_VERDICT_SLIDING) {
        /* The limit is steady sliding (its steady bit speed is not reported). */
        out->torque_range = out->ssi = 0.0;
    } else if (v.verdict == SS_VERDICT_STUCK) {
        out->peak = out->torque_range = 0.0; /* the limit is at rest; ssi has no meaning */
    }
}

static void compute_cell(ss_config *work, const axis *x, double xv, const axis *y, double yv, size_t which,
                         cell *out)
{
    ss_error err;
    ss_params p;
    memset(out, 0, sizeof *out);
    if (ss_config_set_number(work, x->key, xv, &err) || ss_config_set_number(work, y->key, yv, &err) ||
        ss_config_resolve(work, &p, &err))
        return;
    if (p.string_model == SS_STRING_LUMPED) {
        compute_lumped_cell(work, which < p.n_cases ? which : 0, out);
        return;
    }
    ss_system sys = ss_params_system(&p, which < p.n_cases ? which : 0);
    ss_cycle cy;
    if (ss_cycle_analyse(&sys, 0, &cy, &err))
        return;
    out->valid = 1;
    out->stick_slip = cy.stick_slip;
    if (cy.stick_slip) {
        out->period = cy.period;
        out->stick_fraction = cy.stick_time / cy.period;
        out->peak = cy.peak_bit_speed;
        out->torque_range = cy.torque_max - cy.torque_min;
        /* Over a periodic cycle the mean bit speed is phi exactly and the
         * minimum is 0 (the stick): ssi = peak / (2 phi). */
        out->ssi = cy.peak_bit_speed / (2.0 * sys.table_speed);
    } else {
        out->period = NAN;
        out->peak = sys.table_speed;
    }
}

/* A lumped cell's row: the pendulum's columns, then measure, verdict and
 * cycle_breakaways; empty fields where a value has no meaning. */
static void format_lumped_cell(double xv, double yv, cell *c)
{
    char *p = c->text, *end = c->text + sizeof c->text - 2;
    double values[5] = {c->period, c->stick_fraction, c->peak, c->torque_range, c->ssi};
    p += cli_format_double(p, (size_t)(end - p), xv);
    *p++ = ',';
    p += cli_format_double(p, (size_t)(end - p), yv);
    *p++ = ',';
    if (c->valid && c->verdict != SS_VERDICT_UNDECIDED)
        *p++ = c->stick_slip ? '1' : '0';
    for (int k = 0; k < 5; k++) {
        *p++ = ',';
        if (c->valid && isfinite(values[k]))
            p += cli_format_double(p, (size_t)(end - p), values[k]);
    }
    if (c->valid)
        p += snprintf(p, (size_t)(end - p), ",%s,%s,", c->verdict < 0 ? "window" : "verdict",
                      c->verdict < 0 ? "" : ss_verdict_name(c->verdict));
    else
        p += snprintf(p, (size_t)(end - p), ",,,");
    if (c->valid && c->verdict == SS_VERDICT_STICK_SLIP)
        p += snprintf(p, (size_t)(end - p), "%d", c->k);
    *p++ = '\n';
    *p = '\0';
}

/* The cell's CSV row, built by hand (printf would cost more than the cell). */
static void format_cell(double xv, double yv, cell *c)
{
    if (map_lumped) {
        format_lumped_cell(xv, yv, c);
        return;
    }
    char *p = c->text, *end = c->text + sizeof c->text - 2;
    double values[6] = {c->period, c->stick_fraction, c->peak, c->torque_range, c->ssi};
    p += cli_format_double(p, (size_t)(end - p), xv);
    *p++ = ',';
    p += cli_format_double(p, (size_t)(end - p), yv);
    *p++ = ',';
    if (!c->valid) {
        memcpy(p, ",,,,,", 5);
        p += 5;
    } else {
        *p++ = c->stick_slip ? '1' : '0';
        for (int k = 0; k < 5; k++) {
            *p++ = ',';
            /* no period without stick-slip; a value without meaning (the ssi
             * of a bit that never turns: its mean speed is 0) is left empty */
            if ((k > 0 || c->stick_slip) && isfinite(values[k]))
                p += cli_format_double(p, (size_t)(end - p), values[k]);
        }
    }
    *p++ = '\n';
    *p = '\0';
}

static const char *const field_names[] = {"ssi", "period", "stick_fraction", "peak", "torque_range"};
static const char *const field_labels[] = {"stick-slip severity index", "period [s]", "stick fraction",
                                           "peak bit speed [rad/s]", "drive torque range [N m]"};

static double field_value(const cell *c, int field)
{
    if (!c->valid || (c->open && !c->stick_slip)) /* invalid or undecided */
        return NAN;
    switch (field) {
    case 1: return c->stick_slip ? c->period : 0.0;
    case 2: return c->stick_fraction;
    case 3: return c->peak;
    case 4: return c->torque_range;
    default: return c->ssi;
    }
}

/* Exact boundary points of this row (between neighbouring cells in x) and
 * of the columns between the previous row and this one (in y). */
static int add_boundaries(map_image *img, ss_config *work, const axis *x, const axis *y, long j, const cell *row,
                          const signed char *prev_row, size_t which)
{
    ss_error err;
    double yv = axis_value(y, j), v;
    for (long i = 0; i + 1 < x->n; i++) {
        if (!row[i].valid || !row[i + 1].valid || row[i].open || row[i + 1].open ||
            row[i].stick_slip == row[i + 1].stick_slip)
            continue;
        ss_config_set_number(work, y->key, yv, &err);
        ss_param_refine(work, x->key, which, axis_value(x, i), axis_value(x, i + 1), row[i].stick_slip, &v);
        if (map_image_add_boundary(img, v, yv, j))
            return -1;
    }
    for (long i = 0; prev_row && i < x->n; i++) {
        if (!row[i].valid || row[i].open || prev_row[i] < 0 || prev_row[i] == row[i].stick_slip)
            continue;
        double xv = axis_value(x, i);
        ss_config_set_number(work, x->key, xv, &err);
        ss_param_refine(work, y->key, which, axis_value(y, j - 1), yv, prev_row[i], &v);
        if (map_image_add_boundary(img, xv, v, -1 - i))
            return -1;
    }
    return 0;
}

static void progress(long done, long total)
{
    int width = 40, filled = (int)(width * done / total);
    fprintf(stderr, "\rmap [%.*s%*s] %3ld%%", filled, "########################################", width - filled,
            "", 100 * done / total);
    if (done == total)
        fputc('\n', stderr);
    fflush(stderr);
}

int cli_cmd_map(int argc, char **argv)
{
    cli_common c;
    memset(&c, 0, sizeof c);
    axis x = {"", 0, 0, 0}, y = {"", 0, 0, 0};
    double case_no = 1;
    int quiet = 0, have_x = 0, have_y = 0, field = 0;
    const char *image = NULL;
    plot_format image_format = PLOT_PNG;
    for (int i = 1; i < argc; i++) {
        int r = cli_common_option(&c, argc, argv, &i);
        if (r < 0)
            return CLI_EXIT_INPUT;
        if (r == 1)
            continue;
        const char *a = argv[i];
        int st = 0;
        if ((strcmp(a, "--x") == 0 || strcmp(a, "--y") == 0) && i + 1 >= argc)
            return cli_fail(CLI_EXIT_INPUT, "option %s needs KEY=LO:HI:N", a);
        if (strcmp(a, "--x") == 0) {
            st = parse_axis(a, argv[++i], &x);
            have_x = 1;
        } else if (strcmp(a, "--y") == 0) {
            st = parse_axis(a, argv[++i], &y);
            have_y = 1;
        } else if (strcmp(a, "--case") == 0) {
            st = cli_number_option(argc, argv, &i, &case_no);
        } else if (strcmp(a, "--quiet") == 0) {
            quiet = 1;
        } else if (strcmp(a, "--image") == 0 || strcmp(a, "--field") == 0) {
            if (i + 1 >= argc)
                return cli_fail(CLI_EXIT_INPUT, "option %s needs a value", a);
            const char *v = argv[++i];
            if (a[2] == 'i') {
                const char *dot = strrchr(v, '.');
                if (!dot || plot_format_parse(dot + 1, &image_format))
                    return cli_fail(CLI_EXIT_INPUT, "--image '%.60s': the name must end in .svg, .png or .pdf", v);
                image = v;
            } else {
                field = -1;
                for (int k = 0; k < 5; k++)
                    if (strcmp(v, field_names[k]) == 0)
                        field = k;
                if (field < 0)
                    return cli_fail(CLI_EXIT_INPUT,
                                    "--field '%.40s': must be ssi, period, stick_fraction, peak or torque_range", v);
            }
        } else {
            return cli_fail(CLI_EXIT_INPUT, "map: unknown option '%.40s' (see stickslip map --help)", a);
        }
        if (st)
            return st;
    }
    if (c.help)
        return cli_print_help(help, cli_config_help);
    if (c.json)
        return cli_fail(CLI_EXIT_INPUT, "map: --json is not an option of map (it writes CSV)");
    if (!have_x || !have_y)
        return cli_fail(CLI_EXIT_INPUT, "map: give both --x KEY=LO:HI:N and --y KEY=LO:HI:N");
    if (strcmp(x.key, y.key) == 0)
        return cli_fail(CLI_EXIT_INPUT, "map: --x and --y sweep the same key %s", x.key);
    if ((double)x.n * (double)y.n > 1e9)
        return cli_fail(CLI_EXIT_INPUT, "map: %ld x %ld cells: at most 1e9", x.n, y.n);
    ss_config *base = NULL;
    ss_params p;
    int st = cli_load_config(&c, &base);
    if (!st)
        st = cli_resolve(&c, base, &p);
    if (!st && !(case_no >= 1 && case_no <= (double)p.n_cases && case_no == floor(case_no)))
        st = cli_fail(CLI_EXIT_INPUT, "--case %g: must be a whole number from 1 to %zu", case_no, p.n_cases);
    if (st) {
        ss_config_free(&base);
        return st;
    }
    int threads = 1;
#ifdef _OPENMP
    threads = omp_get_max_threads();
#endif
    ss_config **work = calloc((size_t)threads, sizeof *work);
    cell *row = malloc((size_t)x.n * sizeof *row);
    signed char *prev_row = image ? malloc((size_t)x.n) : NULL;
    map_image img;
    memset(&img, 0, sizeof img);
    int oom = !work || !row || (image && (!prev_row || map_image_init(&img, x.n, y.n, x.lo, x.hi, y.lo, y.hi)));
    for (int t = 0; !oom && t < threads; t++)
        oom = !(work[t] = ss_config_copy(base));
    ss_config_free(&base);
    cli_output out;
    if (!oom && (st = cli_output_open(&out, c.output ? c.output : "-")) != 0)
        oom = -1;
    if (oom) {
        for (int t = 0; work && t < threads; t++)
            ss_config_free(&work[t]);
        free(work);
        free(row);
        free(prev_row);
        map_image_free(&img);
        return oom > 0 ? cli_fail(CLI_EXIT_IO, "map: out of memory") : st;
    }
    int show = !quiet && isatty(2);
    map_lumped = p.string_model == SS_STRING_LUMPED;
    int map_windowed = map_lumped && ss_config_chain_windowed(work[0]);
    fprintf(out.fp, "%s,%s,stick_slip,period_s,stick_fraction,peak_bit_speed_rad_s,torque_range_Nm,ssi%s\n", x.key,
            y.key, map_lumped ? ",measure,verdict,cycle_breakaways" : "");
    long invalid = 0;
    size_t which = (size_t)case_no - 1;
    /* A pendulum cell takes about a microsecond, a lumped one a run of
     * run.duration: hand out lumped cells one at a time. */
    int chunk = p.string_model == SS_STRING_LUMPED ? 1 : 16;
    for (long j = 0; j < y.n && !ferror(out.fp); j++) {
        double yv = axis_value(&y, j);
#pragma omp parallel for schedule(dynamic, chunk)
        for (long i = 0; i < x.n; i++) {
            int t = 0;
#ifdef _OPENMP
            t = omp_get_thread_num();
#endif
            double xv = axis_value(&x, i);
            compute_cell(work[t], &x, xv, &y, yv, which, &row[i]);
            format_cell(xv, yv, &row[i]);
        }
        for (long i = 0; i < x.n; i++) {
            invalid += !row[i].valid;
            fputs(row[i].text, out.fp);
        }
        if (image) {
            for (long i = 0; i < x.n; i++) {
                map_image_set(&img, i, j, field_value(&row[i], field));
                map_image_mark(&img, i, j,
                               !row[i].valid || !row[i].open ? MAP_MARK_NONE
                               : row[i].stick_slip           ? MAP_MARK_IRREGULAR
                                                             : MAP_MARK_UNDECIDED);
            }
            if (add_boundaries(&img, work[0], &x, &y, j, row, j > 0 ? prev_row : NULL, which)) {
                oom = 1;
                break;
            }
            for (long i = 0; i < x.n; i++)
                prev_row[i] = row[i].valid && !row[i].open ? (signed char)row[i].stick_slip : -1;
        }
        if (show)
            progress(j + 1, y.n);
    }
    for (int t = 0; t < threads; t++)
        ss_config_free(&work[t]);
    free(work);
    free(row);
    free(prev_row);
    if (oom) {
        cli_output_abort(&out);
        map_image_free(&img);
        return cli_fail(CLI_EXIT_IO, "map: out of memory");
    }
    if (image) {
        /* The picture first: if it cannot be drawn, the CSV is not kept either. */
        snprintf(img.xlabel, sizeof img.xlabel, "%s", x.key);
        snprintf(img.ylabel, sizeof img.ylabel, "%s", y.key);
        snprintf(img.field, sizeof img.field, "%s", field_labels[field]);
        if (p.string_model == SS_STRING_LUMPED)
            snprintf(img.title, sizeof img.title, "%s; black: stick-slip boundary of %zu-node %s",
                     field_labels[field], p.nodes, map_windowed ? "runs (bisected)" : "verdicts (bisected)");
        else
            snprintf(img.title, sizeof img.title, "%s; black: exact stick-slip boundary (damping model %s)",
                     field_labels[field], p.model->name);
        st = map_image_render(&img, image_format, image);
    }
    if (st)
        cli_output_abort(&out);
    else
        st = cli_output_commit(&out);
    map_image_free(&img);
    if (!st && invalid)
        fprintf(stderr, "stickslip: map: %ld of %ld cells have invalid parameters (empty fields)\n", invalid,
                x.n * y.n);
    return st;
}
