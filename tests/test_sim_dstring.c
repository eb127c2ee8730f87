/*
 * The step API (include/stickslip/sim/sim.h) on the distributed string,
 * against ss_dstring_run and against the order of a sampled controller,
 * on the vertical 1000 m string of tests/dstring_cases.h (cells of 5 m):
 *  - the built-in drive (PI, speed, ZTorque, a torque-limited PI) advanced
 *    in many intervals whose ends are off the grid gives the samples of one
 *    ss_dstring_run sampled every step, bit for bit;
 *  - saved, advanced, restored and advanced again, the samples are the same
 *    bit for bit (under a motor torque, then an imposed speed);
 *  - an imposed speed command held at the speed drive's speed, from a PI
 *    config, is the speed drive's run, bit for bit;
 *  - the paper's PI written by the caller (the motor torque held over each
 *    interval of m grid steps, its integral by Euler's rule) converges to
 *    the built-in PI at first order in the interval: the largest error in
 *    the bit speed over 2 s halves with m (m = 16, 8, 4, 2, 1; mu_S 0.55);
 *  - a torque-limited built-in PI given back after a caller's brake (a
 *    motor torque of -5 kN m, the limit not applying to it) reaches its
 *    limit and holds it;
 *  - bad calls and states are input errors, the state unchanged.
 */
#include <math.h>
#include <string.h>

#include "check.h"
#include "stickslip.h"

#include "dstring_cases.h"

/* The vertical string under drive `mode` with drive.inertia 500 kg m^2 and
 * one more key (a limit, a ramp) when key is not NULL. */
static ss_config *dist_config(const char *mode, const char *key, const char *value)
{
    const char *kv[] = {"drive.mode", mode, "drive.inertia", "500", key, value, NULL};
    return model_config(kv, NULL);
}

static ss_sim *sim_of(const ss_config *cfg)
{
    ss_sim *sim = NULL;
    ss_error err;
    CHECK(ss_sim_create(cfg, 0, &sim, &err) == SS_OK, "%s", err.message);
    return sim;
}

/* ss_dstring_run of cfg from rest to step `steps`, every step's sample
 * after t = 0 on the tape. */
static void run_reference(const ss_config *cfg, long steps, tape *t)
{
    ss_dstring *s = NULL;
    ss_error err;
    CHECK(ss_config_dstring(cfg, 0, 0.0, &s, &err) == SS_OK, "%s", err.message);
    if (!s)
        return;
    tape all = {0};
    ss_dstring_options o = {(double)steps * s->step, 1};
    CHECK(ss_dstring_run(s, &o, record_row, &all, NULL, NULL, NULL, &err) == SS_OK, "%s", err.message);
    CHECK(all.n == 10 * (size_t)(steps + 1), "the run's %zu values for %ld steps", all.n, steps);
    for (size_t i = 10; i < all.n; i++)
        tape_put(t, all.v[i]);
    free(all.v);
    ss_dstring_free(&s);
}

static int same_tapes(const tape *a, const tape *b)
{
    if (a->n == b->n && a->n > 0 && memcmp(a->v, b->v, a->n * sizeof *a->v) == 0)
        return 1;
    for (size_t i = 0; i < a->n && i < b->n; i++)
        if (memcmp(&a->v[i], &b->v[i], sizeof a->v[i]) != 0) {
            printf("first difference: sample %zu field %zu, %.17g vs %.17g\n", i / 10, i % 10, a->v[i], b->v[i]);
            break;
        }
    return 0;
}

/* The built-in drive in intervals of 0.0137 s (off the grid) to 3 s
 * against one run. */
