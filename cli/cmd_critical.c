/* `stickslip critical`: the critical friction difference mu_S - mu_K above
 * which the string sticks and slips (Sect. 4: 0.236 for the paper's case). */
#include <cjson/cJSON.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "critical_farm.h"
#include "farm.h"

static const char help[] =
    "usage: stickslip critical [OPTIONS]\n"
    "\n"
    "The critical difference between the static and kinetic friction: for mu_S - mu_K above it the\n"
    "bit sticks and slips, below it the bit settles to steady sliding. Exact criterion: the first\n"
    "trough of the bit speed after a breakaway touches zero. friction.mu_s is not used.\n"
    "JSON: {delta_mu, mu_s, delta_torque_Nm, static_torque_Nm, stick_slip_possible, damping_model};\n"
    "delta_mu and mu_s are null when the friction is given as torques, and every value is null when\n"
    "stick-slip cannot occur (damping ratio >= 1). With --units field on the command line the torques\n"
    "are delta_torque_kft_lbf and static_torque_kft_lbf; the text follows --units or output.units.\n"
    "With string.model = lumped there is no closed form: the static friction is scanned from the\n"
    "kinetic one to three times it (41 points), each point judged by its verdict from rest\n"
    "(stickslip cycle; with run.duration/run.settle set, a run measured over that window), and the\n"
    "boundary refined by bisection; the output is that of --param.\n"
    "\n"
    "With --param KEY: the values of any numeric key (friction.mu_s, drive.rpm, bit.wob,\n"
    "damping.ratio, section.2.length, ...) at which stick-slip appears or disappears, all else\n"
    "fixed, found on a grid over the range and refined to adjacent doubles. JSON: {param, value,\n"
    "stick_slip_above}, a list of them when there are several, or value null with stick_slip\n"
    "(true/false throughout the range) when there is none. On the lumped string no boundary is\n"
    "placed across a grid point whose verdict is undecided or irregular: JSON lists each as {param,\n"
    "value, verdict}, the text one line per run of consecutive such points (\"undecided from A to B\n"
    "(N points)\"). The values of KEY are the key's own, in its SI unit (stickslip keys), in\n"
    "every unit system.\n"
    "\n"
    "options:\n"
    "  --param KEY           find the boundary in KEY instead of mu_S - mu_K\n"
    "  --range LO:HI         range of KEY (default: its value /1000 to *1000, geometric; the lumped\n"
    "                        string: /10 to *10)\n"
    "  --points N            grid points over the range (default 601; the lumped string 41)\n"
    "  --case N              friction case for keys other than mu_s/static_torque (default 1)\n"
    "%s";

int cli_critical_compute(const ss_params *p, const ss_damping_model *model, double *delta_torque)
{
    ss_system sys = ss_params_system(p, 0);
    sys.model = model;
    ss_error err;
    if (ss_critical_torque_difference(&sys, delta_torque, &err))
        return cli_fail(CLI_EXIT_INPUT, "critical: %s", err.message);
    return 0;
}

/* "LO:HI" as two numbers. */
static int parse_range(const char *text, double *lo, double *hi)
{
    char buf[128];
    const char *colon = strchr(text, ':');
    ss_error err;
    if (!colon || strlen(text) >= sizeof buf)
        return cli_fail(CLI_EXIT_INPUT, "--range '%.40s': expected LO:HI", text);
    snprintf(buf, sizeof buf, "%.*s", (int)(colon - text), text);
    if (ss_number_parse(buf, lo, &err) || ss_number_parse(colon + 1, hi, &err))
        return cli_fail(CLI_EXIT_INPUT, "--range '%.40s': %s; expected LO:HI", text, err.message);
    if (!(*lo < *hi))
        return cli_fail(CLI_EXIT_INPUT, "--range '%.40s': LO must be below HI", text);
    return 0;
}

