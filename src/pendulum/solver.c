/*
 * The exact event-driven solver (see include/stickslip/pendulum/solver.h).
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
#include "stickslip/pendulum/solver.h"

#include <float.h>
#include <math.h>

#include "core/error.h"
#include "pendulum/oscillator.h"
#include "pendulum/solver_note.h"
#include "pendulum/system_inline.h"

/* fmax and fmin as the C library gives them here (x86-64: maxsd/minsd,
 * the other operand when one is NaN), inline: as calls they cost more
 * than the comparison. */
static inline double max_of(double x, double y)
{
    return (x > y || isnan(y)) ? x : y;
}

static inline double min_of(double x, double y)
{
    return (x < y || isnan(y)) ? x : y;
}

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

/* The instant in [lo, hi] where v = phi + y' = 0, given sign * v(lo) = glo
 * > 0 >= ghi = sign * v(hi) and v monotonic in between: Halley steps (v, v'
 * and v'' come in closed form from one exponential and one sincos) from a
 * first guess (half-cosine inversion between two extrema, else regula
 * falsi), kept inside the shrinking bracket (bisection when a
 * step leaves it or stalls), until the step is a few ulps (tested before
 * the bracket: a converged step may round onto an end of it). */
static double solve_bracket(const ss_solver *s, const ss_oscillator *o, ss_response d1, int sign, double lo,
                            double glo, double hi, double ghi, int between_extrema)
{
    if (ghi == 0.0)
        return hi; /* a grazing touch at the extremum itself */
    double r = glo / (glo - ghi), tau;
    if (between_extrema) {
        /* Between two extrema v is close to half a cosine wave (exactly so
         * without damping): invert that for the first guess. */
        const double pi = 3.14159265358979323846;
        tau = lo + (hi - lo) * acos(1.0 - 2.0 * r) / pi;
    } else {
        tau = lo + (hi - lo) * r; /* regula falsi */
    }
    if (!(tau > lo && tau < hi))
        tau = 0.5 * (lo + hi);
    double dx = hi - lo, dxold = dx;
    for (int it = 0; it < SS_MAX_ITER; it++) {
        double d[3];
        ss_response_derivatives(o, d1, tau, d);
        double g = sign * (s->sys.table_speed + d[0]), g1 = sign * d[1], g2 = sign * d[2];
        if (g > 0.0)
            lo = tau;
        else
            hi = tau;
        if (g == 0.0 || hi - lo <= 2.0 * DBL_EPSILON * hi)
            return hi;
        double den = 2.0 * g1 * g1 - g * g2;
        double step = (den != 0.0) ? 2.0 * g * g1 / den : NAN;
        double next = tau - step;
        /* Converged first: a step below half an ulp of tau can round next
         * onto an end of the bracket, and testing "inside" first would then
         * bisect the whole remaining bracket for nothing. */
        if (fabs(step) <= 4.0 * DBL_EPSILON * fabs(tau))
            return next; /* converged to within a few ulps */
        /* Bisect when the step leaves the bracket or does not at least
         * halve the one before it (slow progress on a flat stretch). */
        if (!(next > lo && next < hi) || !(fabs(step) <= 0.5 * fabs(dxold))) {
            dxold = dx;
            dx = 0.5 * (hi - lo);
            next = lo + dx;
        } else {
            dxold = dx;
            dx = step;
        }
        tau = next;
    }
    return hi;
}

/* When does this slip end? Returns SS_OK with *tau_end, SS_STEADY_SLIDING
 * when it never does, or SS_ERR_NUMERIC. */
