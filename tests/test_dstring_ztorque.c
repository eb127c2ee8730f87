/*
 * ZTorque on the distributed string (docs/control.md section 6) against
 * values from elsewhere:
 *  - one drive step (speed, integral, both filters, with torque-limit
 *    events inside it) against a hybrid Runge-Kutta integration of the
 *    drive's ODE, events located by bisection, random drives;
 *  - with k = 0 the run is the PI's with the same gains, to rounding;
 *  - a long lossless uniform pipe with a free end, its top under ZTorque
 *    with k = 1 and a stiff inner loop: a burst sent down returns from the
 *    free end and is reflected at the top by |r| of ss_drive_reflection
 *    (the closed-form impedance of src/control/drive_impedance.c) at the
 *    burst's frequency, well between the filters' corners: nearly absorbed;
 *  - a case where the stiff PI sticks and slips after the start and
 *    ZTorque (the same inner loop) does not.
 */
#include <math.h>
#include <time.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "distributed/dstring_impl.h"
#include "stickslip.h"
#include "test_random.h"

static const double pi = 3.14159265358979323846;

/* ---- 1. one step against hybrid Runge-Kutta ---- */

typedef struct zdrive {
    double J, R, kp, ki, g, wl, wh, L, set, b0, b1, h;
} zdrive;

/* y = (w, z, x_l, x_h, angle) in mode sat at time s of the step */
static void z_rhs(const zdrive *D, int sat, double s, const double *y, double *dy)
{
    double b = D->b0 + (D->b1 - D->b0) * s / D->h;
    double ref = D->set - D->g * (y[2] - y[3]);
    double motor = sat ? sat * D->L : D->kp * (ref - y[0]) + D->ki * y[1];
    dy[0] = (motor - b - D->R * y[0]) / D->J;
    dy[2] = D->wl * (b + D->R * y[0] - y[2]); /* the sensed torque T_m - J w' */
    dy[3] = D->wh * (y[2] - y[3]);
    double dref = -D->g * (dy[2] - dy[3]);
    dy[1] = sat && D->ki > 0.0 ? D->kp / D->ki * (dy[0] - dref) : ref - y[0];
    dy[4] = y[0];
}

static void z_rk4(const zdrive *D, int sat, double s, double d, double *y)
{
    double k[4][5], t[5];
    z_rhs(D, sat, s, y, k[0]);
    for (int i = 0; i < 5; i++)
        t[i] = y[i] + 0.5 * d * k[0][i];
    z_rhs(D, sat, s + 0.5 * d, t, k[1]);
    for (int i = 0; i < 5; i++)
        t[i] = y[i] + 0.5 * d * k[1][i];
    z_rhs(D, sat, s + 0.5 * d, t, k[2]);
    for (int i = 0; i < 5; i++)
        t[i] = y[i] + d * k[2][i];
    z_rhs(D, sat, s + d, t, k[3]);
    for (int i = 0; i < 5; i++)
        y[i] += d / 6.0 * (k[0][i] + 2.0 * k[1][i] + 2.0 * k[2][i] + k[3][i]);
}

static double z_output(const zdrive *D, const double *y)
{
    return D->kp * (D->set - D->g * (y[2] - y[3]) - y[0]) + D->ki * y[1];
}

/* The mode the state asks for (the lumped string's rules, written here) */
static int z_mode(const zdrive *D, int sat, double s, const double *y)
{
    if (!(D->L > 0.0))
        return 0;
    double u = z_output(D, y);
    if (!sat)
        return u > D->L ? 1 : u < -D->L ? -1 : 0;
    double dy[5];
    z_rhs(D, sat, s, y, dy);
    double dref = -D->g * (dy[2] - dy[3]), ref = D->set - D->g * (y[2] - y[3]);
    double drift = D->ki > 0.0 ? D->ki * (ref - y[0]) - D->kp * (dy[0] - dref) : u - sat * D->L;
    return sat * drift < 0.0 ? 0 : sat;
}

