/*
 * bench_core: speed of the core library on the seed paper's case (Sect. 3.1,
 * five friction cases), with the paper's damping model and with
 * kelvin-voigt. Measures
 *   1. ss_cycle_analyse, ns per friction case        (target <= 1000 ns)
 *   2. ss_critical_torque_difference, us per call    (target <= 50 us)
 *   3. ss_trajectory_run into a preallocated array,
 *      samples per second                            (target >= 1e7 /s)
 * Each figure is the median over several timed repetitions; the batch size of
 * a repetition is calibrated so that it lasts about REP_SECONDS. Results feed a
 * volatile sink so that no work can be optimised away. A benchmark, not a
 * test: it exits 0 whether or not targets are met (non-zero only on a
 * library error). Run by `make bench`.
 */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/utsname.h>
#include <time.h>
#include <unistd.h>

#include "bench_timing.h"
#include "stickslip.h"

#if defined(__clang__)
#define BENCH_COMPILER "clang "
#elif defined(__GNUC__)
#define BENCH_COMPILER "gcc "
#else
#define BENCH_COMPILER ""
#endif

#ifndef STICKSLIP_BENCH_FLAGS
#define STICKSLIP_BENCH_FLAGS "(not given: define STICKSLIP_BENCH_FLAGS)"
#endif

#define N_MODELS 2
#define REPS 7            /* timed repetitions per figure (median) */
#define REP_SECONDS 0.15  /* target length of one repetition */
#define TRAJ_REPS 5
#define TRAJ_DURATION 60.0 /* s of motion */
#define TRAJ_DT 1e-5       /* s */
#define TRAJ_MU_S 0.85

static volatile double sink; /* every result ends here */

static void die(const char *what, int st, const ss_error *err)
{
    fprintf(stderr, "bench_core: %s: %s (%s)%s%s\n", what, ss_status_name(st),
            err->message[0] ? err->message : ss_status_message(st), err->key[0] ? " key " : "", err->key);
    exit(1);
}

/* The paper's case with damping.model = model. */
static void load_case(const char *model, ss_params *p)
{
    ss_error err;
    memset(&err, 0, sizeof err);
    ss_config *cfg = ss_config_create();
    if (!cfg) {
        fprintf(stderr, "bench_core: out of memory\n");
        exit(1);
    }
    int st = ss_config_load_paper(cfg, &err);
    if (!st)
        st = ss_config_set(cfg, "damping.model", model, &err);
    if (!st)
        st = ss_config_resolve(cfg, p, &err);
    ss_config_free(&cfg);
    if (st)
        die("paper case", st, &err);
}

/* ---- 1. ss_cycle_analyse ------------------------------------------------ */

typedef struct cycle_ctx {
    ss_system sys[SS_MAX_CASES];
    size_t n;
    unsigned long round; /* advances the perturbation between batches */
} cycle_ctx;

/* Runs `calls` analyses over the cases in turn, each static torque nudged by
 * a relative 1e-12 * (round-robin index) so no two calls see the same input.
 * Returns elapsed seconds. */
static double cycle_batch(cycle_ctx *c, long calls)
{
    ss_error err;
    memset(&err, 0, sizeof err);
    double acc = 0.0;
    double t0 = now_s();
    for (long k = 0; k < calls; k++) {
        size_t i = (size_t)k % c->n;
        ss_system s = c->sys[i];
        s.static_torque *= 1.0 + 1e-12 * (double)((c->round + (unsigned long)k) % 1024u);
        ss_cycle cy;
        int st = ss_cycle_analyse(&s, 0, &cy, &err);
        if (st)
            die("ss_cycle_analyse", st, &err);
        acc += cy.peak_bit_speed + cy.torque_max + (double)cy.phases;
    }
    double t1 = now_s();
    c->round += (unsigned long)calls;
    sink += acc;
    return t1 - t0;
}

/* ---- 2. ss_critical_torque_difference ---------------------------------- */

typedef struct critical_ctx {
    ss_system sys;
    unsigned long round;
} critical_ctx;

static double critical_batch(critical_ctx *c, long calls)
{
    ss_error err;
    memset(&err, 0, sizeof err);
    double acc = 0.0;
    double t0 = now_s();
    for (long k = 0; k < calls; k++) {
        ss_system s = c->sys;
        s.kinetic_torque *= 1.0 + 1e-12 * (double)((c->round + (unsigned long)k) % 1024u);
        double d;
        int st = ss_critical_torque_difference(&s, &d, &err);
        if (st)
            die("ss_critical_torque_difference", st, &err);
        acc += d;
    }
    double t1 = now_s();
    c->round += (unsigned long)calls;
    sink += acc;
    return t1 - t0;
}

