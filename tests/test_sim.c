/*
 * The step API (include/stickslip/sim/sim.h) against the library's own runs
 * and against the order of a sampled controller:
 *  - the built-in drive in one interval is ss_chain_run's CVODE run at the
 *    interval's end, to 1e-8 of the speeds' scale (the two differ only in
 *    CVODE's first step, which it sizes from the first output time), for a
 *    speed and a PI drive;
 *  - an imposed speed command from rest is the speed drive's run, alike;
 *  - saved and restored, a state advances exactly as it did;
 *  - the paper's PI written by the caller (motor torque held over each
 *    sampling interval h, its integral by Euler's rule) converges to the
 *    built-in continuous PI at first order in h: the largest error in the
 *    bit speed halves with h (ratio 1.6 to 2.5 at h = 4, 2, 1, 0.5 ms);
 *  - bad calls are input errors, the state unchanged.
 */
#include <math.h>
#include <string.h>

#include "check.h"
#include "stickslip.h"

static ss_config *lumped_config(const char *drive_mode)
{
    ss_config *cfg = ss_config_create();
    ss_error err;
    CHECK(ss_config_load_paper(cfg, &err) == SS_OK, "%s", err.message);
    const char *const kv[][2] = {{"string.model", "lumped"}, {"string.elements", "10"}, {"drive.mode", drive_mode},
                                 {"drive.inertia", "500"},   {"friction.mu_s", "0.85"}};
    for (size_t i = 0; i < sizeof kv / sizeof kv[0]; i++)
        CHECK(ss_config_set(cfg, kv[i][0], kv[i][1], &err) == SS_OK, "%s = %s: %s", kv[i][0], kv[i][1], err.message);
    return cfg;
}

/* The last sample of a run. */
static int keep_last(void *user, const ss_chain_sample *s)
{
    *(ss_chain_sample *)user = *s;
    return 0;
}

/* ss_chain_run's CVODE run of cfg's chain to t, its sample at t. */
static ss_chain_sample reference_at(const ss_config *cfg, double t, double dt)
{
    ss_chain *ch = NULL;
    ss_error err;
    ss_chain_sample last;
    memset(&last, 0, sizeof last);
    CHECK(ss_config_chain(cfg, 0, &ch, &err) == SS_OK, "%s", err.message);
    ss_chain_options o;
    CHECK(ss_config_solver(cfg, t, dt, &o, &err) == SS_OK, "%s", err.message);
    o.method = SS_METHOD_CVODE;
    CHECK(ss_chain_run(ch, &o, keep_last, &last, NULL, &err) == SS_OK, "%s", err.message);
    ss_chain_free(&ch);
    return last;
}

/* Bit for bit (restored states). */
static int same_sample(const ss_chain_sample *a, const ss_chain_sample *b)
{
    return a->t == b->t && a->bit_speed == b->bit_speed && a->bit_angle == b->bit_angle &&
           a->drive_speed == b->drive_speed && a->surface_torque == b->surface_torque && a->twist == b->twist &&
           a->phase == b->phase;
}

/* To CVODE's tolerances: speeds within 1e-8 of 20 rad/s, torques of 1e4 N m, angles of 30 rad. */
static int near_sample(const ss_chain_sample *a, const ss_chain_sample *b)
{
    return a->t == b->t && fabs(a->bit_speed - b->bit_speed) < 2e-7 && fabs(a->drive_speed - b->drive_speed) < 2e-7 &&
           fabs(a->surface_torque - b->surface_torque) < 1e-4 && fabs(a->drive_torque - b->drive_torque) < 1e-4 &&
           fabs(a->twist - b->twist) < 3e-7 && fabs(a->bit_angle - b->bit_angle) < 3e-7 && a->phase == b->phase;
}

/* One interval of the step API under `in` against ss_chain_run's CVODE run
 * of the config's own drive (which the command matches). */
static void check_one_interval(const char *mode, ss_sim_input in, double t_end, double dt, const char *what)
{
    ss_config *cfg = lumped_config(mode);
    ss_sim *sim = NULL;
    ss_error err;
    CHECK(ss_sim_create(cfg, 0, &sim, &err) == SS_OK, "%s", err.message);
    if (sim) {
        ss_chain_sample got;
        CHECK(ss_sim_advance(sim, t_end, &in, NULL, NULL, &err) == SS_OK, "%s", err.message);
        ss_sim_sample(sim, &got);
        ss_chain_sample want = reference_at(cfg, t_end, dt);
        CHECK(near_sample(&got, &want), "%s: bit speed %.17g vs the run's %.17g, motor torque %.17g vs %.17g", what,
              got.bit_speed, want.bit_speed, got.drive_torque, want.drive_torque);
    }
    ss_sim_free(&sim);
    ss_config_free(&cfg);
}

