/*
 * The seed paper's case (Sect. 3.1), the embedded default: a 3000 m string
 * of 2800 m drill pipe over 200 m of collars, R_B = 108 mm, W_B = 160 kN,
 * 100 rpm, xi = 0.1, mu_K = 0.5 and the five mu_S of Table 1.
 * examples/paper.ini holds the same keys as a file.
 */
#include <stddef.h>

#include "stickslip/config/config.h"

static const char *const paper_case[][2] = {
    {"material.density", "7850"},    {"material.shear_modulus", "80e9"},
    {"section.1.name", "drill pipe"}, {"section.1.length", "2800"},
    {"section.1.od", "0.127"},       {"section.1.id", "0.1086"},
    {"section.2.name", "drill collar"}, {"section.2.length", "200"},
    {"section.2.od", "0.1651"},      {"section.2.id", "0.0572"},
    {"bit.radius", "0.108"},         {"bit.wob", "160e3"},
    {"drive.rpm", "100"},            {"friction.mu_s", "0.85 0.80 0.75 0.70 0.65"},
    {"friction.mu_k", "0.5"},        {"damping.ratio", "0.1"},
    /* damping.model is left at its default: paper for the pendulum, and
     * kelvin-voigt for --model lumped, which has no paper reading. */
};

int ss_config_load_paper(ss_config *cfg, ss_error *err)
{
    for (size_t i = 0; i < sizeof paper_case / sizeof paper_case[0]; i++) {
        int st = ss_config_set(cfg, paper_case[i][0], paper_case[i][1], err);
        if (st)
            return st;
    }
    return 0;
}
