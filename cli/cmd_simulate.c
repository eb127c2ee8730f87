/* `stickslip simulate`: one friction case's time history as CSV. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

static const char help[] =
    "usage: stickslip simulate [OPTIONS]\n"
    "\n"
    "Time history of one friction case as CSV: columns t_s, theta_rel_rad (theta_B - phi t),\n"
    "omega_rel_rad_s, bit_speed_rad_s, drive_torque_Nm, friction_torque_Nm, phase (stick, slip,\n"
    "back-slip). Rows every --dt seconds, plus every event instant twice (end of the old phase,\n"
    "start of the new), so jumps are vertical.\n"
    "With string.model = lumped (--model lumped) the run starts at rest and the columns are t_s,\n"
    "bit_angle_rad, bit_speed_rad_s, bit_torque_Nm, friction_torque_Nm, drive_speed_rad_s,\n"
    "drive_torque_Nm (motor), surface_torque_Nm (top element), twist_rad, phase.\n"
    "With string.model = distributed (--model distributed) the same columns as the lumped string,\n"
    "from rest, on the wave grid (its step shortened to divide --dt; a --dt below the step of\n"
    "string.cell_length samples every step; surface_torque_Nm is the pipe's just below the\n"
    "drive), and --profile writes depth profiles.\n"
    "With --units field (or output.units = field) speeds are in rpm, torques in kft.lbf and depths\n"
    "in ft, the suffixes saying so (bit_speed_rpm, surface_torque_kft_lbf, md_ft).\n"
    "\n"
    "options:\n"
    "  --duration S          length of the run in seconds (default 20; with --cycles: until they end)\n"
    "  --dt S                sampling step in seconds (default 0.001)\n"
    "  --cycles N            stop after N breakaway-to-breakaway cycles\n"
    "  --start KIND          paper: t = 0 at the stick->slip threshold (default); rest: string\n"
    "                        untwisted, bit at rest; state: start.theta_rel and start.bit_speed\n"
    "  --case N              which friction.mu_s value to run (1 = first, default)\n"
    "  -o FILE               output file (default -: standard output)\n"
    "  --profile T1,T2,...   distributed string: depth profiles at these times (s), to\n"
    "                        --profile-output FILE: t_s, md_m, torque_Nm (just above the node),\n"
    "                        speed_rad_s, stuck (1 or 0), one row per node\n"
    "%s";

static int parse_start(const char *text, const ss_params *p, ss_start *start)
{
    memset(start, 0, sizeof *start);
    if (strcmp(text, "paper") == 0) {
        start->kind = SS_START_PAPER;
    } else if (strcmp(text, "rest") == 0) {
        start->kind = SS_START_REST;
    } else if (strcmp(text, "state") == 0) {
        start->kind = SS_START_STATE;
        if (isnan(p->start_theta_rel))
            return cli_fail(CLI_EXIT_INPUT, "--start state needs start.theta_rel (rad)");
        if (isnan(p->start_bit_speed))
            return cli_fail(CLI_EXIT_INPUT, "--start state needs start.bit_speed (rad/s)");
        start->theta_rel = p->start_theta_rel;
        start->bit_speed = p->start_bit_speed;
    } else {
        return cli_fail(CLI_EXIT_INPUT, "--start '%.40s': must be paper, rest or state", text);
    }
    return 0;
}

#define MAX_PROFILES 1000

/* The distributed string's history (cli/distributed.c): from rest. */
static int distributed(const cli_common *c, const ss_config *cfg, double duration, double dt, double cycles,
                       double case_no, const char *start_text, const char *profile_text, const char *profile_path)
{
    if (cycles > 0.0)
        return cli_fail(CLI_EXIT_INPUT, "--cycles: the distributed string runs for --duration");
    if (strcmp(start_text, "rest") != 0 && strcmp(start_text, "paper") != 0)
        return cli_fail(CLI_EXIT_INPUT, "--start %.40s: the distributed string starts at rest (--start rest)",
                        start_text);
    if (isinf(duration))
        duration = 20.0;
    static double times[MAX_PROFILES];
    size_t n_profiles = 0;
    int st = 0;
    if (profile_text) {
        if ((st = cli_parse_times("--profile", profile_text, times, MAX_PROFILES, &n_profiles)))
            return st;
        if (!profile_path)
            return cli_fail(CLI_EXIT_INPUT, "--profile needs --profile-output FILE for the profiles");
        if (times[n_profiles - 1] > duration)
            return cli_fail(CLI_EXIT_INPUT, "--profile %g s is after the end of the run (--duration %g)",
                            times[n_profiles - 1], duration);
    } else if (profile_path) {
        return cli_fail(CLI_EXIT_INPUT, "--profile-output is given without --profile T1,T2,...");
    }
    ss_dstring *s = NULL;
    st = cli_distributed_string(c, cfg, (size_t)case_no - 1, dt, &s);
    double every = !st ? (double)cli_distributed_options(s, duration, dt).sample_every * s->step : dt; /* on the grid */
    if (!st && floor(duration / every) + 1.0 > CLI_MAX_ROWS)
        st = cli_fail(CLI_EXIT_INPUT, "--duration %g with samples every %g s would write %.3g rows (more than %.0e)",
                      duration, every, floor(duration / every) + 1.0, CLI_MAX_ROWS);
    if (!st)
        st = cli_distributed_history_write(c->output ? c->output : "-", s, duration, dt, times, n_profiles,
                                           profile_path);
    ss_dstring_free(&s);
    return st;
}

