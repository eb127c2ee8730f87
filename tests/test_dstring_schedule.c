/*
 * Schedules on the distributed string (run.schedule, [schedule]; issue 13,
 * docs/control.md section 7, docs/distributed.md) against values from
 * elsewhere:
 *  - a drive.rpm schedule is the same profile as drive.speed_file: point
 *    for point, and the runs (a PI's set point, a speed drive's imposed
 *    speed) bit for bit;
 *  - a set-point step (a time given twice): steep ramps in a speed file
 *    converge on it at first order in the ramp's width, and the lumped
 *    string of 25, 50, 100 elements (CVODE, the same schedule) converges on
 *    the distributed string; a step under the torque-limited PI and ZTorque
 *    runs finite, its energy too;
 *  - a WOB step that takes the static limit below the torque that holds the
 *    bit breaks it away at the step's time inside the grid step: the bit's
 *    speed at the step's end is the closed-form slip from that time (the
 *    step is cut at the load's point); a WOB ramp breaks it away where the
 *    hold torque meets the ramp, and the slip under the kinetic torque that
 *    the ramp goes on lowering is the closed form too; a massless bit reads
 *    the factor at the node times (it breaks away at the first at or after
 *    the step);
 *  - off bottom from t = 0 by a schedule is bit.on_bottom = false (a
 *    vertical string, where the WOB's tension changes no contact), bit for
 *    bit; tagging bottom later is the same run up to the tag;
 *  - the profiles a config builds (the bit's torques at factor 1, the
 *    factor W(t) / bit.wob).
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "stickslip.h"
#include "dstring_cases.h"
#include "temp_file.h"

static const double pi = 3.14159265358979323846;

/* The distributed run of cfg sampled every dt onto a tape; the string's
 * step in *step when not NULL. */
static int run_tape(const ss_config *cfg, double duration, double dt, tape *t, double *step, ss_error *err)
{
    ss_dstring *s = NULL;
    int st = ss_config_dstring(cfg, 0, dt, &s, err);
    if (st)
        return st;
    if (step)
        *step = s->step;
    ss_dstring_options o = {duration, lround(dt / s->step)};
    st = ss_dstring_run(s, &o, record_row, t, NULL, NULL, NULL, err);
    ss_dstring_free(&s);
    return st;
}

/* ---- 1. a drive.rpm schedule is drive.speed_file ---- */

static void test_schedule_is_speed_file(void)
{
    char sched[64], speed[64];
    const char *a = "time[s],key,value,ramp[s]\n0,drive.rpm,0 rpm,\n0,drive.rpm,50 rpm,2\n4,drive.rpm,75 rpm,3\n";
    const char *b = "time[s],speed[rpm]\n0,0\n2,50\n4,50\n7,75\n";
    write_temp_file("dsched", a, strlen(a), sched);
    write_temp_file("dspeed", b, strlen(b), speed);
    static const char *const modes[2][2] = {{"pi", "pi"}, {"speed", "measured"}};
    for (int m = 0; m < 2; m++) {
        const char *const kv_s[] = {"drive.mode", modes[m][0], "drive.inertia", "500", "drive.kp", "1500",
                                    "drive.ki", "2000", "run.schedule", sched, NULL};
        const char *const kv_f[] = {"drive.mode", modes[m][1], "drive.inertia", "500", "drive.kp", "1500",
                                    "drive.ki", "2000", "drive.speed_file", speed, NULL};
        ss_config *cs = model_config(kv_s, NULL), *cf = model_config(kv_f, NULL);
        ss_dstring *ds = NULL, *df = NULL;
        ss_error err;
        CHECK(ss_config_dstring(cs, 0, 0.01, &ds, &err) == SS_OK, "schedule: %s", err.message);
        CHECK(ss_config_dstring(cf, 0, 0.01, &df, &err) == SS_OK, "speed file: %s", err.message);
        if (ds && df) {
            const ss_speed_profile *p = ds->drive.profile, *q = df->drive.profile;
            CHECK(p && q && p->n == q->n, "%s: as many points (%zu, %zu)", modes[m][0], p ? p->n : 0,
                  q ? q->n : 0);
            for (size_t i = 0; p && q && i < p->n && i < q->n; i++)
                CHECK(p->t[i] == q->t[i] && p->speed[i] == q->speed[i],
                      "%s: point %zu: (%.17g, %.17g) vs (%.17g, %.17g)", modes[m][0], i, p->t[i], p->speed[i],
                      q->t[i], q->speed[i]);
            CHECK(ds->load == NULL, "no load over time");
        }
        ss_dstring_free(&ds);
        ss_dstring_free(&df);
        tape ts = {0}, tf = {0};
        CHECK(run_tape(cs, 10.0, 0.01, &ts, NULL, &err) == SS_OK, "schedule run: %s", err.message);
        CHECK(run_tape(cf, 10.0, 0.01, &tf, NULL, &err) == SS_OK, "speed file run: %s", err.message);
        CHECK(ts.n == tf.n && ts.n > 0 && memcmp(ts.v, tf.v, ts.n * sizeof *ts.v) == 0,
              "%s: the drive.rpm schedule's run is drive.speed_file's bit for bit (%zu, %zu values)", modes[m][0],
              ts.n, tf.n);
        free(ts.v);
        free(tf.v);
        ss_config_free(&cs);
        ss_config_free(&cf);
    }
    remove(sched);
    remove(speed);
}

