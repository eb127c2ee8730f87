/*
 * The sliding certificate of the distributed string (dstring_impl.h,
 * docs/distributed.md "Verdicts"). While every node with contact and the
 * bit (when it has friction) slide forward, the scheme is affine: its
 * deviation from the steady sliding state (every node at the drive's
 * steady speed W, the torque in segment j from the bit up,
 * tau_{k-1} = tau_k + C_k W + Fk_k) evolves linearly. Its energy
 *     E = dt sum_j (da_j^2 + db_j^2) / 4Z_j + V_top + V_bit
 * (the packets in flight, and the ends' storage J dw^2/2 of their inertia
 * and ki dI^2/2 of the PI integral) never grows: a massless node scatters
 * the waves with loss C dw^2 exactly, a speed drive reflects them without
 * loss, and an end with inertia is passive by construction (it takes the
 * arriving packet over the step and sends back the step's mean of what it
 * emits: dstring_impl.h). Then a node's speed can move from W by at most
 * (dw <= (|da| + |db|)/(Zu + Zd + C) <= sqrt(4 E (Zu + Zd)/dt)/(Zu + Zd + C)),
 * and once E is below the level at which that stays under W - stick_speed
 * for every node with contact and for the bit, nothing sticks again.
 * The bit with inertia moves by at most max(sqrt(2E/J), |da|/(Z + C)) over
 * a step. A speed-dependent bit law (its deviation is not linear), a drive
 * speed or set point over time, a motor torque limit (at it the drive is
 * not the linear PI) and a steady speed at or below stick_speed give no
 * certificate, nor does ZTorque (its filters store no energy of the PI's
 * form): such runs end by a cycle, irregular or undecided.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "distributed/dstring_impl.h"

int ss_dstring_certificate_init(const ss_dstring *s, ss_dstring_certificate *c)
{
    memset(c, 0, sizeof *c);
    size_t n = s->nodes;
    c->nodes = n;
    c->tau = NULL;
    if (ss_friction_law_of(&s->bit)->speed_dependent)
        return 0; /* the bit's deviation is not linear */
    if ((s->drive.mode != SS_DRIVE_TORQUE && s->drive.profile) || s->drive.torque_limit > 0.0 ||
        s->drive.power_limit > 0.0 || ss_drive_has_filters(&s->drive) || s->n_switches)
        return 0; /* a speed over time has no steady state; a motor at its limit is not the linear PI; ZTorque's
                   * filters have no energy of the PI's form */
    /* The steady torque at the top, A0 + A1 W, from the bit up. */
    double A0 = s->bit.kinetic_torque, A1 = s->bit_damping;
    for (size_t k = 1; k + 1 < n; k++) {
        A0 += s->contact_kinetic[k];
        A1 += s->drag[k];
    }
    double W;
    c->speed_drive = s->drive.mode == SS_DRIVE_SPEED;
    if (c->speed_drive) {
        W = s->drive.speed;
    } else {
        ss_drive_map dm;
        ss_dstring_drive_map(s, &dm);
        if (dm.ki > 0.0)
            W = dm.set_point;
        else /* kp (set - W) + torque = c W + A0 + A1 W */
            W = (dm.kp * dm.set_point + dm.u_torque - A0) / (dm.kp + s->drive_damping + A1);
        c->drive_ki = dm.ki;
        c->integral = dm.ki > 0.0 ? (s->drive_damping * W + A0 + A1 * W) / dm.ki : 0.0;
    }
    if (!(W > s->stick_speed) || !isfinite(W))
        return 0;
    c->tau = malloc((n - 1) * sizeof *c->tau);
    if (!c->tau)
        return -1;
    /* the steady torques, segment n-2 (above the bit) up to 0 */
    double tau = s->bit.kinetic_torque + s->bit_damping * W;
    for (size_t j = n - 1; j-- > 0;) {
        c->tau[j] = tau;
        tau += s->drag[j] * W + s->contact_kinetic[j]; /* node j, above segment j */
    }
    c->speed = W;
    /* the energy below which nothing can stick */
    double margin = W - s->stick_speed, level = INFINITY;
    for (size_t k = 1; k + 1 < n; k++) {
        if (!(s->contact_static[k] > 0.0))
            continue;
        double zs = s->impedance[k - 1] + s->impedance[k], r = zs + s->drag[k];
        level = fmin(level, s->step * margin * margin * r * r / (4.0 * zs));
    }
    if (s->bit.static_torque > 0.0) {
        double Z = s->impedance[n - 2], R = Z + s->bit_damping;
        double by_wave = s->step * margin * margin * R * R / (4.0 * Z);
        level = fmin(level, s->bit_inertia > 0.0 ? fmin(by_wave, 0.5 * s->bit_inertia * margin * margin) : by_wave);
    }
    c->level = level;
    c->ready = 1;
    return 0;
}

void ss_dstring_certificate_free(ss_dstring_certificate *c)
{
    free(c->tau);
    c->tau = NULL;
}

int ss_dstring_certified(const ss_dstring *s, const ss_dstring_certificate *c, const ss_dstring_probe *p)
{
    if (!c->ready || p->stuck)
        return 0;
    size_t n = s->nodes;
    if (s->bit.static_torque > 0.0 && p->bit_sigma != 1)
        return 0;
    for (size_t k = 1; k + 1 < n; k++)
        if (s->contact_static[k] > 0.0 && p->state[k] != 1.0)
            return 0;
    double W = c->speed, e = 0.0;
    for (size_t j = 0; j + 1 < n; j++) {
        double Z = s->impedance[j];
        double da = p->a[j] - (c->tau[j] + Z * W), db = p->b[j + 1] - (c->tau[j] - Z * W);
        e += (da * da + db * db) / (4.0 * Z);
    }
    e *= s->step;
    if (!c->speed_drive) {
        double dw = p->drive[0] - W, di = p->drive[1] - c->integral;
        e += 0.5 * s->drive_inertia * dw * dw + 0.5 * c->drive_ki * di * di;
    }
    if (s->bit_inertia > 0.0) {
        double dw = p->bit_speed - W;
        e += 0.5 * s->bit_inertia * dw * dw;
    }
    /* a margin of rounding on the energy's sum */
    return e < (1.0 - 1e-9) * c->level;
}
