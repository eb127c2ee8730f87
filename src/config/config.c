/*
 * Config values: storage of the keys of src/config/settings.c, parsing and range
 * checks as each key is set, and resolution of the whole set into the
 * lumped parameters of each case (Eqs. 1-11, 15-16). Cross-key rules
 * (either sections or [lumped]; either mu or torques; either damping ratio
 * or coefficient; mu_s >= mu_k) are checked here.
 */
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "stickslip/config/config.h"
#include "config/settings.h"
#include "units/units.h"
#include "stickslip/model/string_table.h"
#include "stickslip/formats/witsml.h"
#include "stickslip/model/string_model.h"
#include "stickslip/laws/friction.h"
#include "config/config_impl.h"

typedef struct slot {
    int set;
    int unit_given; /* a value of it was written with a unit */
    size_t n;
    double v[SS_MAX_CASES];
    char text[SS_MAX_TEXT];
} slot;

typedef struct section_slot {
    int set;
    int unit_given;
    double v;
    char text[SS_MAX_TEXT];
} section_slot;

#define SECTION_KEY(id) ((id) - SS_SET_FIRST_SECTION_KEY)

typedef struct section_values {
    int mentioned;
    section_slot key[SS_SECTION_KEY_COUNT]; /* a survey station uses the first SS_STATION_KEY_COUNT */
} section_values;

/* The numbered groups of keys: string sections section.N.KEY and survey
 * stations survey.N.KEY (N from 1), each a growing array of values. */
enum { GROUP_SECTION = 1, GROUP_STATION = 2 };
typedef struct numbered_group {
    const char *name;
    size_t first_key, key_count, max;
} numbered_group;
static const numbered_group groups[3] = {
    {NULL, 0, 0, 0},
    {"section", SS_SET_FIRST_SECTION_KEY, SS_SECTION_KEY_COUNT, SS_MAX_SECTIONS},
    {"survey", SS_SET_FIRST_STATION_KEY, SS_STATION_KEY_COUNT, SS_MAX_STATIONS},
};

typedef struct numbered_values {
    size_t n;
    section_values *v;
} numbered_values;

struct ss_config {
    slot global[SS_SET_COUNT];
    numbered_values group[3]; /* [GROUP_SECTION], [GROUP_STATION] */
    int sections_from_file;   /* the sections came from string.file */
    ss_schedule_row *schedule; /* [schedule]'s rows, in the order given */
    size_t n_schedule, schedule_cap;
};

ss_config *ss_config_create(void)
{
    return calloc(1, sizeof(ss_config));
}

void ss_config_free(ss_config **cfg)
{
    if (cfg && *cfg) {
        free((*cfg)->group[GROUP_SECTION].v);
        free((*cfg)->group[GROUP_STATION].v);
        free((*cfg)->schedule);
        free(*cfg);
        *cfg = NULL;
    }
}

/* Copy of a user's text fit for a one-line message. */
static void printable(char *out, size_t size, const char *in)
{
    size_t j = 0;
    for (size_t i = 0; in[i] && j + 4 < size; i++) {
        unsigned char ch = (unsigned char)in[i];
        out[j++] = (ch >= 0x20 && ch < 0x7f) ? (char)ch : '?';
        if (i >= 48) {
            out[j++] = '.';
            out[j++] = '.';
            out[j++] = '.';
            break;
        }
    }
    out[j] = '\0';
}

typedef struct key_ref {
    size_t setting;  /* index in the table */
    size_t section;  /* N - 1 for numbered keys */
    int numbered;    /* GROUP_SECTION for section.N keys, GROUP_STATION for survey.N, else 0 */
} key_ref;

static void list_names(char *out, size_t size, const char *section, int group)
{
    size_t used = 0;
    out[0] = '\0';
    for (size_t i = 0; i < ss_setting_count(); i++) {
        const ss_setting *s = ss_setting_at(i);
        int station = i >= SS_SET_FIRST_STATION_KEY && i < SS_SET_FIRST_STATION_KEY + SS_STATION_KEY_COUNT;
        if (strcmp(s->name, "file") == 0 ? group == GROUP_STATION : station != (group == GROUP_STATION))
            continue;
        if (strcmp(s->section, section) == 0 && used < size)
            used += (size_t)snprintf(out + used, size - used, "%s%s", used ? ", " : "", s->name);
    }
}

static int parse_key(const char *key, key_ref *ref, ss_error *err)
{
    char shown[64];
    printable(shown, sizeof shown, key ? key : "");
    const char *dot = key ? strchr(key, '.') : NULL;
    if (!dot || dot == key)
        return ss_error_set(err, SS_ERR_INPUT, shown, "key '%s': must be SECTION.KEY, e.g. bit.wob", shown);
    size_t seclen = (size_t)(dot - key);
    const char *name = dot + 1;
    ref->numbered = 0;
    ref->section = 0;
    int group = (seclen == 7 && strncmp(key, "section", 7) == 0) ? GROUP_SECTION
                : (seclen == 6 && strncmp(key, "survey", 6) == 0 && name[0] >= '0' && name[0] <= '9') ? GROUP_STATION
                                                                                                     : 0;
    if (group) {
        const char *p = name;
        size_t n = 0;
        int digits = 0;
        while (*p >= '0' && *p <= '9' && digits < 8) {
            n = n * 10 + (size_t)(*p - '0');
            p++;
            digits++;
        }
        if (digits == 0 || *p != '.' || n == 0 || n > groups[group].max)
            return ss_error_set(err, SS_ERR_INPUT, shown,
                                group == GROUP_SECTION
                                    ? "key '%s': string sections are section.N.KEY with N from 1 to %zu"
                                    : "key '%s': survey stations are survey.N.KEY with N from 1 to %zu",
                                shown, groups[group].max);
        ref->numbered = group;
        ref->section = n - 1;
        name = p + 1;
    }
    int known_section = 0;
    for (size_t i = 0; i < ss_setting_count(); i++) {
        const ss_setting *s = ss_setting_at(i);
        if (strlen(s->section) != seclen || strncmp(s->section, key, seclen) != 0)
            continue;
        known_section = 1;
        /* a numbered group's keys only with its number, the others only without */
        int in_group = group && i >= groups[group].first_key && i < groups[group].first_key + groups[group].key_count;
        int numbered_key = (i >= SS_SET_FIRST_SECTION_KEY && i < SS_SET_FIRST_SECTION_KEY + SS_SECTION_KEY_COUNT) ||
                           (i >= SS_SET_FIRST_STATION_KEY && i < SS_SET_FIRST_STATION_KEY + SS_STATION_KEY_COUNT);
        if (group ? !in_group : numbered_key)
            continue;
        if (strcmp(s->name, name) == 0) {
            ref->setting = i;
            return SS_OK;
        }
    }
    if (!known_section)
        return ss_error_set(err, SS_ERR_INPUT, shown,
                            "key '%s': unknown section; sections are material, section.N, bit, drive, friction, "
                            "damping, lumped, start, string, chain, solver, run, verdict, mud, contact, survey, "
                            "survey.N",
                            shown);
    char names[200], section[16];
    snprintf(section, sizeof section, "%.*s", (int)(seclen < 15 ? seclen : 15), key);
    list_names(names, sizeof names, section, group);
    return ss_error_set(err, SS_ERR_INPUT, shown, "key '%s': unknown key; [%s%s] has %s", shown, section,
                        ref->numbered ? ".N" : "", names);
}

