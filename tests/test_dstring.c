/*
 * The distributed string's solver (issue 11) against values from elsewhere:
 * the d'Alembert solution of a uniform pipe started by a speed step (its bit
 * speed a square wave of period 4L/c), the pipe+collar and pipe+inertia
 * frequency equations in closed form (tan kL1 tan kL2 = Z1/Z2,
 * cot kL = J w / Z) beside ss_sections_natural_frequencies and beside the
 * spectrum of a simulated free vibration, the exact energy balance of the
 * scheme with massless ends on random strings, its second-order closure
 * with inertia ends, and the two closed-form end steps (drive map, bit
 * slip) beside a fine Runge-Kutta integration of their ODEs.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "distributed/dstring_impl.h"
#include "stickslip.h"
#include "test_random.h"

static const double pi = 3.14159265358979323846;

/* ---- 1. the quarter wave ---- */

typedef struct wave_probe {
    double phi, Z;
    long segments, bad_speed, bad_torque, rows;
    double h;
} wave_probe;

/* Bit speed 0 before L/c, then 2 phi and 0 in turns every 2L/c; surface
 * torque Z phi, then -Z phi and Z phi in turns every 2L/c. */
static int quarter_wave_row(void *user, const ss_chain_sample *s)
{
    wave_probe *p = user;
    long k = lround(s->t / p->h), m = p->segments;
    p->rows++;
    double want_bit = (k < m) ? 0.0 : (((k - m) / (2 * m)) % 2 == 0 ? 2.0 * p->phi : 0.0);
    double want_top = ((k / (2 * m)) % 2 == 0 ? 1.0 : -1.0) * p->Z * p->phi;
    if (fabs(s->bit_speed - want_bit) > 4e-16 * p->phi)
        p->bad_speed++;
    if (fabs(s->surface_torque - want_top) > 1e-15 * p->Z * p->phi)
        p->bad_torque++;
    return 0;
}

static void test_quarter_wave(void)
{
    size_t n = 401;
    ss_dstring *s = ss_dstring_create(n);
    s->step = 7.3e-4;
    for (size_t j = 0; j + 1 < n; j++)
        s->impedance[j] = 402.7;
    for (size_t k = 0; k < n; k++)
        s->md[k] = 2.3 * (double)k;
    s->drive.mode = SS_DRIVE_SPEED;
    s->drive.speed = 3.1;
    wave_probe p = {3.1, 402.7, (long)(n - 1), 0, 0, 0, s->step};
    double L_over_c = (double)(n - 1) * s->step;
    ss_dstring_options o = {10.0 * L_over_c, 1}; /* two and a half periods */
    ss_error err;
    int st = ss_dstring_run(s, &o, quarter_wave_row, &p, NULL, NULL, NULL, &err);
    CHECK(st == SS_OK, "quarter wave run: %s", err.message);
    CHECK(p.rows == 4001, "rows %ld", p.rows);
    CHECK(p.bad_speed == 0, "bit speed off the square wave (period 4L/c) at %ld samples", p.bad_speed);
    CHECK(p.bad_torque == 0, "surface torque off +-Z phi at %ld samples", p.bad_torque);
    ss_dstring_free(&s);
}

/* ---- 2. frequency equations ---- */

static double impedance_of(double od, double id, double G, double rho)
{
    return pi * (pow(od, 4) - pow(id, 4)) / 32.0 * sqrt(G * rho);
}

/* First root of f on (0, hi] by a fine scan and bisection. */
static double first_root(double (*f)(double, const double *), const double *par, double hi)
{
    double dk = hi / 20000.0, a = dk * 1e-3, fa = f(a, par);
    for (double b = a + dk; b <= hi; b += dk) {
        double fb = f(b, par);
        if ((fa > 0) != (fb > 0)) {
            for (int i = 0; i < 200; i++) {
                double m = 0.5 * (a + b), fm = f(m, par);
                if ((fm > 0) == (fa > 0)) {
                    a = m;
                    fa = fm;
                } else {
                    b = m;
                }
            }
            return 0.5 * (a + b);
        }
        a = b;
        fa = fb;
    }
    return NAN;
}

