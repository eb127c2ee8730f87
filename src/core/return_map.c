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
    m->floors = calloc((size_t)m->depth, sizeof *m->floors);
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

/* max over groups of max |a_i - b_i| / max(|a_i|, |b_i|) in the group. */
double ss_return_map_distance(const ss_return_map *m, const double *a, const double *b)
{
    double scale[SS_RETURN_MAP_GROUPS] = {0}, diff[SS_RETURN_MAP_GROUPS] = {0};
    for (size_t i = 0; i < m->size; i++) {
        int g = m->group[i];
        scale[g] = fmax(scale[g], fmax(fabs(a[i]), fabs(b[i])));
        diff[g] = fmax(diff[g], fabs(a[i] - b[i]));
    }
    double d = 0.0;
    for (int g = 0; g < SS_RETURN_MAP_GROUPS; g++)
        if (scale[g] > 0.0)
            d = fmax(d, diff[g] / scale[g]);
    return d;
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

/* The largest grid floor of returns n .. n - back. */
static double floor_over(const ss_return_map *m, long back)
{
    double f = 0.0;
    for (long j = 0; j <= back; j++)
        f = fmax(f, m->floors[(m->count - 1 - j) % m->depth]);
    return f;
}

int ss_return_map_push(ss_return_map *m, double t, const double *x, ss_return_cycle *out)
{
    return ss_return_map_push_on_grid(m, t, x, 0.0, out);
}

int ss_return_map_push_on_grid(ss_return_map *m, double t, const double *x, double grid_floor,
                               ss_return_cycle *out)
{
    long slot = m->count % m->depth;
    memcpy(m->states + (size_t)slot * m->size, x, m->size * sizeof *x);
    m->times[slot] = t;
    m->floors[slot] = grid_floor;
    m->count++;
    for (int k = 1; k <= m->k_max; k++) {
        if (m->count < 3L * k + 1)
            break;
        double dl[3];
        last_distances(m, k, dl);
        /* returns of one cycle up to a grid step apart in phase: the grid's resolution */
        double grid = 2.0 * floor_over(m, 3L * k);
        double floor_tol = fmax(1e-3 * m->tol, grid), accept = fmax(m->tol, grid);
        double bound, r = NAN;
        if (dl[0] <= floor_tol && dl[1] <= floor_tol && dl[2] <= floor_tol) {
            bound = fmax(dl[0], fmax(dl[1], dl[2]));
        } else {
            if (!(dl[1] > 0.0 && dl[2] > 0.0))
                continue;
            r = fmax(dl[0] / dl[1], dl[1] / dl[2]);
            if (!(r < 1.0))
                continue;
            bound = dl[0] + dl[0] * r / (1.0 - r);
        }
        if (!(bound <= accept))
            continue;
        /* A k-cycle whose returns d apart (d a proper divisor of k) nearly
         * coincide is a d-cycle still settling (a return map that rotates
         * as it contracts): wait until the d-cycle is settled. */
        int alias = 0;
        for (int d = 1; d < k && !alias; d++)
            alias = k % d == 0 && ss_return_map_distance(m, state_back(m, 0), state_back(m, d)) <= fmax(SS_RETURN_MAP_ALIAS, grid);
        if (alias)
            return 0;
        out->k = k;
        out->period = t - ss_return_map_time(m, k);
        out->distance = dl[0];
        out->contraction = r;
        out->bound = bound;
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
