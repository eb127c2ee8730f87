/*
 * The table of config keys: name, kind, unit, default, lower bound and doc,
 * described once and used for parsing, validation, --help and the docs.
 * Order here is the order of the reference in --help and README; the
 * identifiers of src/config/settings.h index it.
 */
#include <math.h>

#include "config/settings.h"
#include "stickslip/chain/chain.h"

#define NUM SS_VALUE_NUMBER
#define LIST SS_VALUE_LIST
#define NAME SS_VALUE_NAME
#define TEXT SS_VALUE_TEXT
#define DIGITS(x) #x
#define NUMBER_TEXT(x) DIGITS(x) /* a macro's value as text */

static const ss_setting settings[SS_SET_COUNT] = {
    [SS_SET_MATERIAL_DENSITY] = {"material", "density", NUM, "kg/m^3", "7850", 0.0, 1, "> 0", "density of every section that gives none"},
    [SS_SET_MATERIAL_SHEAR_MODULUS] = {"material", "shear_modulus", NUM, "Pa", "80e9", 0.0, 1, "> 0",
     "shear modulus G of every section that gives none"},
    [SS_SET_SECTION_LENGTH] = {"section", "length", NUM, "m", NULL, 0.0, 1, "> 0", "length L of section N (N = 1 at the top)"},
    [SS_SET_SECTION_OD] = {"section", "od", NUM, "m", NULL, 0.0, 1, "> 0", "outer diameter D"},
    [SS_SET_SECTION_ID] = {"section", "id", NUM, "m", NULL, 0.0, 0, ">= 0 and < od", "inner diameter d (0: solid)"},
    [SS_SET_SECTION_DENSITY] = {"section", "density", NUM, "kg/m^3", "material.density", 0.0, 1, "> 0", "density rho of this section"},
    [SS_SET_SECTION_SHEAR_MODULUS] = {"section", "shear_modulus", NUM, "Pa", "material.shear_modulus", 0.0, 1, "> 0",
     "shear modulus G of this section"},
    [SS_SET_SECTION_MU_S] = {"section", "mu_s", NUM, "", "contact.mu_s", 0.0, 0, ">= its mu_k",
     "distributed string: static contact coefficient of this section on the hole wall"},
    [SS_SET_SECTION_MU_K] = {"section", "mu_k", NUM, "", "contact.mu_k", 0.0, 0, ">= 0",
     "distributed string: kinetic contact coefficient of this section"},
    [SS_SET_SECTION_NAME] = {"section", "name", TEXT, "", "\"section N\"", -INFINITY, 0, "printable text", "label, e.g. drill pipe"},
    [SS_SET_BIT_RADIUS] = {"bit", "radius", NUM, "m", NULL, 0.0, 1, "> 0", "bit radius R_B (friction arm 2/3 R_B, Eq. 7)"},
    [SS_SET_BIT_WOB] = {"bit", "wob", NUM, "N", NULL, 0.0, 1, "> 0", "weight on bit W_B"},
    [SS_SET_DRIVE_RPM] = {"drive", "rpm", NUM, "rev/min", NULL, 0.0, 1, "> 0", "rotary table speed"},
    [SS_SET_FRICTION_MU_S] = {"friction", "mu_s", LIST, "", NULL, 0.0, 0, ">= mu_k", "static coefficient(s): one case each"},
    [SS_SET_FRICTION_MU_K] = {"friction", "mu_k", NUM, "", NULL, 0.0, 0, ">= 0", "kinetic coefficient"},
    [SS_SET_FRICTION_STATIC_TORQUE] = {"friction", "static_torque", LIST, "N m", NULL, 0.0, 0, ">= kinetic_torque",
     "static torque limit(s) T_S instead of mu_s (one case each)"},
    [SS_SET_FRICTION_KINETIC_TORQUE] = {"friction", "kinetic_torque", NUM, "N m", NULL, 0.0, 0, ">= 0", "kinetic torque T_K instead of mu_k"},
    [SS_SET_DAMPING_RATIO] = {"damping", "ratio", NUM, "", NULL, 0.0, 0, ">= 0", "damping ratio xi (Eq. 16); or give coefficient"},
    [SS_SET_DAMPING_COEFFICIENT] = {"damping", "coefficient", NUM, "N m s/rad", NULL, 0.0, 0, ">= 0", "damping coefficient c; or give ratio"},
    [SS_SET_DAMPING_MODEL] = {"damping", "model", NAME, "", "paper", -INFINITY, 0, "paper, viscous-bit or kelvin-voigt",
     "where the damper acts (docs/model.md)"},
    [SS_SET_LUMPED_INERTIA] = {"lumped", "inertia", NUM, "kg m^2", NULL, 0.0, 1, "> 0", "inertia J instead of [section.N]"},
    [SS_SET_LUMPED_STIFFNESS] = {"lumped", "stiffness", NUM, "N m/rad", NULL, 0.0, 1, "> 0", "stiffness K instead of [section.N]"},
    [SS_SET_START_THETA_REL] = {"start", "theta_rel", NUM, "rad", NULL, -INFINITY, 0, "finite", "initial theta_B - phi t for --start state"},
    [SS_SET_START_BIT_SPEED] = {"start", "bit_speed", NUM, "rad/s", NULL, -INFINITY, 0, "finite", "initial bit speed for --start state"},
    /* The lumped string, its top drive and bit friction (issue 6, docs/lumped.md). */
    [SS_SET_STRING_MODEL] = {"string", "model", NAME, "", "pendulum", -INFINITY, 0, "pendulum, lumped or distributed",
     "the seed's one-inertia pendulum, the lumped string of string.elements elements, or the distributed "
     "string (waves along it, friction along a survey)"},
    [SS_SET_STRING_ELEMENTS] = {"string", "elements", NUM, "", "50", 1.0, 0, "a whole number from 1 to 100000",
     "elements of the lumped string, shared among sections by wave travel time"},
    [SS_SET_STRING_MASS_DAMPING] = {"string", "mass_damping", NUM, "1/s", "0", 0.0, 0, ">= 0",
     "lumped string: Rayleigh alpha, a damper alpha J_i from every node below the drive to the ground"},
    [SS_SET_BIT_INERTIA] = {"bit", "inertia", NUM, "kg m^2", "0", 0.0, 0, ">= 0",
     "lumped string: inertia added at the bit node (bit and BHA not given as sections)"},
    [SS_SET_DRIVE_MODE] = {"drive", "mode", NAME, "", "speed", -INFINITY, 0, "speed, torque, pi, ztorque or measured",
     "top drive at drive.rpm, at constant drive.torque, PI-controlled to drive.rpm, ZTorque (a stiff PI on "
     "drive.rpm less k HP(LP(tau_s)) / zeta; lumped and distributed strings), or at the speed of drive.speed_file"},
    [SS_SET_DRIVE_TORQUE] = {"drive", "torque", NUM, "N m", NULL, 0.0, 0, ">= 0", "motor torque of drive.mode = torque"},
    [SS_SET_DRIVE_INERTIA] = {"drive", "inertia", NUM, "kg m^2", NULL, 0.0, 1, "> 0",
     "top drive inertia (drive.mode = torque or pi)"},
    [SS_SET_DRIVE_DAMPING] = {"drive", "damping", NUM, "N m s/rad", "0", 0.0, 0, ">= 0",
     "damper from the top drive to the ground"},
    [SS_SET_DRIVE_TUNING] = {"drive", "tuning", NAME, "", "soft", -INFINITY, 0, "soft, softspeed or stiff",
     "PI gains from Z = J_p sqrt(G rho): soft = softspeed kp = a Z, ki = J_td w_t^2; stiff kp = 100 Z, ki = kp w1"},
    [SS_SET_DRIVE_KP] = {"drive", "kp", NUM, "N m s/rad", NULL, 0.0, 0, ">= 0", "PI proportional gain (instead of drive.tuning)"},
    [SS_SET_DRIVE_KI] = {"drive", "ki", NUM, "N m/rad", NULL, 0.0, 0, ">= 0", "PI integral gain (instead of drive.tuning)"},
    [SS_SET_DRIVE_TUNE_FREQUENCY] = {"drive", "tune_frequency", NUM, "Hz", "first mode", 0.0, 1, "> 0",
     "soft/softspeed: w_t/2pi, where the drive is a pure damper (default: drive held, bit free)"},
    [SS_SET_DRIVE_IMPEDANCE_FRACTION] = {"drive", "impedance_fraction", NUM, "", "1", 0.0, 1, "> 0",
     "soft/softspeed: a, kp = a Z; a wave at w_t reflects (1 - a)/(1 + a)"},
    [SS_SET_DRIVE_TORQUE_LIMIT] = {"drive", "torque_limit", NUM, "N m", "none", 0.0, 1, "> 0",
     "speed, measured, PI or ZTorque drive: the motor's torque limit; at it the motor gives +-limit, the "
     "integral holding the PI's output there (anti-windup), a speed drive (with drive.inertia) free until back "
     "on its speed"},
    [SS_SET_DRIVE_POWER_LIMIT] = {"drive", "power_limit", NUM, "W", "none", 0.0, 1, "> 0",
     "speed, measured, PI or ZTorque drive: the motor's power limit (e.g. 1000 hp); its torque limit at "
     "speed w is min(drive.torque_limit, P / |w|)"},
    [SS_SET_DRIVE_ACCELERATION_LIMIT] = {"drive", "acceleration_limit", NUM, "rad/s^2", "none", 0.0, 1, "> 0",
     "speed, measured or PI drive: the set point (or imposed speed) changes at most this fast, from rest at "
     "t = 0 (e.g. 10 rpm/s)"},
    [SS_SET_DRIVE_ZTORQUE_GAIN] = {"drive", "ztorque_gain", NUM, "", "0.25", 0.0, 0, ">= 0",
     "ztorque: k, the share of the sensed string torque fed back (1: the top absorbs a torsional wave)"},
    [SS_SET_DRIVE_ZTORQUE_HIGHPASS] = {"drive", "ztorque_highpass", NUM, "s", "20", 0.0, 1, "> 0",
     "ztorque: period T_h of the high-pass filter's corner (2 pi / T_h rad/s), which takes out the mean torque"},
    [SS_SET_DRIVE_ZTORQUE_LOWPASS] = {"drive", "ztorque_lowpass", NUM, "s", "0.005", 0.0, 1, "> 0",
     "ztorque: period T_l of the low-pass filter's corner on the sensed torque"},
    [SS_SET_DRIVE_SPEED_FILE] = {"drive", "speed_file", TEXT, "", NULL, -INFINITY, 0, "a CSV path",
     "the speed over time of drive.mode = measured, or a PI's set point over time: columns t and speed with "
     "units, e.g. time[s],speed[rpm] (linear between rows, the first row at t = 0, the last held)"},
    [SS_SET_FRICTION_LAW] = {"friction", "law", NAME, "", "coulomb", -INFINITY, 0, "coulomb, exponential or lugre",
     "lumped string: bit friction law (exponential: T_K + (T_S - T_K) exp(-|w|/stribeck_speed); lugre: "
     "the LuGre bristle model with frictional memory, on the pendulum as its one-element chain, docs/lumped.md "
     "section 4)"},
    [SS_SET_FRICTION_STRIBECK_SPEED] = {"friction", "stribeck_speed", NUM, "rad/s", NULL, 0.0, 1, "> 0",
     "omega_s of the exponential law (1/gamma) and of lugre's g(w)"},
    [SS_SET_FRICTION_STRIBECK_EXPONENT] = {"friction", "stribeck_exponent", NUM, "", "2", 0.0, 1, "> 0",
     "lugre: delta in g(w) = T_K + (T_S - T_K) exp(-(|w|/stribeck_speed)^delta) (the paper's 2; 1 is the "
     "exponential law's curve)"},
    [SS_SET_FRICTION_PRESLIDING_ANGLE] = {"friction", "presliding_angle", NUM, "rad", "1e-3", 0.0, 1, "> 0",
     "lugre: the bristles' deflection T_S / sigma_0 at the static limit, which sets lugre_stiffness"},
    [SS_SET_FRICTION_LUGRE_STIFFNESS] = {"friction", "lugre_stiffness", NUM, "N m/rad", "T_S / presliding_angle", 0.0,
     1, "> 0", "lugre: sigma_0, the bristles' stiffness"},
    [SS_SET_FRICTION_LUGRE_DAMPING] = {"friction", "lugre_damping", NUM, "N m s/rad", "2 sqrt(sigma_0 J_bit)", 0.0, 0,
     ">= 0", "lugre: sigma_1, the bristles' damping (default: critical with the bit node's inertia)"},
    [SS_SET_FRICTION_LUGRE_VISCOUS] = {"friction", "lugre_viscous", NUM, "N m s/rad", "0", 0.0, 0, ">= 0",
     "lugre: sigma_2, viscous friction on the bit"},
    [SS_SET_FRICTION_STICK_SPEED] = {"friction", "stick_speed", NUM, "rad/s", "stribeck_speed", 0.0, 1, "> 0",
     "lugre: |bit speed| below this counts as stuck in the statistics (the bit is never locked)"},
    [SS_SET_CHAIN_INERTIA] = {"chain", "inertia", LIST, "kg m^2", NULL, 0.0, 1, "> 0",
     "the lumped string node by node, top drive first, bit last (instead of sections)"},
    [SS_SET_CHAIN_STIFFNESS] = {"chain", "stiffness", LIST, "N m/rad", NULL, 0.0, 1, "> 0",
     "springs between consecutive nodes (one fewer than inertias)"},
    [SS_SET_CHAIN_DAMPING] = {"chain", "damping", LIST, "N m s/rad", NULL, 0.0, 0, ">= 0",
     "dampers in parallel with the springs (instead of damping.ratio)"},
    [SS_SET_CHAIN_GROUND_DAMPING] = {"chain", "ground_damping", LIST, "N m s/rad", NULL, 0.0, 0, ">= 0",
     "dampers from each node to the ground"},
    [SS_SET_SOLVER_METHOD] = {"solver", "method", NAME, "", "auto", -INFINITY, 0, "auto, exact or cvode",
     "lumped string: exact modal path (Coulomb), SUNDIALS CVODE, or exact when it applies (Coulomb, <= "
     NUMBER_TEXT(SS_CHAIN_EXACT_AUTO_NODES) " nodes)"},
    [SS_SET_SOLVER_RTOL] = {"solver", "rtol", NUM, "", "1e-10", 0.0, 1, "> 0 and < 1", "CVODE relative tolerance"},
    [SS_SET_SOLVER_ATOL] = {"solver", "atol", NUM, "rad/s", "1e-10", 0.0, 1, "> 0", "CVODE absolute tolerance"},
    [SS_SET_RUN_DURATION] = {"run", "duration", NUM, "s", "60", 0.0, 1, "> 0",
     "lumped and distributed strings: length of each analysed run from rest (cycle, map, critical)"},
    [SS_SET_RUN_SETTLE] = {"run", "settle", NUM, "s", "30", 0.0, 0, ">= 0 and < run.duration",
     "lumped and distributed strings: time left out before measuring the cycle"},
    [SS_SET_RUN_SCHEDULE] = {"run", "schedule", TEXT, "", NULL, -INFINITY, 0, "a CSV path",
     "lumped and distributed strings: changes of drive.rpm, drive.mode, bit.wob, bit.on_bottom over "
     "the run (on the distributed string they change the bit's friction, not the string's tension): columns time, "
     "key, value, ramp (e.g. time[s],key,value,ramp[s] then 5,drive.rpm,120 rpm,10); or [schedule] lines "
     "TIME = KEY VALUE [over RAMP]"},
    [SS_SET_RUN_MAX_DURATION] = {"run", "max_duration", NUM, "s", NUMBER_TEXT(SS_VERDICT_MAX_DURATION), 0.0, 1, "> 0",
     "lumped and distributed strings: budget of simulated time for a verdict (stick-slip, sliding, stuck, "
     "irregular; undecided when it runs out); run.duration or run.settle instead measure a fixed window"},
    [SS_SET_VERDICT_TOLERANCE] = {"verdict", "tolerance", NUM, "", NUMBER_TEXT(SS_VERDICT_TOLERANCE), 0.0, 1,
     "> 0 and < 1",
     "lumped and distributed strings: scaled distance within which the state at breakaways must repeat "
     "(distributed: or to the grid's resolution)"},
    [SS_SET_VERDICT_K_MAX] = {"verdict", "k_max", NUM, "", NUMBER_TEXT(SS_VERDICT_K_MAX), 1.0, 0,
     "a whole number from 1 to " NUMBER_TEXT(SS_VERDICT_K_LIMIT),
     "lumped and distributed strings: longest stick-slip cycle looked for, in breakaways"},
    /* The distributed string in its well (issue 11, docs/distributed.md). */
    [SS_SET_STRING_CELL_LENGTH] = {"string", "cell_length", NUM, "m", "2", 0.0, 1, "> 0",
     "distributed string: longest cell; the time step is its travel time in the fastest section"},
    [SS_SET_STRING_VISCOUS_DRAG] = {"string", "viscous_drag", NUM, "N s/rad", "0", 0.0, 0, ">= 0",
     "distributed string: viscous drag k_v of the mud on the pipe, per metre (N m s/rad per m)"},
    [SS_SET_MUD_DENSITY] = {"mud", "density", NUM, "kg/m^3", "0", 0.0, 0, ">= 0, below the pipe's",
     "distributed string: mud density, for the buoyed weight (0: in air)"},
    [SS_SET_CONTACT_MU_S] = {"contact", "mu_s", NUM, "", "0", 0.0, 0, ">= contact.mu_k",
     "distributed string: static friction coefficient of the pipe on the hole wall"},
    [SS_SET_CONTACT_MU_K] = {"contact", "mu_k", NUM, "", "0", 0.0, 0, ">= 0",
     "distributed string: kinetic friction coefficient of the pipe on the hole wall"},
    [SS_SET_CONTACT_STICK_SPEED] = {"contact", "stick_speed", NUM, "rad/s", "0", 0.0, 0, ">= 0",
     "distributed string: 0 exact stick; > 0 the published approximation, a cell slower than this is held "
     "(Aarsnes & Shor use 1)"},
    [SS_SET_BIT_ON_BOTTOM] = {"bit", "on_bottom", NAME, "", "true", -INFINITY, 0, "true or false",
     "lumped and distributed strings: false lifts the bit off bottom (no bit friction; distributed: no WOB in "
     "the string); a schedule may change it (run.schedule; on the distributed string the bit's friction only, "
     "the string's tension stays as configured)"},
    [SS_SET_BIT_DAMPING] = {"bit", "damping", NUM, "N m s/rad", "0", 0.0, 0, ">= 0",
     "lumped and distributed strings: damper from the bit to the ground"},
    [SS_SET_SURVEY_FILE] = {"survey", "file", TEXT, "", NULL, -INFINITY, 0, "a CSV path",
     "well survey: CSV with columns md, inc, azi and their units, e.g. md[ft],inc[deg],azi[deg] (instead of "
     "[survey.N]; vertical when neither)"},
    [SS_SET_STRING_FILE] = {"string", "file", TEXT, "", NULL, -INFINITY, 0, "a CSV path",
     "the sections from a table, top to bottom: columns length, od, id with units, optional component, weight "
     "(mass per length), density, shear_modulus (instead of [section.N])"},
    [SS_SET_STRING_WITSML] = {"string", "witsml", TEXT, "", NULL, -INFINITY, 0, "a WITSML 1.4.1.1 path",
     "the sections from a WITSML tubular (its tubularComponents, sequence 1 at the bit; the bit left out; "
     "instead of [section.N])"},
    [SS_SET_SURVEY_WITSML] = {"survey", "witsml", TEXT, "", NULL, -INFINITY, 0, "a WITSML 1.4.1.1 path",
     "well survey from a WITSML trajectory (its trajectoryStations: md, incl, azi with uom)"},
    [SS_SET_SURVEY_MD] = {"survey", "md", NUM, "m", NULL, 0.0, 0, ">= 0", "measured depth of survey station N"},
    [SS_SET_SURVEY_INC] = {"survey", "inc", NUM, "deg", NULL, 0.0, 0, "0 to 180", "inclination of station N"},
    [SS_SET_SURVEY_AZI] = {"survey", "azi", NUM, "deg", "0", -INFINITY, 0, "finite", "azimuth of station N"},
    /* The program's output (issue 12). */
    [SS_SET_OUTPUT_UNITS] = {"output", "units", NAME, "", "si", -INFINITY, 0, "si or field",
     "units of the program's text and CSV: si, or field (rpm, kft.lbf, ft); --units wins"},
};

