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
/* drive.speed_file and drive.acceleration_limit on the drive d that
 * ss_config_drive made (src/config/config_drive_profile.c): the profile
 * read or slewed goes to *owned (NULL before; the string keeps it) and d
 * points at it. SS_OK (nothing to do without those keys) or an input error
 * naming the key. */
struct ss_speed_profile;
int ss_config_drive_profile(const ss_config *cfg, struct ss_drive *d, struct ss_speed_profile **owned,
                            ss_error *err);

#endif
