/*
 * The bit of the distributed string over one step (dstring_impl.h; the top
 * drive is src/distributed/dstring_drive.c). The bit's inertia with
 * Coulomb friction is piecewise linear: in slip its speed is
 *   w(u) = w_s e^{-x} + F0 (1 - e^{-x}) + (A1/Z) u g(x),  x = Z u / J,
 * with F0 = (a(s) - sigma Fk)/Z, A1 the slope of the arriving wave (Z here
 * the impedance and the bit's damper together) and
 * g(x) = 1 - (1 - e^{-x})/x, written so that nothing cancels when x is
 * small; the end of a slip is the first root of w inside the step, found
 * by Newton's method inside a bracket that the convexity of w gives. A
 * speed-dependent law's slip is integrated by Runge-Kutta substeps; LuGre's
 * bit and bristle state (no locked stick) by the implicit midpoint rule
 * with Newton (ss_dstring_bit_memory, docs/distributed.md section 3).
 */
#include <float.h>
#include <math.h>

#include "distributed/dstring_impl.h"

/* 1/m! for m = 1 .. 25 */
static const double inv_factorial[25] = {
    1, 0.5, 0.16666666666666666, 0.041666666666666664, 0.0083333333333333332, 0.0013888888888888889,
    0.00019841269841269841, 2.4801587301587302e-05, 2.7557319223985893e-06, 2.7557319223985888e-07,
    2.505210838544172e-08, 2.08767569878681e-09, 1.6059043836821613e-10, 1.1470745597729725e-11,
    7.6471637318198164e-13, 4.7794773323873853e-14, 2.8114572543455206e-15, 1.5619206968586225e-16,
    8.2206352466243295e-18, 4.1103176233121648e-19, 1.9572941063391263e-20, 8.8967913924505741e-22,
    3.8681701706306841e-23, 1.6117375710961184e-24, 6.4469502843844736e-26,
};

/* The functions of x = lambda u a slip is made of: e^{-x}, 1 - e^{-x},
 * (1 - e^{-x})/x, g(x) = 1 - (1 - e^{-x})/x and
 * k(x) = 1/2 - 1/x + (1 - e^{-x})/x^2 (the angle's). Below x = 1 g and k
 * come from their series (alternating, 22 terms: exact to rounding),
 *   g = sum_{n>=1} (-1)^(n+1) x^n/(n+1)!,  k = sum_{n>=1} (-1)^(n+1) x^n/(n+2)!,
 * because the closed forms lose digits to cancellation there; above it at
 * most one digit cancels. */
typedef struct slip_basis {
    double decay, e1, e1x, g, k;
} slip_basis;

static slip_basis basis_at(double x)
{
    slip_basis r;
    r.decay = exp(-x);
    r.e1 = -expm1(-x);
    if (x < 1.0) {
        double g = 0.0, k = 0.0;
        for (int n = 22; n >= 1; n--) {
            double sign = (n % 2) ? 1.0 : -1.0;
            g = g * x + sign * inv_factorial[n];     /* 1/(n+1)! */
            k = k * x + sign * inv_factorial[n + 1]; /* 1/(n+2)! */
        }
        r.g = g * x;
        r.k = k * x;
        r.e1x = 1.0 - r.g;
    } else {
        r.e1x = r.e1 / x;
        r.g = 1.0 - r.e1x;
        r.k = 0.5 - 1.0 / x + r.e1x / x;
    }
    return r;
}

/* A slip from speed ws under forcing F0 (in speed units) and slope q = A1/Z
 * of the arriving wave, lambda = Z/J: speed, its derivative and the angle
 * turned after u. */
typedef struct slip_law {
    double ws, F0, q, lambda;
} slip_law;

static double slip_speed(const slip_law *L, double u, double *dw, double *angle)
{
    slip_basis r = basis_at(L->lambda * u);
    if (dw)
        *dw = L->lambda * (L->F0 - L->ws) * r.decay + L->q * r.e1;
    if (angle)
        *angle = L->ws * u * r.e1x + L->F0 * u * r.g + L->q * u * u * r.k;
    return L->ws * r.decay + L->F0 * r.e1 + L->q * u * r.g;
}

