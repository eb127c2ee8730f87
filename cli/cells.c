/*
 * One case of a sweep (cells.h): the KEY=LO:HI:N grids, the verdict and the
 * limit-cycle statistics of one parameter set, and its CSV row, written by
 * hand as `map` writes its rows so that map, sweep and ensemble print a
 * case alike.
 */
#include "cells.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"

int cli_parse_axis(const char *opt, const char *text, cli_axis *a)
{
    const char *eq = strchr(text, '=');
    if (!eq || eq == text || (size_t)(eq - text) >= sizeof a->key)
        return cli_fail(CLI_EXIT_INPUT, "%s '%.60s': expected KEY=LO:HI:N", opt, text);
    snprintf(a->key, sizeof a->key, "%.*s", (int)(eq - text), text);
    const ss_setting *s = ss_setting_find(a->key);
    if (!s || (s->kind != SS_VALUE_NUMBER && s->kind != SS_VALUE_LIST) || strcmp(s->section, "start") == 0)
        return cli_fail(CLI_EXIT_INPUT, "%s: '%.60s' is not a numeric key of the model (see stickslip keys)", opt,
                        a->key);
    char part[3][64];
    const char *p = eq + 1;
    for (int k = 0; k < 3; k++) {
        const char *end = (k < 2) ? strchr(p, ':') : p + strlen(p);
        if (!end || (size_t)(end - p) >= sizeof part[k])
            return cli_fail(CLI_EXIT_INPUT, "%s '%.60s': expected KEY=LO:HI:N", opt, text);
        snprintf(part[k], sizeof part[k], "%.*s", (int)(end - p), p);
        p = end + 1;
    }
    double n;
    ss_error err;
    if (ss_number_parse(part[0], &a->lo, &err) || ss_number_parse(part[1], &a->hi, &err) ||
        ss_number_parse(part[2], &n, &err))
        return cli_fail(CLI_EXIT_INPUT, "%s '%.60s': %s; expected KEY=LO:HI:N", opt, text, err.message);
    if (!(n >= 1 && n <= 1e6 && n == floor(n)))
        return cli_fail(CLI_EXIT_INPUT, "%s '%.60s': N must be a whole number from 1 to 1e6", opt, text);
    if (!(a->lo <= a->hi) || (n > 1 && a->lo == a->hi))
        return cli_fail(CLI_EXIT_INPUT, "%s '%.60s': LO must be below HI (equal only with N = 1)", opt, text);
    a->n = (long)n;
    return 0;
}

double cli_axis_value(const cli_axis *a, long i)
{
    if (a->n == 1)
        return a->lo;
    if (i == a->n - 1)
        return a->hi;
    return a->lo + (a->hi - a->lo) * ((double)i / (double)(a->n - 1));
}

void cli_cell_string_model(const ss_config *work, size_t which, int distributed, cli_cell *out)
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

void cli_cell_pendulum(const ss_params *p, size_t which, cli_cell *out)
{
    ss_error err;
    memset(out, 0, sizeof *out);
    ss_system sys = ss_params_system(p, which);
    ss_cycle cy;
    if (ss_cycle_analyse(&sys, 0, &cy, &err))
        return;
    out->valid = 1;
    out->stick_slip = cy.stick_slip;
    if (cy.stick_slip) {
        out->period = cy.period;
        out->stick_fraction = cy.stick_time / cy.period;
        out->peak = cy.peak_bit_speed;
        out->torque_range = cy.torque_max - cy.torque_min;
        /* Over a periodic cycle the mean bit speed is phi exactly and the
         * minimum is 0 (the stick): ssi = peak / (2 phi). */
        out->ssi = cy.peak_bit_speed / (2.0 * sys.table_speed);
    } else {
        out->steady = 1;
        out->period = NAN;
        out->stick_fraction = 0.0;
        out->peak = sys.table_speed;
        out->torque_range = out->ssi = 0.0;
    }
}

void cli_cell_compute(const ss_config *cfg, size_t which, cli_cell *out)
{
    ss_params p;
    ss_error err;
    memset(out, 0, sizeof *out);
    if (ss_config_resolve(cfg, &p, &err))
        return;
    which = which < p.n_cases ? which : 0;
    if (p.string_model == SS_STRING_PENDULUM)
        cli_cell_pendulum(&p, which, out);
    else
        cli_cell_string_model(cfg, which, p.string_model == SS_STRING_DISTRIBUTED, out);
}

void cli_cell_to_units(cli_cell *c)
{
    const cli_units *u = cli_units_in_use();
    c->peak *= u->speed;
    c->torque_range *= u->torque;
}

char *cli_cell_format_row(const double *keys, int n_keys, const cli_cell *c, int string_model, char *p)
{
    for (int k = 0; k < n_keys; k++) {
        p += cli_format_double(p, 64, keys[k]);
        *p++ = ',';
    }
    char *end = p + CLI_CELL_ROW_TEXT - 2;
    double values[5] = {c->period, c->stick_fraction, c->peak, c->torque_range, c->ssi};
    if (c->valid && c->verdict != SS_VERDICT_UNDECIDED)
        *p++ = c->stick_slip ? '1' : '0';
    for (int k = 0; k < 5; k++) {
        *p++ = ',';
        /* no period without stick-slip (the pendulum's steady sliding);
         * a value without meaning is left empty */
        if (c->valid && isfinite(values[k]) && !(k == 0 && !string_model && !c->stick_slip))
            p += cli_format_double(p, (size_t)(end - p), values[k]);
    }
    if (string_model) {
        if (c->valid)
            p += snprintf(p, (size_t)(end - p), ",%s,%s,", c->verdict < 0 ? "window" : "verdict",
                          c->verdict < 0 ? "" : ss_verdict_name(c->verdict));
        else
            p += snprintf(p, (size_t)(end - p), ",,,");
        if (c->valid && c->verdict == SS_VERDICT_STICK_SLIP)
            p += snprintf(p, (size_t)(end - p), "%d", c->k);
    }
    *p++ = '\n';
    return p;
}

const char *cli_cell_header(int string_model, char *buf, size_t size)
{
    const cli_units *u = cli_units_in_use();
    snprintf(buf, size, "stick_slip,period_s,stick_fraction,peak_bit_speed_%s,torque_range_%s,ssi%s", u->speed_suffix,
             u->torque_suffix, string_model ? ",measure,verdict,cycle_breakaways" : "");
    return buf;
}
