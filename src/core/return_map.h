/*
 * Internal: a periodic-orbit detector on a return map, independent of the
 * model. A model hands it its state at every return to a section (for the
 * strings: the state at each breakaway, w_bit = 0 and |H| = T_S, without
 * absolute angles), each entry tagged with a group (twists, speeds, PI
 * integral; for a distributed string: strains, velocities, ...) that is
 * scaled by its own largest magnitude. It keeps the last 3 k_max + 1 states
 * and, after each push, looks for the smallest k <= k_max whose iterates of
 * the k-th return map have settled: with delta_j the scaled distance
 * between returns n - j k and n - (j + 1) k (j = 0, 1, 2) and the observed
 * contraction r = max(delta_0/delta_1, delta_1/delta_2) < 1, the distance of
 * the last return from the fixed point is at most delta_0 r/(1 - r) if the
 * map contracts at that rate; a cycle is accepted when delta_0 plus that
 * bound is within the tolerance, or when all three distances are within a
 * thousandth of it (the rounding floor, where r is noise). A k-cycle whose
 * returns d apart (d a proper divisor of k) are within SS_RETURN_MAP_ALIAS
 * is taken for a d-cycle still settling, and not accepted. The rate is
 * observed, not proven: the report says so (docs/lumped.md). A model on a
 * time grid (the distributed string) pushes each return with the state one
 * step before it: per group, their scaled distance is the return's grid
 * floor. Two returns of one cycle are up to a step apart in phase, so when
 * all three distances are, in every group, within twice the largest floor
 * of the returns compared, the cycle repeats to the grid's resolution and
 * is accepted as at the rounding floor (on_grid, bound: the largest of
 * those distances).
 */
#ifndef STICKSLIP_RETURN_MAP_H
#define STICKSLIP_RETURN_MAP_H

#include <stddef.h>

#define SS_RETURN_MAP_GROUPS 6 /* the distributed string uses 6: twists, momenta, end speeds, PI integral, filters, LuGre z */
#define SS_RETURN_MAP_ALIAS 1e-3 /* a k-cycle with returns d | k apart this close is a d-cycle settling */
#define SS_RETURN_MAP_NOISE 1e-12 /* scaled distances below this are the states' rounding, not a convergence */
#define SS_RETURN_MAP_NEAR 0.1 /* a cycle still converging is within this (scaled) */

typedef struct ss_return_map {
    size_t size;       /* entries of a state */
    const int *group;  /* [size] group of each entry, 0 .. SS_RETURN_MAP_GROUPS - 1 */
    int k_max;
    double tol;
    int depth;          /* 3 k_max + 1 stored returns */
    long count;         /* returns pushed */
    double *states;     /* [depth * size] ring */
    double *times;      /* [depth] ring */
    double *floors;     /* [depth][SS_RETURN_MAP_GROUPS] ring: each return's grid floor per group (0: no grid) */
} ss_return_map;

typedef struct ss_return_cycle {
    int k;              /* returns in the cycle */
    double period;      /* time between returns n - k and n */
    double distance;    /* delta_0, scaled */
    double contraction; /* r, NAN when at the rounding floor */
    double bound;       /* delta_0 + delta_0 r/(1 - r), or max delta at the floor */
    int on_grid;        /* 1: accepted at the grid's resolution */
} ss_return_cycle;

/* 0, or -1 when out of memory. group is borrowed for the map's life. */
int ss_return_map_init(ss_return_map *m, size_t size, const int *group, int k_max, double tol);
void ss_return_map_free(ss_return_map *m);
/* Records the state x at a return at time t; 1 with *out filled when a
 * cycle is found (the smallest k), else 0. */
int ss_return_map_push(ss_return_map *m, double t, const double *x, ss_return_cycle *out);
/* As ss_return_map_push, for a return found on a time grid: x_step_before
 * is the state one step before x (NULL: no grid). */
int ss_return_map_push_on_grid(ss_return_map *m, double t, const double *x, const double *x_step_before,
                               ss_return_cycle *out);
/* The map's scaled distance between two states of its size. */
double ss_return_map_distance(const ss_return_map *m, const double *a, const double *b);
/* The scaled distance between the last return and return n - back. */
double ss_return_map_distance_back(const ss_return_map *m, long back);
/* A cycle still converging, not yet settled within the tolerance: among
 * the k <= k_max whose last three distances k apart shrink
 * (r = max(delta_0/delta_1, delta_1/delta_2) < 1), the one with the
 * smallest bound delta_0 + delta_0 r/(1 - r) (a smaller k when within a
 * factor 4 of it). 1 with *out filled (k, the period over the last k
 * returns, delta_0, r, the bound), else 0. The cycle it converges to has
 * k breakaways or a divisor of k. Distances at the rounding floor
 * (delta_0 <= SS_RETURN_MAP_NOISE) or a bound above SS_RETURN_MAP_NEAR do
 * not count as converging. */
int ss_return_map_settling(const ss_return_map *m, ss_return_cycle *out);
/* Time of return n - back (back < depth and <= count - 1). */
double ss_return_map_time(const ss_return_map *m, long back);

#endif