static int slip_end(const ss_solver *s, const ss_segment *seg, double *tau_end, ss_slip_note *note, ss_error *err)
{
    ss_oscillator o = solver_oscillator(s);
    ss_response d1 = ss_response_derivative(&o, segment_response(seg));
    ss_response d2 = ss_response_derivative(&o, d1);
    const int sign = seg->phase; /* +1: v > 0 until the end; -1: v < 0 */
    const double phi = s->sys.table_speed;
    double a = 0.0, ga = sign * (phi + seg->xdot0); /* exact at tau = 0 */
    double theta0 = ss_response_zero_phase(&o, d2); /* one phase for all the extrema */
    if (note) {
        /* For the range: the first extremum of x, the first zero of y'. It
         * does not depend on the end, and taken here, beside the search's
         * first extremum, the two chains of libm calls overlap. */
        double t = ss_response_zero_after(&o, d1, 0.0);
        note->angle.tau = t;
        note->angle.value = isinf(t) ? 0.0 : ss_response_value(&o, segment_response(seg), t);
    }
    double e_next = NAN, y1_next = 0.0; /* the extremum after e, when taken early */
    for (int k = 0; k < SS_MAX_BRACKETS; k++) {
        double e, y1;
        if (!isnan(e_next)) {
            e = e_next;
            y1 = y1_next;
            e_next = NAN;
        } else {
            e = ss_response_zero_after_phase(&o, d2, theta0, a); /* next extremum of v */
            y1 = isinf(e) ? 0.0 : ss_response_value(&o, d1, e);
            if (!(ga > 0.0) && !isinf(e)) {
                /* sign v(a) <= 0 (a slip from rest): (a, e] cannot hold the
                 * end, nor can the slip be found steady at e, so the walk
                 * goes on to the extremum after e whatever v(e) is. Taken
                 * now, the two evaluations overlap (same calls, same bits). */
                e_next = ss_response_zero_after_phase(&o, d2, theta0, e);
                y1_next = isinf(e_next) ? 0.0 : ss_response_value(&o, d1, e_next);
            }
        }
        double ge = isinf(e) ? sign * phi : sign * (s->sys.table_speed + y1); /* v -> phi at the end */
        if (k == 0 && note) {
            note->valid = 1;
            note->speed.tau = e;
            note->speed.value = y1;
        }
        if (ga > 0.0 && ge <= 0.0) {
            /* The end lies in (a, e]. A long or endless bracket (a monotonic
             * tail, or a barely underdamped swing) is first cut down by
             * doubling steps from a: v is monotonic there, nothing is missed. */
            double b = e, gb = ge, step = 1.0 / s->omega_n;
            int between_extrema = k > 0;
            while (!(b - a <= 8.0 * step)) {
                between_extrema = 0;
                double c = a + step, gc = sign * slip_speed(s, &o, d1, c);
                if (gc <= 0.0) {
                    b = c;
                    gb = gc;
                    break;
                }
                a = c;
                ga = gc;
                step *= 2.0;
            }
            *tau_end = solve_bracket(s, &o, d1, sign, a, ga, b, gb, between_extrema);
            return SS_OK;
        }
        if (isinf(e)) {
            if (sign > 0)
                return SS_STEADY_SLIDING; /* monotonic tail towards v = phi > 0 */
            break;
        }
        /* A true trough of a forward slip above zero: later troughs are no
         * deeper, so the slip never ends. Likewise once the oscillation left
         * cannot reach zero. */
        if (sign > 0 && ga > 0.0 && (ge <= ga || phi > ss_response_envelope(&o, d1, e)))
            return SS_STEADY_SLIDING;
        a = e;
        ga = ge;
    }
    return ss_error_set(err, SS_ERR_NUMERIC, "", "%s slip end not bracketed", sign > 0 ? "forward" : "backward");
}

static void make_stick(ss_solver *s, double t0, double x0)
{
    ss_segment *seg = &s->next;
    double hold = ss_sys_hold_torque(&s->sys, x0);
    seg->phase = SS_PHASE_STICK;
    seg->t0 = t0;
    seg->x0 = x0;
    seg->xdot0 = -s->sys.table_speed;
    seg->offset = seg->p = seg->q = 0.0;
    /* H = -K x + a grows at K phi while the bit holds (Eq. 9). */
    double wait = (s->sys.static_torque - hold) / (s->sys.stiffness * s->sys.table_speed);
    seg->t1 = t0 + max_of(wait, 0.0);
    seg->x1 = ss_sys_breakaway_angle(&s->sys);
}

/* Prepares a slip from (x0, x0'); its end is found when it is stepped to,
 * so that a run stopping at a breakaway never solves the slip after it. */
static void make_slip(ss_solver *s, int phase, double t0, double x0, double xdot0)
{
    ss_segment *seg = &s->next;
    ss_oscillator o = solver_oscillator(s);
    seg->phase = phase;
    seg->t0 = t0;
    seg->t1 = seg->x1 = NAN;
    seg->x0 = x0;
    seg->xdot0 = xdot0;
    seg->offset = ss_sys_slip_equilibrium(&s->sys, phase);
    ss_response r = ss_response_from_initial(&o, x0 - seg->offset, xdot0);
    seg->p = r.p;
    seg->q = r.q;
}

static int resolve_slip_end(ss_solver *s, ss_segment *seg, ss_slip_note *note, ss_error *err)
{
    double tau = 0.0;
    int st = slip_end(s, seg, &tau, note, err);
    if (st < 0)
        return st;
    if (st == SS_STEADY_SLIDING) {
        seg->t1 = INFINITY;
    } else {
        ss_oscillator o = solver_oscillator(s);
        seg->t1 = seg->t0 + tau;
        seg->x1 = seg->offset + ss_response_value(&o, segment_response(seg), tau);
    }
    return SS_OK;
}

