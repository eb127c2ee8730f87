/*
 * The distributed string's top drive where its motor's equation is not
 * linear (dstring_impl.h, docs/control.md section 3): a PI or ZTorque
 * drive under a power limit, whose motor at the limit gives
 * +-L(w0) = +-min(T_lim, P / |w0|), and a speed drive with a torque or
 * power limit, which holds its speed with the torque that takes,
 * J Omega' + b + (Z + d) Omega, until that reaches +-L, and is then a free
 * inertia at +-L until w0 meets its set speed again (the lumped string's
 * rules: cv_limit, cv_pi_drift, cv_speed_torque in src/chain/chain_cvode.c).
 *
 * A speed drive on its speed is exact: w0 = Omega(t) (linear between the
 * profile's points), the torque linear in time over a piece of the step
 * (the wave b from below is), and the event side T - L(Omega(s)) the
 * maximum of a linear function and, on a stretch where Omega keeps its
 * sign, a concave one (P / |Omega| is convex there): its first root is the
 * linear one's or the concave one's, found by a golden-section search for
 * the maximum and bisection before it, both to rounding.
 *
 * Everything else (the PI free or at the limit, the speed drive at its
 * limit) is the ODE of the drive's state (speed, integral, ZTorque's
 * filters) with the angle, the motor's work and the damper's dissipation
 * as quadratures, integrated by the Dormand-Prince 5(4) pair with local
 * extrapolation, its error per substep held below 1e-12 relative (1e-13 of
 * the state's scale absolute) on the state: the drive's time scales (J/Z,
 * J/kp, the filters) are long against the string's step, so a step takes a
 * few substeps and the error per step is at rounding level. An event is a
 * sign change of its function F at a substep's end; its time is then found
 * by bisection on (a, b] where each trial point u is reached by one fresh
 * Dormand-Prince step from a (of length u - a < b - a, so no less accurate
 * than the accepted one) to 4 ulps of the step: the event is where the
 * 5th-order solution crosses, and the state there is that solution's. A
 * sign change inside one substep that returns before its end (a graze
 * shorter than a substep) is not seen; the substeps are at most a quarter
 * of the string's step.
 */
#include <float.h>
#include <math.h>
#include <string.h>

#include "distributed/dstring_impl.h"

/* Switches of the limit in one step beyond which the step is refused. */
#define LIMIT_MAX_EVENTS 16
/* The ODE's state: w0, z, x_l, x_h, then the angle, work and damper's quadratures. */
#define NY 7
#define RTOL 1e-12

double ss_dstring_drive_limit_at(const ss_drive_map *m, double w, double *slope)
{
    return ss_drive_limit_at(m->limit, m->power, w, slope);
}

/* One piece's inputs: the wave b = b0 + b1 u and the set point
 * set0 + slope u over u in [0, d]. */
typedef struct nl_piece {
    const ss_drive_map *m;
    int sat;
    double b0, b1, set0, slope;
} nl_piece;

static int is_pi(const ss_drive_map *m)
{
    return m->mode == SS_DRIVE_PI || m->mode == SS_DRIVE_ZTORQUE;
}

/* The motor torque, the derivative dy and (if wanted) the PI's output at (u, y). */
static double nl_rhs(const nl_piece *p, double u, const double *y, double *dy)
{
    const ss_drive_map *m = p->m;
    double b = p->b0 + p->b1 * u, set = p->set0 + p->slope * u, w = y[0];
    double ref = set - m->gain * (y[2] - y[3]), T, dl = 0.0;
    memset(dy, 0, NY * sizeof *dy);
    if (m->dim == 4) {
        dy[2] = m->w_low * (b + m->resistance * w - y[2]);
        dy[3] = m->w_high * (y[2] - y[3]);
    }
    if (p->sat)
        T = (double)p->sat * ss_dstring_drive_limit_at(m, w, &dl);
    else if (is_pi(m))
        T = m->kp * (ref - w) + m->ki * y[1];
    else
        T = 0.0; /* (a speed drive on its speed has no ODE) */
    dy[0] = (T - b - m->resistance * w) / m->inertia;
    if (is_pi(m)) {
        if (!p->sat)
            dy[1] = ref - w;
        else if (m->ki > 0.0) /* the integral keeps the output on the moving limit */
            dy[1] = ((double)p->sat * dl * dy[0] - m->kp * (p->slope - m->gain * (dy[2] - dy[3]) - dy[0])) / m->ki;
    }
    dy[4] = w;
    dy[5] = T * w;
    dy[6] = m->damping * w * w;
    return T;
}

