/*
 * Closed forms derived by hand for special cases, against the library.
 * Notation: x = theta_B - phi t, v = x' + phi (bit speed), omega = sqrt(K/J),
 * sigma = c/(2J), Delta = T_S - T_K, a = hold_offset c phi, b = slip_offset
 * c phi; slip: J x'' + c x' + K x + s T_K + b = 0; stuck: H = -K x + a.
 *
 * (a) xi = 0: from the breakaway x0 = -T_S/K, x0' = -phi the slip is
 *     y = x + T_K/K = y0 cos(wt) - (phi/w) sin(wt), y0 = -Delta/K, so
 *     v = phi (1 - cos wt) + (Delta w/K) sin wt
 *       = 2 sin(wt/2) [phi sin(wt/2) + (Delta w/K) cos(wt/2)],
 *     which is zero again at tan(wt/2) = -Delta w/(K phi):
 *         slip time t_s = 2 (pi - atan(Delta w/(K phi))) / w.
 *     y^2 + (y'/w)^2 is conserved and y' = -phi at both ends, so the end is
 *     y1 = -y0 (the other root): x1 = (T_S - 2 T_K)/K, H1 = 2 T_K - T_S,
 *     within [-T_S, T_S]: the bit sticks, and H climbs at K phi to T_S:
 *         stick time = (T_S - H1)/(K phi) = 2 Delta/(K phi).
 *     Peak bit speed phi + sqrt(phi^2 + (Delta w/K)^2) (amplitude of the
 *     sinusoid); x swings through both extremes of y within the slip:
 *     theta range -T_K/K -+ R, R = sqrt((Delta/K)^2 + (phi/w)^2).
 *     Every Delta > 0 sticks, so the critical difference is 0.
 * (b) T_S = T_K, xi > 0: z = y' (a free response too) starts at -phi with
 *     z'(0) = Delta/J = 0 (viscous-bit, Kelvin-Voigt) or 2 sigma phi
 *     (paper); at each extremum of a damped free response, |z| =
 *     phi exp(-sigma t) < phi, so v = phi + z > 0 after t = 0: steady
 *     sliding at the slip equilibrium -(T_K + b)/K.
 * (c) xi >= 1: z is a sum of two non-oscillating exponentials (or
 *     (A + B t) e^{-sigma t}) and has at most one extremum; it starts at
 *     -phi with z'(0) = (c phi - a - b + Delta)/J >= 0, so it never comes
 *     back to -phi: no stick after a breakaway, critical difference +inf.
 * (d) a stuck bit: x = x0 - phi t, H = H0 + K phi t, breakaway when H = T_S:
 *     stick time (T_S - H0)/(K phi); from rest at x = 0, H0 = a.
 * (e) Eq. 14 for the first slip: y = x - offset = -A e^{-sigma t}
 *     sin(w_d t + psi) with y(0) = y0, y'(0) = -phi:
 *     A sin psi = -y0, A cos psi = (phi - sigma y0)/w_d.
 * (f) viscous-bit in x_vb and Kelvin-Voigt in x_kv = x_vb + c phi/K have the
 *     same slip equation, the same H and the same breakaway state, so the
 *     same motion. The paper model with T_S and Kelvin-Voigt with T_S' =
 *     T_S + c phi share the slip equation and the breakaway angle -T_S/K and
 *     H' - T_S' = H - T_S, so forward breakaways and stick times agree; the
 *     lower limits differ: at rest, paper slips backwards when -K x < -T_S
 *     and -K x + c phi + T_K < 0, Kelvin-Voigt' when -K x < -T_S - 2 c phi.
 *     The two agree everywhere except for a bit at rest with
 *     -T_S - 2 c phi <= -K x < min(-T_S, -T_K - c phi), where paper slips
 *     backwards and Kelvin-Voigt' sticks; so crit_KV = crit_paper + c phi.
 * (g) Kelvin-Voigt: the string torque is tau = -K x - c x' at both ends
 *     (massless string); the bit obeys J theta_B'' = tau - F, F = T_K sgn v
 *     in slip, v = 0 in stick. Then tau phi = tau (v - x') and
 *     int tau v = [J v^2/2] + int F v, -int tau x' = [K x^2/2] + int c x'^2:
 *     table work = kinetic + potential energy change + T_K int |v| +
 *     int c x'^2; over a cycle the energies return.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "stickslip.h"

#define PI 3.14159265358979323846
#define MAXSEG 64

static const ss_damping_model *const MODELS[3] = {&ss_damping_paper, &ss_damping_viscous_bit,
                                                  &ss_damping_kelvin_voigt};

static ss_system make_system(double J, double K, double xi, double phi, double TK, double delta,
                             const ss_damping_model *m)
{
    ss_system s;
    s.inertia = J;
    s.stiffness = K;
    s.damping = 2.0 * xi * sqrt(K * J);
    s.table_speed = phi;
    s.kinetic_torque = TK;
    s.static_torque = TK + delta;
    s.model = m;
    return s;
}

/* Runs the solver for up to max phases; returns the number, *steady set
 * when the last one lasts for ever, -1 on error (reported). */
static int run(const ss_system *sys, const ss_start *start, ss_solver *s, ss_segment *seg, int max, int *steady,
               const char *what)
{
    ss_error err;
    *steady = 0;
    int st = ss_solver_init(s, sys, start, &err);
    CHECK(st == SS_OK, "%s: init: %s", what, err.message);
    if (st)
        return -1;
    int n = 0;
    while (n < max) {
        st = ss_solver_step(s, &seg[n], &err);
        CHECK(st >= 0, "%s: step %d: %s", what, n, err.message);
        if (st < 0)
            return -1;
        n++;
        if (st == SS_STEADY_SLIDING) {
            *steady = 1;
            break;
        }
    }
    return n;
}

static const ss_start PAPER_START = {SS_START_PAPER, 0.0, 0.0};

/* ---- (a) xi = 0 --------------------------------------------------------- */

