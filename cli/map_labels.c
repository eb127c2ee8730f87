/*
 * The words of the stability map's picture (map_labels.h): a small table of
 * the keys a map is swept over (the quantity's name and its symbol in
 * PLplot text), the unit of each key from the library's key table
 * (ss_setting_find, as `stickslip keys` prints it, shown the engineer's way:
 * rpm, m#u3#d), the number and name of a section key's section, and the
 * caption of the fixed parameters, which leaves out whatever the map
 * sweeps (also an -s override of a swept key).
 */
#include "map_labels.h"

#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include "figures.h"

/* What a swept key is called on an axis: "section.od" stands for every
 * section.N.od (and "survey.md" for survey.N.md). */
typedef struct key_label {
    const char *key, *quantity, *symbol;
} key_label;

static const key_label key_labels[] = {
    {"friction.mu_s", "static friction coefficient", "#gm#dS#u"},
    {"friction.mu_k", "kinetic friction coefficient", "#gm#dK#u"},
    {"friction.static_torque", "static friction torque", "T#dS#u"},
    {"friction.kinetic_torque", "kinetic friction torque", "T#dK#u"},
    {"friction.stribeck_speed", "Stribeck speed", "#gw#ds#u"},
    {"drive.rpm", "rotary speed", ""},
    {"drive.torque", "motor torque", ""},
    {"drive.inertia", "top-drive inertia", ""},
    {"drive.damping", "top-drive damping", ""},
    {"drive.kp", "PI proportional gain", "k#dp#u"},
    {"drive.ki", "PI integral gain", "k#di#u"},
    {"bit.wob", "weight on bit", "W#dB#u"},
    {"bit.radius", "bit radius", "R#dB#u"},
    {"bit.inertia", "bit inertia", ""},
    {"bit.damping", "bit damping", ""},
    {"damping.ratio", "damping ratio", "#gc"},
    {"damping.coefficient", "damping coefficient", "c"},
    {"lumped.inertia", "inertia", "J"},
    {"lumped.stiffness", "torsional stiffness", "K"},
    {"material.density", "density of the string", "#gr"},
    {"material.shear_modulus", "shear modulus of the string", "G"},
    {"section.length", "length", ""},
    {"section.od", "outer diameter", ""},
    {"section.id", "inner diameter", ""},
    {"section.density", "density", ""},
    {"section.shear_modulus", "shear modulus", ""},
    {"section.mu_s", "static contact friction coefficient", ""},
    {"section.mu_k", "kinetic contact friction coefficient", ""},
    {"survey.md", "measured depth", ""},
    {"survey.inc", "inclination", ""},
    {"survey.azi", "azimuth", ""},
    {"string.elements", "elements of the string", ""},
    {"string.cell_length", "cell length", ""},
    {"string.viscous_drag", "viscous drag", ""},
    {"string.mass_damping", "mass damping", ""},
    {"mud.density", "mud density", "#gr#dm#u"},
    {"contact.mu_s", "static contact friction coefficient", ""},
    {"contact.mu_k", "kinetic contact friction coefficient", ""},
    {"contact.stick_speed", "contact stick speed", ""},
};

/* A key's unit as an engineer writes it, in PLplot text: "rev/min" is rpm,
 * a power ("kg/m^3") a superscript. */
static void unit_text(const char *unit, char *out, size_t size)
{
    if (strcmp(unit, "rev/min") == 0) {
        snprintf(out, size, "rpm");
        return;
    }
    size_t k = 0;
    for (const char *p = unit; *p && k + 6 < size; p++) {
        if (*p == '^' && p[1]) {
            k += (size_t)snprintf(out + k, size - k, "#u%c#d", p[1]);
            p++;
        } else {
            out[k++] = *p;
        }
    }
    out[k] = '\0';
}

/* The section (or survey station) number of a numbered key, 0 if none. */
static unsigned long key_number(const char *key)
{
    const char *dot = strchr(key, '.');
    if (!dot)
        return 0;
    char *end;
    unsigned long n = strtoul(dot + 1, &end, 10);
    return end != dot + 1 && *end == '.' ? n : 0;
}

