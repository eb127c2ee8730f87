/*
 * The CVODE path of the lumped string (src/chain/chain_cvode.c) against
 * independent answers:
 *  1. a 2-node chain (drive at constant speed, one bit inertia) is the
 *     seed's pendulum: switch times, phases and grid samples of bit speed
 *     and bit torque against the exact solver (ss_trajectory_run, rest
 *     start), Kelvin-Voigt damping <-> chain damping[0], viscous bit <->
 *     ground_damping[1]; the paper's friction cases and random sets with
 *     backward slips and near-critical friction;
 *  2. the exponential law with T_S = T_K (no velocity weakening): after the
 *     first breakaway the bit never sticks again, random multi-node chains
 *     under each drive;
 *  3. grazing: T_S - T_K at (1 +- 1e-6) times the exact critical difference
 *     (ss_critical_torque_difference): sticks again above, not below;
 *  4. long chains (40 to 80 nodes, the banded Jacobian in CVODE's
 *     interleaved order) under each drive against the exact modal path
 *     (Coulomb, a breakaway at least): switch sequences, switch times and
 *     grid bit speeds;
 *  5. error paths: a CVODE failure, the event limit, the step budget and a
 *     stopping callback give their status and a one-line message, and
 *     nothing on stderr.
 * Everything at rtol = atol = 1e-10 (the defaults).
 */
#define _POSIX_C_SOURCE 200809L
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "stickslip.h"

/* Tolerances asserted at rtol = atol = 1e-10. */
static const double EVENT_TOL = 1e-7; /* switch times, relative to max(t, natural period) */
static const double STATE_TOL = 3e-7; /* grid bit speed and bit torque, relative to their largest values */
static const double PI = 3.14159265358979323846;

/* ---- fixed-seed PRNG ---------------------------------------------------- */

static uint64_t rng = 0x9E3779B97F4A7C15ULL;

static double urand(void)
{
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    return (double)(rng >> 11) * 0x1.0p-53;
}

static double uniform(double lo, double hi)
{
    return lo + (hi - lo) * urand();
}

static double loguniform(double lo, double hi)
{
    return exp(uniform(log(lo), log(hi)));
}

/* ---- recorded runs ------------------------------------------------------ */

typedef struct rec {
    double t, speed, torque, friction;
    int phase, event;
} rec;

typedef struct recs {
    rec *r;
    size_t n, cap;
    int oom;
} recs;

static int push(recs *R, rec x)
{
    if (R->n == R->cap) {
        size_t cap = R->cap ? 2 * R->cap : 256;
        rec *p = realloc(R->r, cap * sizeof *p);
        if (!p) {
            R->oom = 1;
            return 1;
        }
        R->r = p;
        R->cap = cap;
    }
    R->r[R->n++] = x;
    return 0;
}

static int on_chain(void *user, const ss_chain_sample *s)
{
    rec x = {s->t, s->bit_speed, s->bit_torque, s->friction_torque, s->phase, s->event};
    return push(user, x);
}

static int on_exact(void *user, const ss_sample *s)
{
    /* both report the resisting torque T_f (Eqs. 8-11) */
    rec x = {s->t, s->bit_speed, s->drive_torque, s->friction_torque, s->phase, 0};
    return push(user, x);
}

/* The exact run's switches: consecutive samples at one time with different
 * phases. */
static size_t exact_switches(const recs *R, double *t, int *from, int *to, size_t cap)
{
    size_t m = 0;
    for (size_t i = 0; i + 1 < R->n && m < cap; i++)
        if (R->r[i].t == R->r[i + 1].t && R->r[i].phase != R->r[i + 1].phase) {
            t[m] = R->r[i].t;
            from[m] = R->r[i].phase;
            to[m] = R->r[i + 1].phase;
            m++;
        }
    return m;
}

static ss_chain *pendulum_chain(const ss_system *sys)
{
    ss_chain *c = ss_chain_create(2);
    if (!c)
        return NULL;
    c->inertia[0] = 1.0;
    c->inertia[1] = sys->inertia;
    c->stiffness[0] = sys->stiffness;
    if (sys->model == &ss_damping_kelvin_voigt)
        c->damping[0] = sys->damping;
    else
        c->ground_damping[1] = sys->damping;
    c->drive.mode = SS_DRIVE_SPEED;
    c->drive.speed = sys->table_speed;
    c->friction.law = &ss_friction_coulomb;
    c->friction.static_torque = sys->static_torque;
    c->friction.kinetic_torque = sys->kinetic_torque;
    return c;
}

