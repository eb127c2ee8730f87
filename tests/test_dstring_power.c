/*
 * The motor's limits on every mode of the distributed string's drive
 * (issue 13) against closed forms and the lumped string:
 *  - a power limit on a P drive far below its set point, on a string so
 *    long that no wave comes back in the run (the wave from below b = 0):
 *    the drive is J w' = L(w) - R w, R = Z + d, so at the torque limit
 *    w = (T/R)(1 - e^{-R t/J}) until w1 = P/T (t1), then J w w' = P - R w^2:
 *    w^2 = P/R + (w1^2 - P/R) e^{-2R(t - t1)/J}; T_m w0 = P on it, never
 *    beyond; with R -> 0 this is the w^2 = (P/T)^2 + 2P(t - t1)/J;
 *  - a speed drive with a torque limit on that string, its set speed
 *    ramped by drive.acceleration_limit to a level below T/R: it holds the
 *    ramp with J a + R a t until that reaches T (t1), then is free at T,
 *    w = T/R + (w(t1) - T/R) e^{-R(t - t1)/J}, until it meets its set speed
 *    (t2), and holds it again with R Omega;
 *  - the same with a power limit (the torque that holds the ramp reaching
 *    P / Omega), after which J w w' = P - R w^2 as above;
 *  - the lumped string of many elements (CVODE) converges on the
 *    distributed one under a PI with a torque and power limit (leaving the
 *    limit by the PI's own drift), ZTorque with a power limit, and a speed
 *    drive with a torque limit (its motor torque's mean difference: the
 *    largest is a jump onto or off the limit one sample early or late);
 *  - the energy balance with contact, drag, a scheduled set point and a
 *    power limit on the PI, or a speed drive's torque and power limit,
 *    closes at first order in the cell;
 *  - a speed drive's limit without drive.inertia names that key.
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "stickslip.h"
#include "dstring_cases.h"

enum { ROWS = 4096 };

typedef struct rows {
    size_t n;
    double t[ROWS], w[ROWS], m[ROWS];
} rows;

static int row(void *user, const ss_chain_sample *s)
{
    rows *r = user;
    if (s->event || r->n == ROWS)
        return 0;
    r->t[r->n] = s->t;
    r->w[r->n] = s->drive_speed;
    r->m[r->n++] = s->drive_torque;
    return 0;
}

/* A 20 km pipe: 2 L / c = 12.5 s, longer than the runs. */
static ss_config *long_string(void)
{
    ss_config *cfg = ss_config_create();
    ss_error err;
    const char *ini = "[string]\nmodel = distributed\ncell_length = 20\n"
                      "[section.1]\nlength = 20000\nod = 0.127\nid = 0.1086\n"
                      "[bit]\nradius = 0.1\nwob = 100000\n"
                      "[friction]\nmu_s = 0.8\nmu_k = 0.5\n[drive]\ninertia = 500\n[damping]\nratio = 0\n";
    CHECK(ss_config_load_string(cfg, ini, "long", &err) == SS_OK, "%s", err.message);
    return cfg;
}

static int run_rows(const ss_config *cfg, double duration, double dt, rows *r, double *R, ss_error *err)
{
    ss_dstring *s = NULL;
    int st = ss_config_dstring(cfg, 0, dt, &s, err);
    if (st)
        return st;
    *R = s->impedance[0] + s->drive_damping;
    r->n = 0;
    ss_dstring_options o = {duration, lround(dt / s->step)};
    st = ss_dstring_run(s, &o, row, r, NULL, NULL, NULL, err);
    ss_dstring_free(&s);
    return st;
}

