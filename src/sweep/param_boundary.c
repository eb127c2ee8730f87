/*
 * Boundaries of stick-slip in one config key (see param_boundary.h): a grid
 * scan of the exact predicate, then bisection of each change down to two
 * adjacent doubles. The configuration is copied once and the key set from
 * doubles, so a scan costs about a microsecond per point.
 */
#include "stickslip/sweep/param_boundary.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "stickslip/pendulum/analysis.h"
#include "stickslip/chain/chain.h"
#include "stickslip/config/config.h"

int ss_config_sticks(const ss_config *cfg, size_t which, int *sticks, ss_error *err)
{
    ss_params p;
    int st = ss_config_resolve(cfg, &p, err);
    if (st)
        return st;
    if (which >= p.n_cases)
        return ss_error_set(err, SS_ERR_INPUT, "case", "case %zu: there are %zu friction cases", which + 1,
                            p.n_cases);
    int strings = p.string_model == SS_STRING_LUMPED || p.string_model == SS_STRING_DISTRIBUTED;
    if (strings && ss_config_chain_windowed(cfg)) {
        /* A string over a fixed window: a breakaway after the settling time. */
        ss_chain_cycle cy;
        st = p.string_model == SS_STRING_DISTRIBUTED ? ss_config_dstring_cycle(cfg, which, &cy, err)
                                                     : ss_config_chain_cycle(cfg, which, &cy, err);
        if (st)
            return st;
        *sticks = cy.stick_slip;
        return SS_OK;
    }
    if (strings) {
        /* Its verdict: neither yes nor no when undecided or irregular. */
        ss_chain_verdict v;
        if ((st = ss_config_verdict(cfg, which, &v, err)))
            return st;
        *sticks = v.verdict == SS_VERDICT_STICK_SLIP ? 1
                  : v.verdict == SS_VERDICT_UNDECIDED ? SS_STICKS_UNDECIDED
                  : v.verdict == SS_VERDICT_IRREGULAR ? SS_STICKS_IRREGULAR
                                                      : 0;
        return SS_OK;
    }
    ss_system sys = ss_params_system(&p, which);
    *sticks = ss_breakaway_trough(&sys, sys.static_torque - sys.kinetic_torque) <= 0.0;
    return SS_OK;
}

int ss_param_sticks_at(ss_config *work, const char *key, size_t which, double v, ss_error *err)
{
    int sticks = 0;
    if (ss_config_set_number(work, key, v, err) || ss_config_sticks(work, which, &sticks, err))
        return -1;
    return sticks;
}

void ss_param_refine(ss_config *work, const char *key, size_t which, double lo, double hi, int sticks_at_lo,
                     double *value)
{
    ss_error err;
    for (int it = 0; it < 200; it++) {
        double mid = lo + 0.5 * (hi - lo);
        if (!(mid > lo && mid < hi) || !(mid != lo && mid != hi))
            break;
        int m = ss_param_sticks_at(work, key, which, mid, &err);
        if (m < 0 || m > 1)
            break; /* invalid, undecided or irregular inside: keep the bracket found */
        if (m == sticks_at_lo)
            lo = mid;
        else
            hi = mid;
    }
    *value = sticks_at_lo ? lo : hi; /* the side that sticks */
}

double ss_param_grid_value(const ss_param_scan *scan, int i)
{
    if (i == scan->points - 1)
        return scan->hi;
    double u = (double)i / (scan->points - 1);
    return scan->log_spacing ? scan->lo * pow(scan->hi / scan->lo, u) : scan->lo + (scan->hi - scan->lo) * u;
}

size_t ss_param_case(const char *key, const ss_param_scan *scan)
{
    const ss_setting *s = ss_setting_find(key);
    return s && s->kind == SS_VALUE_LIST ? 0 : scan->which;
}

int ss_param_scan_check(const char *key, const ss_param_scan *scan, ss_error *err)
{
    const ss_setting *s = ss_setting_find(key);
    if (!s || (s->kind != SS_VALUE_NUMBER && s->kind != SS_VALUE_LIST))
        return ss_error_set(err, SS_ERR_INPUT, key ? key : "", "'%s': not a numeric config key (see stickslip keys)",
                            key ? key : "");
    if (!(isfinite(scan->lo) && isfinite(scan->hi) && scan->lo < scan->hi) || scan->points < 2 ||
        (scan->log_spacing && !(scan->lo > 0.0)))
        return ss_error_set(err, SS_ERR_INPUT, key, "range %g to %g with %d points: need lo < hi%s and >= 2 points",
                            scan->lo, scan->hi, scan->points, scan->log_spacing ? ", lo > 0 for a log grid" : "");
    return SS_OK;
}

int ss_param_bracket(const int *sticks, int i)
{
    return i > 0 && (sticks[i] == 0 || sticks[i] == 1) && (sticks[i - 1] == 0 || sticks[i - 1] == 1) &&
           sticks[i] != sticks[i - 1];
}

void ss_param_assemble(const ss_param_scan *scan, const int *sticks, const double *refined, ss_param_boundary *out,
                       int max_out, int *found, int *sticks_at_lo)
{
    *found = 0;
    *sticks_at_lo = -1;
    for (int i = 0; i < scan->points; i++) {
        int now = sticks[i];
        if (now < 0)
            continue; /* invalid: no bracket across it */
        if (now > 1) {
            /* Undecided or irregular: reported as such, and no bracket across it. */
            if (*found < max_out)
                out[*found] = (ss_param_boundary){ss_param_grid_value(scan, i), 0, now, i};
            (*found)++;
            continue;
        }
        if (*sticks_at_lo < 0)
            *sticks_at_lo = now;
        if (ss_param_bracket(sticks, i)) {
            if (*found < max_out)
                out[*found] = (ss_param_boundary){refined[i], now, 0, i};
            (*found)++;
        }
    }
}

int ss_param_boundaries(const ss_config *cfg, const char *key, const ss_param_scan *scan, ss_param_boundary *out,
                        int max_out, int *found, int *sticks_at_lo, ss_error *err)
{
    *found = 0;
    *sticks_at_lo = -1;
    int st = ss_param_scan_check(key, scan, err);
    if (st)
        return st;
    size_t which = ss_param_case(key, scan);
    ss_config *work = ss_config_copy(cfg);
    int *sticks = malloc((size_t)scan->points * sizeof *sticks);
    double *refined = malloc((size_t)scan->points * sizeof *refined);
    if (!work || !sticks || !refined) {
        ss_config_free(&work);
        free(sticks);
        free(refined);
        return ss_error_set(err, SS_ERR_NOMEM, "", "out of memory");
    }
    ss_error point_err;
    int any = 0; /* a valid point (decided or not) */
    for (int i = 0; i < scan->points; i++) {
        sticks[i] = ss_param_sticks_at(work, key, which, ss_param_grid_value(scan, i), &point_err);
        any |= sticks[i] >= 0;
        refined[i] = NAN;
        if (ss_param_bracket(sticks, i))
            ss_param_refine(work, key, which, ss_param_grid_value(scan, i - 1), ss_param_grid_value(scan, i),
                            sticks[i - 1], &refined[i]);
        if (scan->progress)
            scan->progress(scan->progress_user, i + 1, scan->points);
    }
    if (any)
        ss_param_assemble(scan, sticks, refined, out, max_out, found, sticks_at_lo);
    else
        st = ss_error_set(err, SS_ERR_INPUT, key, "%s: no valid configuration in %g to %g (%s)", key, scan->lo,
                          scan->hi, point_err.message);
    ss_config_free(&work);
    free(sticks);
    free(refined);
    return st;
}
