/*
 * WITSML 1.4.1.1 (issue 12, src/formats/witsml.c): the example tubular and
 * trajectory written for the purpose read back as the same string and
 * survey as their CSV twins (examples/rig-bha.csv, rig-survey.csv), the
 * bit left out and the components ordered top down from WITSML's
 * bit-first sequence; uom conversions against the units' exact factors;
 * and every malformed file as one error line naming file, line and
 * element: broken XML, another object, a missing or non-numeric measure,
 * a missing or unknown uom, a repeated sequence, an empty object, no file.
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "temp_file.h"
#include "stickslip.h"

#ifndef EXAMPLES_DIR
#define EXAMPLES_DIR "examples"
#endif

static const double ft = 0.3048, in = 0.0254;

static void write_temp(const char *text, char path[64])
{
    write_temp_file("test_witsml", text, strlen(text), path);
}

static void test_examples(void)
{
    ss_string_row *w = NULL, *c = NULL;
    size_t nw = 0, nc = 0;
    ss_error err;
    int sw = ss_witsml_read_tubular(EXAMPLES_DIR "/rig-tubular.xml", &w, &nw, &err);
    CHECK(sw == SS_OK && nw == 2, "the example tubular: %d, %zu sections: %s", sw, nw, sw ? err.message : "");
    int sc = ss_string_table_read(EXAMPLES_DIR "/rig-bha.csv", &c, &nc, &err);
    CHECK(sc == SS_OK && nc == 2, "the example table: %s", sc ? err.message : "");
    if (sw == SS_OK && sc == SS_OK && nw == 2 && nc == 2) {
        CHECK(strcmp(w[0].name, "drill pipe 5 1/2 in") == 0 && strcmp(w[1].name, "drill collars 8 in") == 0,
              "top down, the bit left out: %s, %s", w[0].name, w[1].name);
        for (size_t i = 0; i < 2; i++) {
            CHECK(w[i].length == c[i].length && w[i].od == c[i].od && w[i].id == c[i].id &&
                      w[i].density == c[i].density,
                  "section %zu as the table's", i + 1);
        }
        CHECK_REL(w[0].length, 7447.5 * ft, 1e-15, "len in ft");
        CHECK_REL(w[1].od, 8 * in, 1e-15, "od in in");
    }
    free(w);
    free(c);
    ss_survey_station *a = NULL, *b = NULL;
    size_t na = 0, nb = 0;
    sw = ss_witsml_read_trajectory(EXAMPLES_DIR "/rig-trajectory.xml", &a, &na, &err);
    CHECK(sw == SS_OK && na == 5, "the example trajectory: %d %zu %s", sw, na, sw ? err.message : "");
    sc = ss_survey_read_csv(EXAMPLES_DIR "/rig-survey.csv", &b, &nb, &err);
    CHECK(sc == SS_OK && nb == 5, "the example survey CSV: %s", sc ? err.message : "");
    for (size_t i = 0; sw == SS_OK && sc == SS_OK && i < 5 && i < na && i < nb; i++)
        CHECK(a[i].md == b[i].md && a[i].inc == b[i].inc && a[i].azi == b[i].azi, "station %zu as the CSV's", i + 1);
    free(a);
    free(b);
}

static const char *tub_head = "<?xml version=\"1.0\"?>\n<tubulars xmlns=\"http://www.witsml.org/schemas/1series\">\n"
                              "<tubular uid=\"t\">\n";

static void expect_bad(int tubular, const char *body, int status, const char *want)
{
    char path[64], text[4096];
    snprintf(text, sizeof text, "%s", body);
    write_temp(text, path);
    ss_error err;
    int st;
    if (tubular) {
        ss_string_row *r = (ss_string_row *)&r;
        size_t n = 9;
        st = ss_witsml_read_tubular(path, &r, &n, &err);
        CHECK(r == NULL && n == 0, "'%s': nothing returned", want);
    } else {
        ss_survey_station *r = (ss_survey_station *)&r;
        size_t n = 9;
        st = ss_witsml_read_trajectory(path, &r, &n, &err);
        CHECK(r == NULL && n == 0, "'%s': nothing returned", want);
    }
    remove(path);
    CHECK(st == status, "'%s': status %d", want, st);
    CHECK(st == SS_OK || (strstr(err.message, path) && strstr(err.message, want) && !strchr(err.message, '\n')),
          "'%s' lacks '%s'", err.message, want);
}

static void test_bad(void)
{
    char body[2048];
    expect_bad(1, "<tubulars><tubular><tubularComponent>", SS_ERR_INPUT, ":1: malformed XML");
    expect_bad(1, "not xml at all", SS_ERR_INPUT, "malformed XML");
    expect_bad(1, "<tubulars><tubular uid=\"t\"></tubular></tubulars>", SS_ERR_INPUT, "no components but its bit");
    expect_bad(1, "<?xml version=\"1.0\"?><trajectorys><trajectory/></trajectorys>", SS_ERR_INPUT,
               "no <tubular> element");
    snprintf(body, sizeof body,
             "%s<tubularComponent><sequence>2</sequence><len uom=\"ft\">100</len><id uom=\"in\">2</id>"
             "</tubularComponent>\n</tubular></tubulars>",
             tub_head);
    expect_bad(1, body, SS_ERR_INPUT, ":4: <tubularComponent> has no <od>");
    snprintf(body, sizeof body,
             "%s<tubularComponent>\n<sequence>2</sequence><len>100</len><od uom=\"in\">5</od><id uom=\"in\">4</id>"
             "</tubularComponent></tubular></tubulars>",
             tub_head);
    expect_bad(1, body, SS_ERR_INPUT, ":5: <len> has no uom attribute");
    snprintf(body, sizeof body,
             "%s<tubularComponent><sequence>2</sequence><len uom=\"lbm\">100</len><od uom=\"in\">5</od>"
             "<id uom=\"in\">4</id></tubularComponent></tubular></tubulars>",
             tub_head);
    expect_bad(1, body, SS_ERR_INPUT, "<len uom=\"lbm\">: 'lbm' is not a length");
    snprintf(body, sizeof body,
             "%s<tubularComponent><sequence>2</sequence><len uom=\"ft\">lots</len><od uom=\"in\">5</od>"
             "<id uom=\"in\">4</id></tubularComponent></tubular></tubulars>",
             tub_head);
    expect_bad(1, body, SS_ERR_INPUT, "<len> 'lots': not a finite decimal number");
    snprintf(body, sizeof body,
             "%s<tubularComponent><sequence>2</sequence><len uom=\"ft\">10</len><od uom=\"in\">5</od>"
             "<id uom=\"in\">4</id></tubularComponent>\n<tubularComponent><sequence>2</sequence><len uom=\"ft\">10"
             "</len><od uom=\"in\">5</od><id uom=\"in\">4</id></tubularComponent></tubular></tubulars>",
             tub_head);
    expect_bad(1, body, SS_ERR_INPUT, "<sequence> 2 given twice");
    snprintf(body, sizeof body,
             "%s<tubularComponent><len uom=\"ft\">10</len><od uom=\"in\">5</od><id uom=\"in\">4</id>"
             "</tubularComponent></tubular></tubulars>",
             tub_head);
    expect_bad(1, body, SS_ERR_INPUT, "needs a <sequence>");
    snprintf(body, sizeof body,
             "%s<tubularComponent><sequence>1</sequence><typeTubularComp>bit</typeTubularComp>"
             "</tubularComponent></tubular></tubulars>",
             tub_head);
    expect_bad(1, body, SS_ERR_INPUT, "no components but its bit");
    snprintf(body, sizeof body,
             "%s<tubularComponent><sequence>2</sequence><len uom=\"ft\">10</len><od uom=\"in\">5</od>"
             "<id uom=\"in\">6</id></tubularComponent></tubular></tubulars>",
             tub_head);
    expect_bad(1, body, SS_ERR_INPUT, "0 <= id < od");
    expect_bad(0,
               "<trajectorys><trajectory>\n<trajectoryStation><md uom=\"ft\">0</md></trajectoryStation>"
               "</trajectory></trajectorys>",
               SS_ERR_INPUT, ":2: <trajectoryStation> has no <incl>");
    expect_bad(0,
               "<trajectorys><trajectory><trajectoryStation><md uom=\"ft\">0</md><incl uom=\"dega\">190</incl>"
               "</trajectoryStation></trajectory></trajectorys>",
               SS_ERR_INPUT, "<incl> 190 deg: must be within 0..180");
    expect_bad(0, "<trajectorys><trajectory></trajectory></trajectorys>", SS_ERR_INPUT, "no <trajectoryStation>");
    ss_string_row *r = NULL;
    size_t n = 0;
    ss_error err;
    CHECK(ss_witsml_read_tubular("/nonexistent/tubular.xml", &r, &n, &err) == SS_ERR_IO &&
              strstr(err.message, "cannot open"),
          "no file: %s", err.message);
}

static void test_units(void)
{
    /* a trajectory in metres and radians reads as given */
    char path[64];
    write_temp("<trajectory><trajectoryStation><md uom=\"m\">0</md><incl uom=\"rad\">0</incl></trajectoryStation>"
               "<trajectoryStation><md uom=\"m\">1000</md><incl uom=\"rad\">0.5</incl><azi uom=\"rad\">1</azi>"
               "</trajectoryStation></trajectory>",
               path);
    ss_survey_station *s = NULL;
    size_t n = 0;
    ss_error err;
    int st = ss_witsml_read_trajectory(path, &s, &n, &err);
    remove(path);
    CHECK(st == SS_OK && n == 2, "SI trajectory: %s", st ? err.message : "");
    if (st == SS_OK && n == 2) {
        CHECK(s[1].md == 1000.0, "md in m");
        CHECK_CLOSE(s[1].inc, 0.5, 1e-15, "incl in rad");
        CHECK_CLOSE(s[1].azi, 1.0, 1e-15, "azi in rad");
        CHECK(s[0].azi == 0.0, "no azi: 0");
    }
    free(s);
}

int main(void)
{
    test_examples();
    test_bad();
    test_units();
    return check_report("test_witsml");
}
