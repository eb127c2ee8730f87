/*
 * From a config to the distributed string (ss_config_dstring): the well's
 * survey ([survey] file or [survey.N]), the grid, and on it the impedances,
 * the contact friction and drag of every cell, the drive and the bit
 * (docs/distributed.md). The grid: one time step h for the whole string,
 * the travel time of string.cell_length in the fastest section; section i
 * gets n_i = max(1, round(T_i / h)) cells, T_i = L_i / c_i its travel time,
 * so each cell is crossed in exactly one step (the transport is exact) and
 * the section's travel time becomes n_i h: rounded by at most h / 2, with
 * its length and impedance kept (ss_config_dstring_facts reports the worst
 * such rounding). Contact: the soft-string normal force (Johancsik et al.
 * 1984, src/well/soft_string.c) over each half cell, times mu and the
 * section's outer radius, goes to the cell's node; the half cells at the
 * two ends go to the nodes next to them (the drive and the bit carry their
 * own laws).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "config/config_impl.h"
#include "config/settings.h"
#include "core/error.h"
#include "stickslip/distributed/dstring.h"
#include "stickslip/formats/witsml.h"
#include "stickslip/well/soft_string.h"
#include "stickslip/well/survey.h"

#define GRAVITY 9.80665
#define DSTRING_MAX_CELLS 4000000 /* about 400 MB of arrays */

static const double pi = 3.14159265358979323846;

int ss_config_survey(const ss_config *cfg, double string_length, ss_survey_station **out, size_t *n, ss_error *err)
{
    *out = NULL;
    *n = 0;
    size_t given = ss_config_station_count(cfg);
    const char *file = ss_config_text(cfg, SS_SET_SURVEY_FILE);
    const char *witsml = ss_config_text(cfg, SS_SET_SURVEY_WITSML);
    if ((file != NULL) + (witsml != NULL) + (given > 0) > 1)
        return ss_error_set(err, SS_ERR_INPUT, file ? "survey.file" : "survey.witsml",
                            "%s%s%s are both given: give one survey", file ? "survey.file" : "",
                            file && witsml ? " and survey.witsml" : witsml ? "survey.witsml" : "",
                            given ? " and [survey.N] stations" : "");
    int st;
    if (file) {
        if ((st = ss_survey_read_csv(file, out, n, err)))
            return st;
    } else if (witsml) {
        if ((st = ss_witsml_read_trajectory(witsml, out, n, err)))
            return st;
    } else if (given) {
        ss_survey_station *s = malloc(given * sizeof *s);
        if (!s)
            return ss_error_set(err, SS_ERR_NOMEM, "", "out of memory for %zu survey stations", given);
        for (size_t i = 0; i < given; i++) {
            char key[64];
            double md, inc, azi = 0.0;
            snprintf(key, sizeof key, "survey.%zu.md", i + 1);
            int has_md = ss_config_number(cfg, key, &md);
            snprintf(key, sizeof key, "survey.%zu.inc", i + 1);
            int has_inc = ss_config_number(cfg, key, &inc);
            snprintf(key, sizeof key, "survey.%zu.azi", i + 1);
            ss_config_number(cfg, key, &azi);
            if (!has_md || !has_inc) {
                snprintf(key, sizeof key, "survey.%zu.%s", i + 1, has_md ? "inc" : "md");
                free(s);
                return ss_error_set(err, SS_ERR_INPUT, key,
                                    "%s is missing: survey stations are numbered 1 to %zu without gaps, each with md "
                                    "(m) and inc (deg)",
                                    key, given);
            }
            if (inc > 180.0) {
                snprintf(key, sizeof key, "survey.%zu.inc", i + 1);
                free(s);
                return ss_error_set(err, SS_ERR_INPUT, key, "%s = %g: must be from 0 to 180 (deg)", key, inc);
            }
            s[i].md = md;
            s[i].inc = inc * pi / 180.0;
            s[i].azi = azi * pi / 180.0;
        }
        *out = s;
        *n = given;
    }
    if (*n && (st = ss_survey_check(*out, *n, string_length, err))) {
        free(*out);
        *out = NULL;
        *n = 0;
        return st;
    }
    return SS_OK;
}

