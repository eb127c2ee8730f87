/*
 * Verdicts of the lumped string (ss_chain_decide, src/chain/chain_verdict.c)
 * against what a long explicit run shows afterwards. A stick-slip verdict
 * predicts the breakaways to come: a run well past the proof must break
 * away at intervals that repeat with the reported period every k
 * breakaways, and under a speed drive the bit's mean speed over the cycle
 * must be the drive's (a periodic twist). A sliding verdict predicts no
 * stick after its proof, a stuck one no breakaway. Random chains in every
 * drive mode and both friction laws; the exact path's stick-slip verdicts
 * are also met by CVODE's (an independent integration). Undecided (a
 * budget too small) and irregular (a cycle longer than verdict k_max) are
 * produced on purpose. The CVODE path's Lyapunov certificates
 * (src/chain/chain_certify.c): its sliding and stuck verdicts are checked
 * by a run 3000 s past them; Coulomb chains forced onto CVODE get the exact
 * path's sliding/stuck verdicts; and for a few certified slides an
 * independent RK4 integration from the certified state keeps V <= rho and
 * the bit slipping. No timings.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "test_random.h"
#include "stickslip.h"
#include "chain/chain_certify.h"
#include "chain/chain_path.h"


static ss_chain *random_chain(rng *r, int mode, int coulomb)
{
    size_t n = 2 + (size_t)(u01(r) * 7.0);
    ss_chain *c = ss_chain_create(n);
    for (size_t i = 0; i < n; i++) {
        c->inertia[i] = logu(r, 0.1, 10.0);
        c->ground_damping[i] = u01(r) < 0.6 ? 0.0 : logu(r, 0.01, 1.0);
        if (i + 1 < n) {
            c->stiffness[i] = logu(r, 0.3, 30.0);
            c->damping[i] = logu(r, 0.01, 1.0);
        }
    }
    c->drive.mode = mode;
    c->drive.speed = logu(r, 0.1, 3.0);
    c->drive.torque = logu(r, 0.5, 5.0);
    c->drive.kp = logu(r, 0.1, 10.0);
    c->drive.ki = logu(r, 0.1, 10.0);
    if (mode == SS_DRIVE_TORQUE)
        c->ground_damping[0] += 0.5;
    c->friction.law = coulomb ? &ss_friction_coulomb : &ss_friction_exponential;
    c->friction.kinetic_torque = logu(r, 0.1, 2.0);
    c->friction.static_torque = c->friction.kinetic_torque * (1.0 + 1.5 * u01(r));
    c->friction.stribeck_speed = logu(r, 0.1, 3.0);
    return c;
}

/* What a long explicit run shows: breakaway times, stick entries, and the
 * smallest bit speed (times its direction) after a given time. */
#define MAX_B 4096
typedef struct record {
    double after;
    double breakaway[MAX_B];
    long nb;
    long sticks_after, breakaways_after;
    ss_chain_sample prev;
    int have;
} record;

static int rec_fn(void *user, const ss_chain_sample *s)
{
    record *r = user;
    if (r->have && s->event && r->prev.event && s->t == r->prev.t) {
        if (r->prev.phase == SS_PHASE_STICK && s->phase != SS_PHASE_STICK) {
            if (r->nb < MAX_B)
                r->breakaway[r->nb++] = s->t;
            if (s->t > r->after)
                r->breakaways_after++;
        }
        if (r->prev.phase != SS_PHASE_STICK && s->phase == SS_PHASE_STICK && s->t > r->after)
            r->sticks_after++;
    }
    r->prev = *s;
    r->have = 1;
    return 0;
}

static void explicit_run(const ss_chain *c, int method, double duration, double after, record *r)
{
    memset(r, 0, sizeof *r);
    r->after = after;
    ss_chain_options o = {method, duration, 0.01, 0, 0, 0};
    ss_error err;
    int st = ss_chain_run(c, &o, rec_fn, r, NULL, &err);
    CHECK(st == SS_OK, "explicit run: %s", err.message);
}

