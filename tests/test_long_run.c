/*
 * Long runs of the paper's case 1 (mu_S = 0.85, damping model paper).
 *
 * (1) 10^6 stick-slip cycles phase by phase through ss_solver_step (no
 *     sampling). A breakaway restores the state (x_b, x' = -phi) exactly,
 *     so every cycle repeats the first bit for bit in relative time: each
 *     slip has the same x0, x0', p, q and x1 as the first, each stick the
 *     same x0 and x1; only the absolute times carry the rounding of
 *     t0 + tau. Checked: every cycle's period equals the first's (the
 *     period of ss_cycle_analyse) to 1e-9 relative (in fact to 2 ulps of
 *     t); the n-th breakaway time t_n stays within n ulp(P) + sum of ulp(t)
 *     over the additions so far of n P (the accumulated rounding, no
 *     drift), and |t_n - n P| / (n P) < 1e-9.
 * (2) ss_trajectory_run over 10^5 cycles with dt = 0.05 s and a callback
 *     that counts the rows and checks that time never decreases, that
 *     every grid point k dt appears in order (times computed as k dt, never
 *     accumulated), that equal times come only in pairs at events (end of a
 *     phase, start of the next), that each breakaway falls exactly at the
 *     time the solver run of (1) found, and that the summary agrees.
 * (3) Memory stays flat. The solver is a caller-owned value and allocates
 *     nothing: when the linker supports --wrap (GNU ld, see
 *     tests/CMakeLists.txt), malloc, calloc, realloc and free are wrapped for
 *     the library objects and this file, and no call may happen during
 *     either run (the config parsing before them does allocate and is
 *     counted, to show the wrapping works). Independently, the peak
 *     resident set (getrusage ru_maxrss) may not grow during the runs by
 *     more than 256 kB.
 */
#define _POSIX_C_SOURCE 200809L /* clock_gettime */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>

#include "check.h"
#include "stickslip.h"

#define CYCLES_FULL 1000000L
#define TRAJ_CYCLES_FULL 100000L
#define TRAJ_DT 0.05
static long CYCLES = CYCLES_FULL, TRAJ_CYCLES = TRAJ_CYCLES_FULL;

#ifdef STICKSLIP_WRAP_MALLOC
/* Linked with -Wl,--wrap=malloc,... : calls from the library's objects and
 * from this file come here. */
static long alloc_calls = 0;
void *__real_malloc(size_t n);
void *__real_calloc(size_t n, size_t size);
void *__real_realloc(void *p, size_t n);
void __real_free(void *p);
void *__wrap_malloc(size_t n);
void *__wrap_calloc(size_t n, size_t size);
void *__wrap_realloc(void *p, size_t n);
void __wrap_free(void *p);
void *__wrap_malloc(size_t n)
{
    alloc_calls++;
    return __real_malloc(n);
}
void *__wrap_calloc(size_t n, size_t size)
{
    alloc_calls++;
    return __real_calloc(n, size);
}
void *__wrap_realloc(void *p, size_t n)
{
    alloc_calls++;
    return __real_realloc(p, n);
}
void __wrap_free(void *p)
{
    alloc_calls++;
    __real_free(p);
}
#define ALLOC_CALLS() alloc_calls
#else
#define ALLOC_CALLS() 0L
#endif

static double ulp(double t)
{
    return nextafter(fabs(t), INFINITY) - fabs(t);
}

static long max_rss_kb(void)
{
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    return ru.ru_maxrss; /* kB on Linux */
}

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* Breakaway times of the solver run, for the trajectory run (static: no
 * allocation). */
static double breakaway_t[TRAJ_CYCLES_FULL + 1];

static int paper_case(ss_system *sys)
{
    ss_error err;
    ss_params p;
    ss_config *cfg = ss_config_create();
    CHECK(cfg != NULL, "config");
    if (!cfg)
        return 0;
    int st = ss_config_load_paper(cfg, &err);
    if (st == SS_OK)
        st = ss_config_resolve(cfg, &p, &err);
    CHECK(st == SS_OK, "paper case: %s", err.message);
    ss_config_free(&cfg);
    if (st)
        return 0;
    CHECK(p.n_cases == 5 && p.mu_s[0] == 0.85, "paper case 1 is mu_S = 0.85");
    *sys = ss_params_system(&p, 0);
    return 1;
}

/* ---- (1) ----------------------------------------------------------------- */

