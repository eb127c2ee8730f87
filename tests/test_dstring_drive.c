/*
 * The distributed string's top drive over time (issue 13) against values
 * from elsewhere:
 *  - a measured speed that is constant reproduces the speed drive bit for
 *    bit, samples, depth views and energy;
 *  - a measured piecewise-linear speed (knots off the grid) on a uniform
 *    lossless pipe with a free end: the bit speed is d'Alembert's
 *    2 sum_k (-1)^k v(t - (2k + 1) L/c) and the top angle the profile's
 *    integral, at every node time to rounding; drive.acceleration_limit
 *    makes a speed drive turn at min(phi, a t) at the node times;
 *  - one step of the PI drive with set-point knots and torque-limit events
 *    inside it against a hybrid Runge-Kutta integration of its ODE (events
 *    located by bisection on the Runge-Kutta solution);
 *  - a limit below the bit's static torque stalls the drive: the string
 *    carries the limit, its twist tends to T_lim L / (G J_p), the motor is
 *    at +limit exactly, never beyond;
 *  - the lumped string of many elements (CVODE, the same limit, the same
 *    scheduled set point, ZTorque with and without the limit) converges on
 *    the distributed string;
 *  - the energy balance with the limit and a schedule closes at first
 *    order in the cell, as without them;
 *  - bad configs name their key.
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "distributed/dstring_impl.h"
#include "stickslip.h"
#include "dstring_cases.h"
#include "temp_file.h"
#include "test_random.h"

static const double pi = 3.14159265358979323846;

/* ---- 1. a constant measured speed is the speed drive ---- */

static int record_view(void *user, const ss_dstring_view *v)
{
    tape *t = user;
    for (size_t k = 0; k < v->string->nodes; k++) {
        tape_put(t, v->speed[k]);
        tape_put(t, ss_dstring_view_torque(v, k));
    }
    return 0;
}

static ss_dstring *contact_string(rng *r, size_t n)
{
    ss_dstring *s = ss_dstring_create(n);
    s->step = 1e-3;
    for (size_t j = 0; j + 1 < n; j++)
        s->impedance[j] = 300.0 * (j > n / 2 ? 1.5 : 1.0);
    for (size_t k = 0; k < n; k++)
        s->md[k] = 3.0 * (double)k;
    for (size_t k = 1; k + 1 < n; k++) {
        s->contact_static[k] = 40.0 * logu(r, 0.1, 10.0);
        s->contact_kinetic[k] = s->contact_static[k] * u01(r);
        s->drag[k] = 0.3;
    }
    s->bit.static_torque = 3000.0;
    s->bit.kinetic_torque = 1800.0;
    s->drive.mode = SS_DRIVE_SPEED;
    s->drive.speed = 4.0;
    return s;
}

static void test_constant_measured(void)
{
    rng r = {0x1234abcd};
    ss_dstring *a = contact_string(&r, 120);
    r.s = 0x1234abcd;
    ss_dstring *b = contact_string(&r, 120);
    double t[2] = {0.0, 7.3}, w[2] = {4.0, 4.0};
    b->speed_profile = profile_of(2, t, w);
    b->drive.profile = b->speed_profile;
    ss_dstring_options o = {10.0, 3}; /* past the last point: held */
    tape ra = {0}, rb = {0}, va = {0}, vb = {0};
    ss_dstring_summary ma, mb;
    ss_error err;
    CHECK(ss_dstring_run(a, &o, record_row, &ra, record_view, &va, &ma, &err) == SS_OK, "%s", err.message);
    CHECK(ss_dstring_run(b, &o, record_row, &rb, record_view, &vb, &mb, &err) == SS_OK, "%s", err.message);
    CHECK(ra.n == rb.n && ra.n > 1000 && memcmp(ra.v, rb.v, ra.n * sizeof *ra.v) == 0,
          "constant measured speed: samples bit for bit (%zu, %zu values)", ra.n, rb.n);
    CHECK(va.n == vb.n && memcmp(va.v, vb.v, va.n * sizeof *va.v) == 0, "constant measured speed: views bit for bit");
    CHECK(memcmp(&ma, &mb, sizeof ma) == 0, "constant measured speed: energy summary bit for bit");
    CHECK(ma.breakaways > 0, "the string broke away at the bit");
    free(ra.v);
    free(rb.v);
    free(va.v);
    free(vb.v);
    ss_dstring_free(&a);
    ss_dstring_free(&b);
}