static long counts[5], irregular_made, cvode_certified, coulomb_met, spot_checked, settling_seen;

/* The verdict of c, checked against a long explicit run. */
/* The bit angle at the event samples of two given instants. */
typedef struct angle_probe {
    double t[2], angle[2];
} angle_probe;

static int probe_angles(void *user, const ss_chain_sample *s)
{
    angle_probe *p = user;
    for (int i = 0; i < 2; i++)
        if (s->event && s->t == p->t[i] && isnan(p->angle[i]))
            p->angle[i] = s->bit_angle;
    return 0;
}

/* Irregular on purpose: a cycle of k >= 2 breakaways (period T, proven at
 * t_proof) judged by a detector that looks only for cycles of up to k - 1
 * (verdict.k_max), with budget for all of them to be tried: breakaways keep
 * coming and none repeats (the distances between returns of its different
 * phases are of order one: nothing converges either). */
static void irregular_on_purpose(const ss_chain *c, const ss_chain_options *o, int k, double T, double t_proof)
{
    if (irregular_made >= 3 || k < 2)
        return;
    ss_chain_verdict_options shorter = {t_proof + (3.0 * k + 4.0) * T, 0.0, k - 1};
    ss_chain_verdict w;
    ss_error err;
    int st = ss_chain_decide(c, o, &shorter, &w, &err);
    CHECK(st == SS_OK && w.verdict == SS_VERDICT_IRREGULAR, "a %d-cycle with k_max %d: %s (settling k %d, bound %g)",
          k, k - 1, ss_verdict_name(w.verdict), w.settling_k, w.settling_bound);
    if (w.verdict != SS_VERDICT_IRREGULAR)
        return;
    CHECK(w.stats.stick_slip == 1 && isnan(w.stats.period) && w.stats.breakaways == 3 * (k - 1),
          "irregular: stick-slip without a period over 3 k_max intervals");
    /* The window's mean bit speed against a plain run's bit angles at the window's two
     * breakaways (the verdict accumulates it interval by interval). */
    ss_chain_options ow = *o;
    ow.duration = w.window_end + 1.0;
    angle_probe pr = {{w.window_start, w.window_end}, {NAN, NAN}};
    st = ss_chain_run(c, &ow, probe_angles, &pr, NULL, &err);
    CHECK(st == SS_OK && isfinite(pr.angle[0]) && isfinite(pr.angle[1]), "plain run: %s", err.message);
    if (st == SS_OK)
        CHECK_REL(w.stats.bit_speed_mean, (pr.angle[1] - pr.angle[0]) / (w.window_end - w.window_start), 1e-9,
                  "irregular window's mean bit speed");
    irregular_made++;
}