typedef struct worst {
    double event, speed, torque; /* largest scaled differences */
    long cases, switches, backward, mismatched;
} worst;

/* Runs the chain (CVODE) and the pendulum (exact) and compares. */
static void compare_pendulum(const ss_system *sys, double duration, double dt, const char *what, worst *W)
{
    ss_chain *c = pendulum_chain(sys);
    CHECK(c != NULL, "%s: no chain", what);
    if (!c)
        return;
    recs A = {0}, B = {0};
    ss_chain_options o = {SS_METHOD_CVODE, duration, dt, 0.0, 0.0, 0};
    ss_chain_summary sum;
    ss_error err;
    int st = ss_chain_run(c, &o, on_chain, &A, &sum, &err);
    CHECK(st == SS_OK && !A.oom, "%s: chain run %d: %s", what, st, st ? err.message : "");
    CHECK(sum.method == SS_METHOD_CVODE && sum.rows == (long)A.n, "%s: summary", what);
    ss_run_options ro = {{SS_START_REST, 0.0, 0.0}, duration, 0, dt, 0};
    st = ss_trajectory_run(sys, &ro, on_exact, &B, NULL, &err);
    CHECK(st == SS_OK && !B.oom, "%s: exact run %d: %s", what, st, st ? err.message : "");

    double wn = sqrt(sys->stiffness / sys->inertia), period = 2.0 * PI / wn;
    /* scales of the motion: its largest bit speed and bit torque */
    double vscale = sys->table_speed, tscale = sys->static_torque + sys->damping * sys->table_speed;
    for (size_t i = 0; i < B.n; i++) {
        vscale = fmax(vscale, fabs(B.r[i].speed));
        tscale = fmax(tscale, fabs(B.r[i].torque));
    }
    enum { CAP = 4096 };
    static double te[CAP];
    static int fe[CAP], ge[CAP];
    size_t ne = exact_switches(&B, te, fe, ge, CAP);
    /* the chain's switches, in order */
    size_t nc = 0, bad = 0;
    long breakaways = 0;
    for (size_t i = 0; i + 1 < A.n; i++) {
        if (!A.r[i].event)
            continue;
        CHECK(A.r[i + 1].event && A.r[i + 1].t == A.r[i].t && A.r[i + 1].phase != A.r[i].phase,
              "%s: switch samples come in pairs (t = %g)", what, A.r[i].t);
        if (nc < ne) {
            double d = fabs(A.r[i].t - te[nc]) / fmax(te[nc], period);
            if (A.r[i].phase != fe[nc] || A.r[i + 1].phase != ge[nc])
                bad++;
            else if (d > W->event)
                W->event = d;
            CHECK(d <= EVENT_TOL, "%s: switch %zu at t = %.12g, exact %.12g (relative %.3g)", what, nc, A.r[i].t,
                  te[nc], d);
        }
        if (A.r[i].phase == SS_PHASE_STICK)
            breakaways++;
        if (A.r[i + 1].phase == SS_PHASE_SLIP_BACKWARD)
            W->backward++;
        nc++;
        i++;
    }
    CHECK(nc == ne && bad == 0, "%s: %zu switches, exact %zu, %zu of other phases", what, nc, ne, bad);
    CHECK(sum.events == (long)nc && sum.breakaways == breakaways, "%s: summary counts %ld %ld", what, sum.events,
          sum.breakaways);
    if (nc != ne || bad)
        W->mismatched++;
    W->switches += (long)nc;
    W->cases++;
    /* grid samples: the exact sample at the same time (k dt in both) */
    size_t j = 0, grid = 0;
    for (size_t i = 0; i < A.n; i++) {
        if (A.r[i].event)
            continue;
        CHECK(i == 0 || A.r[i].t >= A.r[i - 1].t, "%s: time order at %zu", what, i);
        while (j < B.n && B.r[j].t < A.r[i].t)
            j++;
        if (j == B.n || B.r[j].t != A.r[i].t) {
            CHECK(0, "%s: no exact sample at t = %.17g", what, A.r[i].t);
            continue;
        }
        grid++;
        double ds = fabs(A.r[i].speed - B.r[j].speed) / vscale;
        double dq = fabs(A.r[i].torque - B.r[j].torque) / tscale;
        W->speed = fmax(W->speed, ds);
        W->torque = fmax(W->torque, dq);
        CHECK(ds <= STATE_TOL && dq <= STATE_TOL, "%s: t = %g: bit speed %.12g / %.12g, torque %.12g / %.12g",
              what, A.r[i].t, A.r[i].speed, B.r[j].speed, A.r[i].torque, B.r[j].torque);
        if (A.r[i].phase == SS_PHASE_STICK)
            CHECK(A.r[i].speed == 0.0, "%s: stuck bit at speed %g", what, A.r[i].speed);
    }
    size_t want = 0;
    while ((double)want * dt <= duration)
        want++;
    CHECK(grid == want, "%s: %zu grid samples, want %zu", what, grid, want);
    free(A.r);
    free(B.r);
    ss_chain_free(&c);
}