/* ---- 2. d'Alembert under a measured speed ---- */

/* The profile's speed and integral at t, by its own formula (linear pieces,
 * held after the last): written here from the definition. */
static double ref_speed(const double *pt, const double *pw, size_t n, double t, double *angle)
{
    double area = 0.0;
    if (t <= 0.0) {
        if (angle)
            *angle = 0.0;
        return t < 0.0 ? 0.0 : pw[0];
    }
    for (size_t k = 0; k + 1 < n; k++) {
        if (t <= pt[k + 1]) {
            double v = pw[k] + (pw[k + 1] - pw[k]) * (t - pt[k]) / (pt[k + 1] - pt[k]);
            if (angle)
                *angle = area + 0.5 * (pw[k] + v) * (t - pt[k]);
            return v;
        }
        area += 0.5 * (pw[k] + pw[k + 1]) * (pt[k + 1] - pt[k]);
    }
    if (angle)
        *angle = area + pw[n - 1] * (t - pt[n - 1]);
    return pw[n - 1];
}

typedef struct dalembert {
    const double *pt, *pw;
    size_t n;
    double T, worst_bit, worst_angle, scale;
    long rows;
} dalembert;

static int dalembert_row(void *user, const ss_chain_sample *s)
{
    dalembert *d = user;
    double want = 0.0, angle;
    for (int k = 0; 2 * k + 1 <= s->t / d->T + 1; k++)
        want += 2.0 * (k % 2 ? -1.0 : 1.0) * ref_speed(d->pt, d->pw, d->n, s->t - (2 * k + 1) * d->T, NULL);
    ref_speed(d->pt, d->pw, d->n, s->t, &angle);
    d->worst_bit = fmax(d->worst_bit, fabs(s->bit_speed - want) / d->scale);
    d->worst_angle = fmax(d->worst_angle, fabs(s->twist + s->bit_angle - angle) / (d->scale * (1.0 + s->t)));
    d->rows++;
    return 0;
}

static void test_measured_dalembert(void)
{
    const size_t segments = 50;
    ss_dstring *s = ss_dstring_create(segments + 1);
    s->step = 1e-3;
    for (size_t j = 0; j < segments; j++)
        s->impedance[j] = 500.0;
    for (size_t k = 0; k <= segments; k++)
        s->md[k] = (double)k;
    /* knots off the grid, a ramp up, a dip, a hold */
    static const double pt[] = {0.0, 0.0123456, 0.0377, 0.0610001, 0.08, 0.1333},
                        pw[] = {0.0, 3.0, 3.0, -1.5, 2.0, 2.5};
    s->speed_profile = profile_of(6, pt, pw);
    s->drive.mode = SS_DRIVE_SPEED;
    s->drive.profile = s->speed_profile;
    dalembert d = {pt, pw, 6, (double)segments * s->step, 0.0, 0.0, 3.0, 0};
    ss_dstring_options o = {0.6, 1};
    ss_dstring_summary m;
    ss_error err;
    CHECK(ss_dstring_run(s, &o, dalembert_row, &d, NULL, NULL, &m, &err) == SS_OK, "%s", err.message);
    printf("measured speed, d'Alembert: %ld rows, bit speed off by %.3g, top angle by %.3g (relative)\n", d.rows,
           d.worst_bit, d.worst_angle);
    CHECK(d.rows == 601, "rows %ld", d.rows);
    CHECK(d.worst_bit < 1e-12, "bit speed against d'Alembert: %.3g", d.worst_bit);
    CHECK(d.worst_angle < 1e-12, "top angle against the profile's integral: %.3g", d.worst_angle);
    /* a lossless pipe and a free end: the energy balance closes to rounding */
    CHECK(fabs(m.work_in - m.stored) <= 1e-11 * fabs(m.stored), "energy: work %.17g stored %.17g", m.work_in, m.stored);
    ss_dstring_free(&s);
}

typedef struct slew_watch {
    double phi, a, worst;
    long rows;
} slew_watch;

static int slew_row(void *user, const ss_chain_sample *s)
{
    slew_watch *w = user;
    w->worst = fmax(w->worst, fabs(s->drive_speed - fmin(w->phi, w->a * s->t)));
    w->rows++;
    return 0;
}