/* The lumped string's default scan: LUMPED_POINTS geometric points from
 * the key's value / LUMPED_FACTOR to * LUMPED_FACTOR. */
#define LUMPED_POINTS 41
#define LUMPED_FACTOR 10.0

static int critical_param(const cli_common *c, const char *key, const char *range, double points, double case_no)
{
    const ss_setting *s = ss_setting_find(key);
    if (!s || (s->kind != SS_VALUE_NUMBER && s->kind != SS_VALUE_LIST) || strcmp(s->section, "start") == 0)
        return cli_fail(CLI_EXIT_INPUT, "--param '%.60s': must be a numeric key of the model (see stickslip keys)",
                        key);
    if (!isnan(points) && !(points >= 2 && points <= 1e6 && points == floor(points)))
        return cli_fail(CLI_EXIT_INPUT, "--points %g: must be a whole number from 2 to 1e6", points);
    ss_config *cfg = NULL;
    int st = cli_load_config(c, &cfg);
    ss_params p;
    if (!st)
        st = cli_resolve(c, cfg, &p); /* the base configuration must be valid */
    /* Each point of a string model is a run from rest (its verdict within
     * run.max_duration, or a window when run.duration/run.settle are set):
     * fewer points over a narrower default range. */
    int lumped = !st && p.string_model != SS_STRING_PENDULUM;
    if (isnan(points))
        points = lumped ? LUMPED_POINTS : 601;
    double decades = lumped ? LUMPED_FACTOR : 1000.0;
    if (!st && !(case_no >= 1 && case_no <= (double)p.n_cases && case_no == floor(case_no)))
        st = cli_fail(CLI_EXIT_INPUT, "--case %g: must be a whole number from 1 to %zu", case_no, p.n_cases);
    ss_param_scan scan = {0.0, 0.0, (int)points, 0, (size_t)case_no - 1, NULL, NULL};
    double v0 = 0.0;
    if (!st && range) {
        st = parse_range(range, &scan.lo, &scan.hi);
        scan.log_spacing = scan.lo > 0.0;
    } else if (!st) {
        if (!ss_config_number(cfg, key, &v0))
            st = cli_fail(CLI_EXIT_INPUT, "--param %s: the key has no value in this configuration; give --range LO:HI",
                          key);
        else if (v0 > 0.0) {
            scan.lo = v0 / decades;
            scan.hi = v0 * decades;
            scan.log_spacing = 1;
        } else {
            scan.lo = 0.0;
            scan.hi = 1.0;
        }
    }
    /* each grid point gives at most one entry (a boundary below it, or its own verdict) */
    ss_param_boundary *found = st ? NULL : malloc((size_t)scan.points * sizeof *found);
    int n = 0, at_lo = -1;
    ss_error err;
    if (!st && !found)
        st = cli_fail(CLI_EXIT_IO, "critical: out of memory");
    if (!st && cli_param_boundaries(cfg, key, &scan, lumped, found, &n, &at_lo, &err))
        st = cli_fail(err.status == SS_ERR_INPUT ? CLI_EXIT_INPUT : CLI_EXIT_IO, "critical: %s", err.message);
    int windowed = !st && ss_config_chain_windowed(cfg);
    ss_config_free(&cfg);
    if (st || cli_farm_rank() != 0) {
        free(found);
        return st; /* a worker rank prints nothing */
    }
    int boundaries = 0;
    for (int i = 0; i < n; i++)
        boundaries += found[i].kind == 0;
    if (c->json) {
        cJSON *root = n > 1 ? cJSON_CreateArray() : NULL;
        for (int i = 0; i < n || (n == 0 && i == 0); i++) {
            cJSON *o = cJSON_CreateObject();
            cJSON_AddStringToObject(o, "param", key);
            if (n == 0) {
                cJSON_AddNullToObject(o, "value");
                cJSON_AddNullToObject(o, "stick_slip_above");
                cJSON_AddBoolToObject(o, "stick_slip", at_lo == 1);
            } else if (found[i].kind) {
                cli_json_number(o, "value", found[i].value);
                cJSON_AddStringToObject(o, "verdict",
                                        found[i].kind == SS_STICKS_UNDECIDED ? "undecided" : "irregular");
            } else {
                cli_json_number(o, "value", found[i].value);
                cJSON_AddBoolToObject(o, "stick_slip_above", found[i].stick_slip_above);
            }
            if (!root)
                root = o;
            else
                cJSON_AddItemToArray(root, o);
        }
        free(found);
        return cli_json_print(root);
    }
    /* what each point is: the damping model's exact criterion or cycle, or the distributed string's run */
    char model[96];
    if (p.string_model == SS_STRING_DISTRIBUTED)
        snprintf(model, sizeof model, "distributed string, each point %s",
                 windowed ? "a window of run.duration after run.settle" : "a verdict from rest");
    else
        snprintf(model, sizeof model, "damping model %s", p.model->name);
    if (boundaries == 0 && at_lo < 0)
        printf("%s: no boundary between %.6g and %.6g: no point decided (%s)\n", key, scan.lo, scan.hi, model);
    else if (boundaries == 0)
        printf("%s: no boundary between %.6g and %.6g: %s%s (%s)\n", key, scan.lo, scan.hi,
               at_lo == 1 ? "stick-slip" : "no stick-slip", n ? " at every decided point" : " throughout", model);
    for (int i = 0; i < n; i++) {
        if (found[i].kind == 0) {
            printf("%s: stick-slip %s %.12g (%s)\n", key, found[i].stick_slip_above ? "above" : "below",
                   found[i].value, model);
            continue;
        }
        /* a run of consecutive grid points with the same verdict: one line */
        int last = i;
        while (last + 1 < n && found[last + 1].kind == found[i].kind && found[last + 1].point == found[last].point + 1)
            last++;
        const char *what = found[i].kind == SS_STICKS_UNDECIDED ? "undecided" : "irregular";
        const char *hint = found[i].kind == SS_STICKS_UNDECIDED
                               ? "run.max_duration ran out; raise it"
                               : "breakaways without a repeating cycle; verdict.k_max may be too small";
        if (last == i)
            printf("%s: %s at %.12g (no boundary placed across it: %s)\n", key, what, found[i].value, hint);
        else
            printf("%s: %s from %.12g to %.12g (%d points; no boundary placed across them: %s)\n", key, what,
                   found[i].value, found[last].value, last - i + 1, hint);
        i = last;
    }
    free(found);
    return cli_finish_stdout();
}

