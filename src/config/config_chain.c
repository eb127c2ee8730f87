/*
 * From a config to the lumped string (ss_config_chain): the chain's nodes and
 * springs, its dampers, the top drive and the bit friction law, and the
 * solver keys (ss_config_solver). docs/lumped.md gives the rules:
 *  - damping.ratio / damping.coefficient define c on the pendulum's
 *    equivalents (Eq. 16). kelvin-voigt (the lumped default) puts
 *    c_e = (c/K) k_e in parallel with every spring: stiffness-proportional
 *    (Rayleigh) damping whose series sum is c on K again. viscous-bit puts c
 *    between the bit and the ground. The paper's reading has no chain form.
 *  - the pendulum under a law with memory (LuGre, no closed form) is its
 *    one-element chain (ss_params.pendulum_chain): J, K, c on the spring
 *    (paper, kelvin-voigt) or at the bit (viscous-bit), the table's speed.
 *  - string.mass_damping alpha adds alpha J_i from every node below the
 *    drive to the ground: with kelvin-voigt this is Rayleigh damping
 *    alpha M + beta K, beta = c/K.
 *  - the PI drive's soft (= softspeed) tuning is the impedance match of the
 *    "soft torque" idea (docs/control.md): kp = a Z, Z = J_p sqrt(G rho) of
 *    the top section, a = drive.impedance_fraction (1), and ki = J_td w_t^2,
 *    which cancels the drive inertia's reactance at w_t = 2 pi
 *    drive.tune_frequency, by default w1, the string's first natural
 *    frequency with the drive held and the bit free; there the drive is a
 *    damper a Z and reflects (1 - a)/(1 + a) of a wave. stiff is kp = 100 Z
 *    (the drive reflects 98 % of a torsional wave) and ki = kp w1.
 *  - ztorque is the stiff PI on a reference that gives way to the sensed
 *    string torque (drive.h, docs/control.md section 6): zeta = Z of the
 *    top section, k = drive.ztorque_gain (0.25), filter corner periods
 *    drive.ztorque_highpass (20 s) and drive.ztorque_lowpass (5 ms), the
 *    defaults of NORCE's Simulator4nDOF.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "config/config_impl.h"
#include "core/error.h"
#include "config/settings.h"
#include "stickslip/chain/chain.h"

int ss_config_top_impedance(const ss_config *cfg, const ss_params *p, const ss_chain *ch, double *impedance,
                            ss_error *err)
{
    if (p->chain_given) {
        *impedance = sqrt(ch->stiffness[0] * ch->inertia[1]);
        return SS_OK;
    }
    if (p->n_sections == 0 || p->pendulum_chain) {
        *impedance = sqrt(p->stiffness * p->inertia);
        return SS_OK;
    }
    ss_section *sec;
    int st = ss_config_sections(cfg, &sec, err);
    if (!st)
        *impedance = ss_section_impedance(&sec[0]);
    free(sec);
    return st;
}

/* Nodes and springs. */
static int build_topology(const ss_config *cfg, const ss_params *p, ss_chain **out, ss_error *err)
{
    double drive_inertia = ss_config_value_or(cfg, SS_SET_DRIVE_INERTIA, 0.0);
    if (p->chain_given) {
        size_t n, nc, ng;
        size_t nk;
        const double *j = ss_config_list(cfg, SS_SET_CHAIN_INERTIA, &n);
        const double *k = ss_config_list(cfg, SS_SET_CHAIN_STIFFNESS, &nk);
        const double *c = ss_config_list(cfg, SS_SET_CHAIN_DAMPING, &nc);
        const double *g = ss_config_list(cfg, SS_SET_CHAIN_GROUND_DAMPING, &ng);
        if (ss_config_is_set(cfg, "drive.inertia"))
            return ss_error_set(err, SS_ERR_INPUT, "drive.inertia",
                                "drive.inertia is given with [chain]: the first chain.inertia is the top drive's");
        ss_chain *ch = ss_chain_create(n);
        if (!ch)
            return ss_error_set(err, SS_ERR_NOMEM, "", "out of memory for %zu nodes", n);
        for (size_t i = 0; i < n; i++) {
            ch->inertia[i] = j[i];
            ch->ground_damping[i] = g ? g[i] : 0.0;
            if (i + 1 < n) {
                ch->stiffness[i] = k[i];
                ch->damping[i] = c ? c[i] : 0.0;
            }
        }
        *out = ch;
        return SS_OK;
    }
    if (p->n_sections == 0) {
        ss_chain *ch = ss_chain_create(2);
        if (!ch)
            return ss_error_set(err, SS_ERR_NOMEM, "", "out of memory");
        ch->inertia[0] = drive_inertia;
        ch->inertia[1] = p->inertia + ss_config_value_or(cfg, SS_SET_BIT_INERTIA, 0.0);
        ch->stiffness[0] = p->stiffness;
        *out = ch;
        return SS_OK;
    }
    ss_section *sec;
    int st = ss_config_sections(cfg, &sec, err);
    if (st)
        return st;
    st = ss_chain_from_sections(sec, p->n_sections, p->nodes - 1, drive_inertia, ss_config_value_or(cfg, SS_SET_BIT_INERTIA, 0.0),
                                out, err);
    free(sec);
    return st;
}

