/*
 * The stability map as a heat map (stickslip map --image): one field of the
 * map (the stick-slip severity index by default) over the two swept keys,
 * with the exact stick-slip boundary drawn over it, its axes labelled with
 * the swept quantities and a caption of the fixed parameters under the
 * title. The colour scale runs from 0 to the field's largest value, or over
 * a fixed range (--zrange) that clips the values outside it to its ends. The
 * grid kept for the picture is at most 1000 x 1000 (larger maps are
 * sampled), so memory stays bounded however many cells the CSV has.
 */
#ifndef STICKSLIP_CLI_MAP_IMAGE_H
#define STICKSLIP_CLI_MAP_IMAGE_H

#include <stddef.h>

#include "plot.h"

#define MAP_IMAGE_MAX 1000

typedef struct map_image {
    long nx, ny;        /* the map's cells */
    int gx, gy;         /* the picture's grid (<= MAP_IMAGE_MAX each) */
    double *value;      /* gx * gy, value[i * gy + j]; NAN where invalid */
    double x0, x1, y0, y1;
    char xlabel[256], ylabel[256], title[256], field[64];
    char caption[640];  /* the fixed parameters, PLplot text ("" for none) */
    int zfixed;         /* 1: the colour scale is [zlo, zhi] (--zrange) */
    double zlo, zhi;
    double *bx, *by;    /* boundary points, in map coordinates */
    long *brow;         /* the row (or -1 - column) each was found on */
    size_t nb, cap;
    unsigned char *mark; /* gx * gy, as value: MAP_MARK_* (0: none) */
    int marked;          /* some cell is marked */
} map_image;

/* Cells drawn in a colour of their own instead of the field's (the lumped
 * string's verdicts that prove neither stick-slip nor its absence). */
enum { MAP_MARK_NONE = 0, MAP_MARK_UNDECIDED = 1, MAP_MARK_IRREGULAR = 2 };

/* 0, or -1 when out of memory. */
int map_image_init(map_image *m, long nx, long ny, double x0, double x1, double y0, double y1);
void map_image_free(map_image *m);
/* The value of cell (i, j) of the map (kept if it is the cell sampled). */
void map_image_set(map_image *m, long i, long j, double v);
/* Marks cell (i, j) of the map (kept if it is the cell sampled). */
void map_image_mark(map_image *m, long i, long j, int mark);
/* A point of the boundary found on map row `row` (or column -1 - c). */
int map_image_add_boundary(map_image *m, double x, double y, long row);
/* Draws it (exit status; errors reported). */
int map_image_render(const map_image *m, plot_format fmt, const char *path);

#endif
