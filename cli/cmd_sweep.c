/*
 * `stickslip sweep`: any number of config keys over an N-dimensional grid
 * (--param KEY=LO:HI:N, the first outermost) or over a list of cases (a CSV
 * whose header names the keys), one CSV row per case: the keys' values, then
 * the verdict and limit-cycle statistics as `map` writes a cell (cli/cells.c).
 * Cases are cut into blocks in output order; threads (OpenMP) compute whole
 * blocks and write them in order. With -o FILE the rows go to FILE.partial,
 * flushed block by block, renamed to FILE at the end; --resume goes on from
 * an interrupted run's FILE.partial (cli/checkpoint.c) and gives the same file.
 */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "cells.h"
#include "checkpoint.h"
#include "cli.h"
#include "farm.h"

static const char help[] =
    "usage: stickslip sweep (--param KEY=LO:HI:N ... | --cases FILE.csv) [OPTIONS]\n"
    "\n"
    "Runs one case per point of an N-dimensional grid of config keys (--param, repeatable, up to 8;\n"
    "the first varies slowest) or per row of a CSV whose header names the keys (--cases). CSV, one\n"
    "row per case: the keys' values, then stick_slip (0/1), period_s, stick_fraction,\n"
    "peak_bit_speed_rad_s, torque_range_Nm and ssi as `stickslip map` writes a cell, and for the\n"
    "lumped and distributed strings measure, verdict and cycle_breakaways (map --help says what each\n"
    "means). Cases the config refuses (mu_s below mu_k, say) have empty fields.\n"
    "With -o FILE the rows are written to FILE.partial, flushed as they are done, and FILE appears only\n"
    "at the end; an interrupted sweep run again with --resume computes only the missing cases and\n"
    "writes the same FILE. Runs on all cores (OpenMP; OMP_NUM_THREADS to change).\n"
    "\n"
    "options:\n"
    "  --param KEY=LO:HI:N   a swept key and its N values from LO to HI inclusive (repeatable)\n"
    "  --cases FILE          the cases as a CSV: a header of keys, a row of numbers per case (SI)\n"
    "  --case N              friction case when no key is a friction list (default 1)\n"
    "  -o FILE               output CSV (default -: standard output)\n"
    "  --resume              go on from FILE.partial of an interrupted run (needs -o FILE)\n"
    "  --quiet               no progress bar on stderr\n"
    "%s";

#define MAX_KEYS 8
#define MAX_CASES 100000000L /* 1e8 */
#define PENDULUM_BLOCK 256

typedef struct sweep {
    int n_keys;
    char keys[MAX_KEYS][128];
    cli_axis axes[MAX_KEYS]; /* the grid, or n 0: a list */
    double *list;            /* [n_cases][n_keys] */
    long n_cases;
    size_t which;
    int string_model;
} sweep;

static void case_values(const sweep *s, long i, double *v)
{
    if (s->list) {
        memcpy(v, s->list + (size_t)i * (size_t)s->n_keys, (size_t)s->n_keys * sizeof *v);
        return;
    }
    for (int k = s->n_keys - 1; k >= 0; k--) {
        v[k] = cli_axis_value(&s->axes[k], i % s->axes[k].n);
        i /= s->axes[k].n;
    }
}

