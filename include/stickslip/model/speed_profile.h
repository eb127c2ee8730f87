/*
 * A drive speed measured over time (drive.mode = measured, issue 13): read
 * from a CSV of the rig's recorded top-drive speed, and evaluated as the
 * drive model takes it, linear between the points and held after the last.
 * The type is ss_speed_profile (include/stickslip/model/drive.h).
 */
#ifndef STICKSLIP_SPEED_PROFILE_H
#define STICKSLIP_SPEED_PROFILE_H

#include <stddef.h>

#include "stickslip/core/status.h"
#include "stickslip/model/drive.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Reads a CSV with a time column (t or time, s unless its heading gives a
 * unit: "time[min]", "t_s") and a speed column (speed, rpm or drive_speed;
 * rad/s unless given: "speed[rpm]"), any order, other columns ignored;
 * times strictly increasing, at least two rows, speeds finite. The times
 * are taken from the first row's (the run's t = 0 is the first row).
 * SS_OK, or SS_ERR_INPUT "PATH:LINE: ..." with key `key`; free *out with
 * ss_speed_profile_free. */
int ss_speed_profile_read_csv(const char *path, const char *key, ss_speed_profile **out, ss_error *err);
void ss_speed_profile_free(ss_speed_profile **p);

/* The speed at time t (rad/s) and the slope of the piece t lies on (rad/s^2;
 * at a point, the piece after it; 0 after the last point). */
double ss_speed_profile_at(const ss_speed_profile *p, double t, double *slope);
/* The speed drive d is told to follow at time t: a speed drive's imposed
 * speed, a PI's or ZTorque's set point (its profile's, or the constant
 * d->speed); NAN for a torque drive. */
double ss_drive_set_point(const ss_drive *d, double t);
/* The first point's time strictly after t, or INFINITY after the last. */
double ss_speed_profile_next(const ss_speed_profile *p, double t);
/* The speed of p (or, p NULL, the constant `constant` from t = 0) as a
 * drive that changes its speed at most at `rate` (rad/s^2, > 0) gives it:
 * starting from y0 at t = 0, moving towards p at +-rate while behind it,
 * following it where p changes no faster. A new profile (free it with
 * ss_speed_profile_free), or NULL when out of memory. */
ss_speed_profile *ss_speed_profile_slew(const ss_speed_profile *p, double constant, double y0, double rate);
/* SS_OK when n >= 2, t[0] = 0, times increasing and finite (a time given
 * twice, never three times, is a step: the value jumps there, and at that
 * time the value is the second), speeds finite; else SS_ERR_INPUT naming
 * key. */
int ss_speed_profile_check(const ss_speed_profile *p, const char *key, ss_error *err);

#ifdef __cplusplus
}
#endif
#endif
