/*
 * The damped free response in closed form for every regime (see
 * oscillator.h): evaluation, derivative and zeros. This is Eq. 14 of the
 * seed paper without its particular solution, extended to xi = 0, xi = 1
 * and xi > 1.
 */
#include "pendulum/oscillator.h"

#include <math.h>

ss_oscillator ss_oscillator_make(double sigma, double omega_n)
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

static void basis(const ss_oscillator *o, double tau, double *c, double *s)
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

double ss_response_value(const ss_oscillator *o, ss_response r, double tau)
{
    double c, s;
    if (o->regime == SS_REGIME_OVERDAMPED && o->w * tau > 20.0) {
        /* exp(-sigma t) and cosh/sinh(k t) would overflow separately for
         * long times; combine the exponents (k < sigma). */
        double slow = 0.5 * exp((o->w - o->sigma) * tau);
        double fast = 0.5 * exp(-(o->w + o->sigma) * tau);
        return r.p * (slow + fast) + r.q * (slow - fast) / o->w;
    }
    basis(o, tau, &c, &s);
    return exp(-o->sigma * tau) * (r.p * c + r.q * s);
}

void ss_response_derivatives(const ss_oscillator *o, ss_response r, double tau, double out[3])
{
    ss_response d1 = ss_response_derivative(o, r), d2 = ss_response_derivative(o, d1);
    if (o->regime == SS_REGIME_OVERDAMPED && o->w * tau > 20.0) {
        out[0] = ss_response_value(o, r, tau);
        out[1] = ss_response_value(o, d1, tau);
        out[2] = ss_response_value(o, d2, tau);
        return;
    }
    double c, s;
    basis(o, tau, &c, &s);
    double e = exp(-o->sigma * tau);
    out[0] = e * (r.p * c + r.q * s);
    out[1] = e * (d1.p * c + d1.q * s);
    out[2] = e * (d2.p * c + d2.q * s);
}

double ss_response_zero_phase(const ss_oscillator *o, ss_response r)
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

double ss_response_zero_after_phase(const ss_oscillator *o, ss_response r, double theta0, double tau_after)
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

double ss_response_zero_after(const ss_oscillator *o, ss_response r, double tau_after)
{
    return ss_response_zero_after_phase(o, r, ss_response_zero_phase(o, r), tau_after);
}

int ss_response_values_at_zeros(const ss_oscillator *o, ss_response r, ss_response g, double tau_end, int n,
                                double values[])
{
    double tau = ss_response_zero_after(o, r, 0.0);
    if (!(tau < tau_end) || n <= 0)
        return 0;
    return ss_response_values_from_zero(o, tau, ss_response_value(o, g, tau), tau_end, n, values);
}

int ss_response_values_from_zero(const ss_oscillator *o, double tau, double value, double tau_end, int n,
                                 double values[])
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

double ss_response_envelope(const ss_oscillator *o, ss_response r, double tau)
{
    if (o->regime != SS_REGIME_UNDERDAMPED)
        return INFINITY;
    return exp(-o->sigma * tau) * hypot(r.p, r.q / o->w);
}
