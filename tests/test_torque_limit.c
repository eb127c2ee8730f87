/*
 * A PI drive's motor torque limit (drive.torque_limit, issue 13) on the
 * lumped string's CVODE path:
 *  - a limit below the bit's static torque stalls the drive with the bit
 *    held: the string winds up until it carries the limit, so its total
 *    twist tends to T_lim / K_D (the series stiffness, Eq. 4) and the drive
 *    stops, the motor at the limit;
 *  - no sample's motor torque is beyond the limit, and a stick-slip run
 *    spends time at it;
 *  - a limit above every torque reached leaves the run as it was (the same
 *    CVODE steps: its roots never fire);
 *  - the exact path and another drive mode refuse it (the distributed
 *    string takes it under a PI: tests/test_dstring_drive.c);
 *  - drive.acceleration_limit: a speed drive from rest ramps at the rate to
 *    its speed, to rounding;
 *  - a speed drive at its torque limit lets go of its speed as the closed
 *    form of its inertia against the string says;
 *  - a PI starting beyond its limit: the integral clamped, no jump of the
 *    motor torque where it leaves the limit;
 *  - a set-point step that takes a limited PI's output beyond its limit
 *    while the bit is held (a root of the limit at the schedule's stop):
 *    the bit stays held (its torque within T_S), the integral is clamped
 *    on the limit, so no sample is beyond it and the motor torque leaves
 *    it without a jump, and every slip's speed has its phase's sign;
 *  - drive.power_limit: the drive node alone at its limit follows the
 *    closed form of a constant torque, then of a constant power
 *    (w_0^2 growing linearly), and T_m w_0 never exceeds the limit.
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <string.h>

#include "check.h"
#include "stickslip.h"
#include "dstring_cases.h"
#include "temp_file.h"

static ss_config *pi_config(const char *mu_s, const char *limit)
{
    ss_config *cfg = ss_config_create();
    ss_error err;
    ss_config_load_paper(cfg, &err);
    const char *const kv[][2] = {{"string.model", "lumped"}, {"string.elements", "10"}, {"drive.mode", "pi"},
                                 {"drive.inertia", "500"},   {"friction.mu_s", mu_s}};
    for (size_t i = 0; i < sizeof kv / sizeof kv[0]; i++)
        CHECK(ss_config_set(cfg, kv[i][0], kv[i][1], &err) == SS_OK, "%s", err.message);
    if (limit)
        CHECK(ss_config_set(cfg, "drive.torque_limit", limit, &err) == SS_OK, "%s", err.message);
    return cfg;
}

typedef struct watch {
    double limit, worst, last_twist, last_speed, last_torque;
    long rows, at_limit;
    ss_chain_sample s[2048];
    size_t n;
} watch;

static int observe(void *user, const ss_chain_sample *s)
{
    watch *w = user;
    w->worst = fmax(w->worst, fabs(s->drive_torque));
    w->at_limit += w->limit > 0.0 && fabs(fabs(s->drive_torque) - w->limit) <= 1e-9 * w->limit;
    w->rows++;
    w->last_twist = s->twist;
    w->last_speed = s->drive_speed;
    w->last_torque = s->drive_torque;
    if (w->n < sizeof w->s / sizeof w->s[0])
        w->s[w->n++] = *s;
    return 0;
}

static int run(const ss_config *cfg, double duration, double dt, watch *w, ss_error *err)
{
    ss_chain *ch = NULL;
    int st = ss_config_chain(cfg, 0, &ch, err);
    if (st)
        return st;
    w->limit = ch->drive.torque_limit;
    ss_chain_options o;
    ss_config_solver(cfg, duration, dt, &o, err);
    o.method = SS_METHOD_CVODE;
    st = ss_chain_run(ch, &o, observe, w, NULL, err);
    ss_chain_free(&ch);
    return st;
}

static void test_stall(void)
{
    /* T_S = 2.5 x 160 kN x 72 mm = 28.8 kN m, far above the 5 kN m limit */
    ss_config *cfg = pi_config("2.5", "5000");
    ss_params p;
    ss_error err;
    CHECK(ss_config_resolve(cfg, &p, &err) == SS_OK, "%s", err.message);
    static watch w;
    memset(&w, 0, sizeof w);
    CHECK(run(cfg, 400.0, 1.0, &w, &err) == SS_OK, "%s", err.message);
    double want = 5000.0 / p.stiffness;
    CHECK_REL(w.last_twist, want, 1e-4, "the stalled string's twist T_lim / K_D");
    CHECK(fabs(w.last_speed) < 1e-3, "the drive stopped: %g rad/s", w.last_speed);
    CHECK(w.last_torque == 5000.0, "the motor at its limit: %.17g N m", w.last_torque);
    CHECK(w.worst <= 5000.0 * (1.0 + 1e-12), "never beyond the limit: %.17g N m", w.worst);
    int held = 1;
    for (size_t i = 0; i < w.n; i++)
        held &= w.s[i].phase == SS_PHASE_STICK;
    CHECK(held, "the bit held throughout");
    ss_config_free(&cfg);
}