/* The sections' first natural frequency, drive held, bit free (the PI
 * tunings'): the continuous string's, not its grid's. */
typedef struct string_modes {
    const ss_section *sec;
    size_t ns;
    double bit_inertia;
} string_modes;

static int dstring_first_mode(void *ctx, double *w1, ss_error *err)
{
    const string_modes *m = ctx;
    size_t found = 0;
    int st = ss_sections_natural_frequencies(m->sec, m->ns, m->bit_inertia, w1, 1, &found, err);
    if (!st && found < 1)
        st = ss_error_set(err, SS_ERR_NUMERIC, "drive.tuning", "the string has no natural frequency to tune to");
    return st;
}

/* Each section's contact coefficients: section.N.mu_s / mu_k, else the
 * [contact] ones; *mu malloc'd, [2 ns] (static, kinetic). */
static int section_coefficients(const ss_config *cfg, size_t ns, double mu_s, double mu_k, double **mu,
                                ss_error *err)
{
    *mu = malloc(2 * ns * sizeof **mu);
    if (!*mu)
        return ss_error_set(err, SS_ERR_NOMEM, "", "out of memory");
    for (size_t k = 0; k < ns; k++) {
        char key_s[48], key_k[48];
        snprintf(key_s, sizeof key_s, "section.%zu.mu_s", k + 1);
        snprintf(key_k, sizeof key_k, "section.%zu.mu_k", k + 1);
        double ms = mu_s, mk = mu_k;
        ss_config_number(cfg, key_s, &ms);
        ss_config_number(cfg, key_k, &mk);
        if (ms < mk) {
            free(*mu);
            *mu = NULL;
            return ss_error_set(err, SS_ERR_INPUT, key_s, "%s = %g: must be >= the section's mu_k = %g", key_s, ms, mk);
        }
        (*mu)[2 * k] = ms;
        (*mu)[2 * k + 1] = mk;
    }
    return SS_OK;
}

/* Cells per section and the step (see the header comment). */
static int make_grid(const ss_config *cfg, const ss_section *sec, size_t ns, double sample_dt, size_t *cells,
                     double *step, ss_error *err)
{
    double cell = ss_config_value_or(cfg, SS_SET_STRING_CELL_LENGTH, 2.0), c_max = 0.0;
    for (size_t i = 0; i < ns; i++)
        c_max = fmax(c_max, sqrt(sec[i].shear_modulus / sec[i].density));
    double h = cell / c_max, total = 0.0;
    if (sample_dt >= h) {
        double m = ceil(sample_dt / h * (1.0 - 1e-12));
        if (!(m <= 1e9))
            return ss_error_set(err, SS_ERR_INPUT, "dt", "a sampling step of %g s is %.3g grid steps: at most 1e9",
                                sample_dt, m);
        h = sample_dt / m; /* a whole number of steps per sample, cells no longer than cell */
    }
    for (size_t i = 0; i < ns; i++) {
        double travel = sec[i].length * sqrt(sec[i].density / sec[i].shear_modulus);
        double k = fmax(1.0, round(travel / h));
        total += k;
        if (!(total <= DSTRING_MAX_CELLS))
            return ss_error_set(err, SS_ERR_INPUT, "string.cell_length",
                                "string.cell_length = %g m cuts the string into more than %d cells: give a longer one",
                                cell, DSTRING_MAX_CELLS);
        cells[i] = (size_t)k;
    }
    *step = h;
    return SS_OK;
}

/* A schedule on the distributed string (docs/control.md section 7): its
 * drive.rpm rows become the drive's speed over time (a PI's set point, a
 * speed drive's imposed speed: s->speed_profile, which
 * drive.acceleration_limit then slews as it would drive.speed_file's), its
 * bit.wob and bit.on_bottom rows the load factor on the bit's friction
 * torques (s->load; the torques are then the on-bottom ones, the factor
 * holding bit.on_bottom's zero), its drive.mode rows the string's switches
 * (each mode's drive by the config's keys, as the lumped string's; when one
 * is ZTorque every drive of the run carries its filters). The string's
 * tension (the WOB's, axial) is bit.on_bottom's and bit.wob's as
 * configured: a schedule changes only the bit's friction. */
