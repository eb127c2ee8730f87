/*
 * Natural frequencies of a continuous string of sections (the distributed
 * string's own, before any grid): each section carries the harmonic angle
 * and torque (Theta, T) across its length l by the transfer matrix
 *     [[cos kl, -sin kl / (Z w)], [Z w sin kl, cos kl]],  k = w / c,
 * from the top held (Theta = 0, T = 1) to the bit, where an inertia J_b
 * asks T(L) + J_b w^2 Theta(L) = 0 (T(L) = 0 for a free bit). The lowest
 * roots of that transcendental equation are bracketed on a fine scan and
 * refined by bisection. A uniform pipe with a free bit gives the quarter
 * wave, w1 = pi c / 2L (period 4L/c).
 */
#include <math.h>

#include "core/error.h"
#include "stickslip/distributed/dstring.h"

/* The bit's condition at frequency w (its sign changes at a mode). */
static double end_condition(const ss_section *sec, size_t n, double bit_inertia, double w)
{
    double theta = 0.0, torque = 1.0;
    for (size_t i = 0; i < n; i++) {
        double c = sqrt(sec[i].shear_modulus / sec[i].density), Zw = ss_section_impedance(&sec[i]) * w;
        double kl = w / c * sec[i].length, cs = cos(kl), sn = sin(kl);
        double th = cs * theta - sn / Zw * torque;
        torque = Zw * sn * theta + cs * torque;
        theta = th;
    }
    return torque + bit_inertia * w * w * theta;
}

int ss_sections_natural_frequencies(const ss_section *sec, size_t n, double bit_inertia, double *omega, size_t count,
                                    size_t *found, ss_error *err)
{
    *found = 0;
    double travel = 0.0;
    for (size_t i = 0; i < n; i++)
        travel += sec[i].length * sqrt(sec[i].density / sec[i].shear_modulus);
    if (!(n > 0 && travel > 0.0 && isfinite(travel)) || !(bit_inertia >= 0.0))
        return ss_error_set(err, SS_ERR_INPUT, "section", "natural frequencies need sections of finite length");
    /* modes of the uniform pipe are pi/2 (2m + 1) / travel apart at most
     * there; a scan of 1/64 of that, refined, cannot step over two roots
     * of a string whose sections differ by less than that ratio */
    double dw = 3.14159265358979323846 / (2.0 * travel) / 64.0, w = dw * 1e-3;
    double f = end_condition(sec, n, bit_inertia, w);
    for (long it = 0; *found < count && it < 64L * 4 * (long)(count + 4); it++) {
        double w2 = w + dw, f2 = end_condition(sec, n, bit_inertia, w2);
        if ((f > 0.0) != (f2 > 0.0)) {
            double lo = w, hi = w2, flo = f;
            for (int k = 0; k < 200 && hi - lo > 4.0 * 2.2e-16 * hi; k++) {
                double mid = 0.5 * (lo + hi), fm = end_condition(sec, n, bit_inertia, mid);
                if ((fm > 0.0) == (flo > 0.0)) {
                    lo = mid;
                    flo = fm;
                } else {
                    hi = mid;
                }
            }
            omega[(*found)++] = 0.5 * (lo + hi);
        }
        w = w2;
        f = f2;
    }
    return SS_OK;
}
