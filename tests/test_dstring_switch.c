/*
 * The drive's switches on the distributed string (a schedule's drive.mode;
 * docs/control.md section 7, src/distributed/dstring_switch.c) against
 * values from elsewhere:
 *  - a schedule speed -> pi -> ztorque -> speed with a set-point step, the
 *    switch times off the grid, on the vertical 1000 m string of
 *    tests/dstring_cases.h: the lumped string of 25, 50, 100 elements (CVODE,
 *    the same schedule, its own bumpless switches) converges on it in the
 *    drive speed, the motor torque and the bit speed (left out under
 *    STICKSLIP_MEMCHECK, like the other lumped-convergence runs);
 *  - a speed drive with a torque limit (at its limit) switched to the PI
 *    with the same limit: the lumped string converges on it too;
 *  - bumpless: at each switch's grid time the new drive's motor torque is
 *    the old drive's there (the run without that switch, identical up to
 *    it) to the rounding of k_i z = T_m - k_p (w_r - w_0) (speed -> pi,
 *    pi -> ztorque moved onto a grid time, ztorque -> speed);
 *  - a pi -> ztorque switch inside a step acts at its own time: switched
 *    at t_k + h/2, the state a step later lies strictly between the runs
 *    switched at t_k and at t_k + h (a switch at the grid time would be
 *    the latter's);
 *  - the energy's account closes across switches as for the drives alone
 *    (an imposed speed's motor gives the inertia its kinetic energy as it
 *    lets go and takes it back as it picks it up; the packet sent at the
 *    switch's step paid once);
 *  - a switch at t = 0 to ztorque is drive.mode = ztorque bit for bit; a
 *    switch to the PI in force changes the run by rounding only;
 *  - ZTorque switched on in stick-slip (examples/ztorque-on.ini on the
 *    distributed string): the bit sticks under the stiff PI and no longer
 *    after the switch;
 *  - the built-in drive with switches through the step API in intervals
 *    is one run bit for bit (a switch found again on resuming);
 *  - ZTorque with a limited speed drive in one schedule is refused (one
 *    line naming drive.mode), and so is the verdict of a mode schedule.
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

static const char *const tour = "time[s],key,value,ramp[s]\n"
                                "0,drive.mode,speed,\n"
                                "1.5037,drive.mode,pi,\n"
                                "3.0041,drive.rpm,75 rpm,\n"
                                "4.5013,drive.mode,ztorque,\n"
                                "6.5029,drive.mode,speed,\n";
static double switch_t[3] = {1.5037, 4.5013, 6.5029};

/* The vertical string's PI keys with the schedule at path (distributed:
 * elements NULL). */
static ss_config *tour_config(const char *path, const char *elements)
{
    const char *const kv[] = {"drive.mode", "pi", "drive.inertia", "500", "drive.kp", "1500",
                              "drive.ki", "2000", "run.schedule", path, NULL};
    return model_config(kv, elements);
}

/* ---- 1. the lumped string converges on the distributed switches ---- */

typedef struct series {
    double dt;
    double *w, *m, *b;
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
    x->m[x->n] = s->drive_torque;
    x->b[x->n++] = s->bit_speed;
    return 0;
}

