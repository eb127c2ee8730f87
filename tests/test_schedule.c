/*
 * A schedule of changes over a run (run.schedule, [schedule]; issue 13,
 * docs/control.md section 7), on the lumped string:
 *  - the profiles against hand-worked ones: a set-point ramp cut by a step
 *    while under way, the bit's load from off bottom, tagging and a WOB
 *    ramp; the CSV file gives the same rows as the INI lines;
 *  - a stuck bit whose static limit a WOB schedule lowers breaks away where
 *    the hold torque H = k Omega t + c Omega of a held bit under a speed
 *    drive meets T_S(t) (the root of a linear equation, by hand), and at
 *    the step itself when a step takes T_S below H;
 *  - off bottom the bit is the damped oscillator driven at the top speed,
 *    w_b = Omega (1 - e^{-zeta w t} (cos w_d t - zeta w / w_d sin w_d t));
 *    the friction appears at the tag, at its time exactly;
 *  - a PI set-point step, the bit held (the string linear): the response is
 *    that of the first set point plus that of the step's size started at
 *    the step's time (superposition);
 *  - drive.mode switches: the same PI again changes nothing (bumpless),
 *    ZTorque at t = 0 is drive.mode = ztorque, switched on later the motor
 *    torque does not jump and the stiff PI's stick-slip ends;
 *  - the exact path and the verdict refuse a load over time.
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

typedef struct rows {
    size_t n;
    ss_chain_sample s[160000];
} rows;

static int keep(void *user, const ss_chain_sample *s)
{
    rows *r = user;
    if (r->n < sizeof r->s / sizeof r->s[0])
        r->s[r->n++] = *s;
    return 0;
}

static ss_config *from_text(const char *text)
{
    ss_config *cfg = ss_config_create();
    ss_error err;
    CHECK(ss_config_load_string(cfg, text, "schedule test", &err) == SS_OK, "%s", err.message);
    return cfg;
}

static int run(const ss_config *cfg, double duration, double dt, rows *r, ss_error *err)
{
    ss_chain *ch = NULL;
    int st = ss_config_chain(cfg, 0, &ch, err);
    if (st)
        return st;
    r->n = 0;
    ss_chain_options o;
    ss_config_solver(cfg, duration, dt, &o, err);
    st = ss_chain_run(ch, &o, keep, r, NULL, err);
    ss_chain_free(&ch);
    return st;
}

/* The paper's string in 8 elements under a PI, with a schedule. */
static const char *const paper_pi = "[string]\nmodel = lumped\nelements = 8\n"
                                    "[material]\ndensity = 7850\nshear_modulus = 80 GPa\n"
                                    "[section.1]\nlength = 2800 m\nod = 5 in\nid = 4.276 in\n"
                                    "[section.2]\nlength = 200 m\nod = 6.5 in\nid = 2.25 in\n"
                                    "[bit]\nradius = 108 mm\nwob = 160 kN\n"
                                    "[friction]\nmu_s = 0.85\nmu_k = 0.5\n[damping]\nratio = 0.1\n"
                                    "[drive]\nmode = pi\ninertia = 500\nrpm = 100\n";

/* paper_pi with mu_s and the set point written over (texts of the same
 * widths as "0.85" and "100"), then `extra` lines in [drive]. */
static void paper_pi_with(char *out, size_t size, const char *mu_s, const char *rpm_text, const char *extra)
{
    snprintf(out, size, "%s%s", paper_pi, extra);
    memcpy(strstr(out, "mu_s = 0.85") + 7, mu_s, 4);
    memcpy(strstr(out, "rpm = 100") + 6, rpm_text, 3);
}

