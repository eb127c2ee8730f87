/*
 * The distributed string as a value: allocation and validation of its grid
 * (impedances, depths, contact friction and drag per node), its top drive
 * and its bit (include/stickslip/distributed/dstring.h). Running it is
 * src/distributed/dstring_run.c; building it from a config and a survey is
 * src/config/config_distributed.c.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "core/error.h"
#include "stickslip/distributed/dstring.h"

#define DSTRING_MAX_NODES ((size_t)1 << 26)

ss_dstring *ss_dstring_create(size_t nodes)
{
    if (nodes < 3 || nodes > DSTRING_MAX_NODES)
        return NULL;
    ss_dstring *s = calloc(1, sizeof *s);
    double *block = calloc(5 * nodes, sizeof *block);
    if (!s || !block) {
        free(s);
        free(block);
        return NULL;
    }
    s->nodes = nodes;
    s->impedance = block;
    s->md = block + nodes;
    s->contact_static = block + 2 * nodes;
    s->contact_kinetic = block + 3 * nodes;
    s->drag = block + 4 * nodes;
    s->bit.law = &ss_friction_coulomb;
    return s;
}

void ss_dstring_free(ss_dstring **s)
{
    if (!s || !*s)
        return;
    free((*s)->impedance);
    ss_speed_profile_free(&(*s)->speed_profile);
    ss_speed_profile_free(&(*s)->load);
    free((*s)->switches);
    free(*s);
    *s = NULL;
}

static int check_value(double v, const char *key, int positive, ss_error *err)
{
    if (isfinite(v) && (positive ? v > 0.0 : v >= 0.0))
        return SS_OK;
    return ss_error_set(err, SS_ERR_INPUT, key, "%s = %g: must be finite and %s", key, v, positive ? "> 0" : ">= 0");
}

static int check_entry(const double *v, size_t i, const char *name, int positive, ss_error *err)
{
    if (isfinite(v[i]) && (positive ? v[i] > 0.0 : v[i] >= 0.0))
        return SS_OK;
    char key[64];
    snprintf(key, sizeof key, "dstring.%s.%zu", name, i + 1);
    return check_value(v[i], key, positive, err);
}

/* The drive's switches (a schedule's drive.mode): increasing times > 0,
 * to speed, pi or ztorque, each sharing the drive's speed, profile and
 * filters; a PI needs the drive's inertia. ZTorque's filters are stepped
 * under every drive of such a run but a speed drive with a limit (its
 * steps on its speed hold no filters): that pair is refused. */
static int check_switches(const ss_dstring *s, ss_error *err)
{
    int filters = ss_drive_has_filters(&s->drive);
    int limited_speed = s->drive.mode == SS_DRIVE_SPEED && ss_drive_limited(&s->drive);
    for (size_t k = 0; k < s->n_switches; k++) {
        const ss_drive_switch *w = &s->switches[k];
        const ss_drive *d = &w->drive;
        if (!(w->t > (k ? s->switches[k - 1].t : 0.0)) || !isfinite(w->t))
            return ss_error_set(err, SS_ERR_INPUT, "drive.mode", "the drive's switch %zu at t = %g s: times must be "
                                "finite, > 0 and increasing", k + 1, w->t);
        if (d->mode != SS_DRIVE_SPEED && !ss_drive_is_pi(d))
            return ss_error_set(err, SS_ERR_INPUT, "drive.mode", "the drive's switch %zu: to speed, pi or ztorque only",
                                k + 1);
        if (s->drive.mode == SS_DRIVE_TORQUE)
            return ss_error_set(err, SS_ERR_INPUT, "drive.mode", "the drive's switch %zu: a torque drive has no "
                                "speed loop to switch", k + 1);
        if (ss_drive_has_filters(d) != filters || !(d->kp >= 0.0) || !(d->ki >= 0.0) || !isfinite(d->kp) ||
            !isfinite(d->ki) || !(d->torque_limit >= 0.0) || !(d->power_limit >= 0.0) || d->profile != s->drive.profile ||
            d->speed != s->drive.speed)
            return ss_error_set(err, SS_ERR_INPUT, "drive.mode", "the drive's switch %zu: its gains and limits must be "
                                "finite and >= 0, its filters, speed and profile the string's drive's", k + 1);
        if (ss_drive_is_pi(d) && !(s->drive_inertia > 0.0))
            return ss_error_set(err, SS_ERR_INPUT, "drive.inertia", "the drive's switch %zu to a PI needs the drive's "
                                "inertia (> 0)", k + 1);
        if (d->mode == SS_DRIVE_SPEED && ss_drive_limited(d) && !(s->drive_inertia > 0.0))
            return ss_error_set(err, SS_ERR_INPUT, "drive.inertia", "the drive's switch %zu to a speed drive with a "
                                "limit needs the drive's inertia (> 0)", k + 1);
        limited_speed |= d->mode == SS_DRIVE_SPEED && ss_drive_limited(d);
    }
    if (s->n_switches && filters && limited_speed)
        return ss_error_set(err, SS_ERR_INPUT, "drive.mode",
                            "a drive.mode schedule with ztorque and a speed drive with a limit (drive.torque_limit, "
                            "drive.power_limit) on the distributed string: the limited speed drive's steps do not "
                            "carry ZTorque's filters; drop the limit or the speed row, or use string.model = lumped");
    return SS_OK;
}