/* The event function at (u, y): > 0 past the event. Free PI: |output| -
 * L(w0); at the limit, the PI's own drift against the limit's motion turned
 * inwards (ki > 0), or the output back inside (a P drive); a speed drive at
 * its limit: w0 back on its set speed from the side it fell behind on. */
static double nl_event(const nl_piece *p, double u, const double *y)
{
    const ss_drive_map *m = p->m;
    double set = p->set0 + p->slope * u, w = y[0], dy[NY], dl;
    double L = ss_dstring_drive_limit_at(m, w, &dl);
    if (!is_pi(m))
        return (double)p->sat * (w - set);
    double ref = set - m->gain * (y[2] - y[3]);
    if (!p->sat)
        return fabs(m->kp * (ref - w) + m->ki * y[1]) - L;
    if (m->ki == 0.0)
        return L - (double)p->sat * m->kp * (ref - w);
    nl_rhs(p, u, y, dy);
    double drift = m->ki * (ref - w) - m->kp * (dy[0] - (p->slope - m->gain * (dy[2] - dy[3]))) -
                   (double)p->sat * dl * dy[0];
    return -(double)p->sat * drift;
}

/* One Dormand-Prince step of length dt from (u, y): y1 (5th order), and the
 * scaled error norm of the state (its first dim components). */
static double dopri_step(const nl_piece *p, double u, const double *y, double dt, double *y1, const double *atol)
{
    static const double a21 = 1.0 / 5.0, a31 = 3.0 / 40.0, a32 = 9.0 / 40.0, a41 = 44.0 / 45.0, a42 = -56.0 / 15.0,
                        a43 = 32.0 / 9.0, a51 = 19372.0 / 6561.0, a52 = -25360.0 / 2187.0, a53 = 64448.0 / 6561.0,
                        a54 = -212.0 / 729.0, a61 = 9017.0 / 3168.0, a62 = -355.0 / 33.0, a63 = 46732.0 / 5247.0,
                        a64 = 49.0 / 176.0, a65 = -5103.0 / 18656.0, b1 = 35.0 / 384.0, b3 = 500.0 / 1113.0,
                        b4 = 125.0 / 192.0, b5 = -2187.0 / 6784.0, b6 = 11.0 / 84.0, e1 = 71.0 / 57600.0,
                        e3 = -71.0 / 16695.0, e4 = 71.0 / 1920.0, e5 = -17253.0 / 339200.0, e6 = 22.0 / 525.0,
                        e7 = -1.0 / 40.0;
    double k[7][NY], t[NY];
    nl_rhs(p, u, y, k[0]);
    for (int i = 0; i < NY; i++)
        t[i] = y[i] + dt * a21 * k[0][i];
    nl_rhs(p, u + 0.2 * dt, t, k[1]);
    for (int i = 0; i < NY; i++)
        t[i] = y[i] + dt * (a31 * k[0][i] + a32 * k[1][i]);
    nl_rhs(p, u + 0.3 * dt, t, k[2]);
    for (int i = 0; i < NY; i++)
        t[i] = y[i] + dt * (a41 * k[0][i] + a42 * k[1][i] + a43 * k[2][i]);
    nl_rhs(p, u + 0.8 * dt, t, k[3]);
    for (int i = 0; i < NY; i++)
        t[i] = y[i] + dt * (a51 * k[0][i] + a52 * k[1][i] + a53 * k[2][i] + a54 * k[3][i]);
    nl_rhs(p, u + dt * 8.0 / 9.0, t, k[4]);
    for (int i = 0; i < NY; i++)
        t[i] = y[i] + dt * (a61 * k[0][i] + a62 * k[1][i] + a63 * k[2][i] + a64 * k[3][i] + a65 * k[4][i]);
    nl_rhs(p, u + dt, t, k[5]);
    for (int i = 0; i < NY; i++)
        y1[i] = y[i] + dt * (b1 * k[0][i] + b3 * k[2][i] + b4 * k[3][i] + b5 * k[4][i] + b6 * k[5][i]);
    nl_rhs(p, u + dt, y1, k[6]);
    double err = 0.0;
    for (int i = 0; i < 4; i++) {
        if (!(atol[i] > 0.0))
            continue;
        double e = dt * (e1 * k[0][i] + e3 * k[2][i] + e4 * k[3][i] + e5 * k[4][i] + e6 * k[5][i] + e7 * k[6][i]);
        double sc = atol[i] + RTOL * fmax(fabs(y[i]), fabs(y1[i]));
        err = fmax(err, fabs(e) / sc);
    }
    return err;
}