static int dstring_schedule(const ss_config *cfg, const ss_params *p, size_t i, string_modes *modes, ss_dstring *s,
                            ss_error *err)
{
    ss_schedule_row *rows = NULL;
    size_t n = 0, n_modes = 0;
    ss_speed_profile *speed = NULL, *load = NULL;
    int st = ss_config_schedule_all(cfg, &rows, &n, err);
    for (size_t k = 0; !st && k < n; k++)
        n_modes += rows[k].id == SS_SET_DRIVE_MODE;
    if (!st)
        st = ss_config_schedule_profiles(cfg, rows, n, p, s->drive.speed, &speed, &load, err);
    if (!st && speed && ss_config_text(cfg, SS_SET_DRIVE_SPEED_FILE))
        st = ss_error_set(err, SS_ERR_INPUT, "run.schedule",
                          "a drive.rpm schedule (run.schedule, [schedule]) and drive.speed_file both give the drive's "
                          "speed over time: give one");
    else if (!st && (speed || n_modes) && s->drive.mode == SS_DRIVE_TORQUE)
        st = ss_error_set(err, SS_ERR_INPUT, "run.schedule",
                          "a drive.rpm or drive.mode schedule (run.schedule, [schedule]) changes a speed, a set point or "
                          "a speed loop; a torque drive (drive.mode = torque) has none");
    if (!st && n_modes && !(s->switches = calloc(n_modes, sizeof *s->switches)))
        st = ss_error_set(err, SS_ERR_NOMEM, "run.schedule", "out of memory");
    static const char *const names[] = {[SS_DRIVE_SPEED] = "speed", [SS_DRIVE_PI] = "pi", [SS_DRIVE_ZTORQUE] = "ztorque"};
    ss_ztorque filters = s->drive.ztorque;
    for (size_t k = 0; !st && k < n; k++) {
        if (rows[k].id != SS_SET_DRIVE_MODE)
            continue;
        ss_drive d;
        st = ss_config_drive_scheduled(cfg, p, s->impedance[0], s->drive_inertia, dstring_first_mode, modes,
                                       names[(int)rows[k].value], &d, err);
        if (st)
            break;
        if (d.mode == SS_DRIVE_ZTORQUE)
            filters = d.ztorque;
        if (rows[k].t == 0.0) { /* where the run starts */
            s->drive.mode = d.mode;
            s->drive.kp = d.kp;
            s->drive.ki = d.ki;
            s->drive.torque_limit = d.torque_limit;
            s->drive.power_limit = d.power_limit;
            continue;
        }
        s->switches[s->n_switches].t = rows[k].t;
        s->switches[s->n_switches++].drive = d;
    }
    free(rows);
    if (st) {
        ss_speed_profile_free(&speed);
        ss_speed_profile_free(&load);
        return st;
    }
    /* one state for the whole run: every drive with the filters, if any has them */
    s->drive.ztorque = filters;
    for (size_t k = 0; k < s->n_switches; k++)
        s->switches[k].drive.ztorque = filters;
    if (speed) {
        s->speed_profile = speed;
        s->drive.profile = speed;
        s->drive.speed = speed->speed[0];
    }
    if (load) {
        s->load = load;
        s->bit.static_torque = p->static_torque[i];
        s->bit.kinetic_torque = p->kinetic_torque;
    }
    return SS_OK;
}

