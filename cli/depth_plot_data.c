/*
 * Filling the distributed string's depth pictures (depth_plot.h) from one
 * run each: the whole-string view of ss_dstring_run at every sample gives
 * the profiles at the times asked for, or one column of the time x depth
 * picture (the run sampled every m-th --dt, every k-th node kept).
 */
#include "depth_plot.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "figures.h"

/* The string of case i on a grid dividing dt, and the title: the string,
 * then the case when the bit's friction or several cases make it matter.
 * Exit status. */
static int build(const cli_common *c, const ss_config *cfg, const ss_params *p, size_t i, double dt, ss_dstring **s,
                 char *title, size_t size)
{
    int st = cli_distributed_string(c, cfg, i, dt, s);
    if (st)
        return st;
    char label[64] = "";
    if (p->n_cases > 1 || (*s)->bit.static_torque > 0.0 || (*s)->bit.kinetic_torque > 0.0)
        plot_dstring_case_label(p, *s, i, label, sizeof label);
    plot_dstring_title(c, *s, label, title, size);
    return 0;
}

/* The sections of cfg along the depth, in m. */
static void sections_of(const ss_config *cfg, depth_sections *out)
{
    memset(out, 0, sizeof *out);
    double md = 0.0;
    for (size_t i = 0; i < DEPTH_MAX_SECTIONS; i++) {
        ss_section sec;
        ss_error err;
        char name[SS_MAX_TEXT];
        if (ss_config_section_at(cfg, i, &sec, name, sizeof name, &err) != SS_OK)
            break;
        cli_figures_escape(name, out->name[i], sizeof out->name[i]);
        out->top[i] = md;
        md += sec.length;
        out->bottom[i] = md;
        out->n = i + 1;
    }
}

#define KFT_LBF 1355.8179483314004 /* N m: 1000 x 0.3048 m x 0.45359237 kg x 9.80665 m/s^2 */

/* Multiplies v[0..n-1] by f. */
static void scale(double *v, size_t n, double f)
{
    for (size_t i = 0; i < n; i++)
        v[i] *= f;
}

static void sections_scale(depth_sections *s, double f)
{
    scale(s->top, s->n, f);
    scale(s->bottom, s->n, f);
}

static int run_failed(const ss_params *p, size_t i, int rs, const ss_error *err)
{
    char what[64];
    cli_case_label(p, i, what, sizeof what);
    return cli_fail(rs == SS_ERR_INPUT ? CLI_EXIT_INPUT : CLI_EXIT_IO, "case %zu (%s): %s", i + 1, what,
                    err->message);
}

/* ---- profiles ---- */

typedef struct profile_take {
    depth_profiles *d;
    const double *times;
    size_t n_times;
    double half_dt;
} profile_take;

static int take_profile(void *user, const ss_dstring_view *v)
{
    profile_take *pt = user;
    depth_profiles *d = pt->d;
    while (d->n < pt->n_times && pt->times[d->n] < v->t + pt->half_dt) {
        size_t base = d->n * d->nodes;
        for (size_t k = 0; k < d->nodes; k++) {
            d->torque[base + k] = ss_dstring_view_torque(v, k);
            d->speed[base + k] = v->speed[k];
            d->stuck[base + k] = v->state[k] == 0;
        }
        d->t[d->n++] = v->t;
    }
    return d->n == pt->n_times; /* all taken: the rest of the run is not needed */
}

int depth_profiles_simulate(depth_profiles *d, const cli_common *c, const ss_config *cfg, const ss_params *p,
                            size_t case_index, double duration, double dt, const double *times, size_t n_times)
{
    memset(d, 0, sizeof *d);
    ss_dstring *s = NULL;
    int st = build(c, cfg, p, case_index, dt, &s, d->title, sizeof d->title);
    if (st)
        return st;
    d->nodes = s->nodes;
    size_t cells = n_times * s->nodes;
    d->md = malloc(s->nodes * sizeof *d->md);
    d->torque = malloc(cells * sizeof *d->torque);
    d->speed = malloc(cells * sizeof *d->speed);
    d->stuck = malloc(cells);
    if (!d->md || !d->torque || !d->speed || !d->stuck) {
        ss_dstring_free(&s);
        return cli_fail(CLI_EXIT_IO, "out of memory for %zu depth profiles of %zu nodes", n_times, d->nodes);
    }
    memcpy(d->md, s->md, s->nodes * sizeof *d->md);
    ss_dstring_options o = cli_distributed_options(s, duration, dt);
    profile_take pt = {d, times, n_times, 0.5 * (double)o.sample_every * s->step};
    ss_error err;
    int rs = ss_dstring_run(s, &o, NULL, NULL, take_profile, &pt, NULL, &err);
    ss_dstring_free(&s);
    if (rs < 0)
        return run_failed(p, case_index, rs, &err);
    if (d->n < n_times)
        return cli_fail(CLI_EXIT_INPUT, "--at %g: no sample of the run within half a --dt of it (the run ends at %g s)",
                        times[d->n], d->n ? d->t[d->n - 1] : 0.0);
    sections_of(cfg, &d->sections);
    if ((d->field = cli_units_in_use()->field)) {
        scale(d->md, d->nodes, 1.0 / 0.3048);
        scale(d->torque, cells, 1.0 / KFT_LBF);
        scale(d->speed, cells, 60.0 / (2.0 * 3.14159265358979323846));
        sections_scale(&d->sections, 1.0 / 0.3048);
    }
    return 0;
}