/* --cases FILE: a header of numeric keys, rows of finite numbers. */
static int read_cases(const char *path, sweep *s)
{
    FILE *fp = fopen(path, "r");
    if (!fp)
        return cli_fail(CLI_EXIT_IO, "--cases %s: cannot open: %s", path, strerror(errno));
    char line[4096];
    long row = 0, cap = 0;
    int st = 0;
    size_t line_no = 0;
    while (!st && fgets(line, sizeof line, fp)) {
        line_no++;
        size_t len = strcspn(line, "\r\n");
        if (line[len] == '\0' && !feof(fp)) {
            st = cli_fail(CLI_EXIT_INPUT, "--cases %s:%zu: line longer than %zu characters", path, line_no,
                          sizeof line - 2);
            break;
        }
        line[len] = '\0';
        if (line[strspn(line, " \t")] == '\0' || line[0] == '#')
            continue;
        char *fields[MAX_KEYS + 1];
        int n = 0;
        for (char *tok = line; tok && n <= MAX_KEYS; n++) {
            fields[n] = tok;
            char *comma = strchr(tok, ',');
            if (comma)
                *comma = '\0';
            tok = comma ? comma + 1 : NULL;
            if (!tok && n < MAX_KEYS) {
                n++;
                break;
            }
        }
        if (n > MAX_KEYS) {
            st = cli_fail(CLI_EXIT_INPUT, "--cases %s:%zu: more than %d columns", path, line_no, MAX_KEYS);
            break;
        }
        if (s->n_keys == 0) {
            for (int k = 0; !st && k < n; k++) {
                char *f = fields[k] + strspn(fields[k], " \t");
                f[strcspn(f, " \t")] = '\0';
                const ss_setting *set = ss_setting_find(f);
                if (!set || (set->kind != SS_VALUE_NUMBER && set->kind != SS_VALUE_LIST) ||
                    strcmp(set->section, "start") == 0 || strlen(f) >= sizeof s->keys[k])
                    st = cli_fail(CLI_EXIT_INPUT, "--cases %s:%zu: column '%.60s' is not a numeric key of the model "
                                  "(see stickslip keys)", path, line_no, f);
                else
                    snprintf(s->keys[k], sizeof s->keys[k], "%s", f);
                for (int j = 0; !st && j < k; j++)
                    if (strcmp(s->keys[j], s->keys[k]) == 0)
                        st = cli_fail(CLI_EXIT_INPUT, "--cases %s:%zu: key %s given twice", path, line_no, f);
            }
            s->n_keys = n;
            continue;
        }
        if (n != s->n_keys) {
            st = cli_fail(CLI_EXIT_INPUT, "--cases %s:%zu: %d fields, the header has %d", path, line_no, n, s->n_keys);
            break;
        }
        if (row == MAX_CASES) {
            st = cli_fail(CLI_EXIT_INPUT, "--cases %s: more than %ld cases", path, MAX_CASES);
            break;
        }
        if (row == cap) {
            cap = cap ? 2 * cap : 1024;
            double *grown = realloc(s->list, (size_t)cap * (size_t)s->n_keys * sizeof *grown);
            if (!grown) {
                st = cli_fail(CLI_EXIT_IO, "out of memory");
                break;
            }
            s->list = grown;
        }
        for (int k = 0; !st && k < n; k++) {
            ss_error err;
            char *f = fields[k] + strspn(fields[k], " \t");
            f[strcspn(f, " \t")] = '\0';
            if (ss_number_parse(f, &s->list[(size_t)row * (size_t)n + (size_t)k], &err))
                st = cli_fail(CLI_EXIT_INPUT, "--cases %s:%zu: %s = '%.40s': %s", path, line_no, s->keys[k], f,
                              err.message);
        }
        row++;
    }
    if (!st && ferror(fp))
        st = cli_fail(CLI_EXIT_IO, "--cases %s: read error: %s", path, strerror(errno));
    fclose(fp);
    if (!st && s->n_keys == 0)
        st = cli_fail(CLI_EXIT_INPUT, "--cases %s: empty: a header of keys, then a row per case", path);
    if (!st && row == 0)
        st = cli_fail(CLI_EXIT_INPUT, "--cases %s: a header and no case", path);
    s->n_cases = row;
    return st;
}

/* A run of the sweep: the threads' configs, the output, what it has done. */
typedef struct sweep_run {
    const sweep *s;
    ss_config **work; /* one per thread */
    cli_checkpoint *out;
    long block;       /* cases per block */
    long skip_rows;   /* rows of the first block that a resumed file holds already */
    long first_row, invalid;
} sweep_run;

/* Block b's rows into text: the cases [b block, (b + 1) block). */
static size_t block_text(void *user, int thread, long b, char *text)
{
    const sweep_run *r = user;
    const sweep *s = r->s;
    ss_config *work = r->work[thread];
    long c0 = b * r->block, c1 = c0 + r->block < s->n_cases ? c0 + r->block : s->n_cases;
    char *q = text;
    double v[MAX_KEYS];
    for (long i = c0; i < c1; i++) {
        case_values(s, i, v);
        cli_cell c;
        memset(&c, 0, sizeof c);
        ss_error err;
        int bad = 0;
        for (int k = 0; !bad && k < s->n_keys; k++)
            bad = ss_config_set_number(work, s->keys[k], v[k], &err) != 0;
        if (!bad) {
            cli_cell_compute(work, s->which, &c);
            cli_cell_to_units(&c);
        }
        q = cli_cell_format_row(v, s->n_keys, &c, s->string_model, q);
    }
    return (size_t)(q - text);
}

