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

ss_oscillator ss_oscillator_make(double sigma, double omega_n);
/* The response with y(0) = y0, y'(0) = v0. Inline, as the next two: the
 * solver calls them in its inner loops. */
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
double ss_response_value(const ss_oscillator *o, ss_response r, double tau);
/* y(tau), y'(tau) and y''(tau) together, sharing one exponential and one
 * sincos. */
void ss_response_derivatives(const ss_oscillator *o, ss_response r, double tau, double out[3]);
/* Smallest zero strictly after tau_after, or +INFINITY if there is none. */
double ss_response_zero_after(const ss_oscillator *o, ss_response r, double tau_after);
/* The same in two steps, for a caller that asks for several zeros of one
 * response: the phase theta0 in (0, pi] of its underdamped zeros (w tau =
 * theta0 + k pi; NAN in other regimes, where it is not used), then the
 * zero after tau_after given that phase. */
double ss_response_zero_phase(const ss_oscillator *o, ss_response r);
double ss_response_zero_after_phase(const ss_oscillator *o, ss_response r, double theta0, double tau_after);
/* The values of g at the first zeros of r in (0, tau_end), at most n of
 * them; returns how many. Underdamped zeros are evenly spaced by pi/w, so
 * this costs one exponential and one sincos whatever n is. */
int ss_response_values_at_zeros(const ss_oscillator *o, ss_response r, ss_response g, double tau_end, int n,
                                double values[]);
/* The same given the first zero tau (> 0) and g's value there. */
int ss_response_values_from_zero(const ss_oscillator *o, double tau, double value, double tau_end, int n,
                                 double values[]);
/* An upper bound of |y(tau')| for all tau' >= tau (underdamped only;
 * +INFINITY otherwise). */
double ss_response_envelope(const ss_oscillator *o, ss_response r, double tau);

#endif