/* The root of sigma w in (lo, hi] with sigma w(lo) > 0 >= sigma w(hi), w
 * monotonic between (the bracket the convexity gives): Newton inside the
 * shrinking bracket, bisection when a step leaves it. */
static double slip_end(const slip_law *L, int sigma, double lo, double hi)
{
    double u = hi;
    for (int it = 0; it < 200; it++) {
        double dw, w = sigma * slip_speed(L, u, &dw, NULL);
        dw *= sigma;
        if (w > 0.0)
            lo = u;
        else
            hi = u;
        if (hi - lo <= 4.0 * DBL_EPSILON * hi)
            break;
        double next = (dw != 0.0) ? u - w / dw : 0.5 * (lo + hi);
        if (!(next > lo && next < hi))
            next = 0.5 * (lo + hi);
        if (next == u)
            break;
        u = next;
    }
    return hi;
}

/* ---- a speed-dependent law: J w' = a(s) - R w - sigma T(|w|) ---- */

typedef struct law_slip {
    const ss_bit_node *b;
    double a0, slope; /* a(s) = a0 + slope s, s from the step's start */
    int sigma;
    double c0, cs; /* the load factor c(s) = c0 + cs s on the law's torques (1, 0 without a schedule) */
} law_slip;

/* d/ds of (w, angle, friction work) */
static void law_rhs(const law_slip *L, double s, const double y[3], double dy[3])
{
    double speed = L->sigma * y[0]; /* >= 0 while the slip lasts */
    double T = (L->c0 + L->cs * s) * ss_friction_kinetic(L->b->law, speed > 0.0 ? speed : 0.0);
    dy[0] = (L->a0 + L->slope * s - L->b->resistance * y[0] - L->sigma * T) / L->b->inertia;
    dy[1] = y[0];
    dy[2] = T * (speed > 0.0 ? speed : 0.0);
}

/* One classical Runge-Kutta step of length d from s. */
static void law_rk4(const law_slip *L, double s, double d, double y[3])
{
    double k1[3], k2[3], k3[3], k4[3], t[3];
    law_rhs(L, s, y, k1);
    for (int i = 0; i < 3; i++)
        t[i] = y[i] + 0.5 * d * k1[i];
    law_rhs(L, s + 0.5 * d, t, k2);
    for (int i = 0; i < 3; i++)
        t[i] = y[i] + 0.5 * d * k2[i];
    law_rhs(L, s + 0.5 * d, t, k3);
    for (int i = 0; i < 3; i++)
        t[i] = y[i] + d * k3[i];
    law_rhs(L, s + d, t, k4);
    for (int i = 0; i < 3; i++)
        y[i] += d / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
}

/* The slip from s0 (speed ws) to the step's end h, or to its end when the
 * speed reaches 0 first (*ended = 1, *s_end its time): substeps of at most
 * 1/128 of the bit's fastest time scale (J / (R + |T'(0)|)), at least 8 a
 * step: a local error of order (1/128)^5 / 120, 2e-13 of the speed, about
 * 1e-10 over a step that spans many time scales (tests/test_dstring.c). */
static void law_slip_run(const law_slip *L, double s0, double ws, double h, double *w_out, double *angle,
                         double *work, int *ended, double *s_end)
{
    const ss_bit_node *b = L->b;
    double cmax = fmax(L->c0 + L->cs * s0, L->c0 + L->cs * h);
    double rate = b->resistance / b->inertia +
                  cmax * fabs(ss_friction_law_of(b->law)->kinetic_slope(b->law, 0.0)) / b->inertia;
    double span = h - s0;
    double m = fmin(fmax(8.0, ceil(span * rate * 128.0)), 1e6);
    double d = span / m, y[3] = {ws, 0.0, 0.0}, s = s0;
    *ended = 0;
    for (long i = 0; i < (long)m; i++) {
        double before[3] = {y[0], y[1], y[2]};
        double step = (i + 1 == (long)m) ? h - s : d;
        law_rk4(L, s, step, y);
        if (L->sigma * y[0] <= 0.0) {
            /* the speed reached 0 inside this substep: bisect its length */
            double lo = 0.0, hi = step;
            for (int k = 0; k < 200 && hi - lo > 4.0 * DBL_EPSILON * (s + hi); k++) {
                double mid = 0.5 * (lo + hi), z[3] = {before[0], before[1], before[2]};
                law_rk4(L, s, mid, z);
                if (L->sigma * z[0] > 0.0)
                    lo = mid;
                else
                    hi = mid;
            }
            double z[3] = {before[0], before[1], before[2]};
            law_rk4(L, s, hi, z);
            *w_out = 0.0;
            *angle = z[1];
            *work = z[2];
            *ended = 1;
            *s_end = s + hi;
            return;
        }
        s += step;
    }
    *w_out = y[0];
    *angle = y[1];
    *work = y[2];
}

