/*
 * The top drive's impedance and reflection coefficient
 * (include/stickslip/control/impedance.h). Each drive mode is one row of
 * the table `controllers`: its name and its Z(omega), the torque per unit
 * speed it opposes to a small oscillation of the top, from the linearised
 * drive equation J dw/dt = T_motor(w) - T_string (drive.h). A new
 * controller is one function and one row here. The reflection r = (zeta - Z) / (zeta + Z) is that of a torsional
 * wave on a string of impedance zeta meeting an end of impedance Z (the
 * boundary condition of the wave equation at the top, the rule behind the
 * soft tuning of docs/lumped.md, section 3: Kyllingstad and Nessjoen,
 * SPE/IADC 119660, 2009); its complex division follows Smith's algorithm
 * (R. L. Smith, Algorithm 116, CACM 5(8), 1962) so that no |Z|^2 overflows.
 */
#include "stickslip/control/impedance.h"

#include <complex.h>
#include <math.h>
#include <stddef.h>

#include "core/error.h"

/* Z = kp + i (omega J - ki / omega): the motor's torque kp e + ki int e
 * (e the speed error) on the inertia J, with e = exp(i omega t). */
static void pi_impedance(const ss_drive *d, double inertia, double omega, double *re, double *im)
{
    *re = d->kp;
    *im = omega * inertia - d->ki / omega;
}

/* ZTorque: J s w = C (w_r - w) - tau with C = kp + ki / s the inner PI and
 * w_r = -(k / zeta) F tau the reference's answer to the sensed torque
 * (tau itself: T_m - J w'), F = HP LP; so tau = -Z w with
 * Z = (J s + C) / (1 + C k F / zeta), s = i omega. */
static void ztorque_impedance(const ss_drive *d, double inertia, double omega, double *re, double *im)
{
    const double two_pi = 6.283185307179586;
    const ss_ztorque *z = &d->ztorque;
    double complex s = I * omega, wh = two_pi / z->highpass, wl = two_pi / z->lowpass;
    double complex c = d->kp + d->ki / s;
    double complex f = s / (s + wh) * (wl / (s + wl));
    double complex zd = (inertia * s + c) / (1.0 + c * z->gain * f / z->impedance);
    *re = creal(zd);
    *im = cimag(zd);
}

/* A constant motor torque does not answer a speed change: the inertia alone, Z = i omega J. */
static void torque_impedance(const ss_drive *d, double inertia, double omega, double *re, double *im)
{
    (void)d;
    *re = 0.0;
    *im = omega * inertia;
}

/* The top is held at its speed whatever the string does: Z infinite. */
static void speed_impedance(const ss_drive *d, double inertia, double omega, double *re, double *im)
{
    (void)d;
    (void)inertia;
    (void)omega;
    *re = INFINITY;
    *im = 0.0;
}

static const struct controller {
    int mode;
    const char *name;
    void (*impedance)(const ss_drive *d, double inertia, double omega, double *re, double *im);
} controllers[] = {
    {SS_DRIVE_SPEED, "speed", speed_impedance},
    {SS_DRIVE_TORQUE, "torque", torque_impedance},
    {SS_DRIVE_PI, "pi", pi_impedance},
    {SS_DRIVE_ZTORQUE, "ztorque", ztorque_impedance},
};

static const struct controller *controller_of(int mode)
{
    for (size_t k = 0; k < sizeof controllers / sizeof controllers[0]; k++)
        if (controllers[k].mode == mode)
            return &controllers[k];
    return NULL;
}

const char *ss_drive_mode_name(int mode)
{
    const struct controller *c = controller_of(mode);
    return c ? c->name : NULL;
}

int ss_drive_impedance(const ss_drive *d, double drive_inertia, double omega, double *re, double *im, ss_error *err)
{
    const struct controller *c = d ? controller_of(d->mode) : NULL;
    if (!c)
        return ss_error_set(err, SS_ERR_INPUT, "drive.mode", "drive mode %d: not one of speed, torque, pi, ztorque",
                            d ? d->mode : -1);
    if (!(omega > 0.0) || !isfinite(omega))
        return ss_error_set(err, SS_ERR_INPUT, "", "frequency omega = %g rad/s: must be finite and > 0", omega);
    if (d->mode != SS_DRIVE_SPEED && (!(drive_inertia >= 0.0) || !isfinite(drive_inertia)))
        return ss_error_set(err, SS_ERR_INPUT, "drive.inertia", "drive inertia %g kg m^2: must be finite and >= 0",
                            drive_inertia);
    if (ss_drive_is_pi(d) && !(d->kp >= 0.0 && d->ki >= 0.0 && isfinite(d->kp) && isfinite(d->ki)))
        return ss_error_set(err, SS_ERR_INPUT, "drive.kp", "PI gains kp = %g N m s/rad, ki = %g N m/rad: must be finite and >= 0",
                            d->kp, d->ki);
    const ss_ztorque *z = &d->ztorque;
    if (d->mode == SS_DRIVE_ZTORQUE &&
        !(z->gain >= 0.0 && isfinite(z->gain) && z->highpass > 0.0 && isfinite(z->highpass) && z->lowpass > 0.0 &&
          isfinite(z->lowpass) && z->impedance > 0.0 && isfinite(z->impedance)))
        return ss_error_set(err, SS_ERR_INPUT, "drive.ztorque_gain",
                            "ZTorque k = %g, periods %g s and %g s, zeta = %g N m s/rad: k must be finite and >= 0, "
                            "the rest finite and > 0",
                            z->gain, z->highpass, z->lowpass, z->impedance);
    c->impedance(d, drive_inertia, omega, re, im);
    return SS_OK;
}

/* (a + i b) / (c + i d) by Smith's algorithm. */
static void complex_divide(double a, double b, double c, double d, double *re, double *im)
{
    if (fabs(c) >= fabs(d)) {
        double q = d / c, den = c + d * q;
        *re = (a + b * q) / den;
        *im = (b - a * q) / den;
    } else {
        double q = c / d, den = c * q + d;
        *re = (a * q + b) / den;
        *im = (b * q - a) / den;
    }
}

int ss_drive_reflection(const ss_drive *d, double drive_inertia, double zeta, double omega, double *re, double *im,
                        double *magnitude, ss_error *err)
{
    if (!(zeta > 0.0) || !isfinite(zeta))
        return ss_error_set(err, SS_ERR_INPUT, "", "string impedance zeta = %g N m s/rad: must be finite and > 0",
                            zeta);
    double zr, zi;
    int st = ss_drive_impedance(d, drive_inertia, omega, &zr, &zi, err);
    if (st)
        return st;
    double rr, ri, m;
    if (isinf(zr) || isinf(zi)) { /* an infinite impedance holds the end: r = -1 */
        rr = -1.0;
        ri = 0.0;
        m = 1.0;
    } else {
        complex_divide(zeta - zr, -zi, zeta + zr, zi, &rr, &ri);
        /* |zeta - Z| / |zeta + Z|: exactly 1 when Re Z = 0 */
        m = hypot(zeta - zr, zi) / hypot(zeta + zr, zi);
    }
    if (re)
        *re = rr;
    if (im)
        *im = ri;
    if (magnitude)
        *magnitude = m;
    return SS_OK;
}