static int place_damping(const ss_config *cfg, const ss_params *p, ss_chain *ch, ss_error *err)
{
    size_t b = ch->nodes - 1;
    ch->ground_damping[0] += ss_config_value_or(cfg, SS_SET_DRIVE_DAMPING, 0.0);
    ch->ground_damping[b] += ss_config_value_or(cfg, SS_SET_BIT_DAMPING, 0.0);
    /* Rayleigh's mass-proportional part (mud drag), below the drive. */
    double alpha = ss_config_value_or(cfg, SS_SET_STRING_MASS_DAMPING, 0.0);
    for (size_t i = 1; i <= b; i++) {
        ch->ground_damping[i] += alpha * ch->inertia[i];
        if (!isfinite(ch->ground_damping[i]))
            return ss_error_set(err, SS_ERR_INPUT, "string.mass_damping",
                                "string.mass_damping = %g: alpha J at node %zu (J = %g kg m^2) is not finite", alpha, i,
                                ch->inertia[i]);
    }
    if (p->chain_given && p->damping == 0.0)
        return SS_OK; /* dampers node by node, or none */
    const char *model = p->model->name;
    if (strcmp(model, "kelvin-voigt") == 0) {
        double ratio = p->damping / p->stiffness; /* c/K = c_e/k_e, so the series sum is c on K */
        for (size_t i = 0; i < b; i++)
            ch->damping[i] += ratio * ch->stiffness[i];
        return SS_OK;
    }
    if (strcmp(model, "viscous-bit") == 0) {
        ch->ground_damping[b] += p->damping;
        return SS_OK;
    }
    return ss_error_set(err, SS_ERR_INPUT, "damping.model",
                        "damping.model = %s has no lumped-string form (its stick threshold leaves out the damper): "
                        "use kelvin-voigt or viscous-bit",
                        model);
}

/* The lumped string's first natural frequency for the PI tunings: drive
 * held, bit free. */
static int chain_first_mode(void *ctx, double *w1, ss_error *err)
{
    size_t found = 0;
    int st = ss_chain_natural_frequencies(ctx, SS_END_FIXED, SS_END_FREE, w1, 1, &found, err);
    if (!st && found < 1)
        st = ss_error_set(err, SS_ERR_NUMERIC, "drive.tuning", "the string has no natural frequency to tune to");
    return st;
}

/* The drive of mode `mode` under cfg's keys: the config's own mode (own =
 * 1: every key must fit it), or a mode a schedule switches to (own = 0:
 * the limits and ZTorque's keys may be the other mode's, and ZTorque's
 * inner loop is the stiff PI whatever drive.tuning says for the PI). */