/* ---- 2. a set-point step: steep ramps and the lumped string converge on it ---- */

/* The largest difference of two tapes' column col, relative to the largest
 * value of b's. */
static double tape_off(const tape *a, const tape *b, int col)
{
    double off = 0.0, scale = 0.0;
    size_t n = a->n < b->n ? a->n : b->n;
    for (size_t i = (size_t)col; i < n; i += 10) {
        off = fmax(off, fabs(a->v[i] - b->v[i]));
        scale = fmax(scale, fabs(b->v[i]));
    }
    return off / scale;
}

static const char *const step_schedule = "time[s],key,value,ramp[s]\n0,drive.rpm,50 rpm,\n4.0037,drive.rpm,75 rpm,\n";

static void test_step_vs_ramps(void)
{
    char sched[64];
    write_temp_file("dstep", step_schedule, strlen(step_schedule), sched);
    for (int m = 0; m < 2; m++) {
        const char *mode = m ? "speed" : "pi";
        const char *const kv[] = {"drive.mode", mode, "drive.inertia", "500", "drive.kp", "1500",
                                  "drive.ki", "2000", "run.schedule", sched, NULL};
        ss_config *cfg = model_config(kv, NULL);
        ss_error err;
        ss_dstring *s = NULL;
        CHECK(ss_config_dstring(cfg, 0, 0.01, &s, &err) == SS_OK, "%s", err.message);
        if (s) {
            const ss_speed_profile *p = s->drive.profile;
            CHECK(p && p->n == 3 && p->t[1] == 4.0037 && p->t[2] == 4.0037 && p->speed[2] == 75.0 * pi / 30.0,
                  "%s: the step is a time given twice", mode);
        }
        ss_dstring_free(&s);
        tape ref = {0};
        CHECK(run_tape(cfg, 8.0, 0.01, &ref, NULL, &err) == SS_OK, "%s: step: %s", mode, err.message);
        int finite = 1;
        for (size_t i = 0; i < ref.n; i++)
            finite &= isfinite(ref.v[i]);
        CHECK(finite, "%s: the run with a step is finite", mode);
        ss_config_free(&cfg);
        /* ramps of width eps from the step's time in a speed file */
        double off_w[3], off_m[3];
        const double eps[3] = {1e-2, 1e-3, 1e-4};
        for (int k = 0; k < 3; k++) {
            char csv[256], path[64];
            snprintf(csv, sizeof csv, "time[s],speed[rpm]\n0,50\n4.0037,50\n%.17g,75\n20,75\n", 4.0037 + eps[k]);
            write_temp_file("dramp", csv, strlen(csv), path);
            const char *const kf[] = {"drive.mode", m ? "measured" : "pi", "drive.inertia", "500", "drive.kp", "1500",
                                      "drive.ki", "2000", "drive.speed_file", path, NULL};
            ss_config *cf = model_config(kf, NULL);
            tape t = {0};
            CHECK(run_tape(cf, 8.0, 0.01, &t, NULL, &err) == SS_OK, "%s: ramp: %s", mode, err.message);
            off_w[k] = tape_off(&t, &ref, 5);
            off_m[k] = tape_off(&t, &ref, 6);
            free(t.v);
            ss_config_free(&cf);
            remove(path);
        }
        printf("%s: ramps of 1e-2, 1e-3, 1e-4 s vs the step: drive speed %.3g %.3g %.3g, motor torque %.3g %.3g "
               "%.3g\n",
               mode, off_w[0], off_w[1], off_w[2], off_m[0], off_m[1], off_m[2]);
        if (!m) {
            /* the PI: the response is continuous in the ramp's width, first order */
            CHECK(off_w[1] < 0.2 * off_w[0] && off_w[2] < 0.2 * off_w[1], "pi: speed converges at first order");
            CHECK(off_m[1] < 0.2 * off_m[0] && off_m[2] < 0.2 * off_m[1], "pi: torque converges at first order");
            CHECK(off_w[2] < 1e-4, "pi: a 1e-4 s ramp within 1e-4 of the step");
        } else {
            /* a speed drive takes its speed at the node times (0.01 s cells here: the string's step is
             * about 1.6 ms): a ramp narrower than the step is the step at every node time but the one
             * inside it */
            CHECK(off_w[2] <= off_w[1] && off_w[1] <= off_w[0], "speed: the ramps converge");
        }
        free(ref.v);
    }
    remove(sched);
}

