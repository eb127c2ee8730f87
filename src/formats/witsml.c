/*
 * Reading WITSML 1.4.1.1 tubular and trajectory objects
 * (include/stickslip/formats/witsml.h): libxml2 parses the file (no
 * network, no entity substitution, its messages kept for our one line);
 * the tree is walked through libxml2's public structures by local element
 * names; every measure is a decimal number (ss_number_parse) in the unit of
 * its uom attribute, turned into the library's unit by UDUNITS-2.
 */
#include "stickslip/formats/witsml.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "core/grow.h"
#include "formats/xml_library.h"
#include "stickslip/core/number.h"
#include "units/units.h"
#include "well/survey_impl.h"

#define WITSML_MAX_ITEMS 100000

static const double pi = 3.14159265358979323846;

typedef struct doc_reader {
    const char *path;
    const char *key; /* "string.witsml" or "survey.witsml" */
    const ss_units *units;
} doc_reader;

static int is_element(const xmlNode *n, const char *name)
{
    return n && n->type == XML_ELEMENT_NODE && strcmp((const char *)n->name, name) == 0;
}

/* The first element named `name` at or below n, depth first. */
static const xmlNode *find(const xmlNode *n, const char *name)
{
    for (; n; n = n->next) {
        if (is_element(n, name))
            return n;
        const xmlNode *in = n->type == XML_ELEMENT_NODE ? find(n->children, name) : NULL;
        if (in)
            return in;
    }
    return NULL;
}

static const xmlNode *child(const xmlNode *n, const char *name)
{
    for (const xmlNode *c = n->children; c; c = c->next)
        if (is_element(c, name))
            return c;
    return NULL;
}

/* The element's text (its first text or CDATA child), trimmed into buf. */
static const char *text_of(const xmlNode *n, char *buf, size_t size)
{
    buf[0] = '\0';
    for (const xmlNode *c = n ? n->children : NULL; c; c = c->next)
        if ((c->type == XML_TEXT_NODE || c->type == XML_CDATA_SECTION_NODE) && c->content) {
            const char *t = (const char *)c->content;
            while (isspace((unsigned char)*t))
                t++;
            size_t len = strlen(t);
            while (len && isspace((unsigned char)t[len - 1]))
                len--;
            snprintf(buf, size, "%.*s", (int)(len < size ? len : size - 1), t);
            break;
        }
    return buf;
}

static const char *attribute(const xmlNode *n, const char *name)
{
    for (const xmlAttr *a = n->properties; a; a = a->next)
        if (strcmp((const char *)a->name, name) == 0 && a->children && a->children->content)
            return (const char *)a->children->content;
    return NULL;
}

/* The measure <name uom="..."> of item, in `unit`; required or *present = 0. */
static int measure(doc_reader *r, const xmlNode *item, const char *what, const char *name, const char *unit,
                   int required, double *v, int *present, ss_error *err)
{
    const xmlNode *m = child(item, name);
    if (present)
        *present = m != NULL;
    if (!m) {
        if (!required)
            return SS_OK;
        return ss_error_set(err, SS_ERR_INPUT, r->key, "%s:%d: <%s> has no <%s>", r->path, item->line, what, name);
    }
    char text[128];
    ss_error perr;
    if (ss_number_parse(text_of(m, text, sizeof text), v, &perr))
        return ss_error_set(err, SS_ERR_INPUT, r->key, "%s:%d: <%s> '%.40s': %s", r->path, m->line, name, text,
                            text[0] ? "not a finite decimal number" : "empty");
    const char *uom = attribute(m, "uom");
    if (!uom || !*uom)
        return ss_error_set(err, SS_ERR_INPUT, r->key, "%s:%d: <%s> has no uom attribute (its unit)", r->path, m->line,
                            name);
    if (strcmp(uom, unit) != 0) {
        int st = r->units ? SS_OK : ss_units_get(&r->units, err);
        if (st)
            return st;
        char where[96];
        double f;
        ss_error uerr;
        snprintf(where, sizeof where, "%s:%d: <%s uom=\"%.20s\">", r->path, m->line, name, uom);
        if (ss_units_factor(r->units, NULL, where, uom, unit, &f, &uerr))
            return ss_error_set(err, SS_ERR_INPUT, r->key, "%s", uerr.message);
        *v *= f;
    }
    if (!isfinite(*v))
        return ss_error_set(err, SS_ERR_INPUT, r->key, "%s:%d: <%s> %s: out of range", r->path, m->line, name, text);
    return SS_OK;
}