static int z_step(const zdrive *D, int *sat, double *y, int m, double *peak)
{
    int switches = 0;
    double s = 0.0, d = D->h / m;
    while (s < D->h * (1.0 - 1e-15) && switches < 40) {
        double e = fmin(s + d, D->h), z[5];
        memcpy(z, y, sizeof z);
        z_rk4(D, *sat, s, e - s, z);
        if (peak)
            *peak = fmax(*peak, fabs(z_output(D, z)));
        int want = z_mode(D, *sat, e, z);
        if (want != *sat) {
            double lo = 0.0, hi = e - s;
            for (int it = 0; it < 80; it++) {
                double mid = 0.5 * (lo + hi), q[5];
                memcpy(q, y, sizeof q);
                z_rk4(D, *sat, s, mid, q);
                if (z_mode(D, *sat, s + mid, q) != *sat)
                    hi = mid;
                else
                    lo = mid;
            }
            z_rk4(D, *sat, s, hi, y);
            s += hi;
            *sat = z_mode(D, *sat, s, y);
            switches++;
            if (*sat && D->ki > 0.0)
                y[1] = (*sat * D->L - D->kp * (D->set - D->g * (y[2] - y[3]) - y[0])) / D->ki;
            continue;
        }
        memcpy(y, z, sizeof z);
        s = e;
    }
    return switches;
}

static void test_step_vs_rk4(void)
{
    rng r = {0x2701a11};
    double worst = 0.0, t_closed = 0.0;
    int with_events = 0, with_exits = 0, cases = 400, done = 0;
    for (int c = 0; c < cases; c++) {
        ss_dstring *s = ss_dstring_create(3);
        double Z = logu(&r, 50.0, 3000.0);
        s->impedance[0] = s->impedance[1] = Z;
        s->md[1] = 1.0;
        s->md[2] = 2.0;
        s->drive.mode = SS_DRIVE_ZTORQUE;
        s->drive_inertia = logu(&r, 10.0, 5000.0);
        s->drive.kp = Z * logu(&r, 0.1, 100.0);
        s->drive.ki = c % 5 == 4 ? 0.0 : s->drive.kp * logu(&r, 0.01, 30.0);
        s->drive_damping = u01(&r) < 0.5 ? 0.0 : Z * u01(&r);
        s->drive.speed = logu(&r, 0.5, 10.0);
        s->drive.ztorque.gain = u01(&r) < 0.2 ? 1.0 : logu(&r, 0.05, 2.0);
        s->drive.ztorque.impedance = Z;
        s->drive.ztorque.lowpass = logu(&r, 0.002, 0.5);
        s->drive.ztorque.highpass = logu(&r, 0.5, 30.0);
        double wl = 2.0 * pi / s->drive.ztorque.lowpass;
        double rate = fmax((s->drive.kp + Z + s->drive_damping) / s->drive_inertia, wl);
        s->step = logu(&r, 0.05, 6.0) / rate;
        zdrive D = {s->drive_inertia, Z + s->drive_damping, s->drive.kp, s->drive.ki,
                    s->drive.ztorque.gain / Z, wl, 2.0 * pi / s->drive.ztorque.highpass, 0.0, s->drive.speed, 0.0, 0.0,
                    s->step};
        D.b0 = Z * logu(&r, 0.1, 10.0) * (u01(&r) < 0.3 ? -1.0 : 1.0);
        D.b1 = D.b0 * (1.0 + 0.8 * (u01(&r) - 0.5));
        double y0[5] = {D.set * (2.0 * u01(&r) - 0.5), (u01(&r) - 0.3) * 5.0, D.b0 * logu(&r, 0.3, 3.0),
                        D.b0 * (u01(&r) - 0.5), 0.0};
        double y[5], peak = 0.0;
        memcpy(y, y0, sizeof y);
        int sat = 0;
        z_step(&D, &sat, y, 400, &peak);
        double u0 = fabs(z_output(&D, y0));
        D.L = fmax(1.05 * u0, peak * logu(&r, 0.3, 0.95));
        if (!(D.L > u0) || !(peak > D.L)) {
            ss_dstring_free(&s);
            continue;
        }
        s->drive.torque_limit = D.L;
        ss_drive_map dm;
        ss_dstring_drive_map(s, &dm);
        ss_drive_state ds = {y0[0], y0[1], 0, 0, 0.0, y0[2], y0[3]};
        ss_drive_out out;
        clock_t c0 = clock();
        CHECK(ss_dstring_drive_advance(&dm, &ds, 0.0, D.b0, D.b1, &out) == SS_OK, "case %d: the step", c);
        t_closed += (double)(clock() - c0) / CLOCKS_PER_SEC;
        memcpy(y, y0, sizeof y);
        sat = 0;
        int switches = z_step(&D, &sat, y, 6000, NULL);
        double sw = fabs(y0[0]) + fabs(D.set) + D.L / D.R, sx = fabs(y0[2]) + fabs(y0[3]) + D.L + fabs(D.b0) + D.R * sw;
        double sz = fabs(y0[1]) + sw * D.h + (D.ki > 0.0 ? D.L / D.ki : 0.0) + D.g * sx * D.h;
        double off = fmax(fabs(ds.w - y[0]) / sw, fabs(out.angle - y[4]) / (sw * D.h));
        off = fmax(off, fmax(fabs(ds.xl - y[2]), fabs(ds.xh - y[3])) / sx);
        if (D.ki > 0.0)
            off = fmax(off, fabs(ds.z - y[1]) / sz);
        CHECK(off < 1e-8 && sat == ds.sat && switches == out.events,
              "case %d: closed form vs Runge-Kutta off %.3g; mode %d vs %d, events %d vs %d", c, off, ds.sat, sat,
              out.events, switches);
        worst = fmax(worst, off);
        with_events += out.events > 0;
        with_exits += out.events > 1;
        done++;
        ss_dstring_free(&s);
    }
    printf("ZTorque step vs hybrid Runge-Kutta: %d cases, worst %.3g; %d with a limit event, %d with an exit too "
           "(closed form %.3g s a step)\n",
           done, worst, with_events, with_exits, t_closed / done);
    CHECK(done > 60 && with_events > 50 && with_exits > 10, "cases %d, events %d, exits %d", done, with_events,
          with_exits);
}