static int grow_group(numbered_values *g, size_t n, ss_error *err)
{
    if (n <= g->n)
        return SS_OK;
    section_values *more = realloc(g->v, n * sizeof *more);
    if (!more)
        return ss_error_set(err, SS_ERR_NOMEM, "", "out of memory for %zu numbered entries", n);
    memset(more + g->n, 0, (n - g->n) * sizeof *more);
    g->v = more;
    g->n = n;
    return SS_OK;
}

/* The stored value of numbered key ref, or NULL when never set. */
static const section_slot *numbered_slot(const ss_config *cfg, const key_ref *ref)
{
    const numbered_values *g = &cfg->group[ref->numbered];
    if (ref->section >= g->n)
        return NULL;
    return &g->v[ref->section].key[ref->setting - groups[ref->numbered].first_key];
}

static int range_error(const char *key, const char *text, const ss_setting *s, ss_error *err)
{
    char shown[64];
    printable(shown, sizeof shown, text);
    return ss_error_set(err, SS_ERR_INPUT, key, "%s = %s: must be %s%s%s%s", key, shown, s->allowed,
                        *s->unit ? " (" : "", s->unit, *s->unit ? ")" : "");
}

static int in_range(const ss_setting *s, double v)
{
    return s->min_exclusive ? v > s->min : v >= s->min;
}

/* value written in `unit` (trailing blanks dropped) to the key's unit. */
static int convert_unit(const char *key, const char *text, double value, const char *unit,
                        const ss_setting *s, double *v, ss_error *err)
{
    char from[128], shown[64];
    size_t len = strlen(unit);
    while (len && isspace((unsigned char)unit[len - 1]))
        len--;
    printable(shown, sizeof shown, text);
    if (len >= sizeof from)
        return ss_error_set(err, SS_ERR_INPUT, key, "%s = %s: a unit of %zu characters; at most %zu", key, shown, len,
                            sizeof from - 1);
    memcpy(from, unit, len);
    from[len] = '\0';
    const ss_units *units;
    int st = ss_units_get(&units, err);
    if (st)
        return st;
    return ss_units_convert(units, key, shown, value, from, s->unit, v, err);
}

/* One number, with a unit or in the key's: parse, convert and range-check. */
static int parse_number(const char *key, const char *text, const ss_setting *s, double *v, int *unit_given,
                        ss_error *err)
{
    ss_error perr, prefix_err;
    const char *unit = NULL;
    double raw;
    int bad = ss_number_parse(text, v, &perr);
    if (bad && ss_number_parse_prefix(text, &raw, &unit, &prefix_err) == SS_OK && *unit) {
        int st = convert_unit(key, text, raw, unit, s, v, err);
        if (st)
            return st;
        *unit_given = 1;
    } else if (bad) {
        char shown[64];
        printable(shown, sizeof shown, text);
        return ss_error_set(err, SS_ERR_INPUT, key, "%s = '%s': %s; must be a%s number%s%s%s%s%s", key, shown,
                            perr.message, isinf(s->min) ? " finite" : "", isinf(s->min) ? "" : " ",
                            isinf(s->min) ? "" : s->allowed, *s->unit ? " (" : "", s->unit, *s->unit ? ")" : "");
    }
    if (!in_range(s, *v))
        return range_error(key, text, s, err);
    return SS_OK;
}

/* 1 when the last blank-separated word of text holds no number: a unit
 * for every value of the list before it ("15 16 kft.lbf"); *at gets where
 * it starts. */
static int shared_unit(const char *text, const char **at)
{
    size_t len = strlen(text);
    while (len && isspace((unsigned char)text[len - 1]))
        len--;
    size_t b = len;
    while (b && !isspace((unsigned char)text[b - 1]))
        b--;
    if (b == len)
        return 0;
    double v;
    const char *rest;
    ss_error e;
    if (ss_number_parse_prefix(text + b, &v, &rest, &e) == SS_OK)
        return 0;
    *at = text + b;
    return 1;
}

static int parse_list(const char *key, const char *text, const ss_setting *s, slot *out, ss_error *err)
{
    char item[1024];
    const char *p = text, *unit = NULL, *end = text + strlen(text);
    if (shared_unit(text, &unit))
        end = unit;
    size_t n = 0;
    for (;;) {
        while (p < end && isspace((unsigned char)*p))
            p++;
        if (p >= end)
            break;
        size_t len = strcspn(p, " \t\r\n\v\f");
        if (p + len > end)
            len = (size_t)(end - p);
        if (n == SS_MAX_CASES)
            return ss_error_set(err, SS_ERR_INPUT, key, "%s: more than %d values; at most %d", key,
                                SS_MAX_CASES, SS_MAX_CASES);
        if (len >= sizeof item)
            return ss_error_set(err, SS_ERR_INPUT, key, "%s: a value of %zu characters; at most %zu", key, len,
                                sizeof item - 1);
        memcpy(item, p, len);
        item[len] = '\0';
        if (strchr(item, ','))
            return ss_error_set(err, SS_ERR_INPUT, key,
                                "%s = '%s': separate the values by spaces (the decimal mark is '.')", key, item);
        if (unit && len + 1 + strlen(unit) < sizeof item)
            snprintf(item + len, sizeof item - len, " %s", unit); /* the list's unit */
        int st = parse_number(key, item, s, &out->v[n], &out->unit_given, err);
        if (st)
            return st;
        n++;
        p += len;
    }
    if (n == 0)
        return ss_error_set(err, SS_ERR_INPUT, key, "%s is empty: give one or more numbers %s", key, s->allowed);
    out->n = n;
    return SS_OK;
}

static int parse_text(const char *key, const char *text, ss_error *err)
{
    size_t len = strlen(text);
    if (len == 0 || len >= SS_MAX_TEXT)
        return ss_error_set(err, SS_ERR_INPUT, key, "%s: text must have 1 to %d characters", key, SS_MAX_TEXT - 1);
    for (size_t i = 0; i < len; i++) {
        unsigned char ch = (unsigned char)text[i];
        if (ch < 0x20 || ch == 0x7f)
            return ss_error_set(err, SS_ERR_INPUT, key, "%s: text must not hold control characters", key);
    }
    return SS_OK;
}

/* Whether name is one of the allowed names of NAME key `id`. */
static int name_allowed(size_t id, const char *name)
{
    static const char *const string_models[] = {"pendulum", "lumped", "distributed", NULL};
    static const char *const booleans[] = {"true", "false", NULL};
    static const char *const drive_modes[] = {"speed", "torque", "pi", "ztorque", "measured", NULL};
    static const char *const tunings[] = {"soft", "softspeed", "stiff", NULL};
    static const char *const methods[] = {"auto", "exact", "cvode", NULL};
    static const char *const unit_systems[] = {"si", "field", NULL};
    const char *const *names = NULL;
    switch (id) {
    case SS_SET_DAMPING_MODEL:
        return ss_damping_model_find(name) != NULL;
    case SS_SET_FRICTION_LAW:
        return ss_friction_law_find(name) != NULL;
    case SS_SET_STRING_MODEL:
        names = string_models;
        break;
    case SS_SET_DRIVE_MODE:
        names = drive_modes;
        break;
    case SS_SET_DRIVE_TUNING:
        names = tunings;
        break;
    case SS_SET_BIT_ON_BOTTOM:
        names = booleans;
        break;
    case SS_SET_SOLVER_METHOD:
        names = methods;
        break;
    case SS_SET_OUTPUT_UNITS:
        names = unit_systems;
        break;
    default:
        return 0;
    }
    for (; *names; names++)
        if (strcmp(*names, name) == 0)
            return 1;
    return 0;
}