static void solver_run(const ss_system *sys, double period)
{
    ss_solver s;
    ss_error err;
    ss_start start = {SS_START_PAPER, 0.0, 0.0};
    int st = ss_solver_init(&s, sys, &start, &err);
    CHECK(st == SS_OK, "init: %s", err.message);
    if (st)
        return;
    ss_segment slip0, stick0;
    memset(&slip0, 0, sizeof slip0);
    memset(&stick0, 0, sizeof stick0);
    double t_prev = 0.0, rounding = 0.0, worst_period = 0.0, worst_drift = 0.0, worst_drift_rel = 0.0;
    long bad_slip = 0, bad_stick = 0, bad_period = 0, bad_drift = 0;
    for (long n = 1; n <= CYCLES; n++) {
        ss_segment slip, stick;
        int st1 = ss_solver_step(&s, &slip, &err), st2 = ss_solver_step(&s, &stick, &err);
        if (st1 != SS_OK || st2 != SS_OK || slip.phase != SS_PHASE_SLIP_FORWARD || stick.phase != SS_PHASE_STICK) {
            CHECK(0, "cycle %ld: status %d %d, phases %d %d: %s", n, st1, st2, slip.phase, stick.phase,
                  err.message);
            return;
        }
        if (n == 1) {
            slip0 = slip;
            stick0 = stick;
            CHECK(slip.t0 == 0.0 && stick.t1 == period, "first cycle ends at %.17g, ss_cycle_analyse: %.17g",
                  stick.t1, period);
        }
        /* the same relative motion, bit for bit */
        if (!(slip.x0 == slip0.x0 && slip.xdot0 == slip0.xdot0 && slip.p == slip0.p && slip.q == slip0.q &&
              slip.offset == slip0.offset && slip.x1 == slip0.x1 && slip.t0 == t_prev &&
              fabs((slip.t1 - slip.t0) - (slip0.t1 - slip0.t0)) <= 2.0 * ulp(slip.t1)))
            bad_slip++;
        if (!(stick.x0 == stick0.x0 && stick.x1 == stick0.x1 && stick.t0 == slip.t1 &&
              fabs((stick.t1 - stick.t0) - (stick0.t1 - stick0.t0)) <= 2.0 * ulp(stick.t1)))
            bad_stick++;
        double t_n = stick.t1, cycle = t_n - t_prev;
        double dev = fabs(cycle - period) / period;
        worst_period = fmax(worst_period, dev);
        if (!(dev < 1e-9))
            bad_period++;
        /* accumulated rounding of the two additions t0 + tau of this cycle */
        rounding += ulp(slip.t1) + ulp(stick.t1);
        double drift = fabs(t_n - n * period);
        worst_drift = fmax(worst_drift, drift);
        worst_drift_rel = fmax(worst_drift_rel, drift / (n * period));
        if (!(drift <= n * ulp(period) + rounding) || !(drift / (n * period) < 1e-9))
            bad_drift++;
        if (n <= TRAJ_CYCLES)
            breakaway_t[n] = t_n;
        t_prev = t_n;
    }
    CHECK(bad_slip == 0, "%ld slips differ from the first", bad_slip);
    CHECK(bad_stick == 0, "%ld sticks differ from the first", bad_stick);
    CHECK(bad_period == 0, "%ld periods differ from the first by 1e-9 or more (worst %.3g)", bad_period,
          worst_period);
    CHECK(bad_drift == 0, "%ld breakaway times drift beyond the rounding (worst %.3g s)", bad_drift, worst_drift);
    CHECK(s.breakaways == CYCLES && s.segments == 2 * CYCLES, "solver counted %ld breakaways, %ld phases",
          s.breakaways, s.segments);
    printf("  solver: %ld cycles, period %.15g s (slip %.15g s, stick %.15g s), t at the last breakaway %.15g s\n",
           CYCLES, period, slip0.t1 - slip0.t0, stick0.t1 - stick0.t0, t_prev);
    printf("  solver: worst |period_n - period| / period = %.3g; worst |t_n - n period| = %.3g s (%.3g relative), "
           "rounding bound at the end %.3g s\n",
           worst_period, worst_drift, worst_drift_rel, CYCLES * ulp(period) + rounding);
}

/* ---- (2) ----------------------------------------------------------------- */

typedef struct traj_check {
    long rows, grid, pairs, breakaways;
    double k;           /* next grid index */
    double t_last;
    int phase_last, equal_run;
    long bad_order, bad_grid, bad_triple, bad_breakaway;
} traj_check;

static int on_sample(void *user, const ss_sample *o)
{
    traj_check *c = user;
    double t = o->t;
    if (c->rows > 0) {
        if (t < c->t_last)
            c->bad_order++;
        if (t == c->t_last) {
            c->pairs++;
            if (++c->equal_run > 1)
                c->bad_triple++; /* three rows at one instant */
            if (c->phase_last == SS_PHASE_STICK && o->phase == SS_PHASE_SLIP_FORWARD) {
                long n = ++c->breakaways;
                if (n <= TRAJ_CYCLES && t != breakaway_t[n])
                    c->bad_breakaway++;
            }
        } else {
            c->equal_run = 0;
        }
    }
    double tg = c->k * TRAJ_DT;
    if (t > tg)
        c->bad_grid++; /* a grid point was skipped */
    while (c->k * TRAJ_DT <= t) {
        if (c->k * TRAJ_DT == t)
            c->grid++;
        c->k += 1.0;
    }
    c->t_last = t;
    c->phase_last = o->phase;
    c->rows++;
    return 0;
}

