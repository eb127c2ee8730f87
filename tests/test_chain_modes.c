/*
 * Natural frequencies of the lumped string (ss_chain_natural_frequencies)
 * against closed forms for 2 and 3 nodes and against the continuous string,
 * whose frequency equation is derived here independently of the library.
 * `test_chain_modes -v` prints the convergence table.
 *
 * Continuous string. Sections j = 1..S top to bottom, each uniform: length
 * L_j, density rho_j, shear modulus G_j, J_p,j = pi (D^4 - d^4) / 32. In a
 * section the twist angle theta(x, t) obeys rho J_p theta_tt = (G J_p
 * theta_x)_x. The internal torque is T = G J_p theta_x: the net torque on a
 * slice [x1, x2] is T(x2) - T(x1), so the string below a cut at x acts on
 * the part above with +T(x), the part above on the part below with -T(x).
 * A mode theta = Theta(x) cos(omega t) has Theta'' + k^2 Theta = 0 with
 *     k = omega sqrt(rho / G)   (per section),
 * so in local coordinate s in [0, L_j] of a section, with Z = G J_p k,
 *     Theta(s) = Theta0 cos(k s) + T0 sin(k s) / Z,
 *     T(s)     = -Z Theta0 sin(k s) + T0 cos(k s),
 * i.e. (Theta, T) at the section's foot = P_j (Theta, T) at its head,
 *     P_j = [[cos(k L), sin(k L) / Z], [-Z sin(k L), cos(k L)]].
 * Theta and T are continuous at a junction, so (Theta, T)(L) = P_S ... P_1
 * (Theta, T)(0). (sin(kL)/Z = L sinc(kL)/(G J_p) and Z sin(kL) are finite
 * at k -> 0: the function below is entire in omega, no poles.)
 * Top (x = 0):
 *   fixed (drive at constant speed; theta_0 = omega_0 t has no modal part):
 *       Theta(0) = 0, start vector (Theta, T) = (0, 1);
 *   drive inertia J_d, free: J_d theta_tt(0) = +T(0) (the string below
 *       acts with +T), so -J_d omega^2 Theta(0) = T(0): start (1, -J_d omega^2).
 * Bottom (x = L):
 *   free with bit inertia J_b (J_b = 0: plain free end): the string above
 *       acts on the bit with -T(L): J_b theta_tt(L) = -T(L), so
 *       -J_b omega^2 Theta(L) = -T(L):  f(omega) = T(L) - J_b omega^2 Theta(L);
 *   stuck: f(omega) = Theta(L).
 * The natural frequencies are the positive roots of f. (Top with J_d and
 * bit free: omega = 0 is a root, the rigid turn; the scan starts above it:
 * f ~ -omega^2 (J_d + J_string + J_b) near 0.) Checks: one section, top
 * fixed, bit free: f = cos(kL), omega = (2j - 1) pi c / (2L); stuck:
 * f = sin(kL)/Z, omega = j pi c / L.
 * Roots: scan omega in steps h = (pi / tau) / 64, tau = sum L sqrt(rho/G)
 * (the travel time; pi / tau is the mean root spacing), bisect every sign
 * change to |b - a| <= 1e-15 b; then scan again with h / 16 over the same
 * range and require the same number of sign changes (no root skipped
 * between two close roots).
 *
 * The lumped string (ss_chain_from_sections: elements by travel time, half
 * of each element's inertia at each of its two nodes, J_d at node 0, J_b at
 * the bit node) with the same ends: top fixed removes node 0, bit stuck the
 * bit node. Its first three frequencies must approach the continuous ones:
 * relative error <= 0.1 % at N = 200 elements and O(1/N^2): error(N) /
 * error(2N) near 4. The ratio is checked to 4 -+ 0.05 with N = 150 -> 300
 * -> 600, where both strings' shares are exact (the paper's collar is 1/15
 * of the travel time; the mixed string is built in ratios 9 : 4 : 1 : 1);
 * with the largest-remainder shares of other N the element lengths jitter
 * and the ratio with them (checked to 4 -+ 1 over N = 50 -> 400).
 *
 * Closed forms: 2 nodes, spring k: top fixed, bit free omega^2 = k/J1; top
 * free, bit fixed k/J0; both free k (1/J0 + 1/J1) (plus the rigid mode, left
 * out); both fixed: no mode. 3 nodes, springs k0, k1: the 2x2 problems
 *   top fixed, bit free: M = diag(J1, J2), K = [[k0 + k1, -k1], [-k1, k1]]:
 *       lambda^2 - tr lambda + det = 0, tr = (k0 + k1)/J1 + k1/J2,
 *       det = k0 k1 / (J1 J2);
 *   top free, bit fixed: tr = k0/J0 + (k0 + k1)/J1, det = k0 k1 / (J0 J1);
 *   both fixed: lambda = (k0 + k1) / J1;
 *   both free: det(K - lambda M) = -lambda (lambda^2 - tr lambda + det) with
 *       tr = k0 (1/J0 + 1/J1) + k1 (1/J1 + 1/J2),
 *       det = k0 k1 (J0 + J1 + J2) / (J0 J1 J2).
 */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "stickslip/chain/chain.h"