/* ---- 2. k = 0 is the PI ---- */

typedef struct tape {
    double *v;
    size_t n, cap;
} tape;

static int record_row(void *user, const ss_chain_sample *s)
{
    tape *t = user;
    const double f[] = {s->bit_angle, s->bit_speed, s->bit_torque, s->drive_speed, s->drive_torque, s->surface_torque};
    for (size_t i = 0; i < 6; i++) {
        if (t->n == t->cap) {
            t->cap = t->cap ? 2 * t->cap : 4096;
            t->v = realloc(t->v, t->cap * sizeof *t->v);
        }
        t->v[t->n++] = f[i];
    }
    return 0;
}

static ss_dstring *contact_string(rng *r, size_t n, int mode)
{
    ss_dstring *s = ss_dstring_create(n);
    s->step = 1e-3;
    for (size_t j = 0; j + 1 < n; j++)
        s->impedance[j] = 300.0 * (j > n / 2 ? 1.5 : 1.0);
    for (size_t k = 0; k < n; k++)
        s->md[k] = 3.0 * (double)k;
    for (size_t k = 1; k + 1 < n; k++) {
        s->contact_static[k] = 40.0 * logu(r, 0.1, 10.0);
        s->contact_kinetic[k] = s->contact_static[k] * u01(r);
        s->drag[k] = 0.3;
    }
    s->bit_inertia = 30.0;
    s->bit.static_torque = 3000.0;
    s->bit.kinetic_torque = 1800.0;
    s->drive.mode = mode;
    s->drive.speed = 4.0;
    s->drive_inertia = 400.0;
    s->drive.kp = 30000.0;
    s->drive.ki = 20000.0;
    s->drive.torque_limit = 9000.0;
    if (mode == SS_DRIVE_ZTORQUE) {
        s->drive.ztorque.gain = 0.0;
        s->drive.ztorque.impedance = 300.0;
        s->drive.ztorque.lowpass = 0.005;
        s->drive.ztorque.highpass = 20.0;
    }
    return s;
}

