/*
 * Benchmark of the lumped string (issue 6): 60 s of the paper's string cut
 * into 100 elements, Coulomb bit (mu_S = 1.2: the soft drive cures stick-slip
 * below about 1.0), soft PI top drive (500 kg m^2),
 * sampled every 10 ms, by the exact modal path and by the CVODE path,
 * separately. Target: <= 0.5 s for the run. Reports the median of 5 runs,
 * the phases found and the samples written.
 */
#define _POSIX_C_SOURCE 200809L /* clock_gettime */
#include <stdio.h>
#include <string.h>

#include "bench_timing.h"
#include "stickslip.h"

typedef struct counter {
    long rows;
    double last_speed;
} counter;

static int count(void *user, const ss_chain_sample *s)
{
    counter *c = user;
    c->rows++;
    c->last_speed = s->bit_speed;
    return 0;
}

static int run(const ss_chain *ch, int method, const char *name)
{
    ss_chain_options o = {method, 60.0, 0.01, 0.0, 0.0, 0};
    double times[5];
    ss_chain_summary sum;
    counter c = {0, 0.0};
    for (int r = 0; r < 5; r++) {
        ss_error err;
        c.rows = 0;
        double t0 = now_s();
        int st = ss_chain_run(ch, &o, count, &c, &sum, &err);
        times[r] = now_s() - t0;
        if (st) {
            fprintf(stderr, "bench_chain: %s: %s\n", name, err.message);
            return 1;
        }
    }
    printf("  %-6s %8.3f s  (%ld switches, %ld breakaways, %ld samples; target <= 0.5 s)\n", name, median(times, 5),
           sum.events, sum.breakaways, c.rows);
    return 0;
}

int main(void)
{
    ss_config *cfg = ss_config_create();
    ss_error err;
    const char *const kv[][2] = {{"string.model", "lumped"}, {"string.elements", "100"}, {"drive.mode", "pi"},
                                 {"drive.tuning", "soft"},   {"drive.inertia", "500"},    {"friction.mu_s", "1.2"}};
    int st = !cfg || ss_config_load_paper(cfg, &err);
    for (size_t i = 0; !st && i < sizeof kv / sizeof kv[0]; i++)
        st = ss_config_set(cfg, kv[i][0], kv[i][1], &err);
    ss_chain *ch = NULL;
    if (!st)
        st = ss_config_chain(cfg, 0, &ch, &err);
    if (st) {
        fprintf(stderr, "bench_chain: %s\n", err.message);
        return 1;
    }
    printf("60 s of a 100-element string (paper's pipe and collars), Coulomb bit, soft PI drive, dt 10 ms:\n");
    st = run(ch, SS_METHOD_EXACT, "exact") | run(ch, SS_METHOD_CVODE, "cvode");
    ss_chain_free(&ch);
    ss_config_free(&cfg);
    return st;
}
