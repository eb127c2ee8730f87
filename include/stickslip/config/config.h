/*
 * Configuration: every input is a key "section.name" (numbered string
 * sections "section.N.name", N = 1 top to bottom), set from text exactly as
 * it appears in an INI file or a -s override. Keys are described once in a
 * table (name, unit, default, allowed range, doc) that drives parsing,
 * validation, --help and docs. ss_config_resolve checks the whole set and
 * turns it into the lumped parameters of each friction case.
 */
#ifndef STICKSLIP_CONFIG_H
#define STICKSLIP_CONFIG_H

#include <stddef.h>

#include "stickslip/laws/damping.h"
#include "stickslip/core/status.h"
#include "stickslip/core/number.h"
#include "stickslip/pendulum/system.h"
#include "stickslip/model/string_model.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SS_MAX_CASES 64     /* values in the friction.mu_s list */
#define SS_MAX_SECTIONS 1000
#define SS_MAX_STATIONS 100000 /* survey stations, survey.N or a survey file */
#define SS_MAX_TEXT 64      /* longest text value, with its NUL */
#define SS_MAX_SCHEDULE 100000 /* changes in a schedule ([schedule] and run.schedule) */

enum ss_value_kind {
    SS_VALUE_NUMBER, /* one finite number */
    SS_VALUE_LIST,   /* whitespace-separated finite numbers */
    SS_VALUE_NAME,   /* one of a fixed set of names */
    SS_VALUE_TEXT    /* free text (printable, < SS_MAX_TEXT bytes) */
};

typedef struct ss_setting {
    const char *section;       /* "bit"; "section" for section.N */
    const char *name;          /* "wob" */
    int kind;                  /* enum ss_value_kind */
    const char *unit;          /* "N", "" for none */
    const char *default_value; /* text of the default, or NULL: none */
    double min;                /* lower bound (-INFINITY: none) */
    int min_exclusive;         /* 1: value > min; 0: value >= min */
    const char *allowed;       /* what is allowed, for messages */
    const char *doc;           /* one line */
} ss_setting;

size_t ss_setting_count(void);
const ss_setting *ss_setting_at(size_t i);

/* Opaque set of key values. */
typedef struct ss_config ss_config;

/* An empty configuration (nothing set); NULL when out of memory. */
ss_config *ss_config_create(void);
/* Frees *cfg and sets it to NULL; NULL and *cfg == NULL are fine. */
void ss_config_free(ss_config **cfg);

/* Sets key from text, replacing any earlier value. SS_ERR_INPUT for an
 * unknown key or a value that does not parse or is out of range. */
int ss_config_set(ss_config *cfg, const char *key, const char *value, ss_error *err);
/* Sets a numeric key (a list key gets a one-value list) from a double,
 * with the same range checks as ss_config_set. */
int ss_config_set_number(ss_config *cfg, const char *key, double value, ss_error *err);
/* 1 and *value if the numeric key holds a value (a list: its first), else 0. */
int ss_config_number(const ss_config *cfg, const char *key, double *value);
/* The value of a name or text key of no numbered section ("output.units",
 * "damping.model"): as set, else its default (NULL when it has none, or when
 * key is no such key). The text belongs to cfg. */
const char *ss_config_name_value(const ss_config *cfg, const char *key);
/* The description of a key ("section.2.length" finds section.N.length), or
 * NULL if there is no such key. */
const ss_setting *ss_setting_find(const char *key);
/* An independent copy (free with ss_config_free), or NULL when out of memory. */
ss_config *ss_config_copy(const ss_config *cfg);
/* 1 if key holds a value, 0 if not (or if it is no valid key). */
int ss_config_is_set(const ss_config *cfg, const char *key);
/* Reads an INI config file into cfg (on top of what it holds; a key given
 * twice in the file is an error): [section] headers, key = value lines, ;
 * comments, at most 1 MiB and lines of 199 characters. A file it names by a
 * relative path (string.file, survey.file, string.witsml, survey.witsml) is
 * beside it. SS_OK, SS_ERR_INPUT with "PATH:LINE: what is wrong", or
 * SS_ERR_IO when it (or a file it names) cannot be read. */
int ss_config_load_file(ss_config *cfg, const char *path, ss_error *err);
/* The same from INI text in memory; name stands for the file in messages
 * (NULL: "(text)") and relative paths are beside it. */
int ss_config_load_string(ss_config *cfg, const char *text, const char *name, ss_error *err);
/* Sets the paper's case (Sect. 3.1), the embedded default. */
int ss_config_load_paper(ss_config *cfg, ss_error *err);

/* The config as INI text that ss_config_load_string reads back to the same
 * values (numbers to 17 digits, files a key names as absolute paths,
 * [schedule] rows; a run.schedule file stays a file): *text malloc'd. SS_OK
 * or SS_ERR_NOMEM. */
int ss_config_format_ini(const ss_config *cfg, char **text, ss_error *err);