static void test_profiles(void)
{
    char text[2048];
    char cfg_text[2048];
    snprintf(cfg_text, sizeof cfg_text, "%s", paper_pi);
    char *bit = strstr(cfg_text, "wob = 160 kN\n");
    CHECK(bit != NULL, "the [bit] section");
    if (!bit)
        return;
    snprintf(text, sizeof text, "%.*swob = 160 kN\non_bottom = false\n%s%s", (int)(bit - cfg_text), cfg_text,
             bit + strlen("wob = 160 kN\n"),
             "[schedule]\n"
             "0 s = drive.rpm 0 rpm\n"
             "0 s = drive.rpm 120 rpm over 10 s\n"
             "4 s = drive.rpm 30 rpm\n"
             "6 s = drive.rpm 90 rpm over 1 min\n"
             "30 s = bit.on_bottom true\n"
             "30 s = bit.wob 0 N\n"
             "30 s = bit.wob 80 kN over 10 s\n");
    ss_config *cfg = from_text(text);
    ss_chain *ch = NULL;
    ss_error err;
    CHECK(ss_config_chain(cfg, 0, &ch, &err) == SS_OK, "%s", err.message);
    if (ch) {
        /* the set point: 0 at t = 0 up to 48 rpm at 4 s (120 rpm over 10 s),
         * a step to 30 rpm, held to 6 s, then 90 rpm 60 s later */
        const ss_speed_profile *p = ch->drive.profile;
        const double t[] = {0.0, 4.0, 4.0, 6.0, 66.0}, w[] = {0.0, 48 * rpm, 30 * rpm, 30 * rpm, 90 * rpm};
        CHECK(p && p->n == 5, "5 points of the set point (%zu)", p ? p->n : 0);
        for (size_t i = 0; p && i < 5 && i < p->n; i++) {
            CHECK(p->t[i] == t[i], "set point point %zu at %g s (want %g)", i, p->t[i], t[i]);
            CHECK_CLOSE(p->speed[i], w[i], 1e-14, "set point value");
        }
        CHECK(ch->drive.speed == 0.0, "the set point starts at 0");
        CHECK_CLOSE(ss_speed_profile_at(p, 4.0, NULL), 30 * rpm, 1e-14, "at the step: the value after it");
        CHECK_CLOSE(ss_speed_profile_at(p, 36.0, NULL), 60 * rpm, 1e-14, "half way up the last ramp");
        /* the load: 0 off bottom to 30 s, 0 at the tag (the weight at 0),
         * 1/2 (80 of 160 kN) at 40 s */
        const ss_speed_profile *l = ch->load;
        CHECK(l != NULL, "a load over time");
        if (l) {
            CHECK(l->n == 3 && l->t[0] == 0.0 && l->t[1] == 30.0 && l->t[2] == 40.0, "load points %zu", l->n);
            CHECK(l->speed[0] == 0.0 && l->speed[1] == 0.0 && fabs(l->speed[2] - 0.5) < 1e-15,
                  "load 0, 0, 1/2: %g %g %g", l->speed[0], l->n > 1 ? l->speed[1] : NAN, l->n > 2 ? l->speed[2] : NAN);
            CHECK_CLOSE(ss_speed_profile_at(l, 35.0, NULL), 0.25, 1e-15, "the load half way up the ramp");
        }
    }
    ss_chain_free(&ch);
    /* the same rows from run.schedule's CSV (minutes and kilonewtons) */
    char path[64], csv[512];
    snprintf(csv, sizeof csv, "time[min],key,value,ramp[s]\n0,drive.rpm,0 rpm,\n0,drive.rpm,120 rpm,10\n"
                              "%.17g,drive.rpm,30 rpm,\n0.1,drive.rpm,90 rpm,60\n0.5,bit.on_bottom,true,\n"
                              "0.5,bit.wob,0 kN,\n0.5,bit.wob,80 kN,10\n",
             4.0 / 60.0);
    write_temp_file("test_schedule", csv, strlen(csv), path);
    ss_config *from_csv = from_text(cfg_text);
    CHECK(ss_config_set(from_csv, "bit.on_bottom", "false", &err) == SS_OK, "%s", err.message);
    CHECK(ss_config_set(from_csv, "run.schedule", path, &err) == SS_OK, "%s", err.message);
    ss_chain *a = NULL, *b = NULL;
    CHECK(ss_config_chain(cfg, 0, &a, &err) == SS_OK, "%s", err.message);
    CHECK(ss_config_chain(from_csv, 0, &b, &err) == SS_OK, "csv: %s", err.message);
    if (a && b) {
        const ss_speed_profile *pa = a->drive.profile, *pb = b->drive.profile;
        CHECK(pa && pb && pa->n == pb->n, "the CSV's set point has the INI's points");
        for (size_t i = 0; pa && pb && i < pa->n && i < pb->n; i++)
            CHECK(fabs(pa->t[i] - pb->t[i]) <= 1e-14 * (1 + pa->t[i]) && fabs(pa->speed[i] - pb->speed[i]) <= 1e-14,
                  "point %zu: %g %g vs %g %g", i, pa->t[i], pa->speed[i], pb->t[i], pb->speed[i]);
        CHECK(a->load && b->load && a->load->n == b->load->n, "the CSV's load has the INI's points");
        for (size_t i = 0; a->load && b->load && i < a->load->n && i < b->load->n; i++)
            CHECK(fabs(a->load->t[i] - b->load->t[i]) <= 1e-13 && fabs(a->load->speed[i] - b->load->speed[i]) <= 1e-15,
                  "load point %zu", i);
    }
    ss_chain_free(&a);
    ss_chain_free(&b);
    /* the exact path and the verdict refuse a load over time */
    ss_chain_options o;
    ss_config_solver(cfg, 1.0, 0.1, &o, &err);
    o.method = SS_METHOD_EXACT;
    CHECK(ss_config_chain(cfg, 0, &a, &err) == SS_OK, "%s", err.message);
    CHECK(a && ss_chain_run(a, &o, NULL, NULL, NULL, &err) == SS_ERR_INPUT && strstr(err.message, "cvode"),
          "exact refuses: %s", err.message);
    ss_chain_free(&a);
    ss_chain_verdict v;
    CHECK(ss_config_chain_verdict(cfg, 0, &v, &err) == SS_ERR_INPUT && strstr(err.message, "window"),
          "no verdict for a scenario: %s", err.message);
    remove(path);
    ss_config_free(&cfg);
    ss_config_free(&from_csv);
}

