/*
 * The drive's speed over time as the distributed string's drive steps take
 * it (dstring_impl.h): the set point or imposed speed at a time, and the
 * cursor into its linear pieces.
 */
#include "distributed/dstring_impl.h"

double ss_dstring_set_point(const ss_drive_map *m, double t, double *slope)
{
    if (slope)
        *slope = 0.0;
    return m->profile ? ss_speed_profile_at(m->profile, t, slope) : m->set_point;
}

/* The profile's piece at cursor k: its value at t >= t[k] (the formula of
 * ss_speed_profile_at) and slope; a piece of length 0 (a step: a time given
 * twice) holds its first value with slope 0 (the cursor passes it at once). */
double ss_dstring_profile_piece(const ss_speed_profile *p, size_t k, double t, double *slope)
{
    if (k + 1 >= p->n || !(p->t[k + 1] > p->t[k])) {
        *slope = 0.0;
        return p->speed[k];
    }
    double s = (p->speed[k + 1] - p->speed[k]) / (p->t[k + 1] - p->t[k]);
    *slope = s;
    return t <= p->t[k] ? p->speed[k] : p->speed[k] + s * (t - p->t[k]);
}

/* Moves the cursor past every knot at or before t (SPEED: adding each
 * piece's exact area to the angle). */
void ss_dstring_profile_cursor(const ss_speed_profile *p, ss_drive_state *x, double t)
{
    while (x->knot + 1 < p->n && p->t[x->knot + 1] <= t) {
        size_t k = x->knot;
        x->knot_angle += 0.5 * (p->speed[k] + p->speed[k + 1]) * (p->t[k + 1] - p->t[k]);
        x->knot++;
    }
}