int ss_config_dstring(const ss_config *cfg, size_t i, double sample_dt, ss_dstring **out, ss_error *err)
{
    *out = NULL;
    ss_params p;
    int st = ss_config_resolve(cfg, &p, err);
    if (st)
        return st;
    if (p.string_model != SS_STRING_DISTRIBUTED)
        return ss_error_set(err, SS_ERR_INPUT, "string.model", "the config's string is not distributed");
    if (i >= p.n_cases)
        return ss_error_set(err, SS_ERR_INPUT, "friction.mu_s", "friction case %zu: there are %zu", i + 1, p.n_cases);
    double mu_s = ss_config_value_or(cfg, SS_SET_CONTACT_MU_S, 0.0), mu_k = ss_config_value_or(cfg, SS_SET_CONTACT_MU_K, 0.0);
    if (mu_s < mu_k)
        return ss_error_set(err, SS_ERR_INPUT, "contact.mu_s", "contact.mu_s = %g: must be >= contact.mu_k = %g",
                            mu_s, mu_k);
    double *mu = NULL; /* [2 n_sections]: each section's static and kinetic coefficients */
    ss_section *sec = NULL;
    ss_survey_station *survey = NULL;
    size_t ns = p.n_sections, n_st = 0, *cells = NULL;
    double *edges = NULL, *normal = NULL;
    ss_dstring *s = NULL;
    if ((st = ss_config_sections(cfg, &sec, err)))
        return st;
    if ((st = section_coefficients(cfg, ns, mu_s, mu_k, &mu, err))) {
        free(sec);
        return st;
    }
    double length = 0.0, rho_min = INFINITY;
    for (size_t k = 0; k < ns; k++) {
        length += sec[k].length;
        rho_min = fmin(rho_min, sec[k].density);
    }
    double mud = ss_config_value_or(cfg, SS_SET_MUD_DENSITY, 0.0), step = 0.0;
    if (!(mud < rho_min)) {
        st = ss_error_set(err, SS_ERR_INPUT, "mud.density",
                          "mud.density = %g: must be below the pipe's density (%g kg/m^3), or the string floats", mud,
                          rho_min);
        goto done;
    }
    if ((st = ss_config_survey(cfg, length, &survey, &n_st, err)))
        goto done;
    cells = malloc(ns * sizeof *cells);
    if (!cells) {
        st = ss_error_set(err, SS_ERR_NOMEM, "", "out of memory");
        goto done;
    }
    if ((st = make_grid(cfg, sec, ns, sample_dt, cells, &step, err)))
        goto done;
    size_t segments = 0;
    for (size_t k = 0; k < ns; k++)
        segments += cells[k];
    if (segments < 2) {
        st = ss_error_set(err, SS_ERR_INPUT, "string.cell_length",
                          "string.cell_length = %g m leaves one cell: the string needs at least two",
                          ss_config_value_or(cfg, SS_SET_STRING_CELL_LENGTH, 2.0));
        goto done;
    }
    size_t n = segments + 1;
    s = ss_dstring_create(n);
    edges = malloc((2 * segments + 1) * sizeof *edges);
    normal = malloc(2 * segments * sizeof *normal);
    if (!s || !edges || !normal) {
        st = ss_error_set(err, SS_ERR_NOMEM, "", "out of memory for a string of %zu cells", segments);
        goto done;
    }
    s->step = step;
    /* nodes, segment impedances and the half-cell edges */
    size_t j = 0;
    double top = 0.0;
    for (size_t k = 0; k < ns; k++) {
        double Z = ss_section_impedance(&sec[k]);
        double l = sec[k].length / (double)cells[k];
        for (size_t c = 0; c < cells[k]; c++, j++) {
            s->impedance[j] = Z;
            s->md[j] = top + l * (double)c;
        }
        top += sec[k].length;
    }
    s->md[n - 1] = length;
    for (j = 0; j < segments; j++) {
        edges[2 * j] = s->md[j];
        edges[2 * j + 1] = 0.5 * (s->md[j] + s->md[j + 1]);
    }
    edges[2 * segments] = length;
    int on_bottom = strcmp(ss_config_name(cfg, SS_SET_BIT_ON_BOTTOM), "false") != 0;
    double bit_tension = on_bottom && isfinite(p.wob) ? -p.wob : 0.0;
    if ((st = ss_soft_string_normal(sec, ns, survey, n_st, mud, GRAVITY, bit_tension, edges, 2 * segments, normal,
                                    NULL, err)))
        goto done;
    /* contact and drag: piece 2j belongs to node j, piece 2j+1 to node
     * j+1; the end nodes' pieces to their neighbours */
    double drag = ss_config_value_or(cfg, SS_SET_STRING_VISCOUS_DRAG, 0.0);
    j = 0;
    for (size_t k = 0; k < ns; k++) {
        double r = 0.5 * sec[k].od, ms = mu[2 * k], mk = mu[2 * k + 1];
        for (size_t c = 0; c < cells[k]; c++, j++) {
            for (int half = 0; half < 2; half++) {
                size_t node = j + (size_t)half;
                node = node == 0 ? 1 : node == n - 1 ? n - 2 : node;
                double piece = edges[2 * j + half + 1] - edges[2 * j + half];
                s->contact_static[node] += ms * normal[2 * j + half] * r;
                s->contact_kinetic[node] += mk * normal[2 * j + half] * r;
                s->drag[node] += drag * piece;
            }
        }
    }
    s->stick_speed = ss_config_value_or(cfg, SS_SET_CONTACT_STICK_SPEED, 0.0);
    s->drive_inertia = ss_config_value_or(cfg, SS_SET_DRIVE_INERTIA, 0.0);
    s->drive_damping = ss_config_value_or(cfg, SS_SET_DRIVE_DAMPING, 0.0);
    s->bit_inertia = ss_config_value_or(cfg, SS_SET_BIT_INERTIA, 0.0);
    s->bit_damping = ss_config_value_or(cfg, SS_SET_BIT_DAMPING, 0.0);
    s->bit.law = ss_friction_law_find(ss_config_name(cfg, SS_SET_FRICTION_LAW));
    s->bit.static_torque = on_bottom ? p.static_torque[i] : 0.0;
    s->bit.kinetic_torque = on_bottom ? p.kinetic_torque : 0.0;
    s->bit.stribeck_speed = ss_config_value_or(cfg, SS_SET_FRICTION_STRIBECK_SPEED, NAN);
    if (s->bit.law == &ss_friction_lugre) {
        /* LuGre's defaults as on the lumped string (config_chain.c,
         * docs/lumped.md section 4): sigma_0 = T_S / presliding angle,
         * sigma_1 critical with the bit's inertia, sigma_2 = 0, delta = 2,
         * stuck (the label) below omega_s */
        double angle = ss_config_value_or(cfg, SS_SET_FRICTION_PRESLIDING_ANGLE, 1e-3);
        s->bit.bristle_stiffness =
            ss_config_value_or(cfg, SS_SET_FRICTION_LUGRE_STIFFNESS, s->bit.static_torque / angle);
        s->bit.bristle_damping = ss_config_value_or(cfg, SS_SET_FRICTION_LUGRE_DAMPING,
                                                    2.0 * sqrt(s->bit.bristle_stiffness * s->bit_inertia));
        s->bit.viscous = ss_config_value_or(cfg, SS_SET_FRICTION_LUGRE_VISCOUS, 0.0);
        s->bit.stribeck_exponent = ss_config_value_or(cfg, SS_SET_FRICTION_STRIBECK_EXPONENT, 2.0);
        s->bit.stick_speed = ss_config_value_or(cfg, SS_SET_FRICTION_STICK_SPEED, s->bit.stribeck_speed);
    }
    string_modes modes = {sec, ns, s->bit_inertia};
    if (!st)
        st = ss_config_drive(cfg, &p, s->impedance[0], s->drive_inertia, dstring_first_mode, &modes, &s->drive, err);
    if (!st)
        st = dstring_schedule(cfg, &p, i, &modes, s, err);
    if (!st)
        st = ss_config_drive_profile(cfg, &s->drive, &s->speed_profile, err);
    for (size_t k = 0; !st && k < s->n_switches; k++) { /* the switches follow the drive's speed */
        s->switches[k].drive.speed = s->drive.speed;
        s->switches[k].drive.profile = s->drive.profile;
    }
    if (!st)
        st = ss_dstring_check(s, err);
done:
    free(sec);
    free(mu);
    free(survey);
    free(cells);
    free(edges);
    free(normal);
    if (st)
        ss_dstring_free(&s);
    *out = s;
    return st;
}