/* A two-node [chain] under a speed drive: a held bit has H = k Omega t + c Omega. */
static const char *const held_chain = "[string]\nmodel = lumped\n"
                                      "[chain]\ninertia = 1 100\nstiffness = 1000\ndamping = 20\n"
                                      "[drive]\nmode = speed\nrpm = 1 rad/s\n"
                                      "[bit]\nradius = 0.15 m\nwob = 5000 N\n"
                                      "[friction]\nmu_s = 1\nmu_k = 0.6\n";

static double first_breakaway(const rows *r)
{
    for (size_t i = 1; i < r->n; i++)
        if (r->s[i].event && r->s[i - 1].event && r->s[i - 1].phase == SS_PHASE_STICK &&
            r->s[i].phase != SS_PHASE_STICK)
            return r->s[i].t;
    return NAN;
}

static void test_breakaway_under_a_wob_schedule(void)
{
    /* T_S = mu_s W Rbar = 1 x 5000 N x 0.1 m = 500 N m; H = 1000 t + 20 */
    char text[1024];
    static rows r;
    ss_error err;
    ss_config *plain = from_text(held_chain);
    CHECK(run(plain, 1.0, 0.01, &r, &err) == SS_OK, "%s", err.message);
    CHECK(fabs(first_breakaway(&r) - 0.48) <= 1e-9, "unscheduled: H = T_S at 0.48 s (%.12g)", first_breakaway(&r));
    /* the weight halves linearly from 0.2 s to 0.4 s: T_S = 750 - 1250 t
     * there, met by H at t = 730 / 2250 */
    snprintf(text, sizeof text, "%s[schedule]\n0.2 s = bit.wob 2500 N over 0.2 s\n", held_chain);
    ss_config *ramp = from_text(text);
    CHECK(run(ramp, 1.0, 0.01, &r, &err) == SS_OK, "%s", err.message);
    CHECK(fabs(first_breakaway(&r) - 730.0 / 2250.0) <= 1e-9, "a WOB ramp: breakaway at 730/2250 s (%.12g)",
          first_breakaway(&r));
    /* a step to 1000 N at 0.2 s: T_S = 100 N m below H = 220 N m there */
    snprintf(text, sizeof text, "%s[schedule]\n0.2 s = bit.wob 1000 N\n", held_chain);
    ss_config *step = from_text(text);
    CHECK(run(step, 1.0, 0.01, &r, &err) == SS_OK, "%s", err.message);
    CHECK(first_breakaway(&r) == 0.2, "a WOB step below H: breakaway at the step (%.17g)", first_breakaway(&r));
    /* after it the bit slides at mu_k (1000 N) 0.1 m = 60 N m */
    double slide = NAN;
    for (size_t i = 0; i < r.n && isnan(slide); i++)
        if (r.s[i].t > 0.2 && r.s[i].phase == SS_PHASE_SLIP_FORWARD)
            slide = r.s[i].friction_torque;
    CHECK(fabs(slide - 60.0) <= 1e-12, "kinetic torque 60 N m after the step (%.17g)", slide);
    ss_config_free(&plain);
    ss_config_free(&ramp);
    ss_config_free(&step);
}

