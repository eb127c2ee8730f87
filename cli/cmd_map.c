/*
 * `stickslip map`: a 2-D stability map. Two config keys are swept over
 * uniform grids; each cell gets the exact limit cycle of its parameters
 * (ss_cycle_analyse): stick-slip or not, period, stick fraction, peak bit
 * speed, drive-torque range and the stick-slip severity index
 * ssi = (max - min) / (2 mean) of the bit speed over the limit cycle (the
 * mean is phi exactly, the minimum 0 when the bit sticks; 0 for steady
 * sliding). The grid is cut into blocks of cells in output order; threads
 * (OpenMP) compute and format whole blocks and write them in order, so
 * memory grows with the number of threads, not of cells or of a row. A
 * pendulum cell whose keys change only the friction torques or the table
 * speed patches the resolved parameters (ss_params_patch, bit for bit the
 * same as resolving again); other keys set and resolve the config. Axis
 * values (up to AXIS_TABLE_MAX of them) and repeated fields are formatted
 * once.
 */
#include <cjson/cJSON.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "cli.h"
#include "farm.h"
#include "map_image.h"
#include "cells.h"
#include "map_labels.h"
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
    "With --units field (or output.units = field) the peak is peak_bit_speed_rpm and the torque range\n"
    "torque_range_kft_lbf; the two keys' values are theirs as given, in their SI units, always.\n"
    "With string.model = lumped or distributed each cell is judged from rest by its verdict (stickslip\n"
    "cycle; docs/lumped.md and docs/distributed.md, Verdicts), and three columns follow ssi:\n"
    "measure (verdict), verdict (stick-slip, sliding, stuck, irregular or undecided) and\n"
    "cycle_breakaways (k: the breakaways in one period of the proven cycle; empty otherwise).\n"
    "stick_slip is 1 for stick-slip and irregular, 0 for sliding and stuck, empty for undecided\n"
    "(run.max_duration ran out: raise it); period_s is the proven cycle's (its k breakaway\n"
    "intervals), and stick_fraction, peak, torque range (of the surface torque) and ssi are over\n"
    "exactly that cycle (irregular: over its last intervals, no period). Sliding has torque range\n"
    "and ssi 0 (the limit is steady), stuck stick_fraction 1.\n"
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
    "  --image FILE          also draw the map as a heat map with the exact boundary (.svg, .png, .pdf):\n"
    "                        axes named by quantity, symbol and unit (the keys' values, SI), the\n"
    "                        fixed parameters of the case in a caption under the title\n"
    "  --field NAME          what the heat map shows: ssi (default), period, stick_fraction, peak,\n"
    "                        torque_range; lumped undecided cells are grey, irregular ones blue\n"
    "  --zrange LO:HI        the heat map's colour scale fixed to LO..HI (finite, LO < HI; values\n"
    "                        outside take the colour of the nearer end), so that maps compare;\n"
    "                        default 0 to the field's largest value. Only with --image\n"
    "  --size WxH, --dpi N   the image's page in px at 96 dpi and a PNG's resolution (plot --help)\n"
    "  --quiet               no progress bar on stderr\n"
    "%s";

/* --zrange LO:HI: two finite numbers, LO below HI. */
static int parse_zrange(const char *text, double *lo, double *hi)
{
    const char *colon = strchr(text, ':');
    char part[2][64];
    ss_error err;
    if (!colon || (size_t)(colon - text) >= sizeof part[0] || strlen(colon + 1) >= sizeof part[1])
        return cli_fail(CLI_EXIT_INPUT, "--zrange '%.60s': expected LO:HI, two finite numbers with LO below HI",
                        text);
    snprintf(part[0], sizeof part[0], "%.*s", (int)(colon - text), text);
    snprintf(part[1], sizeof part[1], "%s", colon + 1);
    if (ss_number_parse(part[0], lo, &err) || ss_number_parse(part[1], hi, &err))
        return cli_fail(CLI_EXIT_INPUT, "--zrange '%.60s': %s; expected LO:HI, two finite numbers with LO below HI",
                        text, err.message);
    if (!(*lo < *hi))
        return cli_fail(CLI_EXIT_INPUT, "--zrange '%.60s': LO must be below HI (LO:HI, two finite numbers)", text);
    return 0;
}