static void check_intervals(const char *mode, const char *key, const char *value)
{
    ss_config *cfg = dist_config(mode, key, value);
    ss_sim *sim = sim_of(cfg);
    ss_error err;
    tape got = {0}, want = {0};
    const ss_sim_input own = {SS_SIM_BUILT_IN, 0.0};
    long k = 1;
    for (; sim && k * 0.0137 <= 3.0; k++) {
        double t_next = (double)k * 0.0137;
        CHECK(ss_sim_advance(sim, t_next, &own, record_row, &got, &err) == SS_OK, "%s", err.message);
        double h = ss_sim_grid_step(sim), now = ss_sim_time(sim);
        CHECK(now >= t_next * (1.0 - 1e-12) && now < t_next + h, "%s: at %.17g s for t_next %.17g (h %g)", mode, now,
              t_next, h);
    }
    if (sim) {
        long steps = lround(ss_sim_time(sim) / ss_sim_grid_step(sim));
        run_reference(cfg, steps, &want);
        CHECK(same_tapes(&got, &want), "%s %s: %zu values in %ld intervals vs one run's %zu, not bit for bit", mode,
              key ? key : "", got.n, k - 1, want.n);
        double top = 0.0; /* the largest motor torque */
        for (size_t i = 6; i < got.n; i += 10)
            top = fmax(top, fabs(got.v[i]));
        if (key && strcmp(key, "drive.torque_limit") == 0)
            CHECK(top == atof(value), "the limit %s N m reached: the largest motor torque %.17g", value, top);
        ss_chain_sample last;
        ss_sim_sample(sim, &last);
        CHECK(got.n >= 10 && last.bit_speed == got.v[got.n - 8] && last.t == got.v[got.n - 10],
              "ss_sim_sample is the last sample");
        if (same_tapes(&got, &want))
            printf("%s%s%s%s%s: %ld intervals to %.4f s (%ld grid steps of %.3g s) = one ss_dstring_run, bit for bit "
                   "(largest motor torque %.6g N m)\n",
                   mode, key ? " " : "", key ? key : "", key ? " " : "", value ? value : "", k - 1, ss_sim_time(sim),
                   steps, ss_sim_grid_step(sim), top);
    }
    free(got.v);
    free(want.v);
    ss_sim_free(&sim);
    ss_config_free(&cfg);
}

static void test_intervals_are_the_run(void)
{
    check_intervals("pi", NULL, NULL);
    check_intervals("speed", NULL, NULL);
    check_intervals("ztorque", NULL, NULL);
    check_intervals("pi", "drive.torque_limit", "9000");
    check_intervals("pi", "drive.acceleration_limit", "30 rpm/s");
    check_intervals("speed", "drive.acceleration_limit", "30 rpm/s");
}

static void test_speed_command_is_the_speed_drive(void)
{
    ss_config *pi = dist_config("pi", NULL, NULL), *speed = dist_config("speed", NULL, NULL);
    ss_sim *sim = sim_of(pi);
    ss_error err;
    tape got = {0}, want = {0};
    ss_dstring *ref = NULL;
    CHECK(ss_config_dstring(speed, 0, 0.0, &ref, &err) == SS_OK, "%s", err.message);
    const ss_sim_input cmd = {SS_SIM_DRIVE_SPEED, ref ? ref->drive.speed : 0.0}; /* drive.rpm = 60 */
    ss_dstring_free(&ref);
    for (long k = 1; sim && k <= 40; k++)
        CHECK(ss_sim_advance(sim, 0.05 * (double)k, &cmd, record_row, &got, &err) == SS_OK, "%s", err.message);
    if (sim) {
        run_reference(speed, lround(ss_sim_time(sim) / ss_sim_grid_step(sim)), &want);
        CHECK(same_tapes(&got, &want), "the speed command (%zu values) vs the speed drive's run (%zu)", got.n, want.n);
        if (same_tapes(&got, &want))
            printf("an imposed speed of 60 rpm from a PI config, 40 intervals to 2 s = the speed drive's run, bit for "
               "bit\n");
    }
    free(got.v);
    free(want.v);
    ss_sim_free(&sim);
    ss_config_free(&pi);
    ss_config_free(&speed);
}

