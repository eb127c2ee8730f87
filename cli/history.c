/* CSV time histories: one row per sample of the exact solution, numbers
 * printed so they read back exactly, written atomically (output.h). */
#include <math.h>
#include <string.h>

#include "cli.h"
#include "output.h"

static const char header[] =
    "t_s,theta_rel_rad,omega_rel_rad_s,bit_speed_rad_s,drive_torque_Nm,friction_torque_Nm,phase\n";

typedef struct csv_sink {
    FILE *fp;
    long rows;
    int too_many;
} csv_sink;

static int write_row(void *user, const ss_sample *s)
{
    csv_sink *sink = user;
    if (++sink->rows > (long)CLI_MAX_ROWS) {
        sink->too_many = 1;
        return 1;
    }
    char f[6][32];
    cli_format_double(f[0], sizeof f[0], s->t);
    cli_format_double(f[1], sizeof f[1], s->theta_rel);
    cli_format_double(f[2], sizeof f[2], s->omega_rel);
    cli_format_double(f[3], sizeof f[3], s->bit_speed);
    cli_format_double(f[4], sizeof f[4], s->drive_torque);
    cli_format_double(f[5], sizeof f[5], s->friction_torque);
    fprintf(sink->fp, "%s,%s,%s,%s,%s,%s,%s\n", f[0], f[1], f[2], f[3], f[4], f[5], ss_phase_name(s->phase));
    return ferror(sink->fp) ? 1 : 0;
}

double cli_history_grid_rows(const ss_run_options *opts)
{
    return isfinite(opts->duration) ? floor(opts->duration / opts->dt) + 1.0 : 0.0;
}

int cli_history_write(const char *path, const ss_system *sys, const ss_run_options *opts)
{
    cli_output out;
    int st = cli_output_open(&out, path);
    if (st)
        return st;
    csv_sink sink = {out.fp, 0, 0};
    fputs(header, out.fp);
    ss_error err;
    ss_run_summary sum;
    int rs = ss_trajectory_run(sys, opts, write_row, &sink, &sum, &err);
    if (rs == SS_STEADY_SLIDING && !sink.too_many) {
        /* Only a run bounded by cycles alone stops like this. */
        cli_output_abort(&out);
        return cli_fail(CLI_EXIT_INPUT, "%s: the bit settles to steady sliding at t = %g s, so the cycles never end; "
                        "give --duration", path, sum.steady_from);
    }
    return cli_history_finish(&out, path, sink.too_many, rs, &err);
}

int cli_history_finish(cli_output *out, const char *path, int too_many, int rs, const ss_error *err)
{
    if (too_many) {
        cli_output_abort(out);
        return cli_fail(CLI_EXIT_INPUT, "%s: more than %.0e rows; use a larger --dt or a shorter run", path,
                        CLI_MAX_ROWS);
    }
    if (rs == SS_STOPPED || ferror(out->fp)) {
        int io = cli_output_commit(out); /* reports the write error */
        return io ? io : cli_fail(CLI_EXIT_IO, "cannot write %s", path);
    }
    if (rs < 0) {
        cli_output_abort(out);
        return cli_fail(rs == SS_ERR_INPUT ? CLI_EXIT_INPUT : CLI_EXIT_IO, "simulate: %s", err->message);
    }
    return cli_output_commit(out);
}