/* A step under a torque-limited PI and ZTorque, and the energy's account:
 * the drive's pieces pass the step's piece of length 0 (before, its slope
 * (v1 - v0) / 0 made the set point NaN on it: the motor's work NaN, and at
 * the limit the integral NaN; a ZTorque run with the limit and a step did
 * not finish). */
static void test_step_limited(void)
{
    char sched[64];
    const char *a = "time[s],key,value,ramp[s]\n0,drive.rpm,50 rpm,\n2.0037,drive.rpm,120 rpm,\n";
    write_temp_file("dlim", a, strlen(a), sched);
    static const char *const modes[2] = {"pi", "ztorque"};
    for (int m = 0; m < 2; m++) {
        const char *const kv[] = {"drive.mode", modes[m], "drive.inertia", "500", "drive.torque_limit", "4000",
                                  "run.schedule", sched, NULL};
        ss_config *cfg = model_config(kv, NULL);
        ss_dstring *s = NULL;
        ss_error err;
        CHECK(ss_config_dstring(cfg, 0, 0.01, &s, &err) == SS_OK, "%s", err.message);
        if (s) {
            tape t = {0};
            ss_dstring_summary sum;
            ss_dstring_options o = {4.0, lround(0.01 / s->step)};
            CHECK(ss_dstring_run(s, &o, record_row, &t, NULL, NULL, &sum, &err) == SS_OK, "%s", err.message);
            int finite = isfinite(sum.work_in) && isfinite(sum.dissipated_drive), at_limit = 0;
            for (size_t i = 0; i < t.n; i++) {
                finite &= isfinite(t.v[i]);
                at_limit += i % 10 == 6 && t.v[i] == 4000.0;
            }
            CHECK(finite, "%s: a step at the torque limit: the run and its energy finite", modes[m]);
            CHECK(at_limit > 10, "%s: the limit binds (%d rows)", modes[m], at_limit);
            free(t.v);
        }
        ss_dstring_free(&s);
        ss_config_free(&cfg);
    }
    remove(sched);
}

typedef struct series {
    double dt;
    double *w, *m;
    size_t n, cap;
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
    return 0;
}

static int run_series(const ss_config *cfg, int lumped, double duration, series *x, ss_error *err)
{
    x->n = 0;
    return run_model(cfg, lumped, duration, x->dt, series_row, x, err);
}