static void test_limit_in_stick_slip(void)
{
    ss_config *cfg = pi_config("0.85", "9000");
    static watch w;
    memset(&w, 0, sizeof w);
    ss_error err;
    CHECK(run(cfg, 60.0, 0.01, &w, &err) == SS_OK, "%s", err.message);
    CHECK(w.worst <= 9000.0 * (1.0 + 1e-12), "never beyond 9 kN m: %.17g", w.worst);
    CHECK(w.at_limit > 100, "the motor at its limit part of the time: %ld of %ld samples", w.at_limit, w.rows);
    int slipped = 0;
    for (size_t i = 0; i < w.n; i++)
        slipped |= w.s[i].phase != SS_PHASE_STICK;
    CHECK(slipped, "the bit breaks away");
    ss_config_free(&cfg);
}

static void test_high_limit_changes_nothing(void)
{
    ss_config *free_cfg = pi_config("0.85", NULL), *high = pi_config("0.85", "1e9");
    static watch a, b;
    memset(&a, 0, sizeof a);
    memset(&b, 0, sizeof b);
    ss_error err;
    CHECK(run(free_cfg, 20.0, 0.05, &a, &err) == SS_OK, "%s", err.message);
    CHECK(run(high, 20.0, 0.05, &b, &err) == SS_OK, "%s", err.message);
    CHECK(a.n == b.n, "rows %zu and %zu", a.n, b.n);
    double worst = 0.0;
    for (size_t i = 0; i < a.n && i < b.n; i++)
        worst = fmax(worst, fabs(a.s[i].bit_speed - b.s[i].bit_speed) + fabs(a.s[i].t - b.s[i].t));
    CHECK(worst < 1e-9, "a limit never reached changes nothing: %g", worst);
    ss_config_free(&free_cfg);
    ss_config_free(&high);
}

