/*
 * Reading a user's CSV for `plot --data` (data_plot.h). The separator is
 * the header's (',' or else ';' or else a tab); fields may be quoted. Each
 * header field gives a column's name and unit: "name [unit]", "name (unit)",
 * or a unit suffix of the kind simulate writes (bit_speed_rpm,
 * surface_torque_kft_lbf, t_s). Only the chosen columns are parsed; lines
 * starting with '#' and blank lines are skipped; a cell that is blank or one
 * of the usual nulls (NaN, NA, -999.25, the LAS and WITS null) is a gap; a
 * time column in ISO 8601 (2026-12-19T10:00:00.5, with or without the T
 * and a Z) becomes seconds since the first row's. Anything else that is not
 * a finite number is one error line naming the file, line and column.
 */
#define _POSIX_C_SOURCE 200809L
#include "data_plot.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <time.h>

#include "cli.h"
#include "figures.h"

#define MAX_COLUMNS 2000
#define MAX_LINE (1L << 20)

/* A header field's name and unit (both trimmed, without quotes). */
typedef struct column {
    char text[128], name[128], unit[48];
} column;

/* The unit suffixes simulate and map write, longest first, and their units
 * as a label shows them. */
static const struct {
    const char *suffix, *unit;
} suffixes[] = {
    {"_kft_lbf", "kft#[0x00b7]lbf"}, {"_rad_s", "rad/s"}, {"_klbf", "klbf"}, {"_rpm", "rpm"}, {"_kNm", "kN m"},
    {"_rad", "rad"},                 {"_Nm", "N m"},      {"_ft", "ft"},     {"_kN", "kN"},   {"_s", "s"},
    {"_m", "m"},                     {"_N", "N"},
};

static void copy(char *dst, size_t size, const char *src, size_t n)
{
    if (n >= size)
        n = size - 1;
    memcpy(dst, src, n);
    dst[n] = '\0';
}

/* Trims spaces and one pair of double quotes in place; returns the start. */
static char *trim(char *s)
{
    while (*s == ' ' || *s == '\t')
        s++;
    size_t n = strlen(s);
    while (n && (s[n - 1] == ' ' || s[n - 1] == '\t' || s[n - 1] == '\r'))
        s[--n] = '\0';
    if (n >= 2 && s[0] == '"' && s[n - 1] == '"') {
        s[n - 1] = '\0';
        s++;
    }
    return s;
}

/* Splits line in place at sep (a quoted field may hold it); at most max
 * fields; their count, or -1 when there are more. */
static long split(char *line, char sep, char **field, long max)
{
    long n = 0;
    char *p = line;
    for (;;) {
        if (n == max)
            return -1;
        field[n++] = p;
        int quoted = 0;
        while (*p && (quoted || *p != sep)) {
            if (*p == '"')
                quoted = !quoted;
            p++;
        }
        if (!*p)
            break;
        *p++ = '\0';
    }
    for (long i = 0; i < n; i++)
        field[i] = trim(field[i]);
    return n;
}

/* The name and unit of a header field. */
static void parse_column(const char *text, column *c)
{
    copy(c->text, sizeof c->text, text, strlen(text));
    size_t n = strlen(text);
    const char *open = NULL;
    char close = '\0';
    if (n && (text[n - 1] == ']' || text[n - 1] == ')')) {
        close = text[n - 1];
        open = strrchr(text, close == ']' ? '[' : '(');
    }
    if (open && open > text) {
        size_t k = (size_t)(open - text);
        while (k && text[k - 1] == ' ')
            k--;
        copy(c->name, sizeof c->name, text, k);
        copy(c->unit, sizeof c->unit, open + 1, (size_t)(text + n - 1 - open - 1));
        return;
    }
    for (size_t i = 0; i < sizeof suffixes / sizeof suffixes[0]; i++) {
        size_t s = strlen(suffixes[i].suffix);
        if (n > s && strcmp(text + n - s, suffixes[i].suffix) == 0) {
            copy(c->name, sizeof c->name, text, n - s);
            for (char *q = c->name; *q; q++)
                if (*q == '_')
                    *q = ' ';
            copy(c->unit, sizeof c->unit, suffixes[i].unit, strlen(suffixes[i].unit));
            return;
        }
    }
    copy(c->name, sizeof c->name, text, n);
    c->unit[0] = '\0';
}

/* The column named `want` (its text, its name, its name with '_' for ' ',
 * or a 1-based number); -1 when none, -2 when two match. */