static int drive_of(const ss_config *cfg, const ss_params *p, double impedance, double drive_inertia,
                    int (*first_mode)(void *ctx, double *w1, ss_error *err), void *ctx, const char *mode, int own,
                    ss_drive *d, ss_error *err)
{
    memset(d, 0, sizeof *d); /* every field defined (the power limit, gains a mode leaves unset) */
    d->speed = p->table_speed;
    d->profile = NULL;
    const int ztorque = strcmp(mode, "ztorque") == 0;
    d->power_limit = 0.0;
    for (int k = 0; k < 2; k++) {
        const char *key = k ? "drive.power_limit" : "drive.torque_limit";
        if (own && strcmp(mode, "torque") == 0 && ss_config_is_set(cfg, key))
            return ss_error_set(err, SS_ERR_INPUT, key,
                                "%s limits a speed or PI drive's motor; a torque drive (drive.mode = torque) gives its "
                                "drive.torque",
                                key);
    }
    /* a speed drive at its limit lets go of its speed: its inertia then matters */
    int limited = ss_config_is_set(cfg, "drive.torque_limit") || ss_config_is_set(cfg, "drive.power_limit");
    if (own && limited && (strcmp(mode, "speed") == 0 || strcmp(mode, "measured") == 0) &&
        ((!p->chain_given && p->string_model == SS_STRING_LUMPED) || p->string_model == SS_STRING_DISTRIBUTED) &&
        !ss_config_is_set(cfg, "drive.inertia"))
        return ss_error_set(err, SS_ERR_INPUT, "drive.inertia",
                            "drive.inertia is missing: a speed drive with a limit (drive.torque_limit, "
                            "drive.power_limit) turns freely at it, and needs the top drive's inertia (kg m^2)");
    static const char *const ztorque_keys[] = {"drive.ztorque_gain", "drive.ztorque_highpass", "drive.ztorque_lowpass"};
    for (size_t k = 0; k < 3 && !ztorque && own; k++)
        if (ss_config_is_set(cfg, ztorque_keys[k]))
            return ss_error_set(err, SS_ERR_INPUT, ztorque_keys[k],
                                "%s sets ZTorque's filters (drive.mode = ztorque); drive.mode = %s has none",
                                ztorque_keys[k], mode);
    if (strcmp(mode, "speed") == 0 || strcmp(mode, "measured") == 0) {
        d->torque_limit = ss_config_value_or(cfg, SS_SET_DRIVE_TORQUE_LIMIT, 0.0);
        d->power_limit = ss_config_value_or(cfg, SS_SET_DRIVE_POWER_LIMIT, 0.0);
    }
    if (strcmp(mode, "speed") == 0) {
        d->mode = SS_DRIVE_SPEED;
        return SS_OK;
    }
    if (strcmp(mode, "measured") == 0) {
        /* a speed drive whose speed the caller attaches (ss_config_chain) */
        d->mode = SS_DRIVE_SPEED;
        if (!ss_config_text(cfg, SS_SET_DRIVE_SPEED_FILE))
            return ss_error_set(err, SS_ERR_INPUT, "drive.speed_file",
                                "drive.speed_file is missing: drive.mode = measured needs the recorded speed (a CSV "
                                "with columns t and speed, e.g. time[s],speed[rpm])");
        return SS_OK;
    }
    if (!p->chain_given && !ss_config_is_set(cfg, "drive.inertia"))
        return ss_error_set(err, SS_ERR_INPUT, "drive.inertia",
                            "drive.inertia is missing: drive.mode = %s needs the top drive's inertia (kg m^2)", mode);
    if (strcmp(mode, "torque") == 0) {
        d->mode = SS_DRIVE_TORQUE;
        if (!ss_config_is_set(cfg, "drive.torque"))
            return ss_error_set(err, SS_ERR_INPUT, "drive.torque",
                                "drive.torque is missing: drive.mode = torque needs the motor torque (N m)");
        d->torque = ss_config_value_or(cfg, SS_SET_DRIVE_TORQUE, 0.0);
        return SS_OK;
    }
    d->mode = ztorque ? SS_DRIVE_ZTORQUE : SS_DRIVE_PI;
    int kp_set = ss_config_is_set(cfg, "drive.kp"), ki_set = ss_config_is_set(cfg, "drive.ki");
    const char *tuning = ss_config_name(cfg, SS_SET_DRIVE_TUNING);
    /* ZTorque's inner speed loop is the stiff PI (docs/control.md, section 6) */
    if (own && ztorque && ss_config_is_set(cfg, "drive.tuning") && strcmp(tuning, "stiff") != 0)
        return ss_error_set(err, SS_ERR_INPUT, "drive.tuning",
                            "drive.tuning = %s with drive.mode = ztorque: its inner speed loop is stiff (drive.tuning "
                            "= stiff, or drive.kp and drive.ki)",
                            tuning);
    int stiff = ztorque || strcmp(tuning, "stiff") == 0;
    int f_set = ss_config_is_set(cfg, "drive.tune_frequency"), a_set = ss_config_is_set(cfg, "drive.impedance_fraction");
    if (!own && ztorque) /* the soft keys are the scheduled PI's */
        f_set = a_set = 0;
    /* the soft keys tune what the gains given leave to tune, and only soft ones */
    if ((f_set || a_set) && (stiff || (kp_set && ki_set)))
        return ss_error_set(err, SS_ERR_INPUT, f_set ? "drive.tune_frequency" : "drive.impedance_fraction",
                            "drive.%s tunes a soft PI (drive.tuning = soft or softspeed%s); %s",
                            f_set ? "tune_frequency" : "impedance_fraction", stiff ? "" : ", without both gains",
                            ztorque ? "ZTorque's inner loop is stiff"
                            : stiff ? "drive.tuning = stiff has its own rule"
                                    : "drive.kp and drive.ki are both given");
    if (a_set && kp_set)
        return ss_error_set(err, SS_ERR_INPUT, "drive.impedance_fraction",
                            "drive.impedance_fraction sets kp = a Z; drive.kp is given too: give one of them");
    if (f_set && ki_set)
        return ss_error_set(err, SS_ERR_INPUT, "drive.tune_frequency",
                            "drive.tune_frequency sets ki = J_td (2 pi f)^2; drive.ki is given too: give one of them");
    /* the frequency the drive is tuned to: the given one, else the
     * string's first mode (drive held, bit free: the stick-slip mode) */
    double w = 0.0;
    if ((!kp_set || !ki_set) && f_set) {
        w = 2.0 * 3.14159265358979323846 * ss_config_value_or(cfg, SS_SET_DRIVE_TUNE_FREQUENCY, 0.0);
    } else if (!kp_set || !ki_set) {
        int st = first_mode(ctx, &w, err);
        if (st)
            return st;
    }
    d->torque_limit = ss_config_value_or(cfg, SS_SET_DRIVE_TORQUE_LIMIT, 0.0);
    d->power_limit = ss_config_value_or(cfg, SS_SET_DRIVE_POWER_LIMIT, 0.0);
    double a = ss_config_value_or(cfg, SS_SET_DRIVE_IMPEDANCE_FRACTION, 1.0);
    d->kp = kp_set ? ss_config_value_or(cfg, SS_SET_DRIVE_KP, 0.0) : (stiff ? 100.0 : a) * impedance;
    d->ki = ki_set ? ss_config_value_or(cfg, SS_SET_DRIVE_KI, 0.0) : stiff ? d->kp * w : drive_inertia * w * w;
    if (ztorque) {
        d->ztorque.gain = ss_config_value_or(cfg, SS_SET_DRIVE_ZTORQUE_GAIN, 0.25);
        d->ztorque.highpass = ss_config_value_or(cfg, SS_SET_DRIVE_ZTORQUE_HIGHPASS, 20.0);
        d->ztorque.lowpass = ss_config_value_or(cfg, SS_SET_DRIVE_ZTORQUE_LOWPASS, 0.005);
        d->ztorque.impedance = impedance;
    }
    return SS_OK;
}