static int store_section_key(ss_config *cfg, const key_ref *ref, section_slot *value, ss_error *err)
{
    numbered_values *g = &cfg->group[ref->numbered];
    int st = grow_group(g, ref->section + 1, err);
    if (st)
        return st;
    value->set = 1;
    section_values *sv = &g->v[ref->section];
    sv->mentioned = 1;
    sv->key[ref->setting - groups[ref->numbered].first_key] = *value;
    return SS_OK;
}

/* string.file or string.witsml: the table's or tubular's rows become
 * section.1 .. section.n (a file set again replaces them). */
static int load_string_table(ss_config *cfg, const char *key, const char *path, int witsml, ss_error *err)
{
    numbered_values *g = &cfg->group[GROUP_SECTION];
    if (g->n && !cfg->sections_from_file)
        return ss_error_set(err, SS_ERR_INPUT, key, "%s = %s: [section.N] gives the sections already: give one of them",
                            key, path);
    if (cfg->sections_from_file && cfg->global[witsml ? SS_SET_STRING_FILE : SS_SET_STRING_WITSML].set)
        return ss_error_set(err, SS_ERR_INPUT, key, "%s = %s: string.file and string.witsml both give the sections", key,
                            path);
    ss_string_row *rows = NULL;
    size_t n = 0;
    int st = witsml ? ss_witsml_read_tubular(path, &rows, &n, err) : ss_string_table_read(path, &rows, &n, err);
    if (st)
        return st;
    if (n > SS_MAX_SECTIONS) {
        free(rows);
        return ss_error_set(err, SS_ERR_INPUT, key, "%s: %zu components; at most %d sections", path, n,
                            SS_MAX_SECTIONS);
    }
    free(g->v);
    g->v = NULL;
    g->n = 0;
    cfg->sections_from_file = 0;
    for (size_t i = 0; i < n && !st; i++) {
        const ss_string_row *r = &rows[i];
        const struct {
            size_t id;
            double v;
        } values[] = {{SS_SET_SECTION_LENGTH, r->length}, {SS_SET_SECTION_OD, r->od}, {SS_SET_SECTION_ID, r->id},
                      {SS_SET_SECTION_DENSITY, r->density}, {SS_SET_SECTION_SHEAR_MODULUS, r->shear_modulus}};
        for (size_t k = 0; k < sizeof values / sizeof values[0] && !st; k++) {
            if (isnan(values[k].v))
                continue;
            key_ref ref = {values[k].id, i, GROUP_SECTION};
            section_slot v = {0, 1, values[k].v, ""};
            st = store_section_key(cfg, &ref, &v, err);
        }
        if (!st && r->name[0]) {
            key_ref ref = {SS_SET_SECTION_NAME, i, GROUP_SECTION};
            section_slot v = {0, 0, 0.0, ""};
            snprintf(v.text, sizeof v.text, "%s", r->name);
            st = store_section_key(cfg, &ref, &v, err);
        }
    }
    free(rows);
    cfg->sections_from_file = !st;
    return st;
}

int ss_config_set(ss_config *cfg, const char *key, const char *value, ss_error *err)
{
    key_ref ref;
    int st = parse_key(key, &ref, err);
    if (st)
        return st;
    if (!value)
        value = "";
    const ss_setting *s = ss_setting_at(ref.setting);
    if (ref.numbered == GROUP_SECTION && cfg->sections_from_file)
        return ss_error_set(err, SS_ERR_INPUT, key, "%s: string.file or string.witsml gives the sections already: give "
                            "[section.N] or the file, not both", key);
    if (ref.setting == SS_SET_STRING_FILE || ref.setting == SS_SET_STRING_WITSML) {
        if ((st = parse_text(key, value, err)) ||
            (st = load_string_table(cfg, key, value, ref.setting == SS_SET_STRING_WITSML, err)))
            return st;
    }
    if (ref.numbered) {
        section_slot tmp = {0, 0, 0.0, ""};
        if (s->kind == SS_VALUE_TEXT) {
            if ((st = parse_text(key, value, err)))
                return st;
            snprintf(tmp.text, sizeof tmp.text, "%s", value);
        } else if ((st = parse_number(key, value, s, &tmp.v, &tmp.unit_given, err))) {
            return st;
        }
        return store_section_key(cfg, &ref, &tmp, err);
    }
    slot tmp;
    memset(&tmp, 0, sizeof tmp);
    switch (s->kind) {
    case SS_VALUE_NUMBER:
        st = parse_number(key, value, s, &tmp.v[0], &tmp.unit_given, err);
        tmp.n = 1;
        break;
    case SS_VALUE_LIST:
        st = parse_list(key, value, s, &tmp, err);
        break;
    case SS_VALUE_NAME: {
        char name[SS_MAX_TEXT];
        size_t b = strspn(value, " \t"), len = strlen(value + b);
        while (len && isspace((unsigned char)value[b + len - 1]))
            len--;
        snprintf(name, sizeof name, "%.*s", (int)(len < SS_MAX_TEXT - 1 ? len : SS_MAX_TEXT - 1), value + b);
        if (len >= SS_MAX_TEXT || !name_allowed(ref.setting, name))
            st = range_error(key, value, s, err);
        else
            snprintf(tmp.text, sizeof tmp.text, "%s", name);
        break;
    }
    default:
        st = parse_text(key, value, err);
        if (!st)
            snprintf(tmp.text, sizeof tmp.text, "%s", value);
        break;
    }
    if (st)
        return st;
    tmp.set = 1;
    cfg->global[ref.setting] = tmp;
    return SS_OK;
}

int ss_config_set_number(ss_config *cfg, const char *key, double value, ss_error *err)
{
    key_ref ref;
    int st = parse_key(key, &ref, err);
    if (st)
        return st;
    const ss_setting *s = ss_setting_at(ref.setting);
    if (s->kind != SS_VALUE_NUMBER && s->kind != SS_VALUE_LIST)
        return ss_error_set(err, SS_ERR_INPUT, key, "%s is not a numeric key", key);
    if (!isfinite(value) || !in_range(s, value)) {
        char text[32];
        snprintf(text, sizeof text, "%.17g", value);
        return range_error(key, text, s, err);
    }
    if (ref.numbered) {
        section_slot tmp = {0, 0, value, ""};
        return store_section_key(cfg, &ref, &tmp, err);
    }
    slot *g = &cfg->global[ref.setting];
    g->set = 1;
    g->n = 1;
    g->v[0] = value;
    return SS_OK;
}

const ss_setting *ss_setting_find(const char *key)
{
    key_ref ref;
    return parse_key(key, &ref, NULL) ? NULL : ss_setting_at(ref.setting);
}

int ss_config_number(const ss_config *cfg, const char *key, double *value)
{
    key_ref ref;
    if (!cfg || parse_key(key, &ref, NULL))
        return 0;
    const ss_setting *s = ss_setting_at(ref.setting);
    if (s->kind != SS_VALUE_NUMBER && s->kind != SS_VALUE_LIST)
        return 0;
    if (ref.numbered) {
        const section_slot *k = numbered_slot(cfg, &ref);
        if (k && k->set)
            *value = k->v;
        return k && k->set;
    }
    const slot *g = &cfg->global[ref.setting];
    if (g->set)
        *value = g->v[0];
    return g->set;
}

