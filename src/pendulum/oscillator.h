/*
 * Internal: the free response of the damped oscillator  y'' + 2 sigma y' +
 * omega^2 y = 0  that every slip phase reduces to (the homogeneous part of
 * Eq. 13, solved in Eq. 14 for xi < 1). A solution is held in one form that
 * is valid and numerically stable for every damping regime:
 *     y(tau) = exp(-sigma tau) * (p C(tau) + q S(tau)),
 * with C = cos(w tau), S = sin(w tau)/w (xi < 1, w = omega sqrt(1-xi^2));
 * C = 1, S = tau (xi = 1); C = cosh(k tau), S = sinh(k tau)/k (xi > 1,
 * k = omega sqrt(xi^2-1)). The derivative of a solution is again a
 * solution, so speeds and accelerations use the same code, and the zeros of
 * any solution (hence the extrema of its integral) are found in closed form.
 */
#ifndef STICKSLIP_OSCILLATOR_H
#define STICKSLIP_OSCILLATOR_H

#include <math.h>

typedef enum ss_regime {
    SS_REGIME_UNDERDAMPED, /* 0 <= xi < 1, including the undamped xi = 0 */
    SS_REGIME_CRITICAL,    /* xi = 1 exactly */
    SS_REGIME_OVERDAMPED   /* xi > 1 */
} ss_regime;

typedef struct ss_oscillator {
    ss_regime regime;
    double sigma; /* xi * omega_n = c / (2 J) */
    double delta; /* omega_n^2 - sigma^2 (> 0 under, < 0 over, 0 critical) */
    double w;     /* sqrt(|delta|): damped frequency, or the decay split */
} ss_oscillator;

/* One free response: coefficients of C and S, see above. */
typedef struct ss_response {
    double p, q;
} ss_response;

/* Everything below but the envelope is inline: the solver calls these for
 * every phase and in its inner loops, and without link-time optimisation a
 * call into another file is never inlined. */

/* The constants for sigma = xi omega_n and omega_n. */
static inline ss_oscillator ss_oscillator_make(double sigma, double omega_n)
{
    ss_oscillator o;
    o.sigma = sigma;
    /* (omega - sigma)(omega + sigma) keeps digits when xi is near 1. */
    o.delta = (omega_n - sigma) * (omega_n + sigma);
    o.w = sqrt(fabs(o.delta));
    if (o.delta > 0.0)
        o.regime = SS_REGIME_UNDERDAMPED;
    else if (o.delta < 0.0)
        o.regime = SS_REGIME_OVERDAMPED;
    else
        o.regime = SS_REGIME_CRITICAL;
    return o;
}

/* The response with y(0) = y0, y'(0) = v0. */
static inline ss_response ss_response_from_initial(const ss_oscillator *o, double y0, double v0)
{
    /* y(0) = p C(0) = p; y'(0) = -sigma p + q (C'(0) = 0, S'(0) = 1). */
    ss_response r = {y0, v0 + o->sigma * y0};
    return r;
}

/* Its time derivative, again a free response. */
static inline ss_response ss_response_derivative(const ss_oscillator *o, ss_response r)
{
    /* C' = -delta S, S' = C. */
    ss_response d = {r.q - o->sigma * r.p, -o->delta * r.p - o->sigma * r.q};
    return d;
}

/* alpha * a + beta * b. */
static inline ss_response ss_response_combine(double alpha, ss_response a, double beta, ss_response b)
{
    ss_response r = {alpha * a.p + beta * b.p, alpha * a.q + beta * b.q};
    return r;
}

/* The basis C(tau), S(tau) of the regime (see above). */
static inline void ss_response_basis(const ss_oscillator *o, double tau, double *c, double *s)
{
    switch (o->regime) {
    case SS_REGIME_UNDERDAMPED:
        *c = cos(o->w * tau);
        *s = sin(o->w * tau) / o->w;
        break;
    case SS_REGIME_OVERDAMPED:
        *c = cosh(o->w * tau);
        *s = sinh(o->w * tau) / o->w;
        break;
    default:
        *c = 1.0;
        *s = tau;
        break;
    }
}

/* y(tau). */
static inline double ss_response_value(const ss_oscillator *o, ss_response r, double tau)
{
    double c, s;
    if (o->regime == SS_REGIME_OVERDAMPED && o->w * tau > 20.0) {
        /* exp(-sigma t) and cosh/sinh(k t) would overflow separately for
         * long times; combine the exponents (k < sigma). */
        double slow = 0.5 * exp((o->w - o->sigma) * tau);
        double fast = 0.5 * exp(-(o->w + o->sigma) * tau);
        return r.p * (slow + fast) + r.q * (slow - fast) / o->w;
    }
    ss_response_basis(o, tau, &c, &s);
    return exp(-o->sigma * tau) * (r.p * c + r.q * s);
}

/* y(tau), y'(tau) and y''(tau) together, sharing one exponential and one
 * sincos. */