/* Calibrates the batch size of fn to about REP_SECONDS, then returns the
 * median time per call over REPS batches (s). */
typedef double (*batch_fn)(void *ctx, long calls);

static double cycle_batch_v(void *ctx, long calls) { return cycle_batch(ctx, calls); }
static double critical_batch_v(void *ctx, long calls) { return critical_batch(ctx, calls); }

static double per_call(batch_fn fn, void *ctx, long *calls_out)
{
    long calls = 16;
    double t = fn(ctx, calls); /* also warms the caches */
    while (t < 0.02 && calls < (1L << 30)) {
        calls *= 4;
        t = fn(ctx, calls);
    }
    calls = (long)((double)calls * REP_SECONDS / t) + 1;
    double v[REPS];
    for (int r = 0; r < REPS; r++)
        v[r] = fn(ctx, calls) / (double)calls;
    *calls_out = calls;
    return median(v, REPS);
}

/* ---- 3. ss_trajectory_run into memory ---------------------------------- */

typedef struct store {
    ss_sample *buf;
    size_t n, cap;
} store;

static int store_sample(void *user, const ss_sample *s)
{
    store *st = user;
    if (st->n >= st->cap)
        return 1; /* full: stop (reported as an error below) */
    st->buf[st->n++] = *s;
    return 0;
}

/* ---- the machine -------------------------------------------------------- */

static void cpu_model(char *out, size_t n)
{
    snprintf(out, n, "unknown");
    FILE *f = fopen("/proc/cpuinfo", "r");
    if (!f)
        return;
    char line[512];
    while (fgets(line, sizeof line, f)) {
        if (strncmp(line, "model name", 10) == 0 || strncmp(line, "Processor", 9) == 0 ||
            strncmp(line, "cpu model", 9) == 0) {
            char *colon = strchr(line, ':');
            if (!colon)
                continue;
            colon++;
            while (*colon == ' ' || *colon == '\t')
                colon++;
            colon[strcspn(colon, "\r\n")] = '\0';
            if (*colon) {
                snprintf(out, n, "%s", colon);
                break;
            }
        }
    }
    fclose(f);
}

typedef struct row {
    char what[96];
    char figure[32];
    char target[32];
    int met;
} row;

