/*
 * The unit system of the program's output (issue 12: --units si|field and
 * output.units): the factor, the column suffix and the text label of each
 * quantity with a field counterpart (speed, torque, length). SI is the
 * library's own (rad/s, N m, m: factors of exactly 1, so the output is what
 * it was); field is rpm, kft.lbf and ft, by the exact definitions (1 rev =
 * 2 pi rad, 1 ft = 0.3048 m, 1 lbf = 0.45359237 kg x 9.80665 m/s^2). Text
 * and CSV follow the system selected (--units, else output.units); JSON,
 * which programs read, stays SI unless --units field was given on the
 * command line, and then its unit-suffixed keys change suffix too
 * (cli_json_quantity in cli/json_out.c). Program state, set once the config is loaded, before
 * any output.
 */
#include <stdio.h>
#include <string.h>

#include "cli.h"

static const double pi = 3.14159265358979323846;

static const cli_units si = {0, 1.0, 1.0, 1.0, "rad_s", "Nm", "m", "rad/s", "N m", "m"};
static cli_units field = {1, 0.0, 0.0, 0.0, "rpm", "kft_lbf", "ft", "rpm", "kft.lbf", "ft"};
static const cli_units *current = &si;      /* text and CSV */
static const cli_units *json_current = &si; /* JSON */

int cli_units_known(const char *name)
{
    return strcmp(name, "si") == 0 || strcmp(name, "field") == 0;
}

int cli_units_select(const char *name, int explicit_choice)
{
    if (strcmp(name, "si") == 0) {
        current = json_current = &si;
        return 0;
    }
    if (strcmp(name, "field") == 0) {
        field.speed = 60.0 / (2.0 * pi);
        field.torque = 1.0 / (1000.0 * 0.3048 * 0.45359237 * 9.80665);
        field.length = 1.0 / 0.3048;
        current = &field;
        json_current = explicit_choice ? &field : &si;
        return 0;
    }
    return -1;
}

const cli_units *cli_units_in_use(void)
{
    return current;
}

const cli_units *cli_units_json(void)
{
    return json_current;
}

double cli_units_value(const cli_units *u, cli_quantity q, double v)
{
    return v * (q == CLI_Q_SPEED ? u->speed : q == CLI_Q_TORQUE ? u->torque : u->length);
}

const char *cli_units_suffix(const cli_units *u, cli_quantity q)
{
    return q == CLI_Q_SPEED ? u->speed_suffix : q == CLI_Q_TORQUE ? u->torque_suffix : u->length_suffix;
}

const char *cli_units_label(const cli_units *u, cli_quantity q)
{
    return q == CLI_Q_SPEED ? u->speed_label : q == CLI_Q_TORQUE ? u->torque_label : u->length_label;
}
