/* `stickslip cycle`: the stick-slip characteristics of each friction case
 * (Table 1), with the published values beside them for the paper's case. */
#include <cjson/cJSON.h>
#include <math.h>
#include <string.h>

#include "cli.h"

static const char help[] =
    "usage: stickslip cycle [OPTIONS]\n"
    "\n"
    "For each friction case (each value of friction.mu_s): stick-slip or not, slip time, stick time,\n"
    "period, peak bit speed, range of the relative angle and of the drive torque over the cycle,\n"
    "and the steady-sliding twist when there is no stick-slip (the ranges then cover the transient\n"
    "from the breakaway). The motion starts at the stick->slip threshold (Sect. 2.4).\n"
    "JSON: {\"cases\": [{mu_s, mu_k, static_torque_Nm, kinetic_torque_Nm, stick_slip, slip_time_s,\n"
    "stick_time_s, period_s, peak_bit_speed_rad_s, theta_rel_min_rad, theta_rel_max_rad,\n"
    "drive_torque_min_Nm, drive_torque_max_Nm, steady_twist_rad}], damping_model}; timings are\n"
    "null when there is no stick-slip.\n"
    "\n"
    "With string.model = lumped (--model lumped): each case runs from rest until its verdict is\n"
    "proven (docs/lumped.md, Verdicts): stick-slip (the state at breakaways repeats every k\n"
    "breakaways; period and statistics over exactly that cycle), sliding (the bit provably never\n"
    "sticks again), stuck (it provably never breaks away), irregular (breakaways kept coming, no\n"
    "cycle of up to verdict.k_max), or undecided (run.max_duration, 5000 s, ran out). JSON: {model,\n"
    "nodes, measure: \"verdict\", max_duration_s, tolerance, k_max, cases: [{mu_s, mu_k,\n"
    "static_torque_Nm, kinetic_torque_Nm, method, exact_until_s, verdict, stick_slip (null when\n"
    "undecided), stuck, cycle_breakaways, verdict_time_s, cycle_tolerance, contraction,\n"
    "window_start_s, breakaways, period_s, period_spread_s, stick_fraction, bit_speed_min_rad_s,\n"
    "bit_speed_max_rad_s, bit_speed_mean_rad_s, surface_torque_min_Nm, surface_torque_max_Nm,\n"
    "surface_torque_mean_Nm, ssi_speed, ssi_torque}]}.\n"
    "With --duration/--settle (or run.duration/run.settle) each case is instead measured over that\n"
    "fixed window, as before, and says so (measure: \"window\"): stick-slip, period, stick fraction,\n"
    "bit speed and surface torque ranges and means, and the severity indices SSI speed =\n"
    "(max - min)/(2 mean) of the bit speed and SSI torque = (max - min)/mean of the surface torque.\n"
    "JSON: {model, nodes, duration_s, settle_s, measure, cases: [{mu_s, mu_k, static_torque_Nm,\n"
    "kinetic_torque_Nm, method,\n"
    "exact_until_s, stick_slip, stuck, breakaways, period_s, period_spread_s, stick_fraction,\n"
    "bit_speed_min_rad_s, bit_speed_max_rad_s, bit_speed_mean_rad_s, surface_torque_min_Nm,\n"
    "surface_torque_max_Nm, surface_torque_mean_Nm, ssi_speed, ssi_torque}]}. method is the path\n"
    "that ended the run; exact_until_s, when not null, is when the exact path handed over to cvode\n"
    "(its rounding could not resolve the bit's speed any more).\n"
    "With --units field on the command line the keys in rad_s and Nm change suffix to rpm and kft_lbf\n"
    "(peak_bit_speed_rpm, drive_torque_min_kft_lbf, surface_torque_max_kft_lbf) and their values are\n"
    "converted; the text follows --units or output.units (SI: speeds in rad/s with rpm beside).\n"
    "With string.model = distributed (--model distributed) each case gets its verdict the same way\n"
    "(docs/distributed.md, Verdicts): the string sticks while any part with friction is stuck (a\n"
    "cell in contact, the bit on bottom) and breaks away when the last one moves; a cycle repeats\n"
    "within the tolerance or the grid's resolution (cycle_tolerance says which), sliding by an\n"
    "energy certificate; never stuck. The same JSON with model \"distributed\", without nodes,\n"
    "method and exact_until_s; --duration/--settle measure a window as for the lumped string.\n"
    "\n"
    "options:\n"
    "  --duration S          lumped and distributed strings: measure a fixed window (lumped: instead\n"
    "                        of a verdict): length of\n"
    "                        each run (default run.duration, 60 s)\n"
    "  --settle S            lumped and distributed strings: fixed window: time left out before\n"
    "                        measuring (default\n"
    "                        run.settle, 30 s, or half of a shorter --duration)\n"
    "%s";