static const double PI = 3.14159265358979323846;
static int verbose = 0;

typedef struct ends {
    int top;         /* SS_END_FIXED / SS_END_FREE */
    int bit;
    double j_drive;  /* used when top is free */
    double j_bit;    /* used when bit is free */
    const char *name;
} ends;

static double polar(const ss_section *s)
{
    return PI * (pow(s->od, 4) - pow(s->id, 4)) / 32.0;
}

/* f(omega) of the header. */
static double freq_fn(const ss_section *sec, size_t n, const ends *e, double w)
{
    double th, t;
    if (e->top == SS_END_FIXED) {
        th = 0.0;
        t = 1.0;
    } else {
        th = 1.0;
        t = -e->j_drive * w * w;
    }
    for (size_t j = 0; j < n; j++) {
        double k = w * sqrt(sec[j].density / sec[j].shear_modulus);
        double z = sec[j].shear_modulus * polar(&sec[j]) * k;
        double c = cos(k * sec[j].length), s = sin(k * sec[j].length);
        double th2 = c * th + s / z * t;
        double t2 = -z * s * th + c * t;
        /* Scale to keep the vector O(1) (a common factor does not move roots). */
        double big = fmax(fabs(th2) * z, fabs(t2));
        th = th2 / big;
        t = t2 / big;
    }
    return e->bit == SS_END_FIXED ? th : t - e->j_bit * w * w * th;
}

static double bisect(const ss_section *sec, size_t n, const ends *e, double a, double b)
{
    double fa = freq_fn(sec, n, e, a);
    for (int it = 0; it < 200 && b - a > 1e-15 * b; it++) {
        double m = 0.5 * (a + b);
        double fm = freq_fn(sec, n, e, m);
        if (fm == 0.0)
            return m;
        if ((fm < 0.0) == (fa < 0.0)) {
            a = m;
            fa = fm;
        } else {
            b = m;
        }
    }
    return 0.5 * (a + b);
}

static int sign_changes(const ss_section *sec, size_t n, const ends *e, double h, double w_end)
{
    int count = 0;
    double w = 1e-3 * h, f = freq_fn(sec, n, e, w);
    for (long i = 1;; i++) {
        double w2 = 1e-3 * h + (double)i * h;
        if (w2 > w_end)
            break;
        double f2 = freq_fn(sec, n, e, w2);
        if ((f2 < 0.0) != (f < 0.0))
            count++;
        w = w2;
        f = f2;
    }
    (void)w;
    return count;
}

