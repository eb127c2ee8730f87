/*
 * Shared pieces of the stickslip command-line program: the options every
 * subcommand takes (-c, -s, --json, -o), loading the configuration, error
 * reporting with the documented exit statuses, and the subcommands.
 */
#ifndef STICKSLIP_CLI_H
#define STICKSLIP_CLI_H

#include <stddef.h>
#include <stdio.h>

#include "stickslip.h"

/* Exit statuses (documented in --help and README). */
enum { CLI_EXIT_OK = 0, CLI_EXIT_IO = 1, CLI_EXIT_INPUT = 2 };

#define CLI_MAX_OVERRIDES 256

typedef struct cli_common {
    const char *config_path;                   /* -c FILE, or NULL: the paper's case */
    const char *overrides[CLI_MAX_OVERRIDES];  /* -s SECTION.KEY=VALUE, in order */
    size_t n_overrides;
    int json;                                  /* --json */
    int strict;                                /* --strict: plausibility warnings are errors */
    const char *output;                        /* -o PATH, or NULL */
    int help;                                  /* --help */
    char model_override[80];                   /* --model NAME as "string.model=NAME" */
    char elements_override[80];                /* --elements N as "string.elements=N" */
    const char *units;                         /* --units si|field, or NULL: output.units */
} cli_common;

/* The unit system of the output (cli/units_out.c: --units, output.units):
 * each quantity's factor from SI, its CSV/JSON suffix and its text label. */
typedef struct cli_units {
    int field;
    double speed, torque, length; /* multiply a value in rad/s, N m, m by these */
    const char *speed_suffix, *torque_suffix, *length_suffix; /* "rad_s" / "rpm", ... */
    const char *speed_label, *torque_label, *length_label;    /* "rad/s" / "rpm", "N m" / "kft.lbf", ... */
} cli_units;
typedef enum cli_quantity { CLI_Q_SPEED, CLI_Q_TORQUE, CLI_Q_LENGTH } cli_quantity;
/* 1 for "si" and "field", the systems there are. */
int cli_units_known(const char *name);
/* Selects "si" (the default) or "field" for text and CSV; JSON follows
 * only an explicit choice (--units on the command line), else stays SI.
 * -1 for another name. */
int cli_units_select(const char *name, int explicit_choice);
/* The system of text and CSV, and that of JSON. */
const cli_units *cli_units_in_use(void);
const cli_units *cli_units_json(void);
/* v (in SI) in system u; q's suffix ("rpm") and label ("kft.lbf") in u. */
double cli_units_value(const cli_units *u, cli_quantity q, double v);
const char *cli_units_suffix(const cli_units *u, cli_quantity q);
const char *cli_units_label(const cli_units *u, cli_quantity q);
/* JSON in the JSON system: the number v (SI) under key base_SUFFIX
 * ("peak_bit_speed" -> peak_bit_speed_rad_s or _rpm); an array item; an
 * array under base_SUFFIX. */
struct cJSON;
void cli_json_quantity(struct cJSON *obj, const char *base, cli_quantity q, double v);
struct cJSON *cli_json_quantity_item(cli_quantity q, double v);
struct cJSON *cli_json_quantity_array(struct cJSON *obj, const char *base, cli_quantity q);

