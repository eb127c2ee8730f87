/*
 * A measured record (include/stickslip/fit/fit.h): the CSV read through the
 * unit-aware header of src/units/unit_columns.c, each channel converted to
 * SI by UDUNITS-2, every field a finite number, times strictly increasing.
 * The channel names and their aliases are the table below; a channel the
 * file lacks stays NULL.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "stickslip/fit/fit.h"
#include "units/unit_columns.h"

#define RECORD_MAX_ROWS 50000000 /* 5 10^7: 14 h at 1 kHz */
#define KEY "--data"

/* column 0 is the time; column c + 1 is channel c */
static const ss_unit_column columns[1 + SS_CHANNEL_COUNT] = {
    {{"t", "time", NULL}, "s"},
    {{"drive_speed", "top_drive_speed", "surface_speed"}, "rad/s"},
    {{"bit_speed", "downhole_speed", NULL}, "rad/s"},
    {{"bit_torque", "downhole_torque", "tob"}, "N m"},
    {{"surface_torque", "top_drive_torque", "torque"}, "N m"},
    {{"drive_torque", "motor_torque", NULL}, "N m"},
    {{"wob", "weight_on_bit", NULL}, "N"},
};

const char *ss_channel_name(int channel)
{
    return channel >= 0 && channel < SS_CHANNEL_COUNT ? columns[channel + 1].names[0] : NULL;
}

int ss_channel_find(const char *name)
{
    for (int c = 0; name && c < SS_CHANNEL_COUNT; c++)
        if (strcmp(name, columns[c + 1].names[0]) == 0)
            return c;
    return -1;
}

void ss_record_free(ss_record **r)
{
    if (!r || !*r)
        return;
    free((*r)->t);
    for (int c = 0; c < SS_CHANNEL_COUNT; c++)
        free((*r)->v[c]);
    free(*r);
    *r = NULL;
}

typedef struct reader {
    const char *path;
    ss_record *r;
    size_t cap;
    int has[SS_CHANNEL_COUNT];
} reader;

static int check_header(void *user, const ss_unit_header *h, const char *text, ss_error *err)
{
    reader *rd = user;
    if (h->col[0] < 0)
        return ss_error_set(err, SS_ERR_INPUT, KEY, "%s:%zu: header '%.80s' has no time column (t or time)", rd->path,
                            h->line, text);
    int any = 0;
    for (int c = 0; c < SS_CHANNEL_COUNT; c++)
        any |= rd->has[c] = h->col[c + 1] >= 0;
    if (!any)
        return ss_error_set(err, SS_ERR_INPUT, KEY,
                            "%s:%zu: header '%.80s' names no channel: drive_speed, bit_speed, bit_torque, "
                            "surface_torque, drive_torque or wob",
                            rd->path, h->line, text);
    return SS_OK;
}

static int grow(reader *rd, ss_error *err)
{
    size_t cap = rd->cap ? 2 * rd->cap : 1024;
    double *t = realloc(rd->r->t, cap * sizeof *t);
    if (!t)
        return ss_error_set(err, SS_ERR_NOMEM, KEY, "out of memory");
    rd->r->t = t;
    for (int c = 0; c < SS_CHANNEL_COUNT; c++) {
        if (!rd->has[c])
            continue;
        double *v = realloc(rd->r->v[c], cap * sizeof *v);
        if (!v)
            return ss_error_set(err, SS_ERR_NOMEM, KEY, "out of memory");
        rd->r->v[c] = v;
    }
    rd->cap = cap;
    return SS_OK;
}

static int add_row(void *user, const ss_unit_header *h, char **fields, size_t line, ss_error *err)
{
    reader *rd = user;
    ss_record *r = rd->r;
    if (r->n >= RECORD_MAX_ROWS)
        return ss_error_set(err, SS_ERR_INPUT, KEY, "%s:%zu: more than %d rows", rd->path, line, RECORD_MAX_ROWS);
    int st = r->n == rd->cap ? grow(rd, err) : SS_OK;
    double t;
    if (st || (st = ss_unit_header_value(h, 0, fields, line, &t, err)))
        return st;
    if (r->n && !(t >= r->t[r->n - 1]))
        return ss_error_set(err, SS_ERR_INPUT, KEY, "%s:%zu: time %.17g s is before the row before's %.17g s",
                            rd->path, line, t, r->t[r->n - 1]);
    if (r->n && t == r->t[r->n - 1])
        r->n--; /* a time given twice (a simulate CSV's event): its second row stands */
    for (int c = 0; c < SS_CHANNEL_COUNT; c++)
        if (rd->has[c] && (st = ss_unit_header_value(h, c + 1, fields, line, &r->v[c][r->n], err)))
            return st;
    r->t[r->n++] = t;
    return SS_OK;
}

int ss_record_read_csv(const char *path, ss_record **out, ss_error *err)
{
    *out = NULL;
    if (!path || !*path)
        return ss_error_set(err, SS_ERR_INPUT, KEY, "no record file name");
    reader rd = {path, calloc(1, sizeof(ss_record)), 0, {0}};
    if (!rd.r)
        return ss_error_set(err, SS_ERR_NOMEM, KEY, "out of memory");
    ss_unit_csv spec = {path, KEY, columns, 1 + SS_CHANNEL_COUNT, "t[s],drive_speed[rpm],bit_speed[rpm]", check_header,
                        add_row, &rd};
    size_t rows, lines;
    int st = ss_unit_csv_read(&spec, &rows, &lines, err);
    if (!st && rd.r->n < 3)
        st = ss_error_set(err, SS_ERR_INPUT, KEY, "%s: %zu row%s after the header: a record needs at least 3", path,
                          rd.r->n, rd.r->n == 1 ? "" : "s");
    if (st) {
        ss_record_free(&rd.r);
        return st;
    }
    *out = rd.r;
    return SS_OK;
}