#define BIT_MAX_SWITCHES 16

/* The stick rule where a slip ends (w = 0): held while the string's torque
 * `hold` is within the static limit `limit` there, else slipping the way it
 * pulls (a breakaway, counted). The new sigma. */
static int after_stop(double limit, double hold, ss_bit_step *out)
{
    if (fabs(hold) <= limit)
        return 0;
    out->breakaways++;
    return hold > 0.0 ? 1 : -1;
}

/* The integral of u w(u) over [0, H] of a Coulomb slip (the friction work
 * of a kinetic torque that changes linearly): Gauss-Legendre, five points
 * on each of up to 32 panels (the slip's exponential resolved to about
 * 1e-12 relative; only the energy's account uses it). */
static double slip_moment(const slip_law *L, double H)
{
    static const double node[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831,
                                   0.9061798459386640};
    static const double weight[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889,
                                     0.4786286704993665, 0.2369268850561891};
    int panels = (int)fmin(fmax(ceil(L->lambda * H / 2.0), 1.0), 32.0);
    double width = H / panels, acc = 0.0;
    for (int k = 0; k < panels; k++)
        for (int i = 0; i < 5; i++) {
            double u = width * (k + 0.5 * (1.0 + node[i]));
            acc += weight[i] * u * slip_speed(L, u, NULL, NULL);
        }
    return 0.5 * width * acc;
}

int ss_dstring_bit_step(const ss_bit_node *b, double *w, int *sigma, double a0, double a1, ss_bit_step *out)
{
    return ss_dstring_bit_piece(b, b->h, 1.0, 1.0, w, sigma, a0, a1, out);
}

