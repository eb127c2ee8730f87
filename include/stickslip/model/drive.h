/*
 * The top drive as every string model takes it (the lumped string of
 * include/stickslip/chain/chain.h, the distributed string of
 * include/stickslip/distributed/dstring.h): an imposed speed, a constant
 * motor torque on the drive's inertia, a PI speed controller acting on
 * that inertia, or ZTorque (Dwars et al., SPE/IADC-173037-MS, 2015): the
 * same PI following a reference speed that gives way to the string's
 * torque at the surface, set point - k HP(LP(tau_s)) / zeta, so that the
 * top looks like a damper zeta / k to a torsional wave (docs/control.md,
 * section 6). The gains' tunings live with the config
 * (src/config/config_chain.c).
 */
#ifndef STICKSLIP_DRIVE_H
#define STICKSLIP_DRIVE_H

#include <float.h>
#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

enum ss_drive_mode {
    SS_DRIVE_SPEED = 0,  /* the top turns at `speed` from t = 0 (the seed's rotary table) */
    SS_DRIVE_TORQUE = 1, /* constant motor torque `torque` on the drive's inertia */
    SS_DRIVE_PI = 2,     /* motor torque kp (speed - w0) + ki * integral of (speed - w0) */
    SS_DRIVE_ZTORQUE = 3 /* the PI on the reference speed - k h / zeta, h = HP(LP(tau_s)) (ss_ztorque) */
};

/* ZTorque's filters: tau_s, the string's torque at the surface (what the
 * motor torque minus the drive inertia's J dw0/dt measures), through a
 * first-order low-pass w_l / (s + w_l) and a first-order high-pass
 * s / (s + w_h), corners w = 2 pi / T given by their periods T as the open
 * implementations do (NORCE's Simulator4nDOF: exp(-2 pi dt / T) a step). */
typedef struct ss_ztorque {
    double gain;      /* k, the fraction of the torque fed back (0.25; 1 absorbs a wave at the corners' middle) */
    double highpass;  /* T_h, s: the high-pass corner's period (20 s), which takes the mean torque out */
    double lowpass;   /* T_l, s: the low-pass corner's period (5 ms) */
    double impedance; /* zeta, N m s/rad: the characteristic impedance of the string at the top */
} ss_ztorque;

/* A speed over time: measured (drive.mode = measured, a SPEED drive whose
 * speed follows it), a PI's set point, or a schedule's (run.schedule);
 * also the bit's load factor of a schedule (ss_chain.load). n >= 2 points,
 * times increasing from t[0] = 0 (a time given twice is a step), linear
 * between them, held at the last value after the last. */
typedef struct ss_speed_profile {
    size_t n;
    double *t;     /* [n] s */
    double *speed; /* [n] rad/s */
} ss_speed_profile;

typedef struct ss_drive {
    int mode;      /* enum ss_drive_mode */
    double speed;  /* SPEED: imposed speed (with a profile: its first); PI: set point; rad/s */
    double torque; /* TORQUE: motor torque, N m */
    double kp;     /* PI, ZTORQUE: proportional gain, N m s/rad */
    double ki;     /* PI, ZTORQUE: integral gain, N m/rad */
    const ss_speed_profile *profile; /* SPEED: the speed over time, PI, ZTORQUE: the set point over time (NULL: the
                                      * constant `speed`); not owned */
    double torque_limit; /* SPEED, PI, ZTORQUE: the motor's torque limit, N m (0: none); at it the motor
                          * gives +-limit (a PI's integral holds the output there: anti-windup; a speed
                          * drive lets its speed go until it is back on its set speed) */
    double power_limit;  /* the same: the motor's power limit, W (0: none): |T_m w_0| <= it, so the torque
                          * limit at speed w_0 is min(torque_limit, power_limit / |w_0|) */
    ss_ztorque ztorque;  /* ZTORQUE: its filters (else unused) */
} ss_drive;

/* The drive carries ZTorque's filters (its torque sensor): they run, and
 * are part of the state, whatever the motor does at the moment (a torque
 * limit, a caller's command). */
static inline int ss_drive_has_filters(const ss_drive *d)
{
    return d->ztorque.impedance > 0.0;
}

/* The motor of a speed, PI or ZTorque drive has a torque or a power
 * limit (a speed drive at its limit no longer holds its speed). */
static inline int ss_drive_limited(const ss_drive *d)
{
    return d->mode != SS_DRIVE_TORQUE && (d->torque_limit > 0.0 || d->power_limit > 0.0);
}

/* The motor's torque limit at speed w0: torque_limit (0: none), and under
 * a power limit (0: none) no more than power_limit / |w0| (finite: |w0|
 * taken as at least 1e-300); *slope (may be NULL) gets dL/dw0, 0 where the
 * torque limit binds. DBL_MAX when neither limits. */
static inline double ss_drive_limit_at(double torque_limit, double power_limit, double w0, double *slope)
{
    double lim = torque_limit > 0.0 ? torque_limit : DBL_MAX, s = 0.0;
    if (power_limit > 0.0) {
        double a = w0 < 0.0 ? -w0 : w0;
        a = a > 1e-300 ? a : 1e-300;
        double by_power = power_limit / a;
        if (by_power < lim) {
            lim = by_power;
            s = -(w0 < 0.0 ? -1.0 : 1.0) * by_power / a;
        }
    }
    if (slope)
        *slope = s;
    return lim;
}

/* A PI speed loop acts (PI, or ZTorque's inner loop). */
static inline int ss_drive_is_pi(const ss_drive *d)
{
    return d->mode == SS_DRIVE_PI || d->mode == SS_DRIVE_ZTORQUE;
}

#ifdef __cplusplus
}
#endif
#endif
