/*
 * stickslip: the command-line program. Dispatches to the subcommands; with
 * no subcommand it runs the paper's study. Exit statuses: 0 success,
 * 1 I/O failure, 2 usage or input error.
 */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "farm.h"
#include "plot_module.h"

static const char program_help[] =
    "usage: stickslip [COMMAND] [OPTIONS]\n"
    "\n"
    "Exact torsional stick-slip of a drill string (Tang et al., Arab J Sci Eng 2015, and beyond).\n"
    "With no command, runs the paper's study: equivalent parameters, the five friction cases beside\n"
    "Table 1, the critical friction difference under each damping model, and one CSV time history\n"
    "per case in stickslip-out/ (or -o DIR).\n"
    "\n"
    "commands:\n"
    "  study      the paper's study (the default)\n"
    "  params     equivalent parameters of the string (Eqs. 1-7, 15-16)\n"
    "  cycle      stick-slip characteristics of each friction case (Table 1)\n"
    "  critical   critical friction difference mu_S - mu_K (Sect. 4)\n"
    "  simulate   time history as CSV\n"
    "  map        2-D stability map over two keys, as CSV\n"
    "  keys       the configuration keys, their units, defaults and ranges\n"
    "  plot       figures: Figs. 2-6, the rig's quantities, depth pictures or a CSV of yours\n"
    "  drive      the top drive's impedance and reflection coefficient over frequency\n"
    "  sweep      any number of keys over a grid or a list of cases, one CSV row per case\n"
    "  ensemble   the probability of stick-slip under uncertain inputs, and their sensitivities\n"
    "  fit        calibrate: config keys fitted to a measured record (least squares)\n"
    "\n"
    "study, params, cycle, critical and simulate take (simulate writes CSV, not --json):\n"
    "%s"
    "  --version             print the version and source revision\n"
    "\n"
    "'stickslip COMMAND --help' describes a command. Exit status: 0 success, 1 I/O failure,\n"
    "2 usage or input error.\n";

/* Whether command cmd (argv[0]) will draw figures: plot and study always,
 * map and drive with --image; none with --help. Those load the plotting
 * module first (plot_module.h), so that a missing module is reported before their work;
 * every other command never loads it, nor PLplot. */
static int will_draw(const char *cmd, int argc, char **argv)
{
    int image = 0;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0)
            return 0;
        if (strcmp(argv[i], "--image") == 0)
            image = 1;
    }
    return strcmp(cmd, "plot") == 0 || strcmp(cmd, "study") == 0 ||
           ((strcmp(cmd, "map") == 0 || strcmp(cmd, "drive") == 0) && image);
}

int main(int argc, char **argv)
{
    if (argc >= 2 && strcmp(argv[1], "--version") == 0) {
        printf("stickslip %s (revision %s)\n", STICKSLIP_VERSION, STICKSLIP_REVISION);
        return cli_finish_stdout();
    }
    if (argc >= 2 && (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0 ||
                      strcmp(argv[1], "help") == 0)) {
        return cli_print_help(program_help, cli_common_help);
    }
    if (argc < 2 || argv[1][0] == '-') {
        if (will_draw("study", argc, argv) && cli_plot_module_require())
            return CLI_EXIT_IO;
        return cli_flush_warnings(cli_cmd_study(argc, argv));
    }
    static const struct {
        const char *name;
        int (*run)(int, char **);
    } commands[] = {
        {"study", cli_cmd_study},       {"params", cli_cmd_params},     {"cycle", cli_cmd_cycle},
        {"critical", cli_cmd_critical}, {"simulate", cli_cmd_simulate}, {"keys", cli_cmd_keys},       {"map", cli_cmd_map},
        {"plot", cli_cmd_plot},         {"drive", cli_cmd_drive}, {"fit", cli_cmd_fit}, {"sweep", cli_cmd_sweep}, {"ensemble", cli_cmd_ensemble},
    };
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        if (strcmp(argv[1], commands[i].name) == 0) {
            /* under mpirun (several ranks): map, sweep and ensemble share
             * their cases out (cli/farm.c); any other command runs on rank 0
             * alone */
            int st = cli_farm_start();
            if (st)
                return st;
            int farmed = strcmp(argv[1], "map") == 0 || strcmp(argv[1], "sweep") == 0 ||
                         strcmp(argv[1], "ensemble") == 0;
            if (cli_farm_rank() != 0 && !farmed) {
                cli_farm_end();
                return 0;
            }
            if (will_draw(argv[1], argc - 1, argv + 1) && cli_plot_module_require())
                st = CLI_EXIT_IO;
            else
                st = cli_flush_warnings(commands[i].run(argc - 1, argv + 1));
            cli_farm_end();
            return st;
        }
    return cli_fail(CLI_EXIT_INPUT, "unknown command '%.40s': one of study, params, cycle, critical, simulate, keys, "
                                    "plot, map, drive (see stickslip --help)",
                    argv[1]);
}