/* A row is a refused case's when every field after the keys is empty. */
static int row_invalid(const char *row, const char *end, int n_keys)
{
    for (int k = 0; k < n_keys && row < end; row++)
        k += *row == ',';
    for (; row < end && *row != '\n'; row++)
        if (*row != ',')
            return 0;
    return 1;
}

/* Block b's text, in order: the rows a resumed file lacks, to the output. */
static int emit_rows(void *user, int thread, long b, const char *text, size_t len)
{
    sweep_run *r = user;
    (void)thread;
    (void)b;
    const char *p = text, *end = text + len;
    if (r->skip_rows) {
        for (; r->skip_rows && p < end; r->skip_rows--)
            p = (const char *)memchr(p, '\n', (size_t)(end - p)) + 1;
    }
    for (const char *row = p; row < end;) {
        const char *nl = memchr(row, '\n', (size_t)(end - row));
        r->invalid += row_invalid(row, nl, r->s->n_keys);
        row = nl + 1;
    }
    return cli_checkpoint_write(r->out, p, (size_t)(end - p));
}

typedef struct resume_check {
    const sweep *s;
} resume_check;

/* A resumed row is this sweep's when its keys are the case's, as written. */
static int row_is_case(void *user, long r, const char *line)
{
    const sweep *s = ((resume_check *)user)->s;
    double v[MAX_KEYS];
    case_values(s, r, v);
    char want[MAX_KEYS * 64], *p = want;
    for (int k = 0; k < s->n_keys; k++) {
        p += cli_format_double(p, 64, v[k]);
        *p++ = ',';
    }
    return strncmp(line, want, (size_t)(p - want)) == 0;
}