static void test_power_closed_form(void)
{
    static rows r;
    ss_config *cfg = long_string();
    set(cfg, "drive.mode", "pi");
    set(cfg, "drive.rpm", "1000 rad/s");
    set(cfg, "drive.kp", "1e5");
    set(cfg, "drive.ki", "0");
    set(cfg, "drive.torque_limit", "10000");
    set(cfg, "drive.power_limit", "200 kW");
    ss_error err;
    double R = 0.0;
    CHECK(run_rows(cfg, 10.0, 0.005, &r, &R, &err) == SS_OK, "%s", err.message);
    const double J = 500.0, T = 10000.0, P = 200000.0, w1 = P / T, t1 = -(J / R) * log(1.0 - w1 * R / T);
    double worst = 0.0, power_off = 0.0, top = 0.0;
    for (size_t i = 0; i < r.n; i++) {
        double t = r.t[i], want = t <= t1 ? (T / R) * (1.0 - exp(-R * t / J))
                                          : sqrt(P / R + (w1 * w1 - P / R) * exp(-2.0 * R * (t - t1) / J));
        worst = fmax(worst, fabs(r.w[i] - want) / fmax(want, 1.0));
        top = fmax(top, fabs(r.m[i] * r.w[i]));
        if (t > t1 + 0.01)
            power_off = fmax(power_off, fabs(r.m[i] * r.w[i] - P) / P);
        else if (t < t1 - 0.01)
            CHECK(r.m[i] == T, "at the torque limit at t = %g: %.17g", t, r.m[i]);
    }
    printf("power limit, P drive on a long string: R = %.6g, t1 = %.6g s; w0 off the closed form %.3g relative, "
           "T_m w0 off P %.3g, max |T_m w0| %.17g W\n",
           R, t1, worst, power_off, top);
    CHECK(r.n > 1500, "rows %zu", r.n);
    CHECK(worst <= 1e-9, "w0 against the closed form of the torque then the power limit: %.3g", worst);
    CHECK(power_off <= 1e-12, "T_m w0 = P on the power limit: %.3g", power_off);
    CHECK(top <= P * (1.0 + 1e-12), "never beyond P: %.17g", top);
    ss_config_free(&cfg);
}

static void test_speed_closed_form(int power)
{
    static rows r;
    ss_config *cfg = long_string();
    set(cfg, "drive.mode", "speed");
    set(cfg, "drive.rpm", "4 rad/s");
    set(cfg, "drive.acceleration_limit", "1 rad/s^2");
    if (power)
        set(cfg, "drive.power_limit", "5000 W");
    else
        set(cfg, "drive.torque_limit", "1500");
    ss_error err;
    double R = 0.0;
    CHECK(run_rows(cfg, 10.0, 0.005, &r, &R, &err) == SS_OK, "%s", err.message);
    const double J = 500.0, a = 1.0, W = 4.0;
    double t1, w1, t2;
    if (!power) { /* J a + R a t1 = T */
        const double T = 1500.0;
        t1 = (T - J * a) / (R * a);
        w1 = a * t1;
        t2 = t1 + (J / R) * log((T / R - w1) / (T / R - W));
    } else { /* (J a + R a t) a t = P */
        const double P = 5000.0;
        t1 = (-J * a + sqrt(J * a * J * a + 4.0 * R * a * P)) / (2.0 * R * a);
        w1 = a * t1;
        /* w^2 = P/R + (w1^2 - P/R) e^{-2R(t - t1)/J} = W^2 */
        t2 = t1 + (J / (2.0 * R)) * log((P / R - w1 * w1) / (P / R - W * W));
    }
    CHECK(w1 < W && t2 > t1 && t2 < 9.0, "the case: t1 %g, w1 %g, t2 %g", t1, w1, t2);
    double worst = 0.0, torque_off = 0.0, limit_top = 0.0;
    for (size_t i = 0; i < r.n; i++) {
        double t = r.t[i], want, motor;
        if (t <= t1) {
            want = a * t;
            motor = J * a + R * a * t;
        } else if (t <= t2) {
            if (!power) {
                want = 1500.0 / R + (w1 - 1500.0 / R) * exp(-R * (t - t1) / J);
                motor = 1500.0;
            } else {
                want = sqrt(5000.0 / R + (w1 * w1 - 5000.0 / R) * exp(-2.0 * R * (t - t1) / J));
                motor = 5000.0 / want;
            }
        } else {
            want = W;
            motor = R * W;
        }
        if (fabs(t - t1) < 0.006 || fabs(t - t2) < 0.006)
            continue; /* (the sample of the step with the event) */
        worst = fmax(worst, fabs(r.w[i] - want) / W);
        torque_off = fmax(torque_off, fabs(r.m[i] - motor) / fabs(motor));
        limit_top = fmax(limit_top, power ? fabs(r.m[i] * r.w[i]) / 5000.0 : fabs(r.m[i]) / 1500.0);
    }
    printf("speed drive with a %s limit: t1 = %.6g s, t2 = %.6g s; w0 off %.3g, motor off %.3g relative, "
           "at most %.17g of the limit\n",
           power ? "power" : "torque", t1, t2, worst, torque_off, limit_top);
    CHECK(r.n > 1500, "rows %zu", r.n);
    CHECK(worst <= 1e-9, "w0: held, free at the limit, held again: %.3g", worst);
    CHECK(torque_off <= 1e-9, "the motor torque: J a + R a t, the limit, R Omega: %.3g", torque_off);
    CHECK(limit_top <= 1.0 + 1e-12, "never beyond the limit: %.17g", limit_top);
    ss_config_free(&cfg);
}

