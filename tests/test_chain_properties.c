/*
 * Invariants of the lumped string over random chains (2-12 nodes, every
 * drive mode, Coulomb and exponential friction, both paths), each checked
 * against its definition rather than against another run:
 *  - every sample finite, times never decreasing, events in pairs at one
 *    instant with the state continuous across the pair;
 *  - in stick the bit is at rest and the friction within the static limit;
 *  - in slip the bit turns in the phase's direction (within the grazing
 *    band of the path) and the friction is the law's T(|w|) sign(w),
 *    recomputed here from the formula;
 *  - under a speed drive the drive turns at its speed;
 *  - the first breakaway from rest (the first time |H| = T_S) is the same
 *    by the exact and the CVODE paths for Coulomb chains (to 1e-6);
 *  - auto takes the exact path for every Coulomb chain, without handing
 *    over to CVODE (these chains are of ordinary scale).
 */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "check.h"
#include "test_random.h"
#include "stickslip.h"


typedef struct watcher {
    const ss_chain *c;
    ss_chain_sample prev;
    long rows;
    int bad;
    double first_breakaway;
    double speed_scale, torque_scale;
} watcher;

static double law_torque(const ss_friction *f, double w)
{
    if (f->law == &ss_friction_exponential)
        return f->kinetic_torque + (f->static_torque - f->kinetic_torque) * exp(-fabs(w) / f->stribeck_speed);
    return f->kinetic_torque;
}

static int watch(void *user, const ss_chain_sample *s)
{
    watcher *w = user;
    const ss_friction *f = &w->c->friction;
    const double v[9] = {s->t, s->bit_angle, s->bit_speed, s->bit_torque, s->friction_torque,
                         s->drive_speed, s->drive_torque, s->surface_torque, s->twist};
    int ok = 1;
    for (int i = 0; i < 9; i++)
        ok &= isfinite(v[i]);
    CHECK(ok, "a non-finite sample at t = %g", s->t);
    if (w->rows) {
        CHECK(s->t >= w->prev.t, "time goes back: %.17g after %.17g", s->t, w->prev.t);
        if (s->event && w->prev.event && s->t == w->prev.t) {
            double dv = fabs(s->bit_speed - w->prev.bit_speed) + fabs(s->drive_speed - w->prev.drive_speed);
            double dq = fabs(s->bit_torque - w->prev.bit_torque) + fabs(s->surface_torque - w->prev.surface_torque);
            CHECK(dv <= 1e-12 * w->speed_scale && dq <= 1e-9 * w->torque_scale,
                  "state jumps across a switch at t = %g: speeds %g, torques %g", s->t, dv, dq);
            if (w->prev.phase == SS_PHASE_STICK && s->phase != SS_PHASE_STICK && isnan(w->first_breakaway))
                w->first_breakaway = s->t;
        }
    }
    if (s->phase == SS_PHASE_STICK) {
        CHECK(s->bit_speed == 0.0, "bit moves in stick: %g at t = %g", s->bit_speed, s->t);
        CHECK(fabs(s->friction_torque) <= f->static_torque * (1.0 + 1e-9) + 1e-12 * w->torque_scale,
              "stick friction %g beyond T_S %g", s->friction_torque, f->static_torque);
    } else {
        CHECK(s->bit_speed * s->phase >= -1e-6 * w->speed_scale, "bit turns against its phase %d: %g at t = %g",
              s->phase, s->bit_speed, s->t);
        double want = s->phase * law_torque(f, s->bit_speed);
        CHECK(fabs(s->friction_torque - want) <= 1e-9 * w->torque_scale, "slip friction %.17g, law %.17g",
              s->friction_torque, want);
    }
    if (w->c->drive.mode == SS_DRIVE_SPEED)
        CHECK(s->drive_speed == w->c->drive.speed, "speed drive at %g, not %g", s->drive_speed, w->c->drive.speed);
    w->prev = *s;
    w->rows++;
    return 0;
}