int cli_cmd_critical(int argc, char **argv)
{
    cli_common c;
    memset(&c, 0, sizeof c);
    const char *param = NULL, *range = NULL;
    double points = NAN, case_no = 1; /* NAN: the default (601; the lumped string 41) */
    const char *scan_option = NULL; /* --range, --points or --case: need --param */
    for (int i = 1; i < argc; i++) {
        int r = cli_common_option(&c, argc, argv, &i);
        if (r < 0)
            return CLI_EXIT_INPUT;
        if (r == 1)
            continue;
        int st = 0;
        if ((strcmp(argv[i], "--param") == 0 || strcmp(argv[i], "--range") == 0) && i + 1 >= argc)
            return cli_fail(CLI_EXIT_INPUT, "option %s needs a value", argv[i]);
        if (strcmp(argv[i], "--range") == 0 || strcmp(argv[i], "--points") == 0 || strcmp(argv[i], "--case") == 0)
            scan_option = argv[i];
        if (strcmp(argv[i], "--param") == 0)
            param = argv[++i];
        else if (strcmp(argv[i], "--range") == 0)
            range = argv[++i];
        else if (strcmp(argv[i], "--points") == 0)
            st = cli_number_option(argc, argv, &i, &points);
        else if (strcmp(argv[i], "--case") == 0)
            st = cli_number_option(argc, argv, &i, &case_no);
        else
            return cli_fail(CLI_EXIT_INPUT, "critical: unknown option '%.40s' (see stickslip critical --help)",
                            argv[i]);
        if (st)
            return st;
    }
    if (c.help) {
        return cli_print_help(help, cli_common_help);
    }
    if (c.output)
        return cli_fail(CLI_EXIT_INPUT, "critical: -o is not an option of critical");
    if (param)
        return critical_param(&c, param, range, points, case_no);
    if (scan_option)
        return cli_fail(CLI_EXIT_INPUT, "%s needs --param KEY", scan_option);
    ss_params p;
    double dt;
    int st = cli_load_params(&c, &p);
    if (!st && p.string_model == SS_STRING_DISTRIBUTED)
        st = cli_fail(CLI_EXIT_INPUT, "critical: the distributed string has no closed-form criterion; give --param KEY "
                      "(e.g. contact.mu_s or drive.rpm), each point a window of run.duration");
    if (!st && p.string_model == SS_STRING_LUMPED) {
        /* No closed-form criterion: scan the static friction from the
         * kinetic one up, each point a run (run.duration, run.settle). */
        char span[96];
        if (p.friction_from_torques)
            snprintf(span, sizeof span, "%.17g:%.17g", p.kinetic_torque, p.kinetic_torque + fmax(p.kinetic_torque, 1.0) * 2.0);
        else
            snprintf(span, sizeof span, "%.17g:%.17g", p.mu_k, p.mu_k + fmax(p.mu_k, 0.5) * 2.0);
        return critical_param(&c, p.friction_from_torques ? "friction.static_torque" : "friction.mu_s", span,
                              41.0, 1.0);
    }
    if (!st)
        st = cli_critical_compute(&p, p.model, &dt);
    if (st || cli_farm_rank() != 0)
        return st; /* the closed form: rank 0 prints it */
    int possible = isfinite(dt);
    double arm = p.friction_from_torques ? NAN : p.wob * p.effective_radius;
    double dmu = dt / arm;
    if (c.json) {
        cJSON *o = cJSON_CreateObject();
        cli_json_number(o, "delta_mu", dmu);
        cli_json_number(o, "mu_s", p.mu_k + dmu);
        cli_json_quantity(o, "delta_torque", CLI_Q_TORQUE, dt);
        cli_json_quantity(o, "static_torque", CLI_Q_TORQUE, p.kinetic_torque + dt);
        cJSON_AddBoolToObject(o, "stick_slip_possible", possible);
        cJSON_AddStringToObject(o, "damping_model", p.model->name);
        return cli_json_print(o);
    }
    if (!possible && p.damping_ratio >= 1.0)
        printf("No stick-slip for any friction difference: damping ratio %.10g >= 1 (model %s).\n", p.damping_ratio,
               p.model->name);
    else if (!possible)
        printf("No stick-slip for any representable friction difference: damping ratio %.10g is so close to 1\n"
               "that the boundary lies beyond the range of doubles (model %s).\n",
               p.damping_ratio, p.model->name);
    else if (p.friction_from_torques)
        printf("Critical T_S - T_K = %.6g %s (T_S = %.6g %s), damping model %s:\n"
               "stick-slip for larger differences.\n",
               cli_units_value(cli_units_in_use(), CLI_Q_TORQUE, dt), cli_units_label(cli_units_in_use(), CLI_Q_TORQUE),
               cli_units_value(cli_units_in_use(), CLI_Q_TORQUE, p.kinetic_torque + dt),
               cli_units_label(cli_units_in_use(), CLI_Q_TORQUE), p.model->name);
    else
        printf("Critical mu_S - mu_K = %.6g (mu_S = %.6g at mu_K = %.4g), damping model %s:\n"
               "stick-slip for larger differences.\n",
               dmu, p.mu_k + dmu, p.mu_k, p.model->name);
    return cli_finish_stdout();
}