/* The map is of the lumped string: its rows have the verdict columns. Set
 * before any cell is computed, read-only after. */
static int map_lumped;      /* a string model's cells (lumped or distributed): runs from rest */
static int map_distributed; /* the distributed string's */

#define ROW_TEXT 256       /* room for one CSV row (8 numbers of <= 25 characters) */
#define NUMBER_ROOM 64     /* cli_format_double's room for its fast path */
#define AXIS_TABLE_MAX 65536 /* x values formatted once when there are at most this many */
#define BLOCK_CELLS 1024   /* pendulum cells per block (a lumped cell is a block of its own) */

/* The text of the value a field last had: a repeat is copied, not formatted. */
typedef struct text_cache {
    double value;
    int have;
    size_t len;
    char text[NUMBER_ROOM];
} text_cache;

static char *put_cached(text_cache *c, char *p, double v)
{
    if (!c->have || memcmp(&v, &c->value, sizeof v) != 0) {
        c->len = cli_format_double(c->text, sizeof c->text, v);
        c->value = v;
        c->have = 1;
    }
    memcpy(p, c->text, 32); /* fixed size (texts are <= 25): the bytes past it are overwritten later */
    return p + c->len;
}

/* One thread's state: its config (general path), its resolved parameters
 * (fast path: the resolve of the base config with the swept keys at the
 * values they were last patched to), the block's cells and text. */
typedef struct worker {
    ss_config *work;
    ss_params p;
    int cx, cy; /* ss_params_patch codes of the keys, 0: general path */
    cli_cell *cells;
    char *text;
    size_t len;
    text_cache y, peak;
} worker;

static void compute_cell_si(worker *w, const cli_axis *x, double xv, const cli_axis *y, double yv, size_t which, cli_cell *out)
{
    ss_error err;
    ss_params general;
    const ss_params *p = &w->p;
    memset(out, 0, sizeof *out);
    if (!w->cx || ss_params_patch(&w->p, w->cx, xv) || ss_params_patch(&w->p, w->cy, yv)) {
        /* the general path: other keys, or a value a patch refuses */
        if (ss_config_set_number(w->work, x->key, xv, &err) || ss_config_set_number(w->work, y->key, yv, &err) ||
            ss_config_resolve(w->work, &general, &err))
            return;
        p = &general;
    }
    if (p->string_model != SS_STRING_PENDULUM)
        cli_cell_string_model(w->work, which < p->n_cases ? which : 0, map_distributed, out);
    else
        cli_cell_pendulum(p, which < p->n_cases ? which : 0, out);
}

/* The cell in the units in use (--units, output.units): its peak bit speed
 * and torque range (in SI the factors are 1, the values unchanged). */
static void compute_cell(worker *w, const cli_axis *x, double xv, const cli_axis *y, double yv, size_t which, cli_cell *out)
{
    compute_cell_si(w, x, xv, y, yv, which, out);
    cli_cell_to_units(out);
}

/* The cell's CSV row at p, built by hand (printf would cost more than the
 * cell); x_text is the x value's text when formatted once (else NULL).
 * Returns the end of the row. */