/* par: L1, L2, Z1, Z2 (one wave speed c): Z1 cos kL1 cos kL2 - Z2 sin kL1 sin kL2 */
static double two_sections(double k, const double *par)
{
    return par[2] * cos(k * par[0]) * cos(k * par[1]) - par[3] * sin(k * par[0]) * sin(k * par[1]);
}

/* par: L, Z, J, c: cos kL - J (k c) sin kL / Z */
static double pipe_and_inertia(double k, const double *par)
{
    return cos(k * par[0]) - par[2] * k * par[3] * sin(k * par[0]) / par[1];
}

static void test_frequency_equations(void)
{
    const double G = 80e9, rho = 7850.0, c = sqrt(G / rho);
    ss_section sec[2] = {{2270.0, 0.1397, 0.1214, rho, G}, {230.0, 0.2032, 0.0714, rho, G}};
    double Z1 = impedance_of(0.1397, 0.1214, G, rho), Z2 = impedance_of(0.2032, 0.0714, G, rho);
    double par[4] = {2270.0, 230.0, Z1, Z2};
    double k1 = first_root(two_sections, par, pi / 2500.0 * 1.01);
    double w[3];
    size_t found = 0;
    ss_error err;
    CHECK(ss_sections_natural_frequencies(sec, 2, 0.0, w, 3, &found, &err) == SS_OK && found == 3, "frequencies");
    CHECK_REL(w[0], k1 * c, 1e-12, "pipe + collar: tan kL1 tan kL2 = Z1/Z2");
    /* a uniform pipe with a free bit: the odd quarter waves */
    CHECK(ss_sections_natural_frequencies(sec, 1, 0.0, w, 3, &found, &err) == SS_OK && found == 3, "uniform");
    for (int m = 0; m < 3; m++)
        CHECK_REL(w[m], (2 * m + 1) * pi * c / (2.0 * 2270.0), 1e-12, "uniform pipe: (2m+1) pi c / 2L");
    /* a pipe with an inertia at the bit */
    double J = 55.0, q[4] = {2270.0, Z1, J, c};
    double kj = first_root(pipe_and_inertia, q, pi / 2270.0);
    CHECK(ss_sections_natural_frequencies(sec, 1, J, w, 1, &found, &err) == SS_OK && found == 1, "with inertia");
    CHECK_REL(w[0], kj * c, 1e-12, "pipe + bit inertia: cot kL = J w / Z");
}

/* ---- 3. the spectrum of a simulated free vibration ---- */

typedef struct series {
    double *v;
    long n, cap;
} series;

static int keep_bit_speed(void *user, const ss_chain_sample *s)
{
    series *x = user;
    if (x->n < x->cap)
        x->v[x->n++] = s->bit_speed;
    return 0;
}

/* |sum x_k hann_k e^{-i w t_k}| */
static double dft_at(const series *x, double dt, double w)
{
    double re = 0.0, im = 0.0, mean = 0.0;
    for (long k = 0; k < x->n; k++)
        mean += x->v[k] / (double)x->n;
    for (long k = 0; k < x->n; k++) {
        double hann = 0.5 - 0.5 * cos(2.0 * pi * (double)k / (double)(x->n - 1));
        re += (x->v[k] - mean) * hann * cos(w * dt * (double)k);
        im -= (x->v[k] - mean) * hann * sin(w * dt * (double)k);
    }
    return hypot(re, im);
}

