/*
 * The exact event-driven solver (see include/stickslip/solver.h).
 * In slip, y = x - offset is a free damped response (Eq. 14 without the
 * particular part) and the bit speed is v = phi + y'. Between two zeros of
 * y'' (the analytic extrema of v) v is monotonic, so the end of a slip is
 * bracketed exactly and solved by safeguarded Newton iteration; a grazing
 * touch is an extremum with v = 0 and cannot be missed. The successive
 * extrema of y' shrink monotonically (factor exp(-sigma pi / w) each), which
 * bounds the search: a forward slip whose first trough stays above zero
 * never ends. At each zero of the bit speed the stick rule (Eqs. 8-11)
 * chooses stick, forward slip or backward slip.
 */
#include "stickslip/solver.h"

#include <float.h>
#include <math.h>

#include "error.h"
#include "oscillator.h"

#define SS_MAX_BRACKETS 64
#define SS_MAX_ITER 200

const char *ss_phase_name(int phase)
{
    switch (phase) {
    case SS_PHASE_STICK:
        return "stick";
    case SS_PHASE_SLIP_FORWARD:
        return "slip";
    case SS_PHASE_SLIP_BACKWARD:
        return "back-slip";
    default:
        return "unknown";
    }
}

static ss_oscillator solver_oscillator(const ss_solver *s)
{
    ss_oscillator o = {(ss_regime)s->regime, s->sigma, s->delta, s->w};
    return o;
}

static ss_response segment_response(const ss_segment *seg)
{
    ss_response r = {seg->p, seg->q};
    return r;
}

/* Bit speed v(tau) = phi + y'(tau) of a slip. */
static double slip_speed(const ss_solver *s, const ss_oscillator *o, ss_response d1, double tau)
{
    return s->sys.table_speed + ss_response_value(o, d1, tau);
}

/* Root of the monotonic bit speed in [lo, hi], sign*v(lo) > 0 >= sign*v(hi).
 * Returns the end of the final bracket at which sign*v <= 0. */
static double solve_bracket(const ss_solver *s, const ss_oscillator *o, ss_response d1, ss_response d2, int sign,
                            double lo, double hi)
{
    double tau = 0.5 * (lo + hi);
    for (int it = 0; it < SS_MAX_ITER; it++) {
        double g = sign * slip_speed(s, o, d1, tau);
        if (g > 0.0)
            lo = tau;
        else
            hi = tau;
        if (g == 0.0 || hi - lo <= 2.0 * DBL_EPSILON * fmax(hi, DBL_MIN))
            break;
        double dg = sign * ss_response_value(o, d2, tau);
        double next = (dg != 0.0) ? tau - g / dg : NAN;
        if (!(next > lo && next < hi))
            next = 0.5 * (lo + hi);
        if (next == tau)
            break;
        tau = next;
    }
    return hi;
}

/* When does this slip end? Returns SS_OK with *tau_end, SS_STEADY_SLIDING
 * when it never does, or SS_ERR_NUMERIC. */
static int slip_end(const ss_solver *s, const ss_segment *seg, double *tau_end, ss_error *err)
{
    ss_oscillator o = solver_oscillator(s);
    ss_response d1 = ss_response_derivative(&o, segment_response(seg));
    ss_response d2 = ss_response_derivative(&o, d1);
    const int sign = seg->phase; /* +1: v > 0 until the end; -1: v < 0 */
    const double phi = s->sys.table_speed;
    double a = 0.0, ga = sign * (phi + seg->xdot0); /* exact at tau = 0 */
    for (int k = 0; k < SS_MAX_BRACKETS; k++) {
        double e = ss_response_zero_after(&o, d2, a);
        if (isinf(e)) {
            /* Monotonic tail towards v = phi > 0. */
            if (sign > 0 || !(ga > 0.0))
                return SS_STEADY_SLIDING;
            double step = 1.0 / s->omega_n, b = a + step;
            int grow = 0;
            while (sign * slip_speed(s, &o, d1, b) > 0.0) {
                if (++grow > 2000)
                    return ss_error_set(err, SS_ERR_NUMERIC, "", "backward slip end not bracketed");
                a = b;
                step *= 2.0;
                b = a + step;
            }
            *tau_end = solve_bracket(s, &o, d1, d2, sign, a, b);
            return SS_OK;
        }
        double ge = sign * slip_speed(s, &o, d1, e);
        if (ga > 0.0 && ge <= 0.0) {
            *tau_end = solve_bracket(s, &o, d1, d2, sign, a, e);
            return SS_OK;
        }
        /* A true trough of a forward slip above zero: later troughs are
         * shallower, so the slip never ends. */
        if (sign > 0 && ga > 0.0 && ge < ga)
            return SS_STEADY_SLIDING;
        a = e;
        ga = ge;
    }
    return ss_error_set(err, SS_ERR_NUMERIC, "", "slip end not bracketed after %d extrema", SS_MAX_BRACKETS);
}

