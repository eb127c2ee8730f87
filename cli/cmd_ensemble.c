/*
 * `stickslip ensemble`: the probability of stick-slip when inputs are known
 * only as distributions. Parameter sets are drawn (include/stickslip/sweep/
 * sampling.h: Sobol' points by default, a Latin hypercube or pseudo-random
 * points), each is run as a sweep case (cli/cells.c), and the verdicts give
 * the probability of stick-slip with its Wilson interval, the SSI's and the
 * period's distributions, and first-order sensitivity indices of the
 * verdict and of the SSI per input (docs/scale.md, section 3). Sample i is
 * the same whatever the threads (its point depends on the design, the seed
 * and i only). -o FILE writes every sample's row, checkpointed as sweep's
 * (cli/checkpoint.c), so --resume goes on after an interruption.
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

#include "cells.h"
#include "checkpoint.h"
#include "cli.h"
#include "farm.h"

static const char help[] =
    "usage: stickslip ensemble --vary KEY=DIST [--vary ...] [--samples N] [OPTIONS]\n"
    "\n"
    "Draws N parameter sets of the varied keys, runs each (as sweep runs a case: the pendulum's exact\n"
    "cycle, a string's verdict from rest) and reports the probability of stick-slip with its 95 %\n"
    "Wilson interval, the distribution of the SSI (all cases) and of the period (stick-slip cases:\n"
    "mean, sd, 5/25/50/75/95 % quantiles), and first-order sensitivity indices (the share of the\n"
    "variance of the verdict and of the SSI explained by each input alone; binned estimator, bias\n"
    "corrected). DIST is uniform:LO:HI, normal:MEAN:SD, lognormal:MEDIAN:SIGMA (of the log) or\n"
    "triangular:LO:MODE:HI. Undecided cases (a string's verdict that ran out of time) and cases the\n"
    "config refuses are counted apart and left out of the probability.\n"
    "JSON keys: samples, design, seed, inputs [{key, distribution}], cases {decided, stick_slip,\n"
    "undecided, invalid}, probability, probability_interval [lo, hi], ssi and period {count, mean,\n"
    "sd, q05, q25, q50, q75, q95}, sensitivity [{key, stick_slip, ssi}].\n"
    "\n"
    "options:\n"
    "  --vary KEY=DIST       an uncertain input and its distribution (repeatable, up to 40)\n"
    "  --samples N           parameter sets (default 1000; at most 1e7)\n"
    "  --design NAME         sobol (default), niederreiter, lhs or random\n"
    "  --seed S              the seed of lhs and random, and of a random shift of the Sobol' and\n"
    "                        Niederreiter points (0: none; default 1 for lhs and random, 0 else)\n"
    "  --case N              friction case when no key is a friction list (default 1)\n"
    "  -o FILE               also every sample's row (sample, the keys, then sweep's fields), as CSV\n"
    "  --resume              go on from FILE.partial of an interrupted run (needs -o FILE)\n"
    "  --quiet               no progress bar on stderr\n"
    "%s";

#define MAX_INPUTS SS_DESIGN_MAX_DIMENSION
#define MAX_SAMPLES 10000000L

typedef struct ensemble {
    int d;
    char keys[MAX_INPUTS][128];
    char dist_text[MAX_INPUTS][128];
    ss_distribution_spec dist[MAX_INPUTS];
    long n;
    double *x;           /* [n][d]: the inputs */
    signed char *sticks; /* 1, 0; -1 undecided, -2 invalid */
    double *ssi, *period;
    size_t which;
    int string_model;
} ensemble;

/* The row's keys: the sample's number and its inputs. */
static void row_keys(const ensemble *e, long i, double *v)
{
    v[0] = (double)i;
    memcpy(v + 1, e->x + (size_t)i * (size_t)e->d, (size_t)e->d * sizeof *v);
}

static void keep(ensemble *e, long i, const cli_cell *c)
{
    e->sticks[i] = !c->valid ? -2 : (c->verdict == SS_VERDICT_UNDECIDED) ? -1 : (signed char)c->stick_slip;
    e->ssi[i] = c->valid ? c->ssi : NAN;
    e->period[i] = c->valid && c->stick_slip ? c->period : NAN;
}