/* The first `want` roots of f; returns how many were found (want unless the scan failed). */
static int continuous_roots(const ss_section *sec, size_t n, const ends *e, double *root, int want)
{
    double tau = 0.0;
    for (size_t j = 0; j < n; j++)
        tau += sec[j].length * sqrt(sec[j].density / sec[j].shear_modulus);
    double h = PI / tau / 64.0;
    int got = 0;
    double w = 1e-3 * h, f = freq_fn(sec, n, e, w);
    for (long i = 1; got < want && i < 100000; i++) {
        double w2 = 1e-3 * h + (double)i * h, f2 = freq_fn(sec, n, e, w2);
        if ((f2 < 0.0) != (f < 0.0))
            root[got++] = bisect(sec, n, e, w, w2);
        w = w2;
        f = f2;
    }
    if (got == want) {
        double w_end = root[want - 1] + h; /* past the grid point after the last root */
        int coarse = sign_changes(sec, n, e, h, w_end), fine = sign_changes(sec, n, e, h / 16.0, w_end);
        CHECK(coarse == want && fine == want, "%s: %d roots with step h, %d with h/16 up to %g (want %d)", e->name,
              coarse, fine, w_end, want);
    }
    return got;
}

static int lumped(const ss_section *sec, size_t n, size_t elements, const ends *e, double *w, size_t count)
{
    ss_chain *c = NULL;
    ss_error err = {0};
    size_t found = 0;
    int st = ss_chain_from_sections(sec, n, elements, e->top == SS_END_FREE ? e->j_drive : 0.0,
                                    e->bit == SS_END_FREE ? e->j_bit : 0.0, &c, &err);
    CHECK(st == SS_OK, "from_sections: %s", err.message);
    if (st)
        return 0;
    st = ss_chain_natural_frequencies(c, e->top, e->bit, w, count, &found, &err);
    CHECK(st == SS_OK && found == count, "%s, N = %zu: status %d, found %zu: %s", e->name, elements, st, found,
          err.message);
    ss_chain_free(&c);
    return st == SS_OK && found == count;
}

static void convergence(const char *string_name, const ss_section *sec, size_t n, const ends *e)
{
    double exact[3];
    if (continuous_roots(sec, n, e, exact, 3) != 3) {
        CHECK(0, "%s / %s: the scan did not find 3 roots", string_name, e->name);
        return;
    }
    if (verbose)
        printf("%s, %s: continuous omega = %.12g %.12g %.12g rad/s\n", string_name, e->name, exact[0], exact[1],
               exact[2]);
    /* N = 200 and the doubling sequence 150 .. 1200. */
    const size_t grid[] = {25, 50, 100, 200, 400, 800, 150, 300, 600, 1200};
    double rel[10][3];
    for (size_t g = 0; g < 10; g++) {
        double w[3];
        if (!lumped(sec, n, grid[g], e, w, 3))
            return;
        for (int m = 0; m < 3; m++)
            rel[g][m] = (w[m] - exact[m]) / exact[m];
        if (verbose)
            printf("  N = %4zu  rel. error %+.3e %+.3e %+.3e\n", grid[g], rel[g][0], rel[g][1], rel[g][2]);
    }
    if (verbose) {
        printf("  ratios e(N)/e(2N), N = 25..400:");
        for (size_t g = 0; g + 1 < 6; g++)
            printf(" [%.3f %.3f %.3f]", rel[g][0] / rel[g + 1][0], rel[g][1] / rel[g + 1][1],
                   rel[g][2] / rel[g + 1][2]);
        printf("\n  ratios, N = 150..1200:");
        for (size_t g = 6; g + 1 < 10; g++)
            printf(" [%.3f %.3f %.3f]", rel[g][0] / rel[g + 1][0], rel[g][1] / rel[g + 1][1],
                   rel[g][2] / rel[g + 1][2]);
        printf("\n");
    }
    char what[160];
    for (int m = 0; m < 3; m++) {
        snprintf(what, sizeof what, "%s / %s: mode %d rel. error at N = 200", string_name, e->name, m + 1);
        CHECK_CLOSE(rel[3][m], 0.0, 1e-3, what);
        /* Exact shares: 150 -> 300 -> 600. (600 -> 1200 is only printed: at
         * N = 1200 dstev's absolute accuracy, about eps lambda_max, is
         * ~1e-9 of omega_1, a few % of the discretisation error left.) */
        for (size_t g = 6; g + 1 < 9; g++) {
            double ratio = rel[g][m] / rel[g + 1][m];
            snprintf(what, sizeof what, "%s / %s: mode %d error ratio N = %zu -> %zu", string_name, e->name, m + 1,
                     grid[g], grid[g + 1]);
            CHECK_CLOSE(ratio, 4.0, 0.05, what);
        }
        /* Other doublings, 50 .. 400 (shares by largest remainder, element
         * lengths jitter): still second order, ratio within 4 -+ 1. */
        for (size_t g = 1; g + 1 < 6; g++) {
            double ratio = rel[g][m] / rel[g + 1][m];
            snprintf(what, sizeof what, "%s / %s: mode %d error ratio N = %zu -> %zu", string_name, e->name, m + 1,
                     grid[g], grid[g + 1]);
            CHECK_CLOSE(ratio, 4.0, 1.0, what);
        }
    }
}

