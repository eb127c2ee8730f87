/*
 * The distributed string's pictures along the depth (issue 11): depth
 * profiles at chosen times (torque and speed against measured depth, stuck
 * stretches marked) and a time x depth picture of the speed (stuck cells in
 * black). The program fills them from one run each (depth_plot_data.c,
 * through ss_dstring_run's whole-string view); the plotting module draws
 * them (depth_plot_draw.c, plot_module.h). The picture is downsampled to at
 * most DEPTH_TIME_MAX_COLUMNS x DEPTH_TIME_MAX_ROWS cells (every k-th node,
 * every m-th sample), so memory stays bounded however long the run.
 */
#ifndef STICKSLIP_CLI_DEPTH_PLOT_H
#define STICKSLIP_CLI_DEPTH_PLOT_H

#include <stddef.h>

#include "plot.h"

#define DEPTH_MAX_PROFILES 10 /* one colour of the palette each */
#define DEPTH_TIME_MAX_COLUMNS 1000
#define DEPTH_TIME_MAX_ROWS 500

/* The string's sections along the depth (their names from [section.N]
 * name), drawn as boundaries in both pictures; at most DEPTH_MAX_SECTIONS
 * (the first ones: a longer table is drawn without its lower boundaries). */
#define DEPTH_MAX_SECTIONS 64
typedef struct depth_sections {
    size_t n;
    double top[DEPTH_MAX_SECTIONS], bottom[DEPTH_MAX_SECTIONS]; /* md, in the pictures' length unit */
    char name[DEPTH_MAX_SECTIONS][2 * SS_MAX_TEXT];             /* PLplot text (its '#' doubled) */
} depth_sections;

/* Profiles at the sample nearest each asked time (within half a sample). */
typedef struct depth_profiles {
    size_t nodes;                    /* of the string */
    size_t n;                        /* profiles taken (all asked, once the run has ended) */
    double t[DEPTH_MAX_PROFILES];    /* the sample's time of each, s */
    double *md;                      /* [nodes] measured depth, m */
    double *torque, *speed;          /* [n * nodes]: profile p at [p * nodes + k]; N m, rad/s */
    unsigned char *stuck;            /* [n * nodes]: 1 where node k is stuck */
    char title[256];                 /* PLplot text */
    int field;                       /* md in ft, torque in kft.lbf, speed in rpm (converted so) */
    depth_sections sections;
} depth_profiles;

/* The speed over time (columns) and depth (rows). */
typedef struct depth_time {
    int gx, gy;            /* columns (samples kept), rows (nodes kept) */
    int filled;            /* columns filled so far (the picture's width once the run has ended) */
    long sample_every;     /* samples (of --dt) between columns */
    size_t nodes;          /* of the string; the rows are evenly spread nodes, both ends included */
    double *t;             /* [gx] the columns' times, s */
    double *md;            /* [gy] the rows' measured depths, m */
    double *speed;         /* [gx * gy]: column i, row j at [i * gy + j]; rad/s */
    unsigned char *stuck;  /* [gx * gy], as speed: 1 stuck */
    char title[256];       /* PLplot text */
    int field;             /* md in ft, speed in rpm (converted so) */
    depth_sections sections;
} depth_time;

/* ---- filling them (depth_plot_data.c, the program; in the units of
 * --units, SI unless field) ---- */

struct cli_common;
/* Friction case `case_index` of the distributed string of cfg (p its
 * resolution, c the options it came from) from rest over duration, sampled
 * every dt: the profiles at times[0..n_times-1] (increasing, <= duration,
 * n_times <= DEPTH_MAX_PROFILES). Exit status (errors reported). */
int depth_profiles_simulate(depth_profiles *d, const struct cli_common *c, const ss_config *cfg, const ss_params *p,
                            size_t case_index, double duration, double dt, const double *times, size_t n_times);
void depth_profiles_free(depth_profiles *d);
/* The same run into the time x depth picture. Exit status. */
int depth_time_simulate(depth_time *d, const struct cli_common *c, const ss_config *cfg, const ss_params *p,
                        size_t case_index, double duration, double dt);
void depth_time_free(depth_time *d);

/* ---- drawing them (depth_plot_draw.c, the plotting module; the program
 * reaches them through plot_loader.c) ---- */

/* Torque and speed against depth (md downwards), one colour per time,
 * stuck stretches drawn heavy and in a strip beside them. Exit status. */
int depth_profiles_render(const depth_profiles *d, plot_format fmt, const char *path);
/* Time across, md downwards, speed in colour with its bar, stuck in black. */
int depth_time_render(const depth_time *d, plot_format fmt, const char *path);

#endif