static ss_config *vertical_config(void)
{
    ss_config *cfg = ss_config_create();
    ss_error err;
    const char *ini = "[string]\nmodel = distributed\ncell_length = 10\nviscous_drag = 0.05\n"
                      "[section.1]\nlength = 1000\nod = 0.127\nid = 0.1086\n"
                      "[bit]\nradius = 0.1\nwob = 100000\ninertia = 50\ndamping = 25\n"
                      "[friction]\nmu_s = 0.8\nmu_k = 0.5\n[drive]\nrpm = 60\n[damping]\nratio = 0\n";
    CHECK(ss_config_load_string(cfg, ini, "vertical", &err) == SS_OK, "%s", err.message);
    return cfg;
}

static void test_acceleration_limit(void)
{
    ss_config *cfg = vertical_config();
    set(cfg, "drive.acceleration_limit", "7 rpm/s");
    ss_dstring *s = NULL;
    ss_error err;
    CHECK(ss_config_dstring(cfg, 0, 0.0, &s, &err) == SS_OK, "%s", err.message);
    if (s) {
        const double rpm = 2.0 * pi / 60.0;
        slew_watch w = {60.0 * rpm, 7.0 * rpm, 0.0, 0};
        ss_dstring_options o = {12.0, 7};
        CHECK(ss_dstring_run(s, &o, slew_row, &w, NULL, NULL, NULL, &err) == SS_OK, "%s", err.message);
        CHECK(w.rows > 400 && w.worst <= 1e-13 * w.phi, "slewed speed drive: min(phi, a t) at the nodes, off %.3g",
              w.worst);
        CHECK(s->speed_profile && s->drive.profile == s->speed_profile, "the string owns the slewed profile");
    }
    ss_dstring_free(&s);
    ss_config_free(&cfg);
}

/* ---- 3. one drive step against hybrid Runge-Kutta ---- */

typedef struct hyb {
    double J, R, kp, ki, L, b0, b1, h, t0;
    const double *pt, *pw;
    size_t n;
} hyb;

static double hyb_set(const hyb *H, double s, double *slope)
{
    double t = H->t0 + s;
    for (size_t k = 0; k + 1 < H->n; k++)
        if (t < H->pt[k + 1]) {
            *slope = (H->pw[k + 1] - H->pw[k]) / (H->pt[k + 1] - H->pt[k]);
            return H->pw[k] + *slope * (t - H->pt[k]);
        }
    *slope = 0.0;
    return H->pw[H->n - 1];
}

/* y = (w, z, angle); sat the mode; the piece's set point linear from s0 */
static void hyb_rhs(const hyb *H, int sat, double set0, double slope, double s0, double s, const double *y, double *dy)
{
    double set = set0 + slope * (s - s0), b = H->b0 + (H->b1 - H->b0) * s / H->h;
    double motor = sat ? sat * H->L : H->kp * (set - y[0]) + H->ki * y[1];
    dy[0] = (motor - b - H->R * y[0]) / H->J;
    dy[1] = sat && H->ki > 0.0 ? H->kp / H->ki * (dy[0] - slope) : set - y[0];
    dy[2] = y[0];
}

static void hyb_rk4(const hyb *H, int sat, double set0, double slope, double s0, double s, double d, double *y)
{
    double k1[3], k2[3], k3[3], k4[3], t[3];
    hyb_rhs(H, sat, set0, slope, s0, s, y, k1);
    for (int i = 0; i < 3; i++)
        t[i] = y[i] + 0.5 * d * k1[i];
    hyb_rhs(H, sat, set0, slope, s0, s + 0.5 * d, t, k2);
    for (int i = 0; i < 3; i++)
        t[i] = y[i] + 0.5 * d * k2[i];
    hyb_rhs(H, sat, set0, slope, s0, s + 0.5 * d, t, k3);
    for (int i = 0; i < 3; i++)
        t[i] = y[i] + d * k3[i];
    hyb_rhs(H, sat, set0, slope, s0, s + d, t, k4);
    for (int i = 0; i < 3; i++)
        y[i] += d / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
}

/* The mode the state asks for: free -> +-1 when the PI's output is beyond
 * the limit; at it -> 0 when the PI's own drift turns inwards. */
