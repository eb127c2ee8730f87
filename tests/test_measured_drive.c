/*
 * A measured top-drive speed (drive.mode = measured, issue 13): the CSV
 * read with its units (minutes and rpm here, converted by UDUNITS-2
 * against the exact factors), the first row taken as t = 0, linear
 * interpolation and the piece's slope against the hand formulas, and the
 * lumped string driven by it:
 *  - a constant recorded speed is the speed drive (CVODE both: switch
 *    times within 1e-8 s, bit speeds within 3e-7 rad/s; the recorded one
 *    restarts CVODE at its points);
 *  - under a ramp, every sample's drive speed is the interpolated record to
 *    1e-12 relative (w_0 integrates the piece's slope, restarted on each
 *    point exactly);
 *  - the exact path and the verdict refuse it, naming why; the step API's
 *    built-in drive follows it across intervals;
 *  - every malformed file is one error naming the file and the line;
 *  - a PI's scheduled set point: with the bit held the string is linear, so
 *    the response to a set-point ramp is the integral of the step's.
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "stickslip.h"
#include "temp_file.h"

static const double rpm = 2.0 * 3.14159265358979323846 / 60.0;

static void temp_file_write(char path[64], const char *text)
{
    write_temp_file("test_measured_drive", text, strlen(text), path);
}

static void test_read_and_interpolate(void)
{
    char path[64];
    temp_file_write(path, "# the rig's EDR export\nspeed[rpm],time[min]\n0,10\n120,10.5\n120,11\n60,12\n");
    ss_speed_profile *p = NULL;
    ss_error err;
    CHECK(ss_speed_profile_read_csv(path, "drive.speed_file", &p, &err) == SS_OK, "%s", err.message);
    if (p) {
        CHECK(p->n == 4, "4 points, %zu", p->n);
        const double t[] = {0.0, 30.0, 60.0, 120.0}, w[] = {0.0, 120 * rpm, 120 * rpm, 60 * rpm};
        for (size_t i = 0; i < 4 && i < p->n; i++) {
            CHECK_REL(p->t[i] + 1.0, t[i] + 1.0, 1e-14, "time from the first row, min -> s");
            CHECK_REL(p->speed[i] + 1.0, w[i] + 1.0, 1e-14, "rpm -> rad/s");
        }
        double slope;
        CHECK_REL(ss_speed_profile_at(p, 15.0, &slope), 60 * rpm, 1e-14, "halfway up the ramp");
        CHECK_REL(slope, 120 * rpm / 30.0, 1e-14, "the ramp's slope");
        CHECK_REL(ss_speed_profile_at(p, 90.0, &slope), 90 * rpm, 1e-14, "halfway down");
        CHECK_REL(slope, -60 * rpm / 60.0, 1e-14, "the fall's slope");
        CHECK(ss_speed_profile_at(p, 500.0, &slope) == 60 * rpm && slope == 0.0, "held after the last point");
        CHECK(ss_speed_profile_at(p, 30.0, &slope) == 120 * rpm && slope == 0.0, "at a point: the piece after it");
        CHECK(ss_speed_profile_next(p, 30.0) == 60.0 && ss_speed_profile_next(p, 29.0) == 30.0, "next points");
        CHECK(isinf(ss_speed_profile_next(p, 120.0)), "no point after the last");
    }
    ss_speed_profile_free(&p);
    remove(path);
    const struct {
        const char *text, *words;
    } bad[] = {
        {"t[s],speed[rpm]\n0,100\n", "needs two"},
        {"t[s],speed[rpm]\n0,100\n5,100\n5,90\n", ":4: t = 5"},
        {"t[s],speed[rpm]\n0,100\n5,abc\n", ":3:"},
        {"t[s],speed[m]\n0,100\n5,100\n", "speed[m]"},
        {"t[s],torque[N m]\n0,100\n5,100\n", "needs a time and a speed"},
        {"t[s],speed[rpm]\n0,100\n5\n", ":3: 1 field"},
        {"t[s],speed[Hz]\n0,1\n5,1\n", "2 pi"},
        {"", "empty"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        temp_file_write(path, bad[i].text);
        int st = ss_speed_profile_read_csv(path, "drive.speed_file", &p, &err);
        CHECK(st == SS_ERR_INPUT && strstr(err.message, bad[i].words) && strstr(err.message, path) &&
                  strcmp(err.key, "drive.speed_file") == 0,
              "bad file %zu: status %d, '%s' (key %s) lacks '%s'", i, st, err.message, err.key, bad[i].words);
        CHECK(p == NULL, "bad file %zu: nothing returned", i);
        remove(path);
    }
}

static ss_config *measured_config(const char *path)
{
    ss_config *cfg = ss_config_create();
    ss_error err;
    ss_config_load_paper(cfg, &err);
    const char *const kv[][2] = {{"string.model", "lumped"}, {"string.elements", "10"}, {"friction.mu_s", "0.85"}};
    for (size_t i = 0; i < sizeof kv / sizeof kv[0]; i++)
        CHECK(ss_config_set(cfg, kv[i][0], kv[i][1], &err) == SS_OK, "%s", err.message);
    if (path) {
        CHECK(ss_config_set(cfg, "drive.mode", "measured", &err) == SS_OK, "%s", err.message);
        CHECK(ss_config_set(cfg, "drive.speed_file", path, &err) == SS_OK, "%s", err.message);
    }
    return cfg;
}

typedef struct rows {
    ss_chain_sample s[4096];
    size_t n;
} rows;

static int keep(void *user, const ss_chain_sample *s)
{
    rows *r = user;
    if (r->n < sizeof r->s / sizeof r->s[0])
        r->s[r->n++] = *s;
    return 0;
}

static void run_config(const ss_config *cfg, double duration, double dt, rows *r)
{
    ss_chain *ch = NULL;
    ss_error err;
    r->n = 0;
    CHECK(ss_config_chain(cfg, 0, &ch, &err) == SS_OK, "%s", err.message);
    if (!ch)
        return;
    ss_chain_options o;
    CHECK(ss_config_solver(cfg, duration, dt, &o, &err) == SS_OK, "%s", err.message);
    o.method = SS_METHOD_CVODE;
    CHECK(ss_chain_run(ch, &o, keep, r, NULL, &err) == SS_OK, "%s", err.message);
    ss_chain_free(&ch);
}

static void test_runs(void)
{
    char path[64];
    ss_error err;
    /* a constant record is the speed drive at drive.rpm = 100 */
    temp_file_write(path, "t[s],speed[rpm]\n0,100\n7,100\n13.5,100\n");
    ss_config *a = measured_config(path), *b = measured_config(NULL);
    static rows ra, rb;
    run_config(a, 20.0, 0.5, &ra);
    run_config(b, 20.0, 0.5, &rb);
    CHECK(ra.n == rb.n && ra.n > 40, "the same rows: %zu and %zu", ra.n, rb.n);
    double worst = 0.0;
    for (size_t i = 0; i < ra.n && i < rb.n; i++) {
        CHECK(fabs(ra.s[i].t - rb.s[i].t) < 1e-8 && ra.s[i].phase == rb.s[i].phase, "row %zu: t %.17g / %.17g", i,
              ra.s[i].t, rb.s[i].t);
        worst = fmax(worst, fabs(ra.s[i].bit_speed - rb.s[i].bit_speed));
    }
    CHECK(worst < 3e-7, "a constant record is the speed drive: bit speeds within %g rad/s", worst);
    ss_config_free(&a);
    ss_config_free(&b);
    remove(path);
    /* a ramp up, a hold, a ramp down: the drive speed is the record */
    temp_file_write(path, "t[s],speed[rpm]\n0,0\n4,90\n11,90\n15.5,40\n");
    a = measured_config(path);
    static rows rr;
    run_config(a, 20.0, 0.25, &rr);
    ss_speed_profile *p = NULL;
    CHECK(ss_speed_profile_read_csv(path, "drive.speed_file", &p, &err) == SS_OK, "%s", err.message);
    double off = 0.0;
    for (size_t i = 0; p && i < rr.n; i++) {
        double want = ss_speed_profile_at(p, rr.s[i].t, NULL);
        off = fmax(off, fabs(rr.s[i].drive_speed - want) / (90 * rpm));
    }
    CHECK(rr.n > 80 && off < 1e-12, "under a ramp the drive speed is the record: %g of 90 rpm off (%zu rows)", off,
          rr.n);
    int broke = 0;
    for (size_t i = 0; i < rr.n; i++)
        broke |= rr.s[i].phase != SS_PHASE_STICK;
    CHECK(broke, "the bit breaks away on the ramp");
    /* the exact path and the verdict refuse it */
    ss_chain *ch = NULL;
    CHECK(ss_config_chain(a, 0, &ch, &err) == SS_OK, "%s", err.message);
    if (ch) {
        ss_chain_options o = {SS_METHOD_EXACT, 5.0, 0.1, 0.0, 0.0, 0};
        CHECK(ss_chain_run(ch, &o, NULL, NULL, NULL, &err) == SS_ERR_INPUT && strstr(err.message, "cvode"),
              "exact refused: %s", err.message);
        ss_chain_verdict v;
        ss_chain_verdict_options vo = {50.0, 0.0, 0};
        o.method = SS_METHOD_AUTO;
        CHECK(ss_chain_decide(ch, &o, &vo, &v, &err) == SS_ERR_INPUT && strstr(err.message, "no limit cycle"),
              "no verdict: %s", err.message);
        ss_chain_free(&ch);
    }
    /* the step API's built-in drive follows the record across intervals */
    ss_sim *sim = NULL;
    CHECK(ss_sim_create(a, 0, &sim, &err) == SS_OK, "%s", err.message);
    for (int k = 1; sim && k <= 12; k++) {
        ss_sim_input in = {SS_SIM_BUILT_IN, 0.0};
        CHECK(ss_sim_advance(sim, 1.5 * k, &in, NULL, NULL, &err) == SS_OK, "%s", err.message);
        ss_chain_sample s;
        ss_sim_sample(sim, &s);
        double want = p ? ss_speed_profile_at(p, 1.5 * k, NULL) : NAN;
        CHECK(fabs(s.drive_speed - want) <= 1e-12 * 90 * rpm, "step API at %g s: drive speed %.17g vs %.17g", s.t,
              s.drive_speed, want);
    }
    ss_sim_free(&sim);
    ss_speed_profile_free(&p);
    ss_config_free(&a);
    remove(path);
    /* the config's own errors */
    ss_config *cfg = measured_config(NULL);
    CHECK(ss_config_set(cfg, "drive.mode", "measured", &err) == SS_OK, "%s", err.message);
    CHECK(ss_config_chain(cfg, 0, &ch, &err) == SS_ERR_INPUT && strcmp(err.key, "drive.speed_file") == 0,
          "no file: %s", err.message);
    CHECK(ss_config_set(cfg, "string.model", "pendulum", &err) == SS_OK, "%s", err.message);
    ss_params par;
    CHECK(ss_config_resolve(cfg, &par, &err) == SS_ERR_INPUT && strstr(err.message, "lumped"), "the pendulum: %s",
          err.message);
    ss_config_free(&cfg);
}