const char *ss_config_name_value(const ss_config *cfg, const char *key)
{
    key_ref ref;
    if (!cfg || parse_key(key, &ref, NULL) || ref.numbered)
        return NULL;
    int kind = ss_setting_at(ref.setting)->kind;
    if (kind != SS_VALUE_NAME && kind != SS_VALUE_TEXT)
        return NULL;
    return ss_config_name(cfg, ref.setting);
}

ss_config *ss_config_copy(const ss_config *cfg)
{
    ss_config *c = malloc(sizeof *c);
    if (!c)
        return NULL;
    *c = *cfg;
    c->group[GROUP_SECTION].v = c->group[GROUP_STATION].v = NULL;
    c->schedule = NULL;
    c->schedule_cap = cfg->n_schedule;
    for (int g = GROUP_SECTION; g <= GROUP_STATION; g++) {
        if (!cfg->group[g].n)
            continue;
        c->group[g].v = malloc(cfg->group[g].n * sizeof *c->group[g].v);
        if (!c->group[g].v) {
            ss_config_free(&c);
            return NULL;
        }
        memcpy(c->group[g].v, cfg->group[g].v, cfg->group[g].n * sizeof *c->group[g].v);
    }
    if (cfg->n_schedule) {
        c->schedule = malloc(cfg->n_schedule * sizeof *c->schedule);
        if (!c->schedule) {
            ss_config_free(&c);
            return NULL;
        }
        memcpy(c->schedule, cfg->schedule, cfg->n_schedule * sizeof *c->schedule);
    }
    return c;
}

int ss_config_schedule_append(ss_config *cfg, const ss_schedule_row *row, ss_error *err)
{
    if (cfg->n_schedule == SS_MAX_SCHEDULE)
        return ss_error_set(err, SS_ERR_INPUT, "schedule", "[schedule]: more than %d changes", SS_MAX_SCHEDULE);
    if (cfg->n_schedule == cfg->schedule_cap) {
        size_t cap = cfg->schedule_cap ? 2 * cfg->schedule_cap : 8;
        ss_schedule_row *r = realloc(cfg->schedule, cap * sizeof *r);
        if (!r)
            return ss_error_set(err, SS_ERR_NOMEM, "schedule", "out of memory for the schedule");
        cfg->schedule = r;
        cfg->schedule_cap = cap;
    }
    cfg->schedule[cfg->n_schedule++] = *row;
    return SS_OK;
}

const ss_schedule_row *ss_config_schedule_rows(const ss_config *cfg, size_t *n)
{
    *n = cfg->n_schedule;
    return cfg->schedule;
}

int ss_config_quantity(const char *key, const char *text, double *v, ss_error *err)
{
    const ss_setting *s = ss_setting_find(key);
    if (!s || s->kind != SS_VALUE_NUMBER)
        return ss_error_set(err, SS_ERR_INPUT, key, "%s: not a numeric key", key);
    ss_setting any = *s; /* the key's unit and text, every value in range */
    any.min = -INFINITY;
    any.min_exclusive = 0;
    int unit_given = 0;
    return parse_number(key, text, &any, v, &unit_given, err);
}

int ss_config_is_set(const ss_config *cfg, const char *key)
{
    key_ref ref;
    if (!cfg || parse_key(key, &ref, NULL))
        return 0;
    if (!ref.numbered)
        return cfg->global[ref.setting].set;
    const section_slot *k = numbered_slot(cfg, &ref);
    return k && k->set;
}

/* ---- resolution ---- */

static const slot *global(const ss_config *cfg, enum ss_setting_id id)
{
    return &cfg->global[id];
}

static double number_or(const slot *s, double fallback)
{
    return s->set ? s->v[0] : fallback;
}

static int missing(const char *key, const char *why, ss_error *err)
{
    return ss_error_set(err, SS_ERR_INPUT, key, "%s is missing: %s", key, why);
}

static int exclusive(const char *a, const char *b, ss_error *err)
{
    return ss_error_set(err, SS_ERR_INPUT, a, "%s and %s are both given: give one of them", a, b);
}

int ss_config_sections(const ss_config *cfg, ss_section **out, ss_error *err)
{
    *out = NULL;
    ss_section *sec = malloc(cfg->group[GROUP_SECTION].n * sizeof *sec);
    if (!sec)
        return ss_error_set(err, SS_ERR_NOMEM, "", "out of memory");
    double rho = number_or(global(cfg, SS_SET_MATERIAL_DENSITY), 7850.0);
    double g = number_or(global(cfg, SS_SET_MATERIAL_SHEAR_MODULUS), 80e9);
    static const char *const required[] = {"length", "od", "id"};
    for (size_t i = 0; i < cfg->group[GROUP_SECTION].n; i++) {
        const section_values *sv = &cfg->group[GROUP_SECTION].v[i];
        char key[64];
        int st = SS_OK;
        if (!sv->mentioned) {
            snprintf(key, sizeof key, "section.%zu", i + 1);
            st = ss_error_set(err, SS_ERR_INPUT, key, "%s is missing: sections are numbered 1 to %zu without gaps",
                              key, cfg->group[GROUP_SECTION].n);
        }
        for (size_t k = 0; k < 3 && !st; k++) {
            if (!sv->key[k].set) {
                snprintf(key, sizeof key, "section.%zu.%s", i + 1, required[k]);
                st = missing(key, "every section needs length, od and id (m)", err);
            }
        }
        if (st) {
            free(sec);
            return st;
        }
        const section_slot *k = sv->key;
        sec[i].length = k[SECTION_KEY(SS_SET_SECTION_LENGTH)].v;
        sec[i].od = k[SECTION_KEY(SS_SET_SECTION_OD)].v;
        sec[i].id = k[SECTION_KEY(SS_SET_SECTION_ID)].v;
        const section_slot *kr = &k[SECTION_KEY(SS_SET_SECTION_DENSITY)];
        const section_slot *kg = &k[SECTION_KEY(SS_SET_SECTION_SHEAR_MODULUS)];
        sec[i].density = kr->set ? kr->v : rho;
        sec[i].shear_modulus = kg->set ? kg->v : g;
    }
    *out = sec;
    return SS_OK;
}

const double *ss_config_list(const ss_config *cfg, size_t id, size_t *n)
{
    const slot *s = global(cfg, (enum ss_setting_id)id);
    *n = s->set ? s->n : 0;
    return s->set ? s->v : NULL;
}

int ss_config_section_at(const ss_config *cfg, size_t i, ss_section *out, char *name, size_t name_size,
                         ss_error *err)
{
    if (i >= cfg->group[GROUP_SECTION].n)
        return ss_error_set(err, SS_ERR_INPUT, "section", "section %zu: the config has %zu sections", i + 1,
                            cfg->group[GROUP_SECTION].n);
    ss_section *all = NULL;
    int st = ss_config_sections(cfg, &all, err);
    if (st)
        return st;
    *out = all[i];
    free(all);
    const section_slot *k = &cfg->group[GROUP_SECTION].v[i].key[SECTION_KEY(SS_SET_SECTION_NAME)];
    if (k->set)
        snprintf(name, name_size, "%s", k->text);
    else
        snprintf(name, name_size, "section %zu", i + 1);
    return SS_OK;
}