static void test_step_vs_lumped(void)
{
    enum { ROWS = 1024 };
    static double dw[ROWS], dm[ROWS], lw[ROWS], lm[ROWS];
    const double duration = 8.0;
    char sched[64];
    write_temp_file("dlump", step_schedule, strlen(step_schedule), sched);
    const char *const kv[] = {"drive.mode", "pi", "drive.inertia", "500", "drive.kp", "1500",
                              "drive.ki", "2000", "run.schedule", sched, NULL};
    series d = {0.01, dw, dm, 0, ROWS}, l = {0.01, lw, lm, 0, ROWS};
    ss_error err;
    ss_config *cfg = model_config(kv, NULL);
    CHECK(run_series(cfg, 0, duration, &d, &err) == SS_OK, "distributed: %s", err.message);
    ss_config_free(&cfg);
    double off_w[3], off_m[3];
    static const char *const elements[3] = {"25", "50", "100"};
    for (int i = 0; i < 3; i++) {
        cfg = model_config(kv, elements[i]);
        CHECK(run_series(cfg, 1, duration, &l, &err) == SS_OK, "lumped: %s", err.message);
        ss_config_free(&cfg);
        size_t n = l.n < d.n ? l.n : d.n;
        CHECK(n + 1 >= (size_t)(duration / 0.01), "rows %zu, %zu", l.n, d.n);
        off_w[i] = series_off(lw, dw, n);
        off_m[i] = series_off(lm, dm, n);
    }
    printf("set-point step: lumped vs distributed, 25/50/100 elements: drive speed %.3g %.3g %.3g, motor torque "
           "%.3g %.3g %.3g\n",
           off_w[0], off_w[1], off_w[2], off_m[0], off_m[1], off_m[2]);
    CHECK(off_w[2] < off_w[1] && off_w[1] < off_w[0], "the drive speed converges");
    CHECK(off_m[2] < off_m[1] && off_m[1] < off_m[0], "the motor torque converges");
    CHECK(off_w[2] < 0.01 && off_m[2] < 0.02, "100 elements within 1 %% in speed, 2 %% in torque");
    remove(sched);
}

/* ---- 3. the bit's load: a WOB step and a ramp break the bit away exactly ---- */

typedef struct bit_rows {
    size_t n;
    double t[512], w[512], a[512];
    int phase[512];
} bit_rows;

static int bit_view(void *user, const ss_dstring_view *v)
{
    bit_rows *r = user;
    size_t n = v->string->nodes;
    if (r->n < 512) {
        r->t[r->n] = v->t;
        r->w[r->n] = v->speed[n - 1];
        r->a[r->n] = v->a[n - 2]; /* what reaches the bit over the coming step */
        r->phase[r->n] = v->state[n - 1];
        r->n++;
    }
    return 0;
}

/* A uniform pipe of 50 nodes, 1 ms a cell, Z = 300 N m s/rad, turned at
 * 4 rad/s at the top: the first wave 2 Z w = 2400 N m reaches the bit at
 * 49 ms and the next (4800 N m) at 147 ms; the bit (J = 2, or massless)
 * holds up to 3000 N m, slides at 1800 N m. */
static ss_dstring *held_bit(double inertia)
{
    ss_dstring *s = ss_dstring_create(50);
    s->step = 1e-3;
    for (size_t j = 0; j + 1 < s->nodes; j++)
        s->impedance[j] = 300.0;
    for (size_t k = 0; k < s->nodes; k++)
        s->md[k] = 3.0 * (double)k;
    s->drive.mode = SS_DRIVE_SPEED;
    s->drive.speed = 4.0;
    s->bit_inertia = inertia;
    s->bit.static_torque = 3000.0;
    s->bit.kinetic_torque = 1800.0;
    return s;
}

/* The first sample where the bit moves. */
static size_t first_moving(const bit_rows *r)
{
    size_t i = 0;
    while (i < r->n && r->phase[i] == 0)
        i++;
    return i;
}