void depth_profiles_free(depth_profiles *d)
{
    free(d->md);
    free(d->torque);
    free(d->speed);
    free(d->stuck);
    memset(d, 0, sizeof *d);
}

/* ---- time x depth ---- */

typedef struct column_take {
    depth_time *d;
    const size_t *node; /* [gy] the node of each row */
} column_take;

static int take_column(void *user, const ss_dstring_view *v)
{
    column_take *ct = user;
    depth_time *d = ct->d;
    if (d->filled == d->gx)
        return 1; /* the picture is full (not reached: gx counts every column the run can give) */
    size_t base = (size_t)d->filled * (size_t)d->gy;
    for (int j = 0; j < d->gy; j++) {
        size_t k = ct->node[j];
        d->speed[base + (size_t)j] = v->speed[k];
        d->stuck[base + (size_t)j] = v->state[k] == 0;
    }
    d->t[d->filled++] = v->t;
    return 0;
}

int depth_time_simulate(depth_time *d, const cli_common *c, const ss_config *cfg, const ss_params *p,
                        size_t case_index, double duration, double dt)
{
    memset(d, 0, sizeof *d);
    ss_dstring *s = NULL;
    int st = build(c, cfg, p, case_index, dt, &s, d->title, sizeof d->title);
    if (st)
        return st;
    ss_dstring_options o = cli_distributed_options(s, duration, dt);
    /* Samples of --dt in the run (t = 0 included), then every m-th of them
     * so that at most DEPTH_TIME_MAX_COLUMNS remain. */
    double samples = floor(duration / ((double)o.sample_every * s->step) * (1.0 + 1e-12)) + 1.0;
    double m = ceil(samples / DEPTH_TIME_MAX_COLUMNS);
    d->sample_every = (long)m;
    o.sample_every *= (long)m;
    d->gx = (int)ceil(samples / m) + 1; /* one more: the run's last step may round up */
    d->nodes = s->nodes;
    d->gy = (int)(s->nodes < DEPTH_TIME_MAX_ROWS ? s->nodes : DEPTH_TIME_MAX_ROWS);
    size_t cells = (size_t)d->gx * (size_t)d->gy;
    size_t *node = malloc((size_t)d->gy * sizeof *node);
    d->t = malloc((size_t)d->gx * sizeof *d->t);
    d->md = malloc((size_t)d->gy * sizeof *d->md);
    d->speed = malloc(cells * sizeof *d->speed);
    d->stuck = malloc(cells);
    if (!node || !d->t || !d->md || !d->speed || !d->stuck) {
        free(node);
        ss_dstring_free(&s);
        return cli_fail(CLI_EXIT_IO, "out of memory for a %d x %d picture", d->gx, d->gy);
    }
    /* rows: nodes spread evenly from the drive (row 0) to the bit */
    for (int j = 0; j < d->gy; j++) {
        size_t g = (size_t)d->gy - 1;
        node[j] = g ? ((size_t)j * (s->nodes - 1) + g / 2) / g : 0;
        d->md[j] = s->md[node[j]];
    }
    column_take ct = {d, node};
    ss_error err;
    int rs = ss_dstring_run(s, &o, NULL, NULL, take_column, &ct, NULL, &err);
    free(node);
    ss_dstring_free(&s);
    if (rs < 0)
        return run_failed(p, case_index, rs, &err);
    sections_of(cfg, &d->sections);
    if ((d->field = cli_units_in_use()->field)) {
        scale(d->md, (size_t)d->gy, 1.0 / 0.3048);
        scale(d->speed, cells, 60.0 / (2.0 * 3.14159265358979323846));
        sections_scale(&d->sections, 1.0 / 0.3048);
    }
    return 0;
}

void depth_time_free(depth_time *d)
{
    free(d->t);
    free(d->md);
    free(d->speed);
    free(d->stuck);
    memset(d, 0, sizeof *d);
}