int main(void)
{
    static const char *const models[N_MODELS] = {"paper", "kelvin-voigt"};
    row rows[3 * N_MODELS + 1];
    size_t nrows = 0;
    double t_start = now_s();

    ss_params params[N_MODELS];
    for (int m = 0; m < N_MODELS; m++)
        load_case(models[m], &params[m]);

    /* 1. cycle analysis, ns per case */
    for (int m = 0; m < N_MODELS; m++) {
        static cycle_ctx c; /* large: keep off the stack */
        memset(&c, 0, sizeof c);
        c.n = params[m].n_cases;
        for (size_t i = 0; i < c.n; i++)
            c.sys[i] = ss_params_system(&params[m], i);
        long calls;
        double s = per_call(cycle_batch_v, &c, &calls);
        row *r = &rows[nrows++];
        snprintf(r->what, sizeof r->what, "ss_cycle_analyse (%s, %zu cases)", models[m], c.n);
        snprintf(r->figure, sizeof r->figure, "%.0f ns/case", s * 1e9);
        snprintf(r->target, sizeof r->target, "<= 1000 ns/case");
        r->met = s * 1e9 <= 1000.0;
    }

    /* 1b. the costliest case alone: mu_S = 0.85 sticks (two phases per cycle) */
    {
        static cycle_ctx c;
        memset(&c, 0, sizeof c);
        c.n = 1;
        c.sys[0] = ss_params_system(&params[0], 0);
        long calls;
        double s = per_call(cycle_batch_v, &c, &calls);
        row *r = &rows[nrows++];
        snprintf(r->what, sizeof r->what, "ss_cycle_analyse (%s, mu_S 0.85 only: stick-slip)", models[0]);
        snprintf(r->figure, sizeof r->figure, "%.0f ns/case", s * 1e9);
        snprintf(r->target, sizeof r->target, "<= 1000 ns/case");
        r->met = s * 1e9 <= 1000.0;
    }

    /* 2. critical torque difference, us per call */
    for (int m = 0; m < N_MODELS; m++) {
        critical_ctx c;
        memset(&c, 0, sizeof c);
        c.sys = ss_params_system(&params[m], 0);
        long calls;
        double s = per_call(critical_batch_v, &c, &calls);
        row *r = &rows[nrows++];
        snprintf(r->what, sizeof r->what, "ss_critical_torque_difference (%s)", models[m]);
        snprintf(r->figure, sizeof r->figure, "%.2f us/call", s * 1e6);
        snprintf(r->target, sizeof r->target, "<= 50 us/call");
        r->met = s * 1e6 <= 50.0;
    }

    /* 3. trajectory samples into memory, samples per second */
    size_t grid = (size_t)(TRAJ_DURATION / TRAJ_DT) + 1;
    store sto = {NULL, 0, grid + grid / 10 + 100000}; /* room for event rows */
    sto.buf = malloc(sto.cap * sizeof *sto.buf);
    if (!sto.buf) {
        fprintf(stderr, "bench_core: cannot allocate %zu samples\n", sto.cap);
        return 1;
    }
    memset(sto.buf, 0, sto.cap * sizeof *sto.buf); /* fault the pages in before timing */
    for (int m = 0; m < N_MODELS; m++) {
        size_t ci = 0;
        for (size_t i = 0; i < params[m].n_cases; i++)
            if (fabs(params[m].mu_s[i] - TRAJ_MU_S) < 1e-12)
                ci = i;
        ss_system sys = ss_params_system(&params[m], ci);
        ss_run_options opts;
        memset(&opts, 0, sizeof opts);
        opts.start.kind = SS_START_PAPER;
        opts.duration = TRAJ_DURATION;
        opts.cycles = 0;
        opts.dt = TRAJ_DT;
        opts.max_phases = 0;
        double v[TRAJ_REPS];
        long rows_written = 0;
        for (int r = 0; r < TRAJ_REPS; r++) {
            ss_error err;
            memset(&err, 0, sizeof err);
            ss_run_summary sum;
            sto.n = 0;
            double t0 = now_s();
            int st = ss_trajectory_run(&sys, &opts, store_sample, &sto, &sum, &err);
            double t1 = now_s();
            if (st == SS_STOPPED) {
                fprintf(stderr, "bench_core: sample buffer of %zu too small\n", sto.cap);
                return 1;
            }
            if (st < 0)
                die("ss_trajectory_run", st, &err);
            rows_written = sum.rows;
            v[r] = (double)sum.rows / (t1 - t0);
            sink += sto.buf[sto.n / 2].bit_speed + sto.buf[sto.n - 1].drive_torque;
        }
        double rate = median(v, TRAJ_REPS);
        row *rr = &rows[nrows++];
        snprintf(rr->what, sizeof rr->what, "ss_trajectory_run to memory (%s, mu_S %.2f, %ld rows)",
                 models[m], params[m].mu_s[ci], rows_written);
        snprintf(rr->figure, sizeof rr->figure, "%.1f M samples/s", rate * 1e-6);
        snprintf(rr->target, sizeof rr->target, ">= 10 M samples/s");
        rr->met = rate >= 1e7;
    }
    free(sto.buf);

    /* Report */
    struct utsname u;
    const char *machine = uname(&u) == 0 ? u.machine : "unknown";
    char cpu[256];
    cpu_model(cpu, sizeof cpu);
    long cores = sysconf(_SC_NPROCESSORS_ONLN);

    printf("stickslip bench_core: seed paper's case (Sect. 3.1), median of %d (trajectory: %d) repetitions\n",
           REPS, TRAJ_REPS);
    printf("machine:  %s, %s, %ld cores online\n", machine, cpu, cores);
    printf("compiler: %s\n", BENCH_COMPILER __VERSION__);
    printf("flags:    %s\n\n", STICKSLIP_BENCH_FLAGS);
    printf("%-70s %-20s %-20s %s\n", "measure", "figure", "target", "met");
    for (size_t i = 0; i < nrows; i++)
        printf("%-70s %-20s %-20s %s\n", rows[i].what, rows[i].figure, rows[i].target,
               rows[i].met ? "yes" : "NO");
    printf("\n(checksum %.6g, %.1f s total)\n", (double)sink, now_s() - t_start);
    return 0;
}