static void test_simulated_spectrum(void)
{
    /* pipe 2270 m + collars 230 m, one wave speed, cells of 10 m: the grid
     * fits the sections exactly, so the free vibration is the continuous
     * string's */
    const double G = 80e9, rho = 7850.0, c = sqrt(G / rho), dx = 10.0;
    size_t n = 251;
    ss_dstring *s = ss_dstring_create(n);
    s->step = dx / c;
    double Z1 = impedance_of(0.1397, 0.1214, G, rho), Z2 = impedance_of(0.2032, 0.0714, G, rho);
    for (size_t j = 0; j + 1 < n; j++)
        s->impedance[j] = j < 227 ? Z1 : Z2;
    for (size_t k = 0; k < n; k++)
        s->md[k] = dx * (double)k;
    s->drive.mode = SS_DRIVE_SPEED;
    s->drive.speed = 2.0;
    ss_section sec[2] = {{2270.0, 0.1397, 0.1214, rho, G}, {230.0, 0.2032, 0.0714, rho, G}};
    double w1;
    size_t found;
    ss_error err;
    ss_sections_natural_frequencies(sec, 2, 0.0, &w1, 1, &found, &err);
    double T = 80.0 * 2.0 * pi / w1;
    series x = {NULL, 0, (long)(T / s->step) + 2};
    x.v = malloc((size_t)x.cap * sizeof *x.v);
    ss_dstring_options o = {T, 1};
    CHECK(ss_dstring_run(s, &o, keep_bit_speed, &x, NULL, NULL, NULL, &err) == SS_OK, "spectrum run");
    /* the peak of the windowed spectrum near w1, by golden section */
    double a = 0.9 * w1, b = 1.1 * w1, g = 0.5 * (sqrt(5.0) - 1.0);
    for (int i = 0; i < 60; i++) {
        double m1 = b - g * (b - a), m2 = a + g * (b - a);
        if (dft_at(&x, s->step, m1) > dft_at(&x, s->step, m2))
            b = m2;
        else
            a = m1;
    }
    CHECK_REL(0.5 * (a + b), w1, 1e-4, "simulated pipe + collar: spectral peak at the first root");
    free(x.v);
    ss_dstring_free(&s);
}

/* ---- 4. energy ---- */

static ss_dstring *random_string(rng *r, size_t n, int inertia_ends)
{
    ss_dstring *s = ss_dstring_create(n);
    s->step = logu(r, 1e-4, 3e-3);
    double Z = logu(r, 50.0, 3000.0);
    for (size_t j = 0; j + 1 < n; j++)
        s->impedance[j] = Z * (u01(r) < 0.1 ? logu(r, 0.3, 3.0) : 1.0);
    for (size_t k = 0; k < n; k++)
        s->md[k] = 3.0 * (double)k;
    double scale = Z * logu(r, 0.01, 3.0) / (double)n; /* contact of all cells against Z phi */
    for (size_t k = 1; k + 1 < n; k++) {
        double fs = scale * logu(r, 0.1, 10.0);
        s->contact_static[k] = fs;
        s->contact_kinetic[k] = fs * u01(r);
        s->drag[k] = u01(r) < 0.5 ? 0.0 : Z * logu(r, 1e-5, 1e-2);
    }
    s->drive.speed = logu(r, 0.2, 20.0);
    double T = Z * s->drive.speed * logu(r, 0.1, 5.0);
    s->bit.static_torque = T;
    s->bit.kinetic_torque = T * u01(r);
    s->bit_damping = u01(r) < 0.5 ? 0.0 : Z * u01(r);
    if (inertia_ends) {
        s->drive.mode = SS_DRIVE_PI;
        s->drive_inertia = logu(r, 100.0, 5000.0);
        s->drive.kp = Z * logu(r, 0.3, 30.0);
        s->drive.ki = s->drive.kp * logu(r, 0.1, 10.0);
        s->drive_damping = u01(r) < 0.5 ? 0.0 : Z * 0.1;
        s->bit_inertia = logu(r, 1.0, 500.0);
    } else {
        s->drive.mode = SS_DRIVE_SPEED;
    }
    return s;
}

/* The energy balance's residual over the largest of its terms (the band
 * law's lagged friction can do work on the string, so the work of the
 * drive alone may be small beside what was stored and dissipated). */
static double residual(const ss_dstring_summary *m)
{
    double out = m->dissipated_contact + m->dissipated_drag + m->dissipated_bit + m->dissipated_drive + m->stored;
    double scale = fmax(fmax(fabs(m->work_in), m->stored),
                        fmax(fmax(fabs(m->dissipated_contact), fabs(m->dissipated_bit)),
                             fmax(m->dissipated_drag, m->dissipated_drive)));
    return (m->work_in - out) / fmax(scale, 1e-300);
}