int ss_config_drive(const ss_config *cfg, const ss_params *p, double impedance, double drive_inertia,
                    int (*first_mode)(void *ctx, double *w1, ss_error *err), void *ctx, ss_drive *d, ss_error *err)
{
    return drive_of(cfg, p, impedance, drive_inertia, first_mode, ctx, ss_config_name(cfg, SS_SET_DRIVE_MODE), 1, d,
                    err);
}

int ss_config_drive_scheduled(const ss_config *cfg, const ss_params *p, double impedance, double drive_inertia,
                              int (*first_mode)(void *ctx, double *w1, ss_error *err), void *ctx, const char *mode,
                              ss_drive *d, ss_error *err)
{
    return drive_of(cfg, p, impedance, drive_inertia, first_mode, ctx, mode, 0, d, err);
}

static int set_friction(const ss_config *cfg, const ss_params *p, size_t i, ss_chain *ch, ss_error *err)
{
    ss_friction *f = &ch->friction;
    f->law = ss_friction_law_find(ss_config_name(cfg, SS_SET_FRICTION_LAW));
    f->static_torque = p->static_torque[i];
    f->kinetic_torque = p->kinetic_torque;
    f->stribeck_speed = ss_config_value_or(cfg, SS_SET_FRICTION_STRIBECK_SPEED, NAN);
    if (f->law && f->law->speed_dependent && isnan(f->stribeck_speed))
        return ss_error_set(err, SS_ERR_INPUT, "friction.stribeck_speed",
                            "friction.stribeck_speed is missing: friction.law = %s needs omega_s (rad/s)", f->law->name);
    if (f->law == &ss_friction_lugre) {
        /* LuGre's defaults (docs/lumped.md, section 4): sigma_0 from the
         * presliding angle T_S / sigma_0, sigma_1 critical damping of the
         * bristle with the bit node's inertia, sigma_2 = 0, delta = 2 (the
         * paper's), stuck below omega_s */
        double angle = ss_config_value_or(cfg, SS_SET_FRICTION_PRESLIDING_ANGLE, 1e-3);
        f->bristle_stiffness = ss_config_value_or(cfg, SS_SET_FRICTION_LUGRE_STIFFNESS, f->static_torque / angle);
        double jb = ch->inertia[ch->nodes - 1];
        f->bristle_damping = ss_config_value_or(cfg, SS_SET_FRICTION_LUGRE_DAMPING,
                                                2.0 * sqrt(f->bristle_stiffness * jb));
        f->viscous = ss_config_value_or(cfg, SS_SET_FRICTION_LUGRE_VISCOUS, 0.0);
        f->stribeck_exponent = ss_config_value_or(cfg, SS_SET_FRICTION_STRIBECK_EXPONENT, 2.0);
        f->stick_speed = ss_config_value_or(cfg, SS_SET_FRICTION_STICK_SPEED, f->stribeck_speed);
    }
    return SS_OK;
}