int ss_dstring_bit_piece(const ss_bit_node *b, double h, double c0, double c1, double *w, int *sigma, double a0,
                         double a1, ss_bit_step *out)
{
    out->angle = 0.0;
    out->dissipated = 0.0;
    out->breakaways = 0;
    double slope = (a1 - a0) / h, s = 0.0, ws = *w;
    /* the friction over the piece: Fs(s) = fs0 + fss s, Fk(s) = fk0 + fks s */
    const double cs = (c1 - c0) / h;
    const double fs0 = c0 * b->static_limit, fss = cs * b->static_limit;
    const double fk0 = c0 * b->kinetic, fks = cs * b->kinetic;
    int sg = *sigma, done = 0;
    for (int sw = 0; sw <= BIT_MAX_SWITCHES && !done; sw++) {
        double as = a0 + slope * s;
        if (sg == 0) {
            /* stuck: the string's torque at the bit is a; free once |a| > Fs */
            double Fs = fs0 + fss * s, Fs1 = fs0 + fss * h;
            if (fabs(as) > Fs) {
                sg = as > 0.0 ? 1 : -1;
                out->breakaways++;
                continue;
            }
            if (fabs(a1) <= Fs1) {
                ws = 0.0;
                done = 1;
                break;
            }
            /* a - Fs (or a + Fs, the side a1 is beyond) is linear: it crosses 0 once in (s, h] */
            double side = a1 > 0.0 ? 1.0 : -1.0, at = s + (side * Fs - as) / (slope - side * fss);
            s = fmin(fmax(at, s), h);
            sg = a1 > 0.0 ? 1 : -1;
            out->breakaways++;
            ws = 0.0;
            if (s >= h) {
                done = 1;
                break;
            }
            continue;
        }
        if (b->law) {
            /* a speed-dependent law: Runge-Kutta through the slip */
            law_slip LS = {b, a0, slope, sg, c0, cs};
            double w_end, angle, work, s_end;
            int ended;
            law_slip_run(&LS, s, ws, h, &w_end, &angle, &work, &ended, &s_end);
            out->angle += angle;
            out->dissipated += work;
            if (!ended) {
                ws = w_end;
                done = 1;
                break;
            }
            s = s_end;
            ws = 0.0;
            sg = after_stop(fs0 + fss * s, a0 + slope * s, out);
            done = s >= h;
            continue;
        }
        double Fk = fk0 + fks * s;
        slip_law L = {ws, (as - sg * Fk) / b->resistance, (slope - sg * fks) / b->resistance,
                      b->resistance / b->inertia};
        double H = h - s, angle;
        double wH = slip_speed(&L, H, NULL, &angle);
        /* sigma w is convex or concave in u (its second derivative has the
         * sign of sigma (ws - F0 + q/lambda)): a root in (0, H] is where it
         * ends at or below zero, or below a convex minimum inside */
        double end = -1.0;
        if (sg * wH <= 0.0) {
            end = slip_end(&L, sg, 0.0, H);
        } else {
            double c = L.ws - L.F0 + L.q / L.lambda; /* w = F0 - q/lambda + q u + c e^{-lambda u} */
            if (sg * c > 0.0 && sg * L.q > 0.0 && L.q / (L.lambda * c) < 1.0) {
                double um = -log(L.q / (L.lambda * c)) / L.lambda;
                if (um > 0.0 && um < H && sg * slip_speed(&L, um, NULL, NULL) <= 0.0)
                    end = slip_end(&L, sg, 0.0, um);
            }
        }
        if (end < 0.0) {
            out->angle += angle;
            out->dissipated += Fk * sg * angle + (fks != 0.0 ? fks * sg * slip_moment(&L, H) : 0.0);
            ws = wH;
            done = 1;
            break;
        }
        slip_speed(&L, end, NULL, &angle);
        out->angle += angle;
        out->dissipated += Fk * sg * angle + (fks != 0.0 ? fks * sg * slip_moment(&L, end) : 0.0);
        s += end;
        ws = 0.0;
        sg = after_stop(fs0 + fss * s, a0 + slope * s, out);
        done = s >= h;
    }
    if (!done)
        return SS_ERR_NUMERIC;
    *w = ws;
    *sigma = sg;
    return SS_OK;
}

/* ---- a law with memory (LuGre): J w' = a - R w - T(w, z), z' = r(w, z) ----
 * Implicit midpoint rule on the two states (A-stable, second order, and it
 * keeps the quadratic energies: with w_m, z_m the means of a substep's two
 * ends, J (w1^2 - w0^2)/2 = d w_m (a - R w_m - T_m) and sigma_0 (z1^2 -
 * z0^2)/2 = d sigma_0 z_m r_m hold exactly, so the energy account closes to
 * the Newton tolerance). Newton on the two unknowns (w1, z1) with the
 * law's analytic partial derivatives; a substep whose Newton does not
 * converge (the kink of |w| at w = 0) is halved. Substeps d <= theta /
 * lambda, lambda a bound on the 2x2 Jacobian's eigenvalues at the substep's
 * start (|A11| + |A22| + sqrt(|A12 A21|)): the bristle's relaxation
 * sigma_0 |w| / g and its frequency sqrt(sigma_0 / J) are resolved, the
 * method's error per substep (d lambda)^3 / 12 relative. */
#define MEMORY_THETA 0.1
#define MEMORY_MAX_SUBSTEPS 10000000L

static double memory_lambda(const ss_bit_node *b, double w, double z)
{
    const ss_friction *f = b->law;
    double tw, tz, rw, rz;
    ss_friction_law_of(f)->state_partials(f, w, &z, &tw, &tz, &rw, &rz);
    double a11 = (b->resistance + tw) / b->inertia, a12 = tz / b->inertia;
    return fabs(a11) + fabs(rz) + sqrt(fabs(a12 * rw)) + 1.0 / b->h;
}