void cli_map_axis_label(const ss_config *cfg, const char *key, char *out, size_t size)
{
    const ss_setting *s = ss_setting_find(key);
    char unit[64] = "", table_key[96];
    if (s && *s->unit) {
        char u[48];
        unit_text(s->unit, u, sizeof u);
        snprintf(unit, sizeof unit, " [%s]", u);
    }
    unsigned long number = key_number(key);
    if (s)
        snprintf(table_key, sizeof table_key, "%s.%s", s->section, s->name);
    const key_label *label = NULL;
    for (size_t i = 0; s && i < sizeof key_labels / sizeof key_labels[0]; i++)
        if (strcmp(key_labels[i].key, table_key) == 0)
            label = &key_labels[i];
    if (!label) {
        char escaped[256];
        cli_figures_escape(key, escaped, sizeof escaped);
        snprintf(out, size, "%s%s", escaped, unit);
        return;
    }
    const char *gap = *label->symbol ? " " : "";
    if (number == 0) {
        snprintf(out, size, "%s%s%s%s", label->quantity, gap, label->symbol, unit);
        return;
    }
    if (strcmp(s->section, "survey") == 0) {
        snprintf(out, size, "%s of survey station %lu%s", label->quantity, number, unit);
        return;
    }
    /* a section key: its number, and its name when the config gives one */
    char name[SS_MAX_TEXT + 8], fallback[32], shown[2 * SS_MAX_TEXT + 16] = "";
    ss_section section;
    ss_error err;
    snprintf(fallback, sizeof fallback, "section %lu", number);
    if (ss_config_section_at(cfg, number - 1, &section, name, sizeof name, &err) == SS_OK &&
        strcmp(name, fallback) != 0) {
        char escaped[2 * SS_MAX_TEXT + 8];
        cli_figures_escape(name, escaped, sizeof escaped);
        snprintf(shown, sizeof shown, " (%s)", escaped);
    }
    snprintf(out, size, "%s%s%s of section %lu%s%s", label->quantity, gap, label->symbol, number, shown, unit);
}

/* ---- the caption ---- */

/* The caption being built: items joined by ", ". */
typedef struct caption {
    char *out;
    size_t size, len;
} caption;