/* Integrates the piece from (0, y) towards d, stopping at the first event
 * (*used = its time, *hit = 1) or at d. SS_OK or SS_ERR_NUMERIC. */
static int nl_integrate(const nl_piece *p, double d, double h, double *y, double *used, int *hit)
{
    const ss_drive_map *m = p->m;
    double atol[4] = {0}, shift;
    double scale_w = fabs(y[0]) + fabs(p->set0) + fabs(p->slope) * d + 1e-9;
    atol[0] = 1e-13 * scale_w;
    double torque = fabs(p->b0) + fabs(p->b1) * d + m->resistance * scale_w + m->limit +
                    (m->power > 0.0 ? m->power / scale_w : 0.0) + m->kp * scale_w;
    if (is_pi(m) && m->ki > 0.0)
        atol[1] = 1e-13 * (fabs(y[1]) + torque / m->ki);
    if (m->dim == 4)
        atol[2] = atol[3] = 1e-13 * torque;
    *hit = 0;
    /* a start on the threshold by rounding: the threshold moves with it */
    shift = fmax(nl_event(p, 0.0, y), 0.0);
    double u = 0.0, dt = fmin(d, 0.25 * h);
    for (int n = 0; u < d; n++) {
        if (n > 100000)
            return SS_ERR_NUMERIC;
        if (dt > d - u)
            dt = d - u;
        double y1[NY];
        double err = dopri_step(p, u, y, dt, y1, atol);
        if (!isfinite(err))
            return SS_ERR_NUMERIC;
        if (err > 1.0) {
            dt *= fmax(0.2, 0.9 * pow(err, -0.2));
            if (!(dt > 4.0 * DBL_EPSILON * d))
                return SS_ERR_NUMERIC;
            continue;
        }
        double un = (dt >= d - u) ? d : u + dt;
        if (nl_event(p, un, y1) - shift > 0.0) {
            /* bisection on (u, un]: each trial by one step from (u, y) */
            double lo = u, hi = un, yh[NY];
            memcpy(yh, y1, sizeof yh);
            for (int it = 0; it < 200 && hi - lo > 4.0 * DBL_EPSILON * d; it++) {
                double mid = 0.5 * (lo + hi), ym[NY];
                dopri_step(p, u, y, mid - u, ym, atol);
                if (nl_event(p, mid, ym) - shift > 0.0) {
                    hi = mid;
                    memcpy(yh, ym, sizeof yh);
                } else {
                    lo = mid;
                }
            }
            memcpy(y, yh, NY * sizeof *y);
            *used = hi;
            *hit = 1;
            return SS_OK;
        }
        memcpy(y, y1, NY * sizeof *y);
        u = un;
        double grow = err > 0.0 ? 0.9 * pow(err, -0.2) : 5.0;
        dt = fmin(dt * fmin(5.0, fmax(0.2, grow)), 0.25 * h);
    }
    *used = d;
    return SS_OK;
}

/* ---- a speed drive on its speed ---- */

/* The first u in (0, d] where the concave g (g(0) <= 0) is > 0, or -1. */
static double concave_root(double (*g)(const void *, double), const void *c, double lo, double hi)
{
    const double r = 0.6180339887498949;
    double a = lo, b = hi;
    double x1 = b - r * (b - a), x2 = a + r * (b - a), g1 = g(c, x1), g2 = g(c, x2);
    for (int it = 0; it < 200 && b - a > 4.0 * DBL_EPSILON * fmax(hi, 1e-300); it++) {
        if (g1 < g2) {
            a = x1;
            x1 = x2;
            g1 = g2;
            x2 = a + r * (b - a);
            g2 = g(c, x2);
        } else {
            b = x2;
            x2 = x1;
            g2 = g1;
            x1 = b - r * (b - a);
            g1 = g(c, x1);
        }
    }
    double top = 0.5 * (a + b);
    if (g(c, hi) > 0.0 && g(c, hi) >= g(c, top))
        top = hi;
    if (!(g(c, top) > 0.0))
        return -1.0;
    double l = lo, u = top;
    for (int it = 0; it < 200 && u - l > 4.0 * DBL_EPSILON * fmax(hi, 1e-300); it++) {
        double mid = 0.5 * (l + u);
        if (g(c, mid) > 0.0)
            u = mid;
        else
            l = mid;
    }
    return u;
}

