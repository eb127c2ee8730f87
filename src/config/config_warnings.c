/*
 * Plausibility warnings (ss_config_warnings in config.h, issue 12): every
 * numeric value set is held against the range the field uses for its key
 * (the table beside the key table, src/config/settings.c). A value outside
 * it gets one message naming key, value and range; when the value was a
 * plain number, the first unit of the key's list in which it would be in
 * range is offered ("did you mean mm?"), converted by UDUNITS-2 (read only
 * then). Warnings never fail a run; the CLI's --strict makes them errors.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "config/config_impl.h"
#include "config/settings.h"
#include "core/error.h"
#include "units/units.h"

typedef struct gather {
    ss_config_warning *out;
    size_t max, count;
} gather;

/* The first unit of `try` in which the number v would be in range. */
static int meant_unit(const ss_plausible *p, const ss_setting *s, double v, char *unit, size_t size)
{
    const ss_units *units;
    ss_error err;
    if (!p->try || ss_units_get(&units, &err))
        return 0;
    const char *t = p->try;
    while (*t) {
        size_t len = strcspn(t, " ");
        char name[32];
        if (len > 0 && len < sizeof name) {
            memcpy(name, t, len);
            name[len] = '\0';
            double si;
            if (ss_units_convert(units, s->name, "", v, name, s->unit, &si, &err) == SS_OK && si >= p->lo &&
                si <= p->hi) {
                snprintf(unit, size, "%s", name);
                return 1;
            }
        }
        t += len;
        while (*t == ' ')
            t++;
    }
    return 0;
}

static void check_value(void *user, const char *key, size_t id, const double *v, size_t n, int unit_given)
{
    gather *g = user;
    const ss_plausible *p = ss_setting_plausible(id);
    if (!p)
        return;
    const ss_setting *s = ss_setting_at(id);
    for (size_t i = 0; i < n; i++) {
        if (v[i] >= p->lo && v[i] <= p->hi)
            continue;
        if (g->count < g->max) {
            ss_config_warning *w = &g->out[g->count];
            char unit[32], hint[64] = "";
            if (!unit_given && meant_unit(p, s, v[i], unit, sizeof unit))
                snprintf(hint, sizeof hint, ": did you mean %s?", unit);
            snprintf(w->key, sizeof w->key, "%s", key);
            w->value = v[i];
            snprintf(w->message, sizeof w->message, "%s = %.6g%s%s is far outside the range of %s (%g to %g%s%s)%s", key,
                     v[i], *s->unit ? " " : "", s->unit, p->what, p->lo, p->hi, *s->unit ? " " : "", s->unit, hint);
        }
        g->count++;
    }
}

size_t ss_config_warnings(const ss_config *cfg, ss_config_warning *out, size_t max)
{
    gather g = {out, out ? max : 0, 0};
    if (cfg)
        ss_config_each_number(cfg, check_value, &g);
    return g.count;
}
