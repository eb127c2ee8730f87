/*
 * Target "survey": the reader of a well survey CSV (survey.file,
 * src/well/survey_csv.c, ss_survey_read_csv). A file it accepts must give
 * between 1 and 100 000 stations that pass ss_survey_check: md finite,
 * >= 0 and strictly increasing, inclination within [0, pi], azimuth
 * finite; and the minimum-curvature path through them must give unit
 * tangents and finite positions at every station and between them.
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
    fuzz_init("survey.csv");
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *path = fuzz_file_write(data, size);
    ss_survey_station *st = NULL;
    size_t n = 0;
    ss_error err;
    int rc = ss_survey_read_csv(path, &st, &n, &err);
    if (rc == SS_OK) {
        if (!st || n == 0 || n > 100000)
            fuzz_fail("accepted %zu stations", n);
        for (size_t i = 0; i < n; i++) {
            if (!isfinite(st[i].md) || st[i].md < 0.0 || (i && !(st[i].md > st[i - 1].md)))
                fuzz_fail("station %zu: md %g", i + 1, st[i].md);
            if (!(st[i].inc >= 0.0 && st[i].inc <= 3.14159265358979323846) || !isfinite(st[i].azi))
                fuzz_fail("station %zu: inc %g azi %g", i + 1, st[i].inc, st[i].azi);
        }
        for (size_t i = 0; i < n && i < 64; i++) {
            double md[2] = {st[i].md, i + 1 < n ? 0.5 * (st[i].md + st[i + 1].md) : st[i].md + 10.0};
            for (int j = 0; j < 2; j++) {
                double t[3], x[3];
                ss_survey_tangent(st, n, md[j], t);
                ss_survey_position(st, n, md[j], x);
                double norm = sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
                if (!(fabs(norm - 1.0) < 1e-9) || !isfinite(x[0]) || !isfinite(x[1]) || !isfinite(x[2]))
                    fuzz_fail("md %g: tangent norm %g, position (%g, %g, %g)", md[j], norm, x[0], x[1], x[2]);
            }
        }
    } else if (rc != SS_ERR_INPUT && rc != SS_ERR_IO && rc != SS_ERR_NOMEM) {
        fuzz_fail("ss_survey_read_csv returned %d", rc);
    } else if (st || n) {
        fuzz_fail("a refused survey left %zu stations", n);
    }
    free(st);
    return 0;
}
