/*
 * The lumped string in the CLI (string.model = lumped, docs/lumped.md): the
 * chain of each friction case from the config, its description for
 * `params`, its limit-cycle statistics for `cycle`, and its CSV time history
 * for `simulate`.
 */
#include <cjson/cJSON.h>
#include <math.h>
#include <string.h>

#include "cli.h"
#include "output.h"
#include "stickslip/control/impedance.h"

int cli_lumped_chain(const cli_common *c, const ss_config *cfg, size_t i, ss_chain **chain)
{
    ss_error err;
    return ss_config_chain(cfg, i, chain, &err) ? cli_config_fail(c, &err) : 0;
}

static const char *drive_name(int mode)
{
    const char *name = ss_drive_mode_name(mode);
    return name ? name : "speed";
}

static const char *method_name(int method)
{
    return method == SS_METHOD_EXACT ? "exact" : method == SS_METHOD_CVODE ? "cvode" : "auto";
}

/* The first three natural frequencies with the drive held and the bit free. */
static size_t chain_frequencies(const ss_chain *ch, double w[3])
{
    size_t found = 0;
    ss_error err;
    if (ss_chain_natural_frequencies(ch, SS_END_FIXED, SS_END_FREE, w, 3, &found, &err))
        return 0;
    return found;
}