static int run_lumped(const ss_config *cfg, double duration, double dt, rows *r, ss_error *err)
{
    ss_chain *ch = NULL;
    int st = ss_config_chain(cfg, 0, &ch, err);
    if (st)
        return st;
    ss_chain_options o;
    ss_config_solver(cfg, duration, dt, &o, err);
    o.method = SS_METHOD_CVODE;
    r->n = 0;
    st = ss_chain_run(ch, &o, row, r, NULL, err);
    ss_chain_free(&ch);
    return st;
}

/* The largest difference at common sample times, relative to the largest
 * value of the distributed string's. */
static double off(const rows *l, const rows *d, int torque, double *mean)
{
    double o = 0.0, scale = 0.0, sum = 0.0;
    size_t j = 0, k = 0;
    for (size_t i = 0; i < d->n; i++) {
        while (j < l->n && l->t[j] < d->t[i] - 1e-9)
            j++;
        if (j == l->n)
            break;
        if (fabs(l->t[j] - d->t[i]) > 1e-9)
            continue;
        const double *a = torque ? l->m : l->w, *b = torque ? d->m : d->w;
        o = fmax(o, fabs(a[j] - b[i]));
        sum += fabs(a[j] - b[i]);
        k++;
        scale = fmax(scale, fabs(b[i]));
    }
    *mean = sum / (double)(k ? k : 1) / scale;
    return o / scale;
}

