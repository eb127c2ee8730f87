/*
 * ZTorque on the lumped string (drive.mode = ztorque, issue 13,
 * docs/control.md section 6):
 *  - the exact path (modal closed form of the drive, its filters and the
 *    string together) and the CVODE path (BDF with the banded Jacobian of
 *    the filters) give the same run, switch times and bit speeds within
 *    the CVODE path's stated accuracy (src/chain/chain_cvode.c: 1e-7 of
 *    max(t, period), 3e-7 of the largest bit speed);
 *  - with k = 0 the filters feed nothing back: the run is the stiff PI's
 *    with the same gains, to rounding;
 *  - in a steady slide the low-pass state is the sensed torque (the top
 *    element's torque and node 0's damper) and the high-pass output is
 *    zero, so the drive turns at its set point: the reference's DC is the
 *    set point whatever k;
 *  - the motor torque limit: never beyond it, at it exactly while
 *    saturated, on the CVODE path (the exact path refuses it).
 */
#include <math.h>
#include <string.h>

#include "chain/chain_impl.h"
#include "check.h"
#include "stickslip.h"

static ss_config *zt_config(const char *const extra[][2], size_t n_extra)
{
    ss_config *cfg = ss_config_create();
    ss_error err;
    ss_config_load_paper(cfg, &err);
    const char *const kv[][2] = {{"string.model", "lumped"}, {"string.elements", "12"}, {"drive.mode", "ztorque"},
                                 {"drive.inertia", "500"},   {"drive.rpm", "60"}};
    for (size_t i = 0; i < sizeof kv / sizeof kv[0]; i++)
        CHECK(ss_config_set(cfg, kv[i][0], kv[i][1], &err) == SS_OK, "%s", err.message);
    for (size_t i = 0; i < n_extra; i++)
        CHECK(ss_config_set(cfg, extra[i][0], extra[i][1], &err) == SS_OK, "%s = %s: %s", extra[i][0], extra[i][1],
              err.message);
    return cfg;
}

typedef struct rows {
    size_t n;
    ss_chain_sample s[8192];
    double limit, worst;
    long at_limit;
} rows;

static int keep(void *user, const ss_chain_sample *s)
{
    rows *r = user;
    if (r->n < sizeof r->s / sizeof r->s[0])
        r->s[r->n++] = *s;
    r->worst = fmax(r->worst, fabs(s->drive_torque));
    r->at_limit += r->limit > 0.0 && fabs(s->drive_torque) == r->limit;
    return 0;
}

static int run(const ss_config *cfg, int method, double duration, double dt, rows *r, ss_error *err)
{
    ss_chain *ch = NULL;
    int st = ss_config_chain(cfg, 0, &ch, err);
    if (st)
        return st;
    memset(r, 0, sizeof *r);
    r->limit = ch->drive.torque_limit;
    ss_chain_options o;
    ss_config_solver(cfg, duration, dt, &o, err);
    o.method = method;
    ss_chain_summary sum;
    st = ss_chain_run(ch, &o, keep, r, &sum, err);
    if (!st && method != SS_METHOD_AUTO)
        CHECK(sum.method == method, "the run took the path asked for (%d, not %d)", sum.method, method);
    ss_chain_free(&ch);
    return st;
}