static long find_column(const column *cols, long n, const char *want)
{
    char *end;
    errno = 0;
    long k = strtol(want, &end, 10);
    if (*want >= '0' && *want <= '9' && !*end && !errno)
        return k >= 1 && k <= n ? k - 1 : -1;
    long found = -1;
    for (long i = 0; i < n; i++) {
        char spaced[128];
        copy(spaced, sizeof spaced, want, strlen(want));
        for (char *q = spaced; *q; q++)
            if (*q == '_')
                *q = ' ';
        if (strcasecmp(cols[i].text, want) == 0)
            return i; /* the header's own text wins */
        if (strcasecmp(cols[i].name, want) == 0 || strcasecmp(cols[i].name, spaced) == 0) {
            if (found >= 0)
                return -2;
            found = i;
        }
    }
    return found;
}

/* Text shown literally by PLplot ('#' doubled), but for the unit's escapes
 * made here (the suffixes' units are PLplot text already). */
static void label_of(const column *c, char *out, size_t size)
{
    char name[300];
    cli_figures_escape(c->name, name, sizeof name);
    if (!c->unit[0]) {
        if (snprintf(out, size, "%s", name) >= (int)size && size > 4)
            snprintf(out + size - 4, 4, "...");
        return;
    }
    int known = 0;
    for (size_t i = 0; i < sizeof suffixes / sizeof suffixes[0]; i++)
        known |= strcmp(c->unit, suffixes[i].unit) == 0;
    char unit[120];
    if (known)
        snprintf(unit, sizeof unit, "%s", c->unit);
    else
        cli_figures_escape(c->unit, unit, sizeof unit);
    if (snprintf(out, size, "%s [%s]", name, unit) >= (int)size && size > 4)
        snprintf(out + size - 4, 4, "...");
}

static int is_null(const char *s)
{
    static const char *const nulls[] = {"", "nan", "na", "n/a", "null", "-999.25", "-999.250", "-9999"};
    for (size_t i = 0; i < sizeof nulls / sizeof nulls[0]; i++)
        if (strcasecmp(s, nulls[i]) == 0)
            return 1;
    return 0;
}

/* Days from 1970-01-01 of a proleptic Gregorian date. */
static double days_from_civil(long y, long m, long d)
{
    y -= m <= 2;
    long era = (y >= 0 ? y : y - 399) / 400;
    long yoe = y - era * 400;
    long doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
    long doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    return (double)(era * 146097 + doe - 719468);
}

/* An ISO 8601 date and time (YYYY-MM-DD[T ]hh:mm[:ss[.f]][Z]) in seconds
 * since 1970; 0, or -1 when text is not one. */
static int iso_time(const char *text, double *seconds)
{
    int y, mo, d, h, mi, n = 0;
    if (sscanf(text, "%4d-%2d-%2d%*1[T ]%2d:%2d%n", &y, &mo, &d, &h, &mi, &n) != 5 || n == 0)
        return -1;
    const char *p = text + n;
    double s = 0.0;
    if (*p == ':') {
        p++;
        if (!isdigit((unsigned char)p[0]) || !isdigit((unsigned char)p[1]))
            return -1;
        char *end;
        s = strtod(p, &end);
        if (end == p || !(s >= 0.0 && s < 61.0))
            return -1;
        p = end;
    }
    if (*p == 'Z')
        p++;
    if (*p || mo < 1 || mo > 12 || d < 1 || d > 31 || h > 23 || mi > 59)
        return -1;
    *seconds = days_from_civil(y, mo, d) * 86400.0 + h * 3600.0 + mi * 60.0 + s;
    return 0;
}

static int grow(double **a, size_t cap)
{
    double *p = realloc(*a, cap * sizeof **a);
    if (!p)
        return -1;
    *a = p;
    return 0;
}

/* Room for one more row; 0, or -1 when out of memory or beyond PLOT_MAX_ROWS. */
static int make_room(data_plot *d)
{
    if (d->n < d->cap)
        return 0;
    if (d->n >= (size_t)PLOT_MAX_ROWS)
        return -1;
    size_t cap = d->cap ? 2 * d->cap : 4096;
    if (cap > (size_t)PLOT_MAX_ROWS)
        cap = (size_t)PLOT_MAX_ROWS;
    if (grow(&d->x, cap))
        return -1;
    for (size_t k = 0; k < d->n_series; k++)
        if (grow(&d->series[k].y, cap))
            return -1;
    d->cap = cap;
    return 0;
}

void data_plot_free(data_plot *d)
{
    free(d->x);
    for (size_t k = 0; k < DATA_PLOT_MAX_SERIES; k++)
        free(d->series[k].y);
    memset(d, 0, sizeof *d);
}

