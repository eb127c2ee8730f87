/*
 * The plotting module of the command-line program (kept out of the library,
 * which stays libm-only): time histories of one or more friction cases
 * ("curves") drawn with PLplot as the paper's Figs. 2-6 - relative angle,
 * driving torque, friction torque, relative speed, phase trajectory - or as a
 * summary sheet of all five panels, in SVG, PNG or PDF. Curves come from the
 * library (plot_data.c) or from CSV files written by `simulate` (plot_csv.c);
 * plot.c draws them. Every function that can fail reports one line on stderr
 * and returns an exit status (cli.h); 0 is success.
 */
#ifndef STICKSLIP_CLI_PLOT_H
#define STICKSLIP_CLI_PLOT_H

#include <stddef.h>

#include "stickslip.h"

/* What a figure shows; the paper's figure numbers are PLOT_DISPLACEMENT + 2. */
typedef enum plot_figure {
    PLOT_DISPLACEMENT, /* Fig. 2: theta_Br(t), rad */
    PLOT_TORQUE,       /* Fig. 3: driving torque on the bit, N m */
    PLOT_FRICTION,     /* Fig. 4: friction torque on the bit, N m */
    PLOT_VELOCITY,     /* Fig. 5: relative speed theta_Br'(t), rad/s */
    PLOT_PHASE,        /* Fig. 6: theta_Br' against theta_Br, stick line -phi */
    PLOT_SUMMARY,      /* the five above on one page */
    /* the rig's quantities (not in the paper) */
    PLOT_SURFACE_TORQUE, /* the torque at the top of the string, N m (kft.lbf in field units) */
    PLOT_DRIVE_SPEED,    /* the top drive's (or rotary table's) speed, rpm */
    PLOT_BIT_SPEED,      /* the bit's speed, rpm */
    PLOT_RIG,            /* the three above on one page, one above the other */
    PLOT_N_FIGURES
} plot_figure;
/* The figures the study writes: the paper's five and their summary. */
#define PLOT_N_STUDY_FIGURES (PLOT_SUMMARY + 1)

typedef enum plot_format { PLOT_SVG, PLOT_PNG, PLOT_PDF, PLOT_N_FORMATS } plot_format;

/* One case's time history, rows in order (an event instant appears twice,
 * so jumps are drawn vertical). The arrays are owned by the curve. For the
 * lumped string (string.model = lumped) the bit is measured relative to the
 * top drive instead of the rotary table: theta = theta_bit - theta_top
 * (-twist), omega = bit_speed - drive_speed, drive = the string's torque on
 * the bit, friction = the chain's friction torque (T_f, the pendulum's sign). */
typedef struct plot_curve {
    char label[160];    /* legend entry, PLplot text (escapes such as #gm allowed) */
    size_t n, cap;
    double *t, *theta, *omega, *drive, *friction;
    /* the rig's quantities, rad/s and N m: the bit's speed, the top drive's
     * (the pendulum's table: phi) and the torque at the string's top (the
     * pendulum's massless spring carries the driving torque up) */
    double *bit_speed, *drive_speed, *surface;
    double *set_point;  /* the speed the drive is told, rad/s (NAN: none, a torque drive, the pendulum) */
    double table_speed; /* phi, rad/s: Fig. 6's stick line at -phi; NAN: none
                         * (the lumped string's drive speed when it is constant) */
} plot_curve;

/* The curves of one figure, overlaid in order (colours by position). */
typedef struct plot_set {
    plot_curve curves[SS_MAX_CASES];
    size_t n;
    char title[256]; /* the case set, PLplot text (see cli_figures_escape) */
    int lumped;      /* a lumped string is drawn: captions say "top drive", not "rotary table" */
    int paper;       /* the seed paper's own study: captions name its figures (Fig. 2 ...) */
    int field;       /* field units: speeds in rpm, torques in kft.lbf (else rad/s, N m) */
} plot_set;

/* Rows a curve may hold: memory stays below ~50 MB per curve. */
#define PLOT_MAX_ROWS 1000000L

/* ---- the curves (plot_data.c) ---- */

/* An empty set with the given case-set title. */
void plot_set_init(plot_set *set, const char *title);
/* Frees every curve's arrays; the set is empty afterwards. */
void plot_set_free(plot_set *set);
/* A new empty curve at the end of the set; NULL when the set is full. */
plot_curve *plot_set_add(plot_set *set, const char *label, double table_speed);
/* Appends one row; 0, or -1 when out of memory or beyond PLOT_MAX_ROWS. */
int plot_curve_push(plot_curve *c, const ss_sample *s);
/* Every case of p, simulated by the library over opts (exit status). */
int plot_set_simulate(plot_set *set, const ss_params *p, const ss_run_options *opts);

/* The lumped string: one row from a chain sample, mapped as above (the
 * chain's friction_torque as it is: T_f with the pendulum's sign), with the
 * drive's set point at its time (rad/s, NAN: none); 0 or -1 as
 * plot_curve_push. */
int plot_curve_push_chain(plot_curve *c, const ss_chain_sample *s, double set_point);
/* Every friction case of the lumped string of cfg (p its resolution, c the
 * options it came from: named in errors and in the title), each through
 * ss_config_chain and ss_chain_run from rest over duration, sampled every
 * dt, with the solver keys of cfg; or of the distributed string, each
 * through ss_config_dstring (its step dividing dt) and ss_dstring_run. The stick line is the drive speed of a
 * speed drive (drive.mode = speed), none otherwise. Sets the set's title:
 * the case set, nodes, drive and friction law. Exit status. */
struct cli_common;
int plot_set_simulate_chain(plot_set *set, const struct cli_common *c, const ss_config *cfg, const ss_params *p,
                            double duration, double dt);

