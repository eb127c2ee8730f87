/*
 * The table of config keys: name, kind, unit, default, lower bound and doc,
 * described once and used for parsing, validation, --help and the docs.
 * Order here is the order of the reference in --help and README.
 */
#include <math.h>

#include "stickslip/config.h"

#define NUM SS_VALUE_NUMBER
#define LIST SS_VALUE_LIST
#define NAME SS_VALUE_NAME
#define TEXT SS_VALUE_TEXT

static const ss_setting settings[] = {
    {"material", "density", NUM, "kg/m^3", "7850", 0.0, 1, "> 0", "density of every section that gives none"},
    {"material", "shear_modulus", NUM, "Pa", "80e9", 0.0, 1, "> 0",
     "shear modulus G of every section that gives none"},
    {"section", "length", NUM, "m", NULL, 0.0, 1, "> 0", "length L of section N (N = 1 at the top)"},
    {"section", "od", NUM, "m", NULL, 0.0, 1, "> 0", "outer diameter D"},
    {"section", "id", NUM, "m", NULL, 0.0, 0, ">= 0 and < od", "inner diameter d (0: solid)"},
    {"section", "density", NUM, "kg/m^3", "material.density", 0.0, 1, "> 0", "density rho of this section"},
    {"section", "shear_modulus", NUM, "Pa", "material.shear_modulus", 0.0, 1, "> 0",
     "shear modulus G of this section"},
    {"section", "name", TEXT, "", "\"section N\"", -INFINITY, 0, "printable text", "label, e.g. drill pipe"},
    {"bit", "radius", NUM, "m", NULL, 0.0, 1, "> 0", "bit radius R_B (friction arm 2/3 R_B, Eq. 7)"},
    {"bit", "wob", NUM, "N", NULL, 0.0, 1, "> 0", "weight on bit W_B"},
    {"drive", "rpm", NUM, "rev/min", NULL, 0.0, 1, "> 0", "rotary table speed"},
    {"friction", "mu_s", LIST, "", NULL, 0.0, 0, ">= mu_k", "static coefficient(s): one case each"},
    {"friction", "mu_k", NUM, "", NULL, 0.0, 0, ">= 0", "kinetic coefficient"},
    {"friction", "static_torque", LIST, "N m", NULL, 0.0, 0, ">= kinetic_torque",
     "static torque limit(s) T_S instead of mu_s (one case each)"},
    {"friction", "kinetic_torque", NUM, "N m", NULL, 0.0, 0, ">= 0", "kinetic torque T_K instead of mu_k"},
    {"damping", "ratio", NUM, "", NULL, 0.0, 0, ">= 0", "damping ratio xi (Eq. 16); or give coefficient"},
    {"damping", "coefficient", NUM, "N m s/rad", NULL, 0.0, 0, ">= 0", "damping coefficient c; or give ratio"},
    {"damping", "model", NAME, "", "paper", -INFINITY, 0, "paper, viscous-bit or kelvin-voigt",
     "where the damper acts (docs/model.md)"},
    {"lumped", "inertia", NUM, "kg m^2", NULL, 0.0, 1, "> 0", "inertia J instead of [section.N]"},
    {"lumped", "stiffness", NUM, "N m/rad", NULL, 0.0, 1, "> 0", "stiffness K instead of [section.N]"},
    {"start", "theta_rel", NUM, "rad", NULL, -INFINITY, 0, "finite", "initial theta_B - phi t for --start state"},
    {"start", "bit_speed", NUM, "rad/s", NULL, -INFINITY, 0, "finite", "initial bit speed for --start state"},
};

size_t ss_setting_count(void)
{
    return sizeof settings / sizeof settings[0];
}

const ss_setting *ss_setting_at(size_t i)
{
    return i < ss_setting_count() ? &settings[i] : NULL;
}