void cli_lumped_params(const ss_chain *ch, cJSON *json)
{
    double w[3] = {NAN, NAN, NAN};
    size_t nw = chain_frequencies(ch, w);
    const char *law = ss_friction_law_of(&ch->friction)->name;
    if (json) {
        cJSON *o = cJSON_AddObjectToObject(json, "lumped");
        cJSON_AddNumberToObject(o, "nodes", (double)ch->nodes);
        int measured = ch->drive.mode == SS_DRIVE_SPEED && ch->drive.profile;
        cJSON_AddStringToObject(o, "drive_mode", measured ? "measured" : drive_name(ch->drive.mode));
        if (ch->drive.profile && ch->drive.mode != SS_DRIVE_TORQUE) {
            cJSON_AddNumberToObject(o, "drive_speed_points", (double)ch->drive.profile->n);
            cli_json_number(o, "drive_speed_duration_s", ch->drive.profile->t[ch->drive.profile->n - 1]);
        }
        cli_json_number(o, "drive_inertia_kg_m2", ch->drive.mode == SS_DRIVE_SPEED ? NAN : ch->inertia[0]);
        cli_json_number(o, "drive_kp_Nms_per_rad", ss_drive_is_pi(&ch->drive) ? ch->drive.kp : NAN);
        cli_json_number(o, "drive_ki_Nm_per_rad", ss_drive_is_pi(&ch->drive) ? ch->drive.ki : NAN);
        if (ch->drive.mode == SS_DRIVE_ZTORQUE) {
            const ss_ztorque *z = &ch->drive.ztorque;
            cli_json_number(o, "ztorque_gain", z->gain);
            cli_json_number(o, "ztorque_highpass_s", z->highpass);
            cli_json_number(o, "ztorque_lowpass_s", z->lowpass);
            cli_json_number(o, "ztorque_impedance_Nms_per_rad", z->impedance);
        }
        cli_json_quantity(o, "drive_torque_limit", CLI_Q_TORQUE,
                          ch->drive.torque_limit > 0.0 ? ch->drive.torque_limit : NAN);
        cli_json_number(o, "drive_power_limit_W", ch->drive.power_limit > 0.0 ? ch->drive.power_limit : NAN);
        cli_json_quantity(o, "drive_torque", CLI_Q_TORQUE, ch->drive.mode == SS_DRIVE_TORQUE ? ch->drive.torque : NAN);
        cli_json_number(o, "bit_inertia_kg_m2", ch->inertia[ch->nodes - 1]);
        cJSON_AddStringToObject(o, "friction_law", law);
        if (ss_friction_law_of(&ch->friction) == &ss_friction_lugre) { /* SI in either unit system */
            cli_json_number(o, "lugre_stiffness_Nm_per_rad", ch->friction.bristle_stiffness);
            cli_json_number(o, "lugre_damping_Nms_per_rad", ch->friction.bristle_damping);
            cli_json_number(o, "lugre_viscous_Nms_per_rad", ch->friction.viscous);
            cli_json_number(o, "stribeck_exponent", ch->friction.stribeck_exponent);
            cli_json_quantity(o, "stick_speed", CLI_Q_SPEED, ch->friction.stick_speed);
        }
        cJSON *f = cli_json_quantity_array(o, "natural_frequencies", CLI_Q_SPEED);
        for (size_t i = 0; i < nw; i++)
            cJSON_AddItemToArray(f, cli_json_quantity_item(CLI_Q_SPEED, w[i]));
    } else {
        const cli_units *u = cli_units_in_use();
        printf("Lumped string (docs/lumped.md)\n");
        printf("  nodes                  %-10zu (%zu elements; node 0 the top drive)\n", ch->nodes, ch->nodes - 1);
        printf("  bit node inertia       %-10.5g kg m^2\n", ch->inertia[ch->nodes - 1]);
        int measured = ch->drive.mode == SS_DRIVE_SPEED && ch->drive.profile;
        printf("  top drive              %s", measured ? "measured" : drive_name(ch->drive.mode));
        if (ch->drive.profile && ch->drive.mode != SS_DRIVE_TORQUE)
            printf(", %s over %zu points, %.6g s (linear between them, the last held)",
                   measured ? "the speed" : "the set point", ch->drive.profile->n,
                   ch->drive.profile->t[ch->drive.profile->n - 1]);
        if (ch->drive.mode == SS_DRIVE_TORQUE)
            printf(", torque %.6g %s, inertia %.5g kg m^2", cli_units_value(u, CLI_Q_TORQUE, ch->drive.torque),
                   cli_units_label(u, CLI_Q_TORQUE), ch->inertia[0]);
        else if (ss_drive_is_pi(&ch->drive))
            printf(", kp %.5g N m s/rad, ki %.5g N m/rad, inertia %.5g kg m^2", ch->drive.kp, ch->drive.ki,
                   ch->inertia[0]);
        if (ch->drive.mode == SS_DRIVE_ZTORQUE)
            printf(",\n                         ZTorque k %.5g, high-pass %.5g s, low-pass %.5g s, zeta %.5g N m s/rad",
                   ch->drive.ztorque.gain, ch->drive.ztorque.highpass, ch->drive.ztorque.lowpass,
                   ch->drive.ztorque.impedance);
        if (ch->drive.torque_limit > 0.0)
            printf(", torque limit %.6g %s", cli_units_value(u, CLI_Q_TORQUE, ch->drive.torque_limit),
                   cli_units_label(u, CLI_Q_TORQUE));
        if (ch->drive.power_limit > 0.0)
            printf(", power limit %.6g kW (%.5g hp)", ch->drive.power_limit / 1e3, ch->drive.power_limit / 745.69987158227022);
        printf("\n  friction law           %s", law);
        if (ss_friction_law_of(&ch->friction)->speed_dependent)
            printf(", stribeck speed %.5g %s", cli_units_value(u, CLI_Q_SPEED, ch->friction.stribeck_speed),
                   cli_units_label(u, CLI_Q_SPEED));
        if (ss_friction_law_of(&ch->friction) == &ss_friction_lugre) /* SI: these keys have no field units */
            printf(", exponent %.5g\n  lugre                  sigma_0 %.6g N m/rad, sigma_1 %.6g N m s/rad, sigma_2 %.6g "
                   "N m s/rad, stuck below %.5g rad/s",
                   ch->friction.stribeck_exponent, ch->friction.bristle_stiffness, ch->friction.bristle_damping,
                   ch->friction.viscous, ch->friction.stick_speed);
        printf("\n  natural frequencies    ");
        for (size_t i = 0; i < nw; i++)
            printf("%s%.5g", i ? ", " : "", cli_units_value(u, CLI_Q_SPEED, w[i]));
        printf(" %s", cli_units_label(u, CLI_Q_SPEED));
        if (!u->field) /* in SI the rpm beside */
            for (size_t i = 0; i < nw; i++)
                printf("%s%.5g%s", i ? ", " : " (", w[i] * 60.0 / (2.0 * 3.14159265358979323846), i + 1 < nw ? "" : " rpm)");
        printf(" (drive held, bit free)\n");
    }
}