static void test_off_bottom_oscillator(void)
{
    /* J_b = 100, k = 1000, c = 20: w = sqrt(10), zeta = c / (2 sqrt(k J)) */
    char text[1024];
    snprintf(text, sizeof text, "%s[schedule]\n8 s = bit.on_bottom true\n", held_chain);
    char *bit = strstr(text, "wob = 5000 N\n");
    CHECK(bit != NULL, "[bit]");
    char with[1100];
    snprintf(with, sizeof with, "%.*swob = 5000 N\non_bottom = false\n%s", (int)(bit - text), text,
             bit + strlen("wob = 5000 N\n"));
    ss_config *cfg = from_text(with);
    static rows r;
    ss_error err;
    CHECK(run(cfg, 12.0, 0.01, &r, &err) == SS_OK, "%s", err.message);
    const double w = sqrt(10.0), zeta = 20.0 / (2.0 * sqrt(1000.0 * 100.0)), wd = w * sqrt(1.0 - zeta * zeta);
    double worst = 0.0, tag = NAN;
    for (size_t i = 0; i < r.n; i++) {
        const ss_chain_sample *s = &r.s[i];
        if (s->t < 8.0 && !s->event) {
            double e = exp(-zeta * w * s->t);
            double want = 1.0 * (1.0 - e * (cos(wd * s->t) - zeta * w / wd * sin(wd * s->t)));
            worst = fmax(worst, fabs(s->bit_speed - want));
            CHECK(s->friction_torque == 0.0, "no friction off bottom (t = %g: %g)", s->t, s->friction_torque);
        }
        if (isnan(tag) && s->friction_torque != 0.0)
            tag = s->t;
    }
    CHECK(worst <= 3e-7, "off bottom the bit is the damped oscillator: %.3g rad/s off", worst);
    CHECK(tag == 8.0, "the friction appears at the tag, 8 s (%.17g)", tag);
    ss_config_free(&cfg);
}

static void test_set_point_step_superposes(void)
{
    /* mu_s = 2.5 holds the bit: the string is linear. 40 rpm, then a step
     * to 100 rpm at 1 s: the 40 rpm run plus a 60 rpm run delayed by 1 s */
    char base[2048], text[2300];
    paper_pi_with(base, sizeof base, "2.50", "100", "");
    snprintf(text, sizeof text, "%s[schedule]\n0 s = drive.rpm 40 rpm\n1 s = drive.rpm 100 rpm\n", base);
    ss_config *stepped = from_text(text), *first = from_text(base), *size = from_text(base);
    ss_error err;
    CHECK(ss_config_set(first, "drive.rpm", "40", &err) == SS_OK, "%s", err.message);
    CHECK(ss_config_set(size, "drive.rpm", "60", &err) == SS_OK, "%s", err.message);
    static rows a, b, c;
    CHECK(run(stepped, 3.0, 0.001, &a, &err) == SS_OK, "%s", err.message);
    CHECK(run(first, 3.0, 0.001, &b, &err) == SS_OK, "%s", err.message);
    CHECK(run(size, 3.0, 0.001, &c, &err) == SS_OK, "%s", err.message);
    CHECK(a.n == 3001 && b.n == 3001 && c.n == 3001, "rows %zu %zu %zu (the bit held)", a.n, b.n, c.n);
    double worst = 0.0, scale = 0.0;
    for (size_t i = 0; i < a.n && i < b.n; i++) {
        double want = b.s[i].drive_torque + (i >= 1000 ? c.s[i - 1000].drive_torque : 0.0);
        worst = fmax(worst, fabs(a.s[i].drive_torque - want));
        scale = fmax(scale, fabs(want));
    }
    CHECK(worst <= 1e-6 * scale, "superposition of the step: %.3g of %.6g N m", worst, scale);
    ss_config_free(&stepped);
    ss_config_free(&first);
    ss_config_free(&size);
}

/* drive.mode switches: a switch to the same PI changes nothing (the
 * integral is set to what it was: bumpless), one at t = 0 is the config's
 * own mode, the motor torque does not jump where ZTorque is switched on,
 * and ZTorque switched on in a stiff PI's stick-slip ends it. */
