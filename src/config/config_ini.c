/*
 * Reading a config from INI text (ss_config_load_file, ss_config_load_string
 * in config.h), with inih: the whole file read at once (at most
 * SS_CONFIG_MAX_BYTES, no NUL byte), a pre-scan for what inih would accept
 * silently (over-long lines, a section given twice), then every key through
 * ss_config_set, the first error reported as "NAME:LINE: message". A file a
 * config names by a relative path (string.file, survey.witsml, ...) is
 * beside the config.
 */
#include <errno.h>
#include <ini.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "config/config_impl.h"
#include "core/error.h"
#include "stickslip/config/config.h"

#define SS_CONFIG_MAX_BYTES (1 << 20)
#define SS_CONFIG_MAX_LINE 199 /* inih's INI_MAX_LINE is 200 with the newline */


typedef struct ini_context {
    ss_config *cfg;
    const char *path; /* the config file's, for the files it names */
    const char *next; /* the reader's position in the text */
    int line;         /* the line the reader gave last */
    ss_error err;
    int failed_line;  /* line of the first handler error, 0 if none */
} ini_context;

/* inih's line reader over the text in memory, counting lines so that the
 * handler knows where it is (this inih build passes no line numbers). */
static char *ini_reader_fn(char *str, int num, void *stream)
{
    ini_context *ctx = stream;
    if (!*ctx->next)
        return NULL;
    /* One whole line per call, newline included: the pre-scan keeps lines
     * short enough, so nothing is cut, and a line of exactly num - 1
     * characters does not leave its newline for a phantom next line. */
    size_t len = strcspn(ctx->next, "\n"), eol = ctx->next[len] == '\n';
    size_t n = len + eol < (size_t)num - 1 ? len + eol : (size_t)num - 1;
    memcpy(str, ctx->next, n);
    str[n] = '\0';
    ctx->next += len + eol;
    ctx->line++;
    return str;
}

static int ini_handler_fn(void *user, const char *section, const char *name, const char *value)
{
    ini_context *ctx = user;
    if (ctx->failed_line)
        return 1; /* report the first error only */
    int failed = 1;
    char key[256];
    if (!section[0]) {
        snprintf(ctx->err.message, sizeof ctx->err.message, "key '%.60s' is outside any [section]", name);
    } else if (strcmp(section, "schedule") == 0) {
        /* [schedule]: TIME = KEY VALUE [over RAMP], times in any order */
        failed = ss_config_schedule_line(ctx->cfg, name, value, &ctx->err) != 0;
    } else {
        snprintf(key, sizeof key, "%s.%s", section, name);
        char beside[4096];
        const ss_setting *s = ss_setting_find(key);
        size_t name_len = s ? strlen(s->name) : 0;
        int names_file = s && ((name_len >= 4 && strcmp(s->name + name_len - 4, "file") == 0) ||
                               strcmp(s->name, "witsml") == 0 || strcmp(s->name, "schedule") == 0);
        if (names_file && value[0] && value[0] != '/') {
            /* a file the config names (string.file, survey.file, drive.speed_file): beside the config, when relative */
            const char *slash = strrchr(ctx->path, '/');
            if (slash && (size_t)(slash - ctx->path) + strlen(value) + 2 < sizeof beside) {
                snprintf(beside, sizeof beside, "%.*s/%s", (int)(slash - ctx->path), ctx->path, value);
                value = beside;
            }
        }
        if (ss_config_is_set(ctx->cfg, key))
            snprintf(ctx->err.message, sizeof ctx->err.message, "key '%.80s' is given twice", key);
        else
            failed = ss_config_set(ctx->cfg, key, value, &ctx->err) != 0;
    }
    if (!failed)
        return 1;
    ctx->failed_line = ctx->line;
    return 0;
}

static int read_file(const char *path, char **text, ss_error *err)
{
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return ss_error_set(err, SS_ERR_IO, "", "cannot read config %s: %s", path, strerror(errno));
    char *buf = malloc(SS_CONFIG_MAX_BYTES + 1);
    if (!buf) {
        fclose(fp);
        return ss_error_set(err, SS_ERR_IO, "", "out of memory reading %s", path);
    }
    size_t n = fread(buf, 1, SS_CONFIG_MAX_BYTES + 1, fp);
    int e = errno, bad = ferror(fp);
    fclose(fp);
    if (bad) {
        free(buf);
        return ss_error_set(err, SS_ERR_IO, "", "cannot read config %s: %s", path, strerror(e));
    }
    if (n > SS_CONFIG_MAX_BYTES) {
        free(buf);
        return ss_error_set(err, SS_ERR_INPUT, "", "config %s: larger than %d bytes", path, SS_CONFIG_MAX_BYTES);
    }
    buf[n] = '\0';
    if (memchr(buf, '\0', n)) {
        free(buf);
        return ss_error_set(err, SS_ERR_INPUT, "", "config %s: holds binary data (a NUL byte); expected an INI text file",
                        path);
    }
    *text = buf;
    return 0;
}