/* Parses path; *doc and the object's first element `object`. */
static int open_object(doc_reader *r, const ss_xml_library *x, const char *object, xmlDocPtr *doc,
                       const xmlNode **top, ss_error *err)
{
    FILE *probe = fopen(r->path, "rb");
    if (!probe)
        return ss_error_set(err, SS_ERR_IO, r->key, "%s: cannot open", r->path);
    fclose(probe);
    x->reset_last_error();
    *doc = x->read_file(r->path, NULL, XML_PARSE_NONET | XML_PARSE_NOERROR | XML_PARSE_NOWARNING);
    if (!*doc) {
        const xmlError *e = x->last_error();
        char msg[160] = "not XML";
        if (e && e->message) {
            snprintf(msg, sizeof msg, "%s", e->message);
            size_t len = strlen(msg);
            while (len && isspace((unsigned char)msg[len - 1]))
                msg[--len] = '\0';
        }
        return ss_error_set(err, SS_ERR_INPUT, r->key, "%s:%d: malformed XML: %s", r->path, e ? e->line : 0, msg);
    }
    *top = find((*doc)->children, object);
    if (!*top) {
        x->free_doc(*doc);
        *doc = NULL;
        return ss_error_set(err, SS_ERR_INPUT, r->key, "%s: no <%s> element: not a WITSML %s object", r->path, object,
                            object);
    }
    return SS_OK;
}

typedef struct component {
    ss_string_row row;
    long sequence;
    int bit; /* the bit: kept for the sequence check, then left out */
} component;

static int by_sequence_down(const void *a, const void *b)
{
    long x = ((const component *)a)->sequence, y = ((const component *)b)->sequence;
    return (x < y) - (x > y);
}

static int read_component(doc_reader *r, const xmlNode *c, component *out, int *skip, ss_error *err)
{
    char type[64], desc[64], seq[32];
    text_of(child(c, "typeTubularComp"), type, sizeof type);
    text_of(child(c, "description"), desc, sizeof desc);
    *skip = strcmp(type, "bit") == 0;
    memset(out, 0, sizeof *out);
    out->row.line = (size_t)c->line;
    const xmlNode *s = child(c, "sequence");
    char *end = NULL;
    out->sequence = s ? strtol(text_of(s, seq, sizeof seq), &end, 10) : 0;
    if (!s || !seq[0] || *end || out->sequence < 1)
        return ss_error_set(err, SS_ERR_INPUT, r->key, "%s:%d: <tubularComponent> needs a <sequence> of 1 or more%s%s",
                            r->path, s ? s->line : c->line, s ? ", not " : "", s ? seq : "");
    if (*skip)
        return SS_OK;
    snprintf(out->row.name, sizeof out->row.name, "%.63s", desc[0] ? desc : type);
    ss_string_row *w = &out->row;
    int st = measure(r, c, "tubularComponent", "len", "m", 1, &w->length, NULL, err);
    if (!st)
        st = measure(r, c, "tubularComponent", "od", "m", 1, &w->od, NULL, err);
    if (!st)
        st = measure(r, c, "tubularComponent", "id", "m", 1, &w->id, NULL, err);
    double weight = 0.0;
    int has_weight = 0;
    if (!st)
        st = measure(r, c, "tubularComponent", "wtPerLen", "kg/m", 0, &weight, &has_weight, err);
    if (st)
        return st;
    if (!(w->length > 0.0) || !(w->od > 0.0) || !(w->id >= 0.0 && w->id < w->od) || (has_weight && !(weight > 0.0)))
        return ss_error_set(err, SS_ERR_INPUT, r->key,
                            "%s:%d: <tubularComponent> sequence %ld: len %g m, od %g m, id %g m%s: must be len > 0, "
                            "od > 0, 0 <= id < od, wtPerLen > 0",
                            r->path, c->line, out->sequence, w->length, w->od, w->id, has_weight ? ", wtPerLen" : "");
    w->density = has_weight ? weight / (0.25 * pi * (w->od * w->od - w->id * w->id)) : NAN;
    w->shear_modulus = NAN;
    return SS_OK;
}

