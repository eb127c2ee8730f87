/*
 * A motor that brakes through the step API (include/stickslip/sim/sim.h):
 * a negative SS_SIM_MOTOR_TORQUE on the lumped string, against closed forms
 * and against the distributed string:
 *  - a drive node of inertia J0 on a spring k to a held bit, a torque T < 0
 *    from rest over many intervals: theta0 = (T/k)(1 - cos wt),
 *    w0 = (T/(J0 w)) sin wt, w = sqrt(k/J0), the bit still (|k theta0| <=
 *    2|T| below its static torque);
 *  - the same two nodes off bottom (no friction): the body accelerates at
 *    T/(J0 + J1) and the twist x = theta0 - theta1 is (T/(J0 W^2))(1 - cos Wt),
 *    W^2 = k (1/J0 + 1/J1); the bit slips backwards;
 *  - the vertical 1000 m string of tests/dstring_cases.h under the built-in
 *    PI, then a brake, through the step API: the lumped string of 25, 50,
 *    100 elements converges on the distributed string (left out under
 *    STICKSLIP_MEMCHECK, like the other lumped-convergence runs);
 *  - a config's own torque drive still keeps drive.torque >= 0 (a key error).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "stickslip.h"
#include "dstring_cases.h"

/* Two nodes J0 = 500, J1 = 100 kg m^2 on k = 2000 N m/rad, no dampers, a
 * Coulomb bit of 1e5 / 5e4 N m (on or off bottom), the config's drive a
 * torque drive of 0 N m, at rest (the command replaces it). */
static ss_config *two_nodes(int on_bottom)
{
    ss_config *cfg = ss_config_create();
    const char *const kv[][2] = {{"string.model", "lumped"},
                                 {"chain.inertia", "500 100"},
                                 {"chain.stiffness", "2000"},
                                 {"chain.damping", "0"},
                                 {"chain.ground_damping", "0 0"},
                                 {"drive.mode", "torque"},
                                 {"drive.torque", "0"},
                                 {"friction.static_torque", "100000"},
                                 {"friction.kinetic_torque", "50000"},
                                 {"bit.on_bottom", on_bottom ? "true" : "false"}};
    for (size_t i = 0; i < sizeof kv / sizeof kv[0]; i++)
        set(cfg, kv[i][0], kv[i][1]);
    return cfg;
}

static void test_held_bit(void)
{
    const double J0 = 500.0, k = 2000.0, T = -1500.0, w = sqrt(k / J0);
    ss_config *cfg = two_nodes(1);
    ss_sim *sim = NULL;
    ss_error err;
    CHECK(ss_sim_create(cfg, 0, &sim, &err) == SS_OK, "%s", err.message);
    double off_w = 0.0, off_twist = 0.0, bit = 0.0;
    int stuck = 1;
    const ss_sim_input brake = {SS_SIM_MOTOR_TORQUE, T};
    for (int i = 1; sim && i <= 400; i++) {
        double t = 0.025 * i;
        CHECK(ss_sim_advance(sim, t, &brake, NULL, NULL, &err) == SS_OK, "t = %g: %s", t, err.message);
        ss_chain_sample s;
        ss_sim_sample(sim, &s);
        off_w = fmax(off_w, fabs(s.drive_speed - T / (J0 * w) * sin(w * t)));
        off_twist = fmax(off_twist, fabs(s.twist - T / k * (1.0 - cos(w * t))));
        bit = fmax(bit, fabs(s.bit_speed));
        stuck &= s.phase == SS_PHASE_STICK && s.drive_torque == T;
    }
    /* scales: |w0| <= |T|/(J0 w) = 1.5 rad/s, |twist| <= 2|T|/k = 1.5 rad;
     * CVODE's tolerances are 1e-10 a step, over 400 restarts and 10 s */
    printf("held bit, T = %g N m: drive speed within %.3g rad/s, twist within %.3g rad of the closed form\n", T, off_w,
           off_twist);
    CHECK(stuck && bit == 0.0, "the bit stays stuck under the braking motor, the torque held");
    CHECK(off_w < 1e-7 && off_twist < 1e-7, "the closed form: %g rad/s, %g rad", off_w, off_twist);
    ss_sim_free(&sim);
    ss_config_free(&cfg);
}