static void trajectory_run(const ss_system *sys)
{
    ss_run_options opts;
    memset(&opts, 0, sizeof opts);
    opts.start.kind = SS_START_PAPER;
    opts.duration = INFINITY;
    opts.cycles = TRAJ_CYCLES;
    opts.dt = TRAJ_DT;
    traj_check c;
    memset(&c, 0, sizeof c);
    ss_run_summary sum;
    ss_error err;
    int st = ss_trajectory_run(sys, &opts, on_sample, &c, &sum, &err);
    CHECK(st == SS_OK, "trajectory: status %d: %s", st, err.message);
    CHECK(sum.rows == c.rows, "summary rows %ld, callback saw %ld", sum.rows, c.rows);
    CHECK(sum.cycles == TRAJ_CYCLES && sum.phases == 2 * TRAJ_CYCLES && !sum.steady,
          "summary: %ld cycles, %ld phases, steady %d", sum.cycles, sum.phases, sum.steady);
    CHECK(sum.t_end == breakaway_t[TRAJ_CYCLES] && c.t_last == sum.t_end, "run ends at %.17g, want %.17g",
          sum.t_end, breakaway_t[TRAJ_CYCLES]);
    CHECK(c.bad_order == 0, "%ld rows go back in time", c.bad_order);
    CHECK(c.bad_grid == 0, "%ld grid points k dt missing", c.bad_grid);
    CHECK(c.bad_triple == 0, "%ld instants with more than two rows", c.bad_triple);
    CHECK(c.pairs == sum.phases - 1, "%ld event pairs for %ld phases", c.pairs, sum.phases);
    CHECK(c.breakaways == TRAJ_CYCLES - 1 && c.bad_breakaway == 0,
          "%ld breakaways seen in the rows (want %ld), %ld not at the solver's time", c.breakaways,
          TRAJ_CYCLES - 1, c.bad_breakaway);
    /* every grid point up to the end is a row: floor(t_end / dt) + 1 of them */
    CHECK(c.grid == (long)floor(sum.t_end / TRAJ_DT) + 1 || c.grid == (long)floor(sum.t_end / TRAJ_DT),
          "%ld grid rows, t_end / dt = %.17g", c.grid, sum.t_end / TRAJ_DT);
    printf("  trajectory: %ld cycles, %ld rows (%ld on the grid k dt, dt = %g s, %ld event pairs), t_end %.15g s\n",
           sum.cycles, c.rows, c.grid, TRAJ_DT, c.pairs, sum.t_end);
}

int main(void)
{
    double t0 = now();
    if (UNDER_VALGRIND()) {
        CYCLES = CYCLES_FULL / 10;
        TRAJ_CYCLES = TRAJ_CYCLES_FULL / 10;
        printf("  under valgrind: %ld and %ld cycles\n", CYCLES, TRAJ_CYCLES);
    }
    ss_system sys;
    long alloc_setup = ALLOC_CALLS();
    if (!paper_case(&sys))
        return check_report("test_long_run");
    alloc_setup = ALLOC_CALLS() - alloc_setup;
    ss_cycle cy;
    ss_error err;
    int st = ss_cycle_analyse(&sys, 0, &cy, &err);
    CHECK(st == SS_OK && cy.stick_slip, "paper case 1 sticks and slips");
    CHECK_CLOSE(cy.period, 4.515, 5e-4, "period of case 1 (Table 1: 4.51 s)");
    printf("test_long_run: paper case 1 (mu_S = 0.85), period %.15g s\n", cy.period);
    fflush(stdout);
    /* touch the test's own static table first, so that only the runs count */
    memset(breakaway_t, 0, sizeof breakaway_t);
    long rss0 = max_rss_kb(), alloc0 = ALLOC_CALLS();
    double t1 = now();
    solver_run(&sys, cy.period);
    double t2 = now();
    long rss1 = max_rss_kb(), alloc1 = ALLOC_CALLS();
    trajectory_run(&sys);
    double t3 = now();
    long rss2 = max_rss_kb(), alloc2 = ALLOC_CALLS();
#ifdef STICKSLIP_WRAP_MALLOC
    CHECK(alloc_setup > 0, "the allocation wrapper sees the config's allocations (%ld calls)", alloc_setup);
    printf("  allocation calls: %ld while parsing the paper's config, %ld in the solver run, %ld in the trajectory "
           "run\n",
           alloc_setup, alloc1 - alloc0, alloc2 - alloc1);
#else
    printf("  allocation calls not counted (no --wrap); peak RSS only\n");
#endif
    CHECK(alloc1 == alloc0, "the solver run made %ld allocation calls", alloc1 - alloc0);
    CHECK(alloc2 == alloc1, "the trajectory run made %ld allocation calls", alloc2 - alloc1);
    CHECK(rss1 - rss0 <= 256 && rss2 - rss1 <= 256, "peak RSS grew: %ld kB -> %ld kB -> %ld kB", rss0, rss1, rss2);
    printf("  peak RSS: %ld kB before, %ld kB after the solver run, %ld kB after the trajectory run\n", rss0, rss1,
           rss2);
    printf("  time: solver run %.2f s, trajectory run %.2f s, total %.2f s\n", t2 - t1, t3 - t2, t3 - t0);
    return check_report("test_long_run");
}