/* Prints "stickslip: <message>" on stderr and returns status. */
int cli_fail(int status, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* The config's plausibility warnings kept by cli_load_config, printed on
 * stderr (one line each) when the command succeeded (status 0): an error's
 * one line stays alone. Returns status. */
int cli_flush_warnings(int status);

/* Tries argv[*i] as a common option (consuming its value); 1 if it was one,
 * 0 if not, -1 on a usage error (already reported). */
int cli_common_option(cli_common *c, int argc, char **argv, int *i);

/* Parses the arguments of a command that takes only the common options
 * (no -o): -1 to go on, else the exit status to return (help printed or a
 * usage error reported). */
int cli_parse_simple(const char *cmd, int argc, char **argv, const char *help, cli_common *c);

/* "T1,T2,...": increasing times in s, >= 0, into t (at most max), their
 * count in *n; errors name the option (exit status, reported). */
int cli_parse_times(const char *option, const char *text, double *t, size_t max, size_t *n);

/* Reads the value of option argv[*i] as a number. */
int cli_number_option(int argc, char **argv, int *i, double *value);

/* Builds and resolves the configuration: the file (or the paper's case),
 * then the overrides. Returns an exit status (0 on success). */
int cli_load_params(const cli_common *c, ss_params *params);

/* The configuration alone (file or paper's case, then overrides), to be
 * freed with ss_config_free; and its resolution with errors reported. */
int cli_load_config(const cli_common *c, ss_config **cfg);
int cli_resolve(const cli_common *c, const ss_config *cfg, ss_params *params);
/* Reports a configuration error (the file's name, then the message):
 * exit status 1 when out of memory, else 2. */
int cli_config_fail(const cli_common *c, const ss_error *err);

/* True when no -c and no -s were given: the paper's own case. */
int cli_is_paper_default(const cli_common *c);

/* The label of case i, e.g. "mu_S = 0.85" or "T_S = 9792 N m". */
void cli_case_label(const ss_params *p, size_t i, char *out, size_t size);

/* Text of v that reads back as exactly v (17 significant digits at most,
 * trailing zeros dropped); cli/format.c. */
size_t cli_format_double(char *out, size_t size, double v); /* returns the length */
/* The texts of v[0..n-1] (n <= CLI_LIST_MAX) at p, each followed by ',', the
 * same bytes as cli_format_double, all digits computed before any text is
 * stored; returns the end. A value with reuse[i] non-null is not formatted:
 * CLI_LIST_COPY bytes are copied from there and len[i] (set by the caller,
 * at most 25) taken as its length; otherwise len[i] is set. start[i] is
 * where text i begins. p needs room for the texts and CLI_LIST_ROOM bytes more. */
#define CLI_LIST_MAX 8
#define CLI_LIST_ROOM 64
#define CLI_LIST_COPY 32
char *cli_format_list(char *p, const double *v, int n, const char *const *reuse, size_t *len, char **start);

/* Subcommands: argc/argv start at the subcommand's name. */
int cli_cmd_study(int argc, char **argv);
int cli_cmd_params(int argc, char **argv);
int cli_cmd_cycle(int argc, char **argv);
int cli_cmd_critical(int argc, char **argv);
int cli_cmd_simulate(int argc, char **argv);
int cli_cmd_keys(int argc, char **argv);
int cli_cmd_map(int argc, char **argv);
int cli_cmd_plot(int argc, char **argv); /* cmd_plot.c: figures with PLplot */
int cli_cmd_drive(int argc, char **argv); /* cmd_drive.c: the top drive's impedance */
int cli_cmd_fit(int argc, char **argv);   /* cmd_fit.c: the model fitted to a record */
int cli_cmd_sweep(int argc, char **argv); /* cmd_sweep.c: an N-dimensional grid or a list of cases */
int cli_cmd_ensemble(int argc, char **argv); /* cmd_ensemble.c: stick-slip under uncertain inputs */

/* Help shared by the subcommands: the common options' lines, and the same
 * without --json (for commands that write CSV). */
extern const char cli_common_help[];
extern const char cli_config_help[];

/* Prints a help text (a printf format taking one %s: the options) on stdout;
 * 0, or CLI_EXIT_IO if stdout cannot be written. */
int cli_print_help(const char *format, const char *options);
/* Flushes stdout: CLI_EXIT_OK, or CLI_EXIT_IO (reported) on a write error. */
int cli_finish_stdout(void);

/* ---- pieces shared between subcommands ---- */
struct cJSON;

/* The progress bar of a long run on stderr ("\rLABEL [####    ]  40%"), a
 * newline when done == total; the caller shows it only on a terminal. */
void cli_progress(const char *label, long done, long total);

/* Prints a JSON document on stdout and frees it; 0 or CLI_EXIT_IO. */
int cli_json_print(struct cJSON *root);
/* Adds v as a number, or null when it is not finite. */
void cli_json_number(struct cJSON *obj, const char *key, double v);
/* The same as an item (for arrays): a number that reads back exactly, or null. */
struct cJSON *cli_json_number_item(double v);

void cli_params_print(const ss_params *p, int paper_reference);
struct cJSON *cli_params_json(const ss_params *p);

/* Characterises every case; 0 or an exit status (reported). */
int cli_cycles_compute(const ss_params *p, ss_cycle *cycles);
void cli_cycles_print(const ss_params *p, const ss_cycle *cycles, int paper_reference);
struct cJSON *cli_cycles_json(const ss_params *p, const ss_cycle *cycles);

/* Critical T_S - T_K under a damping model; 0 or an exit status. */
int cli_critical_compute(const ss_params *p, const ss_damping_model *model, double *delta_torque);

/* Writes one CSV time history; 0 or an exit status (reported). */
int cli_history_write(const char *path, const ss_system *sys, const ss_run_options *opts);
/* Rows a run would write at most (grid rows; events are added as found). */
double cli_history_grid_rows(const ss_run_options *opts);
#define CLI_MAX_ROWS 1e8

/* The lumped string (cli/lumped.c). The chain of friction case i, errors
 * reported; params' lumped block of a chain (text, or into json when it is
 * not NULL); cycle statistics of every case (p->nodes nodes); the CSV time
 * history. */
int cli_lumped_chain(const cli_common *c, const ss_config *cfg, size_t i, ss_chain **chain);
void cli_lumped_params(const ss_chain *chain, struct cJSON *json);
int cli_lumped_cycles(ss_config *cfg, const ss_params *p, double duration, double settle, ss_chain_cycle *cycles);
void cli_lumped_cycles_print(const ss_params *p, const ss_chain_cycle *cy, double duration, double settle);
struct cJSON *cli_lumped_cycles_json(const ss_params *p, const ss_chain_cycle *cy, double duration, double settle);
/* Verdicts (ss_config_chain_verdict) of every case, their table and JSON;
 * the per-case JSON fields, shared by cycle and map. */
int cli_lumped_verdicts(ss_config *cfg, const ss_params *p, ss_chain_verdict *v);
void cli_lumped_verdicts_print(const ss_config *cfg, const ss_params *p, const ss_chain_verdict *v);
struct cJSON *cli_lumped_verdicts_json(const ss_config *cfg, const ss_params *p, const ss_chain_verdict *v);
void cli_lumped_verdict_fields(struct cJSON *o, const ss_chain_verdict *v);
int cli_lumped_history_write(const char *path, const ss_chain *chain, const ss_chain_options *opts);
/* The CSV time history of a string model's samples (ss_chain_sample): its
 * header line and a row writer for ss_chain_sample_fn (user: a
 * cli_chain_sink; stops past CLI_MAX_ROWS rows, setting too_many). */
typedef struct cli_chain_sink {
    FILE *fp;
    long rows;
    int too_many;
    const ss_drive *drive; /* the set point column's (ss_drive_set_point), NULL: left empty */
} cli_chain_sink;
/* The header line of a lumped or distributed string's history in the
 * units in use. */
void cli_chain_history_header(FILE *fp);
int cli_chain_history_row(void *user, const ss_chain_sample *s);

/* The distributed string (cli/distributed.c): friction case i's string on
 * a grid whose step divides sample_dt (0: the config's), errors reported;
 * its CSV history for simulate (profiles at the given times, if any, to
 * profile_path); params' block. */
struct ss_dstring;
int cli_distributed_string(const cli_common *c, const ss_config *cfg, size_t i, double sample_dt,
                           struct ss_dstring **s);
int cli_distributed_facts(const cli_common *c, const ss_config *cfg, size_t i, ss_dstring_facts *facts);
void cli_distributed_params(const ss_dstring_facts *facts, struct cJSON *json);
/* Options of a run over duration sampled every dt (a whole number of the
 * grid's steps, at least one). */
ss_dstring_options cli_distributed_options(const struct ss_dstring *s, double duration, double dt);
int cli_distributed_history_write(const char *path, const struct ss_dstring *s, double duration, double dt,
                                  const double *profile_times, size_t n_profiles, const char *profile_path);

#endif
