/*
 * The damped free response in closed form for every regime (see
 * oscillator.h): its envelope. This is Eq. 14 of the seed paper without
 * its particular solution, extended to xi = 0, xi = 1 and xi > 1; the
 * constants, evaluation, derivatives and zeros are inline in the header,
 * where the solver can have them without calls.
 */
#include "pendulum/oscillator.h"

#include <math.h>

double ss_response_envelope(const ss_oscillator *o, ss_response r, double tau)
{
    if (o->regime != SS_REGIME_UNDERDAMPED)
        return INFINITY;
    return exp(-o->sigma * tau) * hypot(r.p, r.q / o->w);
}