static void test_undamped(void)
{
    static const double P[][5] = {
        /* J, K, phi, T_K, Delta */
        {124.7, 335.6, 10.472, 5760.0, 2000.0},
        {1.0, 1.0, 1.0, 0.5, 0.25},
        {0.02, 3e3, 35.0, 40.0, 900.0},
        {500.0, 0.7, 0.15, 3.0, 1e-3},
    };
    for (size_t i = 0; i < sizeof P / sizeof P[0]; i++) {
        for (int mi = 0; mi < 3; mi++) {
            char what[64];
            snprintf(what, sizeof what, "(a) set %zu %s", i, MODELS[mi]->name);
            double J = P[i][0], K = P[i][1], phi = P[i][2], TK = P[i][3], D = P[i][4];
            ss_system sys = make_system(J, K, 0.0, phi, TK, D, MODELS[mi]);
            double w = sqrt(K / J), TS = TK + D;
            double ts = 2.0 * (PI - atan(D * w / (K * phi))) / w;
            double tk = 2.0 * D / (K * phi);
            double R = hypot(D / K, phi / w);
            ss_solver s;
            ss_segment seg[8];
            int steady, n = run(&sys, &PAPER_START, &s, seg, 5, &steady, what);
            CHECK(n == 5 && !steady, "%s: %d phases, steady %d", what, n, steady);
            if (n < 5)
                continue;
            CHECK(seg[0].phase == SS_PHASE_SLIP_FORWARD && seg[1].phase == SS_PHASE_STICK &&
                      seg[2].phase == SS_PHASE_SLIP_FORWARD && seg[3].phase == SS_PHASE_STICK,
                  "%s: slip, stick, slip, stick; got %d %d %d %d", what, seg[0].phase, seg[1].phase, seg[2].phase,
                  seg[3].phase);
            CHECK_REL(seg[0].t1, ts, 1e-12, "(a) slip time 2(pi - atan(Delta w/(K phi)))/w");
            CHECK_CLOSE(seg[0].x1, (TS - 2.0 * TK) / K, 1e-12 * (R + TS / K), "(a) x at slip end (T_S - 2T_K)/K");
            CHECK_REL(seg[1].t1 - seg[1].t0, tk, 1e-9, "(a) stick time 2 Delta/(K phi)");
            CHECK_CLOSE(seg[1].x1, -TS / K, 1e-13 * TS / K, "(a) breakaway angle -T_S/K");
            /* periodic: the second cycle repeats the first */
            CHECK_REL(seg[2].t0, ts + tk, 1e-12, "(a) period");
            CHECK_REL(seg[3].t0 - seg[2].t0, ts, 1e-12, "(a) second slip time");
            CHECK_REL(seg[4].t0 - seg[3].t0, tk, 1e-9, "(a) second stick time");
            /* sampled slip against the hand solution */
            for (int k = 1; k < 8; k++) {
                double t = ts * k / 8.0;
                ss_sample o;
                ss_segment_sample(&s, &seg[0], t, &o);
                double y = (-D / K) * cos(w * t) - (phi / w) * sin(w * t);
                double v = phi * (1.0 - cos(w * t)) + (D * w / K) * sin(w * t);
                CHECK_CLOSE(o.theta_rel, y - TK / K, 1e-12 * (R + TS / K), "(a) x(t) in slip");
                CHECK_CLOSE(o.bit_speed, v, 1e-12 * (phi + w * R), "(a) v(t) in slip");
            }
            ss_cycle cy;
            ss_error err;
            int st = ss_cycle_analyse(&sys, 0, &cy, &err);
            CHECK(st == SS_OK && cy.stick_slip == 1, "%s: cycle %d stick_slip %d", what, st, cy.stick_slip);
            CHECK_REL(cy.slip_time, ts, 1e-12, "(a) cycle slip time");
            CHECK_REL(cy.stick_time, tk, 1e-9, "(a) cycle stick time");
            CHECK_REL(cy.period, ts + tk, 1e-12, "(a) cycle period");
            CHECK_REL(cy.peak_bit_speed, phi + hypot(phi, D * w / K), 1e-12, "(a) peak bit speed");
            CHECK_CLOSE(cy.theta_min, -TK / K - R, 1e-12 * (R + TS / K), "(a) theta_min -T_K/K - R");
            CHECK_CLOSE(cy.theta_max, -TK / K + R, 1e-12 * (R + TS / K), "(a) theta_max -T_K/K + R");
            /* c = 0: the drive torque is -K x for every model */
            CHECK_CLOSE(cy.torque_min, TK - K * R, 1e-12 * (K * R + TS), "(a) torque_min");
            CHECK_CLOSE(cy.torque_max, TK + K * R, 1e-12 * (K * R + TS), "(a) torque_max");
            CHECK(cy.backward_slips == 0 && cy.phases == 2, "%s: %d backward slips, %d phases", what,
                  cy.backward_slips, cy.phases);
            double dc = -1.0;
            st = ss_critical_torque_difference(&sys, &dc, &err);
            CHECK(st == SS_OK && dc == 0.0, "%s: critical difference %g, want 0", what, dc);
        }
    }

    /* T_K = 0: the rest point after the slip has H = 2 T_K - T_S = -T_S
     * exactly, on the static limit: the rule (|H| <= T_S) holds the bit
     * there, for the same stick time 2 T_S/(K phi). */
    static const double T0K[][4] = {
        /* J, K, phi, T_S */
        {1.0, 1.0, 1.0, 1.0},
        {124.7, 335.6, 10.472, 9216.0},
        {315.9005416303055, 736.79570777173217, 0.1275199996617421, 1.736126024460305},
        /* sets where rounding puts H a few ulps below -T_S */
        {154.81413849661303, 359.74814612245967, 19.455004478022616, 2694.2445254960612},
        {10.931402891185231, 69.75138295766223, 4.6042529891999964, 247.69023647711518},
        {4.2278717475611982, 50.355000375298722, 18.156933120838531, 8.4896732275794253},
    };
    for (size_t i = 0; i < sizeof T0K / sizeof T0K[0]; i++) {
        double J = T0K[i][0], K = T0K[i][1], phi = T0K[i][2], TS = T0K[i][3], w = sqrt(K / J);
        ss_system sys = make_system(J, K, 0.0, phi, 0.0, TS, &ss_damping_paper);
        ss_solver s;
        ss_segment seg[6];
        char what[64];
        snprintf(what, sizeof what, "(a) T_K = 0, set %zu", i);
        int steady, n = run(&sys, &PAPER_START, &s, seg, 5, &steady, what);
        if (n < 5)
            continue;
        double ts = 2.0 * (PI - atan(TS * w / (K * phi))) / w, tk = 2.0 * TS / (K * phi);
        CHECK_REL(seg[0].t1, ts, 1e-12, "(a) T_K = 0: slip time");
        for (int k = 1; k < 5; k += 2) {
            CHECK(seg[k].phase == SS_PHASE_STICK,
                  "%s: phase %d: the bit comes to rest at H = 2 T_K - T_S = -T_S exactly and must stick; got %s "
                  "(H + T_S = %.3g)",
                  what, k, ss_phase_name(seg[k].phase), ss_system_hold_torque(&sys, seg[k - 1].x1) + TS);
            if (seg[k].phase != SS_PHASE_STICK)
                break;
            CHECK_REL(seg[k].t1 - seg[k].t0, tk, 1e-9, "(a) T_K = 0: stick time 2 T_S/(K phi)");
        }
    }

    /* No friction at all (T_S = T_K = 0): from x = 0 at rest the bit
     * oscillates freely, x = -(phi/w) sin(wt), v = phi (1 - cos wt): it
     * touches v = 0 at t = 2 pi k / w with H = 0 = T_S, and holds for zero
     * time, so the motion just goes on. */
    {
        ss_system sys = make_system(1.0, 1.0, 0.0, 1.0, 0.0, 0.0, &ss_damping_paper);
        ss_solver s;
        ss_segment seg[8];
        int steady, n = run(&sys, &PAPER_START, &s, seg, 6, &steady, "(a) frictionless");
        double t_end = n > 0 ? (steady ? 5.0 * PI : seg[n - 1].t1) : 0.0;
        CHECK(n == 6 || steady, "(a) frictionless: %d phases", n);
        CHECK(t_end >= 4.0 * PI - 1e-9, "(a) frictionless: solved only to t = %g, want beyond 4 pi", t_end);
        for (int i = 0; i < n; i++) {
            double a = seg[i].t0, b = isinf(seg[i].t1) ? a + 2.0 * PI : seg[i].t1;
            for (int k = 1; k < 4; k++) {
                double t = a + (b - a) * k / 4.0;
                ss_sample o;
                ss_segment_sample(&s, &seg[i], t, &o);
                CHECK_CLOSE(o.theta_rel, -sin(t), 1e-12, "(a) frictionless x(t) = -(phi/w) sin wt");
                CHECK_CLOSE(o.bit_speed, 1.0 - cos(t), 1e-12, "(a) frictionless v(t) = phi (1 - cos wt)");
            }
        }
    }
}