static void test_vs_lumped(void)
{
    enum { ROWS = 1024 };
    static double dw[ROWS], dm[ROWS], db[ROWS], lw[ROWS], lm[ROWS], lb[ROWS];
    const double duration = 8.0;
    char path[64];
    write_temp_file("dswitch", tour, strlen(tour), path);
    series d = {0.01, dw, dm, db, 0, ROWS}, l = {0.01, lw, lm, lb, 0, ROWS};
    ss_error err;
    ss_config *cfg = tour_config(path, NULL);
    CHECK(run_model(cfg, 0, duration, d.dt, series_row, &d, &err) == SS_OK, "distributed: %s", err.message);
    ss_config_free(&cfg);
    double off_w[3], off_m[3], off_z[3], off_b[3];
    static const char *const elements[3] = {"25", "50", "100"};
    for (int i = 0; i < 3; i++) {
        l.n = 0;
        cfg = tour_config(path, elements[i]);
        CHECK(run_model(cfg, 1, duration, l.dt, series_row, &l, &err) == SS_OK, "lumped: %s", err.message);
        ss_config_free(&cfg);
        size_t n = l.n < d.n ? l.n : d.n;
        CHECK(n + 1 >= (size_t)(duration / 0.01), "rows %zu, %zu", l.n, d.n);
        off_w[i] = series_off(lw, dw, n);
        /* the motor torque where the drive is an inertia, the PI's phase and ZTorque's apart:
         * under an imposed speed the lumped string reports its top spring's torque, the
         * distributed string b + Z w0, which differ by the wave's impulse Z w0 at a speed step
         * (1871 N m against 0 at t = 0) */
        size_t a = (size_t)ceil(switch_t[0] / 0.01), b = (size_t)floor(switch_t[1] / 0.01),
               c = (size_t)ceil(switch_t[1] / 0.01), e = (size_t)floor(switch_t[2] / 0.01);
        off_m[i] = series_off(lm + a, dm + a, b - a);
        off_z[i] = series_off(lm + c, dm + c, e - c);
        off_b[i] = series_off(lb, db, n);
    }
    printf("speed -> pi -> ztorque -> speed: lumped vs distributed, 25/50/100 elements: drive speed %.3g %.3g %.3g, "
           "motor torque under the PI %.3g %.3g %.3g and ZTorque %.3g %.3g %.3g, bit speed %.3g %.3g %.3g\n",
           off_w[0], off_w[1], off_w[2], off_m[0], off_m[1], off_m[2], off_z[0], off_z[1], off_z[2], off_b[0], off_b[1],
           off_b[2]);
    CHECK(off_w[2] < off_w[1] && off_w[1] < off_w[0], "the drive speed converges");
    CHECK(off_m[2] < off_m[1] && off_m[1] < off_m[0], "the motor torque converges under the PI");
    CHECK(off_z[2] < off_z[1] && off_z[1] < off_z[0], "the motor torque converges under ZTorque");
    CHECK(off_b[2] < off_b[1] && off_b[1] < off_b[0], "the bit speed converges");
    /* ZTorque's 5 ms low-pass (1257 rad/s) is near the highest mode of 100 elements of 10 m
     * (2 c / l = 1000 rad/s): its motor torque converges slowly, as in test_dstring_drive, and
     * is held to converging only */
    CHECK(off_w[2] < 0.02 && off_m[2] < 0.05 && off_b[2] < 0.05,
          "100 elements within 2 %% in the drive speed, 5 %% in the bit speed and the PI's motor torque");
    remove(path);
}

/* The limited switch: a speed drive with a 4.5 kN m motor limit (an inertia, at its limit from
 * 0.65 s), a PI with the same limit from 1.5037 s (a switch between inertias, cut into its step),
 * a set-point step at 3.0041 s that takes the PI's output beyond its limit, to 6 s; against the
 * lumped string (whose CVODE path, before this test, let the step break a held bit away
 * backwards and the output leave the limit 1.3 kN m above it). */