static void test_paper(worst *W)
{
    ss_config *cfg = ss_config_create();
    ss_error err;
    ss_params p;
    CHECK(cfg && ss_config_load_paper(cfg, &err) == 0 && ss_config_resolve(cfg, &p, &err) == 0, "paper case");
    if (!cfg)
        return;
    CHECK_CLOSE(p.inertia, 124.69, 0.01, "paper J");
    const ss_damping_model *models[2] = {&ss_damping_kelvin_voigt, &ss_damping_viscous_bit};
    for (size_t i = 0; i < p.n_cases; i++)
        for (int m = 0; m < 2; m++) {
            ss_system sys = ss_params_system(&p, i);
            sys.model = models[m];
            char what[64];
            snprintf(what, sizeof what, "paper case %zu %s", i + 1, models[m]->name);
            compare_pendulum(&sys, 60.0, 0.05, what, W);
        }
    ss_config_free(&cfg);
}

static void test_random(int count, worst *W)
{
    for (int k = 0; k < count; k++) {
        ss_system sys;
        sys.inertia = loguniform(1.0, 1000.0);
        double wn = loguniform(0.3, 10.0), xi = uniform(0.02, 0.8);
        sys.stiffness = sys.inertia * wn * wn;
        sys.damping = 2.0 * xi * sqrt(sys.stiffness * sys.inertia);
        sys.table_speed = loguniform(0.3, 20.0);
        sys.model = urand() < 0.5 ? &ss_damping_kelvin_voigt : &ss_damping_viscous_bit;
        double scale = sqrt(sys.stiffness * sys.inertia) * sys.table_speed;
        sys.kinetic_torque = urand() < 0.3 ? 0.0 : loguniform(0.01, 10.0) * scale;
        double crit = NAN;
        ss_error err;
        int near = k % 4 == 3;
        if (near && ss_critical_torque_difference(&sys, &crit, &err) == 0 && isfinite(crit))
            sys.static_torque = sys.kinetic_torque + crit * (urand() < 0.5 ? 1.0 - 1e-4 : 1.0 + 1e-4);
        else
            sys.static_torque = sys.kinetic_torque + loguniform(0.05, 20.0) * scale;
        char what[256];
        snprintf(what, sizeof what, "random %d (J %.4g K %.4g xi %.3g phi %.4g TS %.6g TK %.6g %s)", k, sys.inertia,
                 sys.stiffness, xi, sys.table_speed, sys.static_torque, sys.kinetic_torque, sys.model->name);
        double period = 2.0 * PI / wn;
        compare_pendulum(&sys, 8.0 * period, period / 40.0, what, W);
    }
}

/* ---- 2. no velocity weakening: one breakaway -------------------------- */

static ss_chain *random_chain(size_t nodes, int mode, double zeta)
{
    ss_chain *c = ss_chain_create(nodes);
    if (!c)
        return NULL;
    for (size_t i = 0; i < nodes; i++)
        c->inertia[i] = loguniform(1.0, 100.0);
    for (size_t i = 0; i + 1 < nodes; i++) {
        c->stiffness[i] = loguniform(100.0, 10000.0);
        /* damping ratio zeta for the element between its two inertias */
        double m = c->inertia[i] * c->inertia[i + 1] / (c->inertia[i] + c->inertia[i + 1]);
        c->damping[i] = 2.0 * zeta * sqrt(c->stiffness[i] * m);
    }
    c->ground_damping[nodes - 1] = urand() < 0.5 ? 0.0 : loguniform(0.1, 10.0);
    double speed = loguniform(0.5, 10.0);
    c->friction.kinetic_torque = loguniform(100.0, 5000.0);
    c->drive.mode = mode;
    c->drive.speed = speed;
    if (mode == SS_DRIVE_TORQUE) {
        c->drive.torque = c->friction.kinetic_torque * uniform(1.3, 2.0);
        /* a ground damper at the drive bounds the speed after breakaway */
        c->ground_damping[0] = (c->drive.torque - c->friction.kinetic_torque) / speed;
    } else if (mode == SS_DRIVE_PI) {
        /* the integral reaches T_K within a few seconds of a stuck bit */
        c->drive.kp = c->friction.kinetic_torque / speed * loguniform(0.1, 2.0);
        c->drive.ki = c->friction.kinetic_torque / speed * loguniform(0.3, 3.0);
    }
    return c;
}