int cli_lumped_cycles(ss_config *cfg, const ss_params *p, double duration, double settle, ss_chain_cycle *cycles)
{
    ss_error err;
    if (ss_config_set_number(cfg, "run.duration", duration, &err) || ss_config_set_number(cfg, "run.settle", settle, &err))
        return cli_fail(CLI_EXIT_INPUT, "%s", err.message);
    for (size_t i = 0; i < p->n_cases; i++) {
        int st = p->string_model == SS_STRING_DISTRIBUTED ? ss_config_dstring_cycle(cfg, i, &cycles[i], &err)
                                                          : ss_config_chain_cycle(cfg, i, &cycles[i], &err);
        if (st) {
            char label[64];
            cli_case_label(p, i, label, sizeof label);
            return cli_fail(st == SS_ERR_INPUT ? CLI_EXIT_INPUT : CLI_EXIT_IO, "case %zu (%s): %s", i + 1, label,
                            err.message);
        }
    }
    return 0;
}

/* The columns of the lumped tables in the units in use: the case's label
 * (mu_S, or T_S with its unit) and the bit speed's range, in SI in rad/s
 * with a second range in rpm beside it, in field units in rpm. */
typedef struct speed_columns {
    int field;
    const char *ts, *ts_unit;             /* the label column's two header lines */
    char range_head[24];                  /* "range [rad/s]" or "range [rpm]" */
    const char *extra_head, *extra_unit;  /* SI: the rpm column's header lines, else "" */
} speed_columns;

static void speed_columns_init(speed_columns *c, const ss_params *p)
{
    const cli_units *u = cli_units_in_use();
    c->field = u->field;
    c->ts = !p->friction_from_torques ? "mu_S" : u->field ? "T_S" : "T_S [N m]";
    c->ts_unit = p->friction_from_torques && u->field ? "[kft.lbf]" : "";
    snprintf(c->range_head, sizeof c->range_head, "range [%s]", cli_units_label(u, CLI_Q_SPEED));
    c->extra_head = u->field ? "" : "       bit speed";
    c->extra_unit = u->field ? "" : "     range [rpm]";
}

static void case_label(const ss_params *p, size_t i, char *out, size_t size)
{
    if (p->friction_from_torques)
        snprintf(out, size, "%.6g", cli_units_value(cli_units_in_use(), CLI_Q_TORQUE, p->static_torque[i]));
    else
        snprintf(out, size, "%.4g", p->mu_s[i]);
}

/* The range "min .. max" (rad/s or rpm) into range, and in SI the rpm
 * column (" %15s", with its leading space) into extra; "-" when there is none. */
static void speed_range(const speed_columns *c, double lo, double hi, char *range, char *extra, size_t size)
{
    double to_rpm = 60.0 / (2.0 * 3.14159265358979323846);
    double f = c->field ? to_rpm : 1.0;
    char rpm[32];
    if (!isfinite(lo)) {
        snprintf(range, size, "-");
        snprintf(rpm, sizeof rpm, "-");
    } else {
        snprintf(range, size, "%.4g .. %.4g", lo * f + 0.0, hi * f + 0.0);
        snprintf(rpm, sizeof rpm, "%.4g .. %.4g", lo * to_rpm + 0.0, hi * to_rpm + 0.0);
    }
    if (c->field)
        extra[0] = '\0';
    else
        snprintf(extra, size, " %15s", rpm);
}

/* The title of the lumped string's tables: the pendulum under LuGre runs as
 * its one-element chain (ss_params.pendulum_chain, docs/lumped.md section 4). */
static const char *title_of(const ss_params *p)
{
    return p->pendulum_chain ? "Pendulum as its one-element chain (a friction law without closed form)" : "Lumped string";
}