static void test_limited_vs_lumped(void)
{
    enum { ROWS = 700 };
    static double dw[ROWS], dm[ROWS], db[ROWS], lw[ROWS], lm[ROWS], lb[ROWS];
    const char *text = "time[s],key,value,ramp[s]\n0,drive.mode,speed,\n1.5037,drive.mode,pi,\n"
                       "3.0041,drive.rpm,75 rpm,\n";
    char path[64];
    write_temp_file("dlimit", text, strlen(text), path);
    const char *const kv[] = {"drive.mode", "pi", "drive.inertia", "500", "drive.kp", "1500", "drive.ki", "2000",
                              "drive.torque_limit", "4500", "run.schedule", path, NULL};
    series d = {0.01, dw, dm, db, 0, ROWS}, l = {0.01, lw, lm, lb, 0, ROWS};
    ss_error err;
    ss_config *cfg = model_config(kv, NULL);
    CHECK(run_model(cfg, 0, 6.0, d.dt, series_row, &d, &err) == SS_OK, "distributed: %s", err.message);
    ss_config_free(&cfg);
    int at_limit = 0;
    for (size_t i = 0; i < d.n; i++)
        at_limit += fabs(dm[i]) == 4500.0;
    double off_w[3], off_m[3], off_b[3];
    static const char *const elements[3] = {"25", "50", "100"};
    for (int i = 0; i < 3; i++) {
        l.n = 0;
        cfg = model_config(kv, elements[i]);
        CHECK(run_model(cfg, 1, 6.0, l.dt, series_row, &l, &err) == SS_OK, "lumped: %s", err.message);
        double top = 0.0;
        for (size_t q = 0; q < l.n; q++)
            top = fmax(top, fabs(lm[q]));
        CHECK(top <= 4500.0 * (1.0 + 1e-9), "lumped %s: the motor within its limit (%.17g)", elements[i], top);
        ss_config_free(&cfg);
        size_t n = l.n < d.n ? l.n : d.n;
        off_w[i] = series_off(lw, dw, n);
        off_m[i] = series_off(lm + 1, dm + 1, n - 1); /* (t = 0: the impulsive start, see test_vs_lumped) */
        off_b[i] = series_off(lb, db, n);
    }
    printf("limited speed -> limited pi: distributed at the limit %d of %zu rows; lumped vs distributed, 25/50/100 "
           "elements: drive speed %.3g %.3g %.3g, motor torque %.3g %.3g %.3g, bit speed %.3g %.3g %.3g\n",
           at_limit, d.n, off_w[0], off_w[1], off_w[2], off_m[0], off_m[1], off_m[2], off_b[0], off_b[1], off_b[2]);
    CHECK(at_limit > 10, "the limit binds");
    CHECK(off_w[2] < off_w[1] && off_w[1] < off_w[0], "the drive speed converges");
    CHECK(off_m[2] < off_m[1] && off_m[1] < off_m[0], "the motor torque converges");
    CHECK(off_b[2] < off_b[1] && off_b[1] < off_b[0], "the bit speed converges");
    CHECK(off_w[2] < 0.01, "100 elements within 1 %% in the drive speed");
    remove(path);
}

/* ---- 2. bumpless ---- */

/* Every grid step's sample of cfg's distributed run to t_end. */
static void grid_tape(const ss_config *cfg, double t_end, tape *t, double *h)
{
    ss_dstring *s = NULL;
    ss_error err;
    CHECK(ss_config_dstring(cfg, 0, 0.0, &s, &err) == SS_OK, "%s", err.message);
    if (!s)
        return;
    *h = s->step;
    ss_dstring_options o = {t_end, 1};
    CHECK(ss_dstring_run(s, &o, record_row, t, NULL, NULL, NULL, &err) == SS_OK, "%s", err.message);
    ss_dstring_free(&s);
}

/* The tour with its ZTorque switch moved to t2 (%.17g). */
static void tour_with(double t2, char *out, size_t size)
{
    snprintf(out, size,
             "time[s],key,value,ramp[s]\n0,drive.mode,speed,\n1.5037,drive.mode,pi,\n3.0041,drive.rpm,75 rpm,\n"
             "%.17g,drive.mode,ztorque,\n6.5029,drive.mode,speed,\n",
             t2);
}

/* The grid step of the tour's string. */
static double tour_step(void)
{
    char path[64];
    write_temp_file("dstep", tour, strlen(tour), path);
    ss_config *cfg = tour_config(path, NULL);
    ss_dstring *s = NULL;
    ss_error err;
    CHECK(ss_config_dstring(cfg, 0, 0.0, &s, &err) == SS_OK, "%s", err.message);
    double h = s ? s->step : 0.0;
    ss_dstring_free(&s);
    ss_config_free(&cfg);
    remove(path);
    return h;
}