/* Section i (0: the top) of the config's string as resolved (densities and
 * moduli filled in from [material]) and its name (section.N.name, or
 * "section N"); SS_ERR_INPUT if there is no such section. */
int ss_config_section_at(const ss_config *cfg, size_t i, ss_section *out, char *name, size_t name_size,
                         ss_error *err);

/* A value far outside what the field uses (issue 12): likely a unit or a
 * digit wrong. The message names key and value and, for a plain number
 * that would be in range in another unit, that unit ("section.1.od = 127 m
 * is far outside ...: did you mean mm?"). Never an error by itself. */
typedef struct ss_config_warning {
    char key[96];
    double value; /* in the key's unit */
    char message[320];
} ss_config_warning;
/* The warnings of cfg, in key order: fills out[0 .. max-1] and returns how
 * many there are in all (out may be NULL with max 0). */
size_t ss_config_warnings(const ss_config *cfg, ss_config_warning *out, size_t max);

/* The resolved inputs: lumped parameters and one static torque per case. */
typedef struct ss_params {
    size_t n_sections;        /* 0 when given as [lumped] */
    double inertia;           /* J, kg m^2 (Eq. 1) */
    double stiffness;         /* K_D, N m/rad (Eq. 4) */
    double damping;           /* c, N m s/rad (Eq. 16) */
    double damping_ratio;     /* xi (Eq. 16) */
    double natural_frequency; /* omega_n, rad/s (Eq. 15) */
    double rpm;               /* table speed, rev/min */
    double table_speed;       /* phi, rad/s */
    double bit_radius;        /* R_B, m, NAN if not given */
    double effective_radius;  /* Rbar = 2/3 R_B, m (Eq. 7), NAN if not given */
    double wob;               /* W_B, N, NAN if not given */
    int friction_from_torques; /* 1: torques given directly, no mu */
    double mu_k;              /* NAN when torques are given */
    double kinetic_torque;    /* T_K, N m (Eq. 11) */
    size_t n_cases;
    double mu_s[SS_MAX_CASES];          /* NAN when torques are given */
    double static_torque[SS_MAX_CASES]; /* T_S, N m (Eq. 9) */
    const ss_damping_model *model;
    double start_theta_rel; /* start.theta_rel, NAN if not given */
    double start_bit_speed; /* start.bit_speed, NAN if not given */
    int string_model;       /* enum ss_string_model (string.model) */
    size_t nodes;           /* nodes of the lumped string (elements + 1; 2 for [lumped]) */
    int chain_given;        /* 1: the string is given node by node ([chain]) */
    int pendulum_chain;     /* 1: string.model = pendulum under a law with memory (friction.law = lugre), which
                             * has no closed form: string_model is then SS_STRING_LUMPED and the string is the
                             * pendulum's one-element chain (J, K, c, the table's constant speed; ss_config_chain,
                             * docs/lumped.md section 4) */
} ss_params;

enum ss_string_model {
    SS_STRING_PENDULUM = 0, /* the seed's one-inertia pendulum */
    SS_STRING_LUMPED = 1,   /* the lumped string of include/stickslip/chain/chain.h */
    SS_STRING_DISTRIBUTED = 2 /* the distributed string of include/stickslip/distributed/dstring.h */
};

int ss_config_resolve(const ss_config *cfg, ss_params *params, ss_error *err);
/* A sweep's fast path. For drive.rpm and bit.wob, friction.mu_s and
 * friction.mu_k (friction from coefficients) or friction.static_torque and
 * friction.kinetic_torque (torques given), the resolved parameters depend on
 * the key only through the friction torques or the table speed: given p =
 * ss_config_resolve(cfg), ss_params_patch(p, ss_params_patch_find(p, key),
 * v) makes p bit for bit what ss_config_set_number(cfg, key, v) followed by
 * ss_config_resolve would give, without resolving the rest again. Patches
 * compose (p then holds the resolve of cfg with every patched key set).
 * ss_params_patch_find returns 0 for any other key (use the general path);
 * ss_params_patch returns 0 when done, 1 (p untouched) when the code is 0
 * or the general path would fail for that value (it gives the error). */
int ss_params_patch_find(const ss_params *params, const char *key);
int ss_params_patch(ss_params *params, int code, double value);
/* The lumped system of case i (i < n_cases). */
ss_system ss_params_system(const ss_params *params, size_t i);

/* The lumped string of friction case i (i < n_cases) as the config gives
 * it: nodes, springs and dampers from [section.N] (ss_chain_from_sections,
 * string.elements, drive.inertia, bit.inertia), from [chain] node by node,
 * or from [lumped] (one spring, one inertia: the pendulum as a chain); the
 * damper of damping.ratio/coefficient placed as damping.model says
 * (kelvin-voigt: c_e = (c/K) k_e in every element, the default for the
 * lumped string; viscous-bit: c at the bit; paper is refused), the drive
 * (drive.mode, PI gains from drive.tuning or drive.kp/ki) and the friction
 * law. Free with ss_chain_free. Resolves the config itself. */