static ss_chain *random_chain(rng *r, int coulomb)
{
    size_t n = 2 + (size_t)(u01(r) * 11.0);
    ss_chain *c = ss_chain_create(n);
    for (size_t i = 0; i < n; i++) {
        c->inertia[i] = logu(r, 0.1, 10.0);
        c->ground_damping[i] = u01(r) < 0.6 ? 0.0 : logu(r, 0.01, 1.0);
        if (i + 1 < n) {
            c->stiffness[i] = logu(r, 0.3, 30.0);
            c->damping[i] = u01(r) < 0.2 ? 0.0 : logu(r, 0.001, 1.0);
        }
    }
    c->drive.mode = (int)(u01(r) * 3.0);
    c->drive.speed = logu(r, 0.3, 3.0);
    c->drive.torque = logu(r, 0.5, 5.0);
    c->drive.kp = logu(r, 0.1, 10.0);
    c->drive.ki = logu(r, 0.1, 10.0);
    if (c->drive.mode == SS_DRIVE_TORQUE)
        c->ground_damping[0] += 0.5; /* a torque drive needs somewhere to spend its power */
    c->friction.law = coulomb || u01(r) < 0.5 ? &ss_friction_coulomb : &ss_friction_exponential;
    c->friction.kinetic_torque = logu(r, 0.1, 2.0);
    c->friction.static_torque = c->friction.kinetic_torque * (1.0 + 1.5 * u01(r));
    c->friction.stribeck_speed = logu(r, 0.1, 3.0);
    return c;
}

static void run_one(ss_chain *c, int method, double duration, watcher *w)
{
    memset(w, 0, sizeof *w);
    w->c = c;
    w->first_breakaway = NAN;
    w->speed_scale = c->drive.speed + 1.0;
    w->torque_scale = c->friction.static_torque + c->drive.torque + 1.0;
    ss_chain_options o = {method, duration, duration / 500.0, 0.0, 0.0, 0};
    ss_error err;
    ss_chain_summary sum;
    int st = ss_chain_run(c, &o, watch, w, &sum, &err);
    CHECK(st == SS_OK, "run (method %d, %zu nodes, drive %d): %s", method, c->nodes, c->drive.mode, err.message);
    /* Chains of ordinary scale never need the exact path's hand-over. */
    if (st == SS_OK && method == SS_METHOD_AUTO && !ss_friction_law_of(&c->friction)->speed_dependent)
        CHECK(sum.method == SS_METHOD_EXACT && sum.exact_until == 0.0, "auto, Coulomb: exact path (method %d, "
              "hand-over at %g s)", sum.method, sum.exact_until);
}

int main(void)
{
    rng r = {0x5eed1234abcdULL};
    int cases = UNDER_VALGRIND() ? 30 : 300;
    long compared = 0;
    for (int k = 0; k < cases; k++) {
        ss_chain *c = random_chain(&r, 0);
        watcher w;
        run_one(c, SS_METHOD_AUTO, 30.0, &w);
        ss_chain_free(&c);
    }
    for (int k = 0; k < cases / 3; k++) {
        ss_chain *c = random_chain(&r, 1);
        watcher we, wc;
        run_one(c, SS_METHOD_EXACT, 15.0, &we);
        run_one(c, SS_METHOD_CVODE, 15.0, &wc);
        CHECK(isnan(we.first_breakaway) == isnan(wc.first_breakaway), "first breakaway: exact %g, cvode %g",
              we.first_breakaway, wc.first_breakaway);
        if (!isnan(we.first_breakaway) && !isnan(wc.first_breakaway)) {
            CHECK_CLOSE(wc.first_breakaway, we.first_breakaway, 1e-6 * (1.0 + we.first_breakaway),
                        "first breakaway, exact vs cvode");
            compared++;
        }
        ss_chain_free(&c);
    }
    printf("%d random chains, %ld first breakaways compared across the paths\n", cases, compared);
    return check_report("test_chain_properties");
}