int ss_witsml_read_tubular(const char *path, ss_string_row **rows, size_t *n, ss_error *err)
{
    *rows = NULL;
    *n = 0;
    const ss_xml_library *x;
    int st = ss_xml_library_get(&x, err);
    if (st)
        return st;
    doc_reader r = {path, "string.witsml", NULL};
    xmlDocPtr doc;
    const xmlNode *tub;
    if ((st = open_object(&r, x, "tubular", &doc, &tub, err)))
        return st;
    size_t count = 0, cap = 0;
    component *all = NULL;
    for (const xmlNode *c = tub->children; c && !st; c = c->next) {
        if (!is_element(c, "tubularComponent"))
            continue;
        if (count == WITSML_MAX_ITEMS) {
            st = ss_error_set(err, SS_ERR_INPUT, r.key, "%s:%d: more than %d components", path, c->line,
                              WITSML_MAX_ITEMS);
            break;
        }
        void *grown = ss_grow(all, &cap, count, sizeof *all, 16, WITSML_MAX_ITEMS);
        if (!grown) {
            st = ss_error_set(err, SS_ERR_NOMEM, r.key, "%s: out of memory", path);
            break;
        }
        all = grown;
        int skip = 0;
        st = read_component(&r, c, &all[count], &skip, err);
        if (!st) {
            all[count].bit = skip;
            count++;
        }
    }
    x->free_doc(doc);
    /* the highest sequence is at the top; a sequence given twice is a mistake */
    if (!st && count > 1) /* (qsort wants an array, and a tubular may have no component at all) */
        qsort(all, count, sizeof *all, by_sequence_down);
    for (size_t i = 1; !st && i < count; i++)
        if (all[i].sequence == all[i - 1].sequence)
            st = ss_error_set(err, SS_ERR_INPUT, r.key, "%s:%zu: <sequence> %ld given twice (also line %zu)", path,
                              all[i].row.line > all[i - 1].row.line ? all[i].row.line : all[i - 1].row.line,
                              all[i].sequence,
                              all[i].row.line > all[i - 1].row.line ? all[i - 1].row.line : all[i].row.line);
    size_t kept = 0;
    for (size_t i = 0; !st && i < count; i++)
        if (!all[i].bit)
            all[kept++] = all[i];
    if (!st && kept == 0)
        st = ss_error_set(err, SS_ERR_INPUT, r.key, "%s: the tubular has no components but its bit", path);
    ss_string_row *out = st ? NULL : malloc(kept * sizeof *out);
    if (!st && !out)
        st = ss_error_set(err, SS_ERR_NOMEM, r.key, "%s: out of memory", path);
    if (!st) {
        for (size_t i = 0; i < kept; i++)
            out[i] = all[i].row;
        *rows = out;
        *n = kept;
    }
    free(all);
    return st;
}

static int by_md(const void *a, const void *b)
{
    double x = ((const ss_survey_station *)a)->md, y = ((const ss_survey_station *)b)->md;
    return (x > y) - (x < y);
}

int ss_witsml_read_trajectory(const char *path, ss_survey_station **stations, size_t *n, ss_error *err)
{
    *stations = NULL;
    *n = 0;
    const ss_xml_library *x;
    int st = ss_xml_library_get(&x, err);
    if (st)
        return st;
    doc_reader r = {path, "survey.witsml", NULL};
    xmlDocPtr doc;
    const xmlNode *traj;
    if ((st = open_object(&r, x, "trajectory", &doc, &traj, err)))
        return st;
    size_t count = 0, cap = 0;
    ss_survey_station *all = NULL;
    for (const xmlNode *c = traj->children; c && !st; c = c->next) {
        if (!is_element(c, "trajectoryStation"))
            continue;
        if (count == SS_SURVEY_MAX_STATIONS) {
            st = ss_error_set(err, SS_ERR_INPUT, r.key, "%s:%d: more than %d stations", path, c->line,
                              SS_SURVEY_MAX_STATIONS);
            break;
        }
        void *grown = ss_grow(all, &cap, count, sizeof *all, 64, SS_SURVEY_MAX_STATIONS);
        if (!grown) {
            st = ss_error_set(err, SS_ERR_NOMEM, r.key, "%s: out of memory", path);
            break;
        }
        all = grown;
        ss_survey_station *s = &all[count];
        double inc = 0.0, azi = 0.0;
        st = measure(&r, c, "trajectoryStation", "md", "m", 1, &s->md, NULL, err);
        if (!st)
            st = measure(&r, c, "trajectoryStation", "incl", "deg", 1, &inc, NULL, err);
        if (!st)
            st = measure(&r, c, "trajectoryStation", "azi", "deg", 0, &azi, NULL, err);
        if (!st && !(inc >= 0.0 && inc <= 180.0))
            st = ss_error_set(err, SS_ERR_INPUT, r.key, "%s:%d: <incl> %g deg: must be within 0..180", path, c->line,
                              inc);
        s->inc = inc / 180.0 * pi;
        s->azi = azi / 180.0 * pi;
        count++;
    }
    x->free_doc(doc);
    if (!st && count == 0)
        st = ss_error_set(err, SS_ERR_INPUT, r.key, "%s: the trajectory has no <trajectoryStation>", path);
    if (!st) {
        qsort(all, count, sizeof *all, by_md);
        ss_error cerr;
        size_t bad;
        if (ss_survey_check_at(all, count, 0.0, &bad, &cerr))
            st = ss_error_set(err, cerr.status, r.key, "%s: %s", path, cerr.message);
    }
    if (st) {
        free(all);
        return st;
    }
    *stations = all;
    *n = count;
    return SS_OK;
}
