/*
 * Reading INI configs in the library (ss_config_load_file,
 * ss_config_load_string; issue 12): the paper's case written as INI text
 * resolves to the same parameters as the embedded default, bit for bit;
 * errors name the file (or the name given) and the line; a key given twice
 * and a section given twice are refused; a file a config names by a
 * relative path is found beside the config (examples/rig-tables.ini);
 * a file that cannot be read is SS_ERR_IO.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "stickslip.h"

#ifndef EXAMPLES_DIR
#define EXAMPLES_DIR "examples"
#endif

static const char paper_ini[] = "; the seed paper's case, Sect. 3.1\n"
                                "[section.1]\nname = drill pipe\nlength = 2800\nod = 0.127\nid = 0.1086\n\n"
                                "[section.2]\nname = drill collar\nlength = 200\nod = 0.1651\nid = 0.0572\n\n"
                                "[bit]\nradius = 0.108\nwob = 160e3\n[drive]\nrpm = 100\n"
                                "[friction]\nmu_s = 0.85 0.80 0.75 0.70 0.65\nmu_k = 0.5\n"
                                "[damping]\nratio = 0.1\nmodel = paper\n";

static void expect_error(const char *text, int status, const char *want)
{
    ss_config *cfg = ss_config_create();
    ss_error err;
    int st = ss_config_load_string(cfg, text, "my.ini", &err);
    CHECK(st == status && strstr(err.message, want), "'%s': status %d, '%s'", want, st, err.message);
    ss_config_free(&cfg);
}

int main(void)
{
    ss_config *a = ss_config_create(), *b = ss_config_create();
    ss_error err;
    CHECK(ss_config_load_string(a, paper_ini, "paper.ini", &err) == SS_OK, "the paper as INI: %s", err.message);
    CHECK(ss_config_load_paper(b, &err) == SS_OK, "the embedded paper case");
    ss_params pa, pb;
    CHECK(ss_config_resolve(a, &pa, &err) == SS_OK && ss_config_resolve(b, &pb, &err) == SS_OK, "resolve");
    CHECK(pa.inertia == pb.inertia && pa.stiffness == pb.stiffness && pa.damping == pb.damping &&
              pa.n_cases == pb.n_cases && pa.static_torque[4] == pb.static_torque[4],
          "INI text and the embedded default: J %.17g vs %.17g", pa.inertia, pb.inertia);
    ss_config_free(&a);
    ss_config_free(&b);

    expect_error("[bit]\nradius = 0.108\nwob = lots\n", SS_ERR_INPUT, "my.ini:3: bit.wob");
    expect_error("[bit]\nwob = 1\nwob = 2\n", SS_ERR_INPUT, "my.ini:3: key 'bit.wob' is given twice");
    expect_error("[bit]\nwob = 1\n[drive]\nrpm = 1\n[bit]\nradius = 1\n", SS_ERR_INPUT, "section [bit] appears twice");
    expect_error("[bit]\nthis is not ini\n", SS_ERR_INPUT, "my.ini:2: not an INI line");
    expect_error("[bit]\nwob = 35 klbf\nod = 1\n", SS_ERR_INPUT, "my.ini:3: key 'bit.od': unknown key");

    ss_config *r = ss_config_create();
    int st = ss_config_load_file(r, EXAMPLES_DIR "/rig-tables.ini", &err);
    CHECK(st == SS_OK, "rig-tables.ini, its tables beside it: %s", st ? err.message : "");
    ss_params pr;
    CHECK(st || (ss_config_resolve(r, &pr, &err) == SS_OK && pr.n_sections == 2), "its two sections from the table");
    ss_config_free(&r);
    r = ss_config_create();
    CHECK(ss_config_load_file(r, "/nonexistent/stickslip.ini", &err) == SS_ERR_IO &&
              strstr(err.message, "cannot read config"),
          "no file: %s", err.message);
    ss_config_free(&r);
    /* output.units (issue 12): si by default, field when set, another name an error naming the key,
     * the value and what is allowed; ss_config_name_value reads name keys only */
    r = ss_config_create();
    const char *u = ss_config_name_value(r, "output.units");
    CHECK(u && strcmp(u, "si") == 0, "output.units defaults to si: %s", u ? u : "(null)");
    CHECK(ss_config_set(r, "output.units", "field", &err) == SS_OK, "output.units = field: %s", err.message);
    u = ss_config_name_value(r, "output.units");
    CHECK(u && strcmp(u, "field") == 0, "output.units = field read back: %s", u ? u : "(null)");
    CHECK(ss_config_set(r, "output.units", "imperial", &err) == SS_ERR_INPUT && strstr(err.message, "output.units") &&
              strstr(err.message, "imperial") && strstr(err.message, "si or field"),
          "output.units = imperial: %s", err.message);
    u = ss_config_name_value(r, "output.units");
    CHECK(u && strcmp(u, "field") == 0, "a refused value leaves the key as it was: %s", u ? u : "(null)");
    CHECK(ss_config_name_value(r, "bit.wob") == NULL && ss_config_name_value(r, "section.1.name") == NULL &&
              ss_config_name_value(r, "no.such") == NULL,
          "no name value for a number, a numbered section's key or an unknown key");
    ss_config_free(&r);
    return check_report("test_config_ini");
}
