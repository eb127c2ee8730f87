/*
 * The critical friction difference (Sect. 4: 0.236 for the paper's case).
 * After a breakaway the bit speed first rises, then falls to a trough; the
 * troughs that follow are shallower, so the bit sticks again exactly when
 * the first trough reaches zero (the phase trajectory touches the stick
 * line of Fig. 6). The trough is computed in closed form and falls
 * monotonically with T_S - T_K, so bisection on that predicate gives the
 * boundary to the last bit of a double.
 */
#include <math.h>

#include "core/error.h"
#include "pendulum/oscillator.h"
#include "stickslip/pendulum/analysis.h"

double ss_breakaway_trough(const ss_system *sys, double delta_torque)
{
    ss_system s = *sys;
    s.static_torque = s.kinetic_torque + delta_torque;
    double phi = s.table_speed;
    ss_oscillator o = ss_oscillator_make(s.damping / (2.0 * s.inertia), ss_system_natural_frequency(&s));
    double y0 = ss_system_breakaway_angle(&s) - ss_system_slip_equilibrium(&s, +1);
    ss_response y = ss_response_from_initial(&o, y0, -phi);
    ss_response d1 = ss_response_derivative(&o, y);
    ss_response d2 = ss_response_derivative(&o, d1);
    /* Same walk as the solver's slip_end: v(0) = 0 exactly. */
    double a = 0.0, ga = 0.0;
    for (int k = 0; k < 8; k++) {
        double e = ss_response_zero_after(&o, d2, a);
        if (isinf(e))
            return INFINITY;
        double ge = phi + ss_response_value(&o, d1, e);
        if (ga > 0.0 && ge < ga)
            return ge;
        a = e;
        ga = ge;
    }
    return INFINITY;
}

int ss_critical_torque_difference(const ss_system *sys, double *delta_torque, ss_error *err)
{
    ss_system s = *sys;
    s.static_torque = s.kinetic_torque; /* any valid value: it is ignored */
    int st = ss_system_check(&s, err);
    if (st)
        return st;
    if (!(ss_system_damping_ratio(&s) < 1.0)) {
        *delta_torque = INFINITY;
        return SS_OK;
    }
    double lo = 0.0;
    if (ss_breakaway_trough(&s, lo) <= 0.0) {
        *delta_torque = 0.0;
        return SS_OK;
    }
    /* Natural torque scale: the spring torque of a twist phi / omega_n. */
    double hi = s.stiffness * s.table_speed / ss_system_natural_frequency(&s);
    int grow = 0;
    while (!(ss_breakaway_trough(&s, hi) <= 0.0)) {
        lo = hi;
        hi *= 2.0;
        if (isinf(hi)) {
            /* Just below xi = 1 the boundary passes the range of doubles. */
            *delta_torque = INFINITY;
            return SS_OK;
        }
        if (++grow > 4000)
            return ss_error_set(err, SS_ERR_NUMERIC, "", "critical torque difference not bracketed");
    }
    for (int it = 0; it < 200; it++) {
        double mid = lo + 0.5 * (hi - lo);
        if (mid <= lo || mid >= hi)
            break;
        if (ss_breakaway_trough(&s, mid) <= 0.0)
            hi = mid;
        else
            lo = mid;
    }
    *delta_torque = hi;
    return SS_OK;
}
