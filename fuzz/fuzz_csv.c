/*
 * Target "csv": the reader of `stickslip plot FILE.csv` (cli/plot_csv.c,
 * plot_set_read_csv), which turns a CSV written by `simulate` into a curve.
 * A file it accepts must give one curve of at least one row, times never
 * decreasing, every value finite.
 */
#include <math.h>

#include "cli.h"
#include "fuzz_common.h"
#include "plot.h"

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static plot_set set; /* about 15 kB: not on the stack */

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    fuzz_init("history.csv");
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *path = fuzz_file_write(data, size);
    plot_set_init(&set, "fuzz");
    int st = plot_set_read_csv(&set, path);
    if (set.n != 1)
        fuzz_fail("plot_set_read_csv left %zu curves (status %d)", set.n, st);
    if (st == CLI_EXIT_OK) {
        const plot_curve *c = &set.curves[0];
        if (c->n == 0 || c->n > c->cap || c->n > (size_t)PLOT_MAX_ROWS)
            fuzz_fail("curve of %zu rows (capacity %zu)", c->n, c->cap);
        for (size_t i = 0; i < c->n; i++) {
            if (!isfinite(c->t[i]) || !isfinite(c->theta[i]) || !isfinite(c->omega[i]) || !isfinite(c->drive[i]) ||
                !isfinite(c->friction[i]))
                fuzz_fail("row %zu: a value that is not finite", i + 1);
            if (i && c->t[i] < c->t[i - 1])
                fuzz_fail("row %zu: time goes backwards", i + 1);
        }
    } else if (st != CLI_EXIT_INPUT && st != CLI_EXIT_IO) {
        fuzz_fail("plot_set_read_csv returned %d", st);
    }
    plot_set_free(&set);
    return 0;
}
