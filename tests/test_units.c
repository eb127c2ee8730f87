/*
 * Values with units (issue 12, src/units/): every conversion the config
 * does goes through UDUNITS-2, checked here against the units' exact
 * definitions (international foot and pound, NIST SP 811: 1 ft = 0.3048 m,
 * 1 in = 0.0254 m, 1 lb = 0.45359237 kg, g_n = 9.80665 m/s^2,
 * 1 US gal = 231 in^3; 1 rev = 2 pi rad, 1 deg = pi/180 rad), through the
 * public ss_config_set: scalar keys, numbered section keys, lists with a
 * unit each or one shared, a unit glued to the number; errors for an
 * unknown unit and for one of another dimension, naming key, unit and
 * dimension; a copy of a config that opened a unit system; a plain number
 * still means the key's SI unit; the plausibility warnings on the issue's
 * mistakes (a plain number meant in mm, kN, ppg, sg or %).
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "stickslip.h"

static const double pi = 3.14159265358979323846;
static const double ft = 0.3048, in = 0.0254, lb = 0.45359237, gn = 9.80665;

static double value_of(const char *key, const char *text)
{
    ss_config *cfg = ss_config_create();
    ss_error err;
    double v = NAN;
    if (ss_config_set(cfg, key, text, &err) == SS_OK)
        ss_config_number(cfg, key, &v);
    else
        fprintf(stderr, "%s = %s: %s\n", key, text, err.message);
    ss_config_free(&cfg);
    return v;
}

static void expect_error(const char *key, const char *text, const char *words)
{
    ss_config *cfg = ss_config_create();
    ss_error err;
    int st = ss_config_set(cfg, key, text, &err);
    CHECK(st == SS_ERR_INPUT, "%s = %s: status %d", key, text, st);
    CHECK(st != SS_ERR_INPUT || strstr(err.message, words), "%s = %s: '%s' lacks '%s'", key, text, err.message, words);
    CHECK(st != SS_ERR_INPUT || strcmp(err.key, key) == 0, "%s = %s: error key '%s'", key, text, err.key);
    ss_config_free(&cfg);
}

int main(void)
{
    const double lbf = lb * gn;
    struct {
        const char *key, *text;
        double want;
    } cases[] = {
        {"section.1.length", "9850 ft", 9850 * ft},
        {"section.1.length", "9850ft", 9850 * ft},
        {"section.2.od", "5.5 in", 5.5 * in},
        {"section.2.id", "127 mm", 0.127},
        {"bit.wob", "35 klbf", 35e3 * lbf},
        {"bit.wob", "160 kN", 160e3},
        {"drive.torque", "15 kft.lbf", 15e3 * ft * lbf},
        {"drive.torque", "15 kft lbf", 15e3 * ft * lbf},
        {"drive.torque", "20 kNm", 20e3},
        {"drive.rpm", "120 rpm", 120.0},
        {"drive.rpm", "12.57 rad/s", 12.57 * 60.0 / (2.0 * pi)},
        {"mud.density", "10.5 ppg", 10.5 * lb / (231.0 * in * in * in)},
        {"mud.density", "1.2 sg", 1200.0},
        {"mud.density", "1.2 g/cm^3", 1200.0},
        {"survey.1.inc", "0.5 rad", 0.5 * 180.0 / pi},
        {"survey.1.inc", "60 deg", 60.0},
        {"drive.inertia", "50000 lbm ft^2", 5e4 * lb * ft * ft},
        {"section.1.shear_modulus", "11.5e6 psi", 11.5e6 * lbf / (in * in)},
        {"friction.mu_s", "85 %", 0.85},
        {"section.1.length", "3000", 3000.0}, /* no unit: the key's SI unit */
        {"drive.tune_frequency", "200 mHz", 0.2},
        {"drive.tune_frequency", "0.2 1/s", 0.2},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        double got = value_of(cases[i].key, cases[i].text);
        char what[96];
        snprintf(what, sizeof what, "%s = %s", cases[i].key, cases[i].text);
        CHECK_REL(got, cases[i].want, 1e-14, what);
    }

    /* lists: a unit each, or one for all */
    ss_config *cfg = ss_config_create();
    ss_error err;
    CHECK(ss_config_set(cfg, "friction.static_torque", "15 16.5 kft.lbf", &err) == SS_OK, "shared unit: %s",
          err.message);
    double v = 0.0;
    CHECK(ss_config_number(cfg, "friction.static_torque", &v), "list set");
    CHECK_REL(v, 15e3 * ft * lbf, 1e-14, "first of a list with a shared unit");
    CHECK(ss_config_set(cfg, "friction.mu_s", "0.8 85%", &err) == SS_OK, "a unit on one value: %s", err.message);
    /* a copy of a config that has its unit system converts on its own */
    ss_config *copy = ss_config_copy(cfg);
    ss_config_free(&cfg);
    CHECK(copy && ss_config_set(copy, "section.1.length", "1 ft", &err) == SS_OK, "copy converts");
    CHECK(copy && ss_config_number(copy, "section.1.length", &v) && fabs(v - ft) < 1e-16, "copy: 1 ft = %.17g m", v);
    ss_config_free(&copy);

    /* errors: one line naming key, unit and dimension */
    expect_error("section.1.od", "5 kg", "'kg' is not a length (section.1.od is in m)");
    expect_error("bit.wob", "35 klbf.ft", "is not a force");
    expect_error("drive.rpm", "120 ft", "is not an angular speed");
    /* UDUNITS-2 counts the radian as 1: a cycle (Hz) and a radian would mix up by 2 pi */
    expect_error("drive.rpm", "2 Hz", "2 pi");
    expect_error("drive.tune_frequency", "1.26 rad/s", "2 pi");
    expect_error("drive.tune_frequency", "12 rpm", "2 pi");
    expect_error("friction.stribeck_speed", "0.5 1/s", "2 pi");
    expect_error("drive.torque", "15 klbf", "is not a torque");
    expect_error("friction.mu_k", "0.5 m", "is not a plain number");
    expect_error("section.1.length", "3 blorg", "unknown unit 'blorg'");
    expect_error("section.1.od", "-5.5 in", "must be > 0");
    expect_error("mud.density", "10.5 gal", "is not a density"); /* UDUNITS-2's gal: the galileo */
    /* plausibility warnings (issue 12): the mistakes of the issue, each with the unit meant */
    struct {
        const char *key, *text, *hint;
    } mistakes[] = {
        {"section.1.od", "127", "did you mean mm?"},     /* millimetres by mistake */
        {"bit.wob", "160", "did you mean kN?"},          /* kN by mistake */
        {"mud.density", "10.5", "did you mean ppg?"},    /* ppg by mistake */
        {"mud.density", "1.2", "did you mean sg?"},      /* specific gravity */
        {"friction.mu_s", "85", "did you mean %?"},      /* percent */
        {"section.1.od", "127 in", NULL},               /* a unit given: out of range, no guess */
    };
    for (size_t i = 0; i < sizeof mistakes / sizeof mistakes[0]; i++) {
        cfg = ss_config_create();
        ss_config_load_paper(cfg, &err);
        CHECK(ss_config_warnings(cfg, NULL, 0) == 0, "the paper's case warns of nothing");
        CHECK(ss_config_set(cfg, mistakes[i].key, mistakes[i].text, &err) == SS_OK, "%s", err.message);
        ss_config_warning w[4];
        size_t n = ss_config_warnings(cfg, w, 4);
        CHECK(n == 1, "%s = %s: %zu warnings", mistakes[i].key, mistakes[i].text, n);
        if (n == 1) {
            CHECK(strcmp(w[0].key, mistakes[i].key) == 0 && strstr(w[0].message, "far outside"), "%s", w[0].message);
            CHECK(mistakes[i].hint ? strstr(w[0].message, mistakes[i].hint) != NULL : strstr(w[0].message, "mean") == NULL,
                  "%s", w[0].message);
        }
        ss_config_free(&cfg);
    }
    return check_report("test_units");
}
