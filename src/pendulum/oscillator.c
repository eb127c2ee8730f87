/*
 * The damped free response in closed form for every regime (see
 * oscillator.h): its constants and the envelope. This is Eq. 14 of the
 * seed paper without its particular solution, extended to xi = 0, xi = 1
 * and xi > 1; evaluation, derivatives and zeros are inline in the header,
 * where the solver's loops can have them without calls.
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

double ss_response_envelope(const ss_oscillator *o, ss_response r, double tau)
{
    if (o->regime != SS_REGIME_UNDERDAMPED)
        return INFINITY;
    return exp(-o->sigma * tau) * hypot(r.p, r.q / o->w);
}
