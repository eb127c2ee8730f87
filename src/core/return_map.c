/*
 * The periodic-orbit detector of return_map.h: a ring of the last
 * 3 k_max + 1 states at returns, group-scaled distances between them, and
 * the search for the smallest settled k-cycle with the observed contraction
 * bound. No allocation after ss_return_map_init; no model knowledge.
 */
#include "core/return_map.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

int ss_return_map_init(ss_return_map *m, size_t size, const int *group, int k_max, double tol)
{
    memset(m, 0, sizeof *m);
    m->size = size;
    m->group = group;
    m->k_max = k_max;
    m->tol = tol;
    m->depth = 3 * k_max + 1;
    m->states = malloc((size_t)m->depth * size * sizeof *m->states);
    m->times = malloc((size_t)m->depth * sizeof *m->times);
    m->floors = calloc((size_t)m->depth * SS_RETURN_MAP_GROUPS, sizeof *m->floors);
    if (!m->states || !m->times || !m->floors) {
        ss_return_map_free(m);
        return -1;
    }
    return 0;
}

void ss_return_map_free(ss_return_map *m)
{
    free(m->states);
    free(m->times);
    free(m->floors);
    m->states = NULL;
    m->times = NULL;
    m->floors = NULL;
}

static const double *state_back(const ss_return_map *m, long back)
{
    long i = (m->count - 1 - back) % m->depth;
    return m->states + (size_t)i * m->size;
}

double ss_return_map_time(const ss_return_map *m, long back)
{
    return m->times[(m->count - 1 - back) % m->depth];
}

/* Per group g: max |a_i - b_i| / max(|a_i|, |b_i|) over the group's entries (0 for an empty or zero group). */
static void group_distances(const ss_return_map *m, const double *a, const double *b, double d[SS_RETURN_MAP_GROUPS])
{
    double scale[SS_RETURN_MAP_GROUPS] = {0}, diff[SS_RETURN_MAP_GROUPS] = {0};
    for (size_t i = 0; i < m->size; i++) {
        int g = m->group[i];
        scale[g] = fmax(scale[g], fmax(fabs(a[i]), fabs(b[i])));
        diff[g] = fmax(diff[g], fabs(a[i] - b[i]));
    }
    for (int g = 0; g < SS_RETURN_MAP_GROUPS; g++)
        d[g] = scale[g] > 0.0 ? diff[g] / scale[g] : 0.0;
}

/* max over groups of max |a_i - b_i| / max(|a_i|, |b_i|) in the group. */
double ss_return_map_distance(const ss_return_map *m, const double *a, const double *b)
{
    double d[SS_RETURN_MAP_GROUPS], r = 0.0;
    group_distances(m, a, b, d);
    for (int g = 0; g < SS_RETURN_MAP_GROUPS; g++)
        r = fmax(r, d[g]);
    return r;
}

/* delta_j, j = 0, 1, 2: the distances between returns n - j k and n - (j + 1) k. */
static void last_distances(const ss_return_map *m, int k, double dl[3])
{
    for (int j = 0; j < 3; j++)
        dl[j] = ss_return_map_distance(m, state_back(m, (long)j * k), state_back(m, (long)(j + 1) * k));
}

double ss_return_map_distance_back(const ss_return_map *m, long back)
{
    return ss_return_map_distance(m, state_back(m, 0), state_back(m, back));
}

/* 1 when returns n - j k and n - (j + 1) k (j = 0, 1, 2) are within the
 * grid's resolution in every group: twice the largest grid floor of the
 * group over returns n .. n - 3k (or the rounding floor). *worst gets the
 * largest of those distances. */
static int within_grid(const ss_return_map *m, int k, double rounding, double *worst)
{
    double fl[SS_RETURN_MAP_GROUPS] = {0};
    for (long j = 0; j <= 3L * k; j++) {
        const double *f = m->floors + (size_t)((m->count - 1 - j) % m->depth) * SS_RETURN_MAP_GROUPS;
        for (int g = 0; g < SS_RETURN_MAP_GROUPS; g++)
            fl[g] = fmax(fl[g], f[g]);
    }
    int any = 0;
    for (int g = 0; g < SS_RETURN_MAP_GROUPS; g++)
        any |= fl[g] > 0.0;
    if (!any)
        return 0;
    *worst = 0.0;
    for (int j = 0; j < 3; j++) {
        double d[SS_RETURN_MAP_GROUPS];
        group_distances(m, state_back(m, (long)j * k), state_back(m, (long)(j + 1) * k), d);
        for (int g = 0; g < SS_RETURN_MAP_GROUPS; g++) {
            if (!(d[g] <= fmax(rounding, 2.0 * fl[g])))
                return 0;
            *worst = fmax(*worst, d[g]);
        }
    }
    return 1;
}