void cli_lumped_cycles_print(const ss_params *p, const ss_chain_cycle *cy, double duration, double settle)
{
    if (p->string_model == SS_STRING_DISTRIBUTED) {
        printf("Distributed string: stick-slip over %.4g to %.4g s\n", settle, duration);
        printf("  (a fixed window, run.duration/run.settle or --duration/--settle: no verdict is proven on the\n"
               "   distributed string yet; the string sticks while any part with friction is stuck)\n");
    } else {
        printf("%s, %zu nodes: stick-slip over %.4g to %.4g s (%s path)\n", title_of(p), p->nodes, settle, duration,
               p->n_cases ? method_name(cy[0].method) : "");
        printf("  (a fixed window, as run.duration/run.settle or --duration/--settle asked: no verdict is proven;\n"
               "   leave them out for one)\n");
    }
    static const char row[] = "  %-4s %10s  %-10s %10s %8s %15s%s %9s %9s\n";
    speed_columns cols;
    speed_columns_init(&cols, p);
    printf(row, "case", cols.ts, "stick-slip", "period [s]", "stick", "bit speed", cols.extra_head, "SSI", "SSI");
    printf(row, "", cols.ts_unit, "", "", "fraction", cols.range_head, cols.extra_unit, "speed", "torque");
    for (size_t i = 0; i < p->n_cases; i++) {
        char label[32], period[32], range[48], extra[48];
        case_label(p, i, label, sizeof label);
        if (isfinite(cy[i].period))
            snprintf(period, sizeof period, "%.4g", cy[i].period);
        else
            snprintf(period, sizeof period, "-");
        speed_range(&cols, cy[i].bit_speed_min, cy[i].bit_speed_max, range, extra, sizeof range);
        char ssi_speed[32] = "-", ssi_torque[32] = "-"; /* none when the mean is 0 */
        if (isfinite(cy[i].ssi_speed))
            snprintf(ssi_speed, sizeof ssi_speed, "%.3g", cy[i].ssi_speed);
        if (isfinite(cy[i].ssi_torque))
            snprintf(ssi_torque, sizeof ssi_torque, "%.3g", cy[i].ssi_torque);
        printf("  %-4zu %10s  %-10s %10s %8.3f %15s%s %9s %9s\n", i + 1, label,
               cy[i].stick_slip ? "yes" : cy[i].stuck ? "stuck" : "no", period, cy[i].stick_fraction, range,
               extra, ssi_speed, ssi_torque);
    }
    for (size_t i = 0; i < p->n_cases; i++)
        if (cy[i].exact_until > 0.0)
            printf("  case %zu: the exact path handed over to cvode at t = %.6g s (its rounding could not resolve "
                   "the bit's speed)\n",
                   i + 1, cy[i].exact_until);
}

/* The statistics of a measured span (a window, or a proven cycle) into o. */
static void cycle_stats_json(cJSON *o, const ss_chain_cycle *cy)
{
    cli_json_number(o, "period_s", cy->period);
    cli_json_number(o, "period_spread_s", cy->period_spread);
    cli_json_number(o, "stick_fraction", cy->stick_fraction);
    cli_json_quantity(o, "bit_speed_min", CLI_Q_SPEED, cy->bit_speed_min);
    cli_json_quantity(o, "bit_speed_max", CLI_Q_SPEED, cy->bit_speed_max);
    cli_json_quantity(o, "bit_speed_mean", CLI_Q_SPEED, cy->bit_speed_mean);
    cli_json_quantity(o, "surface_torque_min", CLI_Q_TORQUE, cy->surface_torque_min);
    cli_json_quantity(o, "surface_torque_max", CLI_Q_TORQUE, cy->surface_torque_max);
    cli_json_quantity(o, "surface_torque_mean", CLI_Q_TORQUE, cy->surface_torque_mean);
    cli_json_number(o, "ssi_speed", cy->ssi_speed);
    cli_json_number(o, "ssi_torque", cy->ssi_torque);
}

/* A case's JSON object with the fields every lumped report starts with: its
 * friction, the path that ended the run and when auto handed it to CVODE. */
static cJSON *case_json(const ss_params *p, size_t i, int method, double exact_until)
{
    cJSON *o = cJSON_CreateObject();
    cli_json_number(o, "mu_s", p->mu_s[i]);
    cli_json_number(o, "mu_k", p->mu_k);
    cli_json_quantity(o, "static_torque", CLI_Q_TORQUE, p->static_torque[i]);
    cli_json_quantity(o, "kinetic_torque", CLI_Q_TORQUE, p->kinetic_torque);
    cJSON_AddStringToObject(o, "method", method_name(method));
    cli_json_number(o, "exact_until_s", exact_until > 0.0 ? exact_until : NAN);
    return o;
}

