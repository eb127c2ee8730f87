/*
 * A drill string from a table (issue 12, src/model/string_table.c): a rig
 * table in field units against the same string in SI (the units' exact
 * factors: 1 ft = 0.3048 m, 1 in = 0.0254 m, 1 lb = 0.45359237 kg), the
 * density from the nominal weight (w / (pi/4 (od^2 - id^2))), columns in
 * any order with other columns ignored, and every malformed table as one
 * error line naming file, line and column; through the config, string.file
 * gives the sections that [section.N] would, and refuses to mix with them.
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

static const double pi = 3.14159265358979323846;
static const double ft = 0.3048, in = 0.0254, lb = 0.45359237;

static void write_temp(const char *text, char path[64])
{
    write_temp_file("test_table", text, strlen(text), path);
}

static void test_field_table(void)
{
    char path[64];
    write_temp("# a rig's table\r\ncomponent, length[ft], od[in], id[in], weight[lbm/ft], grade\n"
               "drill pipe 5 in, 9186, 5, 4.276, 19.5, S-135\n\n"
               "drill collar, 656, 6.5, 2.25, 99, 4145\n",
               path);
    ss_string_row *rows = NULL;
    size_t n = 0;
    ss_error err;
    int st = ss_string_table_read(path, &rows, &n, &err);
    remove(path);
    CHECK(st == SS_OK && n == 2, "field table: %d, %zu rows: %s", st, n, st ? err.message : "");
    if (st == SS_OK && n == 2) {
        CHECK(strcmp(rows[0].name, "drill pipe 5 in") == 0 && rows[1].line == 5, "names and lines");
        CHECK_REL(rows[0].length, 9186 * ft, 1e-15, "length in ft");
        CHECK_REL(rows[0].od, 5 * in, 1e-15, "od in in");
        CHECK_REL(rows[1].id, 2.25 * in, 1e-15, "id in in");
        double area = 0.25 * pi * (pow(5 * in, 2) - pow(4.276 * in, 2));
        CHECK_REL(rows[0].density, 19.5 * lb / ft / area, 1e-13, "density from the nominal weight");
        CHECK(isnan(rows[0].shear_modulus), "no modulus column: NAN");
    }
    free(rows);
    /* SI, columns in another order, density and modulus given */
    write_temp("od,id,length,density,shear_modulus[GPa]\n0.127,0.1086,2800,7850,80\n", path);
    st = ss_string_table_read(path, &rows, &n, &err);
    remove(path);
    CHECK(st == SS_OK && n == 1 && rows[0].od == 0.127 && rows[0].length == 2800.0 && rows[0].density == 7850.0 &&
              fabs(rows[0].shear_modulus - 80e9) < 1e-3 && rows[0].name[0] == '\0',
          "SI table: %d %s", st, st ? err.message : "");
    free(rows);
}

static void expect_bad(const char *text, const char *want)
{
    char path[64];
    write_temp(text, path);
    ss_string_row *rows = (ss_string_row *)&rows;
    size_t n = 3;
    ss_error err;
    int st = ss_string_table_read(path, &rows, &n, &err);
    remove(path);
    CHECK(st == SS_ERR_INPUT && rows == NULL && n == 0, "'%s': status %d", want, st);
    CHECK(st != SS_ERR_INPUT || (strstr(err.message, path) && strstr(err.message, want) && !strchr(err.message, '\n') &&
                                 strcmp(err.key, "string.file") == 0),
          "'%s' lacks '%s'", err.message, want);
}