/* The state of one read: the file, its columns and the chosen ones. */
typedef struct reader {
    const char *path;
    FILE *fp;
    char *line;
    size_t line_cap;
    long line_no;
    char sep;
    column *cols;
    long n_cols;
    long x, y[DATA_PLOT_MAX_SERIES];
    int x_kind;         /* the x column's cells: 0 none yet, X_NUMBERS or X_TIMES */
    double time_origin; /* X_TIMES: the first one's, s since 1970 */
} reader;

/* The next line that is neither blank nor a comment, without its end; 1,
 * 0 at the end of the file, or an exit status < 0 (reported) as -status. */
static int next_line(reader *r)
{
    for (;;) {
        errno = 0;
        ssize_t len = getline(&r->line, &r->line_cap, r->fp);
        if (len < 0) {
            if (ferror(r->fp))
                return -cli_fail(CLI_EXIT_IO, "cannot read %s: %s", r->path, strerror(errno ? errno : EIO));
            return 0;
        }
        r->line_no++;
        if (len > MAX_LINE)
            return -cli_fail(CLI_EXIT_INPUT, "%s:%ld: line longer than %ld characters", r->path, r->line_no,
                             MAX_LINE);
        if ((size_t)len != strlen(r->line))
            return -cli_fail(CLI_EXIT_INPUT, "%s:%ld: holds binary data (a NUL byte); expected a CSV", r->path,
                             r->line_no);
        while (len && (r->line[len - 1] == '\n' || r->line[len - 1] == '\r'))
            r->line[--len] = '\0';
        const char *p = r->line;
        while (*p == ' ' || *p == '\t')
            p++;
        if (*p && *p != '#')
            return 1;
    }
}

/* The header: columns, separator, the chosen columns. Exit status. */
static int read_header(reader *r, data_plot *d, const char *x_col, const char *y_cols)
{
    int got = next_line(r);
    if (got <= 0)
        return got < 0 ? -got
                       : cli_fail(CLI_EXIT_INPUT, "%s: no header line (a CSV with named columns is expected)", r->path);
    r->sep = strchr(r->line, ',') ? ',' : strchr(r->line, ';') ? ';' : strchr(r->line, '\t') ? '\t' : ',';
    char **field = malloc(MAX_COLUMNS * sizeof *field);
    r->cols = malloc(MAX_COLUMNS * sizeof *r->cols);
    if (!field || !r->cols) {
        free(field);
        return cli_fail(CLI_EXIT_IO, "out of memory reading %s", r->path);
    }
    long n = split(r->line, r->sep, field, MAX_COLUMNS);
    if (n < 0) {
        free(field);
        return cli_fail(CLI_EXIT_INPUT, "%s:%ld: more than %d columns", r->path, r->line_no, MAX_COLUMNS);
    }
    for (long i = 0; i < n; i++)
        parse_column(field[i], &r->cols[i]);
    free(field);
    r->n_cols = n;
    if (n < 2)
        return cli_fail(CLI_EXIT_INPUT, "%s:%ld: one column only; --x and --y need two (the separator is ',', ';' "
                        "or a tab)", r->path, r->line_no);
    /* the chosen columns */
    char list[1024];
    snprintf(list, sizeof list, "%s", y_cols);
    char *names[DATA_PLOT_MAX_SERIES + 1];
    long k = split(list, ',', names, DATA_PLOT_MAX_SERIES);
    if (k < 0)
        return cli_fail(CLI_EXIT_INPUT, "--y '%.60s': more than %d columns on one figure", y_cols,
                        DATA_PLOT_MAX_SERIES);
    for (long i = -1; i < k; i++) {
        const char *want = i < 0 ? x_col : names[i];
        long c = want[0] ? find_column(r->cols, n, want) : -1;
        if (c < 0) {
            char have[400];
            size_t at = 0;
            for (long j = 0; j < n && at + 4 < sizeof have; j++)
                at += (size_t)snprintf(have + at, sizeof have - at, "%s%s", j ? ", " : "", r->cols[j].text);
            if (at + 4 >= sizeof have)
                snprintf(have + sizeof have - 4, 4, "...");
            return cli_fail(CLI_EXIT_INPUT, "%s '%.60s': %s in %s (columns: %s)", i < 0 ? "--x" : "--y", want,
                            c == -2 ? "names two columns" : "no such column", r->path, have);
        }
        if (i < 0)
            r->x = c;
        else
            r->y[i] = c;
    }
    d->n_series = (size_t)k;
    /* the labels: one y column names the axis; several share it when
     * their units agree, else the legend says each one's unit */
    label_of(&r->cols[r->x], d->xlabel, sizeof d->xlabel);
    int same_unit = 1;
    for (long i = 0; i < k; i++) {
        column c = r->cols[r->y[i]];
        same_unit &= strcmp(c.unit, r->cols[r->y[0]].unit) == 0;
        label_of(&c, d->series[i].label, sizeof d->series[i].label);
    }
    if (k == 1)
        snprintf(d->ylabel, sizeof d->ylabel, "%s", d->series[0].label);
    else if (same_unit && r->cols[r->y[0]].unit[0]) {
        column unit_only = r->cols[r->y[0]];
        unit_only.name[0] = '\0';
        label_of(&unit_only, d->ylabel, sizeof d->ylabel);
        memmove(d->ylabel, d->ylabel + 1, strlen(d->ylabel)); /* "[unit]" without the name's space */
        for (long i = 0; i < k; i++) {
            column c = r->cols[r->y[i]];
            c.unit[0] = '\0';
            label_of(&c, d->series[i].label, sizeof d->series[i].label);
        }
    }
    return 0;
}