typedef struct phase_log {
    long rows, stick_after, backward, wrong_sign;
    int broke;
    double graze; /* a speed of the wrong sign beyond this counts */
} phase_log;

static int on_phase(void *user, const ss_chain_sample *s)
{
    phase_log *L = user;
    L->rows++;
    if (s->phase != SS_PHASE_STICK && !L->broke)
        L->broke = 1;
    else if (s->phase == SS_PHASE_STICK && L->broke)
        L->stick_after++;
    if (s->phase == SS_PHASE_SLIP_BACKWARD)
        L->backward++;
    if (s->phase * s->bit_speed < -L->graze || (s->phase == SS_PHASE_STICK && s->bit_speed != 0.0))
        L->wrong_sign++;
    return 0;
}

static void test_no_weakening(int per_mode)
{
    const char *names[3] = {"speed", "torque", "pi"};
    for (int mode = 0; mode < 3; mode++)
        for (int k = 0; k < per_mode; k++) {
            size_t nodes = 3 + (size_t)(urand() * 6.0);
            ss_chain *c = random_chain(nodes, mode, uniform(0.2, 1.0));
            CHECK(c != NULL, "chain");
            if (!c)
                return;
            c->friction.law = &ss_friction_exponential;
            c->friction.static_torque = c->friction.kinetic_torque;
            c->friction.stribeck_speed = loguniform(0.05, 5.0);
            ss_chain_options o = {SS_METHOD_CVODE, 30.0, 0.01, 0.0, 0.0, 0};
            phase_log L = {0};
            L.graze = 1e-6;
            ss_chain_summary sum;
            ss_error err;
            int st = ss_chain_run(c, &o, on_phase, &L, &sum, &err);
            CHECK(st == SS_OK, "T_S = T_K, %s drive, %zu nodes: status %d: %s", names[mode], nodes, st,
                  st ? err.message : "");
            CHECK(sum.breakaways == 1 && sum.events == 1 && L.broke && L.stick_after == 0,
                  "T_S = T_K, %s drive, %zu nodes: %ld breakaways, %ld switches, %ld stuck samples after the "
                  "first breakaway",
                  names[mode], nodes, sum.breakaways, sum.events, L.stick_after);
            CHECK(L.wrong_sign == 0 && sum.rows == L.rows, "T_S = T_K, %s drive: %ld samples of the wrong sign",
                  names[mode], L.wrong_sign);
            ss_chain_free(&c);
        }
}

/* Multi-node chains with Coulomb friction and little damping, where the bit
 * slips backwards (a 1-DOF pendulum from rest never does: a forward slip
 * ends with H >= 2 T_K - T_S > -T_S for both damping models). No exact
 * answer here: the invariants of the phases, and the switch times against
 * the same run at 100 times tighter tolerances. */
static void test_backward(int count, long *backward_cases)
{
    for (int k = 0; k < count; k++) {
        size_t nodes = 2 + (size_t)(urand() * 5.0);
        ss_chain *c = random_chain(nodes, SS_DRIVE_SPEED, loguniform(0.002, 0.03));
        CHECK(c != NULL, "chain");
        if (!c)
            return;
        c->friction.law = &ss_friction_coulomb;
        /* breakaway after 0.5 to 3 s of winding up */
        double flex = 0.0;
        for (size_t i = 0; i + 1 < nodes; i++)
            flex += 1.0 / c->stiffness[i];
        c->friction.static_torque = c->drive.speed * uniform(0.5, 3.0) / flex;
        c->friction.kinetic_torque = c->friction.static_torque / uniform(5.0, 40.0);
        recs A = {0}, B = {0};
        phase_log L = {0};
        L.graze = 1e-6;
        ss_chain_options o = {SS_METHOD_CVODE, 20.0, 0.01, 0.0, 0.0, 0};
        ss_error err;
        int st = ss_chain_run(c, &o, on_phase, &L, NULL, &err);
        st = st ? st : ss_chain_run(c, &o, on_chain, &A, NULL, &err);
        o.rtol = o.atol = 1e-12;
        st = st ? st : ss_chain_run(c, &o, on_chain, &B, NULL, &err);
        CHECK(st == SS_OK && !A.oom && !B.oom, "backward %d: status %d: %s", k, st, st ? err.message : "");
        CHECK(L.wrong_sign == 0, "backward %d: %ld samples of the wrong sign", k, L.wrong_sign);
        *backward_cases += L.backward > 0;
        /* switch sequences and times (compared while they agree: a later
         * divergence near a graze is allowed) */
        size_t ia = 0, ib = 0, same = 0, total = 0;
        for (;;) {
            while (ia < A.n && !A.r[ia].event)
                ia++;
            while (ib < B.n && !B.r[ib].event)
                ib++;
            if (ia + 1 >= A.n || ib + 1 >= B.n)
                break;
            total++;
            if (A.r[ia].phase != B.r[ib].phase || A.r[ia + 1].phase != B.r[ib + 1].phase)
                break;
            CHECK(fabs(A.r[ia].t - B.r[ib].t) <= 1e-6 * fmax(B.r[ib].t, 1.0), "backward %d: switch at %.12g, %.12g",
                  k, A.r[ia].t, B.r[ib].t);
            CHECK(A.r[ia].speed == 0.0 && A.r[ia + 1].speed == 0.0, "backward %d: switch at bit speed %g", k,
                  A.r[ia].speed);
            same++;
            ia += 2;
            ib += 2;
        }
        CHECK(same >= 2, "backward %d: %zu switches agree", k, same);
        free(A.r);
        free(B.r);
        ss_chain_free(&c);
    }
}