static void test_bumpless(void)
{
    /* the schedule's first j + 1 switches against its first j: the same run to the (j+1)-th switch's grid time */
    const char *cut[3];
    static char texts[3][512];
    for (int j = 0; j < 3; j++) {
        const char *end = strstr(tour, j == 0 ? "1.5037" : j == 1 ? "4.5013" : "6.5029");
        /* (a ZTorque switch after the run: its drives carry the filters as the whole schedule's do) */
        snprintf(texts[j], sizeof texts[j], "%.*s100,drive.mode,ztorque,\n", (int)(end - tour), tour);
        cut[j] = texts[j];
    }
    /* the ZTorque switch moved onto a grid time (a switch off the grid between two PIs is cut
     * into its step: section 2b); the transfer is the same function */
    const double h0 = tour_step();
    switch_t[1] = floor(4.5013 / h0) * h0;
    static char moved[512];
    tour_with(switch_t[1], moved, sizeof moved);
    for (int j = 0; j < 3; j++) {
        const char *end = strstr(moved, j == 0 ? "1.5037" : j == 1 ? "4.50" : "6.5029");
        snprintf(texts[j], sizeof texts[j], "%.*s100,drive.mode,ztorque,\n", (int)(end - moved), moved);
    }
    char full[64];
    write_temp_file("dbump", moved, strlen(moved), full);
    ss_config *cfg = tour_config(full, NULL);
    tape a = {0};
    double h = 0.0;
    grid_tape(cfg, 7.0, &a, &h);
    ss_config_free(&cfg);
    const double kp = 1500.0, eps = 2.220446049250313e-16;
    for (int j = 0; j < 3 && h > 0.0; j++) {
        char path[64];
        write_temp_file("dbcut", cut[j], strlen(cut[j]), path);
        cfg = tour_config(path, NULL);
        tape b = {0};
        grid_tape(cfg, 7.0, &b, &h);
        ss_config_free(&cfg);
        remove(path);
        long k = (long)ceil(switch_t[j] / h * (1.0 - 1e-12));
        size_t row = (size_t)k * 10;
        int same_before = a.n == b.n && memcmp(a.v, b.v, row * sizeof *a.v) == 0;
        CHECK(same_before, "switch %d: the runs agree bit for bit before it", j + 1);
        if (row + 10 <= a.n && row + 10 <= b.n) {
            double before = b.v[row + 6], after = a.v[row + 6], w0 = a.v[row + 5];
            /* z = (T - kp e)/ki, then T = kp e + ki z: a few roundings of |T| and |kp e| */
            double tol = 16.0 * eps * (fabs(before) + kp * (75.0 * 3.14159265358979 / 30.0 + fabs(w0)));
            printf("switch %d at %.4f s (grid time %.6f s): motor torque %.9g before, %.9g after (tolerance %.2g)\n",
                   j + 1, switch_t[j], a.v[row], before, after, tol);
            CHECK(fabs(after - before) <= tol, "switch %d: bumpless, %.17g vs %.17g", j + 1, after, before);
            CHECK(a.v[row] >= switch_t[j] && a.v[row] - switch_t[j] < h, "switch %d: at the first grid time at or "
                  "after it", j + 1);
        }
        free(b.v);
    }
    free(a.v);
    remove(full);
    switch_t[1] = 4.5013;
}

/* ---- 2b. a switch between two inertias' drives acts at its own time inside the step ---- */

