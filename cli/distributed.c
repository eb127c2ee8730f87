/*
 * The distributed string on the command line (issue 11): building it from
 * the config, its CSV time history (the lumped string's columns, samples on
 * the grid at t = k dt) and its depth profiles at chosen times (md, torque
 * just above the node, speed, stuck), each written atomically (output.h).
 */
#include <cjson/cJSON.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "output.h"

int cli_distributed_string(const cli_common *c, const ss_config *cfg, size_t i, double sample_dt, ss_dstring **s)
{
    ss_error err;
    return ss_config_dstring(cfg, i, sample_dt, s, &err) ? cli_config_fail(c, &err) : 0;
}

int cli_distributed_facts(const cli_common *c, const ss_config *cfg, size_t i, ss_dstring_facts *facts)
{
    ss_error err;
    return ss_config_dstring_facts(cfg, i, facts, &err) ? cli_config_fail(c, &err) : 0;
}

void cli_distributed_params(const ss_dstring_facts *f, cJSON *json)
{
    if (json) {
        cJSON *o = cJSON_AddObjectToObject(json, "distributed");
        cJSON_AddNumberToObject(o, "nodes", (double)f->nodes);
        cli_json_number(o, "step_s", f->step);
        cli_json_quantity(o, "cell_min", CLI_Q_LENGTH, f->cell_min);
        cli_json_quantity(o, "cell_max", CLI_Q_LENGTH, f->cell_max);
        cli_json_number(o, "travel_time_rounding", f->travel_rounding);
        cJSON_AddNumberToObject(o, "travel_time_rounding_section", (double)f->travel_rounding_section);
        cli_json_quantity(o, "length", CLI_Q_LENGTH, f->length);
        cli_json_quantity(o, "breakoff_torque", CLI_Q_TORQUE, f->breakoff_torque);
        cli_json_quantity(o, "rotating_torque", CLI_Q_TORQUE, f->kinetic_torque);
        cli_json_number(o, "breakoff_twist_rad", f->breakoff_twist);
        cli_json_quantity(o, "torque_swing", CLI_Q_TORQUE, f->torque_swing);
        cli_json_number(o, "period_s", f->period);
        cli_json_number(o, "period_uniform_s", f->period_uniform);
        cli_json_number(o, "drive_kp_Nms_per_rad", f->kp);
        cli_json_number(o, "drive_ki_Nm_per_rad", f->ki);
        return;
    }
    const cli_units *u = cli_units_in_use();
    const char *nm = cli_units_label(u, CLI_Q_TORQUE);
    printf("Distributed string (docs/distributed.md)\n");
    printf("  grid                   %zu nodes, step %.4g s, cells %.4g to %.4g %s\n", f->nodes, f->step,
           cli_units_value(u, CLI_Q_LENGTH, f->cell_min), cli_units_value(u, CLI_Q_LENGTH, f->cell_max),
           cli_units_label(u, CLI_Q_LENGTH));
    printf("  travel time on the grid off by at most %.2g %% (section %zu)\n", 100.0 * f->travel_rounding,
           f->travel_rounding_section);
    printf("  break-off torque       %-10.6g %-7s (tau_m = sum of mu_s N r_o, soft string, Johancsik et al. 1984)\n",
           cli_units_value(u, CLI_Q_TORQUE, f->breakoff_torque), nm);
    printf("  rotating torque        %-10.6g %-7s (steady rotation: sum of mu_k N r_o)\n",
           cli_units_value(u, CLI_Q_TORQUE, f->kinetic_torque), nm);
    printf("  twist at break-off     %-10.6g %-7s (every cell at its static limit)\n", f->breakoff_twist, "rad");
    if (isfinite(f->torque_swing))
        printf("  torque swing           %-10.6g %-7s (2 (tau_m - tau_k) = 2 tau_m (1 - mu_k/mu_s), Aarsnes & Shor 2018)\n",
               cli_units_value(u, CLI_Q_TORQUE, f->torque_swing), nm);
    printf("  fundamental period     %-10.6g %-7s (transcendental equation, drive held, bit free)\n", f->period, "s");
    if (isfinite(f->period_uniform))
        printf("                         %-10.6g %-7s (4 L / c, uniform pipe)\n", f->period_uniform, "s");
    if (isfinite(f->kp))
        printf("  PI drive               kp %.5g N m s/rad, ki %.5g N m/rad\n", f->kp, f->ki);
}

typedef struct profile_sink {
    FILE *fp;
    const double *times;
    size_t n, next;
    double half_dt;
} profile_sink;


/* At each sample: the profiles asked for at times within half a sample. */
static int write_profiles(void *user, const ss_dstring_view *v)
{
    profile_sink *ps = user;
    while (ps->next < ps->n && ps->times[ps->next] < v->t - ps->half_dt)
        ps->next++; /* before the first sample: never (times are checked >= 0) */
    while (ps->next < ps->n && ps->times[ps->next] < v->t + ps->half_dt) {
        const ss_dstring *s = v->string;
        const cli_units *u = cli_units_in_use();
        char f[4][32];
        for (size_t k = 0; k < s->nodes; k++) {
            cli_format_double(f[0], sizeof f[0], v->t);
            cli_format_double(f[1], sizeof f[1], s->md[k] * u->length);
            cli_format_double(f[2], sizeof f[2], ss_dstring_view_torque(v, k) * u->torque);
            cli_format_double(f[3], sizeof f[3], v->speed[k] * u->speed);
            fprintf(ps->fp, "%s,%s,%s,%s,%d\n", f[0], f[1], f[2], f[3], v->state[k] == 0);
        }
        ps->next++;
    }
    return ferror(ps->fp) ? 1 : 0;
}

ss_dstring_options cli_distributed_options(const ss_dstring *s, double duration, double dt)
{
    long every = (long)llround(dt / s->step);
    ss_dstring_options o = {duration, every < 1 ? 1 : every};
    return o;
}

int cli_distributed_history_write(const char *path, const ss_dstring *s, double duration, double dt,
                                  const double *profile_times, size_t n_profiles, const char *profile_path)
{
    ss_dstring_options o = cli_distributed_options(s, duration, dt);
    long every = o.sample_every;
    cli_output out, pout;
    int st = cli_output_open(&out, path);
    if (st)
        return st;
    profile_sink ps = {NULL, profile_times, n_profiles, 0, 0.5 * (double)every * s->step};
    if (n_profiles) {
        if ((st = cli_output_open(&pout, profile_path))) {
            cli_output_abort(&out);
            return st;
        }
        ps.fp = pout.fp;
        const cli_units *u = cli_units_in_use();
        fprintf(pout.fp, "t_s,md_%s,torque_%s,speed_%s,stuck\n", u->length_suffix, u->torque_suffix,
                u->speed_suffix);
    }
    cli_chain_sink sink = {out.fp, 0, 0, &s->drive};
    cli_chain_history_header(out.fp);
    ss_error err;
    int rs = ss_dstring_run(s, &o, cli_chain_history_row, &sink, n_profiles ? write_profiles : NULL, &ps, NULL, &err);
    if (n_profiles) {
        if (rs < 0 || sink.too_many) {
            cli_output_abort(&pout);
        } else if ((st = cli_output_commit(&pout))) {
            cli_output_abort(&out);
            return st;
        }
    }
    return cli_history_finish(&out, path, sink.too_many, rs, &err);
}