/* A PI's set point over time (drive.speed_file with drive.mode = pi). With
 * the bit held (T_S far above the torques reached) the string is linear and
 * time-invariant from rest, so its response to the set-point ramp a t is
 * the time integral of its response to the step a (superposition): the
 * drive speed under the scheduled ramp against the trapezoidal integral of
 * the step run's drive speed, sampled every millisecond. */
static void test_pi_schedule(void)
{
    char path[64];
    ss_error err;
    const double a = 0.4; /* rad/s per s: 2 rad/s (19.1 rpm) after 5 s */
    char text[128];
    snprintf(text, sizeof text, "t[s],speed[rad/s]\n0,0\n5,%.17g\n", 5.0 * a);
    temp_file_write(path, text);
    const char *const common[][2] = {{"drive.mode", "pi"}, {"drive.inertia", "500"}, {"friction.mu_s", "2.5"}};
    ss_config *ramp = measured_config(NULL), *step = measured_config(NULL);
    for (size_t i = 0; i < 3; i++) {
        CHECK(ss_config_set(ramp, common[i][0], common[i][1], &err) == SS_OK, "%s", err.message);
        CHECK(ss_config_set(step, common[i][0], common[i][1], &err) == SS_OK, "%s", err.message);
    }
    CHECK(ss_config_set(ramp, "drive.speed_file", path, &err) == SS_OK, "%s", err.message);
    char rpm_text[64];
    snprintf(rpm_text, sizeof rpm_text, "%.17g rad/s", a);
    CHECK(ss_config_set(step, "drive.rpm", rpm_text, &err) == SS_OK, "%s", err.message);
    static rows rr, rs;
    run_config(ramp, 4.0, 0.001, &rr);
    run_config(step, 4.0, 0.001, &rs);
    CHECK(rr.n == rs.n && rr.n == 4001, "rows %zu and %zu (4001: the bit held, no switch)", rr.n, rs.n);
    double integral = 0.0, worst = 0.0, scale = 0.0;
    for (size_t i = 1; i < rr.n && i < rs.n; i++) {
        integral += 0.5 * (rs.s[i - 1].drive_speed + rs.s[i].drive_speed) * (rs.s[i].t - rs.s[i - 1].t);
        worst = fmax(worst, fabs(rr.s[i].drive_speed - integral));
        scale = fmax(scale, fabs(integral));
    }
    printf("PI set-point ramp against the integral of the step response: %.3g rad/s off of %.3g\n", worst, scale);
    CHECK(scale > 0.5 && worst < 1e-5 * scale, "ramp = integral of the step: %g off of %g rad/s", worst, scale);
    for (size_t i = 0; i < rr.n; i++)
        CHECK(rr.s[i].phase == SS_PHASE_STICK, "the bit held at %g s", rr.s[i].t);
    ss_config_free(&ramp);
    ss_config_free(&step);
    remove(path);
}