int ss_return_map_push(ss_return_map *m, double t, const double *x, ss_return_cycle *out)
{
    return ss_return_map_push_on_grid(m, t, x, NULL, out);
}

int ss_return_map_push_on_grid(ss_return_map *m, double t, const double *x, const double *x_step_before,
                               ss_return_cycle *out)
{
    long slot = m->count % m->depth;
    memcpy(m->states + (size_t)slot * m->size, x, m->size * sizeof *x);
    m->times[slot] = t;
    double *fl = m->floors + (size_t)slot * SS_RETURN_MAP_GROUPS;
    if (x_step_before)
        group_distances(m, x, x_step_before, fl);
    else
        memset(fl, 0, SS_RETURN_MAP_GROUPS * sizeof *fl);
    m->count++;
    for (int k = 1; k <= m->k_max; k++) {
        if (m->count < 3L * k + 1)
            break;
        double dl[3];
        last_distances(m, k, dl);
        double floor_tol = 1e-3 * m->tol, bound, r = NAN, grid_worst = 0.0;
        int on_grid = 0;
        if (dl[0] <= floor_tol && dl[1] <= floor_tol && dl[2] <= floor_tol) {
            bound = fmax(dl[0], fmax(dl[1], dl[2]));
        } else if (within_grid(m, k, floor_tol, &grid_worst)) {
            /* returns of one cycle up to a grid step apart in phase: the grid's resolution */
            bound = grid_worst;
            on_grid = 1;
        } else {
            if (!(dl[1] > 0.0 && dl[2] > 0.0))
                continue;
            r = fmax(dl[0] / dl[1], dl[1] / dl[2]);
            if (!(r < 1.0))
                continue;
            bound = dl[0] + dl[0] * r / (1.0 - r);
        }
        if (!on_grid && !(bound <= m->tol))
            continue;
        /* A k-cycle whose returns d apart (d a proper divisor of k) nearly
         * coincide is a d-cycle still settling (a return map that rotates
         * as it contracts): wait until the d-cycle is settled. */
        int alias = 0;
        for (int d = 1; d < k && !alias; d++)
            alias = k % d == 0 && ss_return_map_distance(m, state_back(m, 0), state_back(m, d)) <= fmax(SS_RETURN_MAP_ALIAS, on_grid ? bound : 0.0);
        if (alias)
            return 0;
        out->k = k;
        out->period = t - ss_return_map_time(m, k);
        out->distance = dl[0];
        out->contraction = r;
        out->bound = bound;
        out->on_grid = on_grid;
        return 1;
    }
    return 0;
}

int ss_return_map_settling(const ss_return_map *m, ss_return_cycle *out)
{
    /* Among the k whose distances shrink, the one nearest a cycle (the
     * smallest bound; a smaller k when within a factor 4 of it, since a
     * d-cycle contracts at every multiple of d too). */
    int found = 0;
    for (int k = 1; k <= m->k_max; k++) {
        if (m->count < 3L * k + 1)
            break;
        double dl[3];
        last_distances(m, k, dl);
        if (!(dl[1] > 0.0 && dl[2] > 0.0))
            continue;
        double r = fmax(dl[0] / dl[1], dl[1] / dl[2]);
        /* at the rounding floor the distances only fluctuate: nothing converges any more */
        if (!(r < 1.0) || !(dl[0] > SS_RETURN_MAP_NOISE))
            continue;
        double bound = dl[0] + dl[0] * r / (1.0 - r);
        /* distances of order one between returns of different phases of a longer cycle can fall
         * three times in a row by chance: a cycle converging is within SS_RETURN_MAP_NEAR */
        if (!(bound <= SS_RETURN_MAP_NEAR) || (found && !(bound < 0.25 * out->bound)))
            continue;
        out->k = k;
        out->period = ss_return_map_time(m, 0) - ss_return_map_time(m, k);
        out->distance = dl[0];
        out->contraction = r;
        out->bound = bound;
        found = 1;
    }
    return found;
}