/* One implicit-midpoint substep of d from (w, z): 0 and the new state, or
 * 1 when Newton did not converge (state untouched). */
static int memory_substep(const ss_bit_node *b, double a, double d, double *w, double *z, double *wm_out,
                          double *tm_out)
{
    const ss_friction *f = b->law;
    const ss_friction_law *L = ss_friction_law_of(f);
    double w0 = *w, z0 = *z, w1 = w0, z1 = z0;
    double zscale = f->static_torque / f->bristle_stiffness;
    double wscale = fabs(w0) + f->stribeck_speed;
    for (int it = 0; it < 40; it++) {
        double wm = 0.5 * (w0 + w1), zm = 0.5 * (z0 + z1), rm, tw, tz, rw, rz;
        L->state_rate(f, wm, &zm, &rm);
        double tm = L->state_torque(f, wm, &zm);
        L->state_partials(f, wm, &zm, &tw, &tz, &rw, &rz);
        double F1 = b->inertia * (w1 - w0) - d * (a - b->resistance * wm - tm);
        double F2 = z1 - z0 - d * rm;
        double j11 = b->inertia + 0.5 * d * (b->resistance + tw), j12 = 0.5 * d * tz;
        double j21 = -0.5 * d * rw, j22 = 1.0 - 0.5 * d * rz;
        double det = j11 * j22 - j12 * j21;
        if (!(fabs(det) > 0.0) || !isfinite(det))
            return 1;
        double dw = (F1 * j22 - F2 * j12) / det, dz = (j11 * F2 - j21 * F1) / det;
        w1 -= dw;
        z1 -= dz;
        if (!isfinite(w1) || !isfinite(z1))
            return 1;
        if (fabs(dw) <= 1e-13 * (fabs(w1) + wscale) && fabs(dz) <= 1e-13 * (fabs(z1) + zscale)) {
            wm = 0.5 * (w0 + w1);
            zm = 0.5 * (z0 + z1);
            *wm_out = wm;
            *tm_out = L->state_torque(f, wm, &zm);
            *w = w1;
            *z = z1;
            return 0;
        }
    }
    return 1;
}

static int memory_label(const ss_friction *f, double w)
{
    return fabs(w) < f->stick_speed ? 0 : w > 0.0 ? 1 : -1;
}

int ss_dstring_bit_memory(const ss_bit_node *b, double *w, double *z, int *sigma, double a, ss_bit_step *out)
{
    const ss_friction *f = b->law;
    out->angle = 0.0;
    out->dissipated = 0.0;
    out->breakaways = 0;
    double h = b->h, s = 0.0, ws = *w, zs = *z, z_start = zs, work = 0.0;
    int label = *sigma;
    long count = 0;
    while (s < h) {
        double d = fmin(h - s, MEMORY_THETA / memory_lambda(b, ws, zs));
        if (h - s - d < 1e-9 * h)
            d = h - s;
        double wn = ws, zn = zs, wm = 0.0, tm = 0.0;
        while (memory_substep(b, a, d, &wn, &zn, &wm, &tm)) {
            d *= 0.5;
            if (d < 1e-12 * h || ++count > MEMORY_MAX_SUBSTEPS)
                return SS_ERR_NUMERIC;
        }
        if (++count > MEMORY_MAX_SUBSTEPS)
            return SS_ERR_NUMERIC;
        out->angle += d * wm;
        work += d * tm * wm;
        ws = wn;
        zs = zn;
        s = (d == h - s) ? h : s + d;
        int next = memory_label(f, ws);
        if (label == 0 && next != 0)
            out->breakaways++;
        label = next;
    }
    /* the friction's work less what the bristles store */
    out->dissipated = work - 0.5 * f->bristle_stiffness * (zs * zs - z_start * z_start);
    *w = ws;
    *z = zs;
    *sigma = label;
    return SS_OK;
}