static void test_bad_tables(void)
{
    expect_bad("", "empty");
    expect_bad("length,od\n100,0.1\n", ":1: header 'length,od': needs length, od and id");
    expect_bad("length,od,id,od[in]\n", ":1: header 'length,od,id,od[in]': two od columns");
    expect_bad("length,od,id,weight,density\n", "weight and density both given");
    expect_bad("length,od[kg],id\n", ":1: column od[kg]: 'kg' is not a length");
    expect_bad("length,od,id,weight[lbf/ft]\n", ":1: column weight[lbf/ft]: 'lbf/ft' does not convert to kg/m");
    expect_bad("length,od,id\n", "no components after the header");
    expect_bad("length,od,id\n100,0.1\n", ":2: 2 fields, expected 3");
    expect_bad("length,od,id\n100,0.1,abc\n", ":2: id = 'abc': not a finite decimal number");
    expect_bad("length,od,id\n100,0.1,0.1\n", ":2: id = 0.1 m: must be >= 0 and below od");
    expect_bad("length[ft],od,id\n-5,0.1,0.05\n", ":2: length[ft] = -1.524 m: must be > 0");
    expect_bad("length,od,id,weight\n10,0.1,0.05,0\n", ":2: weight = 0 kg/m: must be > 0");
    expect_bad("length,od,id\n10,0.1,1e999\n", ":2: id = '1e999'");
    /* a header line as long as a line may be, its last heading shorter than
     * a column's name (d, density): the matcher reads no further than the
     * heading's end (fuzz/crashers/tables-heading-shorter-than-name.bin) */
    char text[600] = "length,od,id,";
    size_t k = strlen(text);
    while (k < 511 - 2)
        text[k++] = 'x';
    memcpy(text + k, ",d\n", 4);
    expect_bad(text, "no components after the header");
}

static void test_config(void)
{
    char path[64];
    write_temp("component,length[ft],od[in],id[in]\npipe,9186,5,4.276\ncollar,656,6.5,2.25\n", path);
    ss_config *a = ss_config_create(), *b = ss_config_create();
    ss_error err;
    char value[80];
    snprintf(value, sizeof value, "%s", path);
    CHECK(ss_config_set(a, "string.file", value, &err) == SS_OK, "string.file: %s", err.message);
    const char *si[][2] = {{"section.1.length", "9186 ft"}, {"section.1.od", "5 in"}, {"section.1.id", "4.276 in"},
                           {"section.2.length", "656 ft"},  {"section.2.od", "6.5 in"}, {"section.2.id", "2.25 in"}};
    for (size_t i = 0; i < 6; i++)
        ss_config_set(b, si[i][0], si[i][1], &err);
    const char *rest[][2] = {{"bit.radius", "0.108"}, {"bit.wob", "160e3"}, {"drive.rpm", "100"},
                             {"friction.mu_s", "0.85"}, {"friction.mu_k", "0.5"}, {"damping.ratio", "0.1"}};
    for (size_t i = 0; i < 6; i++) {
        ss_config_set(a, rest[i][0], rest[i][1], &err);
        ss_config_set(b, rest[i][0], rest[i][1], &err);
    }
    ss_params pa, pb;
    int sa = ss_config_resolve(a, &pa, &err), sb = ss_config_resolve(b, &pb, &err);
    CHECK(sa == SS_OK && sb == SS_OK, "both resolve: %d %d %s", sa, sb, err.message);
    CHECK(sa || (pa.n_sections == 2 && pa.inertia == pb.inertia && pa.stiffness == pb.stiffness),
          "table and [section.N]: J %.17g vs %.17g, K %.17g vs %.17g", pa.inertia, pb.inertia, pa.stiffness,
          pb.stiffness);
    /* mixing the two is refused, either way round */
    CHECK(ss_config_set(a, "section.3.length", "10", &err) == SS_ERR_INPUT && strstr(err.message, "not both"),
          "a section after the table: %s", err.message);
    CHECK(ss_config_set(b, "string.file", value, &err) == SS_ERR_INPUT && strstr(err.message, "give one of them"),
          "a table after sections: %s", err.message);
    ss_config_free(&a);
    ss_config_free(&b);
    remove(path);
}

int main(void)
{
    test_field_table();
    test_bad_tables();
    test_config();
    return check_report("test_string_table");
}