struct ss_chain;
int ss_config_chain(const ss_config *cfg, size_t i, struct ss_chain **chain, ss_error *err);
/* Run options: the solver keys (solver.method, solver.rtol, solver.atol)
 * with the given duration and sampling step. */
struct ss_chain_options;
int ss_config_solver(const ss_config *cfg, double duration, double dt, struct ss_chain_options *opts, ss_error *err);

/* Friction case i of the lumped string, run from rest for run.duration and
 * measured after run.settle (ss_chain_analyse), with the solver keys. */
struct ss_chain_cycle;
int ss_config_chain_cycle(const ss_config *cfg, size_t i, struct ss_chain_cycle *cycle, ss_error *err);
/* 1 when run.duration or run.settle is set: the lumped string is then
 * measured over that window (ss_config_chain_cycle), else judged
 * (ss_config_chain_verdict). */
int ss_config_chain_windowed(const ss_config *cfg);
/* Friction case i of the lumped string judged from rest (ss_chain_decide)
 * within run.max_duration, with verdict.tolerance, verdict.k_max and the
 * solver keys. */
struct ss_chain_verdict;
int ss_config_chain_verdict(const ss_config *cfg, size_t i, struct ss_chain_verdict *v, ss_error *err);
/* The verdict's options of the config: run.max_duration, verdict.tolerance
 * and verdict.k_max, their defaults where not set (SS_ERR_INPUT for a
 * k_max that is not a whole number in range). */
struct ss_chain_verdict_options;
int ss_config_verdict_options(const ss_config *cfg, struct ss_chain_verdict_options *vo, ss_error *err);

/* The well's survey: survey.file (a CSV, src/well/survey_csv.c) or the
 * stations [survey.N] (md m, inc and azi in degrees, converted to rad),
 * checked (ss_survey_check) against a string of string_length m (<= 0:
 * unchecked). *out malloc'd (free it); NULL and *n = 0 for a vertical well
 * (neither given). */
struct ss_survey_station;
int ss_config_survey(const ss_config *cfg, double string_length, struct ss_survey_station **out, size_t *n,
                     ss_error *err);
/* The distributed string of friction case i (string.model = distributed):
 * its grid from string.cell_length, the soft-string contact friction of the
 * survey (contact.*, mud.density, bit.on_bottom, bit.wob), string.viscous_drag,
 * the drive and the bit (src/config/config_distributed.c). sample_dt at
 * least the step of string.cell_length: the step is shortened until it
 * divides sample_dt (samples then fall on the grid; a shorter sample_dt
 * leaves the step as it is). Free with ss_dstring_free. */
struct ss_dstring;
int ss_config_dstring(const ss_config *cfg, size_t i, double sample_dt, struct ss_dstring **out, ss_error *err);

/* Friction case i of the distributed string, run from rest for
 * run.duration and measured after run.settle (ss_dstring_analyse), sampled
 * every millisecond (or every step, when a step is longer). */
int ss_config_dstring_cycle(const ss_config *cfg, size_t i, struct ss_chain_cycle *cycle, ss_error *err);
/* The verdict of case i's distributed string from rest (ss_dstring_decide)
 * within run.max_duration, with verdict.tolerance and verdict.k_max. */
int ss_config_dstring_verdict(const ss_config *cfg, size_t i, struct ss_chain_verdict *v, ss_error *err);
/* The verdict of case i of the config's string model, lumped
 * (ss_config_chain_verdict) or distributed (ss_config_dstring_verdict). */
int ss_config_verdict(const ss_config *cfg, size_t i, struct ss_chain_verdict *v, ss_error *err);

/* What the distributed string of friction case i is, on its grid and in
 * closed form (params --model distributed; docs/distributed.md). */
typedef struct ss_dstring_facts {
    size_t nodes;            /* grid nodes (cells + 1) */
    double step;             /* s */
    double cell_min, cell_max; /* m */
    double travel_rounding;  /* largest |n_i h - T_i| / T_i over the sections (travel time on the grid) */
    size_t travel_rounding_section; /* its section, 1-based */
    double length;           /* m */
    double breakoff_torque;  /* tau_m: every static limit along the string (and the bit's on bottom), N m */
    double kinetic_torque;   /* the same with the kinetic torques: the surface torque of steady rotation, N m */
    double breakoff_twist;   /* surface twist when the whole string is held at its static limits, rad */
    double torque_swing;     /* 2 (tau_m - tau_k) of the contact, = 2 tau_m (1 - mu_k / mu_s) for one pair of
                                coefficients (Aarsnes & Shor 2018); NAN without contact */
    double period;           /* 2 pi / w1 of the continuous string, drive held, bit free (with bit.inertia) */
    double period_uniform;   /* 4 L / c when every section has the same c and Z, else NAN */
    double kp, ki;           /* the PI drive's gains (NAN for other drives) */
} ss_dstring_facts;
int ss_config_dstring_facts(const ss_config *cfg, size_t i, ss_dstring_facts *facts, ss_error *err);

#ifdef __cplusplus
}
#endif
#endif