/* The lumped string's history (cli/lumped.c): from rest, for --duration. */
static int lumped(const cli_common *c, const ss_config *cfg, double duration, double dt, double cycles,
                  double case_no, const char *start_text, int pendulum)
{
    /* the pendulum under a law with memory runs as its one-element chain
     * (ss_params.pendulum_chain): it says so */
    const char *what = pendulum ? "the pendulum under friction.law = lugre (its one-element lumped string)"
                                : "the lumped string";
    if (cycles > 0.0)
        return cli_fail(CLI_EXIT_INPUT, "--cycles: %s runs for --duration (it has no exact cycle)", what);
    if (strcmp(start_text, "rest") != 0 && strcmp(start_text, "paper") != 0)
        return cli_fail(CLI_EXIT_INPUT, "--start %.40s: %s starts at rest (--start rest)", start_text, what);
    if (isinf(duration))
        duration = 20.0;
    if (floor(duration / dt) + 1.0 > CLI_MAX_ROWS)
        return cli_fail(CLI_EXIT_INPUT, "--duration %g with --dt %g would write %.3g rows (more than %.0e)", duration,
                        dt, floor(duration / dt) + 1.0, CLI_MAX_ROWS);
    ss_chain_options o;
    ss_error err;
    if (ss_config_solver(cfg, duration, dt, &o, &err))
        return cli_fail(CLI_EXIT_INPUT, "%s", err.message);
    ss_chain *ch = NULL;
    int st = cli_lumped_chain(c, cfg, (size_t)case_no - 1, &ch);
    if (!st)
        st = cli_lumped_history_write(c->output ? c->output : "-", ch, &o);
    ss_chain_free(&ch);
    return st;
}