size_t ss_setting_count(void)
{
    return SS_SET_COUNT;
}

const ss_setting *ss_setting_at(size_t i)
{
    return i < ss_setting_count() ? &settings[i] : NULL;
}

/* The ranges the field uses, beside the key table (ss_setting_plausible):
 * wide on purpose, so that a warning means a likely mistake of unit or
 * digits, never an unusual well. */
static const ss_plausible plausible[SS_SET_COUNT] = {
    [SS_SET_MATERIAL_DENSITY] = {1000.0, 20000.0, "g/cm^3 lbm/in^3", "pipe steels and alloys"},
    [SS_SET_MATERIAL_SHEAR_MODULUS] = {1e9, 3e11, "GPa psi", "pipe steels and alloys"},
    [SS_SET_SECTION_LENGTH] = {0.3, 15000.0, "ft", "drill-string sections"},
    [SS_SET_SECTION_OD] = {0.02, 1.0, "mm in", "drill pipe, collars and BHA tools"},
    [SS_SET_SECTION_ID] = {0.0, 1.0, "mm in", "drill pipe, collars and BHA tools"},
    [SS_SET_SECTION_DENSITY] = {1000.0, 20000.0, "g/cm^3 lbm/in^3", "pipe steels and alloys"},
    [SS_SET_SECTION_SHEAR_MODULUS] = {1e9, 3e11, "GPa psi", "pipe steels and alloys"},
    [SS_SET_BIT_RADIUS] = {0.02, 0.5, "mm in", "drill bits"},
    [SS_SET_BIT_WOB] = {1e3, 1e6, "kN klbf", "weights on bit"},
    [SS_SET_DRIVE_RPM] = {1.0, 500.0, "rad/s", "rotary speeds"},
    [SS_SET_FRICTION_MU_S] = {0.01, 3.0, "%", "bit-rock friction coefficients"},
    [SS_SET_FRICTION_MU_K] = {0.01, 3.0, "%", "bit-rock friction coefficients"},
    [SS_SET_DRIVE_INERTIA] = {1.0, 1e5, "lbm ft^2", "top drives and rotary tables"},
    [SS_SET_DRIVE_TUNE_FREQUENCY] = {0.005, 20.0, NULL, "torsional modes of drill strings"},
    [SS_SET_DRIVE_IMPEDANCE_FRACTION] = {0.05, 20.0, NULL, "soft-torque drives"},
    [SS_SET_MUD_DENSITY] = {500.0, 3000.0, "ppg sg g/cm^3", "drilling fluids"},
    [SS_SET_CONTACT_MU_S] = {0.01, 1.5, "%", "pipe-on-wall friction coefficients"},
    [SS_SET_CONTACT_MU_K] = {0.01, 1.5, "%", "pipe-on-wall friction coefficients"},
    [SS_SET_STRING_CELL_LENGTH] = {0.05, 100.0, "ft", "cells of a distributed string"},
};

const ss_plausible *ss_setting_plausible(size_t id)
{
    return id < SS_SET_COUNT && plausible[id].hi > plausible[id].lo ? &plausible[id] : NULL;
}
