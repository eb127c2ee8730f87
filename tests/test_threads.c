/*
 * The library keeps no global mutable state: many computations run at once
 * in different threads give exactly the results of a single thread.
 *
 * N_INPUTS random inputs (fixed seed, one PRNG stream per input, so an
 * input does not depend on who computes it). For each, a digest of the bit
 * patterns of every result:
 *   - ss_cycle_analyse (every field), ss_critical_torque_difference,
 *     ss_breakaway_trough, ss_system_gamma, ss_boundary_gamma_star;
 *   - ss_solver_init / ss_solver_step / ss_segment_range_get over up to 24
 *     phases from a random start (paper, rest, state);
 *   - ss_trajectory_run (a hash of every sample the callback sees, and the
 *     summary);
 *   - configuration: ss_config_create / ss_config_set from text (lumped or
 *     sectioned string, friction coefficients or torques, every damping
 *     model), error paths (an unknown key, a value out of range, a value
 *     that does not parse, a missing key at resolution; the messages are
 *     hashed), ss_number_parse, ss_config_resolve, ss_params_system and a
 *     cycle per case; ss_config_copy of one shared base configuration (read
 *     by all threads at once) with ss_config_set_number and a resolve, as
 *     `stickslip map` does per cell; ss_config_sticks; and, for one input in
 *     eight, ss_param_boundaries in drive.rpm (bisection to adjacent
 *     doubles on a working copy);
 *   - for one input in eight, a random lumped string (2-8 nodes, every drive
 *     mode, Coulomb or exponential friction, exact, CVODE or auto) through
 *     ss_chain_run, every sample hashed.
 * The digests are computed once in the main thread, then N_THREADS threads
 * each recompute all of them ROUNDS times, each in its own order (so that
 * different inputs and the same input both run at once), and compare bit
 * for bit. Built with -fsanitize=thread (make tsan) the same run is the
 * data-race check.
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "check.h"
#include "stickslip.h"

#define N_INPUTS 256
#define N_THREADS 8
#define ROUNDS 2
#define MAX_WORDS 512

#define PI 3.14159265358979323846

/* ---- PRNG (splitmix64: one stream per input) ----------------------------- */

typedef struct rng {
    uint64_t x;
} rng;