enum { X_NUMBERS = 1, X_TIMES = 2 };

/* One cell of a chosen column: its value, NAN for a gap; NULL, or what is
 * wrong. The x column's first cell says whether it holds numbers or times. */
static const char *cell_value(reader *r, const char *text, int is_x, double *v)
{
    ss_error err;
    if (is_null(text)) {
        *v = NAN;
        return NULL;
    }
    if (ss_number_parse(text, v, &err) == 0) {
        if (!is_x)
            return NULL;
        if (r->x_kind == X_TIMES)
            return "a number in a column of ISO 8601 times";
        r->x_kind = X_NUMBERS;
        return NULL;
    }
    double s;
    if (is_x && r->x_kind != X_NUMBERS && iso_time(text, &s) == 0) {
        if (!r->x_kind) {
            r->x_kind = X_TIMES;
            r->time_origin = s;
        }
        *v = s - r->time_origin;
        return NULL;
    }
    return is_x && r->x_kind == X_TIMES ? "not an ISO 8601 time (YYYY-MM-DDThh:mm:ss)"
                                        : "not a finite number (blank or NaN for a gap)";
}

int data_plot_read(data_plot *d, const char *path, const char *x_col, const char *y_cols)
{
    memset(d, 0, sizeof *d);
    reader r;
    memset(&r, 0, sizeof r);
    r.path = path;
    r.fp = fopen(path, "rb");
    if (!r.fp)
        return cli_fail(CLI_EXIT_IO, "cannot read %s: %s", path, strerror(errno));
    int st = read_header(&r, d, x_col, y_cols);
    char **field = st ? NULL : malloc(MAX_COLUMNS * sizeof *field);
    if (!st && !field)
        st = cli_fail(CLI_EXIT_IO, "out of memory reading %s", path);
    while (!st) {
        int got = next_line(&r);
        if (got <= 0) {
            st = got < 0 ? -got : 0;
            break;
        }
        long n = split(r.line, r.sep, field, r.n_cols);
        if (n < 0) {
            st = cli_fail(CLI_EXIT_INPUT, "%s:%ld: more fields than the header's %ld", path, r.line_no, r.n_cols);
            break;
        }
        if (make_room(d)) {
            st = d->n >= (size_t)PLOT_MAX_ROWS
                     ? cli_fail(CLI_EXIT_INPUT, "%s:%ld: more than %ld rows to plot", path, r.line_no, PLOT_MAX_ROWS)
                     : cli_fail(CLI_EXIT_IO, "%s:%ld: out of memory", path, r.line_no);
            break;
        }
        for (long i = -1; !st && i < (long)d->n_series; i++) {
            long c = i < 0 ? r.x : r.y[i];
            double v;
            const char *why = cell_value(&r, c < n ? field[c] : "", i < 0, &v);
            if (why)
                st = cli_fail(CLI_EXIT_INPUT, "%s:%ld: column '%.40s' = '%.40s': %s", path, r.line_no,
                              r.cols[c].text, c < n ? field[c] : "", why);
            else if (i < 0)
                d->x[d->n] = v;
            else
                d->series[i].y[d->n] = v;
        }
        if (!st)
            d->n++;
    }
    free(field);
    free(r.line);
    free(r.cols);
    fclose(r.fp);
    if (!st && d->n == 0)
        st = cli_fail(CLI_EXIT_INPUT, "%s:%ld: no data rows after the header", path, r.line_no + 1);
    if (!st && r.x_kind == X_TIMES) {
        /* the axis says where the time starts */
        char start[64];
        time_t t0 = (time_t)floor(r.time_origin);
        struct tm tm;
        gmtime_r(&t0, &tm);
        strftime(start, sizeof start, "%Y-%m-%d %H:%M:%S UTC", &tm);
        snprintf(d->xlabel, sizeof d->xlabel, "time since %s [s]", start);
    }
    if (st)
        data_plot_free(d);
    return st;
}
