/* `stickslip critical`: the critical friction difference mu_S - mu_K above
 * which the string sticks and slips (Sect. 4: 0.236 for the paper's case). */
#include <cjson/cJSON.h>
#include <math.h>
#include <string.h>

#include "cli.h"

static const char help[] =
    "usage: stickslip critical [OPTIONS]\n"
    "\n"
    "The critical difference between the static and kinetic friction: for mu_S - mu_K above it the\n"
    "bit sticks and slips, below it the bit settles to steady sliding. Exact criterion: the first\n"
    "trough of the bit speed after a breakaway touches zero. friction.mu_s is not used.\n"
    "JSON: {delta_mu, mu_s, delta_torque_Nm, static_torque_Nm, stick_slip_possible, damping_model};\n"
    "delta_mu and mu_s are null when the friction is given as torques, and every value is null when\n"
    "stick-slip cannot occur (damping ratio >= 1).\n"
    "\n"
    "options:\n%s";

int cli_critical_compute(const ss_params *p, const ss_damping_model *model, double *delta_torque)
{
    ss_system sys = ss_params_system(p, 0);
    sys.model = model;
    ss_error err;
    if (ss_critical_torque_difference(&sys, delta_torque, &err))
        return cli_fail(CLI_EXIT_INPUT, "critical: %s", err.message);
    return 0;
}

int cli_cmd_critical(int argc, char **argv)
{
    cli_common c;
    memset(&c, 0, sizeof c);
    for (int i = 1; i < argc; i++) {
        int r = cli_common_option(&c, argc, argv, &i);
        if (r < 0)
            return CLI_EXIT_INPUT;
        if (r == 0)
            return cli_fail(CLI_EXIT_INPUT, "critical: unknown option '%.40s' (see stickslip critical --help)",
                            argv[i]);
    }
    if (c.help) {
        return cli_print_help(help, cli_common_help);
    }
    if (c.output)
        return cli_fail(CLI_EXIT_INPUT, "critical: -o is not an option of critical");
    ss_params p;
    double dt;
    int st = cli_load_params(&c, &p);
    if (!st)
        st = cli_critical_compute(&p, p.model, &dt);
    if (st)
        return st;
    int possible = isfinite(dt);
    double arm = p.friction_from_torques ? NAN : p.wob * p.effective_radius;
    double dmu = dt / arm;
    if (c.json) {
        cJSON *o = cJSON_CreateObject();
        cli_json_number(o, "delta_mu", dmu);
        cli_json_number(o, "mu_s", p.mu_k + dmu);
        cli_json_number(o, "delta_torque_Nm", dt);
        cli_json_number(o, "static_torque_Nm", p.kinetic_torque + dt);
        cJSON_AddBoolToObject(o, "stick_slip_possible", possible);
        cJSON_AddStringToObject(o, "damping_model", p.model->name);
        return cli_json_print(o);
    }
    if (!possible)
        printf("No stick-slip for any friction difference: damping ratio %.4g >= 1 (model %s).\n", p.damping_ratio,
               p.model->name);
    else if (p.friction_from_torques)
        printf("Critical T_S - T_K = %.6g N m (T_S = %.6g N m), damping model %s:\n"
               "stick-slip for larger differences.\n",
               dt, p.kinetic_torque + dt, p.model->name);
    else
        printf("Critical mu_S - mu_K = %.6f (mu_S = %.6f at mu_K = %.4g), damping model %s:\n"
               "stick-slip for larger differences.\n",
               dmu, p.mu_k + dmu, p.mu_k, p.model->name);
    return fflush(stdout) ? cli_fail(CLI_EXIT_IO, "cannot write to standard output") : CLI_EXIT_OK;
}
