/*
 * The top drive's speed over time from a config, for any string model
 * (ss_config_drive_profile in config_impl.h): drive.speed_file, read once
 * through ss_speed_profile_read_csv, is the imposed speed of drive.mode =
 * measured or a PI's scheduled set point; drive.acceleration_limit passes
 * the set point (or the imposed speed) through the slew-rate limiter from
 * rest at t = 0 (ss_speed_profile_slew), which makes it a speed over time
 * too (docs/control.md). The string that calls it owns the profile; the
 * drive points at it. The rules and messages are the lumped string's
 * (attach_speed_file and slew_limit in config_chain.c), which the
 * distributed string (config_distributed.c) shares through this file.
 */
#include <string.h>

#include "config/config_impl.h"
#include "config/settings.h"
#include "core/error.h"
#include "stickslip/model/drive.h"
#include "stickslip/model/speed_profile.h"

int ss_config_drive_profile(const ss_config *cfg, ss_drive *d, ss_speed_profile **owned, ss_error *err)
{
    const char *file = ss_config_text(cfg, SS_SET_DRIVE_SPEED_FILE);
    int slew = ss_config_is_set(cfg, "drive.acceleration_limit");
    if (file) {
        if (d->mode == SS_DRIVE_TORQUE)
            return ss_error_set(err, SS_ERR_INPUT, "drive.speed_file",
                                "drive.speed_file gives a speed over time: the drive's (drive.mode = measured) or a "
                                "PI's set point (drive.mode = pi); a torque drive has none");
        if (d->mode == SS_DRIVE_SPEED && strcmp(ss_config_name(cfg, SS_SET_DRIVE_MODE), "measured") != 0)
            return ss_error_set(err, SS_ERR_INPUT, "drive.speed_file",
                                "drive.speed_file with drive.mode = speed: write drive.mode = measured for a recorded "
                                "speed");
        int st = ss_speed_profile_read_csv(file, "drive.speed_file", owned, err);
        if (st)
            return st;
        d->profile = *owned;
        d->speed = (*owned)->speed[0];
    }
    if (!slew)
        return SS_OK;
    if (d->mode == SS_DRIVE_TORQUE)
        return ss_error_set(err, SS_ERR_INPUT, "drive.acceleration_limit",
                            "drive.acceleration_limit limits a set point or an imposed speed; a torque drive has none");
    double rate = ss_config_value_or(cfg, SS_SET_DRIVE_ACCELERATION_LIMIT, 0.0);
    ss_speed_profile *q = ss_speed_profile_slew(*owned, d->speed, 0.0, rate);
    if (!q)
        return ss_error_set(err, SS_ERR_NOMEM, "drive.acceleration_limit", "out of memory");
    ss_speed_profile_free(owned);
    *owned = q;
    d->profile = q;
    d->speed = q->speed[0];
    return SS_OK;
}