/* ---- 4. long chains against the exact modal path ----------------------- */

static void test_long_chains(int per_mode, double *worst_event, double *worst_speed)
{
    const char *names[3] = {"speed", "torque", "pi"};
    for (int mode = 0; mode < 3; mode++)
        for (int k = 0; k < per_mode; k++) {
            size_t nodes = 40 + (size_t)(urand() * 41.0);
            double zeta = loguniform(0.002, 0.03);
            ss_chain *c = random_chain(nodes, mode, zeta);
            CHECK(c != NULL, "chain");
            if (!c)
                return;
            /* a string of 4 random elements cut into n: the inertias of the
             * pipe shrink and its stiffnesses grow with n (periods of a
             * second or so) */
            double cut = (double)nodes / 4.0;
            for (size_t i = 1; i + 1 < nodes; i++)
                c->inertia[i] /= cut;
            for (size_t i = 0; i + 1 < nodes; i++) {
                c->stiffness[i] *= cut;
                double m = c->inertia[i] * c->inertia[i + 1] / (c->inertia[i] + c->inertia[i + 1]);
                c->damping[i] = 2.0 * zeta * sqrt(c->stiffness[i] * m);
            }
            c->friction.law = &ss_friction_coulomb;
            /* stick-slip: a breakaway after 0.5 to 2 s of winding up at the
             * set speed, T_S well above T_K */
            double flex = 0.0;
            for (size_t i = 0; i + 1 < nodes; i++)
                flex += 1.0 / c->stiffness[i];
            c->friction.static_torque = c->drive.speed * uniform(0.5, 2.0) / flex;
            c->friction.kinetic_torque = c->friction.static_torque / uniform(1.5, 3.0);
            if (mode == SS_DRIVE_TORQUE) { /* past T_S, the set speed after breakaway */
                c->drive.torque = c->friction.static_torque * uniform(1.1, 1.5);
                c->ground_damping[0] = (c->drive.torque - c->friction.kinetic_torque) / c->drive.speed;
            } else if (mode == SS_DRIVE_PI) {
                c->drive.kp = c->friction.kinetic_torque / c->drive.speed * loguniform(0.1, 2.0);
                c->drive.ki = c->friction.kinetic_torque / c->drive.speed * loguniform(0.3, 3.0);
            }
            recs A = {0}, B = {0};
            ss_chain_options o = {SS_METHOD_CVODE, 10.0, 0.01, 0.0, 0.0, 0};
            ss_error err;
            int st = ss_chain_run(c, &o, on_chain, &A, NULL, &err);
            CHECK(st == SS_OK && !A.oom, "long %s %zu: cvode status %d: %s", names[mode], nodes, st,
                  st ? err.message : "");
            o.method = SS_METHOD_EXACT;
            int se = st ? st : ss_chain_run(c, &o, on_chain, &B, NULL, &err);
            CHECK(!B.oom, "long %s %zu: out of memory", names[mode], nodes);
            if (!st && se) /* a phase the modal path cannot take: no reference */
                printf("long %s %zu nodes: no exact reference (%s)\n", names[mode], nodes, err.message);
            double vmax = DBL_MIN;
            for (size_t i = 0; i < B.n; i++)
                vmax = fmax(vmax, fabs(B.r[i].speed));
            size_t ia = 0, ib = 0, switches = 0;
            while (!st && !se) {
                while (ia < A.n && !A.r[ia].event)
                    ia++;
                while (ib < B.n && !B.r[ib].event)
                    ib++;
                if (ia + 1 >= A.n || ib + 1 >= B.n) {
                    CHECK(ia + 1 >= A.n && ib + 1 >= B.n, "long %s %zu: switch counts differ", names[mode], nodes);
                    break;
                }
                CHECK(A.r[ia].phase == B.r[ib].phase && A.r[ia + 1].phase == B.r[ib + 1].phase,
                      "long %s %zu: switch %zu %d->%d, exact %d->%d", names[mode], nodes, switches, A.r[ia].phase,
                      A.r[ia + 1].phase, B.r[ib].phase, B.r[ib + 1].phase);
                double e = fabs(A.r[ia].t - B.r[ib].t) / fmax(B.r[ib].t, 1.0);
                *worst_event = fmax(*worst_event, e);
                CHECK(e <= 1e-6, "long %s %zu: switch at %.12g, exact %.12g", names[mode], nodes, A.r[ia].t,
                      B.r[ib].t);
                switches++;
                ia += 2;
                ib += 2;
            }
            if (!st && !se) {
                CHECK(switches >= 1, "long %s %zu: %zu switches", names[mode], nodes, switches);
                /* grid samples: the k-th non-event sample of each */
                size_t ja = 0, jb = 0;
                for (;;) {
                    while (ja < A.n && A.r[ja].event)
                        ja++;
                    while (jb < B.n && B.r[jb].event)
                        jb++;
                    if (ja >= A.n || jb >= B.n)
                        break;
                    double d = fabs(A.r[ja].speed - B.r[jb].speed) / vmax;
                    *worst_speed = fmax(*worst_speed, d);
                    CHECK(A.r[ja].t == B.r[jb].t && d <= 1e-5, "long %s %zu: t %.9g, bit speed %.12g, exact %.12g",
                          names[mode], nodes, A.r[ja].t, A.r[ja].speed, B.r[jb].speed);
                    ja++;
                    jb++;
                }
            }
            free(A.r);
            free(B.r);
            ss_chain_free(&c);
        }
}

