/*
 * The drive's switches on the distributed string (a schedule's drive.mode,
 * ss_dstring.switches; docs/control.md section 7): the drives of a run and
 * the grid step from which each is in force, the bumpless transfer at a
 * switch, and ZTorque's filters under an imposed speed. A switch between two
 * inertias' drives (PI, ZTorque, a limited speed drive) is cut into its step
 * exactly: the step's first part under the old drive, the second under the
 * new one (each closed-form over its part, as the drive's pieces between a
 * set point's knots), so it acts at its own time, as a PI's set point takes
 * a knot inside the step. A switch to or from an imposed speed acts at the
 * first grid time at or after its time (as an imposed speed takes its
 * profile's value at the node times). A time within 1e-12 relative of a
 * grid time is that time. Either way the drive in force at a grid step is a
 * function of the step alone (every switch whose first grid time at or
 * after it has come), so a run resumed anywhere (the step API) finds it
 * again. The transfer is the lumped string's (cv_switch in src/chain/chain_cvode.c):
 * the drive's speed goes on, a PI's integral is set so that its motor torque
 * goes on as it was, k_i z = T_m - k_p (w_r - w_0), and a torque limit of the
 * new drive is entered with the integral clamped on it (the drive's step
 * lets go at once if the PI's own drift points inwards). A switch to an
 * imposed speed takes that speed from the next node time on, as a speed
 * drive takes its profile's speed at the node times. When the run carries
 * ZTorque's filters they measure under every drive: under an imposed speed
 * the sensed torque b + R w_0 is held over each step with the packets, and
 * the filters' linear equations are solved over the step in closed form.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "distributed/dstring_impl.h"

static const double two_pi = 6.283185307179586;

int ss_dstring_plan_init(const ss_dstring *s, ss_drive_plan *p)
{
    memset(p, 0, sizeof *p);
    p->count = 1 + s->n_switches;
    p->maps = malloc(p->count * sizeof *p->maps);
    p->from_step = malloc(p->count * sizeof *p->from_step);
    p->at = malloc(p->count * sizeof *p->at);
    p->inside = malloc(p->count * sizeof *p->inside);
    if (!p->maps || !p->from_step || !p->at || !p->inside) {
        ss_dstring_plan_free(p);
        return SS_ERR_NOMEM;
    }
    ss_dstring view = *s;
    for (size_t k = 0; k < p->count; k++) {
        if (k)
            view.drive = s->switches[k - 1].drive;
        ss_dstring_drive_map(&view, &p->maps[k]);
        p->at[k] = k ? s->switches[k - 1].t : 0.0;
        p->from_step[k] = k ? (long)ceil(p->at[k] / s->step * (1.0 - 1e-12)) : 0;
        /* off the grid (beyond rounding), from an inertia to an inertia: cut into the step */
        double off = (double)p->from_step[k] * s->step - p->at[k];
        p->inside[k] = k && off > 1e-12 * p->at[k] && !ss_dstring_map_imposed(&p->maps[k - 1]) &&
                       !ss_dstring_map_imposed(&p->maps[k]);
    }
    const ss_ztorque *z = &s->drive.ztorque;
    p->filters = ss_drive_has_filters(&s->drive) && s->n_switches > 0;
    p->w_low = p->filters ? two_pi / z->lowpass : 0.0;
    p->w_high = p->filters ? two_pi / z->highpass : 0.0;
    return SS_OK;
}

void ss_dstring_plan_free(ss_drive_plan *p)
{
    free(p->maps);
    free(p->from_step);
    free(p->at);
    free(p->inside);
    memset(p, 0, sizeof *p);
}

size_t ss_dstring_plan_at(const ss_drive_plan *p, long step)
{
    size_t k = 0;
    while (k + 1 < p->count && p->from_step[k + 1] <= step)
        k++;
    return k;
}

int ss_dstring_map_imposed(const ss_drive_map *m)
{
    return m->mode == SS_DRIVE_SPEED && !m->nonlinear;
}