/* Sanity of the reference: one uniform section, closed-form roots. */
static void test_reference_uniform(void)
{
    ss_section s = {3000.0, 0.127, 0.1086, 7850.0, 80e9};
    double c = sqrt(s.shear_modulus / s.density), r[3];
    ends ff = {SS_END_FIXED, SS_END_FREE, 0.0, 0.0, "uniform fixed/free"};
    ends fs = {SS_END_FIXED, SS_END_FIXED, 0.0, 0.0, "uniform fixed/stuck"};
    if (continuous_roots(&s, 1, &ff, r, 3) == 3)
        for (int j = 0; j < 3; j++)
            CHECK_REL(r[j], (2 * j + 1) * PI * c / (2 * s.length), 1e-14, "uniform fixed/free root");
    if (continuous_roots(&s, 1, &fs, r, 3) == 3)
        for (int j = 0; j < 3; j++)
            CHECK_REL(r[j], (j + 1) * PI * c / s.length, 1e-14, "uniform fixed/stuck root");
}

static void test_convergence(void)
{
    /* The paper's string (src/config/paper_case.c): 2800 m drill pipe over 200 m of collars. */
    const ss_section paper[] = {
        {2800.0, 0.127, 0.1086, 7850.0, 80e9},
        {200.0, 0.1651, 0.0572, 7850.0, 80e9},
    };
    /* Aluminium pipe over titanium pipe over steel heavy-weight pipe and
     * collars, the lengths set for travel times 0.45, 0.20, 0.05, 0.05 s
     * (9 : 4 : 1 : 1, so the shares are exact at N = 150, 300, 600):
     * about 1389 m, 608 m, 160 m and 160 m. */
    ss_section mixed[] = {
        {0.45, 0.147, 0.121, 2780.0, 26.5e9},
        {0.20, 0.127, 0.1016, 4430.0, 41e9},
        {0.05, 0.127, 0.0762, 7850.0, 80e9},
        {0.05, 0.2032, 0.0714, 7850.0, 80e9},
    };
    for (size_t j = 0; j < 4; j++)
        mixed[j].length *= sqrt(mixed[j].shear_modulus / mixed[j].density);
    const ends cases[] = {
        {SS_END_FIXED, SS_END_FREE, 0.0, 0.0, "top fixed / bit free"},
        {SS_END_FIXED, SS_END_FIXED, 0.0, 0.0, "top fixed / bit stuck"},
        {SS_END_FREE, SS_END_FREE, 500.0, 50.0, "drive 500 kg m^2 / bit free, 50 kg m^2"},
        {SS_END_FIXED, SS_END_FREE, 0.0, 50.0, "top fixed / bit free, 50 kg m^2"},
        {SS_END_FREE, SS_END_FIXED, 500.0, 0.0, "drive 500 kg m^2 / bit stuck"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        convergence("paper", paper, 2, &cases[i]);
        convergence("mixed", mixed, 4, &cases[i]);
    }
}

/* Stable roots of lambda^2 - tr lambda + det = 0 (both positive). */
static void quadratic(double tr, double det, double *lo, double *hi)
{
    *hi = 0.5 * (tr + sqrt(tr * tr - 4.0 * det));
    *lo = det / *hi;
}

static void test_closed_forms(void)
{
    ss_error err = {0};
    double w[4];
    size_t found = 99;
    /* 2 nodes. */
    ss_chain *c = ss_chain_create(2);
    double J0 = 3.0, J1 = 0.7, k = 1234.5;
    c->inertia[0] = J0;
    c->inertia[1] = J1;
    c->stiffness[0] = k;
    CHECK(ss_chain_natural_frequencies(c, SS_END_FIXED, SS_END_FREE, w, 4, &found, &err) == SS_OK && found == 1,
          "2 nodes fixed/free: found %zu", found);
    CHECK_REL(w[0], sqrt(k / J1), 1e-14, "2 nodes fixed/free");
    CHECK(ss_chain_natural_frequencies(c, SS_END_FREE, SS_END_FIXED, w, 4, &found, &err) == SS_OK && found == 1,
          "2 nodes free/fixed: found %zu", found);
    CHECK_REL(w[0], sqrt(k / J0), 1e-14, "2 nodes free/fixed");
    CHECK(ss_chain_natural_frequencies(c, SS_END_FREE, SS_END_FREE, w, 4, &found, &err) == SS_OK && found == 1,
          "2 nodes free/free (rigid mode out): found %zu", found);
    CHECK_REL(w[0], sqrt(k * (1.0 / J0 + 1.0 / J1)), 1e-14, "2 nodes free/free");
    found = 99;
    CHECK(ss_chain_natural_frequencies(c, SS_END_FIXED, SS_END_FIXED, w, 4, &found, &err) == SS_OK && found == 0,
          "2 nodes fixed/fixed: found %zu", found);
    /* Under a constant-speed drive inertia[0] is unused and may be 0. */
    c->inertia[0] = 0.0;
    CHECK(ss_chain_natural_frequencies(c, SS_END_FIXED, SS_END_FREE, w, 4, &found, &err) == SS_OK && found == 1,
          "2 nodes, inertia[0] = 0, top fixed: %s", err.message);
    ss_chain_free(&c);

    /* 3 nodes. */
    c = ss_chain_create(3);
    double j[3] = {40.0, 2.5, 9.0}, k0 = 5.0e4, k1 = 1.7e3, lo, hi;
    memcpy(c->inertia, j, sizeof j);
    c->stiffness[0] = k0;
    c->stiffness[1] = k1;
    quadratic((k0 + k1) / j[1] + k1 / j[2], k0 * k1 / (j[1] * j[2]), &lo, &hi);
    CHECK(ss_chain_natural_frequencies(c, SS_END_FIXED, SS_END_FREE, w, 4, &found, &err) == SS_OK && found == 2,
          "3 nodes fixed/free: found %zu", found);
    CHECK_REL(w[0], sqrt(lo), 1e-13, "3 nodes fixed/free, mode 1");
    CHECK_REL(w[1], sqrt(hi), 1e-13, "3 nodes fixed/free, mode 2");
    quadratic(k0 / j[0] + (k0 + k1) / j[1], k0 * k1 / (j[0] * j[1]), &lo, &hi);
    CHECK(ss_chain_natural_frequencies(c, SS_END_FREE, SS_END_FIXED, w, 4, &found, &err) == SS_OK && found == 2,
          "3 nodes free/fixed: found %zu", found);
    CHECK_REL(w[0], sqrt(lo), 1e-13, "3 nodes free/fixed, mode 1");
    CHECK_REL(w[1], sqrt(hi), 1e-13, "3 nodes free/fixed, mode 2");
    CHECK(ss_chain_natural_frequencies(c, SS_END_FIXED, SS_END_FIXED, w, 4, &found, &err) == SS_OK && found == 1,
          "3 nodes fixed/fixed: found %zu", found);
    CHECK_REL(w[0], sqrt((k0 + k1) / j[1]), 1e-14, "3 nodes fixed/fixed");
    quadratic(k0 * (1.0 / j[0] + 1.0 / j[1]) + k1 * (1.0 / j[1] + 1.0 / j[2]),
              k0 * k1 * (j[0] + j[1] + j[2]) / (j[0] * j[1] * j[2]), &lo, &hi);
    CHECK(ss_chain_natural_frequencies(c, SS_END_FREE, SS_END_FREE, w, 4, &found, &err) == SS_OK && found == 2,
          "3 nodes free/free (rigid mode out): found %zu", found);
    CHECK_REL(w[0], sqrt(lo), 1e-13, "3 nodes free/free, mode 1");
    CHECK_REL(w[1], sqrt(hi), 1e-13, "3 nodes free/free, mode 2");
    /* count below what is available: the lowest only, the rest untouched. */
    w[1] = -7.0;
    CHECK(ss_chain_natural_frequencies(c, SS_END_FREE, SS_END_FREE, w, 1, &found, &err) == SS_OK && found == 1,
          "3 nodes, count 1: found %zu", found);
    CHECK_REL(w[0], sqrt(lo), 1e-13, "3 nodes free/free, count 1");
    CHECK(w[1] == -7.0, "omega[1] written with count 1: %g", w[1]);
    ss_chain_free(&c);
}

/* A chain fresh from ss_chain_from_sections has no drive or friction set:
 * ss_chain_check rejects it, the frequencies do not need them. */
static void test_no_drive_needed(void)
{
    const ss_section s = {1000.0, 0.127, 0.1086, 7850.0, 80e9};
    ss_chain *c = NULL;
    ss_error err = {0};
    double w[2];
    size_t found = 0;
    CHECK(ss_chain_from_sections(&s, 1, 10, 0.0, 0.0, &c, &err) == SS_OK, "from_sections: %s", err.message);
    if (!c)
        return;
    CHECK(ss_chain_check(c, &err) != SS_OK, "ss_chain_check accepted an unset drive");
    CHECK(ss_chain_natural_frequencies(c, SS_END_FIXED, SS_END_FREE, w, 2, &found, &err) == SS_OK && found == 2,
          "no drive: %s", err.message);
    ss_chain_free(&c);
}

static void expect_error(const ss_chain *c, int top, int bit, double *w, size_t count, int want_status,
                         const char *want_key, const char *what)
{
    ss_error err = {0};
    size_t found = 99;
    int st = ss_chain_natural_frequencies(c, top, bit, w, count, &found, &err);
    CHECK(st == want_status, "%s: status %d, want %d (%s)", what, st, want_status, err.message);
    CHECK(found == 0, "%s: found %zu on error", what, found);
    CHECK(err.status == st && err.message[0] != '\0' && strchr(err.message, '\n') == NULL,
          "%s: error report status %d, message '%s'", what, err.status, err.message);
    CHECK(strcmp(err.key, want_key) == 0, "%s: key '%s', want '%s'", what, err.key, want_key);
}

static void test_errors(void)
{
    ss_chain *c = ss_chain_create(4);
    double w[4];
    for (int i = 0; i < 4; i++)
        c->inertia[i] = 1.0 + i;
    for (int i = 0; i < 3; i++)
        c->stiffness[i] = 100.0;
    expect_error(c, SS_END_FIXED, SS_END_FREE, w, 0, SS_ERR_INPUT, "count", "count 0");
    expect_error(NULL, SS_END_FIXED, SS_END_FREE, w, 2, SS_ERR_INPUT, "chain", "NULL chain");
    expect_error(c, 2, SS_END_FREE, w, 2, SS_ERR_INPUT, "top", "top end 2");
    expect_error(c, SS_END_FIXED, -1, w, 2, SS_ERR_INPUT, "bit", "bit end -1");
    expect_error(c, SS_END_FIXED, SS_END_FREE, NULL, 2, SS_ERR_INPUT, "", "NULL omega");
    {
        ss_error err = {0};
        CHECK(ss_chain_natural_frequencies(c, SS_END_FIXED, SS_END_FREE, w, 2, NULL, &err) == SS_ERR_INPUT,
              "NULL found accepted");
    }
    c->inertia[2] = 0.0;
    expect_error(c, SS_END_FIXED, SS_END_FREE, w, 2, SS_ERR_INPUT, "chain.inertia.3", "zero inertia");
    c->inertia[2] = -1.0;
    expect_error(c, SS_END_FIXED, SS_END_FREE, w, 2, SS_ERR_INPUT, "chain.inertia.3", "negative inertia");
    c->inertia[2] = NAN;
    expect_error(c, SS_END_FIXED, SS_END_FREE, w, 2, SS_ERR_INPUT, "chain.inertia.3", "NaN inertia");
    c->inertia[2] = INFINITY;
    expect_error(c, SS_END_FIXED, SS_END_FREE, w, 2, SS_ERR_INPUT, "chain.inertia.3", "infinite inertia");
    c->inertia[2] = 3.0;
    c->inertia[0] = 0.0; /* top free needs inertia[0] > 0 */
    expect_error(c, SS_END_FREE, SS_END_FREE, w, 2, SS_ERR_INPUT, "chain.inertia.1", "top free, inertia[0] = 0");
    c->inertia[0] = 1.0;
    c->inertia[3] = 0.0; /* a free bit needs it, a stuck bit does not */
    expect_error(c, SS_END_FIXED, SS_END_FREE, w, 2, SS_ERR_INPUT, "chain.inertia.4", "bit free, inertia = 0");
    {
        ss_error err = {0};
        size_t found = 0;
        CHECK(ss_chain_natural_frequencies(c, SS_END_FIXED, SS_END_FIXED, w, 2, &found, &err) == SS_OK && found == 2,
              "stuck bit with zero bit inertia: %s", err.message);
    }
    c->inertia[3] = 4.0;
    c->stiffness[1] = 0.0;
    expect_error(c, SS_END_FIXED, SS_END_FREE, w, 2, SS_ERR_INPUT, "chain.stiffness.2", "zero stiffness");
    c->stiffness[1] = -5.0;
    expect_error(c, SS_END_FIXED, SS_END_FREE, w, 2, SS_ERR_INPUT, "chain.stiffness.2", "negative stiffness");
    c->stiffness[1] = NAN;
    expect_error(c, SS_END_FIXED, SS_END_FREE, w, 2, SS_ERR_INPUT, "chain.stiffness.2", "NaN stiffness");
    c->stiffness[1] = 100.0;
    /* Modes the solver cannot resolve from zero: a spring 1e20 times stiffer
     * than the others (lambda_1 / lambda_max ~ 1e-20). */
    c->stiffness[1] = 1e22;
    expect_error(c, SS_END_FREE, SS_END_FREE, w, 2, SS_ERR_NUMERIC, "", "unresolvable stiffness contrast");
    ss_chain_free(&c);
}

int main(int argc, char **argv)
{
    verbose = argc > 1 && strcmp(argv[1], "-v") == 0;
    test_reference_uniform();
    test_closed_forms();
    test_no_drive_needed();
    test_errors();
    test_convergence();
    return check_report("test_chain_modes");
}