/* ---- (b) T_S = T_K ------------------------------------------------------ */

static void test_no_difference(void)
{
    /* (J, K, xi); J = 4, K = 9 gives c = 12, sigma = omega = 1.5 exactly */
    static const double P[][3] = {
        {124.7, 335.6, 0.001}, {124.7, 335.6, 0.1}, {1.0, 2.0, 0.5}, {0.3, 70.0, 0.9},
        {5.0, 0.2, 0.999},     {4.0, 9.0, 1.0},     {2.0, 3.0, 1.5}, {10.0, 1000.0, 5.0},
    };
    static const double TK[] = {0.0, 1.0, 5760.0};
    for (size_t i = 0; i < sizeof P / sizeof P[0]; i++)
        for (size_t j = 0; j < 3; j++)
            for (int mi = 0; mi < 3; mi++) {
                char what[80];
                snprintf(what, sizeof what, "(b) xi %g T_K %g %s", P[i][2], TK[j], MODELS[mi]->name);
                double phi = 3.7;
                ss_system sys = make_system(P[i][0], P[i][1], P[i][2], phi, TK[j], 0.0, MODELS[mi]);
                double want = -(TK[j] + MODELS[mi]->slip_offset * sys.damping * phi) / sys.stiffness;
                ss_cycle cy;
                ss_error err;
                int st = ss_cycle_analyse(&sys, 0, &cy, &err);
                CHECK(st == SS_OK && cy.stick_slip == 0, "%s: status %d (%s), stick_slip %d", what, st,
                      st ? err.message : "", cy.stick_slip);
                if (st)
                    continue;
                CHECK_CLOSE(cy.steady_twist, want, 1e-14 * (fabs(want) + 1.0), "(b) steady twist -(T_K + b)/K");
                CHECK(isnan(cy.period) && isnan(cy.slip_time), "%s: period %g", what, cy.period);
                CHECK(cy.backward_slips == 0 && cy.phases == 1, "%s: %d phases", what, cy.phases);
                double tr = ss_breakaway_trough(&sys, 0.0);
                CHECK(tr > 0.0, "%s: trough %g must be > 0", what, tr);
                /* the trough: the first extremum of z = v - phi after its
                 * maximum has |z| = phi e^{-sigma t} (underdamped only) */
                ss_solver s;
                ss_segment seg[2];
                int steady, n = run(&sys, &PAPER_START, &s, seg, 2, &steady, what);
                CHECK(n == 1 && steady && isinf(seg[0].t1), "%s: %d phases, steady %d", what, n, steady);
                if (n == 1) {
                    /* e^-40 of the slowest decay rate later */
                    double wn = sqrt(P[i][1] / P[i][0]), xi = P[i][2];
                    double rate = xi < 1.0 ? xi * wn : wn * (xi - sqrt(xi * xi - 1.0));
                    ss_sample o;
                    ss_segment_sample(&s, &seg[0], 40.0 / rate, &o);
                    CHECK_CLOSE(o.theta_rel, want, 1e-9 * (fabs(want) + phi), "(b) settles at the equilibrium");
                }
            }
}