static void test_refused(void)
{
    ss_error err;
    ss_config *cfg = pi_config("0.85", "9000");
    ss_chain *ch = NULL;
    CHECK(ss_config_chain(cfg, 0, &ch, &err) == SS_OK, "%s", err.message);
    if (ch) {
        ss_chain_options o = {SS_METHOD_EXACT, 5.0, 0.1, 0.0, 0.0, 0};
        CHECK(ss_chain_run(ch, &o, NULL, NULL, NULL, &err) == SS_ERR_INPUT && strstr(err.message, "cvode"),
              "exact refused: %s", err.message);
        ss_chain_free(&ch);
    }
    /* a lumped speed drive takes a limit (test_speed_drive_limit), a torque drive none */
    CHECK(ss_config_set(cfg, "drive.mode", "speed", &err) == SS_OK, "%s", err.message);
    CHECK(ss_config_chain(cfg, 0, &ch, &err) == SS_OK && ch->drive.torque_limit == 9000.0, "a speed drive: %s",
          err.message);
    ss_chain_free(&ch);
    CHECK(ss_config_set(cfg, "drive.mode", "torque", &err) == SS_OK, "%s", err.message);
    CHECK(ss_config_set(cfg, "drive.torque", "5000", &err) == SS_OK, "%s", err.message);
    CHECK(ss_config_chain(cfg, 0, &ch, &err) == SS_ERR_INPUT && strcmp(err.key, "drive.torque_limit") == 0,
          "a torque drive: %s", err.message);
    ss_config_free(&cfg);
    cfg = pi_config("0.85", "9000");
    CHECK(ss_config_set(cfg, "string.model", "distributed", &err) == SS_OK, "%s", err.message);
    CHECK(ss_config_set(cfg, "string.cell_length", "20", &err) == SS_OK, "%s", err.message);
    /* the distributed string takes it (tests/test_dstring_drive.c), under a PI and under a speed drive with
     * its inertia (tests/test_dstring_power.c); a torque drive none */
    ss_dstring *ds = NULL;
    CHECK(ss_config_dstring(cfg, 0, 0.0, &ds, &err) == SS_OK && ds->drive.torque_limit == 9000.0,
          "the distributed string: %s", err.message);
    ss_dstring_free(&ds);
    CHECK(ss_config_set(cfg, "drive.mode", "speed", &err) == SS_OK, "%s", err.message);
    CHECK(ss_config_dstring(cfg, 0, 0.0, &ds, &err) == SS_OK && ds->drive.torque_limit == 9000.0,
          "the distributed string's speed drive: %s", err.message);
    ss_dstring_free(&ds);
    CHECK(ss_config_set(cfg, "drive.power_limit", "500 kW", &err) == SS_OK, "%s", err.message);
    CHECK(ss_config_dstring(cfg, 0, 0.0, &ds, &err) == SS_OK && ds->drive.power_limit == 500e3,
          "the distributed string's power limit: %s", err.message);
    ss_dstring_free(&ds);
    CHECK(ss_config_set(cfg, "drive.mode", "torque", &err) == SS_OK, "%s", err.message);
    CHECK(ss_config_set(cfg, "drive.torque", "5000", &err) == SS_OK, "%s", err.message);
    CHECK(ss_config_dstring(cfg, 0, 0.0, &ds, &err) == SS_ERR_INPUT && strcmp(err.key, "drive.torque_limit") == 0,
          "the distributed string's torque drive: %s", err.message);
    ss_dstring_free(&ds);
    ss_config_free(&cfg);
}

/* The step API's built-in PI resumed interval by interval, the motor at its
 * limit across the intervals' ends: it stays at the limit, never beyond. */
static void test_resumed_at_the_limit(void)
{
    ss_config *cfg = pi_config("2.5", "5000");
    ss_sim *sim = NULL;
    ss_error err;
    CHECK(ss_sim_create(cfg, 0, &sim, &err) == SS_OK, "%s", err.message);
    double worst = 0.0;
    long at_limit = 0;
    for (int k = 1; sim && k <= 400; k++) {
        ss_sim_input in = {SS_SIM_BUILT_IN, 0.0};
        CHECK(ss_sim_advance(sim, 0.05 * k, &in, NULL, NULL, &err) == SS_OK, "%s", err.message);
        ss_chain_sample s;
        ss_sim_sample(sim, &s);
        worst = fmax(worst, fabs(s.drive_torque));
        at_limit += fabs(s.drive_torque - 5000.0) <= 1e-9 * 5000.0;
    }
    CHECK(worst <= 5000.0 * (1.0 + 1e-9), "resumed: never beyond the limit (%.17g N m)", worst);
    CHECK(at_limit > 300, "resumed: at the limit across the intervals (%ld of 400)", at_limit);
    ss_sim_free(&sim);
    ss_config_free(&cfg);
}

/* drive.acceleration_limit: a speed drive from rest turns at min(phi, a t)
 * (to rounding); a torque drive refuses it. */