static inline void ss_response_derivatives(const ss_oscillator *o, ss_response r, double tau, double out[3])
{
    ss_response d1 = ss_response_derivative(o, r), d2 = ss_response_derivative(o, d1);
    if (o->regime == SS_REGIME_OVERDAMPED && o->w * tau > 20.0) {
        out[0] = ss_response_value(o, r, tau);
        out[1] = ss_response_value(o, d1, tau);
        out[2] = ss_response_value(o, d2, tau);
        return;
    }
    double c, s;
    ss_response_basis(o, tau, &c, &s);
    double e = exp(-o->sigma * tau);
    out[0] = e * (r.p * c + r.q * s);
    out[1] = e * (d1.p * c + d1.q * s);
    out[2] = e * (d2.p * c + d2.q * s);
}

/* The smallest zero of a response strictly after tau_after (+INFINITY if
 * there is none) in two steps, for a caller that asks for several zeros of
 * one response: the phase theta0 in (0, pi] of its underdamped zeros (w tau
 * = theta0 + k pi; NAN in other regimes, where it is not used), then the
 * zero after tau_after given that phase. */
static inline double ss_response_zero_phase(const ss_oscillator *o, ss_response r)
{
    const double pi = 3.14159265358979323846;
    if (o->regime != SS_REGIME_UNDERDAMPED || (r.p == 0.0 && r.q == 0.0))
        return NAN;
    /* p cos(theta) + (q/w) sin(theta) = 0, theta = w tau. */
    if (r.q == 0.0)
        return 0.5 * pi;
    double theta0 = atan(-r.p * o->w / r.q);
    return theta0 <= 0.0 ? theta0 + pi : theta0;
}

static inline double ss_response_zero_after_phase(const ss_oscillator *o, ss_response r, double theta0,
                                                  double tau_after)
{
    const double pi = 3.14159265358979323846;
    if (r.p == 0.0 && r.q == 0.0)
        return INFINITY; /* identically zero: no isolated zero */
    if (tau_after < 0.0)
        tau_after = 0.0;
    switch (o->regime) {
    case SS_REGIME_UNDERDAMPED: {
        if (tau_after == 0.0)
            return theta0 / o->w; /* k = 0 below (theta0 in (0, pi]), one division */
        double k = ceil((tau_after * o->w - theta0) / pi);
        if (k < 0.0)
            k = 0.0;
        double tau = (theta0 + k * pi) / o->w;
        while (tau <= tau_after)
            tau = (theta0 + (k += 1.0) * pi) / o->w;
        return tau;
    }
    case SS_REGIME_CRITICAL: {
        if (r.q == 0.0)
            return INFINITY;
        double tau = -r.p / r.q;
        return tau > tau_after ? tau : INFINITY;
    }
    default: {
        /* p cosh(k tau) + (q/k) sinh(k tau) = 0: tanh(k tau) = -p k / q. */
        if (r.q == 0.0)
            return INFINITY;
        double z = -r.p * o->w / r.q;
        if (!(z > 0.0 && z < 1.0))
            return INFINITY;
        double tau = atanh(z) / o->w;
        return tau > tau_after ? tau : INFINITY;
    }
    }
}

/* Both steps at once. */
static inline double ss_response_zero_after(const ss_oscillator *o, ss_response r, double tau_after)
{
    return ss_response_zero_after_phase(o, r, ss_response_zero_phase(o, r), tau_after);
}

/* The values of a response g at the first zeros of a response r in (0,
 * tau_end), at most n of them, given the first zero tau (> 0) and g's value
 * there; returns how many. Underdamped zeros are evenly spaced by pi/w and
 * the values shrink by -exp(-sigma pi / w) from one to the next, so this
 * costs one exponential whatever n is. */
static inline int ss_response_values_from_zero(const ss_oscillator *o, double tau, double value, double tau_end,
                                               int n, double values[])
{
    if (!(tau < tau_end) || n <= 0)
        return 0;
    values[0] = value;
    if (o->regime != SS_REGIME_UNDERDAMPED)
        return 1; /* the only zero */
    const double pi = 3.14159265358979323846;
    double step = pi / o->w, v = value;
    int k = 1;
    tau += step;
    if (k < n && tau < tau_end) {
        /* the shrink factor only when a second zero falls inside (a phase
         * that ends between two extrema has just one) */
        double shrink = -exp(-o->sigma * step);
        for (; k < n && tau < tau_end; k++, tau += step) {
            v *= shrink;
            values[k] = v;
        }
    }
    return k;
}

/* The same from r and g alone: one more exponential and one sincos. */
static inline int ss_response_values_at_zeros(const ss_oscillator *o, ss_response r, ss_response g, double tau_end,
                                              int n, double values[])
{
    double tau = ss_response_zero_after(o, r, 0.0);
    if (!(tau < tau_end) || n <= 0)
        return 0;
    return ss_response_values_from_zero(o, tau, ss_response_value(o, g, tau), tau_end, n, values);
}

/* An upper bound of |y(tau')| for all tau' >= tau (underdamped only;
 * +INFINITY otherwise). */
double ss_response_envelope(const ss_oscillator *o, ss_response r, double tau);

#endif