double ss_config_value_or(const ss_config *cfg, size_t id, double fallback)
{
    size_t n;
    const double *v = ss_config_list(cfg, id, &n);
    return v ? v[0] : fallback;
}

void ss_config_each_number(const ss_config *cfg, ss_config_number_fn fn, void *user)
{
    char key[96];
    for (size_t id = 0; id < SS_SET_COUNT; id++) {
        const ss_setting *s = ss_setting_at(id);
        const slot *g = &cfg->global[id];
        int numeric = s->kind == SS_VALUE_NUMBER || s->kind == SS_VALUE_LIST;
        if (numeric && g->set) {
            snprintf(key, sizeof key, "%s.%s", s->section, s->name);
            fn(user, key, id, g->v, g->n, g->unit_given);
        }
    }
    for (int gi = GROUP_SECTION; gi <= GROUP_STATION; gi++) {
        const numbered_group *grp = &groups[gi];
        for (size_t i = 0; i < cfg->group[gi].n; i++)
            for (size_t j = 0; j < grp->key_count; j++) {
                const section_slot *k = &cfg->group[gi].v[i].key[j];
                const ss_setting *s = ss_setting_at(grp->first_key + j);
                if (!k->set || s->kind == SS_VALUE_TEXT)
                    continue;
                snprintf(key, sizeof key, "%s.%zu.%s", grp->name, i + 1, s->name);
                fn(user, key, grp->first_key + j, &k->v, 1, k->unit_given);
            }
    }
}

size_t ss_config_station_count(const ss_config *cfg)
{
    return cfg->group[GROUP_STATION].n;
}

const char *ss_config_text(const ss_config *cfg, size_t id)
{
    const slot *s = global(cfg, (enum ss_setting_id)id);
    return s->set ? s->text : NULL;
}

const char *ss_config_name(const ss_config *cfg, size_t id)
{
    const slot *s = global(cfg, (enum ss_setting_id)id);
    return s->set ? s->text : ss_setting_at(id)->default_value;
}

/* [chain]: node by node. The pendulum's equivalents are the series
 * stiffness and the Rayleigh inertia sum J_i s_i^2 with s_i the static twist
 * shape (0 at the drive, 1 at the bit), which gives Eqs. 2-3's one third for
 * a uniform string. */
static int resolve_chain(const ss_config *cfg, ss_params *p, ss_error *err)
{
    size_t nj, nk, nc, ng;
    const double *j = ss_config_list(cfg, SS_SET_CHAIN_INERTIA, &nj);
    const double *k = ss_config_list(cfg, SS_SET_CHAIN_STIFFNESS, &nk);
    ss_config_list(cfg, SS_SET_CHAIN_DAMPING, &nc);
    ss_config_list(cfg, SS_SET_CHAIN_GROUND_DAMPING, &ng);
    if (cfg->group[GROUP_SECTION].n || global(cfg, SS_SET_LUMPED_INERTIA)->set || global(cfg, SS_SET_LUMPED_STIFFNESS)->set)
        return ss_error_set(err, SS_ERR_INPUT, "chain", "[chain] and [section.N] or [lumped] are given: give one");
    if (!j)
        return missing("chain.inertia", "[chain] needs inertia (top drive first, bit last) and stiffness", err);
    if (nj < 2)
        return ss_error_set(err, SS_ERR_INPUT, "chain.inertia",
                            "chain.inertia has %zu value: needs at least two nodes (top drive and bit)", nj);
    if (nk != nj - 1)
        return ss_error_set(err, SS_ERR_INPUT, "chain.stiffness",
                            "chain.stiffness has %zu value%s: needs %zu, one per spring between the %zu nodes", nk,
                            nk == 1 ? "" : "s", nj - 1, nj);
    if (nc && nc != nj - 1)
        return ss_error_set(err, SS_ERR_INPUT, "chain.damping",
                            "chain.damping has %zu value%s: needs %zu, one per spring", nc, nc == 1 ? "" : "s", nj - 1);
    if (ng && ng != nj)
        return ss_error_set(err, SS_ERR_INPUT, "chain.ground_damping",
                            "chain.ground_damping has %zu value%s: needs %zu, one per node", ng, ng == 1 ? "" : "s", nj);
    double compliance = 0.0, shape = 0.0, inertia = 0.0;
    for (size_t i = 0; i < nk; i++)
        compliance += 1.0 / k[i];
    for (size_t i = 1; i < nj; i++) {
        shape += 1.0 / k[i - 1] / compliance;
        inertia += j[i] * shape * shape;
    }
    p->n_sections = 0;
    p->chain_given = 1;
    p->nodes = nj;
    p->inertia = inertia;
    p->stiffness = 1.0 / compliance;
    if (!isfinite(p->inertia) || !isfinite(p->stiffness) || !(p->stiffness > 0.0) || !(p->inertia > 0.0))
        return ss_error_set(err, SS_ERR_INPUT, "chain.stiffness",
                            "[chain]: equivalent inertia %g, stiffness %g are not finite and > 0", p->inertia, p->stiffness);
    return SS_OK;
}

static int resolve_string(const ss_config *cfg, ss_params *p, ss_error *err)
{
    const slot *lj = global(cfg, SS_SET_LUMPED_INERTIA), *lk = global(cfg, SS_SET_LUMPED_STIFFNESS);
    if (global(cfg, SS_SET_CHAIN_INERTIA)->set || global(cfg, SS_SET_CHAIN_STIFFNESS)->set)
        return resolve_chain(cfg, p, err);
    if (global(cfg, SS_SET_CHAIN_DAMPING)->set || global(cfg, SS_SET_CHAIN_GROUND_DAMPING)->set)
        return missing("chain.inertia", "chain dampers need the [chain] string (inertia and stiffness)", err);
    if (lj->set || lk->set) {
        if (cfg->group[GROUP_SECTION].n)
            return ss_error_set(err, SS_ERR_INPUT, "lumped", "both [lumped] and [section.N] are given: give one");
        if (!lj->set)
            return missing("lumped.inertia", "[lumped] needs inertia and stiffness", err);
        if (!lk->set)
            return missing("lumped.stiffness", "[lumped] needs inertia and stiffness", err);
        p->n_sections = 0;
        p->nodes = 2;
        p->inertia = lj->v[0];
        p->stiffness = lk->v[0];
        return SS_OK;
    }
    if (cfg->group[GROUP_SECTION].n == 0)
        return missing("section.1", "give the string as [section.1], [section.2], ... or as [lumped]", err);
    ss_section *sec;
    int st = ss_config_sections(cfg, &sec, err);
    if (st)
        return st;
    st = ss_string_equivalent(sec, cfg->group[GROUP_SECTION].n, &p->inertia, &p->stiffness, err);
    free(sec);
    p->n_sections = cfg->group[GROUP_SECTION].n;
    return st;
}