static int hyb_mode(const hyb *H, int sat, double set, double slope, double s, const double *y)
{
    if (!(H->L > 0.0))
        return 0;
    double u = H->kp * (set - y[0]) + H->ki * y[1];
    if (!sat)
        return u > H->L ? 1 : u < -H->L ? -1 : 0;
    double b = H->b0 + (H->b1 - H->b0) * s / H->h, dw = (sat * H->L - b - H->R * y[0]) / H->J;
    double drift = H->ki > 0.0 ? H->ki * (set - y[0]) - H->kp * (dw - slope) : H->kp * (set - y[0]) - sat * H->L;
    return sat * drift < 0.0 ? 0 : sat;
}

/* Integrates one step: pieces between knots, m substeps each, a switch
 * located by bisection of the substep. Returns the number of switches. */
static int hyb_step(const hyb *H, int *sat, double *y, int m)
{
    int switches = 0;
    double s = 0.0;
    while (s < H->h && switches < 40) {
        double end = H->h;
        for (size_t k = 0; k < H->n; k++)
            if (H->pt[k] - H->t0 > s && H->pt[k] - H->t0 < end)
                end = H->pt[k] - H->t0;
        double slope, set0 = hyb_set(H, s + 0.5 * (end - s), &slope) - slope * 0.5 * (end - s), s0 = s;
        double d = (end - s0) / m;
        for (int i = 0; i < m; i++) {
            double a = s0 + d * i, e = i + 1 == m ? end : s0 + d * (i + 1), z[3] = {y[0], y[1], y[2]};
            hyb_rk4(H, *sat, set0, slope, s0, a, e - a, z);
            int want = hyb_mode(H, *sat, set0 + slope * (e - s0), slope, e, z);
            if (want != *sat) {
                double lo = 0.0, hi = e - a;
                for (int it = 0; it < 80; it++) {
                    double mid = 0.5 * (lo + hi), q[3] = {y[0], y[1], y[2]};
                    hyb_rk4(H, *sat, set0, slope, s0, a, mid, q);
                    if (hyb_mode(H, *sat, set0 + slope * (a + mid - s0), slope, a + mid, q) != *sat)
                        hi = mid;
                    else
                        lo = mid;
                }
                hyb_rk4(H, *sat, set0, slope, s0, a, hi, y);
                s = a + hi;
                *sat = hyb_mode(H, *sat, set0 + slope * (s - s0), slope, s, y);
                switches++;
                if (*sat && H->ki > 0.0) /* the integral at the value that holds the output at the limit */
                    y[1] = (*sat * H->L - H->kp * (set0 + slope * (s - s0) - y[0])) / H->ki;
                goto next_piece;
            }
            memcpy(y, z, sizeof z);
        }
        s = end;
    next_piece:;
    }
    return switches;
}