int ss_config_dstring_facts(const ss_config *cfg, size_t i, ss_dstring_facts *f, ss_error *err)
{
    memset(f, 0, sizeof *f);
    ss_dstring *s = NULL;
    ss_section *sec = NULL;
    ss_params p;
    size_t *cells = NULL;
    double step = 0.0;
    int st = ss_config_dstring(cfg, i, 0.0, &s, err);
    if (!st)
        st = ss_config_resolve(cfg, &p, err);
    if (!st)
        st = ss_config_sections(cfg, &sec, err);
    if (!st && !(cells = malloc(p.n_sections * sizeof *cells)))
        st = ss_error_set(err, SS_ERR_NOMEM, "", "out of memory");
    if (!st)
        st = make_grid(cfg, sec, p.n_sections, 0.0, cells, &step, err); /* the grid ss_config_dstring made */
    if (st) {
        free(cells);
        free(sec);
        ss_dstring_free(&s);
        return st;
    }
    size_t n = s->nodes, ns = p.n_sections;
    f->nodes = n;
    f->step = s->step;
    f->cell_min = INFINITY;
    int uniform = 1;
    double Z0 = ss_section_impedance(&sec[0]);
    double c0 = sqrt(sec[0].shear_modulus / sec[0].density);
    for (size_t k = 0; k < ns; k++) {
        double c = sqrt(sec[k].shear_modulus / sec[k].density), travel = sec[k].length / c;
        double Z = ss_section_impedance(&sec[k]);
        double l = sec[k].length / (double)cells[k];
        f->cell_min = fmin(f->cell_min, l);
        f->cell_max = fmax(f->cell_max, l);
        double rounding = fabs((double)cells[k] * s->step - travel) / travel;
        if (k == 0 || rounding > f->travel_rounding) {
            f->travel_rounding = rounding;
            f->travel_rounding_section = k + 1;
        }
        uniform = uniform && Z == Z0 && c == c0;
        f->length += sec[k].length;
    }
    /* the torque each segment carries when every node below it is held at
     * its static limit, and the twist it stores (l / (G J) = h / Z) */
    double below = s->bit.static_torque, twist = 0.0;
    for (size_t k = n - 1; k > 0; k--) {
        below += s->contact_static[k];
        twist += below * s->step / s->impedance[k - 1];
    }
    f->breakoff_torque = below;
    f->breakoff_twist = twist;
    double kinetic = s->bit.kinetic_torque;
    for (size_t k = 0; k < n; k++)
        kinetic += s->contact_kinetic[k];
    f->kinetic_torque = kinetic;
    double contact_static = below - s->bit.static_torque, contact_kinetic = kinetic - s->bit.kinetic_torque;
    f->torque_swing = contact_static > 0.0 ? 2.0 * (contact_static - contact_kinetic) : NAN;
    double w1 = NAN;
    size_t found = 0;
    f->period = !ss_sections_natural_frequencies(sec, ns, s->bit_inertia, &w1, 1, &found, err) && found
                    ? 2.0 * pi / w1
                    : NAN;
    f->period_uniform = uniform && s->bit_inertia == 0.0 ? 4.0 * f->length / c0 : NAN;
    f->kp = ss_drive_is_pi(&s->drive) ? s->drive.kp : NAN;
    f->ki = ss_drive_is_pi(&s->drive) ? s->drive.ki : NAN;
    free(cells);
    free(sec);
    ss_dstring_free(&s);
    return SS_OK;
}