static void convergence(const char *what, const char *const *kv, double duration, double power, double bound,
                        int jumps)
{
    static rows d, l;
    ss_error err;
    ss_config *cfg = model_config(kv, NULL);
    double R;
    CHECK(run_rows(cfg, duration, 0.01, &d, &R, &err) == SS_OK, "%s: distributed: %s", what, err.message);
    ss_config_free(&cfg);
    double top = 0.0;
    long at_power = 0;
    for (size_t i = 0; i < d.n; i++) {
        top = fmax(top, fabs(d.m[i] * d.w[i]));
        at_power += fabs(fabs(d.m[i] * d.w[i]) - power) <= 1e-9 * power;
    }
    double ow[3], om[3], mw[3], mm[3];
    static const char *const elements[3] = {"25", "50", "100"};
    for (int i = 0; i < 3; i++) {
        cfg = model_config(kv, elements[i]);
        CHECK(run_lumped(cfg, duration, 0.01, &l, &err) == SS_OK, "%s: lumped: %s", what, err.message);
        ss_config_free(&cfg);
        ow[i] = off(&l, &d, 0, &mw[i]);
        om[i] = off(&l, &d, 1, &mm[i]);
        if (jumps) /* the largest difference is at a jump of the motor, one step early or late: the mean */
            om[i] = mm[i];
    }
    printf("%s: lumped vs distributed, 25/50/100 elements: drive speed %.3g %.3g %.3g, motor torque %.3g %.3g %.3g%s; "
           "distributed at the power limit %ld of %zu rows, max |T_m w0| %.17g W\n",
           what, ow[0], ow[1], ow[2], om[0], om[1], om[2], jumps ? " (mean)" : "", at_power, d.n, top);
    CHECK(d.n + 1 >= (size_t)(duration / 0.01), "%s: rows %zu", what, d.n);
    CHECK(ow[2] < ow[1] && ow[1] < ow[0], "%s: the drive speed converges (%.3g %.3g %.3g)", what, ow[0], ow[1], ow[2]);
    CHECK(om[2] < om[1] && om[1] < om[0], "%s: the motor torque converges (%.3g %.3g %.3g)", what, om[0], om[1],
          om[2]);
    CHECK(ow[2] < 0.01 && om[2] < bound, "%s: 100 elements within 1 %% in speed, %g in torque (%.3g, %.3g)", what,
          bound, ow[2], om[2]);
    if (power > 0.0) {
        CHECK(top <= power * (1.0 + 1e-12), "%s: never beyond the power limit (%.17g)", what, top);
        CHECK(at_power > 10, "%s: the power limit binds (%ld rows at it)", what, at_power);
    }
}

static void test_lumped_power(void)
{
    static const char *const kv[] = {"drive.mode", "pi", "drive.inertia", "500", "drive.kp", "3000",
                                     "drive.ki", "3000", "drive.torque_limit", "8000", "drive.power_limit", "30 kW",
                                     "drive.acceleration_limit", "30 rpm/s", NULL};
    convergence("PI with torque and power limits", kv, 12.0, 30000.0, 0.01, 0);
}

static void test_lumped_ztorque_power(void)
{
    /* ZTorque (k = 0.25) on a stiff inner loop, the low-pass corner at 63 rad/s as in
     * tests/test_dstring_drive.c (whose motor torque converges at about half order: bound 15 %) */
    static const char *const kv[] = {"drive.mode", "ztorque", "drive.inertia", "500", "drive.kp", "30000",
                                     "drive.ki", "30000", "drive.acceleration_limit", "30 rpm/s",
                                     "drive.power_limit", "30 kW", "drive.ztorque_lowpass", "0.1", NULL};
    convergence("ZTorque with a power limit", kv, 12.0, 30000.0, 0.15, 0);
}

static void test_lumped_speed(void)
{
    static const char *const kv[] = {"drive.mode", "speed", "drive.inertia", "500", "drive.torque_limit", "4500",
                                     "drive.acceleration_limit", "30 rpm/s", NULL};
    convergence("speed drive with a torque limit", kv, 12.0, 0.0, 0.02, 1);
}

typedef struct top_watch {
    double power, limit, worst_power, worst_torque;
    long at_limit;
} top_watch;

static int top_row(void *user, const ss_chain_sample *s)
{
    top_watch *w = user;
    double p = fabs(s->drive_torque * s->drive_speed), L = w->limit > 0.0 ? w->limit : INFINITY;
    if (w->power > 0.0)
        L = fmin(L, w->power / fmax(fabs(s->drive_speed), 1e-300));
    w->worst_power = fmax(w->worst_power, p);
    w->worst_torque = fmax(w->worst_torque, fabs(s->drive_torque));
    w->at_limit += fabs(fabs(s->drive_torque) - L) <= 1e-9 * L;
    return 0;
}

/* The energy balance of test_dstring_drive.c's energy runs (contact along
 * the string, drag, a massive bit, a scheduled set point) with a power
 * limit on the PI, and a speed drive with a torque and a power limit: it
 * closes at first order in the cell as without them. */