/* The bit is at rest at x (Eqs. 8-11): stick, or break away. */
static void decide_at_rest(ss_solver *s, double t, double x, double x_error_scale)
{
    const ss_system *sys = &s->sys;
    const ss_damping_model *m = ss_sys_model(sys);
    double phi = sys->table_speed, hold = ss_sys_hold_torque(sys, x);
    /* Net torque on a bit at rest in slip dynamics, before friction:
     * -K x + c phi - b; equal to hold for the consistent models. */
    double drive = -sys->stiffness * x + (1.0 - m->slip_offset) * sys->damping * phi;
    /* H is known to a few ulps of the largest term it was computed from
     * (x_error_scale bounds the terms of x); a difference below that cannot
     * be told from equality, and Eq. 9 holds the bit at equality. */
    double tol = 32.0 * DBL_EPSILON *
                 (sys->stiffness * (fabs(x) + x_error_scale) + sys->damping * phi + sys->static_torque +
                  sys->kinetic_torque);
    if (hold > sys->static_torque + tol)
        make_slip(s, SS_PHASE_SLIP_FORWARD, t, x, -phi);
    else if (hold < -sys->static_torque - tol && drive + sys->kinetic_torque < -tol)
        make_slip(s, SS_PHASE_SLIP_BACKWARD, t, x, -phi);
    else
        /* Within the static limit, or (paper's reading only) a backward
         * breakaway whose acceleration would point forwards: the bit holds. */
        make_stick(s, t, x);
}

int ss_solver_init(ss_solver *s, const ss_system *sys, const ss_start *start, ss_error *err)
{
    int st = ss_system_check(sys, err);
    if (st)
        return st;
    s->sys = *sys;
    s->omega_n = ss_sys_natural_frequency(sys);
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
        make_slip(s, SS_PHASE_SLIP_FORWARD, 0.0, ss_sys_breakaway_angle(sys), -phi);
        return SS_OK;
    case SS_START_REST:
        decide_at_rest(s, 0.0, 0.0, 0.0);
        return SS_OK;
    case SS_START_STATE:
        if (!isfinite(start->theta_rel))
            return ss_error_set(err, SS_ERR_INPUT, "start.theta_rel", "start.theta_rel = %g: must be finite (rad)",
                                start->theta_rel);
        if (!isfinite(start->bit_speed))
            return ss_error_set(err, SS_ERR_INPUT, "start.bit_speed", "start.bit_speed = %g: must be finite (rad/s)",
                                start->bit_speed);
        if (start->bit_speed > 0.0)
            make_slip(s, SS_PHASE_SLIP_FORWARD, 0.0, start->theta_rel, start->bit_speed - phi);
        else if (start->bit_speed < 0.0)
            make_slip(s, SS_PHASE_SLIP_BACKWARD, 0.0, start->theta_rel, start->bit_speed - phi);
        else
            decide_at_rest(s, 0.0, start->theta_rel, 0.0);
        return SS_OK;
    default:
        return ss_error_set(err, SS_ERR_INPUT, "start", "start kind %d: must be paper, rest or state", kind);
    }
}

int ss_solver_step(ss_solver *s, ss_segment *seg, ss_error *err)
{
    return ss_solver_step_noted(s, seg, NULL, err);
}

int ss_solver_step_noted(ss_solver *s, ss_segment *seg, ss_slip_note *note, ss_error *err)
{
    if (note)
        note->valid = 0;
    if (s->next.phase != SS_PHASE_STICK && isnan(s->next.t1)) {
        int st = resolve_slip_end(s, &s->next, note, err);
        if (st)
            return st;
    }
    *seg = s->next;
    if (s->steady)
        return SS_STEADY_SLIDING;
    s->segments++;
    if (isinf(seg->t1)) {
        s->steady = 1;
        return SS_STEADY_SLIDING;
    }
    if (seg->phase == SS_PHASE_STICK) {
        /* Stick ends exactly at the breakaway state (H = T_S). */
        s->breakaways++;
        make_slip(s, SS_PHASE_SLIP_FORWARD, seg->t1, ss_sys_breakaway_angle(&s->sys), -s->sys.table_speed);
    } else {
        /* x1 = offset + exp(-sigma tau) (p C + q S): its rounding scales
         * with the size of those terms (|S| <= min(tau, 1/w)). */
        double tau = seg->t1 - seg->t0;
        double scale = fabs(seg->offset) + fabs(seg->p) + fabs(seg->q) * min_of(tau, 1.0 / s->w);
        decide_at_rest(s, seg->t1, seg->x1, scale);
    }
    return SS_OK;
}