int ss_config_dstring_cycle(const ss_config *cfg, size_t i, ss_chain_cycle *cycle, ss_error *err)
{
    double duration = ss_config_value_or(cfg, SS_SET_RUN_DURATION, 60.0), settle = ss_config_value_or(cfg, SS_SET_RUN_SETTLE, 30.0);
    if (!(settle < duration))
        return ss_error_set(err, SS_ERR_INPUT, "run.settle", "run.settle = %g: must be below run.duration = %g (s)",
                            settle, duration);
    ss_dstring *s = NULL;
    int st = ss_config_dstring(cfg, i, 0.0, &s, err);
    if (st)
        return st;
    long every = (long)floor(1e-3 / s->step);
    ss_dstring_options o = {duration, every > 1 ? every : 1};
    st = ss_dstring_analyse(s, &o, settle, cycle, err);
    ss_dstring_free(&s);
    return st;
}

int ss_config_dstring_verdict(const ss_config *cfg, size_t i, ss_chain_verdict *v, ss_error *err)
{
    ss_chain_verdict_options vo;
    int st = ss_config_verdict_options(cfg, &vo, err);
    if (st)
        return st;
    ss_dstring *s = NULL;
    if ((st = ss_config_dstring(cfg, i, 0.0, &s, err)))
        return st;
    st = ss_dstring_decide(s, &vo, v, err);
    ss_dstring_free(&s);
    return st;
}