static void test_wob_step(void)
{
    const double T = 0.0734, J = 2.0, Z = 300.0, lambda = Z / J;
    for (int massless = 0; massless < 2; massless++) {
        ss_dstring *s = held_bit(massless ? 0.0 : J);
        const double t[4] = {0.0, T, T, 1.0}, f[4] = {1.0, 1.0, 0.5, 0.5};
        s->load = profile_of(4, t, f);
        bit_rows r = {0};
        ss_dstring_options o = {0.1, 1};
        ss_dstring_summary sum;
        ss_error err;
        CHECK(ss_dstring_run(s, &o, NULL, NULL, bit_view, &r, &sum, &err) == SS_OK, "%s", err.message);
        size_t i = first_moving(&r);
        CHECK(i < r.n && i > 0, "the bit breaks away");
        if (i < r.n && i > 0) {
            CHECK(r.t[i - 1] < T && T <= r.t[i], "in the step holding T: (%.17g, %.17g]", r.t[i - 1], r.t[i]);
            CHECK(sum.breakaways == 1, "one breakaway (%ld)", sum.breakaways);
            if (!massless) {
                /* stuck until T, then J w' = a - Z w - 0.5 Fk from w = 0 */
                double a = r.a[i - 1], u = s->step - (T - r.t[i - 1]), F0 = (a - 0.5 * 1800.0) / Z;
                double want = F0 * -expm1(-lambda * u);
                double t_est = r.t[i] + log1p(-r.w[i] / F0) / lambda;
                printf("WOB step at %.17g s: the bit's speed at %.4g s %.17g (closed form %.17g), its breakaway "
                       "from it %.17g s (off %.3g s)\n",
                       T, r.t[i], r.w[i], want, t_est, t_est - T);
                CHECK(a == 2400.0, "the held torque is 2 Z w (%.17g)", a);
                CHECK(fabs(r.w[i] - want) <= 1e-13 * want, "the slip from T is the closed form");
                CHECK(fabs(t_est - T) < 1e-12, "the breakaway at T to 1e-12 s");
            }
        }
        /* a massless bit reads the factor at the node times: it breaks at the first at or after T */
        if (massless && i < r.n)
            CHECK(fabs(r.t[i] - ceil(T / 1e-3) * 1e-3) < 1e-12, "massless: breaks at the node time after T (%.17g)",
                  r.t[i]);
        ss_dstring_free(&s);
    }
}

static void test_wob_ramp(void)
{
    /* the factor from 1 at 60 ms to 0.45 at 100 ms: T_S = 3000 c(t) meets the held 2400 N m at
     * t* = 0.06 + 0.04 (0.2 / 0.55); the slip from there under Fk = 1800 c(t), still falling */
    const double J = 2.0, Z = 300.0, lambda = Z / J, rate = 0.55 / 0.04;
    const double t_star = 0.06 + 0.04 * (0.2 / 0.55);
    ss_dstring *s = held_bit(J);
    const double t[3] = {0.0, 0.06, 0.1}, f[3] = {1.0, 1.0, 0.45};
    s->load = profile_of(3, t, f);
    bit_rows r = {0};
    ss_dstring_options o = {0.1, 1};
    ss_dstring_summary sum;
    ss_error err;
    CHECK(ss_dstring_run(s, &o, NULL, NULL, bit_view, &r, &sum, &err) == SS_OK, "%s", err.message);
    size_t i = first_moving(&r);
    CHECK(i < r.n && i > 0 && r.t[i - 1] < t_star && t_star <= r.t[i], "the ramp breaks the bit away in the step "
                                                                        "holding t*");
    if (i < r.n && i > 0) {
        double a = r.a[i - 1], u = r.t[i] - t_star, c = 1.0 - rate * (t_star - 0.06);
        /* J w' = f0 + f1 s: f0 = a - 1800 c(t*), f1 = 1800 rate */
        double f0 = a - 1800.0 * c, f1 = 1800.0 * rate, e1 = -expm1(-lambda * u);
        double want = f0 / Z * e1 + f1 / Z * (u - e1 / lambda);
        printf("WOB ramp: t* = %.17g s, the bit's speed at %.4g s %.17g (closed form %.17g, off %.3g)\n", t_star,
               r.t[i], r.w[i], want, (r.w[i] - want) / want);
        CHECK(fabs(r.w[i] - want) <= 1e-9 * want, "the slip from t* is the closed form");
        /* one step on: the friction still ramps, the wave is 2400 until 147 ms */
        double u2 = r.t[i + 1] - t_star, e2 = -expm1(-lambda * u2);
        double want2 = f0 / Z * e2 + f1 / Z * (u2 - e2 / lambda);
        CHECK(fabs(r.w[i + 1] - want2) <= 1e-9 * want2, "a step later (%.17g vs %.17g)", r.w[i + 1], want2);
    }
    /* the scheme's energy account with a sliding bit of inertia closes at first order in the cell, not to
     * rounding (tests/test_dstring.c): against the same string with the ramp's end friction throughout */
    double balance = sum.work_in - sum.dissipated_contact - sum.dissipated_drag - sum.dissipated_bit -
                     sum.dissipated_drive - sum.stored;
    ss_dstring *c = held_bit(J);
    c->bit.static_torque *= 0.45;
    c->bit.kinetic_torque *= 0.45;
    ss_dstring_summary cs;
    CHECK(ss_dstring_run(c, &o, NULL, NULL, NULL, NULL, &cs, &err) == SS_OK, "%s", err.message);
    double constant = cs.work_in - cs.dissipated_contact - cs.dissipated_drag - cs.dissipated_bit -
                      cs.dissipated_drive - cs.stored;
    printf("WOB ramp: energy balance %.3g J of %.6g J in (the constant friction: %.3g J of %.6g J)\n", balance,
           sum.work_in, constant, cs.work_in);
    CHECK(fabs(balance) <= 1e-4 * sum.work_in && fabs(balance) <= 2.0 * fabs(constant),
          "the energy balance under the ramp closes as with constant friction (%.3g J, %.3g J)", balance, constant);
    ss_dstring_free(&c);
    ss_dstring_free(&s);
}