typedef struct section_line {
    char name[64];
    int line;
} section_line;

static int by_name_then_line(const void *a, const void *b)
{
    const section_line *x = a, *y = b;
    int c = strcmp(x->name, y->name);
    return c ? c : (x->line > y->line) - (x->line < y->line);
}

/* What inih would accept silently: over-long lines, repeated sections. */
static int prescan(const char *path, const char *text, ss_error *err)
{
    size_t cap = 1;
    for (const char *p = text; *p; p++)
        cap += *p == '[';
    section_line *sections = malloc(cap * sizeof *sections);
    if (!sections)
        return ss_error_set(err, SS_ERR_IO, "", "out of memory reading %s", path);
    size_t n = 0;
    int line = 1, st = 0;
    for (const char *p = text; *p && !st; line++) {
        const char *end = strchr(p, '\n');
        size_t len = end ? (size_t)(end - p) : strlen(p);
        if (len > SS_CONFIG_MAX_LINE)
            st = ss_error_set(err, SS_ERR_INPUT, "", "%s:%d: line longer than %d characters", path, line, SS_CONFIG_MAX_LINE);
        const char *q = p;
        while (q < p + len && (*q == ' ' || *q == '\t'))
            q++;
        const char *close = (q < p + len && *q == '[') ? memchr(q, ']', (size_t)(p + len - q)) : NULL;
        if (close && n < cap) {
            size_t nlen = (size_t)(close - q - 1);
            snprintf(sections[n].name, sizeof sections[n].name, "%.*s", (int)(nlen < 63 ? nlen : 63), q + 1);
            sections[n++].line = line;
        }
        p += len;
        if (*p == '\n')
            p++;
    }
    if (!st && n > 1) {
        qsort(sections, n, sizeof *sections, by_name_then_line);
        /* Report the repeat that comes first in the file. */
        size_t worst = n;
        for (size_t k = 1; k < n; k++)
            if (strcmp(sections[k].name, sections[k - 1].name) == 0 &&
                (worst == n || sections[k].line < sections[worst].line))
                worst = k;
        if (worst < n)
            st = ss_error_set(err, SS_ERR_INPUT, "", "%s:%d: section [%s] appears twice (also at line %d)", path,
                          sections[worst].line, sections[worst].name, sections[worst - 1].line);
    }
    free(sections);
    return st;
}

/* text (NUL-terminated) as an INI config named `name` in messages; files it
 * names by a relative path are beside `name`'s folder. */
static int load_text(ss_config *cfg, char *text, const char *name, ss_error *err)
{
    int st = prescan(name, text, err);
    if (st)
        return st;
    ini_context ctx;
    memset(&ctx, 0, sizeof ctx);
    ctx.cfg = cfg;
    ctx.path = name;
    ctx.next = text;
    int line = ini_parse_stream(ini_reader_fn, &ctx, ini_handler_fn, &ctx);
    if (line == 0)
        return SS_OK;
    if (ctx.failed_line && ctx.failed_line <= line) /* a file it names may be what could not be read */
        return ss_error_set(err, ctx.err.status == SS_ERR_IO || ctx.err.status == SS_ERR_NOMEM ? ctx.err.status
                                                                                                 : SS_ERR_INPUT,
                            ctx.err.key, "%s:%d: %s", name, ctx.failed_line, ctx.err.message);
    return ss_error_set(err, SS_ERR_INPUT, "", "%s:%d: not an INI line: expected [section], key = value or a ; comment",
                        name, line);
}

int ss_config_load_file(ss_config *cfg, const char *path, ss_error *err)
{
    char *text = NULL;
    int st = read_file(path, &text, err);
    if (st)
        return st;
    st = load_text(cfg, text, path, err);
    free(text);
    return st;
}

int ss_config_load_string(ss_config *cfg, const char *text, const char *name, ss_error *err)
{
    size_t len = text ? strlen(text) : 0;
    if (!text)
        return ss_error_set(err, SS_ERR_INPUT, "", "no config text");
    if (len > SS_CONFIG_MAX_BYTES)
        return ss_error_set(err, SS_ERR_INPUT, "", "config %s: larger than %d bytes", name ? name : "(text)",
                            SS_CONFIG_MAX_BYTES);
    char *copy = malloc(len + 1);
    if (!copy)
        return ss_error_set(err, SS_ERR_NOMEM, "", "out of memory reading %s", name ? name : "(text)");
    memcpy(copy, text, len + 1);
    int st = load_text(cfg, copy, name ? name : "(text)", err);
    free(copy);
    return st;
}
