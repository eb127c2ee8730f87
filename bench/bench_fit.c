/*
 * Benchmark of `fit` (issue 14): a fit of 3 parameters (friction.mu_s,
 * friction.mu_k, damping.ratio) on a 4 s window of a 1 kHz record, one run
 * each, with the default options (4 starts, Levenberg-Marquardt with
 * geodesic acceleration), for the seed's pendulum (target: seconds, taken
 * as 5 s) and a 20-element lumped string (target: under a minute). The
 * records are the model's own (mu_S 0.85 or 0.8, mu_K 0.5, damping ratio
 * 0.05 or 0.1) run from rest for 12 s at 1 ms with Gaussian noise of 2 % of
 * each channel's range, fitted from mu_S 0.7, mu_K 0.4, ratio 0.08 over
 * 8-12 s. Prints each time beside its target as a ratio.
 */
#define _POSIX_C_SOURCE 200809L /* clock_gettime */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "bench_timing.h"
#include "stickslip.h"

typedef struct builder {
    ss_record r;
    size_t cap;
} builder;

static void add(builder *b, double t, double speed, double torque)
{
    ss_record *r = &b->r;
    if (r->n && t == r->t[r->n - 1])
        r->n--;
    if (r->n == b->cap) {
        b->cap = b->cap ? 2 * b->cap : 4096;
        r->t = realloc(r->t, b->cap * sizeof(double));
        r->v[SS_CHANNEL_BIT_SPEED] = realloc(r->v[SS_CHANNEL_BIT_SPEED], b->cap * sizeof(double));
        r->v[SS_CHANNEL_SURFACE_TORQUE] = realloc(r->v[SS_CHANNEL_SURFACE_TORQUE], b->cap * sizeof(double));
    }
    r->t[r->n] = t;
    r->v[SS_CHANNEL_BIT_SPEED][r->n] = speed;
    r->v[SS_CHANNEL_SURFACE_TORQUE][r->n] = torque;
    r->n++;
}

static int pendulum_row(void *user, const ss_sample *s)
{
    add(user, s->t, s->bit_speed, s->drive_torque);
    return 0;
}

static int chain_row(void *user, const ss_chain_sample *s)
{
    add(user, s->t, s->bit_speed, s->surface_torque);
    return 0;
}

static double gauss(uint64_t *s)
{
    double u[2];
    for (int k = 0; k < 2; k++) {
        *s ^= *s << 13;
        *s ^= *s >> 7;
        *s ^= *s << 17;
        u[k] = ((double)(*s >> 11) + 0.5) * (1.0 / 9007199254740992.0);
    }
    return sqrt(-2.0 * log(u[0])) * cos(2.0 * 3.14159265358979323846 * u[1]);
}

static void noise(ss_record *r)
{
    uint64_t s = 14;
    for (int c = SS_CHANNEL_BIT_SPEED; c <= SS_CHANNEL_SURFACE_TORQUE; c++) {
        if (!r->v[c])
            continue;
        double lo = INFINITY, hi = -INFINITY;
        for (size_t i = 0; i < r->n; i++) {
            lo = fmin(lo, r->v[c][i]);
            hi = fmax(hi, r->v[c][i]);
        }
        for (size_t i = 0; i < r->n; i++)
            r->v[c][i] += 0.02 * (hi - lo) * gauss(&s);
    }
}

static ss_config *config(int lumped, double mu_s, double mu_k, double ratio)
{
    ss_config *cfg = ss_config_create();
    ss_error err;
    ss_config_load_paper(cfg, &err);
    if (lumped) {
        ss_config_set(cfg, "string.model", "lumped", &err);
        ss_config_set(cfg, "string.elements", "20", &err);
        ss_config_set(cfg, "damping.model", "kelvin-voigt", &err);
    }
    ss_config_set_number(cfg, "friction.mu_s", mu_s, &err);
    ss_config_set_number(cfg, "friction.mu_k", mu_k, &err);
    ss_config_set_number(cfg, "damping.ratio", ratio, &err);
    return cfg;
}

static int one(const char *name, int lumped, double target)
{
    ss_config *truth = config(lumped, lumped ? 0.8 : 0.85, 0.5, lumped ? 0.1 : 0.05);
    ss_config *guess = config(lumped, 0.7, 0.4, 0.08);
    builder b;
    memset(&b, 0, sizeof b);
    ss_error err;
    int st;
    if (lumped) {
        ss_chain *ch = NULL;
        ss_chain_options o;
        st = ss_config_chain(truth, 0, &ch, &err);
        if (!st)
            st = ss_config_solver(truth, 12.0, 1e-3, &o, &err);
        if (!st)
            st = ss_chain_run(ch, &o, chain_row, &b, NULL, &err) < 0;
        ss_chain_free(&ch);
    } else {
        ss_params p;
        st = ss_config_resolve(truth, &p, &err);
        ss_system sys = ss_params_system(&p, 0);
        ss_run_options o;
        memset(&o, 0, sizeof o);
        o.start.kind = SS_START_REST;
        o.duration = 12.0;
        o.dt = 1e-3;
        if (!st)
            st = ss_trajectory_run(&sys, &o, pendulum_row, &b, NULL, &err) < 0;
    }
    if (st) {
        fprintf(stderr, "bench_fit: %s: %s\n", name, err.message);
        return 1;
    }
    noise(&b.r);
    ss_fit_options fo;
    ss_fit_options_default(&fo);
    const char *keys[3] = {"friction.mu_s", "friction.mu_k", "damping.ratio"};
    for (int j = 0; j < 3; j++) {
        snprintf(fo.param[j].key, sizeof fo.param[j].key, "%s", keys[j]);
        fo.param[j].lo = -INFINITY;
        fo.param[j].hi = INFINITY;
        fo.param[j].start = NAN;
    }
    fo.n_params = 3;
    fo.weight[SS_CHANNEL_BIT_SPEED] = fo.weight[SS_CHANNEL_SURFACE_TORQUE] = 1.0;
    fo.window[0] = 8.0;
    fo.window[1] = 11.99;
    ss_fit_result r;
    double t0 = now_s();
    st = ss_fit_run(guess, &b.r, &fo, &r, &err);
    double t = now_s() - t0;
    if (st) {
        fprintf(stderr, "bench_fit: %s: %s\n", name, err.message);
    } else {
        printf("%-40s %8.2f s   target %5.0f s   ratio %.3f   (%zu model runs; mu_s %.4f +- %.2g, mu_k %.4f +- "
               "%.2g, ratio %.4f +- %.2g)\n",
               name, t, target, t / target, r.evaluations, r.value[0], r.std_error[0], r.value[1], r.std_error[1],
               r.value[2], r.std_error[2]);
        ss_fit_result_free(&r);
    }
    free(b.r.t);
    free(b.r.v[SS_CHANNEL_BIT_SPEED]);
    free(b.r.v[SS_CHANNEL_SURFACE_TORQUE]);
    ss_config_free(&truth);
    ss_config_free(&guess);
    return st != 0;
}

int main(void)
{
    printf("fit of 3 parameters, 4 s window of 1 kHz data, 4 starts (one run each):\n");
    int bad = one("pendulum (exact phases)", 0, 5.0);
    bad |= one("lumped string, 20 elements", 1, 60.0);
    return bad;
}