/* A resumed row: this run's sample when its keys are; its outcome read back. */
static int row_is_sample(void *user, long r, const char *line)
{
    ensemble *e = user;
    double v[MAX_INPUTS + 1];
    row_keys(e, r, v);
    char want[(MAX_INPUTS + 1) * 64], *p = want;
    for (int k = 0; k <= e->d; k++) {
        p += cli_format_double(p, 64, v[k]);
        *p++ = ',';
    }
    size_t n = (size_t)(p - want);
    if (strncmp(line, want, n) != 0)
        return 0;
    cli_cell c;
    if (cli_cell_parse_row(line, e->d + 1, e->string_model, &c))
        return 0;
    keep(e, r, &c);
    return 1;
}

typedef struct moments {
    long count;
    double mean, sd, q[5];
} moments;

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static moments describe(const double *v, long n)
{
    moments m = {0, NAN, NAN, {NAN, NAN, NAN, NAN, NAN}};
    double *s = malloc((size_t)(n > 0 ? n : 1) * sizeof *s);
    if (!s)
        return m;
    for (long i = 0; i < n; i++)
        if (isfinite(v[i]))
            s[m.count++] = v[i];
    if (m.count) {
        qsort(s, (size_t)m.count, sizeof *s, cmp_double);
        double sum = 0.0, ss = 0.0;
        for (long i = 0; i < m.count; i++)
            sum += s[i];
        m.mean = sum / (double)m.count;
        for (long i = 0; i < m.count; i++)
            ss += (s[i] - m.mean) * (s[i] - m.mean);
        m.sd = m.count > 1 ? sqrt(ss / (double)(m.count - 1)) : 0.0;
        static const double at[5] = {0.05, 0.25, 0.5, 0.75, 0.95};
        for (int k = 0; k < 5; k++) {
            /* linear between order statistics (type 7) */
            double h = (double)(m.count - 1) * at[k];
            long lo = (long)floor(h);
            long hi = lo + 1 < m.count ? lo + 1 : lo;
            m.q[k] = s[lo] + (h - (double)lo) * (s[hi] - s[lo]);
        }
    }
    free(s);
    return m;
}

typedef struct ranked {
    double x;
    double y;
} ranked;

static int cmp_ranked(const void *a, const void *b)
{
    double x = ((const ranked *)a)->x, y = ((const ranked *)b)->x;
    return (x > y) - (x < y);
}

/* The first-order index of input k for outcome y (NAN where undefined):
 * the samples sorted by x_k in B = floor(sqrt(n)) bins of equal count,
 * S = sum_b n_b (mean_b - mean)^2 / sum_i (y_i - mean)^2, less the value
 * (B - 1) / (n - 1) it takes on average when y does not depend on x_k,
 * rescaled and kept in [0, 1]. */
static double first_order(const ensemble *e, int k, const double *y)
{
    ranked *r = malloc((size_t)e->n * sizeof *r);
    if (!r)
        return NAN;
    long n = 0;
    for (long i = 0; i < e->n; i++)
        if (isfinite(y[i]))
            r[n++] = (ranked){e->x[(size_t)i * (size_t)e->d + (size_t)k], y[i]};
    double s = NAN;
    if (n >= 16) {
        qsort(r, (size_t)n, sizeof *r, cmp_ranked);
        long bins = (long)floor(sqrt((double)n));
        double mean = 0.0, total = 0.0, between = 0.0;
        for (long i = 0; i < n; i++)
            mean += r[i].y;
        mean /= (double)n;
        for (long i = 0; i < n; i++)
            total += (r[i].y - mean) * (r[i].y - mean);
        for (long b = 0; b < bins; b++) {
            long i0 = b * n / bins, i1 = (b + 1) * n / bins;
            double m = 0.0;
            for (long i = i0; i < i1; i++)
                m += r[i].y;
            m /= (double)(i1 - i0);
            between += (double)(i1 - i0) * (m - mean) * (m - mean);
        }
        if (total > 0.0) {
            double raw = between / total, bias = (double)(bins - 1) / (double)(n - 1);
            s = (raw - bias) / (1.0 - bias);
            s = s < 0.0 ? 0.0 : s > 1.0 ? 1.0 : s;
        }
    }
    free(r);
    return s;
}