/* Switch times (event samples) and grid bit speeds of two runs. */
static void compare(const rows *a, const rows *b, double period, const char *what)
{
    double wmax = 0.0, dw = 0.0, dt = 0.0;
    size_t ea = 0, eb = 0, ga = 0, gb = 0;
    for (size_t i = 0; i < a->n; i++)
        wmax = fmax(wmax, fabs(a->s[i].bit_speed));
    /* the k-th event of each, and the k-th grid sample of each */
    while (ea < a->n && eb < b->n) {
        while (ea < a->n && !a->s[ea].event)
            ea++;
        while (eb < b->n && !b->s[eb].event)
            eb++;
        if (ea >= a->n || eb >= b->n)
            break;
        dt = fmax(dt, fabs(a->s[ea].t - b->s[eb].t) / fmax(a->s[ea].t, period));
        ea++;
        eb++;
    }
    while (ga < a->n && gb < b->n) {
        while (ga < a->n && a->s[ga].event)
            ga++;
        while (gb < b->n && b->s[gb].event)
            gb++;
        if (ga >= a->n || gb >= b->n)
            break;
        CHECK(a->s[ga].t == b->s[gb].t, "%s: grid times %.17g and %.17g", what, a->s[ga].t, b->s[gb].t);
        dw = fmax(dw, fabs(a->s[ga].bit_speed - b->s[gb].bit_speed));
        ga++;
        gb++;
    }
    size_t na = 0, nb = 0;
    for (size_t i = 0; i < a->n; i++)
        na += (size_t)a->s[i].event;
    for (size_t i = 0; i < b->n; i++)
        nb += (size_t)b->s[i].event;
    CHECK(na == nb && na >= 4, "%s: the same switches (%zu and %zu)", what, na, nb);
    CHECK(dt <= 1e-7, "%s: switch times agree to %.3g of max(t, period)", what, dt);
    CHECK(dw <= 3e-7 * wmax, "%s: bit speeds agree to %.3g of their largest, %.6g rad/s", what, dw / wmax, wmax);
}

static void test_exact_against_cvode(void)
{
    /* a high-pass corner near the stick-slip mode leaves stick-slip (the
     * feedback is gone where it matters) and the filters in the run */
    const char *const extra[][2] = {{"drive.ztorque_highpass", "2"}, {"friction.mu_s", "0.75"}};
    ss_config *cfg = zt_config(extra, 2);
    static rows a, b;
    ss_error err;
    CHECK(run(cfg, SS_METHOD_EXACT, 30.0, 0.01, &a, &err) == SS_OK, "exact: %s", err.message);
    CHECK(run(cfg, SS_METHOD_CVODE, 30.0, 0.01, &b, &err) == SS_OK, "cvode: %s", err.message);
    compare(&a, &b, 5.0, "ZTorque, exact vs cvode");
    ss_config_free(&cfg);
}

static void test_zero_gain_is_the_stiff_pi(void)
{
    const char *const zero[][2] = {{"drive.ztorque_gain", "0"}, {"friction.mu_s", "0.8"}};
    const char *const pi[][2] = {{"drive.mode", "pi"}, {"drive.tuning", "stiff"}, {"friction.mu_s", "0.8"}};
    ss_config *za = zt_config(zero, 2), *pa = zt_config(pi, 3);
    static rows a, b;
    ss_error err;
    for (int method = SS_METHOD_EXACT; method <= SS_METHOD_CVODE; method++) {
        CHECK(run(za, method, 20.0, 0.01, &a, &err) == SS_OK, "%s", err.message);
        CHECK(run(pa, method, 20.0, 0.01, &b, &err) == SS_OK, "%s", err.message);
        CHECK(a.n == b.n, "k = 0: as many samples as the stiff PI (%zu, %zu)", a.n, b.n);
        double worst = 0.0, scale = 0.0;
        for (size_t i = 0; i < a.n && i < b.n; i++) {
            worst = fmax(worst, fabs(a.s[i].bit_speed - b.s[i].bit_speed) + fabs(a.s[i].t - b.s[i].t));
            scale = fmax(scale, fabs(b.s[i].bit_speed));
        }
        /* the filters change the modal basis (exact) or CVODE's error norm:
         * rounding, and CVODE's local errors */
        double tol = method == SS_METHOD_EXACT ? 1e-9 : 3e-7;
        CHECK(worst <= tol * scale, "k = 0 is the stiff PI (method %d): %.3g of %.6g rad/s", method, worst, scale);
    }
    ss_config_free(&za);
    ss_config_free(&pa);
}

