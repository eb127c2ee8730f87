/*
 * Drawing the stability map (see map_image.h) with PLplot through the
 * plotting module's guarded page (plot_render_drawer): the field as an
 * image with a colour bar (white = 0, no stick-slip, through yellow and
 * red to dark red), marked cells (undecided grey, irregular blue) over it,
 * the exact boundary points in black, joined where
 * consecutive rows each cross it once; the title, and under it the caption
 * of the fixed parameters, shrunk (and at worst cut after an item) to fit
 * the page. With a fixed colour scale (--zrange) values outside it take the
 * colour of its nearer end. Part of the plotting module (stickslip-plot.so,
 * plot_module.h).
 */
#include "map_image.h"

#include <math.h>
#include <plplot/plplot.h>
#include <stdlib.h>
#include <string.h>

/* The caption's text is CAPTION_SCALE of the other texts', shrunk down to
 * CAPTION_MIN_SCALE of them before it is cut. */
#define CAPTION_SCALE 0.85
#define CAPTION_MIN_SCALE 0.65
/* A glyph's width over PLplot's character height (plgchr): a little over
 * what the svg and png devices draw on average (about 0.68), so that the
 * estimate errs on the wide side. */
#define GLYPH_WIDTH 0.72

/* Glyphs PLplot draws for PLplot text: #u and #d draw none, #gx (a Greek
 * letter) and ## one each. */
static size_t glyphs(const char *text, size_t len)
{
    size_t n = 0;
    for (size_t k = 0; k < len; k++) {
        if (text[k] != '#' || k + 1 >= len) {
            n++;
        } else if (text[k + 1] == 'g' && k + 2 < len) {
            n++;
            k += 2;
        } else {
            n += text[k + 1] == '#';
            k++;
        }
    }
    return n;
}

/* The caption at disp character heights (of the other texts, text) over the
 * viewport, centred on it like the title: at CAPTION_SCALE of their size if
 * it fits within the page, else smaller, down to CAPTION_MIN_SCALE, and then
 * cut after the last ", "-separated item that fits, with "..." after it. */
static void draw_caption(const char *caption, double text, double disp)
{
    PLFLT xmin, xmax, ymin, ymax, vx0, vx1, vy0, vy1, def, height;
    plgspa(&xmin, &xmax, &ymin, &ymax);
    plgvpd(&vx0, &vx1, &vy0, &vy1);
    plgchr(&def, &height);
    /* centred over the viewport: room up to the nearer page edge, each side */
    double half = vx0 + vx1 < 1.0 ? 0.5 * (vx0 + vx1) : 1.0 - 0.5 * (vx0 + vx1);
    double room = (2.0 * half - 0.04) * (xmax - xmin); /* mm */
    size_t len = strlen(caption);
    double width = (double)glyphs(caption, len) * GLYPH_WIDTH * height;
    double scale = width * CAPTION_SCALE > room ? room / width : CAPTION_SCALE;
    char cut[sizeof ((map_image *)0)->caption + 4];
    const char *shown = caption;
    if (scale < CAPTION_MIN_SCALE) {
        scale = CAPTION_MIN_SCALE;
        size_t keep = 0; /* the longest run of whole items that fits with "..." */
        for (size_t k = 0; k + 1 < len; k++)
            if (caption[k] == ',' && caption[k + 1] == ' ' &&
                (double)(glyphs(caption, k) + 4) * GLYPH_WIDTH * height * scale <= room)
                keep = k;
        if (keep > sizeof cut - 5)
            keep = sizeof cut - 5;
        memcpy(cut, caption, keep);
        snprintf(cut + keep, sizeof cut - keep, "%s...", keep ? ", " : "");
        shown = cut;
    }
    plschr(0.0, text * 1.1 * scale);
    plmtex("t", disp / scale, 0.5, 0.5, shown);
    plschr(0.0, text * 1.1);
}

