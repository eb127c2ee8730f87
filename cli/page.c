/*
 * The page of the program's figures (plot.h, plot_page): --size WxH, the
 * layout's size in px at 96 dpi, and --dpi N, the raster's resolution, set
 * once from the command line and read by the drawing code (through the
 * plotting module's host, plot_module.h) for every page it draws. Both are
 * parsed strictly here: whole numbers in their ranges, one error line
 * naming the option otherwise.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "plot.h"

static plot_page page; /* zeros: each figure's own size, 96 dpi */

plot_page *cli_page_options(void) { return &page; }
const plot_page *plot_page_in_use(void) { return &page; }

/* A whole number from lo to hi at *s, ending at a character of `ends`
 * (NUL included); -1 otherwise. */
static long whole(const char **s, long lo, long hi, const char *ends)
{
    const char *p = *s;
    long v = 0;
    if (*p < '0' || *p > '9')
        return -1;
    while (*p >= '0' && *p <= '9') {
        v = 10 * v + (*p - '0');
        if (v > hi)
            return -1;
        p++;
    }
    if (!strchr(ends, *p) || v < lo)
        return -1;
    *s = p;
    return v;
}

int cli_page_size_parse(const char *text, plot_page *pg)
{
    const char *p = text;
    long w = whole(&p, 100, 20000, "x");
    long h = -1;
    if (w > 0 && *p == 'x') {
        p++;
        h = whole(&p, 100, 20000, "");
    }
    if (w < 0 || h < 0)
        return cli_fail(CLI_EXIT_INPUT, "--size '%.40s': must be WxH, whole pixels from 100 to 20000 each (e.g. "
                                        "1600x900)", text);
    pg->width_px = (double)w;
    pg->height_px = (double)h;
    return 0;
}

int cli_page_dpi_parse(const char *text, plot_page *pg)
{
    const char *p = text;
    long d = whole(&p, 24, 2400, "");
    if (d < 0)
        return cli_fail(CLI_EXIT_INPUT, "--dpi '%.40s': must be a whole number from 24 to 2400 (PNG; 96 draws the "
                                        "layout's pixels as they are)", text);
    pg->dpi = (double)d;
    return 0;
}

int cli_page_option(int argc, char **argv, int *i)
{
    const char *a = argv[*i];
    int size = strcmp(a, "--size") == 0;
    if (!size && strcmp(a, "--dpi") != 0)
        return 0;
    if (*i + 1 >= argc) {
        cli_fail(CLI_EXIT_INPUT, "option %s needs a value: %s", a, size ? "WxH in pixels" : "a whole number, e.g. 300");
        return -1;
    }
    const char *v = argv[++*i];
    return (size ? cli_page_size_parse(v, &page) : cli_page_dpi_parse(v, &page)) ? -1 : 1;
}