static void test_energy_exact(void)
{
    rng r = {0x5eed0011};
    int cases = UNDER_VALGRIND() ? 10 : 200;
    double worst = 0.0;
    long breakaways = 0;
    for (int c = 0; c < cases; c++) {
        size_t n = 3 + (size_t)(u01(&r) * 200.0);
        ss_dstring *s = random_string(&r, n, 0);
        s->stick_speed = (c % 4 == 3) ? logu(&r, 0.01, 1.0) : 0.0; /* the band law too */
        ss_dstring_options o = {2000.0 * s->step, 7};
        ss_dstring_summary m;
        ss_error err;
        int st = ss_dstring_run(s, &o, NULL, NULL, NULL, NULL, &m, &err);
        CHECK(st == SS_OK, "random string %d: %s", c, err.message);
        worst = fmax(worst, fabs(residual(&m)));
        breakaways += m.breakaways;
        ss_dstring_free(&s);
    }
    CHECK(worst <= 1e-11, "massless ends: energy balance off by %.3g of the work", worst);
    CHECK(breakaways > 0, "the random strings never broke away at the bit");
}

/* A uniform string on n segments whose physics does not depend on n. */
static ss_dstring *uniform_string(size_t segments, double h_total)
{
    size_t n = segments + 1;
    ss_dstring *s = ss_dstring_create(n);
    s->step = h_total / (double)segments;
    for (size_t j = 0; j < segments; j++)
        s->impedance[j] = 400.0;
    for (size_t k = 0; k < n; k++)
        s->md[k] = (double)k;
    for (size_t k = 1; k + 1 < n; k++) {
        s->contact_static[k] = 9000.0 / (double)(n - 2);
        s->contact_kinetic[k] = 6000.0 / (double)(n - 2);
        s->drag[k] = 40.0 / (double)(n - 2);
    }
    s->drive.mode = SS_DRIVE_PI;
    s->drive.speed = 3.0;
    s->drive_inertia = 2900.0;
    s->drive.kp = 400.0;
    s->drive.ki = 4000.0;
    s->bit_inertia = 40.0;
    s->bit.static_torque = 3000.0;
    s->bit.kinetic_torque = 2000.0;
    return s;
}

static void test_energy_order(void)
{
    double res[3];
    for (int i = 0; i < 3; i++) {
        ss_dstring *s = uniform_string((size_t)200 << i, 0.8);
        ss_dstring_options o = {20.0, 1000};
        ss_dstring_summary m;
        ss_error err;
        CHECK(ss_dstring_run(s, &o, NULL, NULL, NULL, NULL, &m, &err) == SS_OK, "uniform run: %s", err.message);
        res[i] = fabs(residual(&m));
        ss_dstring_free(&s);
    }
    CHECK(res[0] < 1e-3, "inertia ends: energy balance off by %.3g at 200 cells", res[0]);
    /* the scheme counts the energy of the waves as packets held for a step,
     * which the ends' continuous output is not: the balance closes at first
     * order in the step (docs/distributed.md) */
    CHECK(res[1] < 0.6 * res[0] && res[2] < 0.6 * res[1],
          "inertia ends: the balance closes at first order (%.3g, %.3g, %.3g)", res[0], res[1], res[2]);
}

/* ---- 5. the closed-form end steps against Runge-Kutta ---- */

/* RK4 of y' = f(s, y) for 2 states over [0, h] in m steps. */
typedef void (*ode2)(const void *par, double s, const double *y, double *dy);

static void rk4(ode2 f, const void *par, double h, int m, double *y)
{
    double dt = h / m;
    for (int i = 0; i < m; i++) {
        double s = dt * i, k1[2], k2[2], k3[2], k4[2], t[2];
        f(par, s, y, k1);
        for (int j = 0; j < 2; j++)
            t[j] = y[j] + 0.5 * dt * k1[j];
        f(par, s + 0.5 * dt, t, k2);
        for (int j = 0; j < 2; j++)
            t[j] = y[j] + 0.5 * dt * k2[j];
        f(par, s + 0.5 * dt, t, k3);
        for (int j = 0; j < 2; j++)
            t[j] = y[j] + dt * k3[j];
        f(par, s + dt, t, k4);
        for (int j = 0; j < 2; j++)
            y[j] += dt / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
    }
}

typedef struct drive_ode {
    double J, kp, ki, phi, Z, cd, b0, b1, h;
} drive_ode;

/* J w' = kp (phi - w) + ki I - (b(s) + Z w) - cd w, I' = phi - w */
static void drive_rhs(const void *par, double s, const double *y, double *dy)
{
    const drive_ode *d = par;
    double b = d->b0 + (d->b1 - d->b0) * s / d->h;
    dy[0] = (d->kp * (d->phi - y[0]) + d->ki * y[1] - (b + d->Z * y[0]) - d->cd * y[0]) / d->J;
    dy[1] = d->phi - y[0];
}