static void test_acceleration_limit(void)
{
    ss_config *cfg = ss_config_create();
    ss_error err;
    ss_config_load_paper(cfg, &err);
    const char *const kv[][2] = {{"string.model", "lumped"}, {"string.elements", "10"}, {"friction.mu_s", "0.85"},
                                 {"drive.acceleration_limit", "20 rpm/s"}};
    for (size_t i = 0; i < sizeof kv / sizeof kv[0]; i++)
        CHECK(ss_config_set(cfg, kv[i][0], kv[i][1], &err) == SS_OK, "%s", err.message);
    static watch w;
    memset(&w, 0, sizeof w);
    CHECK(run(cfg, 12.0, 0.05, &w, &err) == SS_OK, "%s", err.message);
    const double rpm = 2.0 * 3.14159265358979323846 / 60.0, phi = 100.0 * rpm, a = 20.0 * rpm;
    double off = 0.0;
    for (size_t i = 0; i < w.n; i++)
        off = fmax(off, fabs(w.s[i].drive_speed - fmin(phi, a * w.s[i].t)));
    CHECK(w.n > 200 && off <= 1e-12 * phi, "the speed drive ramps at 20 rpm/s to 100 rpm: %g rad/s off", off);
    /* a torque drive has no speed to limit */
    const char *const torque[][2] = {{"drive.mode", "torque"}, {"drive.torque", "9000"}, {"drive.inertia", "500"}};
    for (size_t i = 0; i < 3; i++)
        CHECK(ss_config_set(cfg, torque[i][0], torque[i][1], &err) == SS_OK, "%s", err.message);
    ss_chain *ch = NULL;
    CHECK(ss_config_chain(cfg, 0, &ch, &err) == SS_ERR_INPUT && strcmp(err.key, "drive.acceleration_limit") == 0,
          "a torque drive: %s", err.message);
    ss_chain_free(&ch);
    ss_config_free(&cfg);
}

/* A power limit: the drive node alone (a soft spring to a stuck bit) under
 * a P drive far below its set point is at its limit throughout: at
 * T_lim = 1000 N m until w_0 = P / T_lim = 20 rad/s (t = J_0 20 / T_lim =
 * 2 s, J_0 = 100 kg m^2), then at P / w_0: J_0 w_0 w_0' = P, so
 * w_0^2 = 400 + 2 P (t - 2) / J_0. */
static void test_power_limit(void)
{
    ss_config *cfg = ss_config_create();
    ss_error err;
    const char *text = "[string]\nmodel = lumped\n[chain]\ninertia = 100 1000\nstiffness = 1e-6\n"
                       "[drive]\nmode = pi\nrpm = 1000 rad/s\nkp = 1e4\nki = 0\ntorque_limit = 1000\n"
                       "power_limit = 20 kW\n[friction]\nstatic_torque = 1e6\nkinetic_torque = 1e5\n";
    CHECK(ss_config_load_string(cfg, text, "power", &err) == SS_OK, "%s", err.message);
    static watch w;
    memset(&w, 0, sizeof w);
    CHECK(run(cfg, 6.0, 0.005, &w, &err) == SS_OK, "%s", err.message);
    double worst = 0.0, power = 0.0;
    for (size_t i = 0; i < w.n; i++) {
        double t = w.s[i].t, want = t <= 2.0 ? 1000.0 * t / 100.0 : sqrt(400.0 + 2.0 * 20000.0 * (t - 2.0) / 100.0);
        worst = fmax(worst, fabs(w.s[i].drive_speed - want) / fmax(want, 1.0));
        power = fmax(power, fabs(w.s[i].drive_torque * w.s[i].drive_speed));
        if (t > 2.01)
            CHECK(fabs(w.s[i].drive_torque * w.s[i].drive_speed - 20000.0) <= 1e-9 * 20000.0,
                  "at the power limit at t = %g: %.17g W", t, w.s[i].drive_torque * w.s[i].drive_speed);
    }
    CHECK(w.n > 1000, "rows %zu", w.n);
    CHECK(worst <= 1e-6, "w_0 against the closed form of the torque then power limit: %.3g relative", worst);
    CHECK(power <= 20000.0 * (1.0 + 1e-12), "never above 20 kW: %.17g W", power);
    ss_config_free(&cfg);
}