static int resolve_friction(const ss_config *cfg, ss_params *p, ss_error *err)
{
    const slot *mus = global(cfg, SS_SET_FRICTION_MU_S), *muk = global(cfg, SS_SET_FRICTION_MU_K);
    const slot *ts = global(cfg, SS_SET_FRICTION_STATIC_TORQUE), *tk = global(cfg, SS_SET_FRICTION_KINETIC_TORQUE);
    const slot *radius = global(cfg, SS_SET_BIT_RADIUS), *wob = global(cfg, SS_SET_BIT_WOB);
    p->bit_radius = number_or(radius, NAN);
    p->effective_radius = radius->set ? ss_effective_radius(radius->v[0]) : NAN;
    p->wob = number_or(wob, NAN);
    if (ts->set || tk->set) {
        if (mus->set)
            return exclusive("friction.mu_s", "friction.static_torque", err);
        if (muk->set)
            return exclusive("friction.mu_k", "friction.kinetic_torque", err);
        if (!ts->set)
            return missing("friction.static_torque", "torques need static_torque and kinetic_torque (N m)", err);
        if (!tk->set)
            return missing("friction.kinetic_torque", "torques need static_torque and kinetic_torque (N m)", err);
        p->friction_from_torques = 1;
        p->mu_k = NAN;
        p->kinetic_torque = tk->v[0];
        p->n_cases = ts->n;
        for (size_t i = 0; i < ts->n; i++) {
            if (ts->v[i] < tk->v[0])
                return ss_error_set(err, SS_ERR_INPUT, "friction.static_torque",
                                    "friction.static_torque = %g: must be >= friction.kinetic_torque = %g (N m)",
                                    ts->v[i], tk->v[0]);
            p->mu_s[i] = NAN;
            p->static_torque[i] = ts->v[i];
        }
        return SS_OK;
    }
    if (!mus->set)
        return missing("friction.mu_s", "give mu_s and mu_k, or static_torque and kinetic_torque", err);
    if (!muk->set)
        return missing("friction.mu_k", "give mu_s and mu_k, or static_torque and kinetic_torque", err);
    if (!radius->set)
        return missing("bit.radius", "friction coefficients need the bit radius (m)", err);
    if (!wob->set)
        return missing("bit.wob", "friction coefficients need the weight on bit (N)", err);
    double arm = wob->v[0] * p->effective_radius; /* W_B Rbar, Eqs. 9 and 11 */
    p->friction_from_torques = 0;
    p->mu_k = muk->v[0];
    p->kinetic_torque = p->mu_k * arm;
    p->n_cases = mus->n;
    for (size_t i = 0; i < mus->n; i++) {
        if (mus->v[i] < p->mu_k)
            return ss_error_set(err, SS_ERR_INPUT, "friction.mu_s",
                                "friction.mu_s = %g: must be >= friction.mu_k = %g", mus->v[i], p->mu_k);
        p->mu_s[i] = mus->v[i];
        p->static_torque[i] = mus->v[i] * arm;
    }
    if (!isfinite(arm) || !isfinite(p->static_torque[p->n_cases - 1]))
        return ss_error_set(err, SS_ERR_INPUT, "bit.wob", "bit.wob * bit.radius = %g: friction torque not finite",
                            arm);
    return SS_OK;
}

/* string.model and string.elements: which model, and the lumped string's size. */
static int resolve_string_model(const ss_config *cfg, ss_params *p, ss_error *err)
{
    const char *model = ss_config_name(cfg, SS_SET_STRING_MODEL);
    p->string_model = strcmp(model, "lumped") == 0        ? SS_STRING_LUMPED
                      : strcmp(model, "distributed") == 0 ? SS_STRING_DISTRIBUTED
                                                          : SS_STRING_PENDULUM;
    if (p->string_model == SS_STRING_PENDULUM &&
        (global(cfg, SS_SET_DRIVE_TORQUE_LIMIT)->set || global(cfg, SS_SET_DRIVE_ACCELERATION_LIMIT)->set ||
         global(cfg, SS_SET_DRIVE_POWER_LIMIT)->set))
    {
        const char *key = global(cfg, SS_SET_DRIVE_TORQUE_LIMIT)->set  ? "drive.torque_limit"
                          : global(cfg, SS_SET_DRIVE_POWER_LIMIT)->set ? "drive.power_limit"
                                                                       : "drive.acceleration_limit";
        return ss_error_set(err, SS_ERR_INPUT, key,
                            "%s: the drive's limits act on the %s (string.model = %s); the pendulum's table turns at "
                            "drive.rpm from t = 0",
                            key, "lumped and distributed strings", "lumped or distributed");
    }
    if (p->string_model == SS_STRING_PENDULUM && (cfg->n_schedule || global(cfg, SS_SET_RUN_SCHEDULE)->set))
        return ss_error_set(err, SS_ERR_INPUT, "run.schedule",
                            "a schedule ([schedule], run.schedule) acts on the lumped and distributed strings "
                            "(string.model = lumped or distributed); this config's string model is %s", model);
    if (p->string_model == SS_STRING_PENDULUM && strcmp(ss_config_name(cfg, SS_SET_DRIVE_MODE), "ztorque") == 0)
        return ss_error_set(err, SS_ERR_INPUT, "drive.mode",
                            "drive.mode = ztorque drives the lumped and distributed strings (string.model = lumped or "
                            "distributed); this config's string model is %s", model);
    if (p->string_model == SS_STRING_PENDULUM &&
        (strcmp(ss_config_name(cfg, SS_SET_DRIVE_MODE), "measured") == 0 || global(cfg, SS_SET_DRIVE_SPEED_FILE)->set))
        return ss_error_set(err, SS_ERR_INPUT, "drive.mode",
                            "drive.mode = measured (drive.speed_file) drives the lumped and distributed strings "
                            "(string.model = lumped or distributed); this config's string model is %s", model);
    if (p->string_model != SS_STRING_DISTRIBUTED) {
        /* the well's keys act on the distributed string only: refuse them
         * elsewhere rather than leave them without effect */
        static const enum ss_setting_id well_keys[] = {
            SS_SET_SURVEY_FILE,  SS_SET_SURVEY_WITSML,        SS_SET_MUD_DENSITY,         SS_SET_CONTACT_MU_S,
            SS_SET_CONTACT_MU_K, SS_SET_CONTACT_STICK_SPEED,  SS_SET_STRING_CELL_LENGTH,  SS_SET_STRING_VISCOUS_DRAG,
            SS_SET_BIT_ON_BOTTOM};
        for (size_t i = 0; i < sizeof well_keys / sizeof well_keys[0]; i++)
            if (global(cfg, well_keys[i])->set &&
                !(well_keys[i] == SS_SET_BIT_ON_BOTTOM && p->string_model == SS_STRING_LUMPED)) {
                const ss_setting *k = ss_setting_at(well_keys[i]);
                return ss_error_set(err, SS_ERR_INPUT, "string.model",
                                    "%s.%s acts on the distributed string only: set string.model = distributed "
                                    "(--model distributed) or leave it out",
                                    k->section, k->name);
            }
        if (cfg->group[GROUP_STATION].n)
            return ss_error_set(err, SS_ERR_INPUT, "string.model",
                                "[survey.N] acts on the distributed string only: set string.model = distributed "
                                "(--model distributed) or leave it out");
        for (size_t i = 0; i < cfg->group[GROUP_SECTION].n; i++) {
            const section_slot *k = cfg->group[GROUP_SECTION].v[i].key;
            if (k[SECTION_KEY(SS_SET_SECTION_MU_S)].set || k[SECTION_KEY(SS_SET_SECTION_MU_K)].set)
                return ss_error_set(err, SS_ERR_INPUT, "string.model",
                                    "section.%zu.%s acts on the distributed string only: set string.model = "
                                    "distributed (--model distributed) or leave it out",
                                    i + 1, k[SECTION_KEY(SS_SET_SECTION_MU_S)].set ? "mu_s" : "mu_k");
        }
    }
    const ss_friction_law *law = ss_friction_law_find(ss_config_name(cfg, SS_SET_FRICTION_LAW));
    if (p->string_model == SS_STRING_PENDULUM && law && law->states == 0 && law->speed_dependent &&
        p->model == &ss_damping_paper)
        /* the pendulum's closed forms are Coulomb's; a speed-dependent law
         * runs on its one-element chain, which has no form of the paper's
         * damper (its stick threshold leaves the damper's torque out) */
        return ss_error_set(err, SS_ERR_INPUT, "friction.law",
                            "friction.law = %s on the pendulum: its closed forms are Coulomb's; with damping.model = "
                            "kelvin-voigt or viscous-bit it runs as its one-element chain (the paper's damping "
                            "reading has no chain form)",
                            law->name);
    if (p->string_model == SS_STRING_PENDULUM && law && (law->states > 0 || law->speed_dependent)) {
        /* A law with memory (LuGre) has no closed form and no stick
         * threshold, a speed-dependent one (exponential) no closed form:
         * the pendulum runs as its one-element chain at the table's
         * constant speed (ss_config_chain; docs/lumped.md section 4). Its slip equation J x'' + c x' + K x + T = 0 (x = theta_B -
         * phi t, the paper's reading, MODEL.md) is the chain's with c in
         * parallel with the spring, so paper and kelvin-voigt are the
         * Kelvin-Voigt damper (they differ only in the stick threshold,
         * which the law does not have); viscous-bit is c at the bit. */
        p->string_model = SS_STRING_LUMPED;
        p->pendulum_chain = 1;
        if (p->model != &ss_damping_viscous_bit)
            p->model = &ss_damping_kelvin_voigt;
        p->nodes = 2;
        return SS_OK;
    }
    if (p->string_model == SS_STRING_DISTRIBUTED) {
        if (p->chain_given || p->n_sections == 0)
            return ss_error_set(err, SS_ERR_INPUT, "string.model",
                                "string.model = distributed needs the string as [section.1], [section.2], ... "
                                "(not [lumped] or [chain])");
        p->nodes = 0; /* its grid comes with the cells (ss_config_dstring) */
        return SS_OK;
    }
    if (p->string_model == SS_STRING_LUMPED && !global(cfg, SS_SET_DAMPING_MODEL)->set)
        p->model = &ss_damping_kelvin_voigt; /* the paper's reading has no chain form */
    const slot *elements = global(cfg, SS_SET_STRING_ELEMENTS);
    double e = number_or(elements, 50.0);
    if (!(e >= 1.0 && e <= 100000.0 && e == floor(e)))
        return ss_error_set(err, SS_ERR_INPUT, "string.elements",
                            "string.elements = %g: must be a whole number from 1 to 100000", e);
    if (p->chain_given) {
        if (p->string_model != SS_STRING_LUMPED)
            return ss_error_set(err, SS_ERR_INPUT, "string.model",
                                "[chain] is a lumped string: set string.model = lumped (or --model lumped)");
        if (elements->set && (size_t)e != p->nodes - 1)
            return ss_error_set(err, SS_ERR_INPUT, "string.elements",
                                "string.elements = %g, but [chain] has %zu nodes (%zu elements): leave it out", e,
                                p->nodes, p->nodes - 1);
        return SS_OK;
    }
    if (p->n_sections == 0) {
        /* [lumped]: one spring and one inertia, the pendulum as a chain. */
        if (elements->set && e != 1.0)
            return ss_error_set(err, SS_ERR_INPUT, "string.elements",
                                "string.elements = %g: a [lumped] string is one element; give [section.N] to divide it",
                                e);
        p->nodes = 2;
        return SS_OK;
    }
    if (e < (double)p->n_sections)
        return ss_error_set(err, SS_ERR_INPUT, "string.elements",
                            "string.elements = %g: must be at least the number of sections (%zu)", e, p->n_sections);
    p->nodes = (size_t)e + 1;
    return SS_OK;
}