/* drive.speed_file: the recorded speed (drive.mode = measured) or the PI's
 * scheduled set point, read and kept by the chain. */
static int attach_speed_file(const ss_config *cfg, ss_chain *ch, ss_error *err)
{
    if (ch->drive.mode == SS_DRIVE_TORQUE)
        return ss_error_set(err, SS_ERR_INPUT, "drive.speed_file",
                            "drive.speed_file gives a speed over time: the drive's (drive.mode = measured) or a PI's "
                            "set point (drive.mode = pi); a torque drive has none");
    if (ch->drive.mode == SS_DRIVE_SPEED && strcmp(ss_config_name(cfg, SS_SET_DRIVE_MODE), "measured") != 0)
        return ss_error_set(err, SS_ERR_INPUT, "drive.speed_file",
                            "drive.speed_file with drive.mode = speed: write drive.mode = measured for a recorded speed");
    int st = ss_speed_profile_read_csv(ss_config_text(cfg, SS_SET_DRIVE_SPEED_FILE), "drive.speed_file",
                                       &ch->speed_profile, err);
    if (!st) {
        ch->drive.profile = ch->speed_profile;
        ch->drive.speed = ch->speed_profile->speed[0];
    }
    return st;
}

/* The schedule (run.schedule, [schedule]; src/config/config_schedule.c):
 * the drive's speed over time becomes the chain's speed profile, the bit's
 * load over time its load, its drive.mode rows the chain's switches (each
 * mode's drive by the config's keys; when one is ZTorque every drive of
 * the run carries its filters, which then run from t = 0); without a load,
 * bit.on_bottom = false takes the bit's friction away for the whole run. */
