/*
 * Internal: identifiers of the config keys, indexing the table of
 * src/settings.c (same order), so lookups by the library are O(1).
 */
#ifndef STICKSLIP_SETTINGS_H
#define STICKSLIP_SETTINGS_H

#include "stickslip/config.h"

enum ss_setting_id {
    SS_SET_MATERIAL_DENSITY,
    SS_SET_MATERIAL_SHEAR_MODULUS,
    SS_SET_SECTION_LENGTH,
    SS_SET_SECTION_OD,
    SS_SET_SECTION_ID,
    SS_SET_SECTION_DENSITY,
    SS_SET_SECTION_SHEAR_MODULUS,
    SS_SET_SECTION_NAME,
    SS_SET_BIT_RADIUS,
    SS_SET_BIT_WOB,
    SS_SET_DRIVE_RPM,
    SS_SET_FRICTION_MU_S,
    SS_SET_FRICTION_MU_K,
    SS_SET_FRICTION_STATIC_TORQUE,
    SS_SET_FRICTION_KINETIC_TORQUE,
    SS_SET_DAMPING_RATIO,
    SS_SET_DAMPING_COEFFICIENT,
    SS_SET_DAMPING_MODEL,
    SS_SET_LUMPED_INERTIA,
    SS_SET_LUMPED_STIFFNESS,
    SS_SET_START_THETA_REL,
    SS_SET_START_BIT_SPEED,
    SS_SET_COUNT
};

/* Keys of a numbered section, first to last, are contiguous in the table. */
#define SS_SET_FIRST_SECTION_KEY SS_SET_SECTION_LENGTH
#define SS_SECTION_KEY_COUNT (SS_SET_SECTION_NAME - SS_SET_SECTION_LENGTH + 1)

#endif
