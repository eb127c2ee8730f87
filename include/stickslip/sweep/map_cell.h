/*
 * One cell of a stability map (`stickslip map`, the Python package's
 * stickslip.map): the configuration with two keys set to a cell's values,
 * judged as the map judges it. A pendulum cell is its exact limit cycle
 * (ss_cycle_analyse) from the breakaway; a lumped or distributed string's
 * cell is its verdict from rest (ss_config_verdict), or with run.duration /
 * run.settle set a run measured over that window. The CLI (map, sweep,
 * ensemble: cli/cells.c) and the Python package call these, so their maps
 * hold the same doubles.
 */
#ifndef STICKSLIP_MAP_CELL_H
#define STICKSLIP_MAP_CELL_H

#include "stickslip/config/config.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct ss_map_cell {
    int valid;      /* 0: the cell's parameters are invalid (the other fields mean nothing) */
    int stick_slip; /* 1: stick-slip (a string model: stick-slip or irregular) */
    int steady;     /* a pendulum cell in steady sliding: period NAN, peak phi, the rest 0 */
    int open;       /* a string model: undecided or irregular (no boundary placed next to it) */
    int verdict;    /* a string model: enum ss_verdict, or -1 measured over the run.duration window */
    int k;          /* a string model's stick-slip: cycle_breakaways */
    double period;         /* s (NAN without stick-slip) */
    double stick_fraction; /* time stuck / period */
    double peak;           /* peak bit speed, rad/s */
    double torque_range;   /* drive (pendulum) or surface (string models) torque max - min, N m */
    double ssi;            /* (max - min) / (2 mean) of the bit speed */
} ss_map_cell;

/* A string model's cell from cfg as it stands, case `which`: its verdict
 * from rest, or with run.duration/run.settle set a run measured after
 * run.settle (distributed: the distributed string's). */
void ss_map_cell_string(const ss_config *cfg, size_t which, int distributed, ss_map_cell *out);
/* The pendulum's cell from resolved parameters, case `which`: its exact limit cycle. */
void ss_map_cell_pendulum(const ss_params *p, size_t which, ss_map_cell *out);
/* The cell at (xv, yv) of keys x_key, y_key, case `which` (the first when
 * which >= the cell's cases). work is a configuration the call may modify
 * (a copy of the base; keys are set on it on the general path). fast, when
 * cx and cy are both non-zero (ss_params_patch_find codes of x_key and
 * y_key on the pendulum), is the resolve of the base that is patched
 * instead of resolving again (bit for bit the same); otherwise unused. An
 * invalid cell has out->valid = 0. Thread-safe for distinct work/fast. */
void ss_map_cell_compute(ss_config *work, ss_params *fast, int cx, int cy, const char *x_key, double xv,
                         const char *y_key, double yv, size_t which, ss_map_cell *out);

#ifdef __cplusplus
}
#endif
#endif
