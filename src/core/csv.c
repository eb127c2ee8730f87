/*
 * The CSV line reader of src/core/csv.h: getc by getc into a fixed buffer
 * (no allocation), one error line naming file and line for what is not
 * text, comments and blank lines skipped, fields split at commas and
 * trimmed in place.
 */
#include "core/csv.h"

#include <ctype.h>
#include <errno.h>
#include <string.h>

#include "core/error.h"

int ss_csv_open(ss_csv *c, const char *path, const char *key, ss_error *err)
{
    memset(c, 0, sizeof *c);
    c->path = path;
    c->key = key;
    c->fp = path ? fopen(path, "rb") : NULL;
    if (!c->fp)
        return ss_error_set(err, SS_ERR_IO, key, "%s: cannot open: %s", path ? path : "(no file)", strerror(errno));
    return SS_OK;
}

void ss_csv_close(ss_csv *c)
{
    if (c->fp)
        fclose(c->fp);
    c->fp = NULL;
}

static char *trim(char *s)
{
    while (isspace((unsigned char)*s))
        s++;
    size_t len = strlen(s);
    while (len > 0 && isspace((unsigned char)s[len - 1]))
        s[--len] = '\0';
    return s;
}

/* The next raw line into c->buf: 1, 0 at the end, or an error. */
static int read_line(ss_csv *c, ss_error *err)
{
    size_t len = 0;
    int ch, any = 0;
    while ((ch = getc(c->fp)) != EOF) {
        any = 1;
        if (ch == '\n')
            break;
        if (ch == '\0')
            return ss_error_set(err, SS_ERR_INPUT, c->key, "%s:%zu: a NUL byte: not a text file", c->path, c->line + 1);
        if (len + 1 >= SS_CSV_LINE)
            return ss_error_set(err, SS_ERR_INPUT, c->key, "%s:%zu: line longer than %d characters", c->path,
                                c->line + 1, SS_CSV_LINE - 1);
        c->buf[len++] = (char)ch;
    }
    if (ferror(c->fp))
        return ss_error_set(err, SS_ERR_IO, c->key, "%s:%zu: read error: %s", c->path, c->line + 1, strerror(errno));
    c->buf[len] = '\0';
    if (!any)
        return 0;
    c->line++;
    return 1;
}

int ss_csv_next(ss_csv *c, char **line, ss_error *err)
{
    int rc;
    while ((rc = read_line(c, err)) == 1) {
        char *t = trim(c->buf);
        if (t[0] != '\0' && t[0] != '#') {
            *line = t;
            return 1;
        }
    }
    return rc;
}

size_t ss_csv_split(char *line, char **field, size_t max)
{
    size_t n = 0;
    char *p = line;
    for (;;) {
        char *comma = strchr(p, ',');
        if (comma)
            *comma = '\0';
        if (n < max)
            field[n] = trim(p);
        n++;
        if (!comma)
            return n;
        p = comma + 1;
    }
}