static void test_one_interval_is_the_run(void)
{
    const ss_sim_input built_in = {SS_SIM_BUILT_IN, 0.0};
    check_one_interval("speed", built_in, 12.0, 0.5, "the built-in speed drive, one interval to 12 s");
    check_one_interval("pi", built_in, 12.0, 0.5, "the built-in PI drive, one interval to 12 s");
    const ss_sim_input speed = {SS_SIM_DRIVE_SPEED, 100.0 * 2.0 * 3.14159265358979323846 / 60.0};
    check_one_interval("speed", speed, 9.0, 3.0, "a speed command from rest = the speed drive");
}

static void test_save_restore(void)
{
    ss_config *cfg = lumped_config("pi");
    ss_sim *sim = NULL;
    ss_error err;
    CHECK(ss_sim_create(cfg, 0, &sim, &err) == SS_OK, "%s", err.message);
    if (!sim) {
        ss_config_free(&cfg);
        return;
    }
    ss_sim_input in = {SS_SIM_MOTOR_TORQUE, 9000.0};
    CHECK(ss_sim_advance(sim, 3.0, &in, NULL, NULL, &err) == SS_OK, "%s", err.message);
    size_t n = ss_sim_state_size(sim);
    double saved[128], again[128];
    CHECK(n <= 128, "state size %zu", n);
    ss_sim_save(sim, saved);
    CHECK(saved[0] == 3.0, "saved time %.17g", saved[0]);
    in.value = 4000.0;
    ss_chain_sample first, second;
    CHECK(ss_sim_advance(sim, 7.5, &in, NULL, NULL, &err) == SS_OK, "%s", err.message);
    ss_sim_sample(sim, &first);
    CHECK(ss_sim_restore(sim, saved, &err) == SS_OK, "%s", err.message);
    CHECK(ss_sim_time(sim) == 3.0, "restored time %.17g", ss_sim_time(sim));
    CHECK(ss_sim_advance(sim, 7.5, &in, NULL, NULL, &err) == SS_OK, "%s", err.message);
    ss_sim_sample(sim, &second);
    CHECK(same_sample(&first, &second), "restored: bit speed %.17g vs %.17g", first.bit_speed, second.bit_speed);
    CHECK(first.drive_torque == 4000.0, "the motor torque held: %g", first.drive_torque);
    /* bad states are refused, the state unchanged */
    ss_sim_save(sim, again);
    double bad[128];
    memcpy(bad, saved, n * sizeof *bad);
    bad[1] = 7.0;
    CHECK(ss_sim_restore(sim, bad, &err) == SS_ERR_INPUT && strstr(err.message, "phase"), "a phase 7: %s",
          err.message);
    memcpy(bad, saved, n * sizeof *bad);
    bad[5] = NAN;
    CHECK(ss_sim_restore(sim, bad, &err) == SS_ERR_INPUT && strstr(err.message, "finite"), "a NaN: %s", err.message);
    double now[128];
    ss_sim_save(sim, now);
    CHECK(memcmp(now, again, n * sizeof *now) == 0, "refused restores leave the state");
    ss_sim_free(&sim);
    ss_config_free(&cfg);
}

/* The built-in PI's gains and set point, for the caller's copy. */
static void pi_of(const ss_config *cfg, double *kp, double *ki, double *set)
{
    ss_chain *ch = NULL;
    ss_error err;
    CHECK(ss_config_chain(cfg, 0, &ch, &err) == SS_OK, "%s", err.message);
    *kp = ch ? ch->drive.kp : 0.0;
    *ki = ch ? ch->drive.ki : 0.0;
    *set = ch ? ch->drive.speed : 0.0;
    ss_chain_free(&ch);
}

/* The caller's PI sampled every h to t_end: the largest difference of the
 * bit speed from the built-in one at the sampling times. */
static double sampled_pi_error(const ss_config *cfg, double h, double t_end)
{
    double kp, ki, set;
    pi_of(cfg, &kp, &ki, &set);
    ss_sim *mine = NULL, *built = NULL;
    ss_error err;
    CHECK(ss_sim_create(cfg, 0, &mine, &err) == SS_OK && ss_sim_create(cfg, 0, &built, &err) == SS_OK, "%s",
          err.message);
    double worst = 0.0, z = 0.0;
    long steps = (long)llround(t_end / h);
    for (long k = 1; mine && built && k <= steps; k++) {
        ss_chain_sample s;
        ss_sim_sample(mine, &s);
        double e = set - s.drive_speed;
        ss_sim_input torque = {SS_SIM_MOTOR_TORQUE, kp * e + ki * z}, own = {SS_SIM_BUILT_IN, 0.0};
        z += h * e;
        double t = (double)k * h;
        CHECK(ss_sim_advance(mine, t, &torque, NULL, NULL, &err) == SS_OK, "%s", err.message);
        CHECK(ss_sim_advance(built, t, &own, NULL, NULL, &err) == SS_OK, "%s", err.message);
        ss_chain_sample a, b;
        ss_sim_sample(mine, &a);
        ss_sim_sample(built, &b);
        worst = fmax(worst, fabs(a.bit_speed - b.bit_speed));
    }
    ss_sim_free(&mine);
    ss_sim_free(&built);
    return worst;
}

