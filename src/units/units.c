/*
 * Values with units by UDUNITS-2 (src/units/units.h): the unit system read
 * once (pthread_once) from UDUNITS-2's XML database with the oilfield names
 * of oilfield.c mapped to their definitions, and conversions from a user's
 * unit to a key's. Every call into UDUNITS-2 holds one lock (its parser and
 * its error-message handler are process-wide); its messages are silenced,
 * the library's own say what went wrong. A unit of the wrong dimension is
 * named with the dimension the key wants, from the table below.
 */
#include "units/units.h"

#include <ctype.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <udunits2.h>

#include "core/error.h"
#include "stickslip/core/number.h"

struct ss_units {
    ut_system *system;
};

static pthread_mutex_t units_lock = PTHREAD_MUTEX_INITIALIZER;
static pthread_once_t units_once = PTHREAD_ONCE_INIT;
static ss_units units_shared; /* written once, by load_units, before any reader sees it */
static int units_ready;

static void load_units(void)
{
    pthread_mutex_lock(&units_lock);
    ut_set_error_message_handler(ut_ignore);
    ut_system *sys = ut_read_xml(NULL);
    int mapped = sys != NULL;
    for (const ss_unit_name *n = ss_oilfield_units; mapped && n->symbol; n++) {
        ut_unit *unit = ut_parse(sys, n->definition, UT_UTF8);
        mapped = unit && ut_map_symbol_to_unit(n->symbol, UT_UTF8, unit) == UT_SUCCESS;
        ut_free(unit);
    }
    if (!mapped) {
        ut_free_system(sys);
        sys = NULL;
    }
    units_shared.system = sys;
    units_ready = sys != NULL;
    pthread_mutex_unlock(&units_lock);
}

int ss_units_get(const ss_units **out, ss_error *err)
{
    pthread_once(&units_once, load_units);
    *out = units_ready ? &units_shared : NULL;
    if (!units_ready)
        return ss_error_set(err, SS_ERR_IO, "",
                            "cannot read the UDUNITS-2 unit database (libudunits2; UDUNITS2_XML_PATH to name it)");
    return SS_OK;
}

/* What a key's unit measures, for messages. */
static const char *dimension_of(const char *unit)
{
    static const char *const table[][2] = {
        {"m", "a length"},
        {"N m", "a torque"},
        {"N", "a force"},
        {"rad/s", "an angular speed"},
        {"rev/min", "an angular speed"},
        {"kg m^2", "a moment of inertia"},
        {"N m s/rad", "a rotational damping"},
        {"N s/rad", "a rotational damping per length"},
        {"N m/rad", "a torsional stiffness"},
        {"kg/m^3", "a density"},
        {"Pa", "a pressure"},
        {"s", "a time"},
        {"1/s", "a rate"},
        {"deg", "an angle"},
        {"rad", "an angle"},
        {"", "a plain number"},
    };
    for (size_t i = 0; i < sizeof table / sizeof table[0]; i++)
        if (strcmp(table[i][0], unit) == 0)
            return table[i][1];
    return NULL;
}

/* 0 when UDUNITS-2 should not see the text: a control character, or a
 * factor of zero ("2 0m": UDUNITS-2 2.2.28 leaks a token on it; no unit
 * has one). */
static int unit_text_ok(const char *t)
{
    for (size_t i = 0; t[i]; i++) {
        unsigned char c = (unsigned char)t[i];
        if (c < 0x20 || c == 0x7f)
            return 0;
        unsigned char prev = i ? (unsigned char)t[i - 1] : ' ';
        int starts_number = (isdigit(c) || (c == '.' && isdigit((unsigned char)t[i + 1]))) &&
                            (prev == ' ' || prev == '*' || prev == '.' || prev == '/' || prev == '(');
        if (starts_number && !(prev == '.' && i >= 2 && isdigit((unsigned char)t[i - 2]))) {
            double f;
            const char *rest;
            ss_error e;
            if (ss_number_parse_prefix(t + i, &f, &rest, &e) == SS_OK) {
                if (f == 0.0)
                    return 0;
                while (t[i + 1] && t + i + 1 < rest && !isspace((unsigned char)t[i + 1]))
                    i++;
            }
        }
    }
    return 1;
}

/* Whether a unit's text names an angle (rad, rev, rpm, deg, a degree sign):
 * UDUNITS-2 counts the radian as the number 1, so "1 Hz" would convert to
 * "1 rad/s" and "1 rad/s" to "1 Hz" - a cycle and a radian mixed up by 2 pi.
 * An angular unit converts only to another angular one. */