static void json_moments(cJSON *root, const char *name, const moments *m)
{
    cJSON *o = cJSON_AddObjectToObject(root, name);
    cJSON_AddNumberToObject(o, "count", (double)m->count);
    cli_json_number(o, "mean", m->mean);
    cli_json_number(o, "sd", m->sd);
    static const char *const q[5] = {"q05", "q25", "q50", "q75", "q95"};
    for (int k = 0; k < 5; k++)
        cli_json_number(o, q[k], m->q[k]);
}

static void print_moments(const char *name, const moments *m)
{
    if (!m->count) {
        printf("  %-8s no case\n", name);
        return;
    }
    printf("  %-8s mean %.4g, sd %.3g; 5/25/50/75/95 %%: %.4g %.4g %.4g %.4g %.4g (%ld cases)\n", name, m->mean, m->sd,
           m->q[0], m->q[1], m->q[2], m->q[3], m->q[4], m->count);
}

static int report(const cli_common *c, const ensemble *e, int design, uint64_t seed)
{
    long decided = 0, sticks = 0, undecided = 0, invalid = 0;
    double *ind = malloc((size_t)e->n * sizeof *ind);
    if (!ind)
        return cli_fail(CLI_EXIT_IO, "out of memory");
    for (long i = 0; i < e->n; i++) {
        int s = e->sticks[i];
        ind[i] = s >= 0 ? (double)s : NAN;
        decided += s >= 0;
        sticks += s == 1;
        undecided += s == -1;
        invalid += s == -2;
    }
    /* the Wilson score interval at 95 % */
    const double z = 1.959963984540054;
    double p = decided ? (double)sticks / (double)decided : NAN, lo = NAN, hi = NAN;
    if (decided) {
        double nn = (double)decided, centre = (p + z * z / (2 * nn)) / (1 + z * z / nn);
        double half = z / (1 + z * z / nn) * sqrt(p * (1 - p) / nn + z * z / (4 * nn * nn));
        lo = fmax(0.0, centre - half);
        hi = fmin(1.0, centre + half);
    }
    moments ssi = describe(e->ssi, e->n), period = describe(e->period, e->n);
    double s_stick[MAX_INPUTS], s_ssi[MAX_INPUTS];
    for (int k = 0; k < e->d; k++) {
        s_stick[k] = first_order(e, k, ind);
        s_ssi[k] = first_order(e, k, e->ssi);
    }
    free(ind);
    if (c->json) {
        cJSON *root = cJSON_CreateObject();
        cJSON_AddNumberToObject(root, "samples", (double)e->n);
        cJSON_AddStringToObject(root, "design", ss_design_name(design));
        cJSON_AddNumberToObject(root, "seed", (double)seed);
        cJSON *in = cJSON_AddArrayToObject(root, "inputs");
        for (int k = 0; k < e->d; k++) {
            cJSON *o = cJSON_CreateObject();
            cJSON_AddStringToObject(o, "key", e->keys[k]);
            cJSON_AddStringToObject(o, "distribution", e->dist_text[k]);
            cJSON_AddItemToArray(in, o);
        }
        cJSON *cs = cJSON_AddObjectToObject(root, "cases");
        cJSON_AddNumberToObject(cs, "decided", (double)decided);
        cJSON_AddNumberToObject(cs, "stick_slip", (double)sticks);
        cJSON_AddNumberToObject(cs, "undecided", (double)undecided);
        cJSON_AddNumberToObject(cs, "invalid", (double)invalid);
        cli_json_number(root, "probability", p);
        cJSON *iv = cJSON_AddArrayToObject(root, "probability_interval");
        cJSON_AddItemToArray(iv, cli_json_number_item(lo));
        cJSON_AddItemToArray(iv, cli_json_number_item(hi));
        json_moments(root, "ssi", &ssi);
        json_moments(root, "period", &period);
        cJSON *sa = cJSON_AddArrayToObject(root, "sensitivity");
        for (int k = 0; k < e->d; k++) {
            cJSON *o = cJSON_CreateObject();
            cJSON_AddStringToObject(o, "key", e->keys[k]);
            cli_json_number(o, "stick_slip", s_stick[k]);
            cli_json_number(o, "ssi", s_ssi[k]);
            cJSON_AddItemToArray(sa, o);
        }
        return cli_json_print(root);
    }
    printf("ensemble of %ld samples (%s design, seed %llu) over", e->n, ss_design_name(design),
           (unsigned long long)seed);
    for (int k = 0; k < e->d; k++)
        printf("%s %s = %s", k ? "," : "", e->keys[k], e->dist_text[k]);
    printf("\n");
    if (decided)
        printf("  probability of stick-slip %.4f (95 %% interval %.4f to %.4f; %ld of %ld decided cases)\n", p, lo, hi,
               sticks, decided);
    else
        printf("  probability of stick-slip: no decided case\n");
    if (undecided || invalid)
        printf("  left out: %ld undecided, %ld invalid\n", undecided, invalid);
    print_moments("ssi", &ssi);
    print_moments("period", &period);
    printf("  first-order sensitivity (share of the variance; stick-slip verdict, ssi):\n");
    for (int k = 0; k < e->d; k++)
        printf("    %-28s %.3f  %.3f\n", e->keys[k], s_stick[k], s_ssi[k]);
    return cli_finish_stdout();
}