/* ---- 3. grazing at the exact critical friction difference --------------- */

typedef struct after_slip {
    int slipped;  /* a slip has begun */
    int restuck;  /* and the bit stuck again after it */
} after_slip;

static int on_restick(void *user, const ss_chain_sample *s)
{
    after_slip *A = user;
    if (s->phase != SS_PHASE_STICK)
        A->slipped = 1;
    else if (A->slipped)
        A->restuck = 1;
    return 0;
}

/* Within the graze tolerance (header of src/chain/chain_cvode.c, ~7e-9 rad/s
 * here) a trough counts as touching zero: T_S - T_K = (1 +- rel) critical
 * with troughs of about -+4.7e-3 rel rad/s stick again on both sides. */
static void test_graze_band(void)
{
    ss_system sys = {124.69, 335.57, 2.0 * 0.1 * sqrt(335.57 * 124.69), 2.0 * PI, 0.0, 5000.0,
                     &ss_damping_kelvin_voigt};
    double crit;
    ss_error err;
    CHECK(ss_critical_torque_difference(&sys, &crit, &err) == 0, "critical");
    const double rel[4] = {-1e-10, 1e-10, -3e-7, 3e-7};
    for (int i = 0; i < 4; i++) {
        sys.static_torque = sys.kinetic_torque + crit * (1.0 + rel[i]);
        ss_chain *c = pendulum_chain(&sys);
        CHECK(c != NULL, "chain");
        if (!c)
            return;
        ss_chain_options o = {SS_METHOD_CVODE, 30.0, 0.01, 0.0, 0.0, 0};
        after_slip A = {0, 0};
        int st = ss_chain_run(c, &o, on_restick, &A, NULL, &err);
        int want = i < 2 ? 1 : rel[i] > 0.0;
        CHECK(st == SS_OK && A.slipped && A.restuck == want, "graze band: (1 %+g) critical (trough %.3g): restuck %d",
              rel[i], ss_breakaway_trough(&sys, sys.static_torque - sys.kinetic_torque), A.restuck);
        ss_chain_free(&c);
    }
}