/* ---- (c) xi >= 1 -------------------------------------------------------- */

static void check_never_sticks(ss_system sys, const char *what)
{
    ss_error err;
    double dc = 0.0;
    int st = ss_critical_torque_difference(&sys, &dc, &err);
    CHECK(st == SS_OK && isinf(dc) && dc > 0.0, "%s: critical difference %g (status %d)", what, dc, st);
    ss_cycle cy;
    st = ss_cycle_analyse(&sys, 0, &cy, &err);
    CHECK(st == SS_OK && cy.stick_slip == 0, "%s: cycle status %d (%s), stick_slip %d", what, st,
          st ? err.message : "", cy.stick_slip);
    if (st)
        return; /* the solver fails the same way below */
    ss_solver s;
    ss_segment seg[3];
    int steady, n = run(&sys, &PAPER_START, &s, seg, 3, &steady, what);
    CHECK(n == 1 && steady, "%s: paper start: %d phases, steady %d", what, n, steady);
    if (n == 1) {
        /* v > 0 for t > 0 (sampled) */
        double wn = sqrt(sys.stiffness / sys.inertia), vmin = INFINITY;
        for (int k = 1; k <= 400; k++) {
            ss_sample o;
            ss_segment_sample(&s, &seg[0], 0.25 * k / wn, &o);
            vmin = fmin(vmin, o.bit_speed);
        }
        CHECK(vmin > 0.0, "%s: bit speed reaches %g", what, vmin);
    }
    /* from rest: stick (when a <= T_S), breakaway, then slip for ever */
    ss_start rest = {SS_START_REST, 0.0, 0.0};
    n = run(&sys, &rest, &s, seg, 3, &steady, what);
    CHECK(steady && n >= 1 && seg[n - 1].phase == SS_PHASE_SLIP_FORWARD && n <= 2,
          "%s: rest start: %d phases, steady %d", what, n, steady);
}

static void test_overdamped(void)
{
    static const double XI[] = {1.0, 1.0 + 1e-12, 1.01, 1.5, 2.0, 5.0};
    static const double D[] = {0.0, 0.1, 1.0, 10.0, 1e3};
    for (size_t i = 0; i < sizeof XI / sizeof XI[0]; i++)
        for (size_t j = 0; j < sizeof D / sizeof D[0]; j++)
            for (int mi = 0; mi < 3; mi++)
                for (int tk = 0; tk < 2; tk++) {
                    char what[96];
                    snprintf(what, sizeof what, "(c) xi %.13g Delta %g T0, T_K %d T0, %s", XI[i], D[j], tk,
                             MODELS[mi]->name);
                    /* J = 4, K = 9: omega = 1.5 and, for xi = 1, c = 12 and
                     * sigma = 1.5 exactly (the library's critical regime) */
                    double J = 4.0, K = 9.0, phi = 2.0, T0 = K * phi / sqrt(K / J);
                    ss_system sys = make_system(J, K, XI[i], phi, tk * T0, D[j] * T0, MODELS[mi]);
                    check_never_sticks(sys, what);
                }
    /* xi = 1 as the formula c = 2 sqrt(K J) gives it in floating point: for
     * J = 3, K = 2 (and J = 6, K = 1) omega^2 - sigma^2 rounds to ~1e-16 > 0,
     * so the library sees a barely underdamped oscillator with a period of
     * ~1e8 s. The motion must still never stick again. */
    static const double JK[][2] = {{3.0, 2.0}, {6.0, 1.0}, {80.1154806070181, 1.1908000780681136}};
    for (size_t i = 0; i < sizeof JK / sizeof JK[0]; i++)
        for (size_t j = 0; j < sizeof D / sizeof D[0]; j++)
            for (int mi = 0; mi < 3; mi++) {
                char what[96];
                double J = JK[i][0], K = JK[i][1], phi = 1.0, T0 = K * phi / sqrt(K / J);
                snprintf(what, sizeof what, "(c) J %g K %g c = 2 sqrt(KJ), Delta %g T0, %s", J, K, D[j],
                         MODELS[mi]->name);
                ss_system sys = make_system(J, K, 1.0, phi, 0.4 * T0, D[j] * T0, MODELS[mi]);
                sys.damping = 2.0 * sqrt(K * J);
                check_never_sticks(sys, what);
            }
}

/* ---- (d) stick phases --------------------------------------------------- */