static int apply_schedule(const ss_config *cfg, const ss_params *p, double impedance, ss_chain *ch, ss_error *err)
{
    ss_schedule_row *rows = NULL;
    size_t n = 0, n_modes = 0;
    ss_speed_profile *speed = NULL, *load = NULL;
    int st = ss_config_schedule_all(cfg, &rows, &n, err);
    if (!st)
        st = ss_config_schedule_profiles(cfg, rows, n, p, ch->drive.speed, &speed, &load, err);
    for (size_t i = 0; !st && i < n; i++)
        n_modes += rows[i].id == SS_SET_DRIVE_MODE;
    if (!st && speed && ch->speed_profile)
        st = ss_error_set(err, SS_ERR_INPUT, "run.schedule",
                          "a drive.rpm schedule (run.schedule, [schedule]) and drive.speed_file both give the drive's "
                          "speed over time: give one");
    else if (!st && (speed || n_modes) && ch->drive.mode == SS_DRIVE_TORQUE)
        st = ss_error_set(err, SS_ERR_INPUT, "run.schedule",
                          "a drive.rpm or drive.mode schedule (run.schedule, [schedule]) changes a speed, a set point or "
                          "a speed loop; a torque drive (drive.mode = torque) has none");
    if (!st && n_modes && !(ch->switches = calloc(n_modes, sizeof *ch->switches)))
        st = ss_error_set(err, SS_ERR_NOMEM, "run.schedule", "out of memory");
    static const char *const names[] = {[SS_DRIVE_SPEED] = "speed", [SS_DRIVE_PI] = "pi", [SS_DRIVE_ZTORQUE] = "ztorque"};
    ss_ztorque filters = ch->drive.ztorque;
    for (size_t i = 0; !st && i < n; i++) {
        if (rows[i].id != SS_SET_DRIVE_MODE)
            continue;
        ss_drive d;
        st = drive_of(cfg, p, impedance, ch->inertia[0], chain_first_mode, ch, names[(int)rows[i].value], 0, &d, err);
        if (st)
            break;
        if (d.mode == SS_DRIVE_ZTORQUE)
            filters = d.ztorque;
        if (rows[i].t == 0.0) { /* where the run starts */
            ch->drive.mode = d.mode;
            ch->drive.kp = d.kp;
            ch->drive.ki = d.ki;
            ch->drive.torque_limit = d.torque_limit;
            ch->drive.power_limit = d.power_limit;
            continue;
        }
        ch->switches[ch->n_switches].t = rows[i].t;
        ch->switches[ch->n_switches++].drive = d;
    }
    free(rows);
    if (st) {
        ss_speed_profile_free(&speed);
        ss_speed_profile_free(&load);
        return st;
    }
    /* one state layout for the whole run: every drive with the filters, if any has them */
    ch->drive.ztorque = filters;
    for (size_t k = 0; k < ch->n_switches; k++)
        ch->switches[k].drive.ztorque = filters;
    if (speed) {
        ch->speed_profile = speed;
        ch->drive.profile = speed;
        ch->drive.speed = speed->speed[0];
    }
    ch->load = load;
    if (!load && strcmp(ss_config_name(cfg, SS_SET_BIT_ON_BOTTOM), "false") == 0) {
        ch->friction.static_torque = 0.0;
        ch->friction.kinetic_torque = 0.0;
    }
    return SS_OK;
}