static void test_sampled_pi_converges(void)
{
    ss_config *cfg = lumped_config("pi");
    const double t_end = 6.0;
    double e4 = sampled_pi_error(cfg, 0.004, t_end), e2 = sampled_pi_error(cfg, 0.002, t_end),
           e1 = sampled_pi_error(cfg, 0.001, t_end), e05 = sampled_pi_error(cfg, 0.0005, t_end);
    printf("caller's PI sampled every h against the built-in one, largest bit-speed difference over %g s: "
           "h = 4 ms %.3g, 2 ms %.3g, 1 ms %.3g, 0.5 ms %.3g rad/s\n", t_end, e4, e2, e1, e05);
    CHECK(e4 / e2 > 1.6 && e4 / e2 < 2.5, "first order: e(4 ms)/e(2 ms) = %g", e4 / e2);
    CHECK(e2 / e1 > 1.6 && e2 / e1 < 2.5, "first order: e(2 ms)/e(1 ms) = %g", e2 / e1);
    CHECK(e1 / e05 > 1.6 && e1 / e05 < 2.5, "first order: e(1 ms)/e(0.5 ms) = %g", e1 / e05);
    ss_config_free(&cfg);
}

static void test_bad_calls(void)
{
    ss_config *cfg = lumped_config("speed");
    ss_sim *sim = NULL;
    ss_error err;
    CHECK(ss_config_set(cfg, "drive.inertia", "500", &err) == SS_OK, "%s", err.message);
    CHECK(ss_sim_create(cfg, 0, &sim, &err) == SS_OK, "%s", err.message);
    if (sim) {
        ss_sim_input in = {SS_SIM_BUILT_IN, 0.0};
        CHECK(ss_sim_advance(sim, 0.0, &in, NULL, NULL, &err) == SS_ERR_INPUT && strcmp(err.key, "t_next") == 0,
              "t_next not after now: %s", err.message);
        CHECK(ss_sim_advance(sim, NAN, &in, NULL, NULL, &err) == SS_ERR_INPUT, "t_next NaN");
        ss_sim_input odd = {7, 0.0}, inf = {SS_SIM_MOTOR_TORQUE, INFINITY};
        CHECK(ss_sim_advance(sim, 1.0, &odd, NULL, NULL, &err) == SS_ERR_INPUT && strstr(err.message, "command"),
              "command 7: %s", err.message);
        CHECK(ss_sim_advance(sim, 1.0, &inf, NULL, NULL, &err) == SS_ERR_INPUT, "an infinite torque");
        CHECK(ss_sim_advance(sim, 1.0, NULL, NULL, NULL, &err) == SS_ERR_INPUT, "no command");
        CHECK(ss_sim_time(sim) == 0.0, "refused advances leave the time: %g", ss_sim_time(sim));
        ss_sim_free(&sim);
    }
    ss_config_free(&cfg);
    /* a motor torque needs the drive's inertia; the pendulum is not a lumped string */
    cfg = ss_config_create();
    ss_config_load_paper(cfg, &err);
    CHECK(ss_sim_create(cfg, 0, &sim, &err) == SS_ERR_INPUT && strcmp(err.key, "string.model") == 0,
          "the pendulum: %s", err.message);
    CHECK(ss_config_set(cfg, "string.model", "lumped", &err) == SS_OK, "%s", err.message);
    CHECK(ss_sim_create(cfg, 0, &sim, &err) == SS_OK, "%s", err.message);
    if (sim) {
        ss_sim_input in = {SS_SIM_MOTOR_TORQUE, 100.0};
        CHECK(ss_sim_advance(sim, 1.0, &in, NULL, NULL, &err) == SS_ERR_INPUT && strcmp(err.key, "drive.inertia") == 0,
              "a torque without drive.inertia: %s", err.message);
        ss_sim_free(&sim);
    }
    CHECK(ss_sim_create(cfg, 9, &sim, &err) == SS_ERR_INPUT, "case 10 of 5");
    ss_config_free(&cfg);
}

int main(void)
{
    test_one_interval_is_the_run();
    test_save_restore();
    test_sampled_pi_converges();
    test_bad_calls();
    return check_report("test_sim");
}