int cli_cmd_simulate(int argc, char **argv)
{
    cli_common c;
    memset(&c, 0, sizeof c);
    double duration = NAN, dt = 1e-3, cycles = 0.0, case_no = 1.0;
    const char *start_text = "paper", *profile_text = NULL, *profile_path = NULL;
    for (int i = 1; i < argc; i++) {
        int r = cli_common_option(&c, argc, argv, &i);
        if (r < 0)
            return CLI_EXIT_INPUT;
        if (r == 1)
            continue;
        const char *a = argv[i];
        int st = 0;
        if (strcmp(a, "--duration") == 0)
            st = cli_number_option(argc, argv, &i, &duration);
        else if (strcmp(a, "--dt") == 0)
            st = cli_number_option(argc, argv, &i, &dt);
        else if (strcmp(a, "--cycles") == 0)
            st = cli_number_option(argc, argv, &i, &cycles);
        else if (strcmp(a, "--case") == 0)
            st = cli_number_option(argc, argv, &i, &case_no);
        else if (strcmp(a, "--start") == 0) {
            if (i + 1 >= argc)
                return cli_fail(CLI_EXIT_INPUT, "option --start needs a value: paper, rest or state");
            start_text = argv[++i];
        } else if (strcmp(a, "--profile") == 0 || strcmp(a, "--profile-output") == 0) {
            if (i + 1 >= argc)
                return cli_fail(CLI_EXIT_INPUT, "option %s needs a value", a);
            *(strcmp(a, "--profile") == 0 ? &profile_text : &profile_path) = argv[++i];
        } else
            return cli_fail(CLI_EXIT_INPUT, "simulate: unknown option '%.40s' (see stickslip simulate --help)", a);
        if (st)
            return st;
    }
    if (c.help) {
        return cli_print_help(help, cli_config_help);
    }
    if (c.json)
        return cli_fail(CLI_EXIT_INPUT, "simulate: --json is not an option of simulate (it writes CSV)");
    if (!(cycles >= 0.0 && cycles <= 1e12 && cycles == floor(cycles)))
        return cli_fail(CLI_EXIT_INPUT, "--cycles %g: must be a whole number >= 0", cycles);
    if (isnan(duration))
        duration = cycles > 0.0 ? INFINITY : 20.0;
    if (!(duration > 0.0))
        return cli_fail(CLI_EXIT_INPUT, "--duration %g: must be > 0 (s)", duration);
    if (!(dt > 0.0))
        return cli_fail(CLI_EXIT_INPUT, "--dt %g: must be > 0 (s)", dt);
    if (dt > duration)
        return cli_fail(CLI_EXIT_INPUT, "--dt %g is larger than --duration %g", dt, duration);
    ss_params p;
    ss_config *cfg = NULL;
    int st = cli_load_config(&c, &cfg);
    if (!st)
        st = cli_resolve(&c, cfg, &p);
    if (!st && !(case_no >= 1.0 && case_no <= (double)p.n_cases && case_no == floor(case_no)))
        st = cli_fail(CLI_EXIT_INPUT, "--case %g: must be a whole number from 1 to %zu (friction cases)", case_no,
                      p.n_cases);
    if (!st && p.string_model != SS_STRING_DISTRIBUTED && (profile_text || profile_path))
        st = cli_fail(CLI_EXIT_INPUT, "--profile: depth profiles are the distributed string's (--model distributed)");
    if (!st && p.string_model == SS_STRING_DISTRIBUTED)
        st = distributed(&c, cfg, duration, dt, cycles, case_no, start_text, profile_text, profile_path);
    else if (!st && p.string_model == SS_STRING_LUMPED)
        st = lumped(&c, cfg, duration, dt, cycles, case_no, start_text, p.pendulum_chain);
    else if (!st)
        st = -1;
    ss_config_free(&cfg);
    if (st >= 0)
        return st;
    ss_run_options opts;
    memset(&opts, 0, sizeof opts);
    if ((st = parse_start(start_text, &p, &opts.start)))
        return st;
    opts.duration = duration;
    opts.dt = dt;
    opts.cycles = (long)cycles;
    double rows = cli_history_grid_rows(&opts);
    if (rows > CLI_MAX_ROWS)
        return cli_fail(CLI_EXIT_INPUT, "--duration %g with --dt %g would write %.3g rows (more than %.0e)", duration,
                        dt, rows, CLI_MAX_ROWS);
    ss_system sys = ss_params_system(&p, (size_t)case_no - 1);
    if (opts.cycles > 0 && isinf(duration)) {
        /* A run bounded by cycles alone: the limit cycle says how long. */
        ss_cycle cy;
        ss_error err;
        if (ss_cycle_analyse(&sys, 0, &cy, &err))
            return cli_fail(CLI_EXIT_INPUT, "simulate: %s", err.message);
        if (!cy.stick_slip)
            return cli_fail(CLI_EXIT_INPUT,
                            "--cycles %g: case %g never sticks (it settles to steady sliding), so its cycles never "
                            "end; give --duration",
                            cycles, case_no);
        double estimate = cycles * (cy.period / dt + 2.0 * cy.phases);
        if (estimate > CLI_MAX_ROWS)
            return cli_fail(CLI_EXIT_INPUT, "--cycles %g of %.4g s with --dt %g would write about %.3g rows (more than %.0e)",
                            cycles, cy.period, dt, estimate, CLI_MAX_ROWS);
    }
    return cli_history_write(c.output ? c.output : "-", &sys, &opts);
}