/* The slew-rate limiter against the hand-worked answer: a step from 0 to
 * 100 rad/s over 10 ms at t = 1 s and back at t = 10 s, at 20 rad/s^2:
 * up from t = 1 to 100 at t = 6, held, down from t = 10 to 0 at t = 15. A
 * constant from rest: up at the rate, then held. */
static void test_slew(void)
{
    double t[] = {0.0, 1.0, 1.01, 10.0, 10.01, 20.0}, w[] = {0.0, 0.0, 100.0, 100.0, 0.0, 0.0};
    ss_speed_profile in = {6, t, w};
    ss_speed_profile *q = ss_speed_profile_slew(&in, 0.0, 0.0, 20.0);
    ss_error err;
    CHECK(q && ss_speed_profile_check(q, "x", &err) == SS_OK, "a valid profile: %s", q ? err.message : "none");
    const double at[][2] = {{0.5, 0.0}, {1.0, 0.0}, {3.5, 50.0}, {6.0, 100.0}, {8.0, 100.0},
                            {12.5, 50.0}, {15.0, 0.0}, {17.0, 0.0}, {99.0, 0.0}};
    for (size_t i = 0; q && i < sizeof at / sizeof at[0]; i++)
        CHECK(fabs(ss_speed_profile_at(q, at[i][0], NULL) - at[i][1]) <= 1e-12 * 100.0, "slewed at %g s: %.17g, want %g",
              at[i][0], ss_speed_profile_at(q, at[i][0], NULL), at[i][1]);
    ss_speed_profile_free(&q);
    q = ss_speed_profile_slew(NULL, 10.0, 0.0, 4.0);
    CHECK(q && fabs(ss_speed_profile_at(q, 1.25, NULL) - 5.0) < 1e-12 && ss_speed_profile_at(q, 2.5, NULL) == 10.0 &&
              ss_speed_profile_at(q, 50.0, NULL) == 10.0,
          "a constant from rest: up at 4 rad/s^2 to 10 rad/s at 2.5 s, then held");
    ss_speed_profile_free(&q);
    /* a profile already slower than the rate is its own */
    double t2[] = {0.0, 10.0}, w2[] = {0.0, 5.0};
    ss_speed_profile slow = {2, t2, w2};
    q = ss_speed_profile_slew(&slow, 0.0, 0.0, 4.0);
    for (double x = 0.0; q && x <= 12.0; x += 0.5)
        CHECK(ss_speed_profile_at(q, x, NULL) == ss_speed_profile_at(&slow, x, NULL), "a slow ramp unchanged at %g", x);
    ss_speed_profile_free(&q);
}

int main(void)
{
    test_read_and_interpolate();
    test_slew();
    test_runs();
    test_pi_schedule();
    return check_report("test_measured_drive");
}