static void test_save_restore(void)
{
    ss_config *cfg = dist_config("pi", NULL, NULL);
    ss_sim *sim = sim_of(cfg);
    ss_error err;
    if (!sim) {
        ss_config_free(&cfg);
        return;
    }
    ss_sim_input in = {SS_SIM_MOTOR_TORQUE, 6000.0};
    CHECK(ss_sim_advance(sim, 1.0, &in, NULL, NULL, &err) == SS_OK, "%s", err.message);
    size_t n = ss_sim_state_size(sim);
    double *saved = malloc(n * sizeof *saved), *again = malloc(n * sizeof *again), *bad = malloc(n * sizeof *bad);
    ss_sim_save(sim, saved);
    CHECK(saved[0] == ss_sim_time(sim), "saved time %.17g", saved[0]);
    tape first = {0}, second = {0};
    const ss_sim_input later[3] = {{SS_SIM_MOTOR_TORQUE, 3000.0}, {SS_SIM_DRIVE_SPEED, 4.0}, {SS_SIM_BUILT_IN, 0.0}};
    for (int pass = 0; pass < 2; pass++) {
        tape *t = pass ? &second : &first;
        for (int i = 0; i < 3; i++)
            CHECK(ss_sim_advance(sim, 1.0 + 0.7 * (i + 1), &later[i], record_row, t, &err) == SS_OK, "%s",
                  err.message);
        ss_chain_sample s;
        ss_sim_sample(sim, &s);
        tape_put(t, s.drive_torque);
        CHECK(isfinite(s.bit_speed), "finite");
        if (!pass)
            CHECK(ss_sim_restore(sim, saved, &err) == SS_OK, "%s", err.message);
    }
    CHECK(same_tapes(&first, &second), "restored: %zu values vs %zu, not bit for bit", first.n, second.n);
    if (same_tapes(&first, &second))
        printf("saved at 1 s, advanced to 3.1 s (torque, speed, built-in), restored and advanced again: bit for bit "
           "(%zu samples)\n", first.n / 10);
    /* the motor torque held: the torque interval's samples show it */
    CHECK(first.n > 16 && first.v[6] == 3000.0, "the motor torque %g", first.n > 16 ? first.v[6] : 0.0);
    /* bad states are refused, the state unchanged */
    ss_sim_save(sim, again);
    const struct {
        size_t at;
        double value;
        const char *what;
    } cases[] = {{1, 7.0, "phase"}, {5, NAN, "finite"}, {0, 0.123, "step"}, {n - 1 - 24 - 3, 0.5, "state"}};
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        memcpy(bad, saved, n * sizeof *bad);
        bad[cases[i].at] = cases[i].value;
        CHECK(ss_sim_restore(sim, bad, &err) == SS_ERR_INPUT && strstr(err.message, cases[i].what), "bad %s: %s",
              cases[i].what, err.message);
    }
    ss_sim_save(sim, bad);
    CHECK(memcmp(bad, again, n * sizeof *bad) == 0, "refused restores leave the state");
    free(saved);
    free(again);
    free(bad);
    free(first.v);
    free(second.v);
    ss_sim_free(&sim);
    ss_config_free(&cfg);
}

/* The caller's PI every m grid steps to t_end against the built-in PI:
 * the largest bit-speed difference at the interval ends. */
