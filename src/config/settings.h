/*
 * Internal: identifiers of the config keys, indexing the table of
 * src/config/settings.c (same order), so lookups by the library are O(1).
 */
#ifndef STICKSLIP_SETTINGS_H
#define STICKSLIP_SETTINGS_H

#include "stickslip/config/config.h"

enum ss_setting_id {
    SS_SET_MATERIAL_DENSITY,
    SS_SET_MATERIAL_SHEAR_MODULUS,
    SS_SET_SECTION_LENGTH,
    SS_SET_SECTION_OD,
    SS_SET_SECTION_ID,
    SS_SET_SECTION_DENSITY,
    SS_SET_SECTION_SHEAR_MODULUS,
    SS_SET_SECTION_MU_S,
    SS_SET_SECTION_MU_K,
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
    SS_SET_STRING_MODEL,
    SS_SET_STRING_ELEMENTS,
    SS_SET_STRING_MASS_DAMPING,
    SS_SET_BIT_INERTIA,
    SS_SET_DRIVE_MODE,
    SS_SET_DRIVE_TORQUE,
    SS_SET_DRIVE_INERTIA,
    SS_SET_DRIVE_DAMPING,
    SS_SET_DRIVE_TUNING,
    SS_SET_DRIVE_KP,
    SS_SET_DRIVE_KI,
    SS_SET_DRIVE_TUNE_FREQUENCY,
    SS_SET_DRIVE_IMPEDANCE_FRACTION,
    SS_SET_DRIVE_SPEED_FILE,
    SS_SET_DRIVE_TORQUE_LIMIT,
    SS_SET_DRIVE_ACCELERATION_LIMIT,
    SS_SET_DRIVE_POWER_LIMIT,
    SS_SET_DRIVE_ZTORQUE_GAIN,
    SS_SET_DRIVE_ZTORQUE_HIGHPASS,
    SS_SET_DRIVE_ZTORQUE_LOWPASS,
    SS_SET_FRICTION_LAW,
    SS_SET_FRICTION_STRIBECK_SPEED,
    SS_SET_CHAIN_INERTIA,
    SS_SET_CHAIN_STIFFNESS,
    SS_SET_CHAIN_DAMPING,
    SS_SET_CHAIN_GROUND_DAMPING,
    SS_SET_SOLVER_METHOD,
    SS_SET_SOLVER_RTOL,
    SS_SET_SOLVER_ATOL,
    SS_SET_RUN_DURATION,
    SS_SET_RUN_SETTLE,
    SS_SET_RUN_MAX_DURATION,
    SS_SET_RUN_SCHEDULE,
    SS_SET_VERDICT_TOLERANCE,
    SS_SET_VERDICT_K_MAX,
    SS_SET_STRING_CELL_LENGTH,
    SS_SET_STRING_VISCOUS_DRAG,
    SS_SET_MUD_DENSITY,
    SS_SET_CONTACT_MU_S,
    SS_SET_CONTACT_MU_K,
    SS_SET_CONTACT_STICK_SPEED,
    SS_SET_BIT_ON_BOTTOM,
    SS_SET_BIT_DAMPING,
    SS_SET_SURVEY_FILE,
    SS_SET_STRING_FILE,
    SS_SET_STRING_WITSML,
    SS_SET_SURVEY_WITSML,
    SS_SET_SURVEY_MD,
    SS_SET_SURVEY_INC,
    SS_SET_SURVEY_AZI,
    SS_SET_OUTPUT_UNITS,
    SS_SET_COUNT
};

/* Keys of a numbered section, first to last, are contiguous in the table. */
#define SS_SET_FIRST_SECTION_KEY SS_SET_SECTION_LENGTH
#define SS_SECTION_KEY_COUNT (SS_SET_SECTION_NAME - SS_SET_SECTION_LENGTH + 1)
/* So are those of a numbered survey station, survey.N. */
#define SS_SET_FIRST_STATION_KEY SS_SET_SURVEY_MD
#define SS_STATION_KEY_COUNT (SS_SET_SURVEY_AZI - SS_SET_SURVEY_MD + 1)

/* What the field uses for a key (issue 12's plausibility warnings): values
 * outside [lo, hi] (in the key's unit) are likely mistakes; `try` lists
 * units, by name, that a plain number may have been meant in ("mm in"),
 * and `what` names what the range is of. lo = hi = 0: no range. */
typedef struct ss_plausible {
    double lo, hi;
    const char *try;
    const char *what;
} ss_plausible;
const ss_plausible *ss_setting_plausible(size_t id);

#endif