static void test_stick(void)
{
    for (int mi = 0; mi < 3; mi++) {
        const ss_damping_model *m = MODELS[mi];
        double J = 124.7, K = 335.6, phi = 10.472, TK = 5760.0, TS = 1.6 * TK;
        ss_system sys = make_system(J, K, 0.1, phi, TK, TS - TK, m);
        double a = m->hold_offset * sys.damping * phi;
        char what[64];
        snprintf(what, sizeof what, "(d) %s", m->name);
        /* from rest at x = 0: H = a, stick for (T_S - a)/(K phi) */
        ss_start rest = {SS_START_REST, 0.0, 0.0};
        ss_solver s;
        ss_segment seg[3];
        int steady, n = run(&sys, &rest, &s, seg, 2, &steady, what);
        CHECK(n == 2 && seg[0].phase == SS_PHASE_STICK && seg[1].phase == SS_PHASE_SLIP_FORWARD,
              "%s: rest start gives stick then slip", what);
        if (n == 2) {
            double tstick = (TS - a) / (K * phi);
            CHECK_CLOSE(seg[0].t0, 0.0, 0.0, "(d) stick from t = 0");
            CHECK_REL(seg[0].t1, tstick, 1e-14, "(d) rest start: stick time (T_S - a)/(K phi)");
            CHECK_REL(seg[0].x1, (a - TS) / K, 1e-14, "(d) breakaway angle (a - T_S)/K");
            CHECK_REL(seg[1].t0, tstick, 1e-14, "(d) the slip starts at the breakaway");
            CHECK_CLOSE(seg[1].x0, (a - TS) / K, 1e-14 * TS / K, "(d) slip starts at (a - T_S)/K");
            CHECK_CLOSE(seg[1].xdot0, -phi, 0.0, "(d) slip starts with x' = -phi (v = 0)");
            for (int k = 0; k <= 4; k++) {
                double t = tstick * k / 4.0;
                ss_sample o;
                ss_segment_sample(&s, &seg[0], t, &o);
                CHECK_CLOSE(o.theta_rel, -phi * t, 1e-13 * TS / K, "(d) stuck: x = -phi t");
                CHECK_CLOSE(o.bit_speed, 0.0, 0.0, "(d) stuck: v = 0");
                CHECK_CLOSE(o.friction_torque, a + K * phi * t, 1e-13 * TS, "(d) stuck: H = a + K phi t");
            }
        }
        /* at rest at a given angle: H0 = -K x0 + a, stick (T_S - H0)/(K phi) */
        static const double H0s[] = {0.9, 0.0, -0.5, -1.0};
        for (size_t i = 0; i < sizeof H0s / sizeof H0s[0]; i++) {
            double H0 = H0s[i] * TS, x0 = (a - H0) / K;
            ss_start at = {SS_START_STATE, x0, 0.0};
            n = run(&sys, &at, &s, seg, 2, &steady, what);
            CHECK(n == 2 && seg[0].phase == SS_PHASE_STICK, "%s: H0 = %g T_S: stick first", what, H0s[i]);
            if (n == 2)
                CHECK_REL(seg[0].t1, (TS + K * x0 - a) / (K * phi), 1e-12, "(d) stick time (T_S - H0)/(K phi)");
        }
        /* H0 just beyond -T_S: backward slip, except (paper model) where the
         * backward acceleration -K x + c phi - b + T_K would be >= 0 */
        double x0 = (a + TS * (1.0 + 1e-3)) / K;
        ss_start beyond = {SS_START_STATE, x0, 0.0};
        n = run(&sys, &beyond, &s, seg, 2, &steady, what);
        double acc = -K * x0 + sys.damping * phi - m->slip_offset * sys.damping * phi + TK;
        int want = acc < 0.0 ? SS_PHASE_SLIP_BACKWARD : SS_PHASE_STICK;
        CHECK(n >= 1 && seg[0].phase == want, "%s: H0 = -1.001 T_S (acc %g): got %s, want %s", what, acc,
              n >= 1 ? ss_phase_name(seg[0].phase) : "-", ss_phase_name(want));
        if (n >= 1 && want == SS_PHASE_STICK)
            CHECK_REL(seg[0].t1, (TS + K * x0 - a) / (K * phi), 1e-12, "(d) held backward breakaway: stick time");
    }
    /* Kelvin-Voigt with c phi > T_S: the damper torque alone breaks the bit
     * away at t = 0 */
    ss_system kv = make_system(1.0, 1.0, 0.5, 3.0, 1.0, 1.0, &ss_damping_kelvin_voigt); /* c phi = 3 > T_S = 2 */
    ss_start rest = {SS_START_REST, 0.0, 0.0};
    ss_solver s;
    ss_segment seg[2];
    int steady, n = run(&kv, &rest, &s, seg, 1, &steady, "(d) KV c phi > T_S");
    CHECK(n == 1 && seg[0].phase == SS_PHASE_SLIP_FORWARD && seg[0].t0 == 0.0 && seg[0].x0 == 0.0,
          "(d) KV c phi > T_S: immediate forward slip from rest");
}

/* ---- (e) Eq. 14 --------------------------------------------------------- */

static void test_slip_form(void)
{
    static const double XI[] = {0.0, 0.05, 0.1, 0.5, 0.9};
    static const double P[][5] = {
        /* J, K, phi, T_K, Delta */
        {124.7, 335.6, 10.472, 5760.0, 0.35 * 5760.0},
        {2.0, 50.0, 0.3, 1.0, 4.0},
        {0.05, 7.0, 25.0, 0.0, 0.5},
    };
    for (size_t i = 0; i < sizeof P / sizeof P[0]; i++)
        for (size_t j = 0; j < sizeof XI / sizeof XI[0]; j++)
            for (int mi = 0; mi < 3; mi++) {
                const ss_damping_model *m = MODELS[mi];
                char what[64];
                snprintf(what, sizeof what, "(e) set %zu xi %g %s", i, XI[j], m->name);
                double J = P[i][0], K = P[i][1], phi = P[i][2], TK = P[i][3];
                ss_system sys = make_system(J, K, XI[j], phi, TK, P[i][4], m);
                double c = sys.damping, TS = sys.static_torque;
                double wn = sqrt(K / J), sigma = c / (2.0 * J), wd = wn * sqrt(1.0 - XI[j] * XI[j]);
                double off = -(TK + m->slip_offset * c * phi) / K;
                double y0 = (m->hold_offset * c * phi - TS) / K - off;
                double As = -y0, Ac = (phi - sigma * y0) / wd;
                double A = hypot(As, Ac), psi = atan2(As, Ac);
                ss_slip_form f;
                ss_error err;
                int st = ss_system_slip_form(&sys, &f, &err);
                CHECK(st == SS_OK, "%s: %s", what, err.message);
                CHECK_REL(f.amplitude, A, 1e-13, "(e) amplitude A");
                CHECK_CLOSE(remainder(f.phase - psi, 2.0 * PI), 0.0, 1e-13, "(e) phase psi");
                CHECK_REL(f.decay, XI[j] * wn, 1e-13, "(e) decay sigma = xi omega_n");
                CHECK_REL(f.frequency, wd, 1e-13, "(e) frequency omega_d");
                CHECK_REL(f.offset, off, 1e-14, "(e) offset -(T_K + b)/K");
                ss_solver s;
                ss_segment seg[2];
                int steady, n = run(&sys, &PAPER_START, &s, seg, 1, &steady, what);
                if (n < 1)
                    continue;
                double tend = isinf(seg[0].t1) ? 2.0 * PI / wd : seg[0].t1;
                for (int k = 0; k <= 8; k++) {
                    double t = tend * k / 8.0;
                    double e = exp(-sigma * t), ph = wd * t + psi;
                    double x = -A * e * sin(ph) + off;
                    double xd = -A * e * (wd * cos(ph) - sigma * sin(ph));
                    ss_sample o;
                    ss_segment_sample(&s, &seg[0], t, &o);
                    CHECK_CLOSE(o.theta_rel, x, 1e-12 * (A + fabs(off)), "(e) x(t) from Eq. 14");
                    CHECK_CLOSE(o.omega_rel, xd, 1e-12 * (A * wn + phi), "(e) x'(t) from Eq. 14");
                }
            }
    ss_system over = make_system(1.0, 1.0, 1.0, 1.0, 1.0, 1.0, NULL);
    ss_slip_form f;
    ss_error err;
    CHECK(ss_system_slip_form(&over, &f, &err) == SS_ERR_INPUT, "(e) no slip form for xi = 1");
}