cJSON *cli_lumped_cycles_json(const ss_params *p, const ss_chain_cycle *cy, double duration, double settle)
{
    cJSON *root = cJSON_CreateObject();
    int distributed = p->string_model == SS_STRING_DISTRIBUTED;
    cJSON_AddStringToObject(root, "model", distributed ? "distributed" : "lumped");
    if (!distributed)
        cJSON_AddNumberToObject(root, "nodes", (double)p->nodes);
    cli_json_number(root, "duration_s", duration);
    cli_json_number(root, "settle_s", settle);
    cJSON_AddStringToObject(root, "measure", "window");
    cJSON *cases = cJSON_AddArrayToObject(root, "cases");
    for (size_t i = 0; i < p->n_cases; i++) {
        const ss_chain_cycle *y = &cy[i];
        cJSON *o = case_json(p, i, y->method, y->exact_until);
        if (distributed) { /* one path, no hand-over */
            cJSON_DeleteItemFromObject(o, "method");
            cJSON_DeleteItemFromObject(o, "exact_until_s");
        }
        cJSON_AddBoolToObject(o, "stick_slip", y->stick_slip);
        cJSON_AddBoolToObject(o, "stuck", y->stuck);
        cJSON_AddNumberToObject(o, "breakaways", (double)y->breakaways);
        cycle_stats_json(o, y);
        cJSON_AddItemToArray(cases, o);
    }
    return root;
}

/* ---- verdicts (ss_chain_decide) ---- */

int cli_lumped_verdicts(ss_config *cfg, const ss_params *p, ss_chain_verdict *v)
{
    ss_error err;
    for (size_t i = 0; i < p->n_cases; i++) {
        int st = ss_config_verdict(cfg, i, &v[i], &err);
        if (st) {
            char label[64];
            cli_case_label(p, i, label, sizeof label);
            if (st == SS_ERR_INPUT && err.key[0])
                return cli_fail(CLI_EXIT_INPUT, "%s", err.message);
            return cli_fail(st == SS_ERR_INPUT ? CLI_EXIT_INPUT : CLI_EXIT_IO, "case %zu (%s): %s", i + 1, label,
                            err.message);
        }
    }
    return 0;
}

/* The verdict options in force (the config was checked when the verdicts were run). */
static ss_chain_verdict_options options_of(const ss_config *cfg)
{
    ss_chain_verdict_options vo = {SS_VERDICT_MAX_DURATION, SS_VERDICT_TOLERANCE, SS_VERDICT_K_MAX};
    ss_error err;
    ss_config_verdict_options(cfg, &vo, &err);
    return vo;
}