typedef struct bit_ode {
    double J, Z, F, a0, a1, h;
} bit_ode;

/* J w' = a(s) - Z w - F (sigma folded into F) */
static void bit_rhs(const void *par, double s, const double *y, double *dy)
{
    const bit_ode *b = par;
    dy[0] = (b->a0 + (b->a1 - b->a0) * s / b->h - b->Z * y[0] - b->F) / b->J;
    dy[1] = y[0];
}

static void test_end_steps(void)
{
    rng r = {0xab12cd34};
    double worst_drive = 0.0, worst_bit = 0.0, worst_angle = 0.0;
    long slips = 0;
    for (int c = 0; c < 300; c++) {
        ss_dstring *s = ss_dstring_create(3);
        s->step = logu(&r, 1e-5, 1e-2);
        s->impedance[0] = s->impedance[1] = logu(&r, 50.0, 3000.0);
        s->drive.mode = SS_DRIVE_PI;
        s->drive.speed = logu(&r, 0.1, 20.0);
        s->drive_inertia = logu(&r, 10.0, 5000.0);
        s->drive.kp = s->impedance[0] * logu(&r, 0.1, 100.0);
        s->drive.ki = s->drive.kp * logu(&r, 0.01, 100.0);
        s->drive_damping = s->impedance[0] * u01(&r);
        ss_drive_map dm;
        ss_dstring_drive_map(s, &dm);
        double x[2] = {s->drive.speed * (2.0 * u01(&r) - 0.5), logu(&r, 1e-3, 1.0)};
        double b0 = s->impedance[0] * s->drive.speed * (2.0 * u01(&r) - 1.0), b1 = b0 * (1.0 + 0.1 * u01(&r));
        drive_ode d = {s->drive_inertia, s->drive.kp, s->drive.ki, s->drive.speed, s->impedance[0], s->drive_damping,
                       b0, b1, s->step};
        double y[2] = {x[0], x[1]};
        rk4(drive_rhs, &d, s->step, 2000, y);
        ss_drive_state ds = {x[0], x[1], 0, 0, 0.0, 0.0, 0.0};
        ss_drive_out dout;
        CHECK(ss_dstring_drive_advance(&dm, &ds, 0.0, b0, b1, &dout) == SS_OK, "drive step");
        x[0] = ds.w;
        x[1] = ds.z;
        worst_drive = fmax(worst_drive, fabs(x[0] - y[0]) / (fabs(y[0]) + s->drive.speed));
        worst_drive = fmax(worst_drive, fabs(x[1] - y[1]) / (fabs(y[1]) + s->drive.speed * s->step));

        /* the bit in slip through a whole step (no switch) */
        double Z = s->impedance[0], J = logu(&r, 0.1, 1000.0), Fk = Z * logu(&r, 0.01, 10.0);
        double C = u01(&r) < 0.5 ? 0.0 : Z * u01(&r);
        ss_bit_node bn = {J, Z + C, Fk * 1.5, Fk, s->step, NULL};
        double w = logu(&r, 0.5, 20.0), a0 = Z * w + Fk * logu(&r, 0.5, 3.0), a1 = a0 * (1.0 + 0.2 * (u01(&r) - 0.5));
        int sigma = 1;
        ss_bit_step out;
        double wb = w;
        CHECK(ss_dstring_bit_step(&bn, &wb, &sigma, a0, a1, &out) == SS_OK, "bit step");
        bit_ode bo = {J, Z + C, Fk, a0, a1, s->step};
        double z[2] = {w, 0.0};
        rk4(bit_rhs, &bo, s->step, 2000, z);
        if (sigma == 1 && z[0] > 0.0) {
            slips++;
            worst_bit = fmax(worst_bit, fabs(wb - z[0]) / w);
            worst_angle = fmax(worst_angle, fabs(out.angle - z[1]) / (w * s->step));
        }
        ss_dstring_free(&s);
    }
    CHECK(worst_drive < 1e-11, "drive's one-step map vs RK4: %.3g", worst_drive);
    CHECK(slips > 100, "only %ld slipping bit steps", slips);
    CHECK(worst_bit < 1e-11, "bit speed over a slip step vs RK4: %.3g", worst_bit);
    CHECK(worst_angle < 1e-11, "bit angle over a slip step vs RK4: %.3g", worst_angle);
}