/* A PI whose output starts beyond its limit (kp Omega = 31 kN m against
 * 5.5 kN m): its integral is clamped so that the output is the limit, so
 * it leaves the limit without a jump of the motor torque and comes back to
 * it as a string winding up against a held bit makes it (the stall). */
static void test_start_beyond_the_limit(void)
{
    ss_config *cfg = pi_config("2.5", "5500");
    ss_error err;
    const char *const kv[][2] = {{"string.elements", "50"}, {"drive.kp", "3000"}, {"drive.ki", "3000"}};
    for (size_t i = 0; i < 3; i++)
        CHECK(ss_config_set(cfg, kv[i][0], kv[i][1], &err) == SS_OK, "%s", err.message);
    static watch w;
    memset(&w, 0, sizeof w);
    CHECK(run(cfg, 20.0, 0.01, &w, &err) == SS_OK, "%s", err.message);
    double jump = 0.0;
    for (size_t i = 1; i < w.n; i++)
        jump = fmax(jump, fabs(w.s[i].drive_torque - w.s[i - 1].drive_torque));
    CHECK(w.n > 1000 && w.s[0].drive_torque == 5500.0, "the motor starts at its limit (%g)", w.s[0].drive_torque);
    CHECK(jump <= 0.05 * 5500.0, "no jump of the motor torque leaving the limit: at most %g N m in 10 ms", jump);
    CHECK(w.worst <= 5500.0 * (1.0 + 1e-12), "never beyond the limit: %.17g", w.worst);
    CHECK(fabs(w.last_torque - 5500.0) <= 1e-9 * 5500.0, "stalled at the limit in the end: %g", w.last_torque);
    ss_config_free(&cfg);
}

/* A speed drive with a torque limit: a drive node (J_0 = 100 kg m^2) on a
 * spring k = 1000 N m/rad to a bit held by a huge static friction, at
 * Omega = 2 rad/s. It holds its speed while the spring winds up, tau = k
 * Omega t, until tau = T_lim = 600 N m at t_1 = 0.3 s; then the motor gives
 * T_lim and J_0 w_0' = T_lim - k u: w_0 = Omega cos(w (t - t_1)),
 * w = sqrt(k / J_0), while it lags its set speed. */
static void test_speed_drive_limit(void)
{
    ss_config *cfg = ss_config_create();
    ss_error err;
    const char *text = "[string]\nmodel = lumped\n[chain]\ninertia = 100 1000\nstiffness = 1000\n"
                       "[drive]\nmode = speed\nrpm = 2 rad/s\ntorque_limit = 600\n"
                       "[friction]\nstatic_torque = 1e6\nkinetic_torque = 1e5\n";
    CHECK(ss_config_load_string(cfg, text, "speed limit", &err) == SS_OK, "%s", err.message);
    static watch w;
    memset(&w, 0, sizeof w);
    w.limit = 600.0;
    CHECK(run(cfg, 1.2, 0.002, &w, &err) == SS_OK, "%s", err.message);
    const double om = sqrt(10.0), t1 = 0.3;
    double worst = 0.0, held = 0.0;
    for (size_t i = 0; i < w.n; i++) {
        double t = w.s[i].t;
        if (t < t1) {
            held = fmax(held, fabs(w.s[i].drive_speed - 2.0));
            worst = fmax(worst, fabs(w.s[i].drive_torque - 1000.0 * 2.0 * t) / 600.0);
        } else if (t > t1 && t < t1 + 3.14159265358979 / om) {
            worst = fmax(worst, fabs(w.s[i].drive_speed - 2.0 * cos(om * (t - t1))) / 2.0);
            CHECK(w.s[i].drive_torque == 600.0, "at the limit at t = %g: %.17g N m", t, w.s[i].drive_torque);
        }
    }
    CHECK(w.n > 500, "rows %zu", w.n);
    CHECK(held == 0.0, "on its speed before the limit: %g rad/s off", held);
    CHECK(worst <= 1e-6, "the torque k Omega t, then w_0 = Omega cos(w (t - t_1)): %.3g relative", worst);
    CHECK(w.worst <= 600.0 * (1.0 + 1e-12), "never beyond the limit: %.17g", w.worst);
    ss_config_free(&cfg);
}