static int parse_vary(ensemble *e, const char *text)
{
    if (e->d == MAX_INPUTS)
        return cli_fail(CLI_EXIT_INPUT, "--vary: at most %d inputs", MAX_INPUTS);
    const char *eq = strchr(text, '=');
    if (!eq || eq == text || (size_t)(eq - text) >= sizeof e->keys[0] || strlen(eq + 1) >= sizeof e->dist_text[0])
        return cli_fail(CLI_EXIT_INPUT, "--vary '%.60s': expected KEY=DIST (e.g. friction.mu_s=uniform:0.6:1)", text);
    char *key = e->keys[e->d];
    snprintf(key, sizeof e->keys[0], "%.*s", (int)(eq - text), text);
    const ss_setting *s = ss_setting_find(key);
    if (!s || (s->kind != SS_VALUE_NUMBER && s->kind != SS_VALUE_LIST) || strcmp(s->section, "start") == 0)
        return cli_fail(CLI_EXIT_INPUT, "--vary: '%.60s' is not a numeric key of the model (see stickslip keys)", key);
    for (int k = 0; k < e->d; k++)
        if (strcmp(e->keys[k], key) == 0)
            return cli_fail(CLI_EXIT_INPUT, "--vary: key %s is varied twice", key);
    ss_error err;
    if (ss_distribution_parse(eq + 1, key, &e->dist[e->d], &err))
        return cli_fail(CLI_EXIT_INPUT, "--vary %s", err.message);
    snprintf(e->dist_text[e->d], sizeof e->dist_text[0], "%s", eq + 1);
    e->d++;
    return 0;
}

/* A run: the threads' configs, the output, the next row to take in. */
typedef struct ensemble_run {
    ensemble *e;
    ss_config **work; /* one per thread */
    cli_checkpoint *out; /* NULL: no sample file */
    long block, next_row;
} ensemble_run;

/* Block b's samples, run and written as rows. */
static size_t sample_rows(void *user, int thread, long b, char *text)
{
    const ensemble_run *r = user;
    const ensemble *e = r->e;
    ss_config *work = r->work[thread];
    long c0 = b * r->block, c1 = c0 + r->block < e->n ? c0 + r->block : e->n;
    char *q = text;
    for (long i = c0; i < c1; i++) {
        cli_cell cell;
        memset(&cell, 0, sizeof cell);
        ss_error err;
        int bad = 0;
        for (int k = 0; !bad && k < e->d; k++)
            bad = ss_config_set_number(work, e->keys[k], e->x[(size_t)i * (size_t)e->d + (size_t)k], &err) != 0;
        if (!bad) {
            cli_cell_compute(work, e->which, &cell);
            cli_cell_to_units(&cell);
        }
        double v[MAX_INPUTS + 1];
        row_keys(e, i, v);
        q = cli_cell_format_row(v, e->d + 1, &cell, e->string_model, q);
    }
    return (size_t)(q - text);
}

/* Block b's rows in order: each sample's outcome read back (whoever ran it),
 * the rows a resumed file lacks to the file. */