static void check_verdict(const ss_chain *c, int method, ss_chain_verdict *v)
{
    ss_chain_options o = {method, 1.0, 0.01, 0, 0, 0};
    ss_chain_verdict_options vo = {1500.0, 0.0, 0};
    ss_error err;
    int st = ss_chain_decide(c, &o, &vo, v, &err);
    CHECK(st == SS_OK, "decide: %s", err.message);
    if (st)
        return;
    if (method == SS_METHOD_AUTO)
        counts[v->verdict]++;
    if (getenv("VERDICT_DEBUG"))
        printf("mode %d law %s nodes %zu: %s k %d t %g nb %ld\n", c->drive.mode, c->friction.law->name, c->nodes,
               ss_verdict_name(v->verdict), v->cycle_breakaways, v->time, v->breakaways);
    record *r = malloc(sizeof *r);
    if (v->verdict == SS_VERDICT_STICK_SLIP) {
        int k = v->cycle_breakaways;
        double T = v->stats.period;
        CHECK(k >= 1 && k <= SS_VERDICT_K_MAX && T > 0.0, "k %d, period %g", k, T);
        CHECK(v->tolerance <= SS_VERDICT_TOLERANCE, "tolerance %g", v->tolerance);
        explicit_run(c, method, v->time + 4.0 * T + 1.0, v->time, r);
        /* the breakaway of the proof, then every breakaway after it */
        long i0 = -1;
        for (long i = 0; i < r->nb; i++)
            if (fabs(r->breakaway[i] - v->time) <= 1e-9 * (1.0 + v->time))
                i0 = i;
        CHECK(i0 >= k, "the proof's breakaway at %.17g not in the explicit run", v->time);
        if (i0 >= k) {
            CHECK_REL(r->breakaway[i0] - r->breakaway[i0 - k], T, 1e-9, "period over the cycle");
            long later = 0;
            for (long i = i0 + k; i < r->nb; i++, later++)
                CHECK_REL(r->breakaway[i] - r->breakaway[i - k], T, 1e-6, "period of the breakaways after the proof");
            CHECK(later >= 2 * k, "only %ld breakaways after the proof in 4 periods", later);
        }
        if (c->drive.mode == SS_DRIVE_SPEED)
            CHECK_REL(v->stats.bit_speed_mean, c->drive.speed, 1e-7, "mean bit speed over the cycle = drive speed");
        CHECK(v->stats.stick_fraction > 0.0 && v->stats.stick_fraction < 1.0, "stick fraction %g",
              v->stats.stick_fraction);
        ss_chain_verdict w;
        w.verdict = SS_VERDICT_UNDECIDED;
        irregular_on_purpose(c, &o, k, T, v->time);
        /* Undecided on purpose: a budget that ends before the first breakaway. */
        ss_chain_verdict_options tiny = {0.5 * r->breakaway[0], 0.0, 0};
        st = ss_chain_decide(c, &o, &tiny, &w, &err);
        CHECK(st == SS_OK && w.verdict == SS_VERDICT_UNDECIDED && w.time == tiny.max_duration,
              "budget %g s before the first breakaway: %s at %g", tiny.max_duration, ss_verdict_name(w.verdict), w.time);
    } else if (v->verdict == SS_VERDICT_UNDECIDED && v->settling_k > 0) {
        /* Still converging when the budget ran out: a budget longer by a few of the
         * estimated times proves the cycle it was converging to. */
        settling_seen++;
        CHECK(v->settling_contraction < 1.0 && v->settling_bound > SS_VERDICT_TOLERANCE && v->settling_more_time > 0.0,
              "settling: r %g, bound %g, more %g s", v->settling_contraction, v->settling_bound,
              v->settling_more_time);
        ss_chain_verdict_options longer = {v->time + 4.0 * v->settling_more_time + 100.0, 0.0, 0};
        ss_chain_verdict w;
        st = ss_chain_decide(c, &o, &longer, &w, &err);
        CHECK(st == SS_OK && w.verdict == SS_VERDICT_STICK_SLIP && w.cycle_breakaways > 0 &&
                  v->settling_k % w.cycle_breakaways == 0,
              "converging to a %d-cycle, estimated %g s more: with %g s, %s k %d", v->settling_k,
              v->settling_more_time, longer.max_duration, ss_verdict_name(w.verdict), w.cycle_breakaways);
        if (w.verdict == SS_VERDICT_STICK_SLIP)
            irregular_on_purpose(c, &o, w.cycle_breakaways, w.stats.period, w.time);
    } else if (v->verdict == SS_VERDICT_SLIDING || v->verdict == SS_VERDICT_STUCK) {
        int cv = v->method == SS_METHOD_CVODE;
        cvode_certified += cv;
        explicit_run(c, method, v->time + (cv ? 3000.0 : 1000.0), v->time, r);
        if (v->verdict == SS_VERDICT_SLIDING)
            CHECK(r->sticks_after == 0, "sliding from %g s, yet %ld sticks after", v->time, r->sticks_after);
        else
            CHECK(r->breakaways_after == 0, "stuck from %g s, yet %ld breakaways after", v->time,
                  r->breakaways_after);
    }
    free(r);
}

