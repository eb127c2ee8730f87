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
 * Check mode (--check FILE.csv) referees a peer: for each cell of the
 * peer's CSV it compares the peer's classification with ss_cycle_analyse's
 * and splits the disagreements by the exact first trough of the bit speed,
 * ss_breakaway_trough(sys, T_S - T_K): "grazing" when |trough| < band * phi
 * (--band, default 1e-3), where the bit speed only touches zero and a
 * step-end sign test may miss it. Prints one JSON line.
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

/* Referees the peer CSV at path (columns mu_s,rpm,stick_slip,period). */
static int check(const char *path, double band)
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
    long cells = 0, grazing = 0, diff_graze = 0, diff_non = 0, missed = 0, extra = 0, both = 0;
    double max_trough_diff = 0.0;   /* largest |trough|/phi among disagreements */
    double max_period_err = 0.0;    /* largest relative period error where both stick */
    double examples[5][4];
    int n_ex = 0;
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
        int graze = rel < band;
        cells++;
        grazing += graze;
        if (ss != ref.stick_slip) {
            if (graze)
                diff_graze++;
            else
                diff_non++;
            if (ref.stick_slip)
                missed++;
            else
                extra++;
            max_trough_diff = fmax(max_trough_diff, rel);
            if (n_ex < 5) {
                examples[n_ex][0] = mu, examples[n_ex][1] = rpm;
                examples[n_ex][2] = trough / pc.phi, examples[n_ex][3] = ss;
                n_ex++;
            }
        } else if (ss) {
            both++;
            max_period_err = fmax(max_period_err, fabs(period / ref.period - 1.0));
        }
    }
    fclose(f);
    printf("{\"file\": \"%s\", \"band\": %.17g, \"cells\": %ld, \"grazing_cells\": %ld, "
           "\"differ_grazing\": %ld, \"differ_nongrazing\": %ld, \"peer_missed_stick\": %ld, "
           "\"peer_extra_stick\": %ld, \"both_stick\": %ld, \"max_trough_over_phi_differing\": ",
           path, band, cells, grazing, diff_graze, diff_non, missed, extra, both);
    json_number(n_ex ? max_trough_diff : NAN);
    printf(", \"max_period_rel_err\": ");
    json_number(both ? max_period_err : NAN);
    printf(", \"examples\": [");
    for (int k = 0; k < n_ex; k++)
        printf("%s{\"mu_s\": %.17g, \"rpm\": %.17g, \"trough_over_phi\": %.6g, \"peer_stick_slip\": %d}",
               k ? ", " : "", examples[k][0], examples[k][1], examples[k][2], (int)examples[k][3]);
    printf("]}\n");
    return fflush(stdout) ? 1 : 0;
bad:
    fprintf(stderr, "stickslip_peer: %s: bad row: %s", path, line);
fail:
    fclose(f);
    return 1;
}

int main(int argc, char **argv)
{
    if (check_constants())
        return 1;
    if (argc >= 3 && !strcmp(argv[1], "--check")) {
        double band = 1e-3;
        if (argc == 5 && !strcmp(argv[3], "--band"))
            band = atof(argv[4]);
        else if (argc != 3) {
            fprintf(stderr, "usage: stickslip_peer --check FILE.csv [--band B]\n");
            return 2;
        }
        return check(argv[2], band);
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