static void test_inside_step(void)
{
    const double h = tour_step();
    const long k = (long)floor(4.5013 / h);
    double m[3], w[3];
    const double theta[3] = {0.0, 0.5, 1.0};
    for (int i = 0; i < 3 && h > 0.0; i++) {
        char text[512], path[64];
        tour_with(((double)k + theta[i]) * h, text, sizeof text);
        write_temp_file("dinside", text, strlen(text), path);
        ss_config *cfg = tour_config(path, NULL);
        tape t = {0};
        double hh = 0.0;
        grid_tape(cfg, 4.6, &t, &hh);
        size_t row = (size_t)(k + 2) * 10; /* t_{k+2}: one step after the latest of the switches */
        m[i] = row + 10 <= t.n ? t.v[row + 6] : NAN;
        w[i] = row + 10 <= t.n ? t.v[row + 5] : NAN;
        free(t.v);
        ss_config_free(&cfg);
        remove(path);
    }
    double fm = (m[1] - m[2]) / (m[0] - m[2]), fw = (w[1] - w[2]) / (w[0] - w[2]);
    printf("pi -> ztorque at t_k, t_k + h/2, t_k + h: motor torque at t_k+2 %.9g %.9g %.9g (the middle %.3f of the way), "
           "drive speed %.9g %.9g %.9g (%.3f)\n",
           m[0], m[1], m[2], fm, w[0], w[1], w[2], fw);
    CHECK(m[0] != m[2] && fm > 0.05 && fm < 0.95, "the motor torque of a switch inside the step lies between the grid "
          "times' (%g)", fm);
    CHECK(w[0] != w[2] && fw > 0.05 && fw < 0.95, "the drive speed of a switch inside the step lies between the grid "
          "times' (%g)", fw);
}

/* ---- 2c. the energy's account across switches ---- */

/* work in less everything dissipated and stored at t_end, relative to the work in */
static double balance_of(const char *text, double t_end)
{
    char path[64];
    write_temp_file("denergy", text, strlen(text), path);
    ss_config *cfg = tour_config(path, NULL);
    ss_dstring *s = NULL;
    ss_error err;
    double off = NAN;
    CHECK(ss_config_dstring(cfg, 0, 0.01, &s, &err) == SS_OK, "%s", err.message);
    if (s) {
        ss_dstring_summary m;
        ss_dstring_options o = {t_end, lround(0.01 / s->step)};
        CHECK(ss_dstring_run(s, &o, NULL, NULL, NULL, NULL, &m, &err) == SS_OK, "%s", err.message);
        double out = m.dissipated_contact + m.dissipated_drag + m.dissipated_bit + m.dissipated_drive + m.stored;
        off = (m.work_in - out) / m.work_in;
    }
    ss_dstring_free(&s);
    ss_config_free(&cfg);
    remove(path);
    return off;
}

static void test_energy(void)
{
    /* the drives alone (their balances close at first order in the cell), then switched */
    static const char *const head = "time[s],key,value,ramp[s]\n";
    char text[6][256];
    static const char *const rows[6] = {"3.0041,drive.rpm,75 rpm,\n",
                                        "0,drive.mode,speed,\n3.0041,drive.rpm,75 rpm,\n",
                                        "0,drive.mode,ztorque,\n3.0041,drive.rpm,75 rpm,\n",
                                        "0,drive.mode,speed,\n1.5037,drive.mode,pi,\n3.0041,drive.rpm,75 rpm,\n",
                                        "1.5037,drive.mode,speed,\n3.0041,drive.rpm,75 rpm,\n", NULL};
    double e[6];
    for (int i = 0; i < 5; i++) {
        snprintf(text[i], sizeof text[i], "%s%s", head, rows[i]);
        e[i] = balance_of(text[i], 8.0);
    }
    e[5] = balance_of(tour, 8.0);
    printf("energy balance over 8 s (relative to the work in): pi %.3g, speed %.3g, ztorque %.3g alone; speed -> pi "
           "%.3g, pi -> speed %.3g, the tour %.3g\n",
           e[0], e[1], e[2], e[3], e[4], e[5]);
    double lone = fabs(e[0]) + fabs(e[1]);
    CHECK(fabs(e[3]) <= 2.0 * lone && fabs(e[4]) <= 2.0 * lone,
          "a switch to or from an imposed speed keeps the balance of the drives alone: %g, %g against %g", e[3], e[4],
          lone);
    CHECK(fabs(e[5]) <= 2.0 * (lone + fabs(e[2])), "the tour's balance: %g", e[5]);
}

