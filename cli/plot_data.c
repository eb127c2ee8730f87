/*
 * The curves a figure draws (plot.h): growable arrays of a time history's
 * columns, filled row by row, and filled for every friction case of a
 * configuration by running the exact solution through the library
 * (ss_trajectory_run), or for the lumped string the chain of each case
 * (ss_config_chain, ss_chain_run) or for the distributed string its wave
 * grid (ss_config_dstring, ss_dstring_run) - the same rows `simulate`
 * writes as CSV.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "figures.h"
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
        free(c->bit_speed);
        free(c->drive_speed);
        free(c->surface);
        free(c->set_point);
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

/* One row: the figures' columns (see plot_curve), then the rig's. */
typedef struct row {
    double t, theta, omega, drive, friction, bit_speed, drive_speed, surface, set_point;
} row;

static int push_row(plot_curve *c, const row *r)
{
    if (c->n == c->cap) {
        if (c->n >= (size_t)PLOT_MAX_ROWS)
            return -1;
        size_t cap = c->cap ? 2 * c->cap : 4096;
        if (cap > (size_t)PLOT_MAX_ROWS)
            cap = (size_t)PLOT_MAX_ROWS;
        if (grow(&c->t, cap) || grow(&c->theta, cap) || grow(&c->omega, cap) || grow(&c->drive, cap) ||
            grow(&c->friction, cap) || grow(&c->bit_speed, cap) || grow(&c->drive_speed, cap) ||
            grow(&c->surface, cap) || grow(&c->set_point, cap))
            return -1;
        c->cap = cap;
    }
    c->t[c->n] = r->t;
    c->theta[c->n] = r->theta;
    c->omega[c->n] = r->omega;
    c->drive[c->n] = r->drive;
    c->friction[c->n] = r->friction;
    c->bit_speed[c->n] = r->bit_speed;
    c->drive_speed[c->n] = r->drive_speed;
    c->surface[c->n] = r->surface;
    c->set_point[c->n] = r->set_point;
    c->n++;
    return 0;
}

int plot_curve_push(plot_curve *c, const ss_sample *s)
{
    /* The table turns at phi = theta_B' - theta_Br'; the massless spring
     * carries the same torque at both ends (Eq. 12: J is at the bit). */
    row r = {s->t, s->theta_rel, s->omega_rel, s->drive_torque, s->friction_torque, s->bit_speed,
             s->bit_speed - s->omega_rel, s->drive_torque, NAN};
    return push_row(c, &r);
}

int plot_curve_push_chain(plot_curve *c, const ss_chain_sample *s, double set_point)
{
    /* Relative to the top drive as the pendulum's to the table: theta_bit -
     * theta_top and its rate; the friction torque as the chain reports it,
     * T_f with the pendulum's sign (the holding torque while stuck, +T_K
     * sliding forwards). */
    row r = {s->t, -s->twist, s->bit_speed - s->drive_speed, s->bit_torque, s->friction_torque, s->bit_speed,
             s->drive_speed, s->surface_torque, set_point};
    return push_row(c, &r);
}

typedef struct sink {
    plot_curve *curve;
    int failed;
    const ss_drive *drive; /* chains: the set point's (NULL: none) */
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

static int take_chain_sample(void *user, const ss_chain_sample *s)
{
    sink *k = user;
    if (plot_curve_push_chain(k->curve, s, k->drive ? ss_drive_set_point(k->drive, s->t) : NAN)) {
        k->failed = 1;
        return 1;
    }
    return 0;
}

/* After case i's run into a curve: the points that did not fit, or memory,
 * or 0 (the run's own status is the caller's). */
static int curve_outcome(const sink *k, size_t i)
{
    if (k->failed && k->curve->n >= (size_t)PLOT_MAX_ROWS)
        return cli_fail(CLI_EXIT_INPUT, "case %zu: more than %ld points per curve; use a larger --dt or a shorter "
                        "--duration", i + 1, PLOT_MAX_ROWS);
    if (k->failed)
        return cli_fail(CLI_EXIT_IO, "out of memory for case %zu's %zu points", i + 1, k->curve->n);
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
        sink k = {c, 0, NULL};
        ss_error err;
        int rs = ss_trajectory_run(&sys, opts, take_sample, &k, NULL, &err);
        int st = curve_outcome(&k, i);
        if (st)
            return st;
        if (rs < 0)
            return cli_fail(rs == SS_ERR_INPUT ? CLI_EXIT_INPUT : CLI_EXIT_IO, "case %zu: %s", i + 1, err.message);
    }
    return 0;
}