static void add(caption *c, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void add(caption *c, const char *fmt, ...)
{
    if (c->len + 1 >= c->size)
        return;
    if (c->len > 0) {
        int n = snprintf(c->out + c->len, c->size - c->len, ", ");
        c->len = n > 0 && (size_t)n < c->size - c->len ? c->len + (size_t)n : c->size - 1;
    }
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(c->out + c->len, c->size - c->len, fmt, ap);
    va_end(ap);
    c->len = n > 0 && (size_t)n < c->size - c->len ? c->len + (size_t)n : c->size - 1;
}

/* 1 when key (or, for a numbered key, any key of that kind: prefix
 * "section.") is swept. */
static int is_swept(const char *const swept[2], const char *key)
{
    size_t n = strlen(key);
    for (int k = 0; k < 2; k++) {
        if (key[n - 1] == '.' ? strncmp(swept[k], key, n) == 0 : strcmp(swept[k], key) == 0)
            return 1;
    }
    return 0;
}

/* A numeric key's value when the config gives it and the map does not sweep it. */
static int fixed_number(const ss_config *cfg, const char *const swept[2], const char *key, double *v)
{
    return !is_swept(swept, key) && ss_config_number(cfg, key, v);
}

/* The -s override's key (up to '=', blanks trimmed) is a swept key. */
static int override_swept(const char *override, const char *const swept[2])
{
    const char *eq = strchr(override, '=');
    size_t n = eq ? (size_t)(eq - override) : strlen(override);
    while (n > 0 && (*override == ' ' || *override == '\t')) {
        override++;
        n--;
    }
    while (n > 0 && (override[n - 1] == ' ' || override[n - 1] == '\t'))
        n--;
    for (int k = 0; k < 2; k++)
        if (strlen(swept[k]) == n && strncmp(swept[k], override, n) == 0)
            return 1;
    return 0;
}

/* The string model, with its nodes when the swept keys leave them fixed. */
static void add_model(caption *cap, const ss_config *cfg, const ss_params *p, size_t which,
                      const char *const swept[2])
{
    /* the lumped string's nodes: string.elements (or [chain]'s lists); the
     * distributed string's cells: the sections' lengths over cell_length */
    int nodes_fixed = !is_swept(swept, "string.elements") && !is_swept(swept, "chain.inertia") &&
                      !is_swept(swept, "chain.stiffness");
    int grid_fixed = !is_swept(swept, "section.") && !is_swept(swept, "survey.") &&
                     !is_swept(swept, "string.cell_length");
    if (p->string_model == SS_STRING_PENDULUM) {
        add(cap, "pendulum"); /* its damping model is in the title */
    } else if (p->string_model == SS_STRING_LUMPED) {
        if (nodes_fixed)
            add(cap, "lumped string, %zu nodes", p->nodes);
        else
            add(cap, "lumped string");
    } else {
        ss_dstring *ds = NULL;
        ss_error err;
        if (grid_fixed && ss_config_dstring(cfg, which, 1e-3, &ds, &err) == SS_OK)
            add(cap, "distributed string, %zu nodes", ds->nodes);
        else
            add(cap, "distributed string");
        ss_dstring_free(&ds);
    }
}

/* The drive: the pendulum's table speed, a chain's drive mode and set point. */
static void add_drive(caption *cap, const ss_config *cfg, const ss_params *p, const char *const swept[2])
{
    double v;
    const char *mode = ss_config_name_value(cfg, "drive.mode");
    if (p->string_model == SS_STRING_PENDULUM || !mode || strcmp(mode, "speed") == 0) {
        if (fixed_number(cfg, swept, "drive.rpm", &v))
            add(cap, "%s%.6g rpm", p->string_model == SS_STRING_PENDULUM ? "" : "speed drive ", v);
        else if (p->string_model != SS_STRING_PENDULUM)
            add(cap, "speed drive");
    } else if (strcmp(mode, "torque") == 0) {
        if (fixed_number(cfg, swept, "drive.torque", &v))
            add(cap, "torque drive %.6g N m", v);
        else
            add(cap, "torque drive");
    } else if (fixed_number(cfg, swept, "drive.rpm", &v)) {
        add(cap, "PI drive, set point %.6g rpm", v);
    } else {
        add(cap, "PI drive");
    }
}

/* The bit's friction: W_B, then mu_S (of the case) and mu_K, or T_S and T_K. */
static void add_friction(caption *cap, const ss_config *cfg, const ss_params *p, size_t which,
                         const char *const swept[2])
{
    double v;
    const char *on_bottom = ss_config_name_value(cfg, "bit.on_bottom");
    if (p->string_model == SS_STRING_DISTRIBUTED && on_bottom && strcmp(on_bottom, "false") == 0) {
        add(cap, "bit off bottom");
        return;
    }
    char which_case[40] = "";
    if (p->n_cases > 1)
        snprintf(which_case, sizeof which_case, " (case %zu of %zu)", which + 1, p->n_cases);
    if (!p->friction_from_torques) {
        if (fixed_number(cfg, swept, "bit.wob", &v))
            add(cap, "W#dB#u = %.6g N", v);
        if (!is_swept(swept, "friction.mu_s"))
            add(cap, "#gm#dS#u = %.6g%s", p->mu_s[which], which_case);
        if (fixed_number(cfg, swept, "friction.mu_k", &v))
            add(cap, "#gm#dK#u = %.6g", v);
    } else {
        if (!is_swept(swept, "friction.static_torque"))
            add(cap, "T#dS#u = %.6g N m%s", p->static_torque[which], which_case);
        if (fixed_number(cfg, swept, "friction.kinetic_torque", &v))
            add(cap, "T#dK#u = %.6g N m", v);
    }
}

void cli_map_caption(const cli_common *c, const ss_config *cfg, const ss_params *p, size_t which,
                     const char *const swept[2], char *out, size_t size)
{
    caption cap = {out, size, 0};
    out[0] = '\0';
    /* where the config comes from, without the overrides of the swept keys */
    cli_common *kept = malloc(sizeof *kept);
    if (kept) {
        *kept = *c;
        kept->n_overrides = 0;
        for (size_t i = 0; i < c->n_overrides; i++)
            if (!override_swept(c->overrides[i], swept))
                kept->overrides[kept->n_overrides++] = c->overrides[i];
        char source[200];
        cli_figures_source(kept, source, sizeof source);
        add(&cap, "%s", source);
        free(kept);
    }
    add_model(&cap, cfg, p, which, swept);
    add_drive(&cap, cfg, p, swept);
    add_friction(&cap, cfg, p, which, swept);
    double v;
    if (fixed_number(cfg, swept, "damping.ratio", &v))
        add(&cap, "#gc = %.6g", v);
    else if (fixed_number(cfg, swept, "damping.coefficient", &v))
        add(&cap, "c = %.6g N m s/rad", v);
    if (p->string_model == SS_STRING_PENDULUM) {
        add(&cap, "Coulomb friction");
    } else {
        const char *law = ss_config_name_value(cfg, "friction.law");
        add(&cap, "%s friction", law ? law : "coulomb");
    }
}