/* ---- (f) equivalences --------------------------------------------------- */

/* Two runs agree in phases and times; x_b = x_a + shift. */
static void compare_runs(const ss_system *sa, const ss_start *st_a, const ss_system *sb, const ss_start *st_b,
                         double shift, int phases, const char *what)
{
    ss_solver A, B;
    ss_segment ga[MAXSEG], gb[MAXSEG];
    int sta, stb;
    int na = run(sa, st_a, &A, ga, phases, &sta, what), nb = run(sb, st_b, &B, gb, phases, &stb, what);
    CHECK(na == nb && sta == stb, "%s: %d and %d phases", what, na, nb);
    double wn = sqrt(sa->stiffness / sa->inertia);
    double X = sa->table_speed / wn + (sa->static_torque + sa->kinetic_torque + sa->damping * sa->table_speed) /
                                          sa->stiffness + fabs(st_a->theta_rel);
    for (int i = 0; i < na && i < nb; i++) {
        CHECK(ga[i].phase == gb[i].phase, "%s: phase %d: %s vs %s", what, i, ss_phase_name(ga[i].phase),
              ss_phase_name(gb[i].phase));
        CHECK_CLOSE(gb[i].t0, ga[i].t0, 1e-12 * (fabs(ga[i].t0) + 1.0 / wn), "(f) phase start");
        CHECK_CLOSE(gb[i].x0, ga[i].x0 + shift, 1e-12 * X, "(f) x at phase start");
        CHECK_CLOSE(gb[i].xdot0, ga[i].xdot0, 1e-12 * X * wn, "(f) x' at phase start");
        if (isinf(ga[i].t1) || isinf(gb[i].t1)) {
            CHECK(isinf(ga[i].t1) && isinf(gb[i].t1), "%s: one slides for ever", what);
            continue;
        }
        for (int k = 1; k < 4; k++) {
            double t = ga[i].t0 + (ga[i].t1 - ga[i].t0) * k / 4.0;
            ss_sample oa, ob;
            ss_segment_sample(&A, &ga[i], t, &oa);
            ss_segment_sample(&B, &gb[i], fmin(fmax(t, gb[i].t0), gb[i].t1), &ob);
            CHECK_CLOSE(ob.theta_rel, oa.theta_rel + shift, 1e-11 * X, "(f) sampled x");
            CHECK_CLOSE(ob.omega_rel, oa.omega_rel, 1e-11 * X * wn, "(f) sampled x'");
        }
    }
}

static int count_backward(const ss_system *sys, const ss_start *st, int phases)
{
    ss_solver s;
    ss_segment g[MAXSEG];
    int steady, n = run(sys, st, &s, g, phases, &steady, "count"), k = 0;
    for (int i = 0; i < n; i++)
        k += g[i].phase == SS_PHASE_SLIP_BACKWARD;
    return k;
}

