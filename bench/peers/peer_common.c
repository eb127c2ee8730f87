/*
 * The shared driver of the C peers (see peer_common.h): model constants,
 * grid, options, the timed map, the critical-difference bisection, CSV and
 * the JSON summary line.
 */
#define _POSIX_C_SOURCE 200809L

#include "peer_common.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

double peer_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

double peer_horizon(void)
{
    double sigma = PEER_C / (2.0 * PEER_J);
    double wd = sqrt(PEER_K / PEER_J - sigma * sigma);
    return 1.5 * 2.0 * PEER_PI / wd;
}

double peer_max_step(void)
{
    return peer_horizon() / 3.0; /* 1.5 damped periods / 3 = half a period */
}

void peer_case_make(peer_case *pc, double mu_s, double rpm)
{
    pc->mu_s = mu_s;
    pc->rpm = rpm;
    pc->phi = rpm * 2.0 * PEER_PI / 60.0;
    pc->ts = mu_s * PEER_WR;
    pc->tk = PEER_MU_K * PEER_WR;
    pc->x0 = -pc->ts / PEER_K;
    pc->t_end = peer_horizon();
}

double peer_period(const peer_case *pc, double t1, double x1)
{
    return t1 + (pc->ts + PEER_K * x1) / (PEER_K * pc->phi);
}

static void usage(const char *tool)
{
    fprintf(stderr,
            "usage: %s [--mode fair|naive] [--n-mu N] [--n-rpm N] [--mu LO:HI] [--rpm LO:HI]\n"
            "          [--rtol R] [--atol A] [--hmax H] [--method NAME] [--crit-tol W] [--reps N]\n"
            "          [--out FILE.csv]\n"
            "Classifies every cell of the grid mu_S x rpm (stick-slip or not, period), then\n"
            "bisects for the critical mu_S - mu_K at %g rpm; prints one JSON line.\n"
            "--mode fair (default): step-end sign tests on v and on the acceleration (cannot\n"
            "miss a stick); naive: on v only. Tolerances default to the peer's for the mode.\n",
            tool, PEER_CRIT_RPM);
}

static int parse_range(const char *s, double *lo, double *hi)
{
    char *end;
    *lo = strtod(s, &end);
    if (*end != ':')
        return -1;
    *hi = strtod(end + 1, &end);
    return (*end || !(*lo <= *hi)) ? -1 : 0;
}

int peer_options_parse(int argc, char **argv, peer_options *o, const char *tool)
{
    o->n_mu = 46;
    o->n_rpm = 25;
    o->mu_lo = 0.55;
    o->mu_hi = 1.0;
    o->rpm_lo = 40.0;
    o->rpm_hi = 160.0;
    o->fair = 1;
    o->rtol = NAN;
    o->atol = NAN;
    o->hmax = 0.0;
    o->crit_tol = 1e-9;
    o->reps = 1;
    o->method = NULL;
    o->out = NULL;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        int bad = 0;
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
            usage(tool);
            return 1;
        } else if (!v) {
            bad = 1;
        } else if (!strcmp(a, "--mode")) {
            o->fair = !strcmp(v, "fair"), bad = !o->fair && strcmp(v, "naive");
        } else if (!strcmp(a, "--n-mu")) {
            o->n_mu = atoi(v), bad = o->n_mu < 1;
        } else if (!strcmp(a, "--n-rpm")) {
            o->n_rpm = atoi(v), bad = o->n_rpm < 1;
        } else if (!strcmp(a, "--mu")) {
            bad = parse_range(v, &o->mu_lo, &o->mu_hi);
        } else if (!strcmp(a, "--rpm")) {
            bad = parse_range(v, &o->rpm_lo, &o->rpm_hi) || !(o->rpm_lo > 0.0);
        } else if (!strcmp(a, "--rtol")) {
            o->rtol = atof(v), bad = !(o->rtol > 0.0);
        } else if (!strcmp(a, "--atol")) {
            o->atol = atof(v), bad = !(o->atol > 0.0);
        } else if (!strcmp(a, "--hmax")) {
            o->hmax = atof(v), bad = !(o->hmax >= 0.0);
        } else if (!strcmp(a, "--crit-tol")) {
            o->crit_tol = atof(v), bad = !(o->crit_tol >= 0.0);
        } else if (!strcmp(a, "--reps")) {
            o->reps = atoi(v), bad = o->reps < 1;
        } else if (!strcmp(a, "--method")) {
            o->method = v;
        } else if (!strcmp(a, "--out")) {
            o->out = v;
        } else {
            bad = 1;
        }
        if (bad) {
            fprintf(stderr, "%s: bad option or value: %s%s%s\n", tool, a, v ? " " : "", v ? v : "");
            usage(tool);
            return 2;
        }
        i++;
    }
    return 0;
}

void peer_default_tolerances(peer_options *o, double naive_rtol, double naive_atol, double fair_rtol,
                             double fair_atol)
{
    if (isnan(o->rtol))
        o->rtol = o->fair ? fair_rtol : naive_rtol;
    if (isnan(o->atol))
        o->atol = o->fair ? fair_atol : naive_atol;
}