static double sampled_pi_error(const ss_config *cfg, long m, double t_end)
{
    ss_dstring *s = NULL;
    ss_error err;
    CHECK(ss_config_dstring(cfg, 0, 0.0, &s, &err) == SS_OK, "%s", err.message);
    if (!s)
        return NAN;
    double kp = s->drive.kp, ki = s->drive.ki, set = s->drive.speed;
    ss_dstring_free(&s);
    ss_sim *mine = sim_of(cfg), *built = sim_of(cfg);
    double worst = 0.0, z = 0.0, H = mine ? (double)m * ss_sim_grid_step(mine) : 0.0;
    long n = mine ? lround(t_end / H) : 0;
    for (long k = 1; built && k <= n; k++) {
        ss_chain_sample smp;
        ss_sim_sample(mine, &smp);
        double e = set - smp.drive_speed;
        ss_sim_input torque = {SS_SIM_MOTOR_TORQUE, kp * e + ki * z}, own = {SS_SIM_BUILT_IN, 0.0};
        z += H * e;
        CHECK(ss_sim_advance(mine, (double)k * H, &torque, NULL, NULL, &err) == SS_OK, "%s", err.message);
        CHECK(ss_sim_advance(built, (double)k * H, &own, NULL, NULL, &err) == SS_OK, "%s", err.message);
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
    ss_config *cfg = dist_config("pi", NULL, NULL);
    set(cfg, "friction.mu_s", "0.55");
    const double t_end = 2.0;
    double e[5];
    const long m[5] = {16, 8, 4, 2, 1};
    for (int i = 0; i < 5; i++)
        e[i] = sampled_pi_error(cfg, m[i], t_end);
    printf("caller's PI every m grid steps against the built-in one, largest bit-speed difference over %g s: "
           "m = 16 %.3g, 8 %.3g, 4 %.3g, 2 %.3g, 1 %.3g rad/s\n",
           t_end, e[0], e[1], e[2], e[3], e[4]);
    for (int i = 0; i + 1 < 5; i++)
        CHECK(e[i] / e[i + 1] > 1.6 && e[i] / e[i + 1] < 2.5, "first order: e(%ld)/e(%ld) = %g", m[i], m[i + 1],
              e[i] / e[i + 1]);
    ss_config_free(&cfg);
}

static void test_bad_calls(void)
{
    const char *kv[] = {"drive.mode", "speed", NULL, NULL};
    ss_config *cfg = model_config(kv, NULL);
    ss_error err;
    ss_sim *sim = sim_of(cfg);
    if (sim) {
        double h = ss_sim_grid_step(sim);
        CHECK(h > 0.0, "a grid step %g", h);
        ss_sim_input own = {SS_SIM_BUILT_IN, 0.0}, torque = {SS_SIM_MOTOR_TORQUE, 100.0};
        CHECK(ss_sim_advance(sim, 0.0, &own, NULL, NULL, &err) == SS_ERR_INPUT && strcmp(err.key, "t_next") == 0,
              "t_next not after now: %s", err.message);
        CHECK(ss_sim_advance(sim, 1.0, &torque, NULL, NULL, &err) == SS_ERR_INPUT &&
                  strcmp(err.key, "drive.inertia") == 0,
              "a torque without drive.inertia: %s", err.message);
        CHECK(ss_sim_time(sim) == 0.0, "refused advances leave the time: %g", ss_sim_time(sim));
        CHECK(ss_sim_advance(sim, 0.3 * h, &own, NULL, NULL, &err) == SS_OK && ss_sim_time(sim) == h,
              "an interval inside the first step ends at it: %.17g", ss_sim_time(sim));
        CHECK(ss_sim_advance(sim, 0.9 * h, &own, NULL, NULL, &err) == SS_ERR_INPUT, "t_next inside the step done");
        CHECK(ss_sim_advance(sim, h * (1.0 + 1e-14), &own, NULL, NULL, &err) == SS_ERR_INPUT &&
                  strstr(err.message, "grid"),
              "t_next rounding to the current grid time: %s", err.message);
        CHECK(ss_sim_time(sim) == h, "still at the first step: %.17g", ss_sim_time(sim));
        ss_sim_free(&sim);
    }
    ss_config_free(&cfg);
}

/* The largest motor torque of a tape's samples. */
static double tape_top_torque(const tape *t)
{
    double top = 0.0;
    for (size_t i = 6; i < t->n; i += 10)
        top = fmax(top, fabs(t->v[i]));
    return top;
}

/* A torque-limited built-in PI taken over by the caller's torque and then
 * given back: its motor stays within the limit. */
static void test_limited_pi_resumed(void)
{
    ss_config *cfg = dist_config("pi", "drive.torque_limit", "9000");
    ss_sim *sim = sim_of(cfg);
    ss_error err;
    tape t = {0};
    const ss_sim_input own = {SS_SIM_BUILT_IN, 0.0}, brake = {SS_SIM_MOTOR_TORQUE, -5000.0};
    CHECK(sim && ss_sim_advance(sim, 1.0, &own, NULL, NULL, &err) == SS_OK, "%s", err.message);
    CHECK(sim && ss_sim_advance(sim, 1.5, &brake, NULL, NULL, &err) == SS_OK, "%s", err.message);
    CHECK(sim && ss_sim_advance(sim, 3.0, &own, record_row, &t, &err) == SS_OK, "%s", err.message);
    printf("a limited PI resumed after a caller's brake: largest motor torque %.17g N m (limit 9000)\n",
           tape_top_torque(&t));
    CHECK(tape_top_torque(&t) == 9000.0, "the limit reached and held: %.17g", tape_top_torque(&t));
    free(t.v);
    ss_sim_free(&sim);
    ss_config_free(&cfg);
}

int main(void)
{
    test_limited_pi_resumed();
    test_intervals_are_the_run();
    test_speed_command_is_the_speed_drive();
    test_save_restore();
    test_sampled_pi_converges();
    test_bad_calls();
    return check_report("test_sim_dstring");
}