static void test_step_beyond_the_limit(void)
{
    /* the vertical string of dstring_cases.h in 50 elements: the bit (T_S = 0.8 x 1e5 N x 2/3 x
     * 0.1 m = 5333 N m) sticks again at 2.91 s; the set point steps 60 -> 75 rpm at 3.0041 s,
     * kp x 15 rpm = 2356 N m above an output of 3457 N m: beyond the 4500 N m limit */
    const char *text = "time[s],key,value,ramp[s]\n3.0041,drive.rpm,75 rpm,\n";
    char path[64];
    write_temp_file("dlimstep", text, strlen(text), path);
    const char *const kv[] = {"drive.mode", "pi", "drive.inertia", "500", "drive.kp", "1500", "drive.ki", "2000",
                              "drive.torque_limit", "4500", "run.schedule", path, NULL};
    ss_config *cfg = model_config(kv, "50");
    tape t = {0};
    ss_error err;
    CHECK(run_model(cfg, 1, 6.0, 0.002, record_row, &t, &err) == SS_OK, "%s", err.message);
    const double ts = 0.8 * 1e5 * 2.0 / 3.0 * 0.1;
    double top = 0.0, jump = 0.0;
    int signs = 1, held = -1;
    for (size_t i = 0; i + 10 <= t.n; i += 10) {
        const double *r = t.v + i; /* t, bit angle, bit speed, bit torque, friction, drive speed, motor, ... phase */
        top = fmax(top, fabs(r[6]));
        signs &= !(r[9] == SS_PHASE_SLIP_FORWARD && r[2] < 0.0) && !(r[9] == SS_PHASE_SLIP_BACKWARD && r[2] > 0.0);
        if (held < 0 && r[0] > 3.0041)
            held = r[9] == SS_PHASE_STICK && fabs(r[3]) < ts;
        if (i >= 10 && r[0] > 3.1 && r[0] - r[-10] > 1e-3) /* consecutive grid samples 2 ms apart */
            jump = fmax(jump, fabs(r[6] - r[-4]));
    }
    printf("a set-point step beyond the limit: motor at most %.9g N m (limit 4500), largest change in 2 ms after "
           "3.1 s %.3g N m\n", top, jump);
    CHECK(held == 1, "the bit stays held through the step (its torque within T_S = %g N m)", ts);
    CHECK(top <= 4500.0 * (1.0 + 1e-9), "no motor torque beyond the limit: %.17g", top);
    CHECK(signs, "every slip's speed has its phase's sign");
    /* |dT_m/dt| <= kp |w0'| + ki |e| <= 1500 x 9 + 2000 x 2.5 = 18500 N m/s off the limit: 37 N m in 2 ms */
    CHECK(jump < 100.0, "the motor torque leaves the limit without a jump: %g N m in 2 ms", jump);
    free(t.v);
    ss_config_free(&cfg);
    remove(path);
}

int main(void)
{
    test_step_beyond_the_limit();
    test_speed_drive_limit();
    test_start_beyond_the_limit();
    test_power_limit();
    test_stall();
    test_limit_in_stick_slip();
    test_high_limit_changes_nothing();
    test_resumed_at_the_limit();
    test_acceleration_limit();
    test_refused();
    return check_report("test_torque_limit");
}