/* ---- the lumped string ---- */

/* Characters of the config file and overrides that a title shows (as the
 * study's figures, figures.c). */
#define TITLE_SOURCE_CHARS 64
#define PLOT_PI 3.14159265358979323846

/* Text shown literally by PLplot (declared in figures.h; here, because
 * every program that draws links this file). */
void cli_figures_escape(const char *text, char *out, size_t size)
{
    size_t k = 0;
    for (const char *p = text; *p && k + 3 < size; p++) {
        if (*p == '#')
            out[k++] = '#';
        out[k++] = *p;
    }
    out[k] = '\0';
}

void cli_figures_source(const cli_common *c, char *out, size_t size)
{
    if (cli_is_paper_default(c)) {
        snprintf(out, size, "Paper's case, Tang et al. (2015) Sect. 3.1");
        return;
    }
    char raw[TITLE_SOURCE_CHARS + 1];
    int k = snprintf(raw, sizeof raw, "%s", c->config_path ? c->config_path : "paper's case");
    for (size_t i = 0; i < c->n_overrides && k > 0 && (size_t)k < sizeof raw; i++)
        k += snprintf(raw + k, sizeof raw - (size_t)k, " -s %s", c->overrides[i]);
    if (k >= (int)sizeof raw)
        snprintf(raw + sizeof raw - 4, 4, "...");
    cli_figures_escape(raw, out, size);
}

/* The top drive in PLplot text: speed, torque or PI and its set point. */
static void drive_text(const ss_drive *d, char *out, size_t size)
{
    if (d->mode == SS_DRIVE_SPEED && d->profile)
        snprintf(out, size, "measured drive speed (%zu points)", d->profile->n);
    else if (d->mode == SS_DRIVE_SPEED)
        snprintf(out, size, "speed drive %.6g rpm", d->speed * 60.0 / (2.0 * PLOT_PI));
    else if (d->mode == SS_DRIVE_TORQUE && cli_units_in_use()->field)
        snprintf(out, size, "torque drive %.6g kft#[0x00b7]lbf", d->torque * cli_units_in_use()->torque);
    else if (d->mode == SS_DRIVE_TORQUE)
        snprintf(out, size, "torque drive %.6g N m", d->torque);
    else if (d->mode == SS_DRIVE_ZTORQUE && d->profile)
        snprintf(out, size, "ZTorque drive k %.3g, scheduled set point (%zu points)", d->ztorque.gain, d->profile->n);
    else if (d->mode == SS_DRIVE_ZTORQUE)
        snprintf(out, size, "ZTorque drive k %.3g, set point %.6g rpm", d->ztorque.gain,
                 d->speed * 60.0 / (2.0 * PLOT_PI));
    else if (d->profile)
        snprintf(out, size, "PI drive, scheduled set point (%zu points)", d->profile->n);
    else
        snprintf(out, size, "PI drive, set point %.6g rpm", d->speed * 60.0 / (2.0 * PLOT_PI));
}

/* The case set of a lumped string in PLplot text: where it comes from, then
 * the chain (nodes, drive, friction law) and what the bit is relative to. */
static void chain_title(const cli_common *c, const ss_chain *ch, char *out, size_t size)
{
    char source[200], drive[80];
    cli_figures_source(c, source, sizeof source);
    drive_text(&ch->drive, drive, sizeof drive);
    char switched[80] = "";
    if (ch->n_switches)
        snprintf(switched, sizeof switched, ", %s from %.6g s%s", ss_drive_mode_name(ch->switches[0].drive.mode),
                 ch->switches[0].t, ch->n_switches > 1 ? " (and later switches)" : "");
    if (snprintf(out, size, "%s: lumped string, %zu nodes, %s%s, %s friction%s", source, ch->nodes, drive, switched,
                 ss_friction_law_of(&ch->friction)->name, ch->load ? ", scheduled bit load" : "") >= (int)size &&
        size > 4)
        snprintf(out + size - 4, 4, "...");
}