/* A constant factor c is the torques times c, under Coulomb and under the
 * exponential law (its torques enter linearly): the bit's speed at every
 * step to rounding. */
static void test_constant_factor(void)
{
    for (int law = 0; law < 2; law++) {
        ss_dstring *a = held_bit(2.0), *b = held_bit(2.0);
        a->step = b->step = 1e-3;
        const double t[2] = {0.0, 1.0}, f[2] = {0.7, 0.7};
        a->load = profile_of(2, t, f);
        b->bit.static_torque *= 0.7;
        b->bit.kinetic_torque *= 0.7;
        if (law) {
            a->bit.law = b->bit.law = &ss_friction_exponential;
            a->bit.stribeck_speed = b->bit.stribeck_speed = 2.0;
        }
        static bit_rows ra, rb;
        ra.n = rb.n = 0;
        ss_dstring_options o = {0.4, 1};
        ss_error err;
        CHECK(ss_dstring_run(a, &o, NULL, NULL, bit_view, &ra, NULL, &err) == SS_OK, "%s", err.message);
        CHECK(ss_dstring_run(b, &o, NULL, NULL, bit_view, &rb, NULL, &err) == SS_OK, "%s", err.message);
        double off = 0.0, scale = 0.0;
        int phases = ra.n == rb.n;
        for (size_t i = 0; i < ra.n && i < rb.n; i++) {
            off = fmax(off, fabs(ra.w[i] - rb.w[i]));
            scale = fmax(scale, fabs(rb.w[i]));
            phases &= ra.phase[i] == rb.phase[i];
        }
        printf("%s: a constant factor 0.7 vs the torques times 0.7: bit speed off %.3g of %.3g rad/s\n",
               law ? "exponential" : "coulomb", off, scale);
        CHECK(phases && scale > 0.1 && off <= 1e-12 * scale, "%s: the same run to rounding",
              law ? "exponential" : "coulomb");
        ss_dstring_free(&a);
        ss_dstring_free(&b);
    }
}

/* ---- 4. off bottom by a schedule is bit.on_bottom = false; the profiles a config builds ---- */

