/*
 * The unit system of the program's CSV output (issue 12: --units si|field):
 * the factor and the column suffix of each quantity. SI is the library's
 * own (rad/s, N m, m: factors of exactly 1, so the output is what it was);
 * field is rpm, kft.lbf and ft, by the exact definitions (1 rev = 2 pi rad,
 * 1 ft = 0.3048 m, 1 lbf = 0.45359237 kg x 9.80665 m/s^2). Program state,
 * set once from the command line, before any output.
 */
#include <string.h>

#include "cli.h"

static const double pi = 3.14159265358979323846;

static const cli_units si = {0, 1.0, 1.0, 1.0, "rad_s", "Nm", "m"};
static cli_units field = {1, 0.0, 0.0, 0.0, "rpm", "kft_lbf", "ft"};
static const cli_units *current = &si;

int cli_units_select(const char *name)
{
    if (strcmp(name, "si") == 0) {
        current = &si;
        return 0;
    }
    if (strcmp(name, "field") == 0) {
        field.speed = 60.0 / (2.0 * pi);
        field.torque = 1.0 / (1000.0 * 0.3048 * 0.45359237 * 9.80665);
        field.length = 1.0 / 0.3048;
        current = &field;
        return 0;
    }
    return -1;
}

const cli_units *cli_units_in_use(void)
{
    return current;
}
