/*
 * stickslip_peer: our side of the peer benchmark, and its referee.
 *
 * Map mode (the default) classifies the grid mu_S x rpm with the library's
 * exact solver, ss_cycle_analyse (closed-form phases, events bracketed
 * between analytic extrema of the bit speed), and bisects for the critical
 * mu_S - mu_K at 100 rpm on that classification down to the last bit; the
 * summary also carries the library's direct value,
 * ss_critical_torque_difference / (W_B Rbar), the reference of the table.
 *
 * Check mode (--check FILE.csv...) referees a peer: for each cell of the
 * peer's CSVs it compares the peer's classification with ss_cycle_analyse's
 * and splits the disagreements by the exact first trough of the bit speed,
 * ss_breakaway_trough(sys, T_S - T_K): inside the band when
 * |trough| < band * phi (--band, default 1e-6), where no integrator at a
 * finite tolerance can be asked to decide, outside it otherwise. Where both
 * find stick-slip it takes the largest relative period difference. A peer
 * meets the benchmark's equal accuracy when no cell outside the band
 * differs and that period difference is at most --period-tol (default
 * 1e-6). Prints one JSON line.
 */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "peer_common.h"
#include "stickslip.h"

static ss_system cell_system(const peer_case *pc)
{
    ss_system s = {PEER_J, PEER_K, PEER_C, pc->phi, pc->ts, pc->tk, NULL};
    return s;
}

static int classify(void *ctx, const peer_case *pc, peer_result *r)
{
    (void)ctx;
    ss_system s = cell_system(pc);
    ss_cycle cy;
    ss_error err;
    int st = ss_cycle_analyse(&s, 0, &cy, &err);
    if (st) {
        fprintf(stderr, "stickslip_peer: ss_cycle_analyse: %s (%s)\n", ss_status_name(st), err.message);
        return 1;
    }
    r->stick_slip = cy.stick_slip;
    r->period = cy.period;
    r->work = cy.phases;
    return 0;
}

/* The library's own critical mu_S - mu_K at 100 rpm (the reference). */
static int exact_critical(double *delta_mu)
{
    peer_case pc;
    peer_case_make(&pc, PEER_MU_K, PEER_CRIT_RPM);
    ss_system s = cell_system(&pc);
    ss_error err;
    double dt;
    int st = ss_critical_torque_difference(&s, &dt, &err);
    if (st) {
        fprintf(stderr, "stickslip_peer: ss_critical_torque_difference: %s (%s)\n", ss_status_name(st),
                err.message);
        return 1;
    }
    *delta_mu = dt / PEER_WR;
    return 0;
}

/* The peers hard-code the paper's string; make sure it is the library's. */
static int check_constants(void)
{
    ss_error err;
    ss_params p;
    ss_config *cfg = ss_config_create();
    int st = cfg ? ss_config_load_paper(cfg, &err) : SS_ERR_NOMEM;
    if (!st)
        st = ss_config_resolve(cfg, &p, &err);
    ss_config_free(&cfg);
    if (st) {
        fprintf(stderr, "stickslip_peer: paper case: %s\n", ss_status_name(st));
        return 1;
    }
    double d = fmax(fabs(p.inertia / PEER_J - 1.0), fmax(fabs(p.stiffness / PEER_K - 1.0),
                                                          fabs(p.damping / PEER_C - 1.0)));
    d = fmax(d, fabs(p.kinetic_torque / (PEER_MU_K * PEER_WR) - 1.0));
    if (d > 1e-14) {
        fprintf(stderr, "stickslip_peer: peer constants differ from the library's paper case (%.3g)\n", d);
        return 1;
    }
    return 0;
}

static void json_number(double v)
{
    if (isfinite(v))
        printf("%.17g", v);
    else
        fputs("null", stdout);
}

/* Per-run tallies of the referee. */
typedef struct tally {
    long cells, in_band, diff_in, diff_out, missed, extra, both;
    double max_trough_diff; /* largest |trough|/phi among disagreements */
    double max_period_err;  /* largest relative period error where both stick */
    double examples[5][4];
    int n_ex;
} tally;