static void test_steady_slide(void)
{
    ss_error err;
    const char *const extra[][2] = {{"friction.mu_s", "0.72"}, {"drive.damping", "40"}};
    ss_config *cfg = zt_config(extra, 2);
    ss_sim *sim = NULL;
    CHECK(ss_sim_create(cfg, 0, &sim, &err) == SS_OK, "%s", err.message);
    ss_chain *ch = NULL;
    CHECK(ss_config_chain(cfg, 0, &ch, &err) == SS_OK, "%s", err.message);
    ss_sim_input in = {SS_SIM_BUILT_IN, 0.0};
    CHECK(ss_sim_advance(sim, 600.0, &in, NULL, NULL, &err) == SS_OK, "%s", err.message);
    size_t n = ss_sim_state_size(sim);
    CHECK(n == 2 + 2 * ch->nodes + 3, "the state holds the two filters (%zu)", n);
    double state[64];
    CHECK(n <= 64, "state size %zu", n);
    ss_sim_save(sim, state);
    const double *y = state + 2;
    double sensed = ss_chain_sensed_torque(ch, y);
    double xl = y[SS_CHAIN_LOWPASS(ch)], xh = y[SS_CHAIN_HIGHPASS(ch)];
    /* the sensed torque: the top element's torque plus the drive's damper */
    double top = ch->stiffness[0] * y[SS_CHAIN_TWIST(ch, 0)] +
                 ch->damping[0] * (y[SS_CHAIN_SPEED(ch, 0)] - y[SS_CHAIN_SPEED(ch, 1)]) + 40.0 * y[SS_CHAIN_SPEED(ch, 0)];
    CHECK_REL(sensed, top, 1e-12, "sensed torque = tau_0 + d_0 w_0");
    CHECK_REL(xl, sensed, 1e-6, "low-pass state at the sensed torque in a steady slide");
    CHECK(fabs(xl - xh) <= 1e-6 * fabs(xl), "no high-passed torque in a steady slide: %g of %g", xl - xh, xl);
    double set = 60.0 * 2.0 * 3.14159265358979323846 / 60.0;
    CHECK_REL(y[SS_CHAIN_SPEED(ch, 0)], set, 1e-6, "the drive turns at its set point");
    CHECK_REL(y[SS_CHAIN_SPEED(ch, ch->nodes - 1)], set, 1e-6, "and so does the bit");
    ss_chain_free(&ch);
    ss_sim_free(&sim);
    ss_config_free(&cfg);
}

static void test_torque_limit(void)
{
    const char *const extra[][2] = {{"drive.ztorque_highpass", "2"}, {"friction.mu_s", "0.85"},
                                    {"drive.torque_limit", "9000"}};
    ss_config *cfg = zt_config(extra, 3);
    static rows a;
    ss_error err;
    CHECK(run(cfg, SS_METHOD_CVODE, 40.0, 0.01, &a, &err) == SS_OK, "%s", err.message);
    CHECK(a.worst <= 9000.0, "never beyond 9 kN m: %.17g", a.worst);
    CHECK(a.at_limit > 50, "at the limit exactly part of the time: %ld of %zu samples", a.at_limit, a.n);
    ss_chain *ch = NULL;
    CHECK(ss_config_chain(cfg, 0, &ch, &err) == SS_OK, "%s", err.message);
    ss_chain_options o;
    ss_config_solver(cfg, 1.0, 0.1, &o, &err);
    o.method = SS_METHOD_EXACT;
    CHECK(ss_chain_run(ch, &o, NULL, NULL, NULL, &err) == SS_ERR_INPUT && strstr(err.message, "torque limit"),
          "the exact path refuses a limit: %s", err.message);
    ss_chain_free(&ch);
    ss_config_free(&cfg);
}

int main(void)
{
    test_exact_against_cvode();
    test_zero_gain_is_the_stiff_pi();
    test_steady_slide();
    test_torque_limit();
    return check_report("test_ztorque");
}
