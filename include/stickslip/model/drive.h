/*
 * The top drive as every string model takes it (the lumped string of
 * include/stickslip/chain/chain.h, the distributed string of
 * include/stickslip/distributed/dstring.h): an imposed speed, a constant
 * motor torque on the drive's inertia, or a PI speed controller acting on
 * that inertia. The gains' tunings live with the config
 * (src/config/config_chain.c).
 */
#ifndef STICKSLIP_DRIVE_H
#define STICKSLIP_DRIVE_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

enum ss_drive_mode {
    SS_DRIVE_SPEED = 0,  /* the top turns at `speed` from t = 0 (the seed's rotary table) */
    SS_DRIVE_TORQUE = 1, /* constant motor torque `torque` on the drive's inertia */
    SS_DRIVE_PI = 2      /* motor torque kp (speed - w0) + ki * integral of (speed - w0) */
};

/* A drive speed measured over time (drive.mode = measured, a SPEED drive
 * whose speed follows it): n >= 2 points, times strictly increasing from
 * t[0] = 0, linear between them, held at the last speed after the last. */
typedef struct ss_speed_profile {
    size_t n;
    double *t;     /* [n] s */
    double *speed; /* [n] rad/s */
} ss_speed_profile;

typedef struct ss_drive {
    int mode;      /* enum ss_drive_mode */
    double speed;  /* SPEED: imposed speed (with a profile: its first); PI: set point; rad/s */
    double torque; /* TORQUE: motor torque, N m */
    double kp;     /* PI: proportional gain, N m s/rad */
    double ki;     /* PI: integral gain, N m/rad */
    const ss_speed_profile *profile; /* SPEED: the speed over time, PI: the set point over time (NULL: the
                                      * constant `speed`); not owned */
    double torque_limit; /* PI: the motor's torque limit, N m (0: none); at it the motor gives +-limit and
                          * the integral stops (anti-windup) */
} ss_drive;

#ifdef __cplusplus
}
#endif
#endif