static char *format_cell(worker *w, double xv, const char *x_text, size_t x_len, double yv, const cli_cell *c, char *p)
{
    if (map_lumped)
        return cli_cell_format_row((const double[]){xv, yv}, 2, c, 1, p);
    if (x_text) {
        memcpy(p, x_text, 32);
        p += x_len;
    } else {
        p += cli_format_double(p, NUMBER_ROOM, xv);
    }
    *p++ = ',';
    p = put_cached(&w->y, p, yv);
    *p++ = ',';
    if (!c->valid) {
        memcpy(p, ",,,,,", 5);
        p += 5;
    } else if (c->steady) {
        /* steady sliding: no period, stick fraction 0, the peak is phi, no
         * torque range, ssi 0 (as the general branch would write them) */
        memcpy(p, "0,,0,", 5);
        p = put_cached(&w->peak, p + 5, c->peak);
        memcpy(p, ",0,0", 4);
        p += 4;
    } else {
        double values[5] = {c->period, c->stick_fraction, c->peak, c->torque_range, c->ssi};
        *p++ = c->stick_slip ? '1' : '0';
        for (int k = 0; k < 5; k++) {
            *p++ = ',';
            /* no period without stick-slip; a value without meaning (the ssi
             * of a bit that never turns: its mean speed is 0) is left empty */
            if ((k > 0 || c->stick_slip) && isfinite(values[k]))
                p += cli_format_double(p, NUMBER_ROOM, values[k]);
        }
    }
    *p++ = '\n';
    return p;
}

static const char *const field_names[] = {"ssi", "period", "stick_fraction", "peak", "torque_range"};
static const char *const field_labels[] = {"stick-slip severity index", "period [s]", "stick fraction",
                                           "peak bit speed [rad/s]", "drive torque range [N m]"};
static const char *const field_labels_field[] = {"stick-slip severity index", "period [s]", "stick fraction",
                                                 "peak bit speed [rpm]", "drive torque range [kft.lbf]"};

static double field_value(const cli_cell *c, int field)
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
 * of the columns between the previous row and this one (in y); row and
 * prev_row classify the cells: 1 stick-slip, 0 not, -1 invalid. */
static int add_boundaries(map_image *img, ss_config *work, const cli_axis *x, const cli_axis *y, long j,
                          const signed char *row, const signed char *prev_row, size_t which)
{
    ss_error err;
    double yv = cli_axis_value(y, j), v;
    for (long i = 0; i + 1 < x->n; i++) {
        if (row[i] < 0 || row[i + 1] < 0 || row[i] == row[i + 1])
            continue;
        ss_config_set_number(work, y->key, yv, &err);
        ss_param_refine(work, x->key, which, cli_axis_value(x, i), cli_axis_value(x, i + 1), row[i], &v);
        if (map_image_add_boundary(img, v, yv, j))
            return -1;
    }
    for (long i = 0; prev_row && i < x->n; i++) {
        if (row[i] < 0 || prev_row[i] < 0 || prev_row[i] == row[i])
            continue;
        double xv = cli_axis_value(x, i);
        ss_config_set_number(work, x->key, xv, &err);
        ss_param_refine(work, y->key, which, cli_axis_value(y, j - 1), yv, prev_row[i], &v);
        if (map_image_add_boundary(img, xv, v, -1 - i))
            return -1;
    }
    return 0;
}

/* The map's working memory: the threads' states and the axis and row tables. */
static void buffers_free(worker *workers, int threads, char *x_text, size_t *x_len, double *x_value,
                         signed char *row_cls, signed char *prev_cls)
{
    for (int t = 0; workers && t < threads; t++) {
        ss_config_free(&workers[t].work);
        free(workers[t].cells);
        free(workers[t].text);
    }
    free(workers);
    free(x_text);
    free(x_len);
    free(x_value);
    free(row_cls);
    free(prev_cls);
}

/* A map's run over the farm (cli/farm.c): what the blocks and their writer share. */
typedef struct map_run {
    const cli_axis *x, *y;
    size_t which;
    worker *workers;
    const char *x_text;
    const size_t *x_len;
    const double *x_value;
    long block, total;
    FILE *fp;       /* rank 0's output, NULL on a worker rank */
    map_image *img; /* NULL: no picture */
    signed char *row_cls, *prev_cls;
    int field;
    long invalid;
    int oom, write_errno;
} map_run;

