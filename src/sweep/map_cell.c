/*
 * One cell of a stability map (include/stickslip/sweep/map_cell.h): the
 * pendulum's exact limit cycle, or a string model's verdict from rest (or
 * its run over the run.duration window). Moved here from the CLI (cmd_map.c,
 * then cells.c) so that the CLI's map, sweep and ensemble and the Python
 * package compute the same doubles.
 */
#include <math.h>
#include <string.h>

#include "stickslip/chain/chain.h"
#include "stickslip/pendulum/analysis.h"
#include "stickslip/sweep/map_cell.h"

void ss_map_cell_string(const ss_config *work, size_t which, int distributed, ss_map_cell *out)
{
    ss_error err;
    memset(out, 0, sizeof *out);
    out->verdict = -1;
    out->period = out->stick_fraction = out->peak = out->torque_range = out->ssi = NAN;
    if (ss_config_chain_windowed(work)) {
        ss_chain_cycle cy;
        if (distributed ? ss_config_dstring_cycle(work, which, &cy, &err) : ss_config_chain_cycle(work, which, &cy, &err))
            return;
        out->valid = 1;
        out->stick_slip = cy.stick_slip;
        out->period = cy.stick_slip ? cy.period : NAN;
        out->stick_fraction = cy.stick_fraction;
        out->peak = cy.bit_speed_max;
        out->torque_range = cy.surface_torque_max - cy.surface_torque_min;
        out->ssi = cy.ssi_speed;
        return;
    }
    ss_chain_verdict v;
    if (ss_config_verdict(work, which, &v, &err))
        return;
    const ss_chain_cycle *cy = &v.stats;
    out->valid = 1;
    out->verdict = v.verdict;
    out->stick_slip = v.verdict == SS_VERDICT_STICK_SLIP || v.verdict == SS_VERDICT_IRREGULAR;
    out->open = v.verdict == SS_VERDICT_UNDECIDED || v.verdict == SS_VERDICT_IRREGULAR;
    out->stick_fraction = cy->stick_fraction;
    if (v.verdict == SS_VERDICT_STICK_SLIP || v.verdict == SS_VERDICT_IRREGULAR) {
        out->k = v.cycle_breakaways;
        out->period = cy->period; /* NAN when irregular */
        out->peak = cy->bit_speed_max;
        out->torque_range = cy->surface_torque_max - cy->surface_torque_min;
        out->ssi = cy->ssi_speed;
    } else if (v.verdict == SS_VERDICT_SLIDING) {
        /* The limit is steady sliding (its steady bit speed is not reported). */
        out->torque_range = out->ssi = 0.0;
    } else if (v.verdict == SS_VERDICT_STUCK) {
        out->peak = out->torque_range = 0.0; /* the limit is at rest; ssi has no meaning */
    }
}

void ss_map_cell_compute(ss_config *work, ss_params *fast, int cx, int cy, const char *x_key, double xv,
                         const char *y_key, double yv, size_t which, ss_map_cell *out)
{
    ss_error err;
    ss_params general;
    const ss_params *p = fast;
    memset(out, 0, sizeof *out);
    if (!cx || !cy || ss_params_patch(fast, cx, xv) || ss_params_patch(fast, cy, yv)) {
        /* the general path: other keys, or a value a patch refuses */
        if (ss_config_set_number(work, x_key, xv, &err) || ss_config_set_number(work, y_key, yv, &err) ||
            ss_config_resolve(work, &general, &err))
            return;
        p = &general;
    }
    which = which < p->n_cases ? which : 0;
    if (p->string_model != SS_STRING_PENDULUM)
        ss_map_cell_string(work, which, p->string_model == SS_STRING_DISTRIBUTED, out);
    else
        ss_map_cell_pendulum(p, which, out);
}

void ss_map_cell_pendulum(const ss_params *p, size_t which, ss_map_cell *out)
{
    ss_error err;
    memset(out, 0, sizeof *out);
    out->verdict = -1; /* no verdict: the exact cycle */
    ss_system sys = ss_params_system(p, which);
    ss_cycle cyc;
    if (ss_cycle_analyse(&sys, 0, &cyc, &err))
        return;
    out->valid = 1;
    out->stick_slip = cyc.stick_slip;
    if (cyc.stick_slip) {
        out->period = cyc.period;
        out->stick_fraction = cyc.stick_time / cyc.period;
        out->peak = cyc.peak_bit_speed;
        out->torque_range = cyc.torque_max - cyc.torque_min;
        /* Over a periodic cycle the mean bit speed is phi exactly and the
         * minimum is 0 (the stick): ssi = peak / (2 phi). */
        out->ssi = cyc.peak_bit_speed / (2.0 * sys.table_speed);
    } else {
        out->steady = 1;
        out->period = NAN;
        out->stick_fraction = 0.0;
        out->peak = sys.table_speed;
        out->torque_range = out->ssi = 0.0;
    }
}