static void test_off_bottom(void)
{
    char off[64], tag[64];
    const char *a = "time[s],key,value\n0,bit.on_bottom,false\n";
    const char *b = "time[s],key,value\n2.0037,bit.on_bottom,true\n";
    write_temp_file("doff", a, strlen(a), off);
    write_temp_file("dtag", b, strlen(b), tag);
    const char *const kv_s[] = {"drive.mode", "pi", "drive.inertia", "500", "run.schedule", off, NULL};
    const char *const kv_c[] = {"drive.mode", "pi", "drive.inertia", "500", "bit.on_bottom", "false", NULL};
    const char *const kv_t[] = {"drive.mode", "pi", "drive.inertia", "500", "bit.on_bottom", "false",
                                "run.schedule", tag, NULL};
    ss_config *cs = model_config(kv_s, NULL), *cc = model_config(kv_c, NULL), *ct = model_config(kv_t, NULL);
    ss_error err;
    tape ts = {0}, tc = {0}, tt = {0};
    double h = 0.0;
    CHECK(run_tape(cs, 4.0, 0.01, &ts, NULL, &err) == SS_OK, "scheduled off bottom: %s", err.message);
    CHECK(run_tape(cc, 4.0, 0.01, &tc, &h, &err) == SS_OK, "bit.on_bottom = false: %s", err.message);
    CHECK(run_tape(ct, 4.0, 0.01, &tt, NULL, &err) == SS_OK, "tagging: %s", err.message);
    CHECK(ts.n == tc.n && ts.n > 0 && memcmp(ts.v, tc.v, ts.n * sizeof *ts.v) == 0,
          "off bottom by the schedule is bit.on_bottom = false, bit for bit");
    /* tagging at 2.0037 s: the same run up to the step holding the tag */
    size_t same = 0;
    while (same < tt.n && same < tc.n && tt.v[same] == tc.v[same])
        same++;
    double first = tc.v[same / 10 * 10];
    printf("tagging at 2.0037 s: the runs agree up to the sample at %.4g s (the string's step %.3g s)\n", first, h);
    CHECK(first <= 2.0037 + 0.01 && first > 2.0037 - 1e-12 - h, "the tag's run is off bottom's up to the tag");
    double friction_after = 0.0;
    for (size_t i = 4; i < tt.n; i += 10)
        if (tt.v[i - 4] > 2.1)
            friction_after = fmax(friction_after, fabs(tt.v[i]));
    CHECK(friction_after > 1000.0, "on bottom after the tag the bit has friction (%g N m)", friction_after);
    free(ts.v), free(tc.v), free(tt.v);
    ss_config_free(&cs), ss_config_free(&cc), ss_config_free(&ct);

    /* a WOB step from 100 to 40 kN at 2 s and a ramp back over 1 s: the factor W(t) / bit.wob, the torques at 1 */
    char wob[64];
    const char *c = "time[s],key,value,ramp[s]\n2,bit.wob,40 kN,\n3,bit.wob,100 kN,1\n";
    write_temp_file("dwob", c, strlen(c), wob);
    const char *const kv_w[] = {"run.schedule", wob, "bit.on_bottom", "true", NULL};
    ss_config *cw = model_config(kv_w, NULL);
    ss_dstring *s = NULL;
    CHECK(ss_config_dstring(cw, 0, 0.01, &s, &err) == SS_OK, "%s", err.message);
    if (s) {
        const ss_speed_profile *p = s->load;
        const double t[] = {0.0, 2.0, 2.0, 3.0, 4.0}, f[] = {1.0, 1.0, 0.4, 0.4, 1.0};
        CHECK(p && p->n == 5, "the load: 5 points (%zu)", p ? p->n : 0);
        for (size_t i = 0; p && i < 5 && i < p->n; i++)
            CHECK(p->t[i] == t[i] && fabs(p->speed[i] - f[i]) < 1e-15, "load point %zu (%g, %g)", i, p->t[i],
                  p->speed[i]);
        /* mu W Rbar with Rbar = 2 R / 3 */
        CHECK(fabs(s->bit.static_torque - 0.8 * 1e5 * 0.2 / 3.0) < 1e-9, "T_S at factor 1 (%.17g)",
              s->bit.static_torque);
        CHECK(fabs(s->bit.kinetic_torque - 0.5 * 1e5 * 0.2 / 3.0) < 1e-9, "T_K at factor 1 (%.17g)",
              s->bit.kinetic_torque);
    }
    ss_dstring_free(&s);
    ss_config_free(&cw);
    remove(off), remove(tag), remove(wob);
}

int main(void)
{
    test_schedule_is_speed_file();
    test_step_vs_ramps();
    test_step_vs_lumped();
    test_step_limited();
    test_wob_step();
    test_wob_ramp();
    test_constant_factor();
    test_off_bottom();
    return check_report("test_dstring_schedule");
}
