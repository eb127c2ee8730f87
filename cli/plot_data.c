/*
 * The curves a figure draws (plot.h): growable arrays of a time history's
 * columns, filled row by row, and filled for every friction case of a
 * configuration by running the exact solution through the library
 * (ss_trajectory_run) - the same rows `simulate` writes as CSV.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "plot.h"

void plot_set_init(plot_set *set, const char *title)
{
    memset(set, 0, sizeof *set);
    snprintf(set->title, sizeof set->title, "%s", title ? title : "");
}

void plot_set_free(plot_set *set)
{
    for (size_t i = 0; i < set->n; i++) {
        plot_curve *c = &set->curves[i];
        free(c->t);
        free(c->theta);
        free(c->omega);
        free(c->drive);
        free(c->friction);
        memset(c, 0, sizeof *c);
    }
    set->n = 0;
}

plot_curve *plot_set_add(plot_set *set, const char *label, double table_speed)
{
    if (set->n >= SS_MAX_CASES)
        return NULL;
    plot_curve *c = &set->curves[set->n++];
    memset(c, 0, sizeof *c);
    snprintf(c->label, sizeof c->label, "%s", label);
    c->table_speed = table_speed;
    return c;
}

static int grow(double **a, size_t cap)
{
    double *p = realloc(*a, cap * sizeof **a);
    if (!p)
        return -1;
    *a = p;
    return 0;
}

int plot_curve_push(plot_curve *c, const ss_sample *s)
{
    if (c->n == c->cap) {
        if (c->n >= (size_t)PLOT_MAX_ROWS)
            return -1;
        size_t cap = c->cap ? 2 * c->cap : 4096;
        if (cap > (size_t)PLOT_MAX_ROWS)
            cap = (size_t)PLOT_MAX_ROWS;
        if (grow(&c->t, cap) || grow(&c->theta, cap) || grow(&c->omega, cap) || grow(&c->drive, cap) ||
            grow(&c->friction, cap))
            return -1;
        c->cap = cap;
    }
    c->t[c->n] = s->t;
    c->theta[c->n] = s->theta_rel;
    c->omega[c->n] = s->omega_rel;
    c->drive[c->n] = s->drive_torque;
    c->friction[c->n] = s->friction_torque;
    c->n++;
    return 0;
}

typedef struct sink {
    plot_curve *curve;
    int failed;
} sink;

static int take_sample(void *user, const ss_sample *s)
{
    sink *k = user;
    if (plot_curve_push(k->curve, s)) {
        k->failed = 1;
        return 1;
    }
    return 0;
}

/* The legend entry of case i in PLplot text: mu_S = 0.85 or T_S = ... N m. */
static void case_label(const ss_params *p, size_t i, char *out, size_t size)
{
    if (p->friction_from_torques)
        snprintf(out, size, "T#dS#u = %.6g N m", p->static_torque[i]);
    else
        snprintf(out, size, "#gm#dS#u = %.6g", p->mu_s[i]);
}

int plot_set_simulate(plot_set *set, const ss_params *p, const ss_run_options *opts)
{
    if (cli_history_grid_rows(opts) > (double)PLOT_MAX_ROWS)
        return cli_fail(CLI_EXIT_INPUT, "--duration %g with --dt %g would draw more than %ld points per curve",
                        opts->duration, opts->dt, PLOT_MAX_ROWS);
    for (size_t i = 0; i < p->n_cases; i++) {
        char label[64];
        case_label(p, i, label, sizeof label);
        ss_system sys = ss_params_system(p, i);
        plot_curve *c = plot_set_add(set, label, sys.table_speed);
        if (!c)
            return cli_fail(CLI_EXIT_INPUT, "more than %d curves on one figure", SS_MAX_CASES);
        sink k = {c, 0};
        ss_error err;
        int rs = ss_trajectory_run(&sys, opts, take_sample, &k, NULL, &err);
        if (k.failed && c->n >= (size_t)PLOT_MAX_ROWS)
            return cli_fail(CLI_EXIT_INPUT, "case %zu: more than %ld points per curve; use a larger --dt or a shorter "
                            "--duration", i + 1, PLOT_MAX_ROWS);
        if (k.failed)
            return cli_fail(CLI_EXIT_IO, "out of memory for case %zu's %zu points", i + 1, c->n);
        if (rs < 0)
            return cli_fail(rs == SS_ERR_INPUT ? CLI_EXIT_INPUT : CLI_EXIT_IO, "case %zu: %s", i + 1, err.message);
    }
    return 0;
}
