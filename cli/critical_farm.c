/*
 * `critical --param` over the block farm (cli/farm.c): the same boundaries as
 * the library's ss_param_boundaries, in two rounds that threads and MPI
 * ranks share. First every grid point's predicate (a block a point, or 64
 * for the pendulum), then every bracket's bisection down to adjacent
 * doubles (a block a bracket, numbered 2 i + the predicate at point i - 1,
 * so a worker rank knows the bracket without the grid's answers), and the
 * boundaries assembled in grid order by ss_param_assemble. Values travel
 * as hexadecimal floating point (C's %a), exactly.
 */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "cli.h"
#include "critical_farm.h"
#include "farm.h"

#define PENDULUM_POINTS_PER_BLOCK 64

/* An error as the library reports one: its status, key and message. */
static int fail(ss_error *err, int status, const char *key, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    err->status = status;
    snprintf(err->key, sizeof err->key, "%s", key);
    vsnprintf(err->message, sizeof err->message, fmt, ap);
    va_end(ap);
    return status;
}

typedef struct scan_run {
    const ss_param_scan *scan;
    const char *key;
    size_t which;
    long per_block;
    ss_config **work; /* one per thread */
    int *sticks;      /* rank 0: each grid point's predicate */
    double *refined;  /* rank 0: each bracket's value, at its upper point */
} scan_run;

static size_t point_text(void *user, int thread, long b, char *text)
{
    const scan_run *r = user;
    char *q = text;
    long i1 = (b + 1) * r->per_block < r->scan->points ? (b + 1) * r->per_block : r->scan->points;
    for (long i = b * r->per_block; i < i1; i++) {
        ss_error err;
        int now = ss_param_sticks_at(r->work[thread], r->key, r->which, ss_param_grid_value(r->scan, (int)i), &err);
        q += sprintf(q, "%d\n", now);
    }
    return (size_t)(q - text);
}

static int point_emit(void *user, int thread, long b, const char *text, size_t len)
{
    const scan_run *r = user;
    (void)thread;
    (void)len;
    long i1 = (b + 1) * r->per_block < r->scan->points ? (b + 1) * r->per_block : r->scan->points;
    const char *p = text;
    for (long i = b * r->per_block; i < i1; i++) {
        char *end;
        r->sticks[i] = (int)strtol(p, &end, 10);
        p = end + 1;
    }
    return 0;
}

static size_t bracket_text(void *user, int thread, long id, char *text)
{
    const scan_run *r = user;
    int i = (int)(id / 2), at_lo = (int)(id % 2);
    double value;
    ss_param_refine(r->work[thread], r->key, r->which, ss_param_grid_value(r->scan, i - 1),
                    ss_param_grid_value(r->scan, i), at_lo, &value);
    return (size_t)sprintf(text, "%a\n", value);
}

static int bracket_emit(void *user, int thread, long id, const char *text, size_t len)
{
    const scan_run *r = user;
    (void)thread;
    (void)len;
    r->refined[id / 2] = strtod(text, NULL);
    return 0;
}

int cli_param_boundaries(const ss_config *cfg, const char *key, const ss_param_scan *scan, int string_model,
                         ss_param_boundary *out, int *found, int *sticks_at_lo, ss_error *err)
{
    *found = 0;
    *sticks_at_lo = -1;
    int st = ss_param_scan_check(key, scan, err);
    if (st)
        return st;
    int threads = 1;
#ifdef _OPENMP
    threads = omp_get_max_threads();
#endif
    scan_run r = {scan, key, ss_param_case(key, scan), string_model ? 1 : PENDULUM_POINTS_PER_BLOCK, NULL, NULL, NULL};
    r.work = calloc((size_t)threads, sizeof *r.work);
    r.sticks = malloc((size_t)scan->points * sizeof *r.sticks);
    r.refined = malloc((size_t)scan->points * sizeof *r.refined);
    long *ids = malloc((size_t)scan->points * sizeof *ids);
    int oom = !r.work || !r.sticks || !r.refined || !ids;
    for (int t = 0; !oom && t < threads; t++)
        oom = !(r.work[t] = ss_config_copy(cfg));
    if (oom)
        st = fail(err, SS_ERR_NOMEM, "", "out of memory");
    const char *label = string_model && cli_farm_rank() == 0 && isatty(2) ? "critical" : NULL;
    long blocks = (scan->points + r.per_block - 1) / r.per_block;
    cli_farm points = {0, blocks, NULL, (size_t)r.per_block * 16, point_text, point_emit, &r, label};
    if (!st && cli_farm_run(&points))
        st = fail(err, SS_ERR_IO, "", "the grid's points could not be computed");
    /* the brackets: numbered 2 i + the predicate at i - 1 (rank 0 knows them) */
    long n_brackets = 0;
    for (int i = 0; !st && cli_farm_rank() == 0 && i < scan->points; i++) {
        r.refined[i] = NAN;
        if (ss_param_bracket(r.sticks, i))
            ids[n_brackets++] = 2L * i + r.sticks[i - 1];
    }
    cli_farm brackets = {0, n_brackets, ids, 64, bracket_text, bracket_emit, &r, NULL};
    if (!st && cli_farm_run(&brackets))
        st = fail(err, SS_ERR_IO, "", "the brackets could not be refined");
    if (!st && cli_farm_rank() == 0) {
        int any = 0, last_invalid = -1;
        for (int i = 0; i < scan->points; i++) {
            any |= r.sticks[i] >= 0;
            if (r.sticks[i] < 0)
                last_invalid = i;
        }
        if (any) {
            ss_param_assemble(scan, r.sticks, r.refined, out, scan->points, found, sticks_at_lo);
        } else {
            /* the library's message: the last invalid point's */
            ss_error point_err;
            ss_param_sticks_at(r.work[0], key, r.which, ss_param_grid_value(scan, last_invalid), &point_err);
            st = fail(err, SS_ERR_INPUT, key, "%s: no valid configuration in %g to %g (%s)", key, scan->lo,
                              scan->hi, point_err.message);
        }
    }
    for (int t = 0; r.work && t < threads; t++)
        ss_config_free(&r.work[t]);
    free(r.work);
    free(r.sticks);
    free(r.refined);
    free(ids);
    return st;
}