/* side T(u) - P / |Omega(u)|, T = r0 + r1 u the torque that holds the speed */
typedef struct hold_fn {
    double r0, r1, w0, w1, power;
    int side;
} hold_fn;

static double hold_power(const void *c, double u)
{
    const hold_fn *f = c;
    return f->side * (f->r0 + f->r1 * u) - f->power / fmax(fabs(f->w0 + f->w1 * u), 1e-300);
}

/* The first u in (0, d] where the torque that holds the speed, r0 + r1 u,
 * reaches +-L(Omega(u)) outwards (*side), or -1. */
static double hold_event(const ss_drive_map *m, double r0, double r1, double w0, double w1, double d, int *side)
{
    double best = -1.0;
    for (int sd = 1; sd >= -1; sd -= 2) {
        double f0 = sd * r0, f1 = sd * r1, first = -1.0;
        if (m->limit > 0.0) { /* side T - T_lim, linear */
            if (f0 > m->limit) {
                first = 0.0; /* beyond it at the start (b jumped, a knot) */
            } else if (f1 > 0.0) {
                double u = (m->limit - f0) / f1;
                if (u > 0.0 && u <= d)
                    first = u;
            }
        }
        if (m->power > 0.0) {
            /* split at Omega = 0 (P / |Omega| infinite there): concave on each stretch */
            double cut = (w1 != 0.0) ? -w0 / w1 : -1.0, ends[3] = {0.0, d, d};
            int np = 1;
            if (cut > 0.0 && cut < d) {
                ends[1] = cut;
                np = 2;
            }
            hold_fn f = {r0, r1, w0, w1, m->power, sd};
            for (int k = 0; k < np; k++) {
                double a = ends[k], b = ends[k + 1], r;
                if (hold_power(&f, a) > 0.0 && a == 0.0)
                    r = 0.0;
                else
                    r = concave_root(hold_power, &f, a, b);
                if (r >= 0.0) {
                    if (first < 0.0 || r < first)
                        first = r;
                    break;
                }
            }
        }
        if (first >= 0.0 && (best < 0.0 || first < best)) {
            best = first;
            *side = sd;
        }
    }
    return best;
}

/* The torque that holds the speed w at slope ws with the wave b. */
static double hold_torque(const ss_drive_map *m, double w, double ws, double b)
{
    return m->inertia * ws + b + m->resistance * w;
}

double ss_dstring_drive_limit_motor(const ss_drive_map *m, const ss_drive_state *x, double t, double b)
{
    if (x->sat)
        return (double)x->sat * ss_dstring_drive_limit_at(m, x->w, NULL);
    double slope, set = ss_dstring_set_point(m, t, &slope);
    if (!is_pi(m))
        return hold_torque(m, x->w, slope, b);
    return m->kp * (set - m->gain * (x->xl - x->xh) - x->w) + m->ki * x->z;
}

void ss_dstring_drive_limit_start(const ss_drive_map *m, ss_drive_state *x)
{
    /* a speed drive starts on its speed (the string at rest: b = 0) */
    double slope, set = ss_dstring_set_point(m, 0.0, &slope), T = hold_torque(m, set, slope, 0.0);
    x->w = set;
    double L = ss_dstring_drive_limit_at(m, set, NULL);
    if (fabs(T) > L)
        x->sat = T > 0.0 ? 1 : -1;
}