static int draw_map(const void *ctx, double text, double width_px, double height_px)
{
    (void)width_px;
    (void)height_px;
    const map_image *m = ctx;
    size_t cells = (size_t)m->gx * (size_t)m->gy;
    double vmin = 0.0, vmax = 0.0;
    if (m->zfixed) {
        vmin = m->zlo;
        vmax = m->zhi;
    } else {
        for (size_t k = 0; k < cells; k++)
            if (m->value[k] > vmax)
                vmax = m->value[k];
        if (!(vmax > 0.0))
            vmax = 1.0;
    }
    const double **rows = malloc((size_t)m->gx * sizeof *rows);
    double *clipped = m->zfixed ? malloc(cells * sizeof *clipped) : NULL;
    if (!rows || (m->zfixed && !clipped)) {
        free(rows);
        free(clipped);
        return -1;
    }
    /* a fixed scale: values outside it drawn in the colour of its nearer
     * end (PLplot would leave them out) */
    for (size_t k = 0; clipped && k < cells; k++) {
        double v = m->value[k];
        clipped[k] = v < vmin ? vmin : v > vmax ? vmax : v; /* NAN stays NAN */
    }
    const double *values = clipped ? clipped : m->value;
    for (int i = 0; i < m->gx; i++)
        rows[i] = values + (size_t)i * (size_t)m->gy;
    /* white -> yellow -> red -> dark red */
    static const PLFLT pos[4] = {0.0, 0.3, 0.7, 1.0}, r[4] = {1.0, 1.0, 0.85, 0.4}, g[4] = {1.0, 0.9, 0.15, 0.0},
                       b[4] = {1.0, 0.3, 0.1, 0.05};
    plscmap1l(1, 4, pos, r, g, b, NULL);
    pladv(0);
    plschr(0.0, text * 1.1);
    plvpor(0.11, 0.80, 0.12, 0.86);
    double dx = m->nx > 1 ? 0.5 * (m->x1 - m->x0) / (m->nx - 1) : 0.5, dy = m->ny > 1 ? 0.5 * (m->y1 - m->y0) / (m->ny - 1) : 0.5;
    double wx0 = m->x0 - dx, wx1 = m->x1 + dx, wy0 = m->y0 - dy, wy1 = m->y1 + dy;
    plwind(wx0, wx1, wy0, wy1);
    /* plimagefr takes the data at cell corners: without a transformation it
     * would draw gx - 1 by gy - 1 cells and drop the last row and column.
     * The corners of the gx by gy cells, index i at x = xg[i], instead. */
    PLFLT *xg = malloc(((size_t)m->gx + 1) * sizeof *xg), *yg = malloc(((size_t)m->gy + 1) * sizeof *yg);
    if (!xg || !yg) {
        free(rows);
        free(xg);
        free(yg);
        return -1;
    }
    for (int i = 0; i <= m->gx; i++)
        xg[i] = wx0 + (wx1 - wx0) * i / m->gx;
    for (int j = 0; j <= m->gy; j++)
        yg[j] = wy0 + (wy1 - wy0) * j / m->gy;
    PLcGrid grid = {xg, yg, NULL, m->gx + 1, m->gy + 1, 0};
    plimagefr(rows, m->gx, m->gy, 0.0, m->gx, 0.0, m->gy, vmin, vmax, vmin, vmax, pltr1, &grid);
    free(rows);
    free(clipped);
    free(xg);
    free(yg);
    if (m->marked) {
        /* marked cells over the field: grey undecided, blue irregular */
        plscol0(COL_FIRST_CURVE, 160, 160, 160);
        plscol0(COL_FIRST_CURVE + 1, 70, 130, 210);
        double cx = (wx1 - wx0) / m->gx, cy = (wy1 - wy0) / m->gy;
        for (int i = 0; i < m->gx; i++)
            for (int j = 0; j < m->gy; j++) {
                int k = m->mark[(size_t)i * (size_t)m->gy + (size_t)j];
                if (!k)
                    continue;
                PLFLT fx[4] = {wx0 + i * cx, wx0 + (i + 1) * cx, wx0 + (i + 1) * cx, wx0 + i * cx};
                PLFLT fy[4] = {wy0 + j * cy, wy0 + j * cy, wy0 + (j + 1) * cy, wy0 + (j + 1) * cy};
                plcol0(k == MAP_MARK_UNDECIDED ? COL_FIRST_CURVE : COL_FIRST_CURVE + 1);
                plfill(4, fx, fy);
            }
    }
    plcol0(COL_INK);
    plot_line_width(1.0);
    plbox("bcnst", 0.0, 0, "bcnstv", 0.0, 0);
    pllab(m->xlabel, m->ylabel, "");
    /* upwards from the plot: the marks' key, the caption, the title */
    double line = 1.4; /* clear of the plot by a subscript's depth */
    if (m->marked) {
        plmtex("t", line, 0.5, 0.5, "grey: undecided, blue: irregular (neither verdict proven: no boundary drawn)");
        line += 1.4;
    }
    if (*m->caption) {
        draw_caption(m->caption, text, line);
        line += 1.4;
    }
    plmtex("t", line + 0.2, 0.5, 0.5, m->title);
    /* the boundary: dots, joined along runs of rows that cross it once */
    plot_line_width(2.0);
    size_t prev = (size_t)-1, prev2 = (size_t)-1; /* the two row points before k */
    for (size_t k = 0; k < m->nb; k++) {
        PLFLT x = m->bx[k], y = m->by[k];
        plpoin(1, &x, &y, 1);
        if (m->brow[k] < 0)
            continue; /* found along a column */
        size_t next = k + 1;
        while (next < m->nb && m->brow[next] < 0)
            next++;
        int single = next >= m->nb || m->brow[next] != m->brow[k];
        if (prev != (size_t)-1 && single && m->brow[prev] == m->brow[k] - 1 &&
            (prev2 == (size_t)-1 || m->brow[prev2] != m->brow[prev])) {
            PLFLT lx[2] = {m->bx[prev], m->bx[k]}, ly[2] = {m->by[prev], m->by[k]};
            plline(2, lx, ly);
        }
        prev2 = prev;
        prev = k;
    }
    plot_line_width(1.0);
    plot_colorbar(m->field, vmin, vmax);
    return 0;
}

int map_image_render(const map_image *m, plot_format fmt, const char *path)
{
    plot_drawer d = {1000.0, 760.0, draw_map, m};
    return plot_render_drawer(&d, fmt, path);
}
