/* The registry of damping models: adding one is one file and one line here. */
#include "stickslip/laws/damping.h"

#include <string.h>

static const ss_damping_model *const registry[] = {
    &ss_damping_paper,
    &ss_damping_viscous_bit,
    &ss_damping_kelvin_voigt,
};

size_t ss_damping_model_count(void)
{
    return sizeof registry / sizeof registry[0];
}

const ss_damping_model *ss_damping_model_at(size_t i)
{
    return i < ss_damping_model_count() ? registry[i] : NULL;
}

const ss_damping_model *ss_damping_model_find(const char *name)
{
    for (size_t i = 0; name && i < ss_damping_model_count(); i++)
        if (strcmp(registry[i]->name, name) == 0)
            return registry[i];
    return NULL;
}
