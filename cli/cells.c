/*
 * One case of a sweep (cells.h): the KEY=LO:HI:N grids, the verdict and the
 * limit-cycle statistics of one parameter set (the library's
 * ss_map_cell_string / ss_map_cell_pendulum, which the Python package
 * calls too), and its CSV row, written by
 * hand as `map` writes its rows so that map, sweep and ensemble print a
 * case alike.
 */
#include "cells.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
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
    ss_map_cell_string(work, which, distributed, out);
}

void cli_cell_pendulum(const ss_params *p, size_t which, cli_cell *out)
{
    ss_map_cell_pendulum(p, which, out);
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

/* A field's number, NAN when it is empty. */
static double field_number(const char *f)
{
    return *f && *f != ',' && *f != '\n' ? strtod(f, NULL) : NAN;
}

int cli_cell_parse_row(const char *row, int n_keys, int string_model, cli_cell *c)
{
    memset(c, 0, sizeof *c);
    c->verdict = -1;
    const char *f[9] = {0};
    const char *p = row;
    for (int k = 0; k < n_keys && p; k++) {
        p = strchr(p, ',');
        p = p ? p + 1 : NULL;
    }
    int want = string_model ? 9 : 6;
    for (int k = 0; k < want && p; k++) {
        f[k] = p;
        const char *comma = strchr(p, ',');
        p = comma ? comma + 1 : NULL;
    }
    if (!f[want - 1])
        return -1;
    c->stick_slip = f[0][0] == '1';
    c->period = field_number(f[1]);
    c->stick_fraction = field_number(f[2]);
    c->peak = field_number(f[3]);
    c->torque_range = field_number(f[4]);
    c->ssi = field_number(f[5]);
    if (!string_model) {
        c->valid = f[0][0] == '0' || f[0][0] == '1';
        c->steady = c->valid && !c->stick_slip;
        return 0;
    }
    c->valid = f[6][0] && f[6][0] != ',';
    if (c->valid && strncmp(f[6], "verdict,", 8) == 0) {
        for (int v = SS_VERDICT_UNDECIDED; v <= SS_VERDICT_IRREGULAR; v++) {
            const char *name = ss_verdict_name(v);
            size_t len = strlen(name);
            if (strncmp(f[7], name, len) == 0 && f[7][len] == ',')
                c->verdict = v;
        }
        c->open = c->verdict == SS_VERDICT_UNDECIDED || c->verdict == SS_VERDICT_IRREGULAR;
        c->k = (int)strtol(f[8], NULL, 10);
    }
    return 0;
}

const char *cli_cell_header(int string_model, char *buf, size_t size)
{
    const cli_units *u = cli_units_in_use();
    snprintf(buf, size, "stick_slip,period_s,stick_fraction,peak_bit_speed_%s,torque_range_%s,ssi%s", u->speed_suffix,
             u->torque_suffix, string_model ? ",measure,verdict,cycle_breakaways" : "");
    return buf;
}