int ss_config_resolve(const ss_config *cfg, ss_params *p, ss_error *err)
{
    memset(p, 0, sizeof *p);
    int st = resolve_string(cfg, p, err);
    if (st)
        return st;
    const slot *rpm = global(cfg, SS_SET_DRIVE_RPM);
    /* A lumped string driven by a constant torque needs no speed. */
    const char *model_name = ss_config_name(cfg, SS_SET_STRING_MODEL);
    int distributed = strcmp(model_name, "distributed") == 0;
    const char *drive_mode = ss_config_name(cfg, SS_SET_DRIVE_MODE);
    int torque_drive = (strcmp(drive_mode, "torque") == 0 || strcmp(drive_mode, "measured") == 0 ||
                        global(cfg, SS_SET_DRIVE_SPEED_FILE)->set) &&
                       (strcmp(model_name, "lumped") == 0 || distributed);
    if (!rpm->set && !torque_drive)
        return missing("drive.rpm", "give the rotary table speed (rev/min)", err);
    p->rpm = rpm->set ? rpm->v[0] : NAN;
    p->table_speed = p->rpm * 2.0 * 3.14159265358979323846 / 60.0;
    /* Off bottom the distributed string's bit has no friction: one case
     * with none, unless the keys are given anyway. */
    int off_bottom = distributed && strcmp(ss_config_name(cfg, SS_SET_BIT_ON_BOTTOM), "false") == 0;
    int friction_given = global(cfg, SS_SET_FRICTION_MU_S)->set || global(cfg, SS_SET_FRICTION_MU_K)->set ||
                         global(cfg, SS_SET_FRICTION_STATIC_TORQUE)->set ||
                         global(cfg, SS_SET_FRICTION_KINETIC_TORQUE)->set;
    if (off_bottom && !friction_given) {
        p->friction_from_torques = 1;
        p->mu_k = NAN;
        p->kinetic_torque = 0.0;
        p->n_cases = 1;
        p->mu_s[0] = NAN;
        p->static_torque[0] = 0.0;
        p->bit_radius = number_or(global(cfg, SS_SET_BIT_RADIUS), NAN);
        p->effective_radius = p->bit_radius * 2.0 / 3.0;
        p->wob = number_or(global(cfg, SS_SET_BIT_WOB), NAN);
    } else if ((st = resolve_friction(cfg, p, err))) {
        return st;
    }
    const slot *ratio = global(cfg, SS_SET_DAMPING_RATIO), *coef = global(cfg, SS_SET_DAMPING_COEFFICIENT);
    double critical = 2.0 * sqrt(p->stiffness) * sqrt(p->inertia); /* Eq. 16, no overflow in K J */
    if (ratio->set && coef->set)
        return exclusive("damping.ratio", "damping.coefficient", err);
    if (ratio->set) {
        p->damping_ratio = ratio->v[0];
        p->damping = ratio->v[0] * critical;
    } else if (coef->set) {
        p->damping = coef->v[0];
        p->damping_ratio = coef->v[0] / critical;
    } else if (p->chain_given || distributed) {
        p->damping = 0.0; /* [chain] gives its dampers node by node; the distributed string has its drag */
        p->damping_ratio = 0.0;
    } else {
        return missing("damping.ratio", "give damping.ratio or damping.coefficient", err);
    }
    if (p->chain_given && (ratio->set || coef->set) &&
        (global(cfg, SS_SET_CHAIN_DAMPING)->set || global(cfg, SS_SET_CHAIN_GROUND_DAMPING)->set))
        return exclusive(ratio->set ? "damping.ratio" : "damping.coefficient", "chain.damping", err);
    if (!isfinite(p->damping_ratio) || !isfinite(p->damping))
        return ss_error_set(err, SS_ERR_INPUT, ratio->set ? "damping.ratio" : "damping.coefficient",
                            "damping c = %g N m s/rad with critical damping 2 sqrt(K J) = %g: the damping ratio is "
                            "not finite",
                            p->damping, critical);
    const slot *model = global(cfg, SS_SET_DAMPING_MODEL);
    p->model = model->set ? ss_damping_model_find(model->text) : &ss_damping_paper;
    p->natural_frequency = sqrt(p->stiffness / p->inertia);
    p->start_theta_rel = number_or(global(cfg, SS_SET_START_THETA_REL), NAN);
    p->start_bit_speed = number_or(global(cfg, SS_SET_START_BIT_SPEED), NAN);
    if ((st = resolve_string_model(cfg, p, err)))
        return st;
    if (number_or(global(cfg, SS_SET_SOLVER_RTOL), 1e-10) >= 1.0)
        return ss_error_set(err, SS_ERR_INPUT, "solver.rtol", "solver.rtol = %g: must be > 0 and < 1",
                            number_or(global(cfg, SS_SET_SOLVER_RTOL), 1e-10));
    for (size_t i = 0; i < p->n_cases && p->string_model == SS_STRING_PENDULUM; i++) {
        ss_system sys = ss_params_system(p, i); /* the lumped string is checked as a chain */
        if ((st = ss_system_check(&sys, err)))
            return st;
    }
    return SS_OK;
}

