/* Equivalent inertia and stiffness of a sectioned drill string, Eqs. 1-7, and a
 * section's polar moment and characteristic impedance. */
#include "stickslip/model/string_model.h"

#include <math.h>
#include <stdio.h>

#include "core/error.h"

static const double pi = 3.14159265358979323846;

/* D^4 - d^4 as (D^2 - d^2)(D^2 + d^2): no cancellation for thin walls. */
static double polar_factor(const ss_section *s)
{
    return (s->od - s->id) * (s->od + s->id) * (s->od * s->od + s->id * s->id);
}

double ss_section_inertia(const ss_section *s)
{
    return pi * s->density * s->length * polar_factor(s) / 96.0;
}

double ss_section_stiffness(const ss_section *s)
{
    return pi * s->shear_modulus * polar_factor(s) / (32.0 * s->length);
}

double ss_section_polar_moment(const ss_section *s)
{
    double d2 = s->od * s->od, i2 = s->id * s->id;
    return pi * (d2 - i2) * (d2 + i2) / 32.0;
}

double ss_section_impedance(const ss_section *s)
{
    return ss_section_polar_moment(s) * sqrt(s->shear_modulus * s->density);
}

static int check_positive(double v, size_t i, const char *name, const char *unit, ss_error *err)
{
    if (isfinite(v) && v > 0.0)
        return SS_OK;
    char key[64];
    snprintf(key, sizeof key, "section.%zu.%s", i + 1, name);
    return ss_error_set(err, SS_ERR_INPUT, key, "%s = %g: must be a finite number > 0 (%s)", key, v, unit);
}

int ss_string_equivalent(const ss_section *sections, size_t n, double *inertia, double *stiffness, ss_error *err)
{
    if (n == 0)
        return ss_error_set(err, SS_ERR_INPUT, "section.1", "no string sections: give [section.1] ... or [lumped]");
    double j = 0.0, flex = 0.0;
    for (size_t i = 0; i < n; i++) {
        const ss_section *s = &sections[i];
        int st;
        if ((st = check_positive(s->length, i, "length", "m", err)) || (st = check_positive(s->od, i, "od", "m", err)) ||
            (st = check_positive(s->density, i, "density", "kg/m^3", err)) ||
            (st = check_positive(s->shear_modulus, i, "shear_modulus", "Pa", err)))
            return st;
        if (!(isfinite(s->id) && s->id >= 0.0 && s->id < s->od)) {
            char key[64];
            snprintf(key, sizeof key, "section.%zu.id", i + 1);
            return ss_error_set(err, SS_ERR_INPUT, key, "%s = %g: must be >= 0 and below od = %g (m)", key, s->id,
                                s->od);
        }
        double ji = ss_section_inertia(s), ki = ss_section_stiffness(s);
        if (!(isfinite(ji) && ji > 0.0 && isfinite(ki) && ki > 0.0)) {
            char key[64];
            snprintf(key, sizeof key, "section.%zu", i + 1);
            return ss_error_set(err, SS_ERR_INPUT, key,
                                "%s: inertia %g kg m^2 and stiffness %g N m/rad must be finite and > 0", key, ji, ki);
        }
        j += ji;
        flex += 1.0 / ki;
    }
    *inertia = j;
    *stiffness = 1.0 / flex;
    if (!(isfinite(j) && j > 0.0 && isfinite(*stiffness) && *stiffness > 0.0))
        return ss_error_set(err, SS_ERR_INPUT, "section", "string inertia %g and stiffness %g must be finite and > 0",
                            j, *stiffness);
    return SS_OK;
}

double ss_effective_radius(double bit_radius)
{
    return 2.0 / 3.0 * bit_radius;
}
