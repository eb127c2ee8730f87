/*
 * Timing of the exact (modal) path of the lumped string: 60 s of a string
 * of 100 elements (101 nodes) under a PI top drive, Coulomb friction at the
 * bit, sampled every 0.01 s. Build by hand against the static library:
 *   cc -O2 -std=c11 -Iinclude bench/bench_chain_exact.c build/libstickslip.a \
 *      $(pkg-config --libs lapack) -lsundials_cvode -lsundials_nvecserial \
 *      -lsundials_sunmatrixdense -lsundials_sunlinsoldense -lm -o bench_chain_exact
 * Prints the median of 5 runs and the run's counts. Optional arguments:
 * ground-damping rate (1/s, times each inertia), drive speed, T_S, T_K,
 * kp, ki, duration (defaults 0.05, 3 rad/s, 15 kN m, 8 kN m, 5000, 5000, 60 s).
 */
#define _POSIX_C_SOURCE 199309L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "bench_timing.h"
#include "stickslip.h"

static double checksum;
static int sink(void *u, const ss_chain_sample *s)
{
    (void)u;
    checksum += s->bit_speed;
    return 0;
}

int main(int argc, char **argv)
{
    /* optional: ground-damping rate, speed, T_S, T_K, kp, ki */
    double arg[7] = {0.05, 3.0, 15e3, 8e3, 5e3, 5e3, 60.0};
    for (int i = 1; i < argc && i <= 7; i++)
        arg[i - 1] = atof(argv[i]);
    /* 1000 m of 5" drill pipe over 200 m of 8" collars, steel */
    ss_section sec[2] = {{1000.0, 0.127, 0.1086, 7850.0, 79.3e9}, {200.0, 0.2032, 0.0714, 7850.0, 79.3e9}};
    ss_chain *c = NULL;
    ss_error err;
    if (ss_chain_from_sections(sec, 2, 100, 500.0, 50.0, &c, &err)) {
        fprintf(stderr, "%s\n", err.message);
        return 1;
    }
    for (size_t i = 0; i < c->nodes; i++)
        c->ground_damping[i] = arg[0] * c->inertia[i]; /* mud drag */
    for (size_t i = 0; i + 1 < c->nodes; i++)
        c->damping[i] = 1e-4 * c->stiffness[i]; /* material damping */
    c->drive.mode = SS_DRIVE_PI;
    c->drive.speed = arg[1];
    c->drive.kp = arg[4];
    c->drive.ki = arg[5];
    c->friction.static_torque = arg[2];
    c->friction.kinetic_torque = arg[3];
    ss_chain_options o = {SS_METHOD_EXACT, arg[6], 0.01, 0.0, 0.0, 0};
    double t[5];
    ss_chain_summary sum = {0};
    for (int k = 0; k < 5; k++) {
        double t0 = now_s();
        int st = ss_chain_run(c, &o, sink, NULL, &sum, &err);
        t[k] = now_s() - t0;
        if (st) {
            fprintf(stderr, "status %d: %s\n", st, err.message);
            return 1;
        }
    }
    size_t found = 0;
    double w[3];
    ss_chain_natural_frequencies(c, SS_END_FIXED, SS_END_FIXED, w, 3, &found, &err);
    double med = median(t, 5);
    printf("exact path, %zu nodes, PI drive, %g s at dt 0.01: median %.3f s of 5 (min..max %.3f..%.3f); rows %ld, "
           "events %ld, breakaways %ld (checksum %.6g)\n",
           c->nodes, o.duration, med, t[0], t[4], sum.rows, sum.events, sum.breakaways, checksum);
    ss_chain_free(&c);
    return 0;
}