static int names_angle(const char *unit)
{
    static const char *const angles[] = {"rad", "rev", "rpm", "deg", "\xc2\xb0", "arcmin", "arcsec"};
    for (size_t i = 0; i < sizeof angles / sizeof angles[0]; i++)
        if (strstr(unit, angles[i]))
            return 1;
    return 0;
}

int ss_units_convert(const ss_units *u, const char *key, const char *text, double value, const char *from, const char *to,
                     double *out, ss_error *err)
{
    const char *target = *to ? to : "1";
    /* "key = text: ..." for a config value, "text: ..." for a column */
    char what[192];
    snprintf(what, sizeof what, "%s%s%s", key ? key : "", key ? " = " : "", text);
    const char *k = key ? key : "";
    if (!unit_text_ok(from))
        return ss_error_set(err, SS_ERR_INPUT, k, "%s: '%s' is no unit", what, from);
    pthread_mutex_lock(&units_lock);
    ut_unit *a = ut_parse(u->system, from, UT_UTF8), *b = ut_parse(u->system, target, UT_UTF8);
    int status = !b ? 3 : !a ? 1 : !ut_are_convertible(a, b) ? 2 : 0;
    if (!status) {
        cv_converter *c = ut_get_converter(a, b);
        if (c) {
            *out = cv_convert_double(c, value);
            cv_free(c);
        } else {
            status = 2;
        }
    }
    ut_free(a);
    ut_free(b);
    pthread_mutex_unlock(&units_lock);
    if (status == 1)
        return ss_error_set(err, SS_ERR_INPUT, k,
                            "%s: unknown unit '%s' (UDUNITS-2's names, e.g. ft, in, klbf, kft.lbf, rpm, psi; "
                            "and ppg, lbm, galUS, sg, deg, rev, kNm)",
                            what, from);
    if (status == 2) {
        const char *dim = dimension_of(to);
        if (dim)
            return ss_error_set(err, SS_ERR_INPUT, k, "%s: '%s' is not %s (%s%sin %s)", what, from, dim, k,
                                key ? " is " : "", *to ? to : "no unit");
        return ss_error_set(err, SS_ERR_INPUT, k, "%s: '%s' does not convert to %s", what, from, to);
    }
    if (status == 3)
        return ss_error_set(err, SS_ERR_INPUT, k, "%s: its unit '%s' is unknown to UDUNITS-2", what, to);
    /* convertible for UDUNITS-2, but one of them holds an angle */
    if (names_angle(from) && !names_angle(target))
        return ss_error_set(err, SS_ERR_INPUT, k,
                            "%s: '%s' holds an angle, %s does not (a cycle and a radian differ by 2 pi): give it in %s",
                            what, from, *to ? to : "a pure number", *to ? to : "no unit");
    if (!names_angle(from) && names_angle(target))
        return ss_error_set(err, SS_ERR_INPUT, k,
                            "%s: %s holds an angle, '%s' does not (a cycle and a radian differ by 2 pi): give it in %s "
                            "(or rad, rev, rpm, deg)",
                            what, to, from, to);
    return SS_OK;
}

void ss_units_split_heading(const char *heading, char *name, size_t name_size, char *unit, size_t unit_size)
{
    while (isspace((unsigned char)*heading))
        heading++;
    size_t n = strcspn(heading, "_[( ");
    snprintf(name, name_size, "%.*s", (int)n, heading);
    const char *rest = heading + n;
    while (isspace((unsigned char)*rest))
        rest++;
    char close = *rest == '[' ? ']' : *rest == '(' ? ')' : '\0';
    if (*rest == '_' || close)
        rest++;
    size_t len = strlen(rest);
    if (close && len && rest[len - 1] == close)
        len--;
    while (len && isspace((unsigned char)rest[len - 1]))
        len--;
    while (len && isspace((unsigned char)*rest)) {
        rest++;
        len--;
    }
    snprintf(unit, unit_size, "%.*s", (int)len, rest);
}

int ss_units_factor(const ss_units *u, const char *key, const char *text, const char *from, const char *to,
                    double *factor, ss_error *err)
{
    double zero = 0.0;
    int st = ss_units_convert(u, key, text, 1.0, from, to, factor, err);
    if (!st)
        st = ss_units_convert(u, key, text, 0.0, from, to, &zero, err);
    if (!st && zero != 0.0)
        return ss_error_set(err, SS_ERR_INPUT, key ? key : "", "%s: '%s' has an offset from %s (a temperature scale?)",
                            text, from, to);
    return st;
}