void cli_lumped_verdicts_print(const ss_config *cfg, const ss_params *p, const ss_chain_verdict *v)
{
    if (p->string_model == SS_STRING_DISTRIBUTED)
        printf("Distributed string: verdict from rest within run.max_duration = %.6g s\n", options_of(cfg).max_duration);
    else
        printf("%s, %zu nodes: verdict from rest within run.max_duration = %.6g s (%s path)\n", title_of(p), p->nodes,
               options_of(cfg).max_duration, p->n_cases ? method_name(v[0].method) : "");
    static const char row[] = "  %-4s %10s  %-10s %4s %10s %9s %8s %15s%s %9s %9s\n";
    speed_columns cols;
    speed_columns_init(&cols, p);
    printf(row, "case", cols.ts, "verdict", "k", "period [s]", "after [s]", "stick", "bit speed", cols.extra_head,
           "SSI", "SSI");
    printf(row, "", cols.ts_unit, "", "", "", "", "fraction", cols.range_head, cols.extra_unit, "speed", "torque");
    for (size_t i = 0; i < p->n_cases; i++) {
        const ss_chain_verdict *y = &v[i];
        const ss_chain_cycle *cy = &y->stats;
        char label[32], k[16] = "-", period[32] = "-", range[48] = "-", extra[48] = "", frac[16] = "-";
        char ssi_speed[32] = "-", ssi_torque[32] = "-";
        case_label(p, i, label, sizeof label);
        if (y->cycle_breakaways > 0)
            snprintf(k, sizeof k, "%d", y->cycle_breakaways);
        if (isfinite(cy->period))
            snprintf(period, sizeof period, "%.6g", cy->period);
        if (isfinite(cy->stick_fraction))
            snprintf(frac, sizeof frac, "%.3f", cy->stick_fraction);
        speed_range(&cols, cy->bit_speed_min, cy->bit_speed_max, range, extra, sizeof range);
        if (isfinite(cy->ssi_speed))
            snprintf(ssi_speed, sizeof ssi_speed, "%.3g", cy->ssi_speed);
        if (isfinite(cy->ssi_torque))
            snprintf(ssi_torque, sizeof ssi_torque, "%.3g", cy->ssi_torque);
        printf("  %-4zu %10s  %-10s %4s %10s %9.5g %8s %15s%s %9s %9s\n", i + 1, label, ss_verdict_name(y->verdict),
               k, period, y->time, frac, range, extra, ssi_speed, ssi_torque);
    }
    for (size_t i = 0; i < p->n_cases; i++) {
        const ss_chain_verdict *y = &v[i];
        if (y->verdict == SS_VERDICT_STICK_SLIP) {
            char within[40] = "exactly";
            if (y->tolerance > 0.0)
                snprintf(within, sizeof within, "within %.3g (scaled)", y->tolerance);
            printf("  case %zu: the state at breakaways repeats every %d breakaway%s %s, statistics over that cycle, "
                   "from t = %.6g s\n",
                   i + 1, y->cycle_breakaways, y->cycle_breakaways == 1 ? "" : "s", within, y->window_start);
        }
        else if (y->verdict == SS_VERDICT_IRREGULAR)
            printf("  case %zu: irregular: breakaways kept coming but no cycle of up to verdict.k_max breakaways "
                   "repeated; statistics over the window %.6g .. %.6g s\n",
                   i + 1, y->window_start, y->window_end);
        else if (y->verdict == SS_VERDICT_UNDECIDED && y->settling_k > 0)
            printf("  case %zu: undecided: run.max_duration ran out while the state at breakaways was still "
                   "converging to a cycle of %d breakaway%s (distance %.3g, shrinking %.3g a period); about %.3g s "
                   "more would prove it: raise run.max_duration\n",
                   i + 1, y->settling_k, y->settling_k == 1 ? "" : "s", y->settling_bound, y->settling_contraction,
                   y->settling_more_time);
        else if (y->verdict == SS_VERDICT_UNDECIDED)
            printf("  case %zu: undecided: run.max_duration ran out before a verdict was proven (%ld breakaways); "
                   "raise it\n",
                   i + 1, y->breakaways);
        if (y->exact_until > 0.0)
            printf("  case %zu: the exact path handed over to cvode at t = %.6g s (its rounding could not resolve "
                   "the bit's speed)\n",
                   i + 1, y->exact_until);
    }
}

/* The verdict fields of one case (cycle and map share them). */
void cli_lumped_verdict_fields(cJSON *o, const ss_chain_verdict *y)
{
    const ss_chain_cycle *cy = &y->stats;
    cJSON_AddStringToObject(o, "verdict", ss_verdict_name(y->verdict));
    if (y->verdict == SS_VERDICT_UNDECIDED)
        cJSON_AddNullToObject(o, "stick_slip");
    else
        cJSON_AddBoolToObject(o, "stick_slip", y->verdict == SS_VERDICT_STICK_SLIP || y->verdict == SS_VERDICT_IRREGULAR);
    cJSON_AddBoolToObject(o, "stuck", y->verdict == SS_VERDICT_STUCK);
    cJSON_AddNumberToObject(o, "cycle_breakaways", (double)y->cycle_breakaways);
    cli_json_number(o, "verdict_time_s", y->time);
    cli_json_number(o, "cycle_tolerance", y->tolerance);
    cli_json_number(o, "contraction", y->contraction);
    cli_json_number(o, "window_start_s", y->window_start);
    cli_json_number(o, "window_end_s", y->window_end);
    cJSON_AddNumberToObject(o, "breakaways", (double)y->breakaways);
    if (y->settling_k > 0) {
        /* undecided, still converging to a cycle */
        cJSON_AddNumberToObject(o, "settling_breakaways", (double)y->settling_k);
        cli_json_number(o, "settling_bound", y->settling_bound);
        cli_json_number(o, "settling_contraction", y->settling_contraction);
        cli_json_number(o, "settling_more_time_s", y->settling_more_time);
    }
    cycle_stats_json(o, cy);
}