/* The distributed string (string.model = distributed) runs through
 * plot_set_simulate_chain as well: its samples are the chain's. The case
 * set of a distributed string in PLplot text (source, nodes and length,
 * drive, bit; then `what` after "; " if not empty), and the legend entry of
 * its case i (the friction case, or "bit off bottom"). */
struct ss_dstring;
void plot_dstring_title(const struct cli_common *c, const struct ss_dstring *s, const char *what, char *out,
                        size_t size);
void plot_dstring_case_label(const ss_params *p, const struct ss_dstring *s, size_t i, char *out, size_t size);

/* ---- CSV time histories (plot_csv.c) ---- */

/* Reads a CSV written by `stickslip simulate` as one more curve, labelled
 * with the file's name. The header must be exactly the simulate columns of
 * the pendulum (every row 6 finite numbers and a phase) or of the lumped
 * string (10 numbers, the set point's may be empty, and a phase, or the 9
 * of older files; mapped as plot_curve_push_chain, the
 * stick line at the drive speed when every row has the same one), times
 * never decreasing. Exit
 * status 1 when the file cannot be read, 2 when it is malformed (the error
 * names the file and line). */
int plot_set_read_csv(plot_set *set, const char *path);

/* ---- drawing (plot.c) ---- */

/* "displacement", ..., "phase", "all" (the summary). */
const char *plot_figure_name(plot_figure f);
/* Base file name, e.g. "fig2-displacement", "summary". */
const char *plot_figure_file(plot_figure f);
/* "svg", "png", "pdf". */
const char *plot_format_name(plot_format fmt);
/* 0 and *f set when text names a figure (or "all"); -1 otherwise. */
int plot_figure_parse(const char *text, plot_figure *f);
int plot_format_parse(const char *text, plot_format *fmt);

/* Draws figure f of the set into path (written atomically, see output.h:
 * never a partial file). PLplot never reads stdin and never exits the
 * program; its messages become the one error line. Exit status. */
int plot_render(const plot_set *set, plot_figure f, plot_format fmt, const char *path);

/* Any page drawn with PLplot calls, under the same guards as the figures
 * (device checked, no menu, no stdin, errors caught, file written
 * atomically): draw is called between plinit and plend with the text scale
 * and page size; it returns 0, or -1 when out of memory. */
typedef struct plot_drawer {
    double width_px, height_px;
    int (*draw)(const void *ctx, double text_scale, double width_px, double height_px);
    const void *ctx;
} plot_drawer;
int plot_render_drawer(const plot_drawer *d, plot_format fmt, const char *path);

/* The page of every figure the program draws (--size, --dpi): its size in
 * px at 96 dpi (0: each figure's own, 1000 x 700 and so on; the figure's
 * layout is scaled to fit it, text and lines with the smaller of the two
 * ratios) and the raster's resolution (0: 96). A PNG has size x dpi/96
 * pixels and looks the same at any dpi (text and lines scale with it); SVG
 * and PDF take the size (in pt) only. Program state, set once from the command line
 * (cli_page_options) and read by the module at each page. */
typedef struct plot_page {
    double width_px, height_px;
    double dpi;
} plot_page;
plot_page *cli_page_options(void);
/* The page in use, as the drawing code reads it (the program's, through the
 * module's host). */
const plot_page *plot_page_in_use(void);
/* Parses --size WxH (whole px, 100 to 20000 each) and --dpi N (24 to 2400)
 * into the page; exit status, errors name the option (cmd_plot.c). */
int cli_page_size_parse(const char *text, plot_page *page);
int cli_page_dpi_parse(const char *text, plot_page *page);
/* Tries argv[*i] as --size or --dpi (consuming its value) into the page in
 * use: 1 if it was one, 0 if not, -1 on an error (reported). */
int cli_page_option(int argc, char **argv, int *i);

/* Colour-map-0 entries every page has (set by the guards above): the
 * curves' palette is COL_FIRST_CURVE + i, i < PLOT_PALETTE_SIZE. */
enum plot_colour { COL_BACKGROUND, COL_INK, COL_GRID, COL_STICK, COL_FIRST_CURVE };
#define PLOT_PALETTE_SIZE 10

/* Inside a drawer: the polyline (x[i], y[i]) in the current window (x0..x1,
 * y0..y1 over a plot area of w x h px), thinned to a tenth of a pixel as
 * the figures' curves are. 0, or -1 when out of memory. */
int plot_polyline(const double *x, const double *y, size_t n, double x0, double x1, double y0, double y1, double w,
                  double h);
/* The same, broken where x or y is not finite: each run of finite points
 * its own polyline (a gap in the data stays a gap). */
int plot_polyline_gaps(const double *x, const double *y, size_t n, double x0, double x1, double y0, double y1,
                       double w, double h);
/* Inside a drawer: a page's title and, under it, the line naming its case,
 * in the band above y1 (normalized page coordinates); the text scale is left
 * at the smaller line's. */
void plot_titles(const char *caption, const char *title, double text, double y1);
/* Inside a drawer: PLplot's line width, scaled with the page's raster
 * resolution (plwidth's, which stays in device pixels otherwise). */
void plot_line_width(double width);
/* A range lo..hi widened by margin (a fraction of it) on each side; a
 * flat one (lo == hi up to rounding) by 5% of its value. */
void plot_widen(double *lo, double *hi, double margin);
/* Inside a drawer: the legend of count curves in the palette's colours,
 * placed at (x, y) relative to the viewport by position (PL_POSITION_*). */
void plot_legend(const char *const *labels, size_t count, int position, double x, double y, double line_length,
                 double text_scale);
/* Inside a drawer: the colour bar of the current image's palette, right of
 * the viewport, from lo to hi, labelled. */
void plot_colorbar(const char *label, double lo, double hi);

#endif
