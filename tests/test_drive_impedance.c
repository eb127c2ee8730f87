/*
 * The top drive's impedance and reflection (ss_drive_impedance,
 * ss_drive_reflection, issue 13) against the closed forms written here with
 * <complex.h>: PI Z = kp + i (omega J - ki / omega), torque Z = i omega J,
 * speed Z infinite, r = (zeta - Z) / (zeta + Z); the PI with ki = J w_t^2 a
 * pure damper at w_t (|r| = |zeta - kp| / (zeta + kp) there), |r| -> 1 far
 * below and far above; a lossless inertia reflecting everything; every
 * error path. Then the config's facts (ss_config_drive_facts): the soft
 * tuning's kp equal to zeta computed here from the paper's drill pipe
 * (J_p sqrt(G rho)) and |r| = 0 at the first mode; the first mode of a
 * two-node [chain] (sqrt(k/J)) and of a uniform distributed string
 * (pi c / (2 L)); the pendulum a speed drive. ZTorque against its own
 * state-space model solved here at s = i omega (the drive's speed, PI
 * integral and two filter states under a string torque u, the equations of
 * src/chain/chain_dynamics.c), for random gains, filters and frequencies;
 * k = 0 is the PI; a stiff inner loop is the damper zeta / (k F).
 */
#include <complex.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "check.h"
#include "stickslip.h"

static const double pi = 3.14159265358979323846;

static double complex closed_reflection(double zeta, double complex z) { return (zeta - z) / (zeta + z); }

static void test_pi_against_closed_form(void)
{
    ss_drive d = {SS_DRIVE_PI, 10.0, 0.0, 700.0, 2.5e4, NULL, 0.0, 0.0, {0.0, 0.0, 0.0, 0.0}};
    const double inertia = 2900.0, zeta = 950.0;
    const double omegas[] = {1e-3, 0.05, 0.7, 2.9, 3.0, 17.0, 400.0, 1e4};
    for (size_t k = 0; k < sizeof omegas / sizeof omegas[0]; k++) {
        double w = omegas[k];
        double complex z = d.kp + I * (w * inertia - d.ki / w), r = closed_reflection(zeta, z);
        double zr, zi, rr, ri, m;
        CHECK(ss_drive_impedance(&d, inertia, w, &zr, &zi, NULL) == SS_OK, "PI impedance at %g", w);
        CHECK_REL(zr, creal(z), 1e-15, "PI Re Z");
        CHECK_REL(zi, cimag(z), 1e-15, "PI Im Z");
        CHECK(ss_drive_reflection(&d, inertia, zeta, w, &rr, &ri, &m, NULL) == SS_OK, "PI reflection at %g", w);
        CHECK_CLOSE(rr, creal(r), 1e-14, "PI Re r");
        CHECK_CLOSE(ri, cimag(r), 1e-14, "PI Im r");
        CHECK_CLOSE(m, cabs(r), 1e-14, "PI |r|");
        CHECK(m < 1.0, "a PI with kp > 0 absorbs: |r| = %g at %g rad/s", m, w);
    }
}

static void test_pi_is_a_damper_at_its_tuning(void)
{
    const double inertia = 1200.0, w_t = 1.7, zeta = 640.0;
    const double gains[] = {0.0, 100.0, 640.0, 3000.0, 64000.0};
    for (size_t k = 0; k < sizeof gains / sizeof gains[0]; k++) {
        ss_drive d = {SS_DRIVE_PI, 10.0, 0.0, gains[k], inertia * w_t * w_t, NULL, 0.0, 0.0, {0.0, 0.0, 0.0, 0.0}};
        double zr, zi, rr, ri, m;
        ss_drive_impedance(&d, inertia, w_t, &zr, &zi, NULL);
        CHECK_CLOSE(zi, 0.0, 1e-12 * w_t * inertia, "Im Z at the tuning frequency");
        CHECK_REL(zr, gains[k], 1e-15, "Re Z = kp at the tuning frequency");
        ss_drive_reflection(&d, inertia, zeta, w_t, &rr, &ri, &m, NULL);
        CHECK_CLOSE(m, fabs(zeta - gains[k]) / (zeta + gains[k]), 1e-12, "|r| = |zeta - kp| / (zeta + kp)");
        CHECK_CLOSE(ri, 0.0, 1e-12, "r real at the tuning frequency");
        /* far from it the reactance dominates: |r| -> 1 */
        double lo, hi;
        ss_drive_reflection(&d, inertia, zeta, 1e-7 * w_t, NULL, NULL, &lo, NULL);
        ss_drive_reflection(&d, inertia, zeta, 1e7 * w_t, NULL, NULL, &hi, NULL);
        CHECK(1.0 - lo < 1e-6 && 1.0 - hi < 1e-6, "|r| -> 1: %.17g below, %.17g above (kp %g)", lo, hi, gains[k]);
    }
    /* matched (kp = zeta): nothing comes back at w_t */
    ss_drive d = {SS_DRIVE_PI, 10.0, 0.0, zeta, inertia * w_t * w_t, NULL, 0.0, 0.0, {0.0, 0.0, 0.0, 0.0}};
    double m;
    ss_drive_reflection(&d, inertia, zeta, w_t, NULL, NULL, &m, NULL);
    CHECK(m < 1e-12, "matched PI: |r| = %g at the tuning frequency", m);
    /* no overflow or NaN at extreme frequencies (|Z|^2 would overflow) */
    double rr, ri;
    CHECK(ss_drive_reflection(&d, inertia, zeta, 1e300, &rr, &ri, &m, NULL) == SS_OK && isfinite(rr) && isfinite(ri) &&
              fabs(m - 1.0) < 1e-12,
          "omega = 1e300: r = %g%+gi", rr, ri);
    CHECK(ss_drive_reflection(&d, inertia, zeta, 1e-300, &rr, &ri, &m, NULL) == SS_OK && isfinite(rr) && isfinite(ri) &&
              fabs(m - 1.0) < 1e-12,
          "omega = 1e-300: r = %g%+gi", rr, ri);
}

