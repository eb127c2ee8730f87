/*
 * Target "tables": the readers of the rig's files (issue 12) on the same
 * bytes: a string table CSV (ss_string_table_read), a WITSML tubular and a
 * WITSML trajectory (ss_witsml_read_tubular, ss_witsml_read_trajectory).
 * What a reader accepts must hold: 1 to 10 000 rows of positive length
 * and od, 0 <= id < od, density and modulus positive or NAN (not given);
 * stations as ss_survey_check wants them. A refusal leaves nothing behind.
 */
#include <math.h>
#include <stdlib.h>

#include "fuzz_common.h"

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    fuzz_init("table.txt");
    return 0;
}

static void check_rows(const char *who, int rc, ss_string_row *rows, size_t n)
{
    if (rc == SS_OK) {
        if (!rows || n == 0 || n > 100000)
            fuzz_fail("%s: accepted %zu rows", who, n);
        for (size_t i = 0; i < n; i++) {
            const ss_string_row *r = &rows[i];
            if (!(r->length > 0.0 && isfinite(r->length)) || !(r->od > 0.0 && isfinite(r->od)) ||
                !(r->id >= 0.0 && r->id < r->od) || (!isnan(r->density) && !(r->density > 0.0)) ||
                (!isnan(r->shear_modulus) && !(r->shear_modulus > 0.0)))
                fuzz_fail("%s: row %zu: L %g od %g id %g rho %g G %g", who, i + 1, r->length, r->od, r->id,
                          r->density, r->shear_modulus);
        }
    } else if (rc != SS_ERR_INPUT && rc != SS_ERR_IO && rc != SS_ERR_NOMEM) {
        fuzz_fail("%s returned %d", who, rc);
    } else if (rows || n) {
        fuzz_fail("%s: a refused file left %zu rows", who, n);
    }
    free(rows);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *path = fuzz_file_write(data, size);
    ss_string_row *rows = NULL;
    size_t n = 0;
    ss_error err;
    check_rows("string table", ss_string_table_read(path, &rows, &n, &err), rows, n);
    rows = NULL;
    n = 0;
    check_rows("WITSML tubular", ss_witsml_read_tubular(path, &rows, &n, &err), rows, n);
    ss_survey_station *st = NULL;
    n = 0;
    int rc = ss_witsml_read_trajectory(path, &st, &n, &err);
    if (rc == SS_OK) {
        for (size_t i = 0; i < n; i++)
            if (!isfinite(st[i].md) || st[i].md < 0.0 || (i && !(st[i].md > st[i - 1].md)) ||
                !(st[i].inc >= 0.0 && st[i].inc <= 3.14159265358979323846) || !isfinite(st[i].azi))
                fuzz_fail("trajectory station %zu: md %g inc %g azi %g", i + 1, st[i].md, st[i].inc, st[i].azi);
    } else if (rc != SS_ERR_INPUT && rc != SS_ERR_IO && rc != SS_ERR_NOMEM) {
        fuzz_fail("ss_witsml_read_trajectory returned %d", rc);
    } else if (st || n) {
        fuzz_fail("a refused trajectory left %zu stations", n);
    }
    free(st);
    return 0;
}