/* ---- 3. a switch at 0 is the mode; a switch to the same PI changes nothing ---- */

static void test_same_runs(void)
{
    const char *at_zero = "time[s],key,value,ramp[s]\n0,drive.mode,ztorque,\n";
    char path[64];
    write_temp_file("dzero", at_zero, strlen(at_zero), path);
    const char *const kz[] = {"drive.mode", "pi", "drive.inertia", "500", "drive.tuning", "stiff",
                              "run.schedule", path, NULL};
    const char *const kd[] = {"drive.mode", "ztorque", "drive.inertia", "500", NULL};
    ss_config *c1 = model_config(kz, NULL), *c2 = model_config(kd, NULL);
    tape a = {0}, b = {0};
    double h = 0.0;
    grid_tape(c1, 3.0, &a, &h);
    grid_tape(c2, 3.0, &b, &h);
    CHECK(a.n == b.n && a.n > 0 && memcmp(a.v, b.v, a.n * sizeof *a.v) == 0,
          "a switch to ztorque at t = 0 is drive.mode = ztorque bit for bit");
    free(a.v);
    free(b.v);
    ss_config_free(&c1);
    ss_config_free(&c2);
    remove(path);
    const char *same = "time[s],key,value,ramp[s]\n1.2345,drive.mode,pi,\n";
    write_temp_file("dsame", same, strlen(same), path);
    const char *const ks[] = {"drive.mode", "pi", "drive.inertia", "500", "drive.kp", "1500",
                              "drive.ki", "2000", "run.schedule", path, NULL};
    const char *const kn[] = {"drive.mode", "pi", "drive.inertia", "500", "drive.kp", "1500", "drive.ki", "2000", NULL};
    c1 = model_config(ks, NULL);
    c2 = model_config(kn, NULL);
    a = (tape){0};
    b = (tape){0};
    grid_tape(c1, 4.0, &a, &h);
    grid_tape(c2, 4.0, &b, &h);
    double off = 0.0;
    for (size_t i = 0; i < a.n && a.n == b.n; i++)
        off = fmax(off, fabs(a.v[i] - b.v[i]) / (1.0 + fabs(b.v[i])));
    printf("a switch to the PI in force: the run within %.3g (relative) of the run without it\n", off);
    CHECK(a.n == b.n && off < 1e-10, "a switch to the same PI: %g", off);
    free(a.v);
    free(b.v);
    ss_config_free(&c1);
    ss_config_free(&c2);
    remove(path);
}

/* ---- 4. ZTorque switched on in stick-slip ---- */

static int stuck_rows(void *user, const ss_chain_sample *s)
{
    double *f = user; /* [0] stuck before 60 s (from 30 s), [1] after 120 s, [2] [3] their row counts */
    int i = s->t >= 30.0 && s->t < 60.0 ? 0 : s->t >= 120.0 ? 1 : -1;
    if (i >= 0) {
        f[i] += s->phase == SS_PHASE_STICK;
        f[i + 2] += 1.0;
    }
    return 0;
}

static void test_ztorque_on(void)
{
    ss_config *cfg = ss_config_create();
    ss_error err;
    CHECK(ss_config_load_file(cfg, SOURCE_DIR "/examples/ztorque-on.ini", &err) == SS_OK, "%s", err.message);
    set(cfg, "string.model", "distributed");
    set(cfg, "string.cell_length", "10");
    ss_dstring *s = NULL;
    CHECK(ss_config_dstring(cfg, 0, 0.01, &s, &err) == SS_OK, "%s", err.message);
    double f[4] = {0.0, 0.0, 0.0, 0.0};
    if (s) {
        CHECK(s->n_switches == 1 && s->switches[0].t == 60.0 && s->switches[0].drive.mode == SS_DRIVE_ZTORQUE,
              "one switch to ztorque at 60 s");
        ss_dstring_options o = {150.0, lround(0.01 / s->step)};
        CHECK(ss_dstring_run(s, &o, stuck_rows, f, NULL, NULL, NULL, &err) == SS_OK, "%s", err.message);
    }
    ss_dstring_free(&s);
    ss_config_free(&cfg);
    double before = f[0] / f[2], after = f[1] / f[3];
    printf("ZTorque switched on at 60 s (distributed): stick fraction %.3f over 30-60 s, %.3f over 120-150 s\n",
           before, after);
    CHECK(before > 0.1, "the stiff PI sticks and slips: %g", before);
    CHECK(after == 0.0, "no sticking after the switch: %g", after);
}