static void test_torque_drive_reflects_everything(void)
{
    ss_drive d = {SS_DRIVE_TORQUE, 0.0, 8000.0, 0.0, 0.0, NULL, 0.0, 0.0, {0.0, 0.0, 0.0, 0.0}};
    const double inertia = 930.0, zeta = 868.3;
    for (double w = 1e-4; w < 1e5; w *= 3.7) {
        double zr, zi, rr, ri, m;
        ss_drive_impedance(&d, inertia, w, &zr, &zi, NULL);
        CHECK(zr == 0.0, "torque drive: Re Z = %g", zr);
        CHECK_REL(zi, w * inertia, 1e-15, "torque drive: Im Z = omega J");
        ss_drive_reflection(&d, inertia, zeta, w, &rr, &ri, &m, NULL);
        double complex r = closed_reflection(zeta, I * w * inertia);
        CHECK(m == 1.0, "torque drive: |r| = %.17g at %g rad/s", m, w);
        CHECK_CLOSE(rr, creal(r), 1e-14, "torque drive Re r");
        CHECK_CLOSE(ri, cimag(r), 1e-14, "torque drive Im r");
    }
}

static void test_speed_drive_is_a_held_end(void)
{
    ss_drive d = {SS_DRIVE_SPEED, 10.0, 0.0, 0.0, 0.0, NULL, 0.0, 0.0, {0.0, 0.0, 0.0, 0.0}};
    for (double w = 1e-3; w < 1e4; w *= 10.0) {
        double zr, zi, rr = 0.0, ri = 1.0, m = 0.0;
        CHECK(ss_drive_impedance(&d, NAN, w, &zr, &zi, NULL) == SS_OK, "speed impedance");
        CHECK(isinf(zr) && zr > 0.0 && zi == 0.0, "speed drive: Z = %g%+gi", zr, zi);
        CHECK(ss_drive_reflection(&d, NAN, 500.0, w, &rr, &ri, &m, NULL) == SS_OK, "speed reflection");
        CHECK(rr == -1.0 && ri == 0.0 && m == 1.0, "speed drive: r = %g%+gi, |r| = %g", rr, ri, m);
    }
}