static void test_step_vs_rk4(void)
{
    rng r = {0x0d15ea5e};
    double worst = 0.0;
    int with_events = 0, with_exits = 0, cases = 400;
    for (int c = 0; c < cases; c++) {
        ss_dstring *s = ss_dstring_create(3);
        double Z = logu(&r, 50.0, 3000.0);
        s->impedance[0] = s->impedance[1] = Z;
        s->md[1] = 1.0;
        s->md[2] = 2.0;
        s->drive.mode = SS_DRIVE_PI;
        s->drive_inertia = logu(&r, 10.0, 5000.0);
        s->drive.kp = Z * logu(&r, 0.1, 30.0);
        s->drive.ki = c % 5 == 4 ? 0.0 : s->drive.kp * logu(&r, 0.01, 30.0);
        s->drive_damping = u01(&r) < 0.5 ? 0.0 : Z * u01(&r);
        double rate = (s->drive.kp + Z + s->drive_damping) / s->drive_inertia;
        s->step = logu(&r, 0.05, 8.0) / rate; /* long steps: the limit comes and goes inside one */
        double h = s->step, t0 = 3.0 * h;
        /* a set point with knots inside the step (and one before it) */
        double pt[8], pw[8];
        size_t n = 0;
        pt[n] = 0.0;
        pw[n++] = logu(&r, 0.5, 10.0);
        pt[n] = t0 - h * u01(&r);
        pw[n++] = logu(&r, 0.5, 10.0);
        int inside = (int)(u01(&r) * 4.0);
        double tk = t0;
        for (int i = 0; i < inside; i++) {
            tk += (t0 + h - tk) * u01(&r) * 0.6;
            if (tk > pt[n - 1]) {
                pt[n] = tk;
                pw[n++] = logu(&r, 0.5, 10.0) * (u01(&r) < 0.2 ? -1.0 : 1.0);
            }
        }
        pt[n] = t0 + h * (1.0 + u01(&r));
        pw[n++] = logu(&r, 0.5, 10.0);
        s->speed_profile = profile_of(n, pt, pw);
        s->drive.profile = s->speed_profile;
        double b0 = Z * logu(&r, 0.1, 10.0) * (u01(&r) < 0.3 ? -1.0 : 1.0), b1 = b0 * (1.0 + 0.5 * (u01(&r) - 0.5));
        double w = pw[1] * (2.0 * u01(&r) - 0.5), zi = (u01(&r) - 0.3) * 5.0;
        /* the limit: a fraction of the output's largest size over the step without it */
        hyb H = {s->drive_inertia, Z + s->drive_damping, s->drive.kp, s->drive.ki, 0.0, b0, b1, h, t0, pt, pw, n};
        double peak = 0.0;
        {
            double y[3] = {w, zi, 0.0};
            int sat = 0;
            for (int k = 1; k <= 64; k++) {
                hyb Hk = H;
                Hk.h = h * k / 64.0;
                Hk.b1 = b0 + (b1 - b0) * k / 64.0;
                double yy[3] = {w, zi, 0.0}, slope;
                hyb_step(&Hk, &sat, yy, 200);
                double set = hyb_set(&H, Hk.h, &slope);
                peak = fmax(peak, fabs(H.kp * (set - yy[0]) + H.ki * yy[1]));
            }
            (void)y;
        }
        double set0s;
        double u0 = H.kp * (hyb_set(&H, 0.0, &set0s) - w) + H.ki * zi;
        H.L = fmax(fabs(u0) * 1.05, peak * logu(&r, 0.3, 0.95));
        if (!(H.L > fabs(u0))) {
            ss_dstring_free(&s);
            continue;
        }
        s->drive.torque_limit = H.L;
        ss_drive_map dm;
        ss_dstring_drive_map(s, &dm);
        ss_drive_state ds = {w, zi, 0, 0, 0.0, 0.0, 0.0};
        ss_drive_out out;
        CHECK(ss_dstring_drive_advance(&dm, &ds, t0, b0, b1, &out) == SS_OK, "case %d: the step", c);
        double y[3] = {w, zi, 0.0};
        int sat = 0, switches = hyb_step(&H, &sat, y, 4000);
        double scale_w = fabs(w) + fabs(pw[1]) + H.L / H.R, scale_z = fabs(zi) + scale_w * h + (H.ki > 0.0 ? H.L / H.ki : 0.0);
        double off = fmax(fabs(ds.w - y[0]) / scale_w, fabs(out.angle - y[2]) / (scale_w * h));
        if (H.ki > 0.0)
            off = fmax(off, fabs(ds.z - y[1]) / scale_z);
        CHECK(off < 1e-9 && sat == ds.sat && (switches > 0) == (out.events > 0),
              "case %d: closed form vs Runge-Kutta off %.3g; mode %d vs %d, events %d vs %d", c, off, ds.sat, sat,
              out.events, switches);
        worst = fmax(worst, off);
        with_events += out.events > 0;
        with_exits += out.events > 1;
        ss_dstring_free(&s);
    }
    printf("drive step vs hybrid Runge-Kutta: worst %.3g; %d steps with a limit event, %d with an exit too\n", worst,
           with_events, with_exits);
    CHECK(with_events > 100 && with_exits > 20, "events %d, exits %d", with_events, with_exits);
}

/* ---- 4. the stall under the limit ---- */

typedef struct limit_watch {
    double limit, worst, at_limit_off;
    long rows, at_limit;
    ss_chain_sample last;
} limit_watch;

static int limit_row(void *user, const ss_chain_sample *s)
{
    limit_watch *w = user;
    w->worst = fmax(w->worst, fabs(s->drive_torque));
    if (fabs(fabs(s->drive_torque) - w->limit) <= 1e-9 * w->limit) {
        w->at_limit++;
        w->at_limit_off = fmax(w->at_limit_off, fabs(fabs(s->drive_torque) - w->limit));
    }
    w->rows++;
    w->last = *s;
    return 0;
}