/* Table 1 of the paper: slip, stick, period for mu_S = 0.85, 0.80, 0.75. */
static const double table1[3][3] = {{2.69, 1.82, 4.51}, {2.81, 1.51, 4.32}, {3.04, 1.1, 4.14}};

int cli_cycles_compute(const ss_params *p, ss_cycle *cycles)
{
    for (size_t i = 0; i < p->n_cases; i++) {
        ss_system sys = ss_params_system(p, i);
        ss_error err;
        if (ss_cycle_analyse(&sys, 0, &cycles[i], &err)) {
            char label[64];
            cli_case_label(p, i, label, sizeof label);
            return cli_fail(CLI_EXIT_INPUT, "case %zu (%s): %s", i + 1, label, err.message);
        }
    }
    return 0;
}

/* A right-aligned table cell: the value, or "-" when there is none. */
static void cell(double v, int width, int decimals)
{
    if (isfinite(v) && fabs(v) < 1e6)
        printf(" %*.*f", width, decimals, v);
    else if (isfinite(v))
        printf(" %*.3g", width, v);
    else
        printf(" %*s", width, "-");
}

void cli_cycles_print(const ss_params *p, const ss_cycle *cy, int paper)
{
    const cli_units *u = cli_units_in_use();
    double to_rpm = 60.0 / (2.0 * 3.14159265358979323846);
    char torque[40];
    snprintf(torque, sizeof torque, "range [%s]", cli_units_label(u, CLI_Q_TORQUE));
    /* T_S's header: "T_S [N m]", or on two lines "T_S" over "[kft.lbf]" */
    const char *ts = !p->friction_from_torques ? "mu_S" : u->field ? "T_S" : "T_S [N m]";
    const char *ts_unit = p->friction_from_torques && u->field ? "[kft.lbf]" : "";
    printf("Stick-slip cycle per friction case (Table 1), damping model %s\n", p->model->name);
    /* the peak bit speed: in SI in rad/s with rpm beside, in field units in rpm */
    static const char row[] = "  %-4s %10s  %-10s %8s %9s %10s  %14s  %s\n";
    printf(row, "case", ts, "stick-slip", "slip [s]", "stick [s]", "period [s]",
           "peak bit speed", "drive torque");
    printf(row, "", ts_unit, "", "", "", "", u->field ? "[rpm]" : "[rad/s]  [rpm]", torque);
    for (size_t i = 0; i < p->n_cases; i++) {
        char label[32];
        if (p->friction_from_torques)
            snprintf(label, sizeof label, "%.6g", cli_units_value(u, CLI_Q_TORQUE, p->static_torque[i]));
        else
            snprintf(label, sizeof label, "%.4g", p->mu_s[i]);
        printf("  %-4zu %10s  %-10s", i + 1, label, cy[i].stick_slip ? "yes" : "no");
        cell(cy[i].slip_time, 8, 3);
        cell(cy[i].stick_time, 9, 3);
        cell(cy[i].period, 10, 3);
        if (u->field)
            printf("  %14.4g", cy[i].peak_bit_speed * to_rpm);
        else
            printf("  %7.4g %6.4g", cy[i].peak_bit_speed, cy[i].peak_bit_speed * to_rpm);
        printf("  %.5g .. %.5g", cli_units_value(u, CLI_Q_TORQUE, cy[i].torque_min),
               cli_units_value(u, CLI_Q_TORQUE, cy[i].torque_max));
        if (!cy[i].stick_slip)
            printf(", steady twist %.4g rad", cy[i].steady_twist + 0.0); /* no "-0" */
        printf("\n");
        if (paper) {
            /* Table 1's times: seconds in every unit system */
            printf("       %10s  %-10s", "Table 1", i < 3 ? "yes" : "no");
            cell(i < 3 ? table1[i][0] : NAN, 8, 2);
            cell(i < 3 ? table1[i][1] : NAN, 9, 2);
            cell(i < 3 ? table1[i][2] : NAN, 10, 2);
            printf("\n");
        }
    }
}

cJSON *cli_cycles_json(const ss_params *p, const ss_cycle *cy)
{
    cJSON *root = cJSON_CreateObject();
    cJSON *cases = cJSON_AddArrayToObject(root, "cases");
    for (size_t i = 0; i < p->n_cases; i++) {
        cJSON *o = cJSON_CreateObject();
        cli_json_number(o, "mu_s", p->mu_s[i]);
        cli_json_number(o, "mu_k", p->mu_k);
        cli_json_quantity(o, "static_torque", CLI_Q_TORQUE, p->static_torque[i]);
        cli_json_quantity(o, "kinetic_torque", CLI_Q_TORQUE, p->kinetic_torque);
        cJSON_AddBoolToObject(o, "stick_slip", cy[i].stick_slip);
        cli_json_number(o, "slip_time_s", cy[i].slip_time);
        cli_json_number(o, "stick_time_s", cy[i].stick_time);
        cli_json_number(o, "period_s", cy[i].period);
        cli_json_quantity(o, "peak_bit_speed", CLI_Q_SPEED, cy[i].peak_bit_speed);
        cli_json_number(o, "theta_rel_min_rad", cy[i].theta_min);
        cli_json_number(o, "theta_rel_max_rad", cy[i].theta_max);
        cli_json_quantity(o, "drive_torque_min", CLI_Q_TORQUE, cy[i].torque_min);
        cli_json_quantity(o, "drive_torque_max", CLI_Q_TORQUE, cy[i].torque_max);
        cli_json_number(o, "steady_twist_rad", cy[i].steady_twist);
        cJSON_AddItemToArray(cases, o);
    }
    cJSON_AddStringToObject(root, "damping_model", p->model->name);
    return root;
}