/* The Runge-Kutta path of a speed-dependent law against the closed form:
 * the exponential law with T_S = T_K is Coulomb's, so a bit slipping or
 * stopping inside a step must come out as the closed form says. */
static void test_law_path(void)
{
    rng r = {0x77aa5511};
    double worst = 0.0, worst_angle = 0.0;
    int stops = 0;
    for (int c = 0; c < 300; c++) {
        double Z = logu(&r, 50.0, 3000.0), J = logu(&r, 0.5, 500.0), F = Z * logu(&r, 0.05, 5.0);
        double h = (c % 2) ? 10.0 * J / Z : logu(&r, 1e-4, 1e-2); /* odd cases: long enough to stop in */
        ss_friction law = {.law = &ss_friction_exponential, .static_torque = F, .kinetic_torque = F, .stribeck_speed = logu(&r, 0.1, 10.0)};
        ss_bit_node closed = {J, Z, F, F, h, NULL}, numeric = {J, Z, F, F, h, &law};
        double w0 = logu(&r, 0.01, 10.0);
        double a0 = (c % 2) ? 0.5 * F : F + Z * w0 * (2.0 * u01(&r) - 0.5), a1 = a0 * (1.0 + 0.3 * (u01(&r) - 0.5));
        double wc = w0, wn = w0;
        int sc = 1, sn = 1;
        ss_bit_step oc, on;
        CHECK(ss_dstring_bit_step(&closed, &wc, &sc, a0, a1, &oc) == SS_OK, "closed step");
        CHECK(ss_dstring_bit_step(&numeric, &wn, &sn, a0, a1, &on) == SS_OK, "law step");
        CHECK(sc == sn, "case %d: the law's path ends in state %d, the closed form in %d", c, sn, sc);
        stops += sc == 0;
        worst = fmax(worst, fabs(wn - wc) / w0);
        worst_angle = fmax(worst_angle, fabs(on.angle - oc.angle) / (w0 * h));
    }
    CHECK(stops > 100, "only %d steps ended stuck", stops);
    /* RK4 substeps of 1/128 of the bit's time scale (dstring_ends.c) */
    CHECK(worst < 1e-9, "law path vs closed form: speed off by %.3g", worst);
    CHECK(worst_angle < 1e-8, "law path vs closed form: angle off by %.3g of w0 h", worst_angle);
}

/* A bit slowing to a stop inside a step: stuck at its end (|a1| <= Fs),
 * speed exactly 0, its angle that of the closed form up to the stop. */
static void test_bit_stop(void)
{
    ss_bit_node bn = {20.0, 400.0, 900.0, 600.0, 0.1, NULL}; /* it stops after about 0.039 s */
    double w = 0.3, a0 = 500.0, a1 = 480.0; /* a - Fk < 0: it decelerates */
    int sigma = 1;
    ss_bit_step out;
    CHECK(ss_dstring_bit_step(&bn, &w, &sigma, a0, a1, &out) == SS_OK, "bit stop");
    CHECK(sigma == 0 && w == 0.0, "the bit sticks inside the step (sigma %d, w %g)", sigma, w);
    /* the stop time from RK4 with fine steps, then the angle to it */
    double z[2] = {0.3, 0.0}, last[2] = {0.3, 0.0};
    int m = 200000;
    for (int i = 0; i < m; i++) {
        last[0] = z[0];
        last[1] = z[1];
        double s0 = 0.1 * i / m; /* a(s) from s0 on, over one RK4 step of 0.1/m */
        bit_ode piece = {20.0, 400.0, 600.0, a0 + (a1 - a0) * s0 / 0.1, a0 + (a1 - a0) * (s0 + 0.1 / m) / 0.1, 0.1 / m};
        rk4(bit_rhs, &piece, 0.1 / m, 1, z);
        if (z[0] <= 0.0)
            break;
    }
    double frac = last[0] / (last[0] - z[0]); /* linear within the last tiny step */
    double angle = last[1] + frac * (z[1] - last[1]);
    CHECK_REL(out.angle, angle, 1e-8, "angle turned until the stop");
    CHECK_REL(out.dissipated, 600.0 * angle, 1e-8, "friction work until the stop");
}