int ss_dstring_drive_limit_advance(const ss_drive_map *m, ss_drive_state *x, double t0, double b0, double b1,
                                   ss_drive_out *out)
{
    memset(out, 0, sizeof *out);
    const double h = m->h, b_slope = (b1 - b0) / h;
    const ss_speed_profile *p = m->profile;
    const int pi = is_pi(m);
    double s = 0.0, set = m->set_point, slope = 0.0;
    if (p) {
        ss_dstring_profile_cursor(p, x, t0);
        set = ss_dstring_profile_piece(p, x->knot, t0, &slope);
    }
    double y[NY] = {x->w, x->z, x->xl, x->xh, 0.0, 0.0, 0.0};
    while (s < h) {
        double end = h;
        int at_knot = 0;
        if (p && x->knot + 1 < p->n) {
            double k = p->t[x->knot + 1] - t0;
            if (k < h) {
                end = k > s ? k : s;
                at_knot = 1;
            }
        }
        double d = end - s, ba = b0 + b_slope * s, used = d;
        int next_sat = x->sat;
        if (d > 0.0 && !pi && !x->sat) {
            /* on its speed: exact */
            double r0 = hold_torque(m, set, slope, ba), r1 = b_slope + m->resistance * slope;
            int side = 0;
            double e = hold_event(m, r0, r1, set, slope, d, &side);
            if (e >= 0.0) {
                used = e;
                next_sat = side;
            }
            double u = used;
            y[4] += u * (set + 0.5 * slope * u);
            y[5] += r0 * set * u + 0.5 * (r0 * slope + r1 * set) * u * u + r1 * slope * u * u * u / 3.0;
            y[6] += m->damping * (set * set * u + set * slope * u * u + slope * slope * u * u * u / 3.0);
            y[0] = set + slope * u;
        } else if (d > 0.0) {
            nl_piece P = {m, x->sat, ba, b_slope, set, slope};
            if (x->sat && pi && nl_event(&P, 0.0, y) > 1e-12 * (fabs(set) * m->kp + m->limit + fabs(ba) + 1.0) *
                                                           (m->ki > 0.0 ? m->ki + 1.0 : 1.0)) {
                used = 0.0; /* the drift already turned inwards (b jumped, a knot) */
                next_sat = 0;
            } else {
                int hit;
                if (nl_integrate(&P, d, h, y, &used, &hit))
                    return SS_ERR_NUMERIC;
                if (hit) {
                    double output = m->kp * (set + slope * used - m->gain * (y[2] - y[3]) - y[0]) + m->ki * y[1];
                    next_sat = x->sat ? 0 : output > 0.0 ? 1 : -1;
                }
            }
            if (pi && x->sat && m->ki > 0.0) /* the integral holds the output on the limit */
                y[1] = ((double)x->sat * ss_dstring_drive_limit_at(m, y[0], NULL) -
                        m->kp * (set + slope * used - m->gain * (y[2] - y[3]) - y[0])) /
                       m->ki;
        }
        double set_end = set + slope * used;
        if (used < d || next_sat != x->sat) {
            if (++out->events > LIMIT_MAX_EVENTS)
                return SS_ERR_NUMERIC;
            if (!pi && x->sat && !next_sat) {
                /* back on its speed: held there, unless that takes more than the limit */
                y[0] = set_end;
                double T = hold_torque(m, set_end, slope, b0 + b_slope * (s + used));
                if ((double)x->sat * T > ss_dstring_drive_limit_at(m, set_end, NULL))
                    next_sat = x->sat;
            }
            if (pi && next_sat && m->ki > 0.0) /* entering: the output exactly on the limit */
                y[1] = ((double)next_sat * ss_dstring_drive_limit_at(m, y[0], NULL) -
                        m->kp * (set_end - m->gain * (y[2] - y[3]) - y[0])) /
                       m->ki;
            x->sat = next_sat;
            s = used < d ? s + used : end;
            set = set_end;
            if (used < d)
                continue;
        } else {
            s = end;
            set = set_end;
        }
        if (at_knot && s >= end) {
            x->knot++;
            set = ss_dstring_profile_piece(p, x->knot, p->t[x->knot], &slope);
            if (!pi && !x->sat)
                y[0] = set; /* a step of the set speed: held at its new value */
        }
    }
    x->w = y[0];
    x->z = y[1];
    x->xl = y[2];
    x->xh = y[3];
    out->angle = y[4];
    out->work = y[5];
    out->damper = y[6];
    out->motor = ss_dstring_drive_limit_motor(m, x, t0 + h, b1);
    return SS_OK;
}