static void test_stall(void)
{
    ss_config *cfg = vertical_config();
    set(cfg, "friction.mu_s", "20"); /* T_S = 20 x 100 kN x 0.0667 m: the bit holds */
    set(cfg, "friction.mu_k", "0.5");
    set(cfg, "drive.mode", "pi");
    set(cfg, "drive.inertia", "500");
    set(cfg, "drive.torque_limit", "4000");
    set(cfg, "string.viscous_drag", "2");
    ss_dstring *s = NULL;
    ss_error err;
    CHECK(ss_config_dstring(cfg, 0, 0.0, &s, &err) == SS_OK, "%s", err.message);
    if (s) {
        limit_watch w;
        memset(&w, 0, sizeof w);
        w.limit = 4000.0;
        ss_dstring_options o = {150.0, 50};
        ss_dstring_summary m;
        CHECK(ss_dstring_run(s, &o, limit_row, &w, NULL, NULL, &m, &err) == SS_OK, "%s", err.message);
        const double od = 0.127, id = 0.1086, G = 80e9;
        double jp = pi * (pow(od, 4) - pow(id, 4)) / 32.0, want = 4000.0 * 1000.0 / (G * jp);
        printf("stall: twist %.12g, T_lim L/(G J_p) %.12g; drive speed %.3g; at the limit %ld of %ld rows\n",
               w.last.twist, want, w.last.drive_speed, w.at_limit, w.rows);
        CHECK_REL(w.last.twist, want, 1e-6, "the stalled string's twist T_lim L / (G J_p)");
        CHECK(fabs(w.last.drive_speed) < 1e-6, "the drive stopped: %g rad/s", w.last.drive_speed);
        CHECK(w.last.drive_torque == 4000.0, "the motor exactly at its limit: %.17g", w.last.drive_torque);
        CHECK(w.worst <= 4000.0 * (1.0 + 1e-12), "never beyond the limit: %.17g", w.worst);
        CHECK(w.at_limit > w.rows / 2 && w.at_limit_off == 0.0, "at the limit exactly (%ld of %ld rows, off %g)",
              w.at_limit, w.rows, w.at_limit_off);
        CHECK(w.last.phase == SS_PHASE_STICK && m.breakaways == 0, "the bit held");
    }
    ss_dstring_free(&s);
    ss_config_free(&cfg);
}

/* ---- 5. the lumped string converges on the distributed one ---- */

typedef struct series {
    double dt;
    double *w, *m;
    size_t n, cap;
    double limit, worst;
    long at_limit;
} series;

static int series_row(void *user, const ss_chain_sample *s)
{
    series *x = user;
    if (s->event)
        return 0;
    long k = lround(s->t / x->dt);
    if (fabs(s->t - (double)k * x->dt) > 1e-9 || (size_t)k != x->n || x->n == x->cap)
        return 0;
    x->w[x->n] = s->drive_speed;
    x->m[x->n++] = s->drive_torque;
    x->worst = fmax(x->worst, fabs(s->drive_torque));
    x->at_limit += x->limit > 0.0 && fabs(s->drive_torque) == x->limit;
    return 0;
}

static int run_series(const ss_config *cfg, int lumped, double duration, series *x, ss_error *err)
{
    x->n = 0;
    x->worst = 0.0;
    x->at_limit = 0;
    return run_model(cfg, lumped, duration, x->dt, series_row, x, err);
}

