/*
 * Test helper for the distributed string's drive tests (test_dstring_drive.c,
 * test_dstring_power.c, test_dstring_schedule.c): a speed profile from
 * arrays, a tape that records every sample's fields, a checked config key,
 * and the vertical 1000 m string they share, distributed or lumped in a
 * number of elements with damping that matches (the lumped mass damping
 * alpha = 0.5 /s is the distributed drag alpha rho J_p and bit damper
 * alpha J_bit), a run of either model and the relative distance of two
 * series. Include after check.h and stickslip.h.
 */
#ifndef STICKSLIP_DSTRING_CASES_H
#define STICKSLIP_DSTRING_CASES_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static inline ss_speed_profile *profile_of(size_t n, const double *t, const double *w)
{
    ss_speed_profile *p = calloc(1, sizeof *p);
    p->n = n;
    p->t = malloc(n * sizeof *p->t);
    p->speed = malloc(n * sizeof *p->speed);
    memcpy(p->t, t, n * sizeof *t);
    memcpy(p->speed, w, n * sizeof *w);
    return p;
}

typedef struct tape {
    double *v;
    size_t n, cap;
} tape;

static inline void tape_put(tape *t, double x)
{
    if (t->n == t->cap) {
        t->cap = t->cap ? 2 * t->cap : 4096;
        t->v = realloc(t->v, t->cap * sizeof *t->v);
    }
    t->v[t->n++] = x;
}

/* ss_chain_sample_fn: every field of the sample onto the tape (user). */
static inline int record_row(void *user, const ss_chain_sample *s)
{
    tape *t = user;
    const double f[] = {s->t, s->bit_angle, s->bit_speed, s->bit_torque, s->friction_torque, s->drive_speed,
                        s->drive_torque, s->surface_torque, s->twist, (double)s->phase};
    for (size_t i = 0; i < sizeof f / sizeof f[0]; i++)
        tape_put(t, f[i]);
    return 0;
}

static inline void set(ss_config *cfg, const char *key, const char *value)
{
    ss_error err;
    CHECK(ss_config_set(cfg, key, value, &err) == SS_OK, "%s = %s: %s", key, value, err.message);
}

/* The vertical string, distributed (elements NULL) or lumped in
 * `elements`, with the keys kv (pairs, NULL-ended). */
static inline ss_config *model_config(const char *const *kv, const char *elements)
{
    const double half_turn = 3.14159265358979323846, od = 0.127, id = 0.1086, rho = 7850.0, alpha = 0.5;
    double jp = half_turn * (pow(od, 4) - pow(id, 4)) / 32.0;
    char text[1024];
    snprintf(text, sizeof text,
             "[string]\nmodel = %s\n[section.1]\nlength = 1000\nod = 0.127\nid = 0.1086\n"
             "[bit]\nradius = 0.1\nwob = 100000\ninertia = 50\n"
             "[friction]\nmu_s = 0.8\nmu_k = 0.5\n[drive]\nrpm = 60\n[damping]\nratio = 0\n",
             elements ? "lumped" : "distributed");
    ss_config *cfg = ss_config_create();
    ss_error err;
    CHECK(ss_config_load_string(cfg, text, "vertical", &err) == SS_OK, "%s", err.message);
    char v[64];
    if (elements) {
        set(cfg, "string.elements", elements);
        set(cfg, "string.mass_damping", "0.5");
    } else {
        set(cfg, "string.cell_length", "5");
        snprintf(v, sizeof v, "%.17g", alpha * rho * jp);
        set(cfg, "string.viscous_drag", v);
        snprintf(v, sizeof v, "%.17g", alpha * 50.0);
        set(cfg, "bit.damping", v);
    }
    for (size_t i = 0; kv[i]; i += 2)
        set(cfg, kv[i], kv[i + 1]);
    return cfg;
}

/* The energy runs' string (test_dstring_drive.c, test_dstring_power.c):
 * `segments` cells of impedance 400 N m s/rad over 0.4 s of travel,
 * contact friction (4000 N m static, 2500 N m kinetic in all) and drag
 * (40 N m s/rad) spread along it, a 1500 kg m^2 drive with a 30 N m s/rad
 * damper following the set point 0, 3 (0.77 s), 3 (2.1 s), 5 rad/s (2.9 s
 * on), a 40 kg m^2 bit with 2000/1200 N m friction; the caller sets the
 * drive's mode, gains and limits. */
static inline ss_dstring *energy_string(size_t segments)
{
    static const double pt[] = {0.0, 0.77, 2.1, 2.9, 30.0}, pw[] = {0.0, 3.0, 3.0, 5.0, 5.0};
    size_t n = segments + 1;
    ss_dstring *s = ss_dstring_create(n);
    s->step = 0.4 / (double)segments;
    for (size_t j = 0; j < segments; j++)
        s->impedance[j] = 400.0;
    for (size_t k = 0; k < n; k++)
        s->md[k] = (double)k;
    for (size_t k = 1; k + 1 < n; k++) {
        s->contact_static[k] = 4000.0 / (double)(n - 2);
        s->contact_kinetic[k] = 2500.0 / (double)(n - 2);
        s->drag[k] = 40.0 / (double)(n - 2);
    }
    s->drive_inertia = 1500.0;
    s->drive_damping = 30.0;
    s->speed_profile = profile_of(5, pt, pw);
    s->drive.profile = s->speed_profile;
    s->bit_inertia = 40.0;
    s->bit.static_torque = 2000.0;
    s->bit.kinetic_torque = 1200.0;
    return s;
}

/* A run of cfg from rest sampled every dt into fn: the lumped string on
 * CVODE (lumped) or the distributed string. */
static inline int run_model(const ss_config *cfg, int lumped, double duration, double dt, ss_chain_sample_fn fn,
                            void *user, ss_error *err)
{
    if (lumped) {
        ss_chain *ch = NULL;
        int st = ss_config_chain(cfg, 0, &ch, err);
        if (st)
            return st;
        ss_chain_options o;
        ss_config_solver(cfg, duration, dt, &o, err);
        o.method = SS_METHOD_CVODE;
        st = ss_chain_run(ch, &o, fn, user, NULL, err);
        ss_chain_free(&ch);
        return st;
    }
    ss_dstring *s = NULL;
    int st = ss_config_dstring(cfg, 0, dt, &s, err);
    if (st)
        return st;
    ss_dstring_options o = {duration, lround(dt / s->step)};
    st = ss_dstring_run(s, &o, fn, user, NULL, NULL, NULL, err);
    ss_dstring_free(&s);
    return st;
}

/* The largest difference of two series over the first n samples, relative
 * to the largest value of the reference b. */
static inline double series_off(const double *a, const double *b, size_t n)
{
    double off = 0.0, scale = 0.0;
    for (size_t i = 0; i < n; i++) {
        off = fmax(off, fabs(a[i] - b[i]));
        scale = fmax(scale, fabs(b[i]));
    }
    return off / scale;
}

#endif
