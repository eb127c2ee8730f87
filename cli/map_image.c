/*
 * The stability map's picture (see map_image.h): the grid and the boundary
 * points kept while the map runs. Drawing it is map_image_draw.c, in the
 * plotting module (plot_module.h).
 */
#include "map_image.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

int map_image_init(map_image *m, long nx, long ny, double x0, double x1, double y0, double y1)
{
    memset(m, 0, sizeof *m);
    m->nx = nx;
    m->ny = ny;
    m->gx = (int)(nx < MAP_IMAGE_MAX ? nx : MAP_IMAGE_MAX);
    m->gy = (int)(ny < MAP_IMAGE_MAX ? ny : MAP_IMAGE_MAX);
    m->x0 = x0;
    m->x1 = x1;
    m->y0 = y0;
    m->y1 = y1;
    m->value = malloc((size_t)m->gx * (size_t)m->gy * sizeof *m->value);
    m->mark = calloc((size_t)m->gx * (size_t)m->gy, 1);
    if (!m->value || !m->mark)
        return -1;
    for (size_t k = 0; k < (size_t)m->gx * (size_t)m->gy; k++)
        m->value[k] = NAN;
    return 0;
}

void map_image_free(map_image *m)
{
    free(m->value);
    free(m->mark);
    free(m->bx);
    free(m->by);
    free(m->brow);
    memset(m, 0, sizeof *m);
}

void map_image_set(map_image *m, long i, long j, double v)
{
    long gi = i * m->gx / m->nx, gj = j * m->gy / m->ny;
    m->value[gi * m->gy + gj] = v;
}

void map_image_mark(map_image *m, long i, long j, int mark)
{
    long gi = i * m->gx / m->nx, gj = j * m->gy / m->ny;
    m->mark[gi * m->gy + gj] = (unsigned char)mark;
    m->marked |= mark != MAP_MARK_NONE;
}

int map_image_add_boundary(map_image *m, double x, double y, long row)
{
    if (m->nb == m->cap) {
        size_t cap = m->cap ? 2 * m->cap : 1024;
        double *bx = realloc(m->bx, cap * sizeof *bx);
        if (bx)
            m->bx = bx;
        double *by = realloc(m->by, cap * sizeof *by);
        if (by)
            m->by = by;
        long *br = realloc(m->brow, cap * sizeof *br);
        if (br)
            m->brow = br;
        if (!bx || !by || !br)
            return -1;
        m->cap = cap;
    }
    m->bx[m->nb] = x;
    m->by[m->nb] = y;
    m->brow[m->nb] = row;
    m->nb++;
    return 0;
}
