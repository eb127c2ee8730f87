/*
 * Internal: what src/config/config_chain.c needs of the config's storage (kept in
 * src/config/config.c): the sections as ss_section values, list values and names.
 */
#ifndef STICKSLIP_CONFIG_IMPL_H
#define STICKSLIP_CONFIG_IMPL_H

#include "stickslip/config/config.h"
#include "stickslip/model/string_model.h"

/* The sections with material defaults applied; *out malloc'd (free it). */
/* The first value of key id, or fallback when it is not set. */
double ss_config_value_or(const ss_config *cfg, size_t id, double fallback);
int ss_config_sections(const ss_config *cfg, ss_section **out, ss_error *err);
/* The values of list or number key `id` (enum ss_setting_id), NULL if unset. */
const double *ss_config_list(const ss_config *cfg, size_t id, size_t *n);
/* The name of NAME key `id`, or its default. */
const char *ss_config_name(const ss_config *cfg, size_t id);

/* How many survey stations survey.N are numbered (the highest N). */
size_t ss_config_station_count(const ss_config *cfg);
/* Every numeric value set, global keys then numbered ones ("section.2.od"),
 * with its setting id and whether it was written with a unit. */
typedef void (*ss_config_number_fn)(void *user, const char *key, size_t id, const double *v, size_t n,
                                    int unit_given);
void ss_config_each_number(const ss_config *cfg, ss_config_number_fn fn, void *user);
/* The text of TEXT key `id`, or NULL when not set. */
const char *ss_config_text(const ss_config *cfg, size_t id);

/* A row of a schedule (docs/control.md, section 7): at time t, key `id`
 * (SS_SET_DRIVE_RPM, SS_SET_BIT_WOB, SS_SET_BIT_ON_BOTTOM,
 * SS_SET_DRIVE_MODE; enum ss_setting_id) goes to `value` (in the key's
 * unit; on_bottom 1 or 0; the mode an enum ss_drive_mode),
 * linearly over `ramp` s (0: at once). */
typedef struct ss_schedule_row {
    double t, value, ramp;
    size_t id;
} ss_schedule_row;
/* Appends a row to the config's [schedule] (SS_OK or SS_ERR_NOMEM). */
int ss_config_schedule_append(ss_config *cfg, const ss_schedule_row *row, ss_error *err);
/* The [schedule] rows in the order given (NULL, *n = 0 when none). */
const ss_schedule_row *ss_config_schedule_rows(const ss_config *cfg, size_t *n);
/* A value of NUM key `key` written with or without a unit, in the key's
 * unit; no range check. SS_ERR_INPUT naming the key. */
int ss_config_quantity(const char *key, const char *text, double *v, ss_error *err);
/* One line of an INI [schedule]: "TIME = KEY VALUE [over RAMP]"
 * (src/config/config_schedule.c). */
int ss_config_schedule_line(ss_config *cfg, const char *time, const char *change, ss_error *err);
/* Every row of the config's schedule, [schedule] then run.schedule's file,
 * sorted by time (stable); *rows malloc'd (NULL when none). */
int ss_config_schedule_all(const ss_config *cfg, ss_schedule_row **rows, size_t *n, ss_error *err);
/* What the rows (ss_config_schedule_all's) make of a lumped string: the
 * drive's speed over time from speed0 (rad/s) and the bit's load factor
 * over time (NULL: no change of it is scheduled); free them with
 * ss_speed_profile_free. drive.mode rows are the caller's. */
struct ss_speed_profile;
int ss_config_schedule_profiles(const ss_config *cfg, const ss_schedule_row *rows, size_t n, const ss_params *p,
                                double speed0, struct ss_speed_profile **speed, struct ss_speed_profile **load,
                                ss_error *err);

/* The top drive of the config (drive.mode, drive.rpm, drive.torque, the PI
 * gains or their tuning) for any string model: impedance is Z of the top
 * section, drive_inertia the drive's, and first_mode gives the string's
 * first natural frequency (drive held, bit free) when a tuning needs it. */
struct ss_drive;
/* Z at the top of the lumped string, the tunings' impedance (docs/control.md):
 * J_p sqrt(G rho) of the top section, sqrt(k_0 J_1) of a [chain]'s first
 * element, sqrt(K J) of [lumped]. */
struct ss_chain;
int ss_config_top_impedance(const ss_config *cfg, const ss_params *p, const struct ss_chain *ch, double *impedance,
                            ss_error *err);
int ss_config_drive(const ss_config *cfg, const ss_params *p, double impedance, double drive_inertia,
                    int (*first_mode)(void *ctx, double *w1, ss_error *err), void *ctx, struct ss_drive *d,
                    ss_error *err);
/* The same for a mode a schedule switches to (speed, pi, ztorque): the
 * limits and ZTorque's keys may be the other mode's, and ZTorque's inner
 * loop is the stiff PI whatever drive.tuning says for the PI. */
int ss_config_drive_scheduled(const ss_config *cfg, const ss_params *p, double impedance, double drive_inertia,
                              int (*first_mode)(void *ctx, double *w1, ss_error *err), void *ctx, const char *mode,
                              struct ss_drive *d, ss_error *err);
/* drive.speed_file and drive.acceleration_limit on the drive d that
 * ss_config_drive made (src/config/config_drive_profile.c): the profile
 * read or slewed goes to *owned (NULL before; the string keeps it) and d
 * points at it. SS_OK (nothing to do without those keys) or an input error
 * naming the key. */
struct ss_speed_profile;
int ss_config_drive_profile(const ss_config *cfg, struct ss_drive *d, struct ss_speed_profile **owned,
                            ss_error *err);

#endif