static void test_grazing(int count)
{
    for (int k = 0; k < count; k++) {
        ss_system sys;
        if (k == 0) { /* the paper's numbers, xi = 0.1 */
            sys.inertia = 124.69;
            sys.stiffness = 335.57;
            sys.damping = 2.0 * 0.1 * sqrt(sys.stiffness * sys.inertia);
            sys.table_speed = 2.0 * PI;
            sys.kinetic_torque = 5000.0;
        } else {
            sys.inertia = loguniform(1.0, 1000.0);
            double wn = loguniform(0.3, 10.0);
            sys.stiffness = sys.inertia * wn * wn;
            sys.damping = 2.0 * uniform(0.02, 0.6) * sqrt(sys.stiffness * sys.inertia);
            sys.table_speed = loguniform(0.3, 20.0);
            sys.kinetic_torque = loguniform(0.01, 10.0) * sqrt(sys.stiffness * sys.inertia) * sys.table_speed;
        }
        sys.model = &ss_damping_kelvin_voigt;
        sys.static_torque = sys.kinetic_torque;
        double crit;
        ss_error err;
        CHECK(ss_critical_torque_difference(&sys, &crit, &err) == 0 && isfinite(crit), "critical: %s", err.message);
        double wn = sqrt(sys.stiffness / sys.inertia);
        for (int side = -1; side <= 1; side += 2) {
            sys.static_torque = sys.kinetic_torque + crit * (1.0 + side * 1e-6);
            ss_chain *c = pendulum_chain(&sys);
            CHECK(c != NULL, "chain");
            if (!c)
                return;
            /* the stick before the breakaway, then a few periods */
            double t_break = (sys.static_torque - sys.damping * sys.table_speed) / (sys.stiffness * sys.table_speed);
            ss_chain_options o = {SS_METHOD_CVODE, fmax(t_break, 0.0) + 4.0 * 2.0 * PI / wn, 0.01 * 2.0 * PI / wn,
                                  0.0, 0.0, 0};
            after_slip A = {0, 0};
            int st = ss_chain_run(c, &o, on_restick, &A, NULL, &err);
            CHECK(st == SS_OK, "grazing %d: status %d: %s", k, st, st ? err.message : "");
            CHECK(A.slipped && A.restuck == (side > 0),
                  "grazing %d (trough %.3g rad/s, T_S - T_K = (1 %+g) critical): restuck %d", k,
                  ss_breakaway_trough(&sys, sys.static_torque - sys.kinetic_torque), side * 1e-6, A.restuck);
            if (k == 0)
                printf("grazing, paper numbers: T_S - T_K = (1 %+g) x %.9g N m: first trough %.3g rad/s, restuck %d\n",
                       side * 1e-6, crit, ss_breakaway_trough(&sys, sys.static_torque - sys.kinetic_torque),
                       A.restuck);
            ss_chain_free(&c);
        }
    }
}

/* ---- 5. error paths: status, message, silence --------------------------- */

static int stop_after = 0;

static int on_count(void *user, const ss_chain_sample *s)
{
    long *rows = user;
    (void)s;
    return ++*rows >= stop_after;
}

static int run_quiet(const ss_chain *c, const ss_chain_options *o, long *rows, ss_chain_summary *sum,
                     ss_error *err, long *stderr_bytes)
{
    fflush(stderr);
    FILE *tmp = tmpfile();
    int saved = dup(2);
    if (!tmp || saved < 0 || dup2(fileno(tmp), 2) < 0) {
        *stderr_bytes = -1;
        return ss_chain_run(c, o, on_count, rows, sum, err);
    }
    int st = ss_chain_run(c, o, on_count, rows, sum, err);
    fflush(stderr);
    dup2(saved, 2);
    close(saved);
    fseek(tmp, 0, SEEK_END);
    *stderr_bytes = ftell(tmp);
    fclose(tmp);
    return st;
}

static int one_line(const char *m)
{
    if (!m[0])
        return 0;
    for (const char *p = m; *p; p++)
        if ((unsigned char)*p < 0x20 || (unsigned char)*p >= 0x7f)
            return 0;
    return 1;
}