void ss_dstring_switch_to(const ss_drive_map *m, ss_drive_state *x, double t, double w0, double motor)
{
    x->sat = 0;
    if (ss_dstring_map_imposed(m))
        return; /* its speed from the next node time */
    if (m->mode == SS_DRIVE_SPEED) {
        x->w = ss_dstring_set_point(m, t, NULL); /* an inertia held on its speed from now */
        return;
    }
    x->w = w0;
    double ref = ss_dstring_set_point(m, t, NULL) - m->gain * (x->xl - x->xh);
    if (m->ki > 0.0)
        x->z = (motor - m->kp * (ref - w0)) / m->ki;
    if (!(m->limit > 0.0) && !(m->power > 0.0))
        return;
    double L = m->nonlinear ? ss_dstring_drive_limit_at(m, w0, NULL) : m->limit, tie = 1e-12 * L;
    double u = m->kp * (ref - w0) + m->ki * x->z;
    for (int side = 1; side >= -1 && !x->sat; side -= 2)
        if (side * u >= L - tie) {
            x->sat = side;
            if (m->ki > 0.0)
                x->z = (side * L - m->kp * (ref - w0)) / m->ki;
        }
}

/* The motor torque of an inertia's drive m at x and t, the wave b from below. */
static double motor_of(const ss_drive_map *m, const ss_drive_state *x, double t, double b)
{
    return m->nonlinear ? ss_dstring_drive_limit_motor(m, x, t, b) : ss_dstring_drive_motor(m, x, t);
}

int ss_dstring_plan_advance(const ss_drive_plan *p, size_t *k, long step, ss_drive_state *x, double t0, double b,
                            ss_drive_out *out)
{
    const ss_drive_map *m = &p->maps[*k];
    const double h = m->h;
    if (!(*k + 1 < p->count && p->inside[*k + 1] && p->from_step[*k + 1] == step))
        return ss_dstring_drive_advance(m, x, t0, b, b, out);
    memset(out, 0, sizeof *out);
    double t = t0; /* the start of the part */
    for (;;) {
        int cut = *k + 1 < p->count && p->inside[*k + 1] && p->from_step[*k + 1] == step;
        double end = cut ? p->at[*k + 1] : t0 + h, d = end - t;
        if (d > 0.0) {
            ss_drive_map part;
            ss_dstring_drive_map_span(m, d, &part);
            ss_drive_out o;
            int st = ss_dstring_drive_advance(&part, x, t, b, b, &o);
            if (st)
                return st;
            out->angle += o.angle;
            out->work += o.work;
            out->damper += o.damper;
            out->events += o.events;
            out->motor = o.motor;
        } else {
            out->motor = motor_of(m, x, t, b);
        }
        if (!cut)
            return SS_OK;
        /* the switch at its time: bumpless from the old drive's motor there */
        double before = out->motor;
        m = &p->maps[++*k];
        ss_dstring_switch_to(m, x, end, x->w, before);
        out->motor = motor_of(m, x, end, b);
        t = end;
    }
}

void ss_dstring_filters_held(const ss_drive_plan *p, ss_drive_state *x, double tau, double h)
{
    /* x_l' = w_l (tau - x_l), x_h' = w_h (x_l - x_h), tau constant: with
     * v = x_l - tau, u = x_h - tau, v(h) = v e^{-w_l h} and
     * u(h) = u e^{-w_h h} + v w_h (e^{-w_l h} - e^{-w_h h}) / (w_h - w_l) */
    const double wl = p->w_low, wh = p->w_high, el = exp(-wl * h), eh = exp(-wh * h);
    double v = x->xl - tau, u = x->xh - tau;
    double dw = wh - wl, mix = dw != 0.0 ? -el * expm1(-dw * h) / dw : el * h;
    x->xl = tau + v * el;
    x->xh = tau + u * eh + v * wh * mix;
}
