/*
 * The lumped string as a value: allocation and validation of its nodes,
 * springs, dampers, drive and friction (src/chain/chain_impl.h). Running it
 * is src/chain/chain_run.c.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "chain/chain_impl.h"
#include "core/error.h"

ss_chain *ss_chain_create(size_t nodes)
{
    if (nodes < 2 || nodes > ((size_t)1 << 24))
        return NULL;
    ss_chain *c = calloc(1, sizeof *c);
    double *block = calloc(4 * nodes, sizeof *block);
    if (!c || !block) {
        free(c);
        free(block);
        return NULL;
    }
    c->nodes = nodes;
    c->inertia = block;
    c->stiffness = block + nodes;
    c->damping = block + 2 * nodes;
    c->ground_damping = block + 3 * nodes;
    c->friction.law = &ss_friction_coulomb;
    return c;
}

void ss_chain_free(ss_chain **chain)
{
    if (!chain || !*chain)
        return;
    free((*chain)->inertia);
    ss_speed_profile_free(&(*chain)->speed_profile);
    ss_speed_profile_free(&(*chain)->load);
    free((*chain)->switches);
    free(*chain);
    *chain = NULL;
}

static int check_array(const double *v, size_t count, size_t first, const char *name, int positive,
                       ss_error *err)
{
    for (size_t i = first; i < count; i++) {
        int bad = !isfinite(v[i]) || (positive ? !(v[i] > 0.0) : !(v[i] >= 0.0));
        if (bad) {
            char key[64];
            snprintf(key, sizeof key, "chain.%s.%zu", name, i + 1);
            return ss_error_set(err, SS_ERR_INPUT, key, "%s = %g: must be finite and %s", key, v[i],
                                positive ? "> 0" : ">= 0");
        }
    }
    return SS_OK;
}

static int check_number(double v, const char *key, int positive, ss_error *err)
{
    if (isfinite(v) && (positive ? v > 0.0 : v >= 0.0))
        return SS_OK;
    return ss_error_set(err, SS_ERR_INPUT, key, "%s = %g: must be finite and %s", key, v,
                        positive ? "> 0" : ">= 0");
}

int ss_chain_check(const ss_chain *c, ss_error *err)
{
    if (!c || c->nodes < 2 || !c->inertia)
        return ss_error_set(err, SS_ERR_INPUT, "chain", "the string needs at least two nodes (drive and bit)");
    size_t n = c->nodes;
    int speed = c->drive.mode == SS_DRIVE_SPEED;
    int st = check_array(c->inertia, n, speed ? 1 : 0, "inertia", 1, err);
    if (!st)
        st = check_array(c->stiffness, n - 1, 0, "stiffness", 1, err);
    if (!st)
        st = check_array(c->damping, n - 1, 0, "damping", 0, err);
    if (!st)
        st = check_array(c->ground_damping, n, 0, "ground_damping", 0, err);
    if (st)
        return st;
    switch (c->drive.mode) {
    case SS_DRIVE_SPEED:
        st = c->drive.profile ? ss_speed_profile_check(c->drive.profile, "drive.speed_file", err)
                              : check_number(c->drive.speed, "drive.speed", 1, err);
        if (!st && c->drive.profile && c->drive.speed != c->drive.profile->speed[0])
            st = ss_error_set(err, SS_ERR_INPUT, "drive.speed", "drive.speed %g rad/s: a measured drive starts at its "
                              "first speed, %g rad/s", c->drive.speed, c->drive.profile->speed[0]);
        if (!st)
            st = check_number(c->drive.torque_limit, "drive.torque_limit", 0, err);
        if (!st)
            st = check_number(c->drive.power_limit, "drive.power_limit", 0, err);
        if (!st && ss_drive_limited(&c->drive) && !(c->inertia[0] > 0.0))
            st = ss_error_set(err, SS_ERR_INPUT, "drive.inertia", "a speed drive with a limit needs the drive's inertia "
                              "(> 0): it turns freely at its limit");
        break;
    case SS_DRIVE_TORQUE:
        st = check_number(c->drive.torque, "drive.torque", 0, err);
        break;
    case SS_DRIVE_PI:
    case SS_DRIVE_ZTORQUE:
        st = c->drive.profile ? ss_speed_profile_check(c->drive.profile, "drive.speed_file", err)
                              : check_number(c->drive.speed, "drive.speed", 1, err);
        if (!st)
            st = check_number(c->drive.kp, "drive.kp", 0, err);
        if (!st)
            st = check_number(c->drive.ki, "drive.ki", 0, err);
        if (!st)
            st = check_number(c->drive.torque_limit, "drive.torque_limit", 0, err);
        if (!st)
            st = check_number(c->drive.power_limit, "drive.power_limit", 0, err);
        if (!st && c->drive.mode == SS_DRIVE_ZTORQUE) {
            st = check_number(c->drive.ztorque.gain, "drive.ztorque_gain", 0, err);
            if (!st)
                st = check_number(c->drive.ztorque.highpass, "drive.ztorque_highpass", 1, err);
            if (!st)
                st = check_number(c->drive.ztorque.lowpass, "drive.ztorque_lowpass", 1, err);
            if (!st)
                st = check_number(c->drive.ztorque.impedance, "drive.ztorque_impedance", 1, err);
        }
        break;
    default:
        return ss_error_set(err, SS_ERR_INPUT, "drive.mode", "drive mode %d: must be speed, torque, pi or ztorque",
                            c->drive.mode);
    }
    if (st)
        return st;
    for (size_t k = 0; k < c->n_switches; k++) {
        const ss_drive_switch *w = &c->switches[k];
        const ss_drive *d = &w->drive;
        if (!(w->t > (k ? c->switches[k - 1].t : 0.0)) || !isfinite(w->t))
            return ss_error_set(err, SS_ERR_INPUT, "drive.mode", "the drive's switch %zu at t = %g s: times must be "
                                "finite, > 0 and increasing", k + 1, w->t);
        if (d->mode != SS_DRIVE_SPEED && !ss_drive_is_pi(d))
            return ss_error_set(err, SS_ERR_INPUT, "drive.mode", "the drive's switch %zu: to speed, pi or ztorque only",
                                k + 1);
        if (ss_drive_has_filters(d) != ss_drive_has_filters(&c->drive) || !(d->kp >= 0.0) || !(d->ki >= 0.0) ||
            !isfinite(d->kp) || !isfinite(d->ki) || d->profile != c->drive.profile || d->speed != c->drive.speed)
            return ss_error_set(err, SS_ERR_INPUT, "drive.mode", "the drive's switch %zu: its gains must be finite and "
                                ">= 0, its filters, speed and profile the chain's drive's", k + 1);
        if (ss_drive_is_pi(d) && !(c->inertia[0] > 0.0))
            return ss_error_set(err, SS_ERR_INPUT, "drive.inertia", "the drive's switch %zu to a PI needs the drive's "
                                "inertia (> 0)", k + 1);
    }
    if (c->load) {
        st = ss_speed_profile_check(c->load, "bit.wob", err);
        for (size_t i = 0; !st && i < c->load->n; i++)
            if (!(c->load->speed[i] >= 0.0))
                st = ss_error_set(err, SS_ERR_INPUT, "bit.wob", "the bit's load factor %g at t = %g s: must be >= 0",
                                  c->load->speed[i], c->load->t[i]);
        if (st)
            return st;
    }
    const ss_friction *f = &c->friction;
    st = check_number(f->kinetic_torque, "friction.kinetic_torque", 0, err);
    if (!st)
        st = check_number(f->static_torque, "friction.static_torque", 0, err);
    if (st)
        return st;
    if (f->static_torque < f->kinetic_torque)
        return ss_error_set(err, SS_ERR_INPUT, "friction.static_torque",
                            "static torque %g N m is below the kinetic torque %g N m: must be >= it",
                            f->static_torque, f->kinetic_torque);
    if (ss_friction_law_of(f)->speed_dependent) {
        st = check_number(f->stribeck_speed, "friction.stribeck_speed", 1, err);
        if (st)
            return st;
    }
    if (ss_friction_states(f) > SS_FRICTION_MAX_STATES)
        return ss_error_set(err, SS_ERR_INPUT, "friction.law", "friction.law = %s: %zu internal states, at most %d",
                            ss_friction_law_of(f)->name, ss_friction_states(f), SS_FRICTION_MAX_STATES);
    if (ss_friction_law_of(f) == &ss_friction_lugre) {
        /* g(w) >= T_K divides z' (friction_lugre.c) */
        if (!(f->kinetic_torque > 0.0))
            return ss_error_set(err, SS_ERR_INPUT, "friction.kinetic_torque",
                                "friction.kinetic_torque = %g N m: friction.law = lugre needs T_K > 0", f->kinetic_torque);
        if (!st)
            st = check_number(f->bristle_stiffness, "friction.lugre_stiffness", 1, err);
        if (!st)
            st = check_number(f->bristle_damping, "friction.lugre_damping", 0, err);
        if (!st)
            st = check_number(f->viscous, "friction.lugre_viscous", 0, err);
        if (!st)
            st = check_number(f->stribeck_exponent, "friction.stribeck_exponent", 1, err);
        if (st)
            return st;
    }
    if (ss_friction_states(f) > 0) {
        st = check_number(f->stick_speed, "friction.stick_speed", 1, err);
        if (st)
            return st;
        if (c->load)
            return ss_error_set(err, SS_ERR_INPUT, "bit.wob",
                                "a schedule of the bit's load (bit.wob, bit.on_bottom) with friction.law = %s: not "
                                "supported (use coulomb or exponential)", ss_friction_law_of(f)->name);
    }
    return SS_OK;
}