static uint64_t rng_next(rng *r)
{
    uint64_t z = (r->x += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

static double u01(rng *r)
{
    return (double)(rng_next(r) >> 11) * 0x1.0p-53;
}

static double uni(rng *r, double a, double b)
{
    return a + (b - a) * u01(r);
}

static double logu(rng *r, double a, double b)
{
    return pow(10.0, uni(r, log10(a), log10(b)));
}

/* ---- digests ---------------------------------------------------------------- */

typedef struct digest {
    int n;
    int overflow;
    uint64_t w[MAX_WORDS];
} digest;

static void put_u(digest *d, uint64_t v)
{
    if (d->n < MAX_WORDS)
        d->w[d->n++] = v;
    else
        d->overflow = 1;
}

static void put_d(digest *d, double v)
{
    uint64_t u;
    memcpy(&u, &v, sizeof u);
    put_u(d, u);
}

static void put_i(digest *d, long v)
{
    put_u(d, (uint64_t)v);
}

static uint64_t fnv_bytes(uint64_t h, const void *p, size_t n)
{
    const unsigned char *c = p;
    for (size_t i = 0; i < n; i++) {
        h ^= c[i];
        h *= 0x100000001b3ULL;
    }
    return h;
}

static void put_s(digest *d, const char *s)
{
    put_u(d, fnv_bytes(0xcbf29ce484222325ULL, s, strlen(s)));
}

static void put_err(digest *d, int st, const ss_error *err)
{
    put_i(d, st);
    if (st < 0) {
        put_i(d, err->status);
        put_s(d, err->key);
        put_s(d, err->message);
    }
}

static void put_cycle(digest *d, const ss_cycle *c)
{
    put_i(d, c->stick_slip);
    put_d(d, c->slip_time);
    put_d(d, c->stick_time);
    put_d(d, c->period);
    put_d(d, c->peak_bit_speed);
    put_d(d, c->theta_min);
    put_d(d, c->theta_max);
    put_d(d, c->torque_min);
    put_d(d, c->torque_max);
    put_d(d, c->steady_twist);
    put_i(d, c->backward_slips);
    put_i(d, c->phases);
}

/* ---- one input ----------------------------------------------------------------- */

static const ss_damping_model *const MODELS[3] = {&ss_damping_paper, &ss_damping_viscous_bit,
                                                  &ss_damping_kelvin_voigt};

static ss_config *shared_base; /* created before the threads; only read by them */

typedef struct traj_hash {
    uint64_t h;
    long rows;
} traj_hash;

static int on_sample(void *user, const ss_sample *o)
{
    traj_hash *t = user;
    double v[6] = {o->t, o->theta_rel, o->omega_rel, o->bit_speed, o->drive_torque, o->friction_torque};
    t->h = fnv_bytes(t->h, v, sizeof v);
    t->h = fnv_bytes(t->h, &o->phase, sizeof o->phase);
    t->rows++;
    return 0;
}

static void set_text(digest *d, ss_config *cfg, const char *key, double v)
{
    char text[64];
    ss_error err;
    snprintf(text, sizeof text, "%.17g", v);
    put_err(d, ss_config_set(cfg, key, text, &err), &err);
}

static void config_part(digest *d, rng *r, int index)
{
    ss_error err;
    ss_config *cfg = ss_config_create();
    if (!cfg) {
        put_i(d, -999);
        return;
    }
    int lumped = u01(r) < 0.5, torques = u01(r) < 0.5;
    if (lumped) {
        set_text(d, cfg, "lumped.inertia", logu(r, 1.0, 1e3));
        set_text(d, cfg, "lumped.stiffness", logu(r, 1.0, 1e3));
    } else {
        int ns = 1 + (int)(rng_next(r) % 3);
        for (int k = 1; k <= ns; k++) {
            char key[64];
            double od = uni(r, 0.1, 0.2);
            snprintf(key, sizeof key, "section.%d.length", k);
            set_text(d, cfg, key, uni(r, 100.0, 2000.0));
            snprintf(key, sizeof key, "section.%d.od", k);
            set_text(d, cfg, key, od);
            snprintf(key, sizeof key, "section.%d.id", k);
            set_text(d, cfg, key, od * uni(r, 0.3, 0.9));
            snprintf(key, sizeof key, "section.%d.name", k);
            put_err(d, ss_config_set(cfg, key, k == 1 ? "drill pipe" : "collar", &err), &err);
        }
    }
    set_text(d, cfg, "drive.rpm", uni(r, 20.0, 200.0));
    if (torques) {
        double tk = uni(r, 100.0, 5000.0);
        char list[256];
        snprintf(list, sizeof list, "%.17g %.17g %.17g", tk * uni(r, 1.0, 2.0), tk * uni(r, 1.0, 2.0),
                 tk * uni(r, 1.0, 2.0));
        put_err(d, ss_config_set(cfg, "friction.static_torque", list, &err), &err);
        set_text(d, cfg, "friction.kinetic_torque", tk);
    } else {
        double mk = uni(r, 0.2, 0.6);
        char list[256];
        snprintf(list, sizeof list, "%.17g %.17g", mk + uni(r, 0.0, 0.5), mk + uni(r, 0.0, 0.5));
        put_err(d, ss_config_set(cfg, "friction.mu_s", list, &err), &err);
        set_text(d, cfg, "friction.mu_k", mk);
        set_text(d, cfg, "bit.radius", uni(r, 0.05, 0.2));
        set_text(d, cfg, "bit.wob", uni(r, 1e4, 3e5));
    }
    int resolve_missing = u01(r) < 0.1; /* leave damping out: a resolution error */
    if (!resolve_missing)
        set_text(d, cfg, "damping.ratio", uni(r, 0.0, 0.5));
    put_err(d, ss_config_set(cfg, "damping.model", MODELS[rng_next(r) % 3]->name, &err), &err);
    /* error paths: messages are formatted into the caller's ss_error */
    put_err(d, ss_config_set(cfg, "no.such_key", "1", &err), &err);
    put_err(d, ss_config_set(cfg, "drive.rpm", "-5", &err), &err);
    put_err(d, ss_config_set(cfg, "damping.model", "sticky", &err), &err);
    put_err(d, ss_config_set(cfg, "bit.wob", "1,5e3", &err), &err);
    put_err(d, ss_config_set_number(cfg, "friction.mu_k", -1.0, &err), &err);
    double v = 0.0;
    put_err(d, ss_number_parse(" 0x1p-3 ", &v, &err), &err);
    put_d(d, v);
    put_err(d, ss_number_parse(" 1.25e-3 ", &v, &err), &err);
    put_d(d, v);
    double got = 0.0;
    put_i(d, ss_config_number(cfg, "drive.rpm", &got));
    put_d(d, got);
    put_i(d, ss_config_is_set(cfg, "damping.ratio"));
    ss_params p;
    int st = ss_config_resolve(cfg, &p, &err);
    put_err(d, st, &err);
    if (st == SS_OK) {
        put_i(d, (long)p.n_sections);
        put_d(d, p.inertia);
        put_d(d, p.stiffness);
        put_d(d, p.damping);
        put_d(d, p.damping_ratio);
        put_d(d, p.natural_frequency);
        put_d(d, p.table_speed);
        put_d(d, p.kinetic_torque);
        put_s(d, p.model->name);
        put_i(d, (long)p.n_cases);
        for (size_t k = 0; k < p.n_cases; k++) {
            put_d(d, p.static_torque[k]);
            ss_system sys = ss_params_system(&p, k);
            ss_cycle cy;
            put_err(d, ss_cycle_analyse(&sys, 0, &cy, &err), &err);
            put_cycle(d, &cy);
        }
        int sticks = -1;
        put_err(d, ss_config_sticks(cfg, 0, &sticks, &err), &err);
        put_i(d, sticks);
        if (index % 8 == 0) {
            ss_param_scan scan = {10.0, 300.0, 12, 0, 0, NULL, NULL};
            ss_param_boundary out[8];
            int found = 0, at_lo = -2;
            put_err(d, ss_param_boundaries(cfg, "drive.rpm", &scan, out, 8, &found, &at_lo, &err), &err);
            put_i(d, found);
            put_i(d, at_lo);
            for (int k = 0; k < found && k < 8; k++) {
                put_d(d, out[k].value);
                put_i(d, out[k].stick_slip_above);
            }
        }
    }
    ss_config_free(&cfg);
    put_i(d, cfg == NULL);
    /* a per-thread copy of the shared base, as `stickslip map` works */
    ss_config *work = ss_config_copy(shared_base);
    if (!work) {
        put_i(d, -998);
        return;
    }
    put_err(d, ss_config_set_number(work, "drive.rpm", uni(r, 20.0, 200.0), &err), &err);
    put_err(d, ss_config_set_number(work, "friction.mu_s", uni(r, 0.5, 1.0), &err), &err);
    st = ss_config_resolve(work, &p, &err);
    put_err(d, st, &err);
    if (st == SS_OK) {
        ss_system sys = ss_params_system(&p, 0);
        ss_cycle cy;
        put_err(d, ss_cycle_analyse(&sys, 0, &cy, &err), &err);
        put_cycle(d, &cy);
    }
    ss_config_free(&work);
}

static int on_chain_sample(void *user, const ss_chain_sample *o)
{
    traj_hash *h = user;
    const double v[9] = {o->t, o->bit_angle, o->bit_speed, o->bit_torque, o->friction_torque,
                         o->drive_speed, o->drive_torque, o->surface_torque, o->twist};
    h->h = fnv_bytes(h->h, v, sizeof v);
    h->h = fnv_bytes(h->h, &o->phase, sizeof o->phase);
    h->rows++;
    return 0;
}

/* The lumped string (both paths, every drive, both laws): a short run. */
static void chain_part(digest *d, rng *r)
{
    size_t n = 2 + (size_t)(rng_next(r) % 7);
    ss_chain *c = ss_chain_create(n);
    if (!c)
        return;
    for (size_t i = 0; i < n; i++) {
        c->inertia[i] = logu(r, 0.1, 10.0);
        c->ground_damping[i] = u01(r) < 0.5 ? 0.0 : logu(r, 0.01, 1.0);
        if (i + 1 < n) {
            c->stiffness[i] = logu(r, 0.1, 10.0);
            c->damping[i] = logu(r, 0.001, 1.0);
        }
    }
    int mode = (int)(rng_next(r) % 3);
    c->drive.mode = mode;
    c->drive.speed = uni(r, 0.5, 3.0);
    c->drive.torque = uni(r, 1.0, 5.0);
    c->drive.kp = logu(r, 0.1, 10.0);
    c->drive.ki = logu(r, 0.1, 10.0);
    c->ground_damping[0] += mode == SS_DRIVE_TORQUE ? 1.0 : 0.0;
    c->friction.law = rng_next(r) % 2 ? &ss_friction_exponential : &ss_friction_coulomb;
    c->friction.kinetic_torque = uni(r, 0.2, 1.0);
    c->friction.static_torque = c->friction.kinetic_torque * uni(r, 1.0, 2.5);
    c->friction.stribeck_speed = logu(r, 0.1, 3.0);
    ss_chain_options o = {(int)(rng_next(r) % 3), 20.0, 0.05, 0.0, 0.0, 0};
    if (o.method == SS_METHOD_EXACT && c->friction.law->speed_dependent)
        o.method = SS_METHOD_AUTO;
    traj_hash th = {0xcbf29ce484222325ULL, 0};
    ss_chain_summary sum;
    ss_error err;
    put_err(d, ss_chain_run(c, &o, on_chain_sample, &th, &sum, &err), &err);
    put_u(d, th.h);
    put_i(d, th.rows);
    put_i(d, sum.events);
    put_i(d, sum.method);
    ss_chain_free(&c);
}

static void compute(int index, digest *d)
{
    memset(d, 0, sizeof *d);
    rng r = {0x7ead5ULL * 1000003ULL + (uint64_t)index * 0x2545f4914f6cdd1dULL};
    ss_error err;
    /* a lumped system over a wide range of regimes */
    ss_system sys;
    double J = logu(&r, 1e-2, 1e2), K = logu(&r, 1e-2, 1e2), phi = logu(&r, 0.1, 400.0) * 2.0 * PI / 60.0;
    double u = u01(&r), xi = u < 0.1 ? 0.0 : u < 0.2 ? 1.0 : u < 0.8 ? uni(&r, 0.0, 1.0) : uni(&r, 1.0, 3.0);
    double scale = phi * sqrt(K * J) * pow(10.0, uni(&r, -0.5, 1.5)), mk = u01(&r);
    sys.inertia = J;
    sys.stiffness = K;
    sys.damping = 2.0 * xi * sqrt(K * J);
    sys.table_speed = phi;
    sys.kinetic_torque = mk * scale;
    sys.static_torque = (mk + uni(&r, 0.0, 2.0)) * scale;
    sys.model = MODELS[rng_next(&r) % 3];
    ss_cycle cy;
    put_err(d, ss_cycle_analyse(&sys, 0, &cy, &err), &err);
    put_cycle(d, &cy);
    double crit = 0.0;
    put_err(d, ss_critical_torque_difference(&sys, &crit, &err), &err);
    put_d(d, crit);
    put_d(d, ss_breakaway_trough(&sys, sys.static_torque - sys.kinetic_torque));
    put_d(d, ss_system_gamma(&sys));
    double gs = 0.0;
    put_err(d, ss_boundary_gamma_star(xi, &gs, &err), &err);
    put_d(d, gs);
    /* the solver phase by phase from a random start */
    ss_start start = {SS_START_PAPER, 0.0, 0.0};
    double w = u01(&r);
    if (w < 0.3) {
        start.kind = SS_START_REST;
    } else if (w < 0.6) {
        start.kind = SS_START_STATE;
        start.theta_rel = (sys.static_torque + sys.kinetic_torque) / K * uni(&r, -3.0, 3.0);
        start.bit_speed = phi * uni(&r, -2.0, 2.0);
    }
    ss_solver s;
    int st = ss_solver_init(&s, &sys, &start, &err);
    put_err(d, st, &err);
    for (int k = 0; st == SS_OK && k < 24; k++) {
        ss_segment g;
        st = ss_solver_step(&s, &g, &err);
        put_err(d, st, &err);
        if (st < 0)
            break;
        put_i(d, g.phase);
        put_d(d, g.t0);
        put_d(d, g.t1);
        put_d(d, g.x1);
        put_d(d, g.p);
        put_d(d, g.q);
        ss_segment_range rg;
        ss_segment_range_get(&s, &g, &rg);
        put_d(d, rg.bit_speed_max);
        put_d(d, rg.theta_min);
        put_d(d, rg.torque_max);
    }
    /* a sampled trajectory */
    ss_run_options opts;
    memset(&opts, 0, sizeof opts);
    opts.start = start;
    opts.duration = 40.0 / sqrt(K / J);
    opts.dt = opts.duration / 400.0;
    traj_hash th = {0xcbf29ce484222325ULL, 0};
    ss_run_summary sum;
    put_err(d, ss_trajectory_run(&sys, &opts, on_sample, &th, &sum, &err), &err);
    put_u(d, th.h);
    put_i(d, th.rows);
    put_i(d, sum.rows);
    put_i(d, sum.phases);
    put_i(d, sum.cycles);
    put_d(d, sum.t_end);
    put_i(d, sum.steady);
    /* registries and messages */
    put_s(d, ss_status_message(-1 - index % 4));
    put_s(d, ss_status_name(index % 3));
    put_s(d, ss_damping_model_at((size_t)index % 3)->name);
    put_i(d, ss_damping_model_find("kelvin-voigt") == &ss_damping_kelvin_voigt);
    put_i(d, ss_setting_find("section.7.length") != NULL);
    /* configuration */
    config_part(d, &r, index);
    if (index % 8 == 3)
        chain_part(d, &r);
}

static int same(const digest *a, const digest *b)
{
    return a->n == b->n && a->overflow == b->overflow && memcmp(a->w, b->w, (size_t)a->n * sizeof a->w[0]) == 0;
}

/* ---- threads ---------------------------------------------------------------------- */

static digest reference[N_INPUTS];

typedef struct worker {
    pthread_t id;
    int index;
    long computed, mismatches;
    int first_mismatch;
} worker;

static void *work(void *arg)
{
    worker *wk = arg;
    digest d;
    wk->first_mismatch = -1;
    for (int round = 0; round < ROUNDS; round++) {
        /* thread t starts at its own offset and walks with its own odd
         * stride: every input once per round, in a different order */
        int stride = 2 * ((wk->index + round) % 8) + 1, offset = (wk->index * N_INPUTS) / N_THREADS;
        for (int k = 0; k < N_INPUTS; k++) {
            int i = (offset + k * stride) % N_INPUTS;
            compute(i, &d);
            wk->computed++;
            if (!same(&d, &reference[i])) {
                if (wk->first_mismatch < 0)
                    wk->first_mismatch = i;
                wk->mismatches++;
            }
        }
    }
    return NULL;
}

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

int main(void)
{
    double t0 = now();
    ss_error err;
    shared_base = ss_config_create();
    CHECK(shared_base && ss_config_load_paper(shared_base, &err) == SS_OK, "the shared base configuration");
    if (!shared_base)
        return check_report("test_threads");
    long words = 0, errors_seen = 0;
    for (int i = 0; i < N_INPUTS; i++) {
        compute(i, &reference[i]);
        CHECK(!reference[i].overflow, "digest of input %d overflows", i);
        words += reference[i].n;
    }
    /* the digests are deterministic in one thread too */
    for (int i = 0; i < N_INPUTS; i += 17) {
        digest d;
        compute(i, &d);
        CHECK(same(&d, &reference[i]), "input %d: a second single-threaded run differs", i);
        errors_seen += d.n > 0;
    }
    double t1 = now();
    worker wk[N_THREADS];
    int started = 0;
    for (int t = 0; t < N_THREADS; t++) {
        memset(&wk[t], 0, sizeof wk[t]);
        wk[t].index = t;
        int rc = pthread_create(&wk[t].id, NULL, work, &wk[t]);
        CHECK(rc == 0, "pthread_create: %d", rc);
        if (rc)
            break;
        started++;
    }
    long computed = 0, mismatches = 0;
    for (int t = 0; t < started; t++) {
        pthread_join(wk[t].id, NULL);
        computed += wk[t].computed;
        mismatches += wk[t].mismatches;
        CHECK(wk[t].mismatches == 0,
              "thread %d: %ld of %ld results differ from the single-threaded ones (first: input %d)",
              t, wk[t].mismatches, wk[t].computed, wk[t].first_mismatch);
    }
    double t2 = now();
    CHECK(started == N_THREADS && computed == (long)N_THREADS * ROUNDS * N_INPUTS, "%ld computations", computed);
    ss_config_free(&shared_base);
    printf("test_threads: %d inputs (%ld result words), %d threads x %d rounds = %ld computations, %ld mismatches; "
           "single thread %.2f s, threads %.2f s\n",
           N_INPUTS, words, N_THREADS, ROUNDS, computed, mismatches, t1 - t0, t2 - t1);
    (void)errors_seen;
    return check_report("test_threads");
}
