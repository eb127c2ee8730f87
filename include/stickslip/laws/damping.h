/*
 * Damping models: where the viscous damper of the seed paper acts, and so
 * which torque the stick rule compares with the static limit. Each model is a
 * constant table; the registry lists them by name. With x = theta_B - phi*t
 * (the bit's angle relative to the table), the slip equation of every model
 * is  J x'' + c x' + K x + s*T_K + b = 0  (s = +1 forward, -1 backward slip),
 * the torque that must hold a stuck bit is  H = -K x + a, and the torque the
 * string drives the bit with is  -K x - d*c*x'. The models differ only in
 * a, b (multiples of c*phi) and d; docs/model.md derives each from Eq. 12/13.
 */
#ifndef STICKSLIP_DAMPING_H
#define STICKSLIP_DAMPING_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct ss_damping_model {
    const char *name;    /* registry name, e.g. "paper" */
    const char *summary; /* one line for --help and docs */
    double hold_offset;  /* a / (c*phi): damper torque on a stuck bit in H */
    double slip_offset;  /* b / (c*phi): constant damper forcing in slip */
    double drive_damper; /* d: 1 if the reported drive torque includes c*x' */
} ss_damping_model;

extern const ss_damping_model ss_damping_paper;
extern const ss_damping_model ss_damping_viscous_bit;
extern const ss_damping_model ss_damping_kelvin_voigt;

/* The registry: number of models and the i-th (NULL past the end). */
size_t ss_damping_model_count(void);
const ss_damping_model *ss_damping_model_at(size_t i);
/* The model of that name, or NULL. */
const ss_damping_model *ss_damping_model_find(const char *name);

#ifdef __cplusplus
}
#endif
#endif