/* Referees one peer CSV at path (columns mu_s,rpm,stick_slip,period). */
static int check_file(const char *path, double band, tally *t)
{
    FILE *f = fopen(path, "r");
    if (!f) {
        fprintf(stderr, "stickslip_peer: cannot read %s\n", path);
        return 1;
    }
    char line[512];
    if (!fgets(line, sizeof line, f) || strncmp(line, "mu_s,rpm,stick_slip,period", 26)) {
        fprintf(stderr, "stickslip_peer: %s: not a peer CSV\n", path);
        fclose(f);
        return 1;
    }
    while (fgets(line, sizeof line, f)) {
        double mu, rpm, period;
        int ss;
        char *end;
        mu = strtod(line, &end);
        if (*end != ',')
            goto bad;
        rpm = strtod(end + 1, &end);
        if (*end != ',')
            goto bad;
        ss = (int)strtol(end + 1, &end, 10);
        if (*end != ',')
            goto bad;
        period = strtod(end + 1, &end); /* "nan" without stick-slip */
        peer_case pc;
        peer_case_make(&pc, mu, rpm);
        peer_result ref;
        if (classify(NULL, &pc, &ref))
            goto fail;
        ss_system s = cell_system(&pc);
        double trough = ss_breakaway_trough(&s, pc.ts - pc.tk);
        double rel = fabs(trough) / pc.phi;
        int inside = rel < band;
        t->cells++;
        t->in_band += inside;
        if (ss != ref.stick_slip) {
            if (inside)
                t->diff_in++;
            else
                t->diff_out++;
            if (ref.stick_slip)
                t->missed++;
            else
                t->extra++;
            t->max_trough_diff = fmax(t->max_trough_diff, rel);
            if (t->n_ex < 5) {
                t->examples[t->n_ex][0] = mu, t->examples[t->n_ex][1] = rpm;
                t->examples[t->n_ex][2] = trough / pc.phi, t->examples[t->n_ex][3] = ss;
                t->n_ex++;
            }
        } else if (ss) {
            t->both++;
            t->max_period_err = fmax(t->max_period_err, fabs(period / ref.period - 1.0));
        }
    }
    fclose(f);
    return 0;
bad:
    fprintf(stderr, "stickslip_peer: %s: bad row: %s", path, line);
fail:
    fclose(f);
    return 1;
}

/* Referees the n CSVs in paths as one set of cells; prints the JSON line. */
static int check(char **paths, int n, double band, double period_tol)
{
    tally t;
    memset(&t, 0, sizeof t);
    for (int k = 0; k < n; k++)
        if (check_file(paths[k], band, &t))
            return 1;
    int equal = t.diff_out == 0 && !(t.max_period_err > period_tol);
    printf("{\"files\": %d, \"band\": %.17g, \"period_tol\": %.17g, \"cells\": %ld, \"cells_in_band\": %ld, "
           "\"differ_in_band\": %ld, \"differ_outside_band\": %ld, \"peer_missed_stick\": %ld, "
           "\"peer_extra_stick\": %ld, \"both_stick\": %ld, \"max_trough_over_phi_differing\": ",
           n, band, period_tol, t.cells, t.in_band, t.diff_in, t.diff_out, t.missed, t.extra, t.both);
    json_number(t.n_ex ? t.max_trough_diff : NAN);
    printf(", \"max_period_rel_err\": ");
    json_number(t.both ? t.max_period_err : NAN);
    printf(", \"equal_accuracy\": %s, \"examples\": [", equal ? "true" : "false");
    for (int k = 0; k < t.n_ex; k++)
        printf("%s{\"mu_s\": %.17g, \"rpm\": %.17g, \"trough_over_phi\": %.6g, \"peer_stick_slip\": %d}",
               k ? ", " : "", t.examples[k][0], t.examples[k][1], t.examples[k][2], (int)t.examples[k][3]);
    printf("]}\n");
    return fflush(stdout) ? 1 : 0;
}

int main(int argc, char **argv)
{
    if (check_constants())
        return 1;
    if (argc >= 2 && !strcmp(argv[1], "--check")) {
        double band = 1e-6, period_tol = 1e-6;
        int n = 0;
        while (2 + n < argc && strncmp(argv[2 + n], "--", 2))
            n++;
        int bad = n == 0;
        for (int i = 2 + n; i < argc && !bad; i += 2) {
            if (i + 1 >= argc)
                bad = 1;
            else if (!strcmp(argv[i], "--band"))
                band = atof(argv[i + 1]), bad = !(band >= 0.0);
            else if (!strcmp(argv[i], "--period-tol"))
                period_tol = atof(argv[i + 1]), bad = !(period_tol >= 0.0);
            else
                bad = 1;
        }
        if (bad) {
            fprintf(stderr, "usage: stickslip_peer --check FILE.csv... [--band B] [--period-tol P]\n");
            return 2;
        }
        return check(argv + 2, n, band, period_tol);
    }
    peer_options o;
    int st = peer_options_parse(argc, argv, &o, "stickslip_peer");
    if (st)
        return st == 1 ? 0 : 2;
    double exact;
    if (exact_critical(&exact))
        return 1;
    char settings[256];
    snprintf(settings, sizeof settings,
             "\"method\": \"ss_cycle_analyse\", \"tolerances\": \"exact\", \"exact_critical_delta_mu\": %.17g",
             exact);
    return peer_run("stickslip", settings, classify, NULL, &o);
}
