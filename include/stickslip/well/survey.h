/*
 * The well's path from its survey (issue 11): stations of measured depth,
 * inclination and azimuth, joined by the minimum-curvature method (each pair
 * of consecutive stations by the circular arc of constant curvature that is
 * tangent to both directions), giving the direction and the position at any
 * measured depth. The frame is (north, east, down); the surface is md 0 at
 * (0, 0, 0). When the first station is below the surface (md > 0) a surface
 * station md 0, inclination 0, the first station's azimuth is implied: the
 * tie-on is at the surface, and the path from it to the first station is
 * the minimum-curvature arc like any other. Reading a survey CSV is here too
 * (survey_csv.c).
 */
#ifndef STICKSLIP_SURVEY_H
#define STICKSLIP_SURVEY_H

#include <stddef.h>

#include "stickslip/core/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct ss_survey_station {
    double md;  /* measured depth, m */
    double inc; /* inclination from vertical, rad, 0..pi */
    double azi; /* azimuth, rad (any finite value) */
} ss_survey_station;

/* At most this many stations in a survey CSV. */
#define SS_SURVEY_MAX_STATIONS 100000

/* Checks stations as a user gave them: n == 0 is a vertical well (fine);
 * otherwise every value finite, md >= 0 and strictly increasing, inc within
 * [0, pi], and the last md >= string_length (the survey must reach the bit;
 * string_length <= 0 skips that check). Two consecutive stations (the
 * implied surface station included) may not point in opposite directions
 * (dogleg 180 degrees: no unique arc joins them). Keys in messages:
 * "survey.N.md", "survey.N.inc", "survey.N.azi" (N = 1-based station), or
 * "survey". 0, or SS_ERR_INPUT with err filled. */
int ss_survey_check(const ss_survey_station *st, size_t n, double string_length, ss_error *err);

/* Unit tangent t = (north, east, down) at md, by minimum curvature between
 * the stations bracketing md; beyond the last station the last direction
 * (the hole goes on straight), above md 0 the surface direction. n == 0:
 * vertical, (0, 0, 1). st must pass ss_survey_check. O(log n). */
void ss_survey_tangent(const ss_survey_station *st, size_t n, double md, double t[3]);

/* Inclination (0..pi) and azimuth (-pi..pi; 0 when t is vertical) of a unit
 * tangent t = (north, east, down), e.g. from ss_survey_tangent. */
void ss_survey_angles(const double t[3], double *inc, double *azi);

/* Position xyz = (north, east, tvd) at md by minimum curvature, from
 * (0, 0, 0) at md 0; straight along the end directions beyond the last
 * station and above md 0. st must pass ss_survey_check. O(n): it sums the
 * arcs from the surface. */
void ss_survey_position(const ss_survey_station *st, size_t n, double md, double xyz[3]);

/* Reads a survey CSV: the header `md_m,inc_deg,azi_deg`, then one station
 * per line, md in m, inclination and azimuth in degrees (converted to rad).
 * Blank lines, blanks around lines and fields, and lines starting with '#'
 * are ignored. At least one and at most SS_SURVEY_MAX_STATIONS stations.
 * The stations are checked as by ss_survey_check(..., 0.0, ...) (the string
 * length is the caller's to check). On success *out is a malloc'd array of
 * *n stations that the caller frees. Errors: SS_ERR_IO when the file cannot
 * be opened or read, SS_ERR_INPUT with one line "PATH:LINE: what is wrong",
 * SS_ERR_NOMEM; then *out is NULL and *n 0. */
int ss_survey_read_csv(const char *path, ss_survey_station **out, size_t *n, ss_error *err);

#ifdef __cplusplus
}
#endif
#endif