/* RK4 of the slip phase from the certified state y (200 s, step h): V stays
 * <= rho and the bit slips in the same direction throughout. */
static void spot_check(const ss_chain *c, const double *y0)
{
    size_t ns = 2 * c->nodes + 1, b = c->nodes - 1;
    double *y = malloc(5 * ns * sizeof *y), *k1 = y + ns, *k2 = k1 + ns, *k3 = k2 + ns, *tmp = k3 + ns;
    double *k4 = malloc(ns * sizeof *k4);
    ss_chain_cert *k = ss_chain_cert_create(c, 1e-10, 1e-10);
    ss_error err;
    memcpy(y, y0, ns * sizeof *y);
    int s = y[SS_CHAIN_SPEED(c, b)] > 0.0 ? 1 : -1;
    double v = 0.0, rho = 0.0, v0 = 0.0, vmax = 0.0, wmin = INFINITY;
    int have = ss_chain_cert_level(k, s, y, &v0, &rho, &err);
    CHECK(have == 1 && v0 <= rho, "certificate at the certified state: %d, V %g, rho %g", have, v0, rho);
    const double h = 1e-3;
    for (long i = 0; i < 200000 && have == 1; i++) {
#define RHS(st, out) ss_chain_derivative(c, s, ss_chain_slip_friction(c, s, (st)[SS_CHAIN_SPEED(c, b)]), (st), (out))
        RHS(y, k1);
        for (size_t j = 0; j < ns; j++)
            tmp[j] = y[j] + 0.5 * h * k1[j];
        RHS(tmp, k2);
        for (size_t j = 0; j < ns; j++)
            tmp[j] = y[j] + 0.5 * h * k2[j];
        RHS(tmp, k3);
        for (size_t j = 0; j < ns; j++)
            tmp[j] = y[j] + h * k3[j];
        RHS(tmp, k4);
#undef RHS
        for (size_t j = 0; j < ns; j++)
            y[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
        wmin = fmin(wmin, s * y[SS_CHAIN_SPEED(c, b)]);
        if (i % 10 == 9) {
            ss_chain_cert_level(k, s, y, &v, &rho, &err);
            vmax = fmax(vmax, v);
        }
    }
    CHECK(vmax <= rho && wmin > 0.0, "after the certificate: max V %g, rho %g, min s w_bit %g", vmax, rho, wmin);
    CHECK(v < v0, "V decreased over 200 s: %g -> %g", v0, v);
    if (getenv("VERDICT_DEBUG"))
        printf("spot check: V0/rho %.3g, max V/rho %.3g, end V/rho %.3g, min w_bit %.3g\n", v0 / rho, vmax / rho,
               v / rho, wmin);
    spot_checked++;
    ss_chain_cert_free(k);
    free(y);
    free(k4);
}

/* A certified slide on CVODE: its state at the certificate, spot-checked. */
static void spot_check_chain(const ss_chain *c)
{
    size_t ns = 2 * c->nodes + 1;
    double *y = malloc(ns * sizeof *y);
    ss_chain_options o = {SS_METHOD_CVODE, 1500.0, 0.01, 0, 0, 0};
    ss_chain_hooks hooks = {NULL, NULL, 1, y, NULL, NULL};
    ss_chain_summary sum;
    ss_error err;
    int st = ss_chain_run_hooked(c, &o, NULL, NULL, &hooks, &sum, &err);
    CHECK(st == SS_STEADY_SLIDING, "cvode run with certificates: %s", ss_status_name(st));
    if (st == SS_STEADY_SLIDING)
        spot_check(c, y);
    free(y);
}

static void random_chains(void)
{
    rng r = {0x9e3779b97f4a7c15ull};
    int per = UNDER_VALGRIND() ? 2 : 10;
    long cross = 0;
    for (int mode = 0; mode < 3; mode++)
        for (int law = 0; law < 2; law++)
            for (int i = 0; i < per; i++) {
                ss_chain *c = random_chain(&r, mode, law == 0);
                ss_chain_verdict v;
                check_verdict(c, SS_METHOD_AUTO, &v);
                if (law == 0 && (v.verdict == SS_VERDICT_SLIDING || v.verdict == SS_VERDICT_STUCK)) {
                    /* Coulomb on CVODE: the same verdict, by the Lyapunov certificate */
                    ss_chain_verdict w;
                    check_verdict(c, SS_METHOD_CVODE, &w);
                    CHECK(w.verdict == v.verdict, "coulomb on cvode: %s, exact: %s", ss_verdict_name(w.verdict),
                          ss_verdict_name(v.verdict));
                    coulomb_met += w.verdict == v.verdict;
                }
                if (law == 1 && v.verdict == SS_VERDICT_SLIDING && spot_checked < 6)
                    spot_check_chain(c);
                if (law == 0 && v.verdict == SS_VERDICT_STICK_SLIP && c->nodes <= 5) {
                    /* CVODE, an independent integration, finds the same cycle. */
                    ss_chain_options o = {SS_METHOD_CVODE, 1.0, 0.01, 1e-12, 1e-12, 0};
                    ss_chain_verdict_options vo = {1500.0, 1e-6, 0};
                    ss_chain_verdict w;
                    ss_error err;
                    int st = ss_chain_decide(c, &o, &vo, &w, &err);
                    CHECK(st == SS_OK, "cvode decide: %s", err.message);
                    CHECK(w.verdict == SS_VERDICT_STICK_SLIP, "cvode verdict %s", ss_verdict_name(w.verdict));
                    if (w.verdict == SS_VERDICT_STICK_SLIP) {
                        CHECK(w.cycle_breakaways == v.cycle_breakaways, "cvode k %d, exact k %d", w.cycle_breakaways,
                              v.cycle_breakaways);
                        CHECK_REL(w.stats.period, v.stats.period, 1e-5, "cvode period");
                        CHECK_REL(w.stats.stick_fraction, v.stats.stick_fraction, 1e-3, "cvode stick fraction");
                    }
                    cross++;
                }
                ss_chain_free(&c);
            }
    printf("random chains: %ld stick-slip, %ld sliding, %ld stuck, %ld irregular, %ld undecided; %ld cycles met "
           "by cvode\n",
           counts[SS_VERDICT_STICK_SLIP], counts[SS_VERDICT_SLIDING], counts[SS_VERDICT_STUCK],
           counts[SS_VERDICT_IRREGULAR], counts[SS_VERDICT_UNDECIDED], cross);
    printf("%ld irregular verdicts made on purpose (a k-cycle under k_max = k - 1); %ld undecided still converging, each "
           "proven with a longer budget\n",
           irregular_made, settling_seen);
    printf("%ld sliding/stuck verdicts certified on cvode (each checked 3000 s on); %ld coulomb verdicts met on "
           "cvode; %ld certified slides spot-checked by rk4\n",
           cvode_certified, coulomb_met, spot_checked);
    /* The coverage of the full set (under valgrind, 2 chains a mode and law meet no stuck one). */
    CHECK(UNDER_VALGRIND() ||
              (counts[SS_VERDICT_STICK_SLIP] > 0 && counts[SS_VERDICT_SLIDING] > 0 && counts[SS_VERDICT_STUCK] > 0),
          "the main verdicts met");
    CHECK(UNDER_VALGRIND() || irregular_made > 0, "an irregular verdict made");
    CHECK(UNDER_VALGRIND() || (cvode_certified > 0 && spot_checked > 0), "cvode certificates met and spot-checked");
}

int main(void)
{
    random_chains();
    return check_report("test_chain_verdict");
}