int cli_cmd_sweep(int argc, char **argv)
{
    cli_common c;
    memset(&c, 0, sizeof c);
    sweep s;
    memset(&s, 0, sizeof s);
    const char *cases_path = NULL;
    double case_no = 1;
    int quiet = 0, resume_run = 0;
    for (int i = 1; i < argc; i++) {
        int r = cli_common_option(&c, argc, argv, &i);
        if (r < 0)
            return CLI_EXIT_INPUT;
        if (r == 1)
            continue;
        const char *a = argv[i];
        int st = 0;
        if ((strcmp(a, "--param") == 0 || strcmp(a, "--cases") == 0) && i + 1 >= argc)
            return cli_fail(CLI_EXIT_INPUT, "option %s needs a value", a);
        if (strcmp(a, "--param") == 0) {
            if (s.n_keys == MAX_KEYS)
                return cli_fail(CLI_EXIT_INPUT, "--param: at most %d keys", MAX_KEYS);
            st = cli_parse_axis(a, argv[++i], &s.axes[s.n_keys]);
            if (!st)
                memcpy(s.keys[s.n_keys], s.axes[s.n_keys].key, sizeof s.keys[0]);
            for (int k = 0; !st && k < s.n_keys; k++)
                if (strcmp(s.keys[k], s.keys[s.n_keys]) == 0)
                    st = cli_fail(CLI_EXIT_INPUT, "--param: key %s is swept twice", s.keys[k]);
            s.n_keys++;
        } else if (strcmp(a, "--cases") == 0) {
            cases_path = argv[++i];
        } else if (strcmp(a, "--case") == 0) {
            st = cli_number_option(argc, argv, &i, &case_no);
        } else if (strcmp(a, "--quiet") == 0) {
            quiet = 1;
        } else if (strcmp(a, "--resume") == 0) {
            resume_run = 1;
        } else {
            return cli_fail(CLI_EXIT_INPUT, "sweep: unknown option '%.40s' (see stickslip sweep --help)", a);
        }
        if (st)
            return st;
    }
    if (c.help)
        return cli_print_help(help, cli_config_help);
    if (c.json)
        return cli_fail(CLI_EXIT_INPUT, "sweep: --json is not an option of sweep (it writes CSV)");
    if (cases_path && s.n_keys)
        return cli_fail(CLI_EXIT_INPUT, "sweep: give --param KEY=LO:HI:N or --cases FILE, not both");
    if (!cases_path && !s.n_keys)
        return cli_fail(CLI_EXIT_INPUT, "sweep: give --param KEY=LO:HI:N (repeatable) or --cases FILE");
    int st = 0;
    if (cases_path) {
        st = read_cases(cases_path, &s);
    } else {
        double n = 1.0;
        for (int k = 0; k < s.n_keys; k++)
            n *= (double)s.axes[k].n;
        if (n > (double)MAX_CASES)
            st = cli_fail(CLI_EXIT_INPUT, "sweep: %.0f cases: at most %ld", n, MAX_CASES);
        s.n_cases = (long)n;
    }
    ss_config *base = NULL;
    ss_params p;
    if (!st)
        st = cli_load_config(&c, &base);
    if (!st)
        st = cli_resolve(&c, base, &p);
    if (!st && !(case_no >= 1 && case_no <= (double)p.n_cases && case_no == floor(case_no)))
        st = cli_fail(CLI_EXIT_INPUT, "--case %g: must be a whole number from 1 to %zu", case_no, p.n_cases);
    if (st) {
        free(s.list);
        ss_config_free(&base);
        return st;
    }
    s.which = (size_t)case_no - 1;
    s.string_model = p.string_model != SS_STRING_PENDULUM;
    char header[MAX_KEYS * 130 + 200], fields[200];
    char *h = header;
    for (int k = 0; k < s.n_keys; k++)
        h += sprintf(h, "%s,", s.keys[k]);
    snprintf(h, sizeof header - (size_t)(h - header), "%s", cli_cell_header(s.string_model, fields, sizeof fields));
    int worker = cli_farm_rank() != 0;
    cli_checkpoint out;
    memset(&out, 0, sizeof out);
    resume_check rc = {&s};
    int done = 0;
    if (!worker &&
        ((st = cli_checkpoint_open(&out, c.output, header, resume_run, s.n_cases, row_is_case, &rc, &done)) || done)) {
        if (done && !quiet)
            fprintf(stderr, "stickslip: sweep: %s is complete (nothing to resume)\n", c.output);
        free(s.list);
        ss_config_free(&base);
        return st;
    }
    int threads = 1;
#ifdef _OPENMP
    threads = omp_get_max_threads();
#endif
    sweep_run run;
    memset(&run, 0, sizeof run);
    run.s = &s;
    run.out = &out;
    run.block = s.string_model ? 1 : PENDULUM_BLOCK;
    run.skip_rows = out.rows % run.block;
    run.first_row = out.rows;
    run.work = calloc((size_t)threads, sizeof *run.work);
    int oom = !run.work;
    for (int t = 0; !oom && t < threads; t++)
        oom = !(run.work[t] = ss_config_copy(base));
    cli_farm farm = {out.rows / run.block, (s.n_cases + run.block - 1) / run.block,
                     (size_t)run.block * ((size_t)s.n_keys * 32 + CLI_CELL_ROW_TEXT), block_text, emit_rows, &run,
                     !quiet && !worker && isatty(2) ? "sweep" : NULL};
    if (!oom)
        st = cli_farm_run(&farm);
    for (int t = 0; run.work && t < threads; t++)
        ss_config_free(&run.work[t]);
    free(run.work);
    free(s.list);
    ss_config_free(&base);
    if (worker)
        return oom ? CLI_EXIT_IO : 0;
    if (oom || st) {
        cli_checkpoint_close(&out);
        return oom ? cli_fail(CLI_EXIT_IO, "sweep: out of memory") : st;
    }
    st = cli_checkpoint_commit(&out);
    if (!st && run.invalid)
        fprintf(stderr, "stickslip: sweep: %ld of %ld cases have invalid parameters (empty fields)\n", run.invalid,
                s.n_cases - run.first_row);
    return st;
}