cJSON *cli_lumped_verdicts_json(const ss_config *cfg, const ss_params *p, const ss_chain_verdict *v)
{
    cJSON *root = cJSON_CreateObject();
    int distributed = p->string_model == SS_STRING_DISTRIBUTED;
    cJSON_AddStringToObject(root, "model", distributed ? "distributed" : "lumped");
    if (!distributed)
        cJSON_AddNumberToObject(root, "nodes", (double)p->nodes);
    cJSON_AddStringToObject(root, "measure", "verdict");
    ss_chain_verdict_options vo = options_of(cfg);
    cli_json_number(root, "max_duration_s", vo.max_duration);
    cli_json_number(root, "tolerance", vo.tolerance);
    cli_json_number(root, "k_max", vo.k_max);
    cJSON *cases = cJSON_AddArrayToObject(root, "cases");
    for (size_t i = 0; i < p->n_cases; i++) {
        const ss_chain_verdict *y = &v[i];
        cJSON *o = case_json(p, i, y->method, y->exact_until);
        if (distributed) { /* one path, no hand-over */
            cJSON_DeleteItemFromObject(o, "method");
            cJSON_DeleteItemFromObject(o, "exact_until_s");
        }
        cli_lumped_verdict_fields(o, y);
        cJSON_AddItemToArray(cases, o);
    }
    return root;
}

/* ---- CSV time history ---- */

void cli_chain_history_header(FILE *fp)
{
    const cli_units *u = cli_units_in_use();
    fprintf(fp,
            "t_s,bit_angle_rad,bit_speed_%s,bit_torque_%s,friction_torque_%s,drive_speed_%s,set_point_%s,"
            "drive_torque_%s,surface_torque_%s,twist_rad,phase\n",
            u->speed_suffix, u->torque_suffix, u->torque_suffix, u->speed_suffix, u->speed_suffix, u->torque_suffix,
            u->torque_suffix);
}

int cli_chain_history_row(void *user, const ss_chain_sample *s)
{
    cli_chain_sink *sink = user;
    if (++sink->rows > (long)CLI_MAX_ROWS) {
        sink->too_many = 1;
        return 1;
    }
    const cli_units *u = cli_units_in_use();
    /* the set point: the speed the drive is told (empty for a torque drive) */
    double set = sink->drive ? ss_drive_set_point(sink->drive, s->t) : NAN;
    const double v[10] = {s->t, s->bit_angle, s->bit_speed * u->speed, s->bit_torque * u->torque,
                          s->friction_torque * u->torque, s->drive_speed * u->speed, set * u->speed,
                          s->drive_torque * u->torque, s->surface_torque * u->torque, s->twist};
    char f[32];
    for (size_t i = 0; i < 10; i++) {
        if (isfinite(v[i])) {
            cli_format_double(f, sizeof f, v[i]);
            fputs(f, sink->fp);
        }
        fputc(',', sink->fp);
    }
    fputs(ss_phase_name(s->phase), sink->fp);
    fputc('\n', sink->fp);
    return ferror(sink->fp) ? 1 : 0;
}

int cli_lumped_history_write(const char *path, const ss_chain *ch, const ss_chain_options *o)
{
    ss_error err;
    if (ss_chain_options_check(ch, o, &err)) /* before anything is written */
        return cli_fail(CLI_EXIT_INPUT, "simulate: %s", err.message);
    cli_output out;
    int st = cli_output_open(&out, path);
    if (st)
        return st;
    cli_chain_sink sink = {out.fp, 0, 0, &ch->drive};
    cli_chain_history_header(out.fp);
    int rs = ss_chain_run(ch, o, cli_chain_history_row, &sink, NULL, &err);
    return cli_history_finish(&out, path, sink.too_many, rs, &err);
}