void plot_dstring_title(const cli_common *c, const ss_dstring *s, const char *what, char *out, size_t size)
{
    char source[200], drive[80], bit[64];
    cli_figures_source(c, source, sizeof source);
    drive_text(&s->drive, drive, sizeof drive);
    if (s->bit.static_torque > 0.0 || s->bit.kinetic_torque > 0.0)
        snprintf(bit, sizeof bit, "bit on bottom, %s friction", ss_friction_law_of(&s->bit)->name);
    else
        snprintf(bit, sizeof bit, "bit off bottom");
    const cli_units *u = cli_units_in_use();
    if (snprintf(out, size, "%s: distributed string, %zu nodes (%.5g %s), %s, %s%s%s", source, s->nodes,
                 s->md[s->nodes - 1] * u->length, u->field ? "ft" : "m", drive, bit, what && *what ? "; " : "",
                 what ? what : "") >= (int)size &&
        size > 4)
        snprintf(out + size - 4, 4, "...");
}

void plot_dstring_case_label(const ss_params *p, const ss_dstring *s, size_t i, char *out, size_t size)
{
    if (s->bit.static_torque > 0.0 || s->bit.kinetic_torque > 0.0)
        case_label(p, i, out, size);
    else if (p->n_cases > 1)
        snprintf(out, size, "case %zu, bit off bottom", i + 1);
    else
        snprintf(out, size, "bit off bottom");
}

int plot_set_simulate_chain(plot_set *set, const cli_common *c, const ss_config *cfg, const ss_params *p,
                            double duration, double dt)
{
    if (floor(duration / dt) + 1.0 > (double)PLOT_MAX_ROWS)
        return cli_fail(CLI_EXIT_INPUT, "--duration %g with --dt %g would draw more than %ld points per curve",
                        duration, dt, PLOT_MAX_ROWS);
    /* The distributed string's samples are the chain's (ss_chain_sample):
     * the same rows, curves and captions; only the run differs. */
    const int distributed = p->string_model == SS_STRING_DISTRIBUTED;
    ss_chain_options o;
    ss_error err;
    if (!distributed && ss_config_solver(cfg, duration, dt, &o, &err))
        return cli_fail(CLI_EXIT_INPUT, "%s", err.message);
    for (size_t i = 0; i < p->n_cases; i++) {
        ss_chain *ch = NULL;
        ss_dstring *ds = NULL;
        char label[64];
        if (distributed) {
            int st = cli_distributed_string(c, cfg, i, dt, &ds);
            if (st)
                return st;
            if (i == 0)
                plot_dstring_title(c, ds, "", set->title, sizeof set->title);
            plot_dstring_case_label(p, ds, i, label, sizeof label);
        } else {
            if (ss_config_chain(cfg, i, &ch, &err))
                return cli_config_fail(c, &err);
            if (i == 0)
                chain_title(c, ch, set->title, sizeof set->title);
            case_label(p, i, label, sizeof label);
        }
        set->lumped = 1;
        const ss_drive *drive = distributed ? &ds->drive : &ch->drive;
        /* the stick line at minus a constant drive speed (none for a measured one) */
        plot_curve *cv = plot_set_add(set, label, drive->mode == SS_DRIVE_SPEED && !drive->profile ? drive->speed : NAN);
        if (!cv) {
            ss_chain_free(&ch);
            ss_dstring_free(&ds);
            return cli_fail(CLI_EXIT_INPUT, "more than %d curves on one figure", SS_MAX_CASES);
        }
        sink k = {cv, 0, drive};
        int rs;
        if (distributed) {
            ss_dstring_options d = cli_distributed_options(ds, duration, dt);
            rs = ss_dstring_run(ds, &d, take_chain_sample, &k, NULL, NULL, NULL, &err);
        } else {
            rs = ss_chain_run(ch, &o, take_chain_sample, &k, NULL, &err);
        }
        ss_chain_free(&ch);
        ss_dstring_free(&ds);
        int st = curve_outcome(&k, i);
        if (st)
            return st;
        if (rs < 0) {
            char what[64];
            cli_case_label(p, i, what, sizeof what);
            return cli_fail(rs == SS_ERR_INPUT ? CLI_EXIT_INPUT : CLI_EXIT_IO, "case %zu (%s): %s", i + 1, what,
                            err.message);
        }
    }
    return 0;
}
