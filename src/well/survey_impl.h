/*
 * Internal: one arc of the minimum-curvature path between two consecutive
 * stations (the implied surface station included), as survey.c builds it
 * and soft_string.c walks it: the ends, their unit tangents, the dogleg
 * angle, the binormal of the arc's plane and the position at its start.
 * An arc with beta == 0 is straight (md1 may then be +inf: the hole beyond
 * the last station).
 */
#ifndef STICKSLIP_SURVEY_IMPL_H
#define STICKSLIP_SURVEY_IMPL_H

#include <stddef.h>

#include "stickslip/well/survey.h"

typedef struct ss_survey_arc {
    double md0, md1;     /* measured depths of the ends, m */
    double t0[3], t1[3]; /* unit tangents at the ends (north, east, down) */
    double beta;         /* dogleg angle, rad, 0..pi */
    double b[3];         /* unit binormal t0 x t1 / |t0 x t1|, 0 when straight */
    double r0[3];        /* position at md0 (north, east, tvd), m */
} ss_survey_arc;

/* Number of stations counting the implied surface station (0 when n == 0);
 * the arcs are 0 .. count - 2, every effective station's md is the start
 * of one arc except the last. */
size_t ss_survey_station_count(const ss_survey_station *st, size_t n);
/* Effective station i (0 the surface one when implied). */
ss_survey_station ss_survey_station_at(const ss_survey_station *st, size_t n, size_t i);
/* Arc i from effective station i to i + 1 (i + 1 == count: the straight
 * tail beyond the last station, md1 = +inf), starting at position r0. */
void ss_survey_arc_make(const ss_survey_station *st, size_t n, size_t i, const double r0[3],
                        ss_survey_arc *arc);
/* Unit tangent, position and the tangent's derivative d t / d md (its
 * length is the curvature beta / (md1 - md0)) at md in [md0, md1]. */
void ss_survey_arc_tangent(const ss_survey_arc *arc, double md, double t[3]);
void ss_survey_arc_position(const ss_survey_arc *arc, double md, double xyz[3]);
void ss_survey_arc_bend(const ss_survey_arc *arc, double md, double dt[3]);
/* The check of ss_survey_check that also says which station failed
 * (*bad = 0-based index into st, or n for the whole survey). */
int ss_survey_check_at(const ss_survey_station *st, size_t n, double string_length, size_t *bad, ss_error *err);

#endif