static void test_free_body(void)
{
    const double J0 = 500.0, J1 = 100.0, k = 2000.0, T = -1500.0, Jt = J0 + J1;
    const double W = sqrt(k * (1.0 / J0 + 1.0 / J1));
    ss_config *cfg = two_nodes(0);
    ss_sim *sim = NULL;
    ss_error err;
    CHECK(ss_sim_create(cfg, 0, &sim, &err) == SS_OK, "%s", err.message);
    double off0 = 0.0, off1 = 0.0;
    int backward = 1;
    const ss_sim_input brake = {SS_SIM_MOTOR_TORQUE, T};
    for (int i = 1; sim && i <= 200; i++) {
        double t = 0.05 * i;
        CHECK(ss_sim_advance(sim, t, &brake, NULL, NULL, &err) == SS_OK, "t = %g: %s", t, err.message);
        ss_chain_sample s;
        ss_sim_sample(sim, &s);
        double mean = T * t / Jt, xdot = T / (J0 * W) * sin(W * t);
        off0 = fmax(off0, fabs(s.drive_speed - (mean + J1 / Jt * xdot)));
        off1 = fmax(off1, fabs(s.bit_speed - (mean - J0 / Jt * xdot)));
        backward &= s.phase == SS_PHASE_SLIP_BACKWARD;
    }
    /* speeds reach |T| t / Jt = 25 rad/s at 10 s */
    printf("off bottom, T = %g N m: drive speed within %.3g, bit speed within %.3g rad/s of the closed form\n", T, off0,
           off1);
    CHECK(backward, "the bit slips backwards under the brake");
    CHECK(off0 < 1e-6 && off1 < 1e-6, "the closed form: %g, %g rad/s", off0, off1);
    ss_sim_free(&sim);
    ss_config_free(&cfg);
}

enum { ROWS = 700 };

typedef struct run_rows {
    size_t n;
    double t[ROWS], w[ROWS], b[ROWS], m[ROWS];
} run_rows;

static void put(run_rows *r, const ss_sim *sim)
{
    ss_chain_sample s;
    ss_sim_sample(sim, &s);
    if (r->n < ROWS) {
        r->t[r->n] = s.t;
        r->w[r->n] = s.drive_speed;
        r->b[r->n] = s.bit_speed;
        r->m[r->n++] = s.drive_torque;
    }
}

/* The vertical string's built-in PI to 3 s, a brake of T to 4.5 s, the PI
 * again to 6 s, sampled every 10 ms; the distributed string (times NULL)
 * writes its grid times into r, the lumped one advances to those times. */
static void brake_run(const char *elements, const run_rows *times, run_rows *r)
{
    const char *const kv[] = {"drive.mode", "pi", "drive.inertia", "500", "drive.kp", "1500", "drive.ki", "2000",
                              NULL};
    ss_config *cfg = model_config(kv, elements);
    ss_sim *sim = NULL;
    ss_error err;
    CHECK(ss_sim_create(cfg, 0, &sim, &err) == SS_OK, "%s", err.message);
    r->n = 0;
    const ss_sim_input own = {SS_SIM_BUILT_IN, 0.0}, brake = {SS_SIM_MOTOR_TORQUE, -6000.0};
    for (int i = 1; sim && i < ROWS; i++) {
        double t = times ? times->t[i - 1] : 0.01 * i;
        const ss_sim_input *in = i > 300 && i <= 450 ? &brake : &own;
        if (times && (size_t)i > times->n)
            break;
        CHECK(ss_sim_advance(sim, t, in, NULL, NULL, &err) == SS_OK, "t = %g: %s", t, err.message);
        put(r, sim);
    }
    ss_sim_free(&sim);
    ss_config_free(&cfg);
}

static void test_lumped_vs_distributed(void)
{
    static run_rows d, l;
    brake_run(NULL, NULL, &d);
    double lowest = 0.0;
    for (size_t i = 0; i < d.n; i++)
        lowest = fmin(lowest, d.w[i]);
    CHECK(lowest < -1.0, "the brake turns the drive backwards (lowest speed %g rad/s)", lowest);
    static const char *const elements[3] = {"25", "50", "100"};
    double off_w[3], off_b[3];
    for (int i = 0; i < 3; i++) {
        brake_run(elements[i], &d, &l);
        CHECK(l.n == d.n, "rows %zu, %zu", l.n, d.n);
        off_w[i] = series_off(l.w, d.w, l.n);
        off_b[i] = series_off(l.b, d.b, l.n);
    }
    printf("PI, a brake of 6 kN m from 3 s to 4.5 s, PI: lumped vs distributed, 25/50/100 elements: drive speed "
           "%.3g %.3g %.3g, bit speed %.3g %.3g %.3g\n",
           off_w[0], off_w[1], off_w[2], off_b[0], off_b[1], off_b[2]);
    CHECK(off_w[2] < off_w[1] && off_w[1] < off_w[0], "the drive speed converges");
    CHECK(off_b[2] < off_b[1] && off_b[1] < off_b[0], "the bit speed converges");
    CHECK(off_w[2] < 0.01 && off_b[2] < 0.01, "100 elements within 1 %% of the distributed string");
}

static void test_config_torque(void)
{
    ss_config *cfg = ss_config_create();
    ss_error err;
    CHECK(ss_config_set(cfg, "drive.torque", "-100", &err) == SS_ERR_INPUT && strcmp(err.key, "drive.torque") == 0,
          "a config's drive.torque = -100: %s", err.message);
    ss_config_free(&cfg);
}

int main(void)
{
    setvbuf(stdout, NULL, _IONBF, 0);
    test_held_bit();
    test_free_body();
    test_config_torque();
    if (!getenv("STICKSLIP_MEMCHECK"))
        test_lumped_vs_distributed();
    return check_report("test_sim_brake");
}