int ss_dstring_check(const ss_dstring *s, ss_error *err)
{
    if (!s || s->nodes < 3 || !s->impedance)
        return ss_error_set(err, SS_ERR_INPUT, "dstring", "the string needs at least three nodes (drive, one cell, bit)");
    size_t n = s->nodes;
    int st = check_value(s->step, "dstring.step", 1, err);
    for (size_t i = 0; !st && i + 1 < n; i++)
        st = check_entry(s->impedance, i, "impedance", 1, err);
    for (size_t i = 0; !st && i < n; i++) {
        if ((st = check_entry(s->contact_static, i, "contact_static", 0, err)) ||
            (st = check_entry(s->contact_kinetic, i, "contact_kinetic", 0, err)) ||
            (st = check_entry(s->drag, i, "drag", 0, err)))
            break;
        if (!isfinite(s->md[i]) || (i > 0 && !(s->md[i] > s->md[i - 1])))
            return ss_error_set(err, SS_ERR_INPUT, "dstring.md", "node %zu at md %g m: depths must increase", i + 1,
                                s->md[i]);
        if (s->contact_kinetic[i] > s->contact_static[i])
            return ss_error_set(err, SS_ERR_INPUT, "contact.mu_k",
                                "node %zu: kinetic contact torque %g N m above its static limit %g N m", i + 1,
                                s->contact_kinetic[i], s->contact_static[i]);
    }
    if (st)
        return st;
    if (s->contact_static[0] != 0.0 || s->contact_static[n - 1] != 0.0 || s->drag[0] != 0.0 || s->drag[n - 1] != 0.0)
        return ss_error_set(err, SS_ERR_INPUT, "dstring", "the end nodes carry no contact friction or drag "
                            "(their half cells' go to the nodes next to them)");
    if ((st = check_value(s->stick_speed, "contact.stick_speed", 0, err)) ||
        (st = check_value(s->drive_damping, "drive.damping", 0, err)) ||
        (st = check_value(s->bit_inertia, "bit.inertia", 0, err)) ||
        (st = check_value(s->bit_damping, "bit.damping", 0, err)))
        return st;
    const ss_speed_profile *profile = s->drive.mode == SS_DRIVE_TORQUE ? NULL : s->drive.profile;
    if (profile && (st = ss_speed_profile_check(profile, "drive.speed_file", err)))
        return st;
    if (s->load && (st = ss_speed_profile_check(s->load, "run.schedule", err)))
        return st;
    for (size_t i = 0; s->load && i < s->load->n; i++)
        if (!(s->load->speed[i] >= 0.0))
            return ss_error_set(err, SS_ERR_INPUT, "run.schedule",
                                "the bit's load factor %g at t = %g s: must be >= 0", s->load->speed[i], s->load->t[i]);
    if (s->drive.torque_limit != 0.0 && s->drive.mode == SS_DRIVE_TORQUE)
        return ss_error_set(err, SS_ERR_INPUT, "drive.torque_limit",
                            "drive.torque_limit limits a speed or PI drive's motor; a torque drive (drive.mode = "
                            "torque) gives its drive.torque");
    if (s->drive.power_limit != 0.0 && s->drive.mode == SS_DRIVE_TORQUE)
        return ss_error_set(err, SS_ERR_INPUT, "drive.power_limit",
                            "drive.power_limit limits a speed or PI drive's motor; a torque drive (drive.mode = "
                            "torque) gives its drive.torque");
    switch (s->drive.mode) {
    case SS_DRIVE_SPEED:
        st = profile ? SS_OK : check_value(s->drive.speed, "drive.speed", 1, err);
        if (!st && (s->drive.torque_limit != 0.0 || s->drive.power_limit != 0.0)) {
            /* at its limit the drive turns freely: its inertia matters */
            if (!(st = check_value(s->drive.torque_limit, "drive.torque_limit", 0, err)) &&
                !(st = check_value(s->drive.power_limit, "drive.power_limit", 0, err)) &&
                !(s->drive_inertia > 0.0))
                st = ss_error_set(err, SS_ERR_INPUT, "drive.inertia",
                                  "drive.inertia is missing: a speed drive with a limit (drive.torque_limit, "
                                  "drive.power_limit) turns freely at it, and needs the top drive's inertia (kg m^2)");
        }
        break;
    case SS_DRIVE_TORQUE:
        if (!(st = check_value(s->drive_inertia, "drive.inertia", 1, err)))
            st = check_value(s->drive.torque, "drive.torque", 0, err);
        break;
    case SS_DRIVE_PI:
    case SS_DRIVE_ZTORQUE:
        if (!(st = check_value(s->drive_inertia, "drive.inertia", 1, err)) &&
            !(st = profile ? SS_OK : check_value(s->drive.speed, "drive.speed", 1, err)) &&
            !(st = check_value(s->drive.kp, "drive.kp", 0, err)) &&
            !(st = check_value(s->drive.ki, "drive.ki", 0, err)) &&
            !(st = check_value(s->drive.torque_limit, "drive.torque_limit", 0, err)))
            st = check_value(s->drive.power_limit, "drive.power_limit", 0, err);
        if (!st && s->drive.mode == SS_DRIVE_ZTORQUE &&
            !(st = check_value(s->drive.ztorque.gain, "drive.ztorque_gain", 0, err)) &&
            !(st = check_value(s->drive.ztorque.highpass, "drive.ztorque_highpass", 1, err)) &&
            !(st = check_value(s->drive.ztorque.lowpass, "drive.ztorque_lowpass", 1, err)))
            st = check_value(s->drive.ztorque.impedance, "drive.ztorque_impedance", 1, err);
        break;
    default:
        return ss_error_set(err, SS_ERR_INPUT, "drive.mode", "drive mode %d: must be speed, torque, pi or ztorque",
                            s->drive.mode);
    }
    if (st || (st = check_switches(s, err)))
        return st;
    const ss_friction *f = &s->bit;
    if ((st = check_value(f->kinetic_torque, "friction.kinetic_torque", 0, err)) ||
        (st = check_value(f->static_torque, "friction.static_torque", 0, err)))
        return st;
    if (f->static_torque < f->kinetic_torque)
        return ss_error_set(err, SS_ERR_INPUT, "friction.static_torque",
                            "static torque %g N m is below the kinetic torque %g N m: must be >= it",
                            f->static_torque, f->kinetic_torque);
    if (ss_friction_law_of(f)->speed_dependent) {
        if (!(s->bit_inertia > 0.0))
            return ss_error_set(err, SS_ERR_INPUT, "bit.inertia",
                                "friction.law = %s needs bit.inertia > 0 on the distributed string (a massless bit "
                                "under a speed-weakening law has no unique speed)",
                                ss_friction_law_of(f)->name);
        if (!(isfinite(f->stribeck_speed) && f->stribeck_speed > 0.0))
            return check_value(f->stribeck_speed, "friction.stribeck_speed", 1, err);
        if (ss_friction_states(f) > 0) {
            /* LuGre (the only law with memory): its bit is integrated
             * implicitly (dstring_ends.c), whatever its time scales */
            if (ss_friction_law_of(f) != &ss_friction_lugre)
                return ss_error_set(err, SS_ERR_INPUT, "friction.law",
                                    "friction.law = %s: the distributed string's bit takes coulomb, exponential or "
                                    "lugre", ss_friction_law_of(f)->name);
            if (!(f->kinetic_torque > 0.0))
                return ss_error_set(err, SS_ERR_INPUT, "friction.kinetic_torque",
                                    "friction.kinetic_torque = %g N m: friction.law = lugre needs T_K > 0 (off bottom "
                                    "the bit has no friction: use coulomb)",
                                    f->kinetic_torque);
            if ((st = check_value(f->bristle_stiffness, "friction.lugre_stiffness", 1, err)) ||
                (st = check_value(f->bristle_damping, "friction.lugre_damping", 0, err)) ||
                (st = check_value(f->viscous, "friction.lugre_viscous", 0, err)) ||
                (st = check_value(f->stribeck_exponent, "friction.stribeck_exponent", 1, err)) ||
                (st = check_value(f->stick_speed, "friction.stick_speed", 1, err)))
                return st;
            if (s->load)
                return ss_error_set(err, SS_ERR_INPUT, "bit.wob",
                                    "a schedule of the bit's load (bit.wob, bit.on_bottom) with friction.law = lugre: "
                                    "not supported (use coulomb or exponential)");
            return SS_OK;
        }
        /* its slip is integrated in substeps of 1/128 of the bit's time scale
         * (dstring_ends.c): a time scale far below the step would need
         * thousands of them a step */
        double rate = (s->impedance[n - 2] + s->bit_damping +
                       fabs(ss_friction_law_of(f)->kinetic_slope(f, 0.0))) / s->bit_inertia;
        if (!(rate * s->step <= 32.0))
            return ss_error_set(err, SS_ERR_INPUT, "bit.inertia",
                                "bit.inertia = %g kg m^2: under friction.law = %s the bit's time scale %.3g s is below "
                                "1/32 of the grid's step %.3g s (too many Runge-Kutta substeps): give a larger "
                                "bit.inertia, a shorter string.cell_length, or the Coulomb law",
                                s->bit_inertia, ss_friction_law_of(f)->name, 1.0 / rate, s->step);
    }
    return SS_OK;
}

double ss_dstring_view_torque(const ss_dstring_view *v, size_t k)
{
    /* Just above node k, tau = (a_in + b_out) / 2: a_in = a_prev[k-1]
     * arrived now, b_out = b[k] leaves now (their difference is 2 Z w).
     * Just below the drive: (a[0] + b_prev[1]) / 2. */
    if (k == 0)
        return 0.5 * (v->a[0] + v->b_prev[1]);
    return 0.5 * (v->a_prev[k - 1] + v->b[k]);
}