static int emit_samples(void *user, int thread, long b, const char *text, size_t len)
{
    ensemble_run *r = user;
    (void)thread;
    (void)b;
    const char *end = text + len, *from = NULL;
    char line[8192];
    for (const char *row = text; row < end;) {
        const char *nl = memchr(row, '\n', (size_t)(end - row));
        size_t n = (size_t)(nl - row);
        if (n >= sizeof line)
            return cli_fail(CLI_EXIT_IO, "ensemble: a sample's row of %zu characters", n);
        memcpy(line, row, n);
        line[n] = '\0';
        long index = strtol(line, NULL, 10);
        if (index >= r->next_row) {
            if (!from)
                from = row;
            row_is_sample(r->e, index, line);
        }
        row = nl + 1;
    }
    return from && r->out ? cli_checkpoint_write(r->out, from, (size_t)(end - from)) : 0;
}

static void ensemble_free(ensemble *e)
{
    free(e->x);
    free(e->sticks);
    free(e->ssi);
    free(e->period);
}

int cli_cmd_ensemble(int argc, char **argv)
{
    cli_common c;
    memset(&c, 0, sizeof c);
    ensemble e;
    memset(&e, 0, sizeof e);
    double samples = 1000, case_no = 1, seed_value = -1;
    int quiet = 0, resume_run = 0, design = SS_DESIGN_SOBOL;
    for (int i = 1; i < argc; i++) {
        int r = cli_common_option(&c, argc, argv, &i);
        if (r < 0)
            return CLI_EXIT_INPUT;
        if (r == 1)
            continue;
        const char *a = argv[i];
        int st = 0;
        if ((strcmp(a, "--vary") == 0 || strcmp(a, "--design") == 0) && i + 1 >= argc)
            return cli_fail(CLI_EXIT_INPUT, "option %s needs a value", a);
        if (strcmp(a, "--vary") == 0) {
            st = parse_vary(&e, argv[++i]);
        } else if (strcmp(a, "--design") == 0) {
            design = ss_design_find(argv[++i]);
            if (design < 0)
                return cli_fail(CLI_EXIT_INPUT, "--design '%.40s': must be sobol, niederreiter, lhs or random",
                                argv[i]);
        } else if (strcmp(a, "--samples") == 0) {
            st = cli_number_option(argc, argv, &i, &samples);
            if (!st && !(samples >= 1 && samples <= (double)MAX_SAMPLES && samples == floor(samples)))
                st = cli_fail(CLI_EXIT_INPUT, "--samples %g: a whole number from 1 to %ld", samples, MAX_SAMPLES);
        } else if (strcmp(a, "--seed") == 0) {
            st = cli_number_option(argc, argv, &i, &seed_value);
            if (!st && !(seed_value >= 0 && seed_value <= 9007199254740992.0 && seed_value == floor(seed_value)))
                st = cli_fail(CLI_EXIT_INPUT, "--seed %g: a whole number from 0 to 2^53", seed_value);
        } else if (strcmp(a, "--case") == 0) {
            st = cli_number_option(argc, argv, &i, &case_no);
        } else if (strcmp(a, "--quiet") == 0) {
            quiet = 1;
        } else if (strcmp(a, "--resume") == 0) {
            resume_run = 1;
        } else {
            return cli_fail(CLI_EXIT_INPUT, "ensemble: unknown option '%.40s' (see stickslip ensemble --help)", a);
        }
        if (st)
            return st;
    }
    if (c.help)
        return cli_print_help(help, cli_config_help);
    if (!e.d)
        return cli_fail(CLI_EXIT_INPUT, "ensemble: give the uncertain inputs, --vary KEY=DIST (repeatable)");
    uint64_t seed = seed_value >= 0 ? (uint64_t)seed_value
                    : (design == SS_DESIGN_LHS || design == SS_DESIGN_RANDOM) ? 1u
                                                                               : 0u;
    ss_config *base = NULL;
    ss_params p;
    int st = cli_load_config(&c, &base);
    if (!st)
        st = cli_resolve(&c, base, &p);
    if (!st && !(case_no >= 1 && case_no <= (double)p.n_cases && case_no == floor(case_no)))
        st = cli_fail(CLI_EXIT_INPUT, "--case %g: must be a whole number from 1 to %zu", case_no, p.n_cases);
    e.n = (long)samples;
    if (!st) {
        e.x = malloc((size_t)e.n * (size_t)e.d * sizeof *e.x);
        e.sticks = malloc((size_t)e.n);
        e.ssi = malloc((size_t)e.n * sizeof *e.ssi);
        e.period = malloc((size_t)e.n * sizeof *e.period);
        if (!e.x || !e.sticks || !e.ssi || !e.period)
            st = cli_fail(CLI_EXIT_IO, "ensemble: out of memory for %ld samples", e.n);
    }
    ss_error err;
    if (!st && ss_design_points(design, (size_t)e.d, (size_t)e.n, seed, e.x, &err))
        st = cli_fail(err.status == SS_ERR_INPUT ? CLI_EXIT_INPUT : CLI_EXIT_IO, "ensemble: %s", err.message);
    for (long i = 0; !st && i < e.n; i++)
        for (int k = 0; k < e.d; k++) {
            double *v = &e.x[(size_t)i * (size_t)e.d + (size_t)k];
            *v = ss_distribution_quantile(&e.dist[k], *v);
        }
    if (st) {
        ensemble_free(&e);
        ss_config_free(&base);
        return st;
    }
    e.which = (size_t)case_no - 1;
    e.string_model = p.string_model != SS_STRING_PENDULUM;
    char header[MAX_INPUTS * 130 + 220], fields[200], *h = header;
    h += sprintf(h, "sample,");
    for (int k = 0; k < e.d; k++)
        h += sprintf(h, "%s,", e.keys[k]);
    snprintf(h, sizeof header - (size_t)(h - header), "%s", cli_cell_header(e.string_model, fields, sizeof fields));
    cli_checkpoint out = {0};
    int worker = cli_farm_rank() != 0;
    int done = 0, writing = c.output != NULL && !worker;
    if (writing && (st = cli_checkpoint_open(&out, c.output, header, resume_run, e.n, row_is_sample, &e, &done))) {
        ensemble_free(&e);
        ss_config_free(&base);
        return st;
    }
    if (!c.output && resume_run) {
        ensemble_free(&e);
        ss_config_free(&base);
        return cli_fail(CLI_EXIT_INPUT, "--resume needs -o FILE (the samples' checkpoint)");
    }
    if (done) {
        /* a finished run: its rows are read back for the report */
        FILE *fp = fopen(c.output, "r");
        char line[8192];
        long r = -1;
        while (fp && fgets(line, sizeof line, fp)) {
            line[strcspn(line, "\n")] = '\0';
            if (r >= 0 && (r >= e.n || !row_is_sample(&e, r, line)))
                break;
            r++;
        }
        if (fp)
            fclose(fp);
        if (r != e.n) {
            ensemble_free(&e);
            ss_config_free(&base);
            return cli_fail(CLI_EXIT_INPUT, "--resume: %s is another ensemble's (row %ld): remove it", c.output,
                            r + 1);
        }
    }
    int threads = 1;
#ifdef _OPENMP
    threads = omp_get_max_threads();
#endif
    ensemble_run run;
    memset(&run, 0, sizeof run);
    run.e = &e;
    run.out = writing ? &out : NULL;
    run.block = e.string_model ? 1 : 256;
    long first = done ? e.n : out.rows;
    run.next_row = first;
    run.work = calloc((size_t)threads, sizeof *run.work);
    int oom = !run.work;
    for (int t = 0; !oom && t < threads; t++)
        oom = !(run.work[t] = ss_config_copy(base));
    long n_blocks = (e.n + run.block - 1) / run.block;
    cli_farm farm = {done ? n_blocks : first / run.block, n_blocks,
                     (size_t)run.block * ((size_t)(e.d + 1) * 32 + CLI_CELL_ROW_TEXT), sample_rows, emit_samples, &run,
                     !quiet && !worker && isatty(2) ? "ensemble" : NULL};
    if (!oom)
        st = cli_farm_run(&farm);
    for (int t = 0; run.work && t < threads; t++)
        ss_config_free(&run.work[t]);
    free(run.work);
    ss_config_free(&base);
    if (worker) {
        ensemble_free(&e);
        return oom ? CLI_EXIT_IO : 0;
    }
    if (oom || st) {
        if (writing)
            cli_checkpoint_close(&out);
        ensemble_free(&e);
        return oom ? cli_fail(CLI_EXIT_IO, "ensemble: out of memory") : st;
    }
    if (writing && !done && (st = cli_checkpoint_commit(&out))) {
        ensemble_free(&e);
        return st;
    }
    st = report(&c, &e, design, seed);
    ensemble_free(&e);
    return st;
}
