/* The registry of bit friction laws: one line per law (see friction.h). */
#include <string.h>

#include "stickslip/laws/friction.h"

static const ss_friction_law *const laws[] = {
    &ss_friction_coulomb,
    &ss_friction_exponential,
    &ss_friction_lugre,
};

size_t ss_friction_law_count(void)
{
    return sizeof laws / sizeof laws[0];
}

const ss_friction_law *ss_friction_law_at(size_t i)
{
    return i < ss_friction_law_count() ? laws[i] : NULL;
}

const ss_friction_law *ss_friction_law_find(const char *name)
{
    for (size_t i = 0; name && i < ss_friction_law_count(); i++)
        if (strcmp(laws[i]->name, name) == 0)
            return laws[i];
    return NULL;
}

const ss_friction_law *ss_friction_law_of(const ss_friction *f)
{
    return f->law ? f->law : &ss_friction_coulomb;
}

double ss_friction_kinetic(const ss_friction *f, double abs_speed)
{
    return ss_friction_law_of(f)->kinetic(f, abs_speed);
}

size_t ss_friction_states(const ss_friction *f)
{
    return ss_friction_law_of(f)->states;
}