static void test_errors(void)
{
    ss_drive d = {SS_DRIVE_PI, 10.0, 0.0, 700.0, 2.5e4, NULL, 0.0, 0.0, {0.0, 0.0, 0.0, 0.0}};
    ss_error err;
    double re = 7.0, im = 7.0;
    const double bad_omega[] = {0.0, -1.0, NAN, INFINITY};
    for (size_t k = 0; k < 4; k++) {
        memset(&err, 0, sizeof err);
        CHECK(ss_drive_impedance(&d, 100.0, bad_omega[k], &re, &im, &err) == SS_ERR_INPUT, "omega %g", bad_omega[k]);
        CHECK(strstr(err.message, "omega") != NULL, "message: %s", err.message);
    }
    CHECK(re == 7.0 && im == 7.0, "outputs untouched on error");
    CHECK(ss_drive_impedance(&d, -1.0, 1.0, &re, &im, &err) == SS_ERR_INPUT && strcmp(err.key, "drive.inertia") == 0,
          "negative inertia: %s", err.message);
    ss_drive bad = d;
    bad.mode = 7;
    CHECK(ss_drive_impedance(&bad, 1.0, 1.0, &re, &im, &err) == SS_ERR_INPUT && strcmp(err.key, "drive.mode") == 0,
          "unknown mode: %s", err.message);
    CHECK(ss_drive_mode_name(7) == NULL && strcmp(ss_drive_mode_name(SS_DRIVE_PI), "pi") == 0, "mode names");
    bad = d;
    bad.kp = -1.0;
    CHECK(ss_drive_impedance(&bad, 1.0, 1.0, &re, &im, &err) == SS_ERR_INPUT, "negative kp");
    const double bad_zeta[] = {0.0, -5.0, NAN, INFINITY};
    for (size_t k = 0; k < 4; k++)
        CHECK(ss_drive_reflection(&d, 1.0, bad_zeta[k], 1.0, &re, &im, NULL, &err) == SS_ERR_INPUT &&
                  strstr(err.message, "zeta") != NULL,
              "zeta %g: %s", bad_zeta[k], err.message);
    CHECK(ss_drive_impedance(&d, 1.0, 1.0, &re, &im, NULL) == SS_OK, "NULL err on success");
    CHECK(ss_drive_impedance(NULL, 1.0, 1.0, &re, &im, NULL) == SS_ERR_INPUT, "NULL drive");
}

/* Z = -u / w0 of the linearised ZTorque drive: J w0' = kp (w_r - w0) + ki z
 * - u, z' = w_r - w0, x_l' = w_l (u - x_l), x_h' = w_h (x_l - x_h),
 * w_r = -g (x_l - x_h), g = k / zeta (set point 0; u the string's torque,
 * sensed exactly), solved as (s I - A) x = B u by Gaussian elimination. */
static double complex state_space_impedance(const ss_drive *d, double inertia, double omega)
{
    const double two_pi = 6.283185307179586;
    double wl = two_pi / d->ztorque.lowpass, wh = two_pi / d->ztorque.highpass;
    double g = d->ztorque.gain / d->ztorque.impedance, kp = d->kp, ki = d->ki, j = inertia;
    /* x = (w0, z, x_l, x_h); A and B (u = 1) */
    double a[4][4] = {{-kp / j, ki / j, -kp * g / j, kp * g / j},
                      {-1.0, 0.0, -g, g},
                      {0.0, 0.0, -wl, 0.0},
                      {0.0, 0.0, wh, -wh}};
    double b[4] = {-1.0 / j, 0.0, wl, 0.0};
    double complex m[4][5];
    for (int r = 0; r < 4; r++) {
        for (int c = 0; c < 4; c++)
            m[r][c] = (r == c ? I * omega : 0.0) - a[r][c];
        m[r][4] = b[r];
    }
    for (int c = 0; c < 4; c++) {
        int piv = c;
        for (int r = c + 1; r < 4; r++)
            if (cabs(m[r][c]) > cabs(m[piv][c]))
                piv = r;
        for (int k = 0; k < 5; k++) {
            double complex t = m[c][k];
            m[c][k] = m[piv][k];
            m[piv][k] = t;
        }
        for (int r = 0; r < 4; r++) {
            if (r == c)
                continue;
            double complex f = m[r][c] / m[c][c];
            for (int k = c; k < 5; k++)
                m[r][k] -= f * m[c][k];
        }
    }
    double complex w0 = m[0][4] / m[0][0];
    return -1.0 / w0;
}