/* ---- 5. the step API: intervals with switches are one run ---- */

static int keep_row(void *user, const ss_chain_sample *s)
{
    return record_row(user, s);
}

static void test_step_api(void)
{
    char path[64];
    write_temp_file("dsim", tour, strlen(tour), path);
    ss_config *cfg = tour_config(path, NULL);
    tape one = {0}, many = {0};
    double h = 0.0;
    grid_tape(cfg, 7.0, &one, &h);
    ss_sim *sim = NULL;
    ss_error err;
    CHECK(ss_sim_create(cfg, 0, &sim, &err) == SS_OK, "%s", err.message);
    const ss_sim_input own = {SS_SIM_BUILT_IN, 0.0};
    double t_last = one.n >= 10 ? one.v[one.n - 10] : 0.0; /* the run's last grid time */
    for (int k = 1; sim && ss_sim_time(sim) < t_last; k++) {
        double t = fmin(0.37 * k, t_last);
        CHECK(ss_sim_advance(sim, t, &own, keep_row, &many, &err) == SS_OK, "%s", err.message);
    }
    /* the intervals' samples are the run's after t = 0 */
    CHECK(one.n >= 10 && many.n == one.n - 10 && memcmp(many.v, one.v + 10, many.n * sizeof *one.v) == 0,
          "the built-in drive with switches in intervals of 0.37 s is one run bit for bit (%zu, %zu values)", many.n,
          one.n);
    ss_sim_free(&sim);
    free(one.v);
    free(many.v);
    ss_config_free(&cfg);
    remove(path);
}

/* ---- 6. refusals ---- */

static void test_refusals(void)
{
    char path[64];
    const char *text = "time[s],key,value,ramp[s]\n2,drive.mode,ztorque,\n";
    write_temp_file("drefuse", text, strlen(text), path);
    const char *const kv[] = {"drive.mode", "speed", "drive.inertia", "500", "drive.torque_limit", "20000",
                              "run.schedule", path, NULL};
    ss_config *cfg = model_config(kv, NULL);
    ss_dstring *s = NULL;
    ss_error err;
    CHECK(ss_config_dstring(cfg, 0, 0.0, &s, &err) == SS_ERR_INPUT && strcmp(err.key, "drive.mode") == 0 &&
              strstr(err.message, "ztorque"),
          "ztorque with a limited speed drive: %s", err.message);
    ss_dstring_free(&s);
    ss_config_free(&cfg);
    remove(path);
    const char *modes = "time[s],key,value,ramp[s]\n2,drive.mode,ztorque,\n3,drive.mode,pi,\n";
    write_temp_file("dverdict", modes, strlen(modes), path);
    cfg = tour_config(path, NULL);
    ss_chain_verdict v;
    CHECK(ss_config_dstring_verdict(cfg, 0, &v, &err) == SS_ERR_INPUT && strcmp(err.key, "run.schedule") == 0,
          "the verdict of a mode schedule: %s", err.message);
    ss_config_free(&cfg);
    remove(path);
}

int main(void)
{
    setvbuf(stdout, NULL, _IONBF, 0);
    test_bumpless();
    test_inside_step();
    test_energy();
    test_same_runs();
    test_ztorque_on();
    test_step_api();
    test_refusals();
    if (!getenv("STICKSLIP_MEMCHECK")) {
        test_vs_lumped();
        test_limited_vs_lumped();
    }
    return check_report("test_dstring_switch");
}