/* drive.acceleration_limit: the set point (PI) or the imposed speed (speed,
 * measured) through a slew-rate limiter from rest at t = 0, which makes it a
 * speed over time (docs/control.md). */
static int slew_limit(const ss_config *cfg, ss_chain *ch, ss_error *err)
{
    if (ch->drive.mode == SS_DRIVE_TORQUE)
        return ss_error_set(err, SS_ERR_INPUT, "drive.acceleration_limit",
                            "drive.acceleration_limit limits a set point or an imposed speed; a torque drive has none");
    double rate = ss_config_value_or(cfg, SS_SET_DRIVE_ACCELERATION_LIMIT, 0.0);
    ss_speed_profile *q = ss_speed_profile_slew(ch->speed_profile, ch->drive.speed, 0.0, rate);
    if (!q)
        return ss_error_set(err, SS_ERR_NOMEM, "drive.acceleration_limit", "out of memory");
    ss_speed_profile_free(&ch->speed_profile);
    ch->speed_profile = q;
    ch->drive.profile = q;
    ch->drive.speed = q->speed[0];
    return SS_OK;
}

/* The pendulum under a law with memory (p->pendulum_chain, docs/lumped.md
 * section 4): the one-element chain of [lumped] built from the pendulum's
 * own J, K and c, driven at the table's constant speed from t = 0. Like the
 * pendulum it has no drive inertia, no bit inertia beyond J and no other
 * dampers (the pendulum leaves drive.inertia, bit.inertia, drive.damping,
 * bit.damping, string.mass_damping, drive.mode and string.elements without
 * effect; so does this chain). c sits on the spring (kelvin-voigt, and the
 * paper's reading: with no stick threshold the two are one) or at the bit
 * (viscous-bit). */
static int pendulum_chain(const ss_config *cfg, const ss_params *p, size_t i, ss_chain **out, ss_error *err)
{
    ss_chain *ch = ss_chain_create(2);
    if (!ch)
        return ss_error_set(err, SS_ERR_NOMEM, "", "out of memory");
    ch->inertia[0] = 0.0;
    ch->inertia[1] = p->inertia;
    ch->stiffness[0] = p->stiffness;
    if (p->model == &ss_damping_viscous_bit)
        ch->ground_damping[1] = p->damping;
    else
        ch->damping[0] = p->damping;
    int st = set_friction(cfg, p, i, ch, err);
    if (!st) {
        ch->drive.mode = SS_DRIVE_SPEED;
        ch->drive.speed = p->table_speed;
        ch->drive.profile = NULL;
        st = ss_chain_check(ch, err);
    }
    if (st) {
        ss_chain_free(&ch);
        return st;
    }
    *out = ch;
    return SS_OK;
}