void ss_segment_sample(const ss_solver *s, const ss_segment *seg, double t, ss_sample *out)
{
    const ss_system *sys = &s->sys;
    double phi = sys->table_speed;
    out->t = t;
    out->phase = seg->phase;
    if (seg->phase == SS_PHASE_STICK) {
        out->theta_rel = (t == seg->t0) ? seg->x0 : (t == seg->t1) ? seg->x1 : seg->x0 - phi * (t - seg->t0);
        out->omega_rel = -phi;
        out->bit_speed = 0.0;
        out->friction_torque = ss_sys_hold_torque(sys, out->theta_rel);
    } else {
        ss_oscillator o = solver_oscillator(s);
        ss_response r = segment_response(seg);
        double tau = t - seg->t0;
        if (t == seg->t0) {
            out->theta_rel = seg->x0;
            out->omega_rel = seg->xdot0;
        } else if (t == seg->t1) {
            out->theta_rel = seg->x1;
            out->omega_rel = -phi;
        } else {
            out->theta_rel = seg->offset + ss_response_value(&o, r, tau);
            out->omega_rel = ss_response_value(&o, ss_response_derivative(&o, r), tau);
        }
        out->bit_speed = out->omega_rel + phi;
        out->friction_torque = seg->phase * sys->kinetic_torque;
    }
    out->drive_torque = ss_sys_drive_torque(sys, out->theta_rel, out->omega_rel);
}

/* Extremes of c0 + f over [0, tau_end] (tau_end may be +INFINITY, where
 * f -> 0), given its values at both ends. Successive extrema of a free
 * response shrink, so the ends and the first zeros of f' are the only
 * candidates (three, so that a zero at tau = 0 lost to rounding cannot hide
 * the second true extremum). */
static void response_extremes(const ss_oscillator *o, ss_response f, double c0, double tau_end, double at_start,
                              double at_end, const ss_first_extremum *first, double *lo, double *hi)
{
    double v[3];
    int n = first ? ss_response_values_from_zero(o, first->tau, first->value, tau_end, 3, v)
                  : ss_response_values_at_zeros(o, ss_response_derivative(o, f), f, tau_end, 3, v);
    *lo = min_of(at_start, at_end);
    *hi = max_of(at_start, at_end);
    for (int k = 0; k < n; k++) {
        *lo = min_of(*lo, c0 + v[k]);
        *hi = max_of(*hi, c0 + v[k]);
    }
}

void ss_segment_range_get(const ss_solver *s, const ss_segment *seg, ss_segment_range *r)
{
    ss_segment_range_noted(s, seg, NULL, r);
}

void ss_segment_range_noted(const ss_solver *s, const ss_segment *seg, const ss_slip_note *note,
                            ss_segment_range *r)
{
    const ss_system *sys = &s->sys;
    ss_sample a, b;
    int endless = isinf(seg->t1);
    ss_segment_sample(s, seg, seg->t0, &a);
    if (endless) {
        /* Steady sliding: the limits of the decaying motion. */
        b.theta_rel = seg->offset;
        b.omega_rel = 0.0;
        b.bit_speed = sys->table_speed;
        b.drive_torque = ss_sys_drive_torque(sys, seg->offset, 0.0);
    } else {
        ss_segment_sample(s, seg, seg->t1, &b);
    }
    r->bit_speed_min = min_of(a.bit_speed, b.bit_speed);
    r->bit_speed_max = max_of(a.bit_speed, b.bit_speed);
    r->theta_min = min_of(a.theta_rel, b.theta_rel);
    r->theta_max = max_of(a.theta_rel, b.theta_rel);
    r->torque_min = min_of(a.drive_torque, b.drive_torque);
    r->torque_max = max_of(a.drive_torque, b.drive_torque);
    if (seg->phase == SS_PHASE_STICK)
        return; /* linear in time: the ends are the extremes */
    ss_oscillator o = solver_oscillator(s);
    ss_response y = segment_response(seg);
    ss_response d1 = ss_response_derivative(&o, y);
    double tau_end = seg->t1 - seg->t0;
    const ss_damping_model *m = ss_sys_model(sys);
    /* the bit speed's extrema are the zeros of y'', x's those of y'; the
     * first of each noted when the slip's end was solved */
    int noted = note && note->valid;
    response_extremes(&o, d1, sys->table_speed, tau_end, a.bit_speed, b.bit_speed, noted ? &note->speed : NULL,
                      &r->bit_speed_min, &r->bit_speed_max);
    response_extremes(&o, y, seg->offset, tau_end, a.theta_rel, b.theta_rel, noted ? &note->angle : NULL,
                      &r->theta_min, &r->theta_max);
    if (m->drive_damper == 0.0) {
        /* Drive torque -K x: its extremes are those of x. */
        r->torque_min = -sys->stiffness * r->theta_max;
        r->torque_max = -sys->stiffness * r->theta_min;
        return;
    }
    /* Drive torque -K (offset + y) - d c y'. */
    ss_response torque = ss_response_combine(-sys->stiffness, y, -m->drive_damper * sys->damping, d1);
    response_extremes(&o, torque, -sys->stiffness * seg->offset, tau_end, a.drive_torque, b.drive_torque, NULL,
                      &r->torque_min, &r->torque_max);
}