static void make_stick(ss_solver *s, double t0, double x0)
{
    ss_segment *seg = &s->next;
    double hold = ss_system_hold_torque(&s->sys, x0);
    seg->phase = SS_PHASE_STICK;
    seg->t0 = t0;
    seg->x0 = x0;
    seg->xdot0 = -s->sys.table_speed;
    seg->offset = seg->p = seg->q = 0.0;
    /* H = -K x + a grows at K phi while the bit holds (Eq. 9). */
    double wait = (s->sys.static_torque - hold) / (s->sys.stiffness * s->sys.table_speed);
    seg->t1 = t0 + fmax(wait, 0.0);
}

static int make_slip(ss_solver *s, int phase, double t0, double x0, double xdot0, ss_error *err)
{
    ss_segment *seg = &s->next;
    ss_oscillator o = solver_oscillator(s);
    seg->phase = phase;
    seg->t0 = t0;
    seg->x0 = x0;
    seg->xdot0 = xdot0;
    seg->offset = ss_system_slip_equilibrium(&s->sys, phase);
    ss_response r = ss_response_from_initial(&o, x0 - seg->offset, xdot0);
    seg->p = r.p;
    seg->q = r.q;
    double tau = 0.0;
    int st = slip_end(s, seg, &tau, err);
    if (st < 0)
        return st;
    seg->t1 = (st == SS_STEADY_SLIDING) ? INFINITY : t0 + tau;
    return SS_OK;
}

/* The bit is at rest at x (Eqs. 8-11): stick, or break away. */
static int decide_at_rest(ss_solver *s, double t, double x, ss_error *err)
{
    const ss_system *sys = &s->sys;
    const ss_damping_model *m = ss_system_model(sys);
    double phi = sys->table_speed, hold = ss_system_hold_torque(sys, x);
    /* Net torque on a bit at rest in slip dynamics, before friction:
     * -K x + c phi - b; equal to hold for the consistent models. */
    double drive = -sys->stiffness * x + (1.0 - m->slip_offset) * sys->damping * phi;
    if (hold > sys->static_torque)
        return make_slip(s, SS_PHASE_SLIP_FORWARD, t, x, -phi, err);
    if (hold < -sys->static_torque && drive + sys->kinetic_torque < 0.0)
        return make_slip(s, SS_PHASE_SLIP_BACKWARD, t, x, -phi, err);
    /* Within the static limit, or (paper's reading only) a backward
     * breakaway whose acceleration would point forwards: the bit holds. */
    make_stick(s, t, x);
    return SS_OK;
}

int ss_solver_init(ss_solver *s, const ss_system *sys, const ss_start *start, ss_error *err)
{
    int st = ss_system_check(sys, err);
    if (st)
        return st;
    s->sys = *sys;
    s->omega_n = ss_system_natural_frequency(sys);
    s->sigma = sys->damping / (2.0 * sys->inertia);
    ss_oscillator o = ss_oscillator_make(s->sigma, s->omega_n);
    s->regime = (int)o.regime;
    s->delta = o.delta;
    s->w = o.w;
    s->segments = 0;
    s->breakaways = 0;
    s->steady = 0;
    int kind = start ? start->kind : SS_START_PAPER;
    double phi = sys->table_speed;
    switch (kind) {
    case SS_START_PAPER:
        return make_slip(s, SS_PHASE_SLIP_FORWARD, 0.0, ss_system_breakaway_angle(sys), -phi, err);
    case SS_START_REST:
        return decide_at_rest(s, 0.0, 0.0, err);
    case SS_START_STATE:
        if (!isfinite(start->theta_rel))
            return ss_error_set(err, SS_ERR_INPUT, "start.theta_rel", "start.theta_rel = %g: must be finite (rad)",
                                start->theta_rel);
        if (!isfinite(start->bit_speed))
            return ss_error_set(err, SS_ERR_INPUT, "start.bit_speed", "start.bit_speed = %g: must be finite (rad/s)",
                                start->bit_speed);
        if (start->bit_speed > 0.0)
            return make_slip(s, SS_PHASE_SLIP_FORWARD, 0.0, start->theta_rel, start->bit_speed - phi, err);
        if (start->bit_speed < 0.0)
            return make_slip(s, SS_PHASE_SLIP_BACKWARD, 0.0, start->theta_rel, start->bit_speed - phi, err);
        return decide_at_rest(s, 0.0, start->theta_rel, err);
    default:
        return ss_error_set(err, SS_ERR_INPUT, "start", "start kind %d: must be paper, rest or state", kind);
    }
}