/* ---- 6. the sliding certificate's premise: passivity ---- */

/* While every node with contact and the bit slide forward, the energy of
 * the deviation from the steady sliding state (dstring_certify.c) never
 * grows from one step to the next: checked at every step of runs of random
 * strings with inertia ends, PI drives and speed drives, against the
 * deviation energy computed here from the state itself. */
typedef struct passivity {
    const ss_dstring *s;
    ss_dstring_certificate c;
    double e_prev;
    int prev_sliding;
    long pairs;
    double worst; /* largest (E(m) - E(m-1)) / E(m-1) */
} passivity;

static int all_sliding(const ss_dstring *s, const ss_dstring_probe *p)
{
    for (size_t k = 1; k + 1 < s->nodes; k++)
        if (s->contact_static[k] > 0.0 && p->state[k] != 1.0)
            return 0;
    return !(s->bit.static_torque > 0.0 && p->bit_sigma != 1);
}

static int energy_step(void *user, const ss_dstring_probe *p)
{
    passivity *t = user;
    const ss_dstring *s = t->s;
    const ss_dstring_certificate *c = &t->c;
    size_t n = s->nodes;
    double W = c->speed, e = 0.0;
    for (size_t j = 0; j + 1 < n; j++) {
        double Z = s->impedance[j], da = p->a[j] - (c->tau[j] + Z * W), db = p->b[j + 1] - (c->tau[j] - Z * W);
        e += s->step * (da * da + db * db) / (4.0 * Z);
    }
    if (s->drive.mode != SS_DRIVE_SPEED) {
        double dw = p->drive[0] - W, di = p->drive[1] - c->integral;
        e += 0.5 * s->drive_inertia * dw * dw + 0.5 * c->drive_ki * di * di;
    }
    if (s->bit_inertia > 0.0)
        e += 0.5 * s->bit_inertia * (p->bit_speed - W) * (p->bit_speed - W);
    int sliding = all_sliding(s, p);
    if (sliding && t->prev_sliding && t->e_prev > 0.0) {
        t->pairs++;
        t->worst = fmax(t->worst, (e - t->e_prev) / t->e_prev);
    }
    t->prev_sliding = sliding;
    t->e_prev = e;
    return 0;
}

static void test_passivity(void)
{
    rng r = {0x5eed0077};
    int cases = UNDER_VALGRIND() ? 6 : 60;
    long pairs = 0;
    double worst = -INFINITY;
    for (int c = 0; c < cases; c++) {
        ss_dstring *s = random_string(&r, 20 + (size_t)(u01(&r) * 60.0), c % 2);
        /* fast enough that the string slides most of the time */
        s->drive.speed *= 4.0;
        passivity t;
        memset(&t, 0, sizeof t);
        t.s = s;
        t.worst = -INFINITY;
        if (ss_dstring_certificate_init(s, &t.c) || !t.c.ready) {
            ss_dstring_certificate_free(&t.c);
            ss_dstring_free(&s);
            continue;
        }
        ss_dstring_options o = {4000.0 * s->step, 1000000};
        ss_error err;
        CHECK(ss_dstring_run_probed(s, &o, NULL, NULL, NULL, NULL, energy_step, &t, NULL, &err) == SS_OK,
              "passivity run %d", c);
        pairs += t.pairs;
        worst = fmax(worst, t.worst);
        ss_dstring_certificate_free(&t.c);
        ss_dstring_free(&s);
    }
    printf("passivity: %ld steps while sliding, worst relative growth of the deviation energy %.3g\n", pairs, worst);
    CHECK(pairs > 10000, "enough sliding steps (%ld)", pairs);
    CHECK(worst <= 1e-12, "the deviation energy never grows while sliding (worst %.3g)", worst);
}

int main(void)
{
    test_quarter_wave();
    test_frequency_equations();
    test_simulated_spectrum();
    test_energy_exact();
    test_energy_order();
    test_end_steps();
    test_bit_stop();
    test_law_path();
    test_passivity();
    return check_report("test_dstring");
}