static void test_errors(void)
{
    ss_system sys = {124.69, 335.57, 2.0 * 0.1 * sqrt(335.57 * 124.69), 2.0 * PI, 9000.0, 5000.0,
                     &ss_damping_kelvin_voigt};
    ss_chain *c = pendulum_chain(&sys);
    CHECK(c != NULL, "chain");
    if (!c)
        return;
    ss_chain_summary sum;
    ss_error err;
    long rows, bytes;
    /* a CVODE failure: accuracy beyond double precision */
    ss_chain_options o = {SS_METHOD_CVODE, 60.0, 0.05, 1e-30, 1e-300, 0};
    stop_after = 1 << 30;
    rows = 0;
    memset(&err, 0, sizeof err);
    int st = run_quiet(c, &o, &rows, &sum, &err, &bytes);
    CHECK(st == SS_ERR_NUMERIC && err.status == SS_ERR_NUMERIC && one_line(err.message),
          "CVODE failure: status %d, message '%s'", st, err.message);
    CHECK(bytes == 0, "CVODE failure: %ld bytes on stderr", bytes);
    /* the event limit */
    o.rtol = o.atol = 0.0;
    o.max_events = 3;
    rows = 0;
    memset(&err, 0, sizeof err);
    st = run_quiet(c, &o, &rows, &sum, &err, &bytes);
    CHECK(st == SS_ERR_EVENT_LIMIT && err.status == SS_ERR_EVENT_LIMIT && one_line(err.message) && sum.events == 3,
          "event limit: status %d, %ld events, message '%s'", st, sum.events, err.message);
    CHECK(bytes == 0 && rows == sum.rows, "event limit: %ld bytes on stderr", bytes);
    /* the callback stops the run */
    o.max_events = 0;
    for (int k = 0; k < 3; k++) {
        long full = 0;
        stop_after = 1 << 30;
        CHECK(ss_chain_run(c, &o, on_count, &full, &sum, &err) == SS_OK && full == sum.rows, "full run");
        stop_after = k == 0 ? 1 : k == 1 ? 25 : (int)(full / 2);
        rows = 0;
        st = run_quiet(c, &o, &rows, &sum, &err, &bytes);
        CHECK(st == SS_STOPPED && rows == stop_after && sum.rows == rows && bytes == 0,
              "stop after %d: status %d, %ld rows", stop_after, st, rows);
    }
    ss_chain_free(&c);
}

/* The step budget: an undamped mode of 10^6 rad/s (a stiff spring between
 * two unit inertias) cannot be stepped over by BDF; the run must stop with
 * an error after its budget (10^6 steps and 10^5 a simulated second), long
 * before its 20 s, and the exact path must run it. */
static void test_step_budget(void)
{
    ss_chain *c = ss_chain_create(3);
    CHECK(c != NULL, "chain");
    if (!c)
        return;
    for (int i = 0; i < 3; i++)
        c->inertia[i] = 1.0;
    c->stiffness[0] = 1e12;
    c->stiffness[1] = 1e-3;
    c->drive.mode = SS_DRIVE_SPEED;
    c->drive.speed = 2.0 * PI;
    c->friction.static_torque = 10.0;
    c->friction.kinetic_torque = 8.0;
    ss_chain_options o = {SS_METHOD_CVODE, 20.0, 0.01, 0.0, 0.0, 0};
    ss_chain_summary sum;
    ss_error err;
    long rows = 0, bytes;
    stop_after = 1 << 30;
    int st = run_quiet(c, &o, &rows, &sum, &err, &bytes);
    CHECK(st == SS_ERR_NUMERIC && strcmp(err.key, "solver.method") == 0 && one_line(err.message) &&
              sum.t_end < 1.0 && bytes == 0,
          "step budget: status %d at t = %g s, '%s'", st, sum.t_end, err.message);
    o.method = SS_METHOD_AUTO;
    st = ss_chain_run(c, &o, NULL, NULL, &sum, &err);
    CHECK(st == SS_OK && sum.method == SS_METHOD_EXACT && sum.t_end == 20.0, "exact path: status %d", st);
    ss_chain_free(&c);
}

int main(void)
{
    int vg = UNDER_VALGRIND();
    if (!vg)
        test_step_budget(); /* 10^6 CVODE steps: minutes under valgrind */
    worst W = {0};
    test_paper(&W);
    test_random(vg ? 6 : 50, &W);
    test_no_weakening(vg ? 1 : 4);
    long backward = 0;
    test_backward(vg ? 2 : 12, &backward);
    printf("multi-node Coulomb: %ld of %d chains slip backwards\n", backward, vg ? 2 : 12);
    CHECK(vg || backward >= 3, "only %ld chains slip backwards", backward);
    test_grazing(vg ? 2 : 8);
    test_graze_band();
    double long_event = 0.0, long_speed = 0.0;
    test_long_chains(vg ? 1 : 2, &long_event, &long_speed);
    printf("long chains against the exact path: worst switch time %.3g (relative to max(t, 1 s)), grid bit speed "
           "%.3g (of the largest)\n",
           long_event, long_speed);
    test_errors();
    printf("pendulum: %ld cases, %ld switches (%ld into back-slip), %ld mismatched; worst: event %.3g (relative to max(t, period)), "
           "bit speed %.3g, bit torque %.3g (of their ranges)\n",
           W.cases, W.switches, W.backward, W.mismatched, W.event, W.speed, W.torque);
    return check_report("test_chain_cvode");
}