static void test_equivalences(void)
{
    static const double P[][6] = {
        /* J, K, xi, phi, T_K, Delta */
        {124.7, 335.6, 0.1, 10.472, 5760.0, 0.35 * 5760.0},
        {124.7, 335.6, 0.1, 10.472, 5760.0, 0.2 * 5760.0},
        {1.0, 4.0, 0.02, 1.0, 0.0, 0.3},
        {0.5, 20.0, 0.4, 6.0, 3.0, 30.0},
        {3.0, 1.0, 0.7, 0.2, 0.5, 2.0},
    };
    int backward_vk = 0, backward_deep = 0, band = 0;
    for (size_t i = 0; i < sizeof P / sizeof P[0]; i++) {
        double J = P[i][0], K = P[i][1], xi = P[i][2], phi = P[i][3], TK = P[i][4], D = P[i][5];
        ss_system vb = make_system(J, K, xi, phi, TK, D, &ss_damping_viscous_bit);
        ss_system kv = make_system(J, K, xi, phi, TK, D, &ss_damping_kelvin_voigt);
        double c = vb.damping, cphi = c * phi, shift = cphi / K;
        char what[96];
        /* viscous-bit and Kelvin-Voigt: same motion, x_kv = x_vb + c phi/K */
        snprintf(what, sizeof what, "(f) set %zu viscous-bit vs kelvin-voigt, paper start", i);
        compare_runs(&vb, &PAPER_START, &kv, &PAPER_START, shift, 12, what);
        ss_start rest = {SS_START_REST, 0.0, 0.0}, rest_kv = {SS_START_STATE, shift, 0.0};
        snprintf(what, sizeof what, "(f) set %zu viscous-bit vs kelvin-voigt, rest", i);
        compare_runs(&vb, &rest, &kv, &rest_kv, shift, 12, what);
        for (int k = 0; k < 3; k++) {
            /* large positive twists with small bit speeds: backward slips */
            double x0 = (vb.static_torque + (1.0 + 2.0 * k) * K * phi / sqrt(K / J)) / K;
            double v0 = (k - 1) * 0.2 * phi;
            ss_start sa = {SS_START_STATE, x0, v0}, sb = {SS_START_STATE, x0 + shift, v0};
            snprintf(what, sizeof what, "(f) set %zu viscous-bit vs kelvin-voigt, state %d", i, k);
            compare_runs(&vb, &sa, &kv, &sb, shift, 12, what);
            backward_vk += count_backward(&vb, &sa, 12);
        }
        ss_cycle ca, cb;
        ss_error err;
        CHECK(ss_cycle_analyse(&vb, 0, &ca, &err) == SS_OK && ss_cycle_analyse(&kv, 0, &cb, &err) == SS_OK,
              "(f) cycles");
        CHECK(ca.stick_slip == cb.stick_slip, "(f) set %zu: stick-slip %d vs %d", i, ca.stick_slip, cb.stick_slip);
        if (ca.stick_slip && cb.stick_slip) {
            CHECK_REL(cb.slip_time, ca.slip_time, 1e-12, "(f) vb/kv slip time");
            CHECK_REL(cb.stick_time, ca.stick_time, 1e-12, "(f) vb/kv stick time");
            CHECK_REL(cb.period, ca.period, 1e-12, "(f) vb/kv period");
        } else {
            CHECK_CLOSE(cb.steady_twist, ca.steady_twist + shift, 1e-12 * fabs(ca.steady_twist),
                        "(f) vb/kv steady twist");
        }
        CHECK_CLOSE(cb.theta_min, ca.theta_min + shift, 1e-12 * fabs(ca.theta_min), "(f) vb/kv theta_min");
        CHECK_CLOSE(cb.theta_max, ca.theta_max + shift, 1e-12 * fabs(ca.theta_max) + 1e-12, "(f) vb/kv theta_max");
        double dca, dcb;
        CHECK(ss_critical_torque_difference(&vb, &dca, &err) == SS_OK &&
                  ss_critical_torque_difference(&kv, &dcb, &err) == SS_OK,
              "(f) critical");
        CHECK_REL(dcb, dca, 1e-12, "(f) vb/kv critical difference");

        /* paper model with T_S vs Kelvin-Voigt (and viscous-bit) with
         * T_S' = T_S + c phi */
        ss_system pa = make_system(J, K, xi, phi, TK, D, &ss_damping_paper);
        ss_system kv2 = make_system(J, K, xi, phi, TK, D + cphi, &ss_damping_kelvin_voigt);
        ss_system vb2 = make_system(J, K, xi, phi, TK, D + cphi, &ss_damping_viscous_bit);
        snprintf(what, sizeof what, "(f) set %zu paper T_S vs kelvin-voigt T_S + c phi", i);
        compare_runs(&pa, &PAPER_START, &kv2, &PAPER_START, 0.0, 12, what);
        snprintf(what, sizeof what, "(f) set %zu paper T_S vs viscous-bit T_S + c phi", i);
        compare_runs(&pa, &PAPER_START, &vb2, &PAPER_START, -shift, 12, what);
        CHECK(count_backward(&pa, &PAPER_START, 12) == 0, "(f) set %zu: no backward slip from the paper start", i);
        double dcp, dck;
        CHECK(ss_critical_torque_difference(&pa, &dcp, &err) == SS_OK &&
                  ss_critical_torque_difference(&kv2, &dck, &err) == SS_OK,
              "(f) critical");
        CHECK_REL(dck, dcp + cphi, 1e-9, "(f) critical: kelvin-voigt = paper + c phi");
        ss_cycle cp, ck;
        CHECK(ss_cycle_analyse(&pa, 0, &cp, &err) == SS_OK && ss_cycle_analyse(&kv2, 0, &ck, &err) == SS_OK,
              "(f) cycles");
        CHECK(cp.stick_slip == ck.stick_slip, "(f) set %zu: paper/kv' stick-slip %d vs %d", i, cp.stick_slip,
              ck.stick_slip);
        if (cp.stick_slip && ck.stick_slip) {
            CHECK_REL(ck.slip_time, cp.slip_time, 1e-12, "(f) paper/kv' slip time");
            CHECK_REL(ck.stick_time, cp.stick_time, 1e-12, "(f) paper/kv' stick time");
            CHECK_REL(ck.period, cp.period, 1e-12, "(f) paper/kv' period");
        }
        /* at rest deep below -T_S - 2 c phi: both slip backwards, and then
         * agree (after a backward slip both stick) */
        double xdeep = (TK + D + 2.0 * cphi + 0.5 * K * phi / sqrt(K / J)) / K;
        ss_start deep = {SS_START_STATE, xdeep, 0.0};
        snprintf(what, sizeof what, "(f) set %zu paper vs kv', deep backward start", i);
        compare_runs(&pa, &deep, &kv2, &deep, 0.0, 12, what);
        backward_deep += count_backward(&pa, &deep, 12) > 0;
        /* at rest inside the band: paper slips backwards, kv' sticks */
        if (c > 0.0) {
            double hb = fmin(-(TK + D), -TK - cphi), lo = -(TK + D) - 2.0 * cphi;
            double H = lo + 0.5 * (hb - lo), xb = -H / K;
            ss_start in_band = {SS_START_STATE, xb, 0.0};
            ss_solver s;
            ss_segment g[2];
            int steady;
            int n1 = run(&pa, &in_band, &s, g, 1, &steady, what);
            int p1 = n1 == 1 ? g[0].phase : 99;
            int n2 = run(&kv2, &in_band, &s, g, 1, &steady, what);
            int p2 = n2 == 1 ? g[0].phase : 99;
            CHECK(p1 == SS_PHASE_SLIP_BACKWARD && p2 == SS_PHASE_STICK,
                  "(f) set %zu: in the band, paper %s and kv' %s (want back-slip, stick)", i, ss_phase_name(p1),
                  ss_phase_name(p2));
            band++;
        }
    }
    CHECK(backward_vk > 0 && backward_deep > 0, "(f) backward slips compared: %d, deep starts %d", backward_vk,
          backward_deep);
    printf("(f) viscous-bit vs kelvin-voigt: %d backward slips compared; paper vs kv': %d deep backward starts, "
           "%d band starts\n",
           backward_vk, backward_deep, band);
}

/* ---- (g) energy --------------------------------------------------------- */