static void lumped_convergence(const char *what, const char *const *kv, double duration, double limit,
                               double torque_bound)
{
    enum { ROWS = 2048 };
    static double dw[ROWS], dm[ROWS], lw[ROWS], lm[ROWS];
    series d = {0.01, dw, dm, 0, ROWS, limit, 0.0, 0}, l = {0.01, lw, lm, 0, ROWS, limit, 0.0, 0};
    ss_error err;
    ss_config *cfg = model_config(kv, NULL);
    CHECK(run_series(cfg, 0, duration, &d, &err) == SS_OK, "%s: distributed: %s", what, err.message);
    ss_config_free(&cfg);
    double off_w[3], off_m[3];
    static const char *const elements[3] = {"25", "50", "100"};
    for (int i = 0; i < 3; i++) {
        cfg = model_config(kv, elements[i]);
        CHECK(run_series(cfg, 1, duration, &l, &err) == SS_OK, "%s: lumped: %s", what, err.message);
        ss_config_free(&cfg);
        size_t n = l.n < d.n ? l.n : d.n;
        CHECK(n + 1 >= (size_t)(duration / 0.01), "%s: rows %zu, %zu", what, l.n, d.n);
        off_w[i] = series_off(lw, dw, n);
        off_m[i] = series_off(lm, dm, n);
        if (limit > 0.0)
            CHECK(l.worst <= limit * (1.0 + 1e-9), "%s: lumped motor within the limit", what);
    }
    printf("%s: lumped vs distributed, 25/50/100 elements: drive speed %.3g %.3g %.3g, motor torque %.3g %.3g "
           "%.3g; distributed at the limit %ld of %zu rows\n",
           what, off_w[0], off_w[1], off_w[2], off_m[0], off_m[1], off_m[2], d.at_limit, d.n);
    CHECK(off_w[2] < off_w[1] && off_w[1] < off_w[0], "%s: the drive speed converges (%.3g %.3g %.3g)", what,
          off_w[0], off_w[1], off_w[2]);
    CHECK(off_m[2] < off_m[1] && off_m[1] < off_m[0], "%s: the motor torque converges (%.3g %.3g %.3g)", what,
          off_m[0], off_m[1], off_m[2]);
    CHECK(off_w[2] < 0.01 && off_m[2] < torque_bound, "%s: 100 elements within 1 %% in speed, %g in torque (%.3g, %.3g)",
          what, torque_bound, off_w[2], off_m[2]);
    if (limit > 0.0) {
        CHECK(d.worst <= limit * (1.0 + 1e-12), "%s: distributed motor within the limit (%.17g)", what, d.worst);
        CHECK(d.at_limit > 10, "%s: the limit binds (%ld rows at it)", what, d.at_limit);
    }
}

static void test_lumped_limit(void)
{
    /* from rest through the acceleration limit, so that the limit is reached
     * by the PI's output (a start beyond it is taken differently by the two:
     * docs/control.md) */
    static const char *const kv[] = {"drive.mode", "pi", "drive.inertia", "500", "drive.kp", "3000",
                                     "drive.ki", "3000", "drive.torque_limit", "5500",
                                     "drive.acceleration_limit", "30 rpm/s", NULL};
    lumped_convergence("torque limit", kv, 12.0, 5500.0, 0.01);
}

static void test_lumped_schedule(void)
{
    char path[64];
    const char *csv = "time[s],speed[rpm]\n0,0\n2,50\n4,50\n7,75\n20,75\n";
    write_temp_file("schedule", csv, strlen(csv), path);
    const char *const kv[] = {"drive.mode", "pi", "drive.inertia", "500", "drive.kp", "1500",
                              "drive.ki", "2000", "drive.speed_file", path, NULL};
    lumped_convergence("scheduled set point", kv, 12.0, 0.0, 0.01);
    const char *const kv_limit[] = {"drive.mode", "pi", "drive.inertia", "500", "drive.kp", "1500",
                                    "drive.ki", "2000", "drive.speed_file", path, "drive.torque_limit", "5000", NULL};
    lumped_convergence("scheduled set point and torque limit", kv_limit, 12.0, 5000.0, 0.01);
    remove(path);
}

static void test_lumped_ztorque(void)
{
    /* ZTorque (k = 0.25) on the given stiff inner loop, from rest through
     * the acceleration limit, with and without the torque limit; the
     * low-pass corner at 63 rad/s, which 100 elements of 10 m resolve (the
     * default 1257 rad/s lies above the chain's cut-off 2 c / l = 640 rad/s,
     * and the lumped motor torque then converges only slowly); the motor
     * torque, kp (30000 N m s/rad) times a speed error, converges at about
     * half order (12 %, 8.8 %, 6.3 % at 25/50/100 elements): bound 10 %, 15 %
     * with the limit */
    static const char *const kv[] = {"drive.mode", "ztorque", "drive.inertia", "500", "drive.kp", "30000",
                                     "drive.ki", "30000", "drive.acceleration_limit", "30 rpm/s", "drive.ztorque_lowpass", "0.1", NULL};
    lumped_convergence("ZTorque", kv, 12.0, 0.0, 0.10);
    static const char *const kv_limit[] = {"drive.mode", "ztorque", "drive.inertia", "500", "drive.kp", "30000",
                                           "drive.ki", "30000", "drive.acceleration_limit", "30 rpm/s",
                                           "drive.torque_limit", "5500", "drive.ztorque_lowpass", "0.1", NULL};
    lumped_convergence("ZTorque and torque limit", kv_limit, 12.0, 5500.0, 0.15);
}