static void test_mode_switches(void)
{
    char base[2048], text[2300];
    paper_pi_with(base, sizeof base, "0.75", " 60", "tuning = stiff\n");
    static rows a, b;
    ss_error err;
    /* the same PI again at 7.0005 s */
    snprintf(text, sizeof text, "%s[schedule]\n7.0005 s = drive.mode pi\n", base);
    ss_config *same = from_text(text), *plain = from_text(base);
    CHECK(run(same, 20.0, 0.01, &a, &err) == SS_OK, "%s", err.message);
    CHECK(run(plain, 20.0, 0.01, &b, &err) == SS_OK, "%s", err.message);
    double worst = 0.0, scale = 0.0;
    CHECK(a.n == b.n, "the same rows (%zu, %zu)", a.n, b.n);
    for (size_t i = 0; i < a.n && i < b.n; i++) {
        worst = fmax(worst, fabs(a.s[i].drive_torque - b.s[i].drive_torque));
        scale = fmax(scale, fabs(b.s[i].drive_torque));
    }
    CHECK(worst <= 1e-6 * scale, "a switch to the same PI changes nothing: %.3g of %.6g N m", worst, scale);
    /* ZTorque from t = 0 by the schedule is drive.mode = ztorque */
    snprintf(text, sizeof text, "%s[schedule]\n0 s = drive.mode ztorque\n", base);
    ss_config *at0 = from_text(text), *zt = from_text(base);
    CHECK(ss_config_set(zt, "drive.mode", "ztorque", &err) == SS_OK, "%s", err.message);
    CHECK(run(at0, 20.0, 0.01, &a, &err) == SS_OK, "%s", err.message);
    CHECK(run(zt, 20.0, 0.01, &b, &err) == SS_OK, "%s", err.message);
    worst = 0.0;
    /* the schedule runs CVODE, drive.mode = ztorque the exact path: CVODE's accuracy */
    for (size_t i = 0; i < a.n && i < b.n; i++)
        if (!a.s[i].event && !b.s[i].event && a.s[i].t == b.s[i].t)
            worst = fmax(worst, fabs(a.s[i].bit_speed - b.s[i].bit_speed));
    CHECK(worst <= 1e-6, "a switch to ZTorque at t = 0 is drive.mode = ztorque: %.3g rad/s", worst);
    /* ZTorque switched on at 60.0005 s: no jump of the motor torque, and the stick-slip ends */
    snprintf(text, sizeof text, "%s[schedule]\n60.0005 s = drive.mode ztorque\n", base);
    ss_config *on = from_text(text);
    CHECK(run(on, 150.0, 0.001, &a, &err) == SS_OK, "%s", err.message);
    int stuck_late = 0, stuck_early = 0;
    for (size_t i = 0; i < a.n; i++) {
        stuck_early |= a.s[i].t < 60.0 && a.s[i].phase == SS_PHASE_STICK;
        stuck_late |= a.s[i].t > 100.0 && a.s[i].phase == SS_PHASE_STICK;
    }
    /* the motor torque 1 ns before the switch and 1 ns after it (the step API) */
    ss_sim *sim = NULL;
    CHECK(ss_sim_create(on, 0, &sim, &err) == SS_OK, "%s", err.message);
    ss_sim_input in = {SS_SIM_BUILT_IN, 0.0};
    ss_chain_sample before, after;
    CHECK(sim && ss_sim_advance(sim, 60.0005 - 1e-9, &in, NULL, NULL, &err) == SS_OK, "%s", err.message);
    if (sim)
        ss_sim_sample(sim, &before);
    CHECK(sim && ss_sim_advance(sim, 60.0005 + 1e-9, &in, NULL, NULL, &err) == SS_OK, "%s", err.message);
    if (sim)
        ss_sim_sample(sim, &after);
    CHECK(fabs(after.drive_torque - before.drive_torque) <= 1e-3, "bumpless: the motor torque %.9g then %.9g N m",
          before.drive_torque, after.drive_torque);
    ss_sim_free(&sim);
    CHECK(stuck_early && !stuck_late, "stick-slip before ZTorque, none 40 s after it (%d %d)", stuck_early, stuck_late);
    CHECK(a.n > 0 && fabs(a.s[a.n - 1].bit_speed - 60 * rpm) <= 1e-3 * 60 * rpm, "the bit at the set point: %g",
          a.n ? a.s[a.n - 1].bit_speed : NAN);
    ss_config_free(&same);
    ss_config_free(&plain);
    ss_config_free(&at0);
    ss_config_free(&zt);
    ss_config_free(&on);
}

int main(void)
{
    test_profiles();
    test_breakaway_under_a_wob_schedule();
    test_off_bottom_oscillator();
    test_set_point_step_superposes();
    test_mode_switches();
    return check_report("test_schedule");
}