static void test_energy(int speed)
{
    double res[3];
    long events = 0;
    for (int i = 0; i < 3; i++) {
        ss_dstring *s = energy_string((size_t)100 << i);
        s->drive.mode = speed ? SS_DRIVE_SPEED : SS_DRIVE_PI;
        s->drive.kp = speed ? 0.0 : 2000.0;
        s->drive.ki = speed ? 0.0 : 4000.0;
        s->drive.torque_limit = speed ? 5200.0 : 0.0;
        s->drive.power_limit = speed ? 20000.0 : 18000.0;
        s->drive.speed = 0.0;
        top_watch w = {s->drive.power_limit, s->drive.torque_limit, 0.0, 0.0, 0};
        ss_dstring_options o = {15.0, 100};
        ss_dstring_summary m;
        ss_error err;
        CHECK(ss_dstring_run(s, &o, top_row, &w, NULL, NULL, &m, &err) == SS_OK, "energy run: %s", err.message);
        double out = m.dissipated_contact + m.dissipated_drag + m.dissipated_bit + m.dissipated_drive + m.stored;
        res[i] = fabs((m.work_in - out) / m.work_in);
        events += w.at_limit;
        CHECK(w.worst_power <= s->drive.power_limit * (1.0 + 1e-12), "energy run: within the power limit (%.17g)",
              w.worst_power);
        if (speed)
            CHECK(w.worst_torque <= 5200.0 * (1.0 + 1e-12), "energy run: within the torque limit (%.17g)",
                  w.worst_torque);
        ss_dstring_free(&s);
    }
    printf("energy, %s: residual %.3g %.3g %.3g at 100/200/400 cells; %ld rows at the limit\n",
           speed ? "a speed drive with a torque and power limit" : "a PI with a power limit", res[0], res[1], res[2],
           events);
    CHECK(events > 0, "the limit binds in the energy runs");
    CHECK(res[0] < 1e-3, "energy balance off by %.3g at 100 cells", res[0]);
    CHECK(res[1] < 0.6 * res[0] && res[2] < 0.6 * res[1], "the balance closes at first order (%.3g %.3g %.3g)", res[0],
          res[1], res[2]);
}

static void test_refused(void)
{
    ss_config *cfg = long_string();
    set(cfg, "drive.mode", "speed");
    set(cfg, "drive.rpm", "60");
    set(cfg, "drive.torque_limit", "5000");
    ss_dstring *s = NULL;
    ss_error err;
    /* with the inertia it runs */
    CHECK(ss_config_dstring(cfg, 0, 0.0, &s, &err) == SS_OK, "%s", err.message);
    ss_dstring_free(&s);
    ss_config_free(&cfg);
    cfg = ss_config_create();
    const char *ini = "[string]\nmodel = distributed\ncell_length = 20\n[section.1]\nlength = 1000\nod = 0.127\n"
                      "id = 0.1086\n[bit]\nradius = 0.1\nwob = 100000\n[friction]\nmu_s = 0.8\nmu_k = 0.5\n[drive]\nrpm = 60\n"
                      "torque_limit = 5000\n";
    CHECK(ss_config_load_string(cfg, ini, "no inertia", &err) == SS_OK, "%s", err.message);
    int st = ss_config_dstring(cfg, 0, 0.0, &s, &err);
    CHECK(st == SS_ERR_INPUT && strcmp(err.key, "drive.inertia") == 0, "a speed drive's limit without its inertia: %s",
          err.message);
    ss_dstring_free(&s);
    ss_config_free(&cfg);
}

int main(void)
{
    setvbuf(stdout, NULL, _IONBF, 0);
    test_power_closed_form();
    test_speed_closed_form(0);
    test_speed_closed_form(1);
    test_energy(0);
    test_energy(1);
    test_refused();
    /* the lumped string's convergence (CVODE at 25, 50, 100 elements): its
     * code is memcheck's in test_chain_cvode; here it only takes time */
    if (!getenv("STICKSLIP_MEMCHECK")) {
        test_lumped_power();
        test_lumped_ztorque_power();
        test_lumped_speed();
    }
    return check_report("test_dstring_power");
}