static void test_ztorque_against_its_state_space(void)
{
    uint64_t seed = 0x9e3779b97f4a7c15u;
    double worst = 0.0;
    for (int k = 0; k < 400; k++) {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        double u[6];
        for (int i = 0; i < 6; i++) {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            u[i] = (double)(seed >> 11) / 9007199254740992.0;
        }
        double zeta = 100.0 * pow(100.0, u[0]), inertia = 50.0 * pow(100.0, u[1]);
        ss_drive d = {SS_DRIVE_ZTORQUE, 5.0, 0.0, zeta * pow(1000.0, u[2]), inertia * pow(100.0, u[3]), NULL, 0.0, 0.0,
                      {1.5 * u[4], 2.0 + 40.0 * u[5], 0.001 + 0.05 * u[4], zeta}};
        double omega = 1e-3 * pow(1e6, u[5] * u[4] + 0.5 * u[0]);
        double zr, zi;
        CHECK(ss_drive_impedance(&d, inertia, omega, &zr, &zi, NULL) == SS_OK, "ztorque impedance");
        double complex want = state_space_impedance(&d, inertia, omega);
        double err = cabs(zr + I * zi - want) / cabs(want);
        worst = fmax(worst, err);
        CHECK(err <= 1e-11, "ZTorque Z(%g) = %g%+gi, its state space %g%+gi", omega, zr, zi, creal(want), cimag(want));
    }
    CHECK(worst <= 1e-11, "worst %g", worst);
    /* k = 0: the inner PI alone */
    ss_drive d = {SS_DRIVE_ZTORQUE, 5.0, 0.0, 700.0, 2.5e4, NULL, 0.0, 0.0, {0.0, 20.0, 0.005, 300.0}};
    double zr, zi;
    CHECK(ss_drive_impedance(&d, 2900.0, 3.0, &zr, &zi, NULL) == SS_OK, "k = 0");
    CHECK_REL(zr, 700.0, 1e-14, "k = 0: Re Z = kp");
    CHECK_REL(zi, 3.0 * 2900.0 - 2.5e4 / 3.0, 1e-14, "k = 0: Im Z = omega J - ki / omega");
    /* a stiff inner loop with k = 1: Z = zeta / F, F = HP LP; between the
     * corners (w_h = 0.314, w_l = 1257 rad/s) the pipe's damper: r ~ 0 */
    d.ztorque.gain = 1.0;
    d.kp = 1e13; /* J omega / kp < 3e-6 below 10^4 rad/s: the limit's correction */
    d.ki = 1e9;
    const double two_pi = 6.283185307179586;
    for (double w = 0.01; w < 1e4; w *= 3.7) {
        CHECK(ss_drive_impedance(&d, 2900.0, w, &zr, &zi, NULL) == SS_OK, "stiff");
        double complex s = I * w, f = s / (s + two_pi / 20.0) * (two_pi / 0.005 / (s + two_pi / 0.005));
        double complex want = 300.0 / f;
        CHECK(cabs(zr + I * zi - want) <= 1e-4 * cabs(want), "stiff ZTorque at %g rad/s: Z = %g%+gi vs zeta/F %g%+gi",
              w, zr, zi, creal(want), cimag(want));
        if (w > 5.0 && w < 50.0) {
            double m;
            CHECK(ss_drive_reflection(&d, 2900.0, 300.0, w, NULL, NULL, &m, NULL) == SS_OK, "reflection");
            CHECK(m < 0.05, "k = 1 absorbs a wave at %g rad/s: |r| = %g", w, m);
        }
    }
    CHECK(strcmp(ss_drive_mode_name(SS_DRIVE_ZTORQUE), "ztorque") == 0, "the mode's name");
    d.ztorque.lowpass = 0.0;
    ss_error err;
    CHECK(ss_drive_impedance(&d, 2900.0, 1.0, &zr, &zi, &err) == SS_ERR_INPUT, "a zero low-pass period is refused");
}

/* The paper's case with the overrides "key=value" (NULL-terminated). */
static ss_config *paper_with(const char *const *overrides)
{
    ss_error err;
    ss_config *cfg = ss_config_create();
    CHECK(cfg && ss_config_load_paper(cfg, &err) == SS_OK, "paper case");
    for (size_t k = 0; overrides[k]; k += 2)
        CHECK(ss_config_set(cfg, overrides[k], overrides[k + 1], &err) == SS_OK, "%s: %s", overrides[k], err.message);
    return cfg;
}

static void test_soft_tuning_matches_the_pipe(const char *model)
{
    const char *const set[] = {"string.model", model, "drive.mode", "pi", "drive.inertia", "2900", NULL};
    ss_config *cfg = paper_with(set);
    ss_drive_facts f;
    ss_error err;
    CHECK(ss_config_drive_facts(cfg, 0, &f, &err) == SS_OK, "%s facts: %s", model, err.message);
    /* the paper's drill pipe: D 127 mm, d 108.6 mm, G 80 GPa, rho 7850 kg/m^3 */
    double jp = pi * (pow(0.127, 4) - pow(0.1086, 4)) / 32.0, zeta = jp * sqrt(80e9 * 7850.0);
    CHECK_REL(f.impedance, zeta, 1e-12, "zeta = J_p sqrt(G rho) of the top section");
    CHECK(f.drive.mode == SS_DRIVE_PI && f.drive.kp == f.impedance, "%s soft tuning: kp %.17g, zeta %.17g", model,
          f.drive.kp, f.impedance);
    /* the lumped string's top node carries the drive and its share of the top element */
    CHECK(strcmp(model, "lumped") == 0 ? f.drive_inertia > 2900.0 && f.drive_inertia < 2910.0 : f.drive_inertia == 2900.0,
          "%s drive inertia %.17g", model, f.drive_inertia);
    CHECK(f.n_modes == SS_DRIVE_FACTS_MODES && f.modes[0] > 0.0 && f.modes[1] > f.modes[0] && f.modes[2] > f.modes[1],
          "%s: %zu modes", model, f.n_modes);
    CHECK_REL(f.drive.ki, f.drive_inertia * f.modes[0] * f.modes[0], 1e-15, "ki = J w1^2");
    double m;
    CHECK(ss_drive_reflection(&f.drive, f.drive_inertia, f.impedance, f.modes[0], NULL, NULL, &m, NULL) == SS_OK &&
              m < 1e-9,
          "%s: |r| = %g at the first mode", model, m);
    ss_config_free(&cfg);
}

