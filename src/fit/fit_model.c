/*
 * The model behind a fit (src/fit/fit_impl.h): one friction case of a config
 * run from rest and sampled into a trace, whatever the string model: the
 * seed's pendulum through its exact phases (ss_trajectory_run, rest start:
 * its drive is the constant table speed, so a measured drive is refused),
 * the lumped string through ss_chain_run (the exact or the CVODE path, as
 * the solver keys say) and the distributed string through ss_dstring_run.
 * A measured top-drive speed replaces the config's drive by a speed drive
 * following it (drive.mode = speed on a copy of the config, then the
 * record's profile put on the built string's drive).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "fit/fit_impl.h"
#include "stickslip/chain/chain.h"
#include "stickslip/distributed/dstring.h"
#include "stickslip/pendulum/trajectory.h"

void fit_trace_free(fit_trace *tr)
{
    free(tr->t);
    for (int c = 0; c < FIT_MODEL_CHANNELS; c++)
        free(tr->v[c]);
    free(tr->stuck);
    memset(tr, 0, sizeof *tr);
}

typedef struct sink {
    fit_trace *tr;
    int failed; /* out of memory */
} sink;

static int append(sink *s, double t, const double v[FIT_MODEL_CHANNELS], int stuck)
{
    fit_trace *tr = s->tr;
    if (tr->n == tr->cap) {
        size_t cap = tr->cap ? 2 * tr->cap : 4096;
        double *nt = realloc(tr->t, cap * sizeof *nt);
        if (!nt)
            return s->failed = 1;
        tr->t = nt;
        for (int c = 0; c < FIT_MODEL_CHANNELS; c++) {
            double *nv = realloc(tr->v[c], cap * sizeof *nv);
            if (!nv)
                return s->failed = 1;
            tr->v[c] = nv;
        }
        unsigned char *ns = realloc(tr->stuck, cap);
        if (!ns)
            return s->failed = 1;
        tr->stuck = ns;
        tr->cap = cap;
    }
    tr->t[tr->n] = t;
    for (int c = 0; c < FIT_MODEL_CHANNELS; c++)
        tr->v[c][tr->n] = v[c];
    tr->stuck[tr->n] = (unsigned char)stuck;
    tr->n++;
    return 0;
}

typedef struct pendulum_sink {
    sink s;
    double table_speed;
} pendulum_sink;

static int pendulum_sample(void *user, const ss_sample *x)
{
    pendulum_sink *p = user;
    /* a massless spring: the string's torque is the same at the bit and at the top */
    double v[FIT_MODEL_CHANNELS] = {p->table_speed, x->bit_speed, x->drive_torque, x->drive_torque, x->drive_torque};
    return append(&p->s, x->t, v, x->phase == SS_PHASE_STICK);
}

static int chain_sample(void *user, const ss_chain_sample *x)
{
    double v[FIT_MODEL_CHANNELS] = {x->drive_speed, x->bit_speed, x->bit_torque, x->surface_torque, x->drive_torque};
    return append(user, x->t, v, x->phase == SS_PHASE_STICK);
}

static int run_pendulum(const ss_config *cfg, size_t i, double duration, double dt, sink *s, ss_error *err)
{
    ss_params p;
    int st = ss_config_resolve(cfg, &p, err);
    if (st)
        return st;
    if (i >= p.n_cases)
        return ss_error_set(err, SS_ERR_INPUT, "--case", "case %zu: the config has %zu friction case%s", i + 1,
                            p.n_cases, p.n_cases == 1 ? "" : "s");
    ss_system sys = ss_params_system(&p, i);
    ss_run_options o;
    memset(&o, 0, sizeof o);
    o.start.kind = SS_START_REST;
    o.duration = duration;
    o.dt = dt;
    pendulum_sink ps = {*s, sys.table_speed};
    st = ss_trajectory_run(&sys, &o, pendulum_sample, &ps, NULL, err);
    *s = ps.s;
    return st;
}

/* The drive of a built string made to follow the measured speed. */
static void follow(ss_drive *d, const ss_speed_profile *drive)
{
    d->mode = SS_DRIVE_SPEED;
    d->speed = drive->speed[0];
    d->profile = drive;
}

int fit_model_run(const ss_config *cfg, size_t case_index, const ss_speed_profile *drive, double duration, double dt,
                  fit_trace *tr, ss_error *err)
{
    tr->n = 0;
    ss_params p;
    int st = ss_config_resolve(cfg, &p, err);
    if (st)
        return st;
    sink s = {tr, 0};
    ss_config *own = NULL;
    if (drive) {
        if (p.string_model == SS_STRING_PENDULUM || p.pendulum_chain)
            return ss_error_set(err, SS_ERR_INPUT, "--drive",
                                "--drive measured: the pendulum turns at the constant drive.rpm; a measured drive "
                                "needs string.model = lumped (lumped.inertia and lumped.stiffness make the pendulum)");
        if (!(own = ss_config_copy(cfg)))
            return ss_error_set(err, SS_ERR_NOMEM, "", "out of memory");
        if ((st = ss_config_set(own, "drive.mode", "speed", err))) {
            ss_config_free(&own);
            return st;
        }
        cfg = own;
    }
    if (p.string_model == SS_STRING_PENDULUM) {
        st = run_pendulum(cfg, case_index, duration, dt, &s, err);
    } else if (p.string_model == SS_STRING_LUMPED) {
        ss_chain *ch = NULL;
        ss_chain_options o;
        if (!(st = ss_config_chain(cfg, case_index, &ch, err)) &&
            !(st = ss_config_solver(cfg, duration, dt, &o, err))) {
            if (drive)
                follow(&ch->drive, drive);
            st = ss_chain_run(ch, &o, chain_sample, &s, NULL, err);
        }
        ss_chain_free(&ch);
    } else {
        ss_dstring *ds = NULL;
        if (!(st = ss_config_dstring(cfg, case_index, dt, &ds, err))) {
            if (drive)
                follow(&ds->drive, drive);
            long every = (long)llround(dt / ds->step);
            ss_dstring_options o = {duration, every < 1 ? 1 : every};
            st = ss_dstring_run(ds, &o, chain_sample, &s, NULL, NULL, NULL, err);
        }
        ss_dstring_free(&ds);
    }
    ss_config_free(&own);
    if (s.failed)
        return ss_error_set(err, SS_ERR_NOMEM, "", "out of memory for the model's samples");
    return st;
}

double fit_trace_at(const fit_trace *tr, int channel, double t, size_t *cursor)
{
    const double *v = tr->v[channel];
    if (tr->n == 0)
        return NAN;
    if (t <= tr->t[0])
        return v[0];
    if (t >= tr->t[tr->n - 1])
        return v[tr->n - 1];
    size_t k = *cursor < tr->n ? *cursor : 0;
    if (tr->t[k] > t)
        k = 0;
    while (k + 1 < tr->n && tr->t[k + 1] <= t)
        k++;
    *cursor = k;
    double t0 = tr->t[k], t1 = tr->t[k + 1];
    return t1 > t0 ? v[k] + (v[k + 1] - v[k]) * (t - t0) / (t1 - t0) : v[k + 1];
}