/* Block b's cells and their rows, by the thread's worker. */
static size_t map_block(void *user, int thread, long b, char *text)
{
    const map_run *r = user;
    worker *w = &r->workers[thread];
    const cli_axis *x = r->x, *y = r->y;
    long c0 = b * r->block, c1 = c0 + r->block < r->total ? c0 + r->block : r->total;
    char *q = text;
    long ci = c0 % x->n, cj = c0 / x->n; /* the block's first cell; then counted on */
    double yv = cli_axis_value(y, cj);
    for (long k = c0; k < c1; k++) {
        double xv = r->x_text ? r->x_value[ci] : cli_axis_value(x, ci);
        cli_cell *cl = &w->cells[k - c0];
        compute_cell(w, x, xv, y, yv, r->which, cl);
        q = format_cell(w, xv, r->x_text ? r->x_text + (size_t)ci * NUMBER_ROOM : NULL, r->x_text ? r->x_len[ci] : 0,
                        yv, cl, q);
        if (++ci == x->n) {
            ci = 0;
            yv = cli_axis_value(y, ++cj);
        }
    }
    return (size_t)(q - text);
}

/* Block b's rows in order: written, and the picture's cells and boundary
 * (its cells the thread's, or read back from the rows another rank sent). */
static int map_emit(void *user, int thread, long b, const char *text, size_t len)
{
    map_run *r = user;
    const cli_axis *x = r->x;
    if (fwrite(text, 1, len, r->fp) != len || ferror(r->fp)) {
        r->write_errno = errno;
        return CLI_EXIT_IO;
    }
    long c0 = b * r->block, c1 = c0 + r->block < r->total ? c0 + r->block : r->total;
    const char *row = text;
    worker *w = &r->workers[thread >= 0 ? thread : 0];
    for (long k = c0; k < c1; k++) {
        cli_cell parsed;
        const cli_cell *cl = &w->cells[k - c0];
        if (thread < 0) {
            cli_cell_parse_row(row, 2, map_lumped, &parsed);
            cl = &parsed;
            row = strchr(row, '\n') + 1;
        }
        r->invalid += !cl->valid;
        if (!r->img)
            continue;
        long i = k % x->n, j = k / x->n;
        map_image_set(r->img, i, j, field_value(cl, r->field));
        map_image_mark(r->img, i, j,
                       !cl->valid || !cl->open ? MAP_MARK_NONE
                       : cl->stick_slip        ? MAP_MARK_IRREGULAR
                                               : MAP_MARK_UNDECIDED);
        /* no boundary next to an undecided or irregular cell */
        r->row_cls[i] = cl->valid && !cl->open ? (signed char)cl->stick_slip : -1;
        if (i + 1 < x->n)
            continue;
        /* the row is complete: its boundary points */
        if (add_boundaries(r->img, w->work, x, r->y, j, r->row_cls, j > 0 ? r->prev_cls : NULL, r->which)) {
            r->oom = 1;
            return CLI_EXIT_IO;
        }
        signed char *swap = r->prev_cls;
        r->prev_cls = r->row_cls;
        r->row_cls = swap;
    }
    return 0;
}