/* ---- patching resolved parameters (a sweep's fast path) ----
 * Each patch recomputes exactly what ss_config_resolve computes from the
 * key, from the same inputs (held in p) and with the same expressions, and
 * runs the same checks; it commits only when they all pass, so a value the
 * general path would reject is left to it (and to its error message). */

int ss_params_patch_find(const ss_params *p, const char *key)
{
    key_ref ref;
    if (!p || parse_key(key, &ref, NULL) || ref.numbered)
        return 0;
    switch (ref.setting) {
    case SS_SET_DRIVE_RPM:
    case SS_SET_BIT_WOB:
        break;
    case SS_SET_FRICTION_MU_S:
    case SS_SET_FRICTION_MU_K:
        if (p->friction_from_torques)
            return 0; /* exclusive with the torques: the general path says so */
        break;
    case SS_SET_FRICTION_STATIC_TORQUE:
    case SS_SET_FRICTION_KINETIC_TORQUE:
        if (!p->friction_from_torques)
            return 0;
        break;
    default:
        return 0;
    }
    return (int)ref.setting + 1;
}

int ss_params_patch(ss_params *p, int code, double value)
{
    if (code <= 0 || (size_t)code > ss_setting_count())
        return 1;
    size_t id = (size_t)code - 1;
    const ss_setting *s = ss_setting_at(id);
    if (!isfinite(value) || !in_range(s, value)) /* ss_config_set_number's check */
        return 1;
    int coefficient_key = id == SS_SET_FRICTION_MU_S || id == SS_SET_FRICTION_MU_K;
    int torque_key = id == SS_SET_FRICTION_STATIC_TORQUE || id == SS_SET_FRICTION_KINETIC_TORQUE;
    if ((coefficient_key && p->friction_from_torques) || (torque_key && !p->friction_from_torques))
        return 1; /* a code found on parameters of the other friction form */
    /* The new values, committed only if every check passes. A number set
     * over a list leaves one case (ss_config_set_number): single. */
    double rpm = p->rpm, phi = p->table_speed, wob = p->wob, mu_k = p->mu_k, tk = p->kinetic_torque;
    double mu0 = NAN, ts[SS_MAX_CASES];
    size_t n = p->n_cases;
    int single = 0;
    switch (id) {
    case SS_SET_DRIVE_RPM:
        rpm = value;
        phi = rpm * 2.0 * 3.14159265358979323846 / 60.0;
        break;
    case SS_SET_BIT_WOB:
        wob = value;
        break;
    case SS_SET_FRICTION_MU_S:
        single = 1;
        mu0 = value;
        break;
    case SS_SET_FRICTION_MU_K:
        mu_k = value;
        break;
    case SS_SET_FRICTION_STATIC_TORQUE:
        single = 1;
        ts[0] = value;
        break;
    case SS_SET_FRICTION_KINETIC_TORQUE:
        tk = value;
        break;
    default:
        return 1;
    }
    if (single)
        n = 1;
    /* resolve_friction's values and checks */
    if (p->friction_from_torques) {
        for (size_t i = 0; i < n; i++) {
            if (!(single && i == 0))
                ts[i] = p->static_torque[i];
            if (ts[i] < tk)
                return 1;
        }
    } else {
        double arm = wob * p->effective_radius; /* W_B Rbar, Eqs. 9 and 11 */
        tk = mu_k * arm;
        for (size_t i = 0; i < n; i++) {
            double mu = single ? mu0 : p->mu_s[i];
            if (mu < mu_k)
                return 1;
            ts[i] = mu * arm;
        }
        if (!isfinite(arm) || !isfinite(ts[n - 1]))
            return 1;
    }
    /* ss_config_resolve's last check, ss_system_check of every case: its
     * conditions on inertia, stiffness and damping alone held for p (which
     * a resolve accepted) and are unchanged; those on the speed and the
     * torques are these */
    for (size_t i = 0; i < n && p->string_model == SS_STRING_PENDULUM; i++) {
        double rate = p->stiffness * phi;
        if (!isfinite(phi) || !(phi > 0.0) || !isfinite(ts[i]) || !(ts[i] >= 0.0) || !isfinite(tk) ||
            !(tk >= 0.0) || ts[i] < tk || !isfinite(p->damping * phi) || !(rate > 0.0 && isfinite(rate)) ||
            !isfinite((ts[i] + p->damping * phi) / rate))
            return 1;
    }
    p->rpm = rpm;
    p->table_speed = phi;
    p->wob = wob;
    p->kinetic_torque = tk;
    if (!p->friction_from_torques)
        p->mu_k = mu_k;
    if (single) {
        /* the cases after the first are gone: zero, as resolve leaves them */
        for (size_t i = 1; i < p->n_cases; i++)
            p->mu_s[i] = p->static_torque[i] = 0.0;
        p->mu_s[0] = p->friction_from_torques ? NAN : mu0;
        p->n_cases = 1;
    }
    memcpy(p->static_torque, ts, n * sizeof ts[0]);
    return 0;
}

ss_system ss_params_system(const ss_params *p, size_t i)
{
    ss_system s;
    s.inertia = p->inertia;
    s.stiffness = p->stiffness;
    s.damping = p->damping;
    s.table_speed = p->table_speed;
    s.static_torque = p->static_torque[i < p->n_cases ? i : 0];
    s.kinetic_torque = p->kinetic_torque;
    s.model = p->model;
    return s;
}