static void test_zero_gain(void)
{
    rng r = {0x5eed0};
    ss_dstring *a = contact_string(&r, 200, SS_DRIVE_PI);
    r.s = 0x5eed0;
    ss_dstring *b = contact_string(&r, 200, SS_DRIVE_ZTORQUE);
    ss_dstring_options o = {12.0, 5};
    tape ta = {0}, tb = {0};
    ss_error err;
    CHECK(ss_dstring_run(a, &o, record_row, &ta, NULL, NULL, NULL, &err) == SS_OK, "%s", err.message);
    CHECK(ss_dstring_run(b, &o, record_row, &tb, NULL, NULL, NULL, &err) == SS_OK, "%s", err.message);
    double off[6] = {0}, scale[6] = {0};
    for (size_t i = 0; i < ta.n && i < tb.n; i++) {
        off[i % 6] = fmax(off[i % 6], fabs(ta.v[i] - tb.v[i]));
        scale[i % 6] = fmax(scale[i % 6], fabs(ta.v[i]));
    }
    double worst = 0.0;
    for (int k = 0; k < 6; k++)
        worst = fmax(worst, off[k] / scale[k]);
    printf("ZTorque k = 0 vs the PI: %zu values, worst %.3g (relative to each column's largest)\n", ta.n, worst);
    CHECK(ta.n == tb.n && ta.n > 10000 && worst < 1e-10, "k = 0 is the PI: %.3g", worst);
    free(ta.v);
    free(tb.v);
    ss_dstring_free(&a);
    ss_dstring_free(&b);
}

/* ---- 3. the reflection of a wave at the top ---- */

typedef struct echo {
    double w, t0, t1;   /* frequency; the window at the top */
    double a[2], b[2];  /* Hann-windowed projections (cos, sin) of the sent and the arriving invariant */
} echo;

static int echo_view(void *user, const ss_dstring_view *v)
{
    echo *e = user;
    if (v->t < e->t0 || v->t > e->t1)
        return 0;
    double x = (v->t - e->t0) / (e->t1 - e->t0), win = 0.5 - 0.5 * cos(2.0 * pi * x);
    double c = cos(e->w * v->t) * win, s = sin(e->w * v->t) * win;
    /* what the top sends now, and what arrived at it for this step */
    double sent = v->a[0], arrived = v->b_prev[1];
    e->a[0] += sent * c;
    e->a[1] += sent * s;
    e->b[0] += arrived * c;
    e->b[1] += arrived * s;
    return 0;
}

static void test_reflection(void)
{
    const double Z = 300.0, h = 1e-3, T = 5.0; /* the pipe's travel time */
    const size_t segments = (size_t)(T / h + 0.5);
    const double w = 20.0, cycles = 16.0, burst = cycles * 2.0 * pi / w;
    ss_dstring *s = ss_dstring_create(segments + 1);
    s->step = h;
    for (size_t j = 0; j < segments; j++)
        s->impedance[j] = Z;
    for (size_t k = 0; k <= segments; k++)
        s->md[k] = 3.2 * (double)k;
    /* the set point: a Hann-windowed burst at w, in knots every 5 ms */
    size_t nk = (size_t)(burst / 0.005) + 2;
    ss_speed_profile *p = calloc(1, sizeof *p);
    p->n = nk;
    p->t = malloc(nk * sizeof *p->t);
    p->speed = malloc(nk * sizeof *p->speed);
    for (size_t k = 0; k < nk; k++) {
        double t = fmin(0.005 * (double)k, burst);
        p->t[k] = k + 1 == nk ? burst + 0.005 : t;
        double x = t / burst;
        p->speed[k] = k + 1 == nk ? 0.0 : 0.5 * (0.5 - 0.5 * cos(2.0 * pi * x)) * sin(w * t);
    }
    s->speed_profile = p;
    s->drive.profile = p;
    s->drive.mode = SS_DRIVE_ZTORQUE;
    s->drive_inertia = 500.0;
    s->drive.kp = 1000.0 * Z; /* a stiff inner loop: its reactance w J / (kp k F / zeta) small beside zeta */
    s->drive.ki = s->drive.kp * 1.0;
    s->drive.ztorque.gain = 1.0;
    s->drive.ztorque.impedance = Z;
    s->drive.ztorque.lowpass = 0.005;
    s->drive.ztorque.highpass = 20.0;
    /* the first echo reaches the top at 2T, lasting the burst */
    echo e = {w, 2.0 * T, 2.0 * T + burst, {0, 0}, {0, 0}};
    ss_dstring_options o = {2.0 * T + burst + 0.5, 1};
    ss_error err;
    CHECK(ss_dstring_run(s, &o, NULL, NULL, echo_view, &e, NULL, &err) == SS_OK, "%s", err.message);
    double got = hypot(e.a[0], e.a[1]) / hypot(e.b[0], e.b[1]), want;
    CHECK(ss_drive_reflection(&s->drive, s->drive_inertia, Z, w, NULL, NULL, &want, &err) == SS_OK, "%s",
          err.message);
    /* the stiff PI alone for contrast */
    ss_drive stiff = s->drive;
    stiff.mode = SS_DRIVE_PI;
    stiff.ztorque.impedance = 0.0;
    double r_pi;
    ss_drive_reflection(&stiff, s->drive_inertia, Z, w, NULL, NULL, &r_pi, &err);
    printf("reflection at the ZTorque top (k = 1, w = %g rad/s): measured |r| %.5f, closed form %.5f (stiff PI %.4f); "
           "echo amplitude %.4g N m\n",
           w, got, want, r_pi, 2.0 * hypot(e.b[0], e.b[1]) / ((e.t1 - e.t0) / h * 0.5));
    CHECK(want < 0.05 && r_pi > 0.9, "the closed form: nearly absorbed (%.4f), the PI reflects (%.4f)", want, r_pi);
    CHECK(fabs(got - want) < 3e-4, "measured |r| %.5f vs closed form %.5f", got, want);
    ss_dstring_free(&s);
}