int ss_config_chain(const ss_config *cfg, size_t i, ss_chain **out, ss_error *err)
{
    *out = NULL;
    ss_params p;
    int st = ss_config_resolve(cfg, &p, err);
    if (st)
        return st;
    if (i >= p.n_cases)
        return ss_error_set(err, SS_ERR_INPUT, "friction.mu_s", "friction case %zu: there are %zu", i + 1, p.n_cases);
    if (p.pendulum_chain)
        return pendulum_chain(cfg, &p, i, out, err);
    ss_chain *ch = NULL;
    double impedance = 0.0;
    st = build_topology(cfg, &p, &ch, err);
    if (!st)
        st = ss_config_top_impedance(cfg, &p, ch, &impedance, err);
    if (!st)
        st = place_damping(cfg, &p, ch, err);
    if (!st)
        st = set_friction(cfg, &p, i, ch, err);
    if (!st)
        st = ss_config_drive(cfg, &p, impedance, ch->inertia[0], chain_first_mode, ch, &ch->drive, err);
    if (!st && ss_config_text(cfg, SS_SET_DRIVE_SPEED_FILE))
        st = attach_speed_file(cfg, ch, err);
    if (!st)
        st = apply_schedule(cfg, &p, impedance, ch, err);
    if (!st && ss_config_is_set(cfg, "drive.acceleration_limit"))
        st = slew_limit(cfg, ch, err);
    for (size_t k = 0; !st && k < ch->n_switches; k++) { /* the switches follow the chain's speed */
        ch->switches[k].drive.speed = ch->drive.speed;
        ch->switches[k].drive.profile = ch->drive.profile;
    }
    if (!st)
        st = ss_chain_check(ch, err);
    if (st) {
        ss_chain_free(&ch);
        return st;
    }
    *out = ch;
    return SS_OK;
}

int ss_config_solver(const ss_config *cfg, double duration, double dt, ss_chain_options *o, ss_error *err)
{
    memset(o, 0, sizeof *o);
    o->duration = duration;
    o->dt = dt;
    const char *method = ss_config_name(cfg, SS_SET_SOLVER_METHOD);
    o->method = strcmp(method, "exact") == 0 ? SS_METHOD_EXACT : strcmp(method, "cvode") == 0 ? SS_METHOD_CVODE : SS_METHOD_AUTO;
    o->rtol = ss_config_value_or(cfg, SS_SET_SOLVER_RTOL, 1e-10);
    o->atol = ss_config_value_or(cfg, SS_SET_SOLVER_ATOL, 1e-10);
    if (!(o->rtol < 1.0))
        return ss_error_set(err, SS_ERR_INPUT, "solver.rtol", "solver.rtol = %g: must be > 0 and < 1", o->rtol);
    return SS_OK;
}

int ss_config_chain_cycle(const ss_config *cfg, size_t i, ss_chain_cycle *cycle, ss_error *err)
{
    ss_chain_options o;
    double duration = ss_config_value_or(cfg, SS_SET_RUN_DURATION, 60.0);
    /* Ranges come from samples; a thousand per run at least, 1 ms at most. */
    int st = ss_config_solver(cfg, duration, fmin(1e-3, duration / 1000.0), &o, err);
    if (st)
        return st;
    double settle = ss_config_value_or(cfg, SS_SET_RUN_SETTLE, 30.0);
    if (!(settle < o.duration))
        return ss_error_set(err, SS_ERR_INPUT, "run.settle", "run.settle = %g: must be below run.duration = %g (s)",
                            settle, o.duration);
    ss_chain *ch = NULL;
    st = ss_config_chain(cfg, i, &ch, err);
    if (st)
        return st;
    st = ss_chain_analyse(ch, &o, settle, cycle, err);
    ss_chain_free(&ch);
    return st;
}

int ss_config_chain_windowed(const ss_config *cfg)
{
    return ss_config_is_set(cfg, "run.duration") || ss_config_is_set(cfg, "run.settle");
}

int ss_config_chain_verdict(const ss_config *cfg, size_t i, ss_chain_verdict *v, ss_error *err)
{
    ss_chain_verdict_options vo;
    int st = ss_config_verdict_options(cfg, &vo, err);
    if (st)
        return st;
    ss_chain_options o;
    /* Ranges come from samples every 10 ms and every switch (docs/lumped.md). */
    st = ss_config_solver(cfg, vo.max_duration, 1e-2, &o, err);
    if (st)
        return st;
    ss_chain *ch = NULL;
    st = ss_config_chain(cfg, i, &ch, err);
    if (st)
        return st;
    st = ss_chain_decide(ch, &o, &vo, v, err);
    ss_chain_free(&ch);
    return st;
}