static void test_first_modes(void)
{
    ss_error err;
    ss_drive_facts f;
    /* [chain] of two nodes, top held: one spring k on the bit's J */
    ss_config *cfg = ss_config_create();
    const char *chain = "[string]\nmodel = lumped\n[chain]\ninertia = 500 120\nstiffness = 340\n"
                        "[drive]\nmode = torque\ntorque = 100\n[friction]\nstatic_torque = 900\nkinetic_torque = 600\n";
    CHECK(ss_config_load_string(cfg, chain, "chain", &err) == SS_OK, "chain: %s", err.message);
    CHECK(ss_config_drive_facts(cfg, 0, &f, &err) == SS_OK, "chain facts: %s", err.message);
    CHECK(f.n_modes == 1, "a 2-node chain has %zu modes with its top held", f.n_modes);
    CHECK_REL(f.modes[0], sqrt(340.0 / 120.0), 1e-12, "chain: w1 = sqrt(k / J_bit)");
    CHECK_REL(f.impedance, sqrt(340.0 * 120.0), 1e-15, "chain: zeta = sqrt(k0 J1)");
    CHECK(f.drive.mode == SS_DRIVE_TORQUE && f.drive_inertia == 500.0, "chain: torque drive on 500 kg m^2");
    ss_config_free(&cfg);
    /* one uniform section, distributed: w1 = pi c / (2 L) */
    cfg = ss_config_create();
    const char *uniform = "[string]\nmodel = distributed\n[material]\ndensity = 7850\nshear_modulus = 80e9\n"
                          "[section.1]\nlength = 3000\nod = 0.127\nid = 0.1086\n[drive]\nrpm = 100\n"
                          "[bit]\nradius = 0.108\nwob = 160e3\n[friction]\nmu_s = 0.8\nmu_k = 0.5\n";
    CHECK(ss_config_load_string(cfg, uniform, "uniform", &err) == SS_OK, "uniform: %s", err.message);
    CHECK(ss_config_drive_facts(cfg, 0, &f, &err) == SS_OK, "uniform facts: %s", err.message);
    double c = sqrt(80e9 / 7850.0);
    CHECK(f.n_modes == SS_DRIVE_FACTS_MODES, "uniform: %zu modes", f.n_modes);
    for (size_t k = 0; k < f.n_modes; k++)
        CHECK_REL(f.modes[k], (2.0 * (double)k + 1.0) * pi * c / (2.0 * 3000.0), 1e-9, "uniform: (2j - 1) pi c / (2 L)");
    CHECK(f.drive.mode == SS_DRIVE_SPEED, "uniform: speed drive");
    ss_config_free(&cfg);
    /* the pendulum: its rotary table, omega_n */
    const char *const none[] = {NULL};
    cfg = paper_with(none);
    CHECK(ss_config_drive_facts(cfg, 0, &f, &err) == SS_OK, "pendulum facts: %s", err.message);
    CHECK(f.string_model == SS_STRING_PENDULUM && f.drive.mode == SS_DRIVE_SPEED && isnan(f.drive_inertia) && f.n_modes == 1,
          "pendulum: speed drive, no inertia, one mode");
    ss_params p;
    ss_config_resolve(cfg, &p, &err);
    CHECK(f.modes[0] == p.natural_frequency, "pendulum: omega_n");
    CHECK(ss_config_drive_facts(cfg, 9, &f, &err) == SS_ERR_INPUT, "case 10 of 5");
    ss_config_free(&cfg);
}

int main(void)
{
    test_pi_against_closed_form();
    test_pi_is_a_damper_at_its_tuning();
    test_torque_drive_reflects_everything();
    test_speed_drive_is_a_held_end();
    test_errors();
    test_soft_tuning_matches_the_pipe("lumped");
    test_soft_tuning_matches_the_pipe("distributed");
    test_first_modes();
    test_ztorque_against_its_state_space();
    return check_report("test_drive_impedance");
}