static double grid_value(double lo, double hi, int i, int n)
{
    return n == 1 ? lo : lo + (hi - lo) * (double)i / (double)(n - 1);
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Prints a double for JSON: round-trip digits, null for NaN/Inf. */
static void json_number(FILE *f, double v)
{
    if (isfinite(v))
        fprintf(f, "%.17g", v);
    else
        fputs("null", f);
}

int peer_run(const char *tool, const char *settings, peer_classify_fn fn, void *ctx, const peer_options *o)
{
    size_t cells = (size_t)o->n_mu * (size_t)o->n_rpm;
    peer_result *res = malloc(cells * sizeof *res);
    double *rep_t = malloc((size_t)o->reps * sizeof *rep_t);
    if (!res || !rep_t) {
        fprintf(stderr, "%s: out of memory for %zu cells\n", tool, cells);
        return 1;
    }
    peer_case pc;
    peer_result warm;
    peer_case_make(&pc, o->mu_lo, o->rpm_lo);
    if (fn(ctx, &pc, &warm)) /* warm-up: caches, lazy set-up */
        return 1;

    /* 1. The map, rpm-major; timed as a whole, reps passes, median. */
    for (int r = 0; r < o->reps; r++) {
        double t0 = peer_now();
        for (int j = 0; j < o->n_rpm; j++) {
            double rpm = grid_value(o->rpm_lo, o->rpm_hi, j, o->n_rpm);
            for (int i = 0; i < o->n_mu; i++) {
                peer_case_make(&pc, grid_value(o->mu_lo, o->mu_hi, i, o->n_mu), rpm);
                if (fn(ctx, &pc, &res[(size_t)j * (size_t)o->n_mu + (size_t)i])) {
                    fprintf(stderr, "%s: cell mu_S %.17g, rpm %.17g failed\n", tool, pc.mu_s, pc.rpm);
                    return 1;
                }
            }
        }
        rep_t[r] = peer_now() - t0;
    }
    qsort(rep_t, (size_t)o->reps, sizeof *rep_t, cmp_double);
    double map_s = (o->reps % 2) ? rep_t[o->reps / 2] : 0.5 * (rep_t[o->reps / 2 - 1] + rep_t[o->reps / 2]);

    long stick = 0;
    double work = 0.0;
    for (size_t k = 0; k < cells; k++) {
        stick += res[k].stick_slip;
        work += (double)res[k].work;
    }
    if (o->out) {
        FILE *f = fopen(o->out, "w");
        if (!f) {
            fprintf(stderr, "%s: cannot write %s\n", tool, o->out);
            return 1;
        }
        fprintf(f, "mu_s,rpm,stick_slip,period\n");
        for (int j = 0; j < o->n_rpm; j++)
            for (int i = 0; i < o->n_mu; i++) {
                const peer_result *p = &res[(size_t)j * (size_t)o->n_mu + (size_t)i];
                fprintf(f, "%.17g,%.17g,%d,%.17g\n", grid_value(o->mu_lo, o->mu_hi, i, o->n_mu),
                        grid_value(o->rpm_lo, o->rpm_hi, j, o->n_rpm), p->stick_slip, p->period);
            }
        if (fclose(f)) {
            fprintf(stderr, "%s: write error on %s\n", tool, o->out);
            return 1;
        }
    }

    /* 2. The critical mu_S - mu_K at 100 rpm: bisection on the peer's own
     * classification, between a case that slides and one that sticks. */
    double lo = PEER_MU_K + 0.05, hi = PEER_MU_K + 0.5;
    long solves = 0;
    double tc0 = peer_now();
    peer_result r;
    peer_case_make(&pc, lo, PEER_CRIT_RPM);
    int st = fn(ctx, &pc, &r);
    solves++;
    if (!st && r.stick_slip) {
        fprintf(stderr, "%s: mu_S %g already sticks at %g rpm\n", tool, lo, PEER_CRIT_RPM);
        return 1;
    }
    peer_case_make(&pc, hi, PEER_CRIT_RPM);
    if (!st)
        st = fn(ctx, &pc, &r);
    solves++;
    if (!st && !r.stick_slip) {
        fprintf(stderr, "%s: mu_S %g does not stick at %g rpm\n", tool, hi, PEER_CRIT_RPM);
        return 1;
    }
    while (!st && hi - lo > o->crit_tol) {
        double mid = lo + 0.5 * (hi - lo);
        if (mid <= lo || mid >= hi)
            break;
        peer_case_make(&pc, mid, PEER_CRIT_RPM);
        st = fn(ctx, &pc, &r);
        solves++;
        if (st)
            break;
        if (r.stick_slip)
            hi = mid;
        else
            lo = mid;
    }
    if (st)
        return 1;
    double crit_s = peer_now() - tc0;

    printf("{\"tool\": \"%s\", %s, \"grid\": [%d, %d], \"cells\": %zu, \"mu_range\": [%.17g, %.17g], "
           "\"rpm_range\": [%.17g, %.17g], \"horizon_s\": %.17g, \"reps\": %d, \"map_s\": ",
           tool, settings, o->n_mu, o->n_rpm, cells, o->mu_lo, o->mu_hi, o->rpm_lo, o->rpm_hi, peer_horizon(),
           o->reps);
    json_number(stdout, map_s);
    printf(", \"per_cell_s\": ");
    json_number(stdout, map_s / (double)cells);
    printf(", \"stick_cells\": %ld, \"mean_work\": ", stick);
    json_number(stdout, work / (double)cells);
    printf(", \"critical_delta_mu\": ");
    json_number(stdout, 0.5 * (lo + hi) - PEER_MU_K);
    printf(", \"critical_bracket\": ");
    json_number(stdout, hi - lo);
    printf(", \"critical_solves\": %ld, \"critical_s\": ", solves);
    json_number(stdout, crit_s);
    printf("}\n");
    free(res);
    free(rep_t);
    return fflush(stdout) ? 1 : 0;
}
