/*
 * Target "data": the reader of `stickslip plot --data FILE --x COL --y COL`
 * (cli/data_plot_read.c, data_plot_read), which takes any CSV a user has.
 * The input's first byte picks the columns asked for (by number, by name,
 * by name with its unit, several at once), the rest is the file. A file it
 * accepts must give at least one row and one to ten series, every value
 * finite or NAN (a gap), never infinite; a refusal is an input or I/O status.
 */
#include <math.h>

#include "cli.h"
#include "data_plot.h"
#include "fuzz_common.h"

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static data_plot plot; /* its labels: not on the stack */

static const char *const selections[][2] = {
    {"1", "2"}, {"t", "v"}, {"time", "bit speed,torque"}, {"Time", "2,3,4"}, {"t_s", "bit_speed_rpm"},
    {"time [s]", "bit speed [rpm]"}, {"2", "1,1"}, {"x", "y (kft.lbf)"},
};

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    fuzz_init("data.csv");
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size == 0)
        return 0;
    const char *const *pick = selections[data[0] % (sizeof selections / sizeof selections[0])];
    const char *path = fuzz_file_write(data + 1, size - 1);
    int st = data_plot_read(&plot, path, pick[0], pick[1]);
    if (st == CLI_EXIT_OK) {
        if (plot.n == 0 || plot.n > plot.cap || plot.n > (size_t)PLOT_MAX_ROWS)
            fuzz_fail("%zu rows (capacity %zu)", plot.n, plot.cap);
        if (plot.n_series == 0 || plot.n_series > DATA_PLOT_MAX_SERIES)
            fuzz_fail("%zu series", plot.n_series);
        for (size_t i = 0; i < plot.n; i++) {
            if (isinf(plot.x[i]))
                fuzz_fail("row %zu: x is infinite", i + 1);
            for (size_t k = 0; k < plot.n_series; k++)
                if (isinf(plot.series[k].y[i]))
                    fuzz_fail("row %zu: series %zu is infinite", i + 1, k + 1);
        }
        data_plot_free(&plot);
    } else if (st != CLI_EXIT_INPUT && st != CLI_EXIT_IO) {
        fuzz_fail("data_plot_read returned %d", st);
    }
    return 0;
}