/* ---- 6. energy ---- */

static double residual(const ss_dstring_summary *m)
{
    double out = m->dissipated_contact + m->dissipated_drag + m->dissipated_bit + m->dissipated_drive + m->stored;
    return (m->work_in - out) / fmax(fabs(m->work_in), 1e-300);
}

static void test_energy(void)
{
    double res[3];
    long events = 0;
    for (int i = 0; i < 3; i++) {
        ss_dstring *s = energy_string((size_t)100 << i);
        s->drive.mode = SS_DRIVE_PI;
        s->drive.kp = 2000.0;
        s->drive.ki = 4000.0;
        s->drive.torque_limit = 5200.0;
        limit_watch w;
        memset(&w, 0, sizeof w);
        w.limit = 5200.0;
        ss_dstring_options o = {15.0, 100};
        ss_dstring_summary m;
        ss_error err;
        CHECK(ss_dstring_run(s, &o, limit_row, &w, NULL, NULL, &m, &err) == SS_OK, "energy run: %s", err.message);
        res[i] = fabs(residual(&m));
        events += w.at_limit;
        CHECK(w.worst <= 5200.0 * (1.0 + 1e-12), "energy run: within the limit (%.17g)", w.worst);
        ss_dstring_free(&s);
    }
    printf("energy with a schedule and the limit: residual %.3g %.3g %.3g at 100/200/400 cells; %ld rows at the "
           "limit\n",
           res[0], res[1], res[2], events);
    CHECK(events > 0, "the limit binds in the energy runs");
    CHECK(res[0] < 1e-3, "energy balance off by %.3g at 100 cells", res[0]);
    CHECK(res[1] < 0.6 * res[0] && res[2] < 0.6 * res[1], "the balance closes at first order (%.3g %.3g %.3g)", res[0],
          res[1], res[2]);
}

/* ---- 7. bad configs ---- */

static void refused(ss_config *cfg, const char *key, const char *what)
{
    ss_dstring *s = NULL;
    ss_error err;
    int st = ss_config_dstring(cfg, 0, 0.0, &s, &err);
    CHECK(st == SS_ERR_INPUT && strcmp(err.key, key) == 0, "%s: %d %s (%s)", what, st, err.key, err.message);
    ss_dstring_free(&s);
}

static void test_refusals(void)
{
    ss_config *cfg = vertical_config();
    set(cfg, "drive.torque_limit", "5000");
    refused(cfg, "drive.inertia", "a torque limit on a speed drive without its inertia");
    ss_config_free(&cfg);
    cfg = vertical_config();
    set(cfg, "drive.mode", "torque");
    set(cfg, "drive.torque", "5000");
    set(cfg, "drive.inertia", "500");
    set(cfg, "drive.acceleration_limit", "5 rpm/s");
    refused(cfg, "drive.acceleration_limit", "an acceleration limit on a torque drive");
    ss_config_free(&cfg);
    cfg = vertical_config();
    set(cfg, "drive.mode", "measured");
    refused(cfg, "drive.speed_file", "measured without a file");
    set(cfg, "drive.mode", "speed");
    set(cfg, "drive.speed_file", "/nonexistent/speed.csv");
    refused(cfg, "drive.speed_file", "a speed file under a speed drive");
    ss_config_free(&cfg);
    /* the verdict of a speed over time: no limit cycle to prove */
    cfg = vertical_config();
    set(cfg, "drive.acceleration_limit", "5 rpm/s");
    ss_chain_verdict v;
    ss_error err;
    CHECK(ss_config_dstring_verdict(cfg, 0, &v, &err) == SS_ERR_INPUT && strcmp(err.key, "drive.speed_file") == 0,
          "verdict of a slewed drive: %s", err.message);
    ss_config_free(&cfg);
}

int main(void)
{
    setvbuf(stdout, NULL, _IONBF, 0);
    test_constant_measured();
    test_measured_dalembert();
    test_acceleration_limit();
    test_step_vs_rk4();
    test_stall();
    test_energy();
    test_refusals();
    /* the lumped string's convergence (CVODE at 25, 50, 100 elements): its
     * code is memcheck's in test_chain_cvode; here it only takes time */
    if (!getenv("STICKSLIP_MEMCHECK")) {
        test_lumped_limit();
        test_lumped_schedule();
        test_lumped_ztorque();
    }
    return check_report("test_dstring_drive");
}