int ss_solver_step(ss_solver *s, ss_segment *seg, ss_error *err)
{
    if (s->steady) {
        *seg = s->next;
        return SS_STEADY_SLIDING;
    }
    *seg = s->next;
    s->segments++;
    if (isinf(seg->t1)) {
        s->steady = 1;
        return SS_STEADY_SLIDING;
    }
    if (seg->phase == SS_PHASE_STICK) {
        /* Stick ends exactly at the breakaway state (H = T_S). */
        s->breakaways++;
        return make_slip(s, SS_PHASE_SLIP_FORWARD, seg->t1, ss_system_breakaway_angle(&s->sys),
                         -s->sys.table_speed, err);
    }
    ss_oscillator o = solver_oscillator(s);
    double x1 = seg->offset + ss_response_value(&o, segment_response(seg), seg->t1 - seg->t0);
    return decide_at_rest(s, seg->t1, x1, err);
}

void ss_segment_sample(const ss_solver *s, const ss_segment *seg, double t, ss_sample *out)
{
    const ss_system *sys = &s->sys;
    double phi = sys->table_speed;
    out->t = t;
    out->phase = seg->phase;
    if (seg->phase == SS_PHASE_STICK) {
        out->theta_rel = (t == seg->t0) ? seg->x0 : seg->x0 - phi * (t - seg->t0);
        out->omega_rel = -phi;
        out->bit_speed = 0.0;
        out->friction_torque = ss_system_hold_torque(sys, out->theta_rel);
    } else {
        ss_oscillator o = solver_oscillator(s);
        ss_response r = segment_response(seg);
        double tau = t - seg->t0;
        if (t == seg->t0) {
            out->theta_rel = seg->x0;
            out->omega_rel = seg->xdot0;
        } else {
            out->theta_rel = seg->offset + ss_response_value(&o, r, tau);
            out->omega_rel = (t == seg->t1) ? -phi : ss_response_value(&o, ss_response_derivative(&o, r), tau);
        }
        out->bit_speed = out->omega_rel + phi;
        if (t == seg->t1)
            out->bit_speed = 0.0;
        out->friction_torque = seg->phase * sys->kinetic_torque;
    }
    out->drive_torque = ss_system_drive_torque(sys, out->theta_rel, out->omega_rel);
}

/* Extremes of c0 + f over [0, tau_end] (tau_end may be +INFINITY, where
 * f -> 0). Successive extrema of a free response shrink, so the ends and
 * the first zeros of f' are the only candidates (three, so that a zero at
 * tau = 0 lost to rounding cannot hide the second true extremum). */
static void response_extremes(const ss_oscillator *o, ss_response f, double c0, double tau_end, double *lo,
                              double *hi)
{
    ss_response df = ss_response_derivative(o, f);
    double v = c0 + ss_response_value(o, f, 0.0);
    *lo = *hi = v;
    double end = isinf(tau_end) ? c0 : c0 + ss_response_value(o, f, tau_end);
    *lo = fmin(*lo, end);
    *hi = fmax(*hi, end);
    double tau = 0.0;
    for (int k = 0; k < 3; k++) {
        tau = ss_response_zero_after(o, df, tau);
        if (!(tau < tau_end))
            break;
        v = c0 + ss_response_value(o, f, tau);
        *lo = fmin(*lo, v);
        *hi = fmax(*hi, v);
    }
}

void ss_segment_range_get(const ss_solver *s, const ss_segment *seg, ss_segment_range *r)
{
    const ss_system *sys = &s->sys;
    if (seg->phase == SS_PHASE_STICK) {
        ss_sample a, b;
        ss_segment_sample(s, seg, seg->t0, &a);
        ss_segment_sample(s, seg, seg->t1, &b);
        r->bit_speed_min = r->bit_speed_max = 0.0;
        r->theta_min = fmin(a.theta_rel, b.theta_rel);
        r->theta_max = fmax(a.theta_rel, b.theta_rel);
        r->torque_min = fmin(a.drive_torque, b.drive_torque);
        r->torque_max = fmax(a.drive_torque, b.drive_torque);
        return;
    }
    ss_oscillator o = solver_oscillator(s);
    ss_response y = segment_response(seg);
    ss_response d1 = ss_response_derivative(&o, y);
    double tau_end = seg->t1 - seg->t0;
    const ss_damping_model *m = ss_system_model(sys);
    response_extremes(&o, d1, sys->table_speed, tau_end, &r->bit_speed_min, &r->bit_speed_max);
    response_extremes(&o, y, seg->offset, tau_end, &r->theta_min, &r->theta_max);
    /* Drive torque -K (offset + y) - d c y'. */
    ss_response torque = ss_response_combine(-sys->stiffness, y, -m->drive_damper * sys->damping, d1);
    response_extremes(&o, torque, -sys->stiffness * seg->offset, tau_end, &r->torque_min, &r->torque_max);
}