int cli_cmd_map(int argc, char **argv)
{
    cli_common c;
    memset(&c, 0, sizeof c);
    cli_axis x = {"", 0, 0, 0}, y = {"", 0, 0, 0};
    double case_no = 1;
    int quiet = 0, have_x = 0, have_y = 0, field = 0, zfixed = 0, page_given = 0, dpi_given = 0;
    double zlo = 0.0, zhi = 0.0;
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
            st = cli_parse_axis(a, argv[++i], &x);
            have_x = 1;
        } else if (strcmp(a, "--y") == 0) {
            st = cli_parse_axis(a, argv[++i], &y);
            have_y = 1;
        } else if (strcmp(a, "--case") == 0) {
            st = cli_number_option(argc, argv, &i, &case_no);
        } else if (strcmp(a, "--quiet") == 0) {
            quiet = 1;
        } else if (strcmp(a, "--size") == 0 || strcmp(a, "--dpi") == 0) {
            page_given = 1;
            dpi_given |= a[2] == 'd';
            if (cli_page_option(argc, argv, &i) < 0)
                return CLI_EXIT_INPUT;
        } else if (strcmp(a, "--zrange") == 0) {
            if (i + 1 >= argc)
                return cli_fail(CLI_EXIT_INPUT, "option %s needs a value", a);
            st = parse_zrange(argv[++i], &zlo, &zhi);
            zfixed = 1;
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
    if (page_given && !image)
        return cli_fail(CLI_EXIT_INPUT, "map: --size and --dpi are the page of --image FILE");
    if (dpi_given && image_format != PLOT_PNG)
        return cli_fail(CLI_EXIT_INPUT, "--dpi: the resolution of a PNG; %s is drawn to scale (--size sets its page)",
                        plot_format_name(image_format));
    if (c.json)
        return cli_fail(CLI_EXIT_INPUT, "map: --json is not an option of map (it writes CSV)");
    if (!have_x || !have_y)
        return cli_fail(CLI_EXIT_INPUT, "map: give both --x KEY=LO:HI:N and --y KEY=LO:HI:N");
    if (strcmp(x.key, y.key) == 0)
        return cli_fail(CLI_EXIT_INPUT, "map: --x and --y sweep the same key %s", x.key);
    if (zfixed && !image)
        return cli_fail(CLI_EXIT_INPUT, "map: --zrange %g:%g needs --image FILE (it fixes the heat map's colour scale)",
                        zlo, zhi);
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
    size_t which = (size_t)case_no - 1;
    /* A pendulum cell takes about a microsecond, a lumped one a run of
     * run.duration: a lumped cell is a block of its own. */
    long block = p.string_model != SS_STRING_PENDULUM ? 1 : BLOCK_CELLS;
    long total = x.n * y.n, blocks = (total + block - 1) / block;
    /* The fast path: both keys patch the resolved parameters. */
    int cx = 0, cy = 0;
    if (p.string_model == SS_STRING_PENDULUM && (cx = ss_params_patch_find(&p, x.key)) != 0)
        cy = ss_params_patch_find(&p, y.key);
    if (!cy)
        cx = 0;
    worker *workers = calloc((size_t)threads, sizeof *workers);
    /* x values and their texts once, NUMBER_ROOM bytes each (when few enough) */
    char *x_text = x.n <= AXIS_TABLE_MAX ? malloc((size_t)x.n * NUMBER_ROOM) : NULL;
    size_t *x_len = x_text ? malloc((size_t)x.n * sizeof *x_len) : NULL;
    double *x_value = x_text ? malloc((size_t)x.n * sizeof *x_value) : NULL;
    signed char *row_cls = image ? malloc((size_t)x.n) : NULL, *prev_cls = image ? malloc((size_t)x.n) : NULL;
    map_image img;
    memset(&img, 0, sizeof img);
    int oom = !workers || (x.n <= AXIS_TABLE_MAX && (!x_text || !x_len || !x_value)) ||
              (image && (!row_cls || !prev_cls || map_image_init(&img, x.n, y.n, x.lo, x.hi, y.lo, y.hi)));
    for (int t = 0; !oom && t < threads; t++) {
        worker *w = &workers[t];
        w->work = ss_config_copy(base);
        w->cells = malloc((size_t)block * sizeof *w->cells);
        w->text = malloc((size_t)block * ROW_TEXT);
        oom = !w->work || !w->cells || !w->text;
        ss_error err;
        if (!oom && ss_config_resolve(base, &w->p, &err))
            cx = cy = 0; /* resolved once above: cannot happen */
    }
    for (int t = 0; !oom && t < threads; t++) {
        workers[t].cx = cx;
        workers[t].cy = cy;
    }
    for (long i = 0; !oom && x_text && i < x.n; i++) {
        x_value[i] = cli_axis_value(&x, i);
        x_len[i] = cli_format_double(x_text + (size_t)i * NUMBER_ROOM, NUMBER_ROOM, x_value[i]);
    }
    /* the picture's words, from the config before it goes */
    char xlabel[sizeof img.xlabel] = "", ylabel[sizeof img.ylabel] = "", caption[sizeof img.caption] = "";
    if (!oom && image) {
        const char *swept[2] = {x.key, y.key};
        cli_map_axis_label(base, x.key, xlabel, sizeof xlabel);
        cli_map_axis_label(base, y.key, ylabel, sizeof ylabel);
        cli_map_caption(&c, base, &p, which, swept, caption, sizeof caption);
    }
    ss_config_free(&base);
    cli_output out;
    memset(&out, 0, sizeof out);
    int is_worker = cli_farm_rank() != 0;
    if (is_worker && image)
        image = NULL; /* rank 0 draws */
    if (!oom && !is_worker && (st = cli_output_open(&out, c.output ? c.output : "-")) != 0)
        oom = -1;
    if (oom) {
        buffers_free(workers, threads, x_text, x_len, x_value, row_cls, prev_cls);
        map_image_free(&img);
        return oom > 0 ? cli_fail(CLI_EXIT_IO, "map: out of memory") : st;
    }
    int show = !quiet && isatty(2) && !is_worker;
    map_lumped = p.string_model != SS_STRING_PENDULUM;
    map_distributed = p.string_model == SS_STRING_DISTRIBUTED;
    int map_windowed = map_lumped && ss_config_chain_windowed(workers[0].work);
    const cli_units *u = cli_units_in_use();
    if (!is_worker)
        fprintf(out.fp, "%s,%s,stick_slip,period_s,stick_fraction,peak_bit_speed_%s,torque_range_%s,ssi%s\n", x.key,
                y.key, u->speed_suffix, u->torque_suffix, map_lumped ? ",measure,verdict,cycle_breakaways" : "");
    map_run run = {&x, &y, which, workers, x_text, x_len, x_value, block, total, is_worker ? NULL : out.fp,
                   image ? &img : NULL, row_cls, prev_cls, field, 0, 0, 0};
    cli_farm farm = {0, blocks, (size_t)block * ROW_TEXT, map_block, map_emit, &run, show ? "map" : NULL};
    st = cli_farm_run(&farm);
    long invalid = run.invalid;
    int write_errno = run.write_errno;
    oom |= run.oom;
    if (is_worker) {
        buffers_free(workers, threads, x_text, x_len, x_value, row_cls, prev_cls);
        map_image_free(&img);
        return 0;
    }
    buffers_free(workers, threads, x_text, x_len, x_value, row_cls, prev_cls);
    if (oom || (st && !write_errno)) {
        cli_output_abort(&out);
        map_image_free(&img);
        return oom ? cli_fail(CLI_EXIT_IO, "map: out of memory") : st;
    }
    st = 0; /* a failed write is reported by the commit below */
    if (image) {
        /* The picture first: if it cannot be drawn, the CSV is not kept either. */
        const char *const *labels = cli_units_in_use()->field ? field_labels_field : field_labels;
        snprintf(img.xlabel, sizeof img.xlabel, "%s", xlabel);
        snprintf(img.ylabel, sizeof img.ylabel, "%s", ylabel);
        snprintf(img.caption, sizeof img.caption, "%s", caption);
        snprintf(img.field, sizeof img.field, "%s", labels[field]);
        img.zfixed = zfixed;
        img.zlo = zlo;
        img.zhi = zhi;
        if (map_distributed)
            snprintf(img.title, sizeof img.title, "%s; black: stick-slip boundary of distributed-string %s",
                     labels[field], map_windowed ? "runs (bisected)" : "verdicts (bisected)");
        else if (p.string_model == SS_STRING_LUMPED)
            snprintf(img.title, sizeof img.title, "%s; black: stick-slip boundary of %zu-node %s",
                     labels[field], p.nodes, map_windowed ? "runs (bisected)" : "verdicts (bisected)");
        else
            snprintf(img.title, sizeof img.title, "%s; black: exact stick-slip boundary (damping model %s)",
                     labels[field], p.model->name);
        st = map_image_render(&img, image_format, image);
    }
    if (st) {
        cli_output_abort(&out);
    } else {
        if (write_errno)
            errno = write_errno; /* for the report of the failed write */
        st = cli_output_commit(&out);
    }
    map_image_free(&img);
    if (!st && invalid)
        fprintf(stderr, "stickslip: map: %ld of %ld cells have invalid parameters (empty fields)\n", invalid,
                x.n * y.n);
    return st;
}
