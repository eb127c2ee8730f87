/*
 * One case of a sweep (cli/cells.c), shared by `map`, `sweep` and
 * `ensemble`: a swept key's grid (KEY=LO:HI:N), the verdict and limit-cycle
 * statistics of one parameter set (the pendulum's exact cycle, a string
 * model's verdict from rest, or its run measured after run.settle), and
 * the CSV row of a case: the swept values, stick_slip, period_s,
 * stick_fraction, the peak bit speed, the torque range and ssi, and for a
 * string model measure, verdict and cycle_breakaways.
 */
#ifndef STICKSLIP_CLI_CELLS_H
#define STICKSLIP_CLI_CELLS_H

#include <stddef.h>

#include "stickslip.h"

typedef struct cli_axis {
    char key[128];
    double lo, hi;
    long n;
} cli_axis;

/* opt KEY=LO:HI:N into a; 0 or the exit status (reported). */
int cli_parse_axis(const char *opt, const char *text, cli_axis *a);
/* The i-th of the axis's n values, LO and HI exactly at the ends. */
double cli_axis_value(const cli_axis *a, long i);

/* A case's verdict and statistics: the library's (src/sweep/map_cell.c). */
typedef ss_map_cell cli_cell;

/* A string model's case: its verdict from rest (ss_config_verdict), or with
 * run.duration/run.settle set a run measured after run.settle; invalid
 * (valid 0) when the config is refused. */
void cli_cell_string_model(const ss_config *work, size_t which, int distributed, cli_cell *out);
/* The pendulum's case from resolved parameters: its exact limit cycle. */
void cli_cell_pendulum(const ss_params *p, size_t which, cli_cell *out);
/* Any case: cfg as it stands, case `which` (SI values). */
void cli_cell_compute(const ss_config *cfg, size_t which, cli_cell *out);
/* The peak bit speed and torque range in the units in use (--units). */
void cli_cell_to_units(cli_cell *c);

#define CLI_CELL_ROW_TEXT 256 /* room for the fields after the keys (8 numbers of <= 25 characters) */
/* The row at p: n_keys values, then the case's fields (string_model: with
 * the verdict columns), the peak and torque range as the cell holds them
 * (cli_cell_to_units: in the units in use); the row's end (after its '\n').
 * p needs n_keys * 32 + CLI_CELL_ROW_TEXT bytes. */
char *cli_cell_format_row(const double *keys, int n_keys, const cli_cell *c, int string_model, char *p);
/* A row cli_cell_format_row wrote, read back (its keys skipped): 0, or -1
 * when it is not such a row. The numbers are the row's (as written: the
 * peak and torque range in the units they were written in). */
int cli_cell_parse_row(const char *row, int n_keys, int string_model, cli_cell *c);
/* The header's field names after the keys (no newline). */
const char *cli_cell_header(int string_model, char *buf, size_t size);

#endif