typedef struct energy {
    double table, friction, damper, kinetic, potential; /* work and energy changes */
} energy;

/* Simpson's rule over one phase [a, b] (N even) of the Kelvin-Voigt motion. */
static void phase_energy(const ss_solver *s, const ss_segment *seg, double a, double b, int N, energy *e)
{
    const ss_system *sys = &s->sys;
    double h = (b - a) / N, table = 0.0, fric = 0.0, damp = 0.0;
    for (int k = 0; k <= N; k++) {
        double t = (k == N) ? b : a + h * k, w = (k == 0 || k == N) ? 1.0 : (k % 2 ? 4.0 : 2.0);
        ss_sample o;
        ss_segment_sample(s, seg, t, &o);
        double tau = -sys->stiffness * o.theta_rel - sys->damping * o.omega_rel;
        CHECK_CLOSE(o.drive_torque, tau, 1e-12 * fabs(tau) + 1e-9, "(g) drive torque -K x - c x'");
        table += w * tau * sys->table_speed;
        fric += w * sys->kinetic_torque * fabs(o.bit_speed) * (seg->phase != SS_PHASE_STICK);
        damp += w * sys->damping * o.omega_rel * o.omega_rel;
    }
    e->table += table * h / 3.0;
    e->friction += fric * h / 3.0;
    e->damper += damp * h / 3.0;
}

static double state_energy(const ss_system *sys, double x, double v, double *pot)
{
    *pot = 0.5 * sys->stiffness * x * x;
    return 0.5 * sys->inertia * v * v;
}

static void test_energy(void)
{
    static const double P[][6] = {
        /* J, K, xi, phi, T_K, Delta */
        {124.7, 335.6, 0.1, 10.472, 5760.0, 0.7 * 5760.0}, /* critical (KV): 3149 N m */
        {1.0, 4.0, 0.02, 1.0, 0.5, 1.5},                  /* critical 1.06 */
        {0.5, 20.0, 0.3, 6.0, 3.0, 120.0},                /* critical 85.1 */
        {3.0, 1.0, 0.05, 0.2, 0.0, 2.0},                  /* critical 0.315 */
    };
    int cycles = 0, backward = 0;
    for (size_t i = 0; i < sizeof P / sizeof P[0]; i++) {
        ss_system sys = make_system(P[i][0], P[i][1], P[i][2], P[i][3], P[i][4], P[i][5], &ss_damping_kelvin_voigt);
        for (int start = 0; start < 2; start++) {
            /* 0: one cycle from the breakaway; 1: a start with a backward
             * slip, over its first phases (energies need not return) */
            ss_start st = PAPER_START;
            if (start == 1) {
                st.kind = SS_START_STATE;
                st.theta_rel = (sys.static_torque + sys.damping * sys.table_speed +
                                3.0 * sys.stiffness * sys.table_speed / sqrt(sys.stiffness / sys.inertia)) /
                               sys.stiffness;
                st.bit_speed = 0.1 * sys.table_speed;
            }
            ss_solver s;
            ss_segment g[8];
            int steady, n = run(&sys, &st, &s, g, start == 0 ? 2 : 4, &steady, "(g)");
            if (n < 2)
                continue;
            if (start == 0)
                CHECK(g[0].phase == SS_PHASE_SLIP_FORWARD && g[1].phase == SS_PHASE_STICK && !steady,
                      "(g) set %zu: a stick-slip cycle", i);
            energy e = {0, 0, 0, 0, 0};
            double t_end = 0.0;
            for (int k = 0; k < n; k++) {
                double b = isinf(g[k].t1) ? g[k].t0 + 20.0 / sqrt(sys.stiffness / sys.inertia) : g[k].t1;
                phase_energy(&s, &g[k], g[k].t0, b, 4000, &e);
                backward += g[k].phase == SS_PHASE_SLIP_BACKWARD;
                if (g[k].phase != SS_PHASE_STICK && !isinf(g[k].t1)) {
                    /* friction work = T_K |bit rotation| over the slip */
                    double rot = (g[k].x1 - g[k].x0) + sys.table_speed * (g[k].t1 - g[k].t0);
                    energy f = {0, 0, 0, 0, 0};
                    phase_energy(&s, &g[k], g[k].t0, g[k].t1, 4000, &f);
                    CHECK_REL(f.friction, sys.kinetic_torque * fabs(rot), 1e-9, "(g) T_K times the bit rotation");
                }
                t_end = b;
            }
            ss_sample a, z;
            ss_segment_sample(&s, &g[0], g[0].t0, &a);
            ss_segment_sample(&s, &g[n - 1], t_end, &z);
            double pa, pz, ka = state_energy(&sys, a.theta_rel, a.bit_speed, &pa),
                           kz = state_energy(&sys, z.theta_rel, z.bit_speed, &pz);
            e.kinetic = kz - ka;
            e.potential = pz - pa;
            double out = e.friction + e.damper + e.kinetic + e.potential;
            CHECK_REL(e.table, out, 1e-6, "(g) table work = friction + damper + energy change");
            if (start == 0) {
                CHECK_CLOSE(e.kinetic, 0.0, 1e-12 * e.table, "(g) kinetic energy returns over a cycle");
                CHECK_CLOSE(e.potential, 0.0, 1e-9 * e.table, "(g) potential energy returns over a cycle");
                CHECK_REL(e.table, e.friction + e.damper, 1e-6, "(g) cycle: table work = friction + damper");
                cycles++;
                printf("(g) set %zu cycle: table work %.10g J = friction %.10g + damper %.10g (rel. mismatch %.2g)\n",
                       i, e.table, e.friction, e.damper, fabs(e.table - e.friction - e.damper) / e.table);
            }
        }
    }
    CHECK(cycles >= 3 && backward > 0, "(g) %d cycles, %d backward slips", cycles, backward);
}

int main(void)
{
    test_undamped();
    test_no_difference();
    test_overdamped();
    test_stick();
    test_slip_form();
    test_equivalences();
    test_energy();
    return check_report("test_closed_forms");
}