/* --duration and --settle (NAN when not given) over run.duration and
 * run.settle; a --duration shorter than run.settle is measured on its
 * second half. */
static int lumped_window(const ss_config *cfg, double *duration, double *settle)
{
    double d = 60.0, s = 30.0;
    ss_config_number(cfg, "run.duration", &d);
    ss_config_number(cfg, "run.settle", &s);
    if (isnan(*settle) && !isnan(*duration) && s >= *duration)
        *settle = 0.5 * *duration;
    if (isnan(*duration))
        *duration = d;
    if (isnan(*settle))
        *settle = s;
    if (!(*duration > 0.0 && *duration <= 1e7))
        return cli_fail(CLI_EXIT_INPUT, "--duration %g: must be > 0 and at most 1e7 (s)", *duration);
    if (!(*settle >= 0.0 && *settle < *duration))
        return cli_fail(CLI_EXIT_INPUT, "--settle %g: must be >= 0 and below the run's duration %g (s)", *settle,
                        *duration);
    return 0;
}

static int lumped_cycle(const cli_common *c, double duration, double settle)
{
    ss_config *cfg = NULL;
    ss_params p;
    int st = cli_load_config(c, &cfg);
    if (!st)
        st = cli_resolve(c, cfg, &p);
    if (!st && isnan(duration) && isnan(settle) && !ss_config_chain_windowed(cfg)) {
        static ss_chain_verdict verdicts[SS_MAX_CASES];
        st = cli_lumped_verdicts(cfg, &p, verdicts);
        if (!st && c->json)
            st = cli_json_print(cli_lumped_verdicts_json(cfg, &p, verdicts));
        else if (!st) {
            cli_lumped_verdicts_print(cfg, &p, verdicts);
            st = cli_finish_stdout();
        }
        ss_config_free(&cfg);
        return st;
    }
    if (!st)
        st = lumped_window(cfg, &duration, &settle);
    static ss_chain_cycle cycles[SS_MAX_CASES];
    if (!st)
        st = cli_lumped_cycles(cfg, &p, duration, settle, cycles);
    ss_config_free(&cfg);
    if (st)
        return st;
    if (c->json)
        return cli_json_print(cli_lumped_cycles_json(&p, cycles, duration, settle));
    cli_lumped_cycles_print(&p, cycles, duration, settle);
    return cli_finish_stdout();
}

int cli_cmd_cycle(int argc, char **argv)
{
    cli_common c;
    memset(&c, 0, sizeof c);
    double duration = NAN, settle = NAN;
    for (int i = 1; i < argc; i++) {
        int r = cli_common_option(&c, argc, argv, &i);
        if (r < 0)
            return CLI_EXIT_INPUT;
        if (r == 1)
            continue;
        int st;
        if (strcmp(argv[i], "--duration") == 0)
            st = cli_number_option(argc, argv, &i, &duration);
        else if (strcmp(argv[i], "--settle") == 0)
            st = cli_number_option(argc, argv, &i, &settle);
        else
            return cli_fail(CLI_EXIT_INPUT, "cycle: unknown option '%.40s' (see stickslip cycle --help)", argv[i]);
        if (st)
            return st;
    }
    if (c.help)
        return cli_print_help(help, cli_common_help);
    if (c.output)
        return cli_fail(CLI_EXIT_INPUT, "cycle: -o is not an option of cycle");
    ss_params p;
    ss_cycle cycles[SS_MAX_CASES];
    int st = cli_load_params(&c, &p);
    if (!st && p.string_model != SS_STRING_PENDULUM)
        return lumped_cycle(&c, duration, settle);
    if (!st && (!isnan(duration) || !isnan(settle)))
        return cli_fail(CLI_EXIT_INPUT, "cycle: %s is for the lumped string (string.model = lumped); the pendulum's "
                        "cycle is exact from the breakaway", !isnan(duration) ? "--duration" : "--settle");
    if (!st)
        st = cli_cycles_compute(&p, cycles);
    if (st)
        return st;
    if (c.json)
        return cli_json_print(cli_cycles_json(&p, cycles));
    cli_cycles_print(&p, cycles, cli_is_paper_default(&c));
    return cli_finish_stdout();
}