/* ---- 4. ZTorque cures the stiff PI's stick-slip ---- */

static void test_cure(void)
{
    ss_error err;
    /* the seed paper's string (examples/ztorque-on.ini without its schedule) */
    const char *ini = "[string]\nmodel = distributed\ncell_length = 10\nviscous_drag = 0.05\n"
                      "[section.1]\nlength = 2800 m\nod = 5 in\nid = 4.276 in\n"
                      "[section.2]\nlength = 200 m\nod = 6.5 in\nid = 2.25 in\n"
                      "[bit]\nradius = 108 mm\nwob = 160 kN\n"
                      "[friction]\nmu_s = 0.75\nmu_k = 0.5\n[drive]\nrpm = 60\ninertia = 500\n"
                      "[run]\nduration = 60\nsettle = 40\n";
    double fraction[2];
    const char *modes[2] = {"pi", "ztorque"};
    for (int i = 0; i < 2; i++) {
        ss_config *cfg = ss_config_create();
        CHECK(ss_config_load_string(cfg, ini, "cure", &err) == SS_OK, "%s", err.message);
        CHECK(ss_config_set(cfg, "drive.mode", modes[i], &err) == SS_OK, "%s", err.message);
        if (i == 0)
            CHECK(ss_config_set(cfg, "drive.tuning", "stiff", &err) == SS_OK, "%s", err.message);
        ss_chain_cycle cyc;
        memset(&cyc, 0, sizeof cyc);
        CHECK(ss_config_dstring_cycle(cfg, 0, &cyc, &err) == SS_OK, "%s: %s", modes[i], err.message);
        fraction[i] = cyc.stick_fraction;
        printf("%s: stick fraction %.3f over [40, 60] s, bit speed %.3f .. %.3f rad/s\n", modes[i], cyc.stick_fraction,
               cyc.bit_speed_min, cyc.bit_speed_max);
        ss_config_free(&cfg);
    }
    CHECK(fraction[0] > 0.1, "the stiff PI sticks and slips (%.3f)", fraction[0]);
    CHECK(fraction[1] == 0.0, "ZTorque slides (%.3f)", fraction[1]);
}

int main(void)
{
    setvbuf(stdout, NULL, _IONBF, 0);
    test_step_vs_rk4();
    test_zero_gain();
    test_reflection();
    test_cure();
    return check_report("test_dstring_ztorque");
}
