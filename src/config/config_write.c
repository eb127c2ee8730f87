/*
 * A config written back as INI text (ss_config_format_ini, config.h): every
 * key that holds a value, under its [section] header in the order of the
 * key table, numbered sections and survey stations as [section.N] and
 * [survey.N], and the [schedule] rows. Numbers are written with 17
 * significant digits in the key's own unit, so that loading the text gives
 * the same doubles; a file a key names is written as an absolute path, so
 * the text loads from any folder. A fit writes its result this way.
 */
#define _DEFAULT_SOURCE /* realpath */
#include <limits.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "config/config_impl.h"
#include "config/settings.h"
#include "core/error.h"
#include "stickslip/model/drive.h"

typedef struct text_buf {
    char *s;
    size_t n, cap;
    int failed;
} text_buf;

#if defined(__GNUC__)
static void put(text_buf *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
#endif
static void put(text_buf *b, const char *fmt, ...)
{
    if (b->failed)
        return;
    for (;;) {
        va_list ap;
        va_start(ap, fmt);
        int len = vsnprintf(b->s + b->n, b->cap - b->n, fmt, ap);
        va_end(ap);
        if (len < 0) {
            b->failed = 1;
            return;
        }
        if (b->n + (size_t)len < b->cap) {
            b->n += (size_t)len;
            return;
        }
        size_t cap = 2 * b->cap + (size_t)len + 1;
        char *s = realloc(b->s, cap);
        if (!s) {
            b->failed = 1;
            return;
        }
        b->s = s;
        b->cap = cap;
    }
}

/* The lines under each header, headers kept in order of first use. */
#define MAX_HEADERS 1024
typedef struct lines {
    text_buf out; /* a sink for lines past MAX_HEADERS headers (an error) */
    size_t n;
    char name[MAX_HEADERS][96];
    text_buf block[MAX_HEADERS];
    int failed;
} lines;

/* The block of header h (a new one at the end when h is new). */
static text_buf *header(lines *l, const char *h)
{
    for (size_t i = 0; i < l->n; i++)
        if (strcmp(l->name[i], h) == 0)
            return &l->block[i];
    if (l->n == MAX_HEADERS) {
        l->failed = 1;
        return &l->out; /* a sink, discarded */
    }
    snprintf(l->name[l->n], sizeof l->name[l->n], "%s", h);
    return &l->block[l->n++];
}

typedef struct number_pass {
    lines *l;
    int group; /* 0: global keys, 1: numbered ones */
    int skip_sections;
} number_pass;

static void number_line(void *user, const char *key, size_t id, const double *v, size_t n, int unit_given)
{
    (void)unit_given;
    number_pass *p = user;
    int numbered = id >= SS_SET_FIRST_SECTION_KEY && id < SS_SET_FIRST_SECTION_KEY + SS_SECTION_KEY_COUNT;
    numbered |= id >= SS_SET_FIRST_STATION_KEY && id < SS_SET_FIRST_STATION_KEY + SS_STATION_KEY_COUNT;
    if (numbered != p->group || (numbered && p->skip_sections && strncmp(key, "section.", 8) == 0))
        return;
    const char *dot = strrchr(key, '.');
    char h[96];
    snprintf(h, sizeof h, "%.*s", (int)(dot - key), key);
    text_buf *b = header(p->l, h);
    put(b, "%s =", dot + 1);
    for (size_t i = 0; i < n; i++)
        put(b, " %.17g", v[i]);
    put(b, "\n");
}

static int names_file(const ss_setting *s)
{
    size_t len = strlen(s->name);
    return (len >= 4 && strcmp(s->name + len - 4, "file") == 0) || strcmp(s->name, "witsml") == 0 ||
           strcmp(s->name, "schedule") == 0;
}

int ss_config_format_ini(const ss_config *cfg, char **text, ss_error *err)
{
    *text = NULL;
    lines *l = calloc(1, sizeof *l);
    if (!l)
        return ss_error_set(err, SS_ERR_NOMEM, "", "out of memory writing the config");
    /* names and texts of the global keys, then their numbers (each under its header) */
    char key[96];
    int sections_from_file = 0;
    for (size_t id = 0; id < SS_SET_COUNT; id++) {
        const ss_setting *s = ss_setting_at(id);
        if (s->kind != SS_VALUE_NAME && s->kind != SS_VALUE_TEXT)
            continue;
        if (id >= SS_SET_FIRST_SECTION_KEY && id < SS_SET_FIRST_SECTION_KEY + SS_SECTION_KEY_COUNT)
            continue;
        snprintf(key, sizeof key, "%s.%s", s->section, s->name);
        if (!ss_config_is_set(cfg, key))
            continue;
        const char *v = s->kind == SS_VALUE_NAME ? ss_config_name_value(cfg, key) : ss_config_text(cfg, id);
        if (!v)
            continue;
        char full[PATH_MAX];
        if (s->kind == SS_VALUE_TEXT && names_file(s) && v[0] && v[0] != '/' && realpath(v, full))
            v = full;
        if (id == SS_SET_STRING_FILE || id == SS_SET_STRING_WITSML)
            sections_from_file = 1;
        put(header(l, s->section), "%s = %s\n", s->name, v);
    }
    number_pass globals = {l, 0, sections_from_file};
    ss_config_each_number(cfg, number_line, &globals);
    number_pass numbered = {l, 1, sections_from_file};
    ss_config_each_number(cfg, number_line, &numbered);
    /* the sections' names */
    for (size_t i = 0; !sections_from_file; i++) {
        ss_section sec;
        char name[SS_MAX_TEXT] = "";
        snprintf(key, sizeof key, "section.%zu.name", i + 1);
        if (ss_config_section_at(cfg, i, &sec, name, sizeof name, err) != SS_OK)
            break;
        if (!ss_config_is_set(cfg, key))
            continue;
        snprintf(key, sizeof key, "section.%zu", i + 1);
        put(header(l, key), "name = %s\n", name);
    }
    size_t n;
    const ss_schedule_row *rows = ss_config_schedule_rows(cfg, &n);
    for (size_t i = 0; i < n; i++) {
        const ss_schedule_row *r = &rows[i];
        const ss_setting *s = ss_setting_at(r->id);
        text_buf *b = header(l, "schedule");
        put(b, "%.17g = %s.%s ", r->t, s->section, s->name);
        if (r->id == SS_SET_DRIVE_MODE)
            put(b, "%s", r->value == SS_DRIVE_PI ? "pi" : r->value == SS_DRIVE_ZTORQUE ? "ztorque" : "speed");
        else if (r->id == SS_SET_BIT_ON_BOTTOM)
            put(b, "%s", r->value != 0.0 ? "true" : "false");
        else
            put(b, "%.17g", r->value);
        if (r->ramp > 0.0)
            put(b, " over %.17g", r->ramp);
        put(b, "\n");
    }
    text_buf all = {NULL, 0, 0, 0};
    int failed = l->failed || l->out.failed;
    for (size_t i = 0; i < l->n; i++) {
        put(&all, "%s[%s]\n%s", i ? "\n" : "", l->name[i], l->block[i].s ? l->block[i].s : "");
        failed |= l->block[i].failed;
        free(l->block[i].s);
    }
    free(l->out.s);
    free(l);
    if (failed || all.failed || !all.s) {
        free(all.s);
        return ss_error_set(err, SS_ERR_NOMEM, "", "out of memory writing the config");
    }
    *text = all.s;
    return SS_OK;
}
