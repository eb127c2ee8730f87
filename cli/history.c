/* CSV time histories: one row per sample of the exact solution, numbers
 * printed so they read back exactly, written atomically (output.h). Rows
 * are assembled by hand into a buffer of the sink's own and written in
 * large blocks: fprintf per row cost more than the solution. A column that
 * repeats its last value (the friction torque in slip, the speeds in stick)
 * reuses its text; the text is the same as formatting it again. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "output.h"


#define SINK_BUFFER (1 << 16)
#define ROW_MAX 256 /* 6 numbers of at most 25 characters, the phase, commas */
#define NUMBER_ROOM CLI_LIST_ROOM /* cli_format_list's room for the last number */

typedef struct column {
    double last;   /* the value last written, when have */
    size_t at, len; /* where its text is in the buffer */
    int have;
} column;

typedef struct csv_sink {
    FILE *fp;
    long rows;
    int too_many, failed;
    size_t used;
    column col[6];
    char buf[SINK_BUFFER];
} csv_sink;

static void sink_flush(csv_sink *sink)
{
    if (sink->used && fwrite(sink->buf, 1, sink->used, sink->fp) != sink->used)
        sink->failed = 1;
    sink->used = 0;
    for (int k = 0; k < 6; k++)
        sink->col[k].have = 0;
}

static int write_row(void *user, const ss_sample *s)
{
    csv_sink *sink = user;
    if (++sink->rows > (long)CLI_MAX_ROWS) {
        sink->too_many = 1;
        return 1;
    }
    if (sink->used + ROW_MAX + NUMBER_ROOM > sizeof sink->buf) {
        sink_flush(sink);
        if (sink->failed || ferror(sink->fp))
            return 1;
    }
    const cli_units *u = cli_units_in_use();
    const double v[6] = {s->t, s->theta_rel, s->omega_rel * u->speed, s->bit_speed * u->speed,
                         s->drive_torque * u->torque, s->friction_torque * u->torque};
    /* A value that repeats its column's last one (bit for bit, so -0 and 0
     * keep their own texts) has its text copied from the row before; the
     * others are formatted, all six conversions at once. */
    const char *reuse[6];
    size_t len[6];
    char *start[6];
    for (int k = 0; k < 6; k++) {
        column *c = &sink->col[k];
        int same = c->have && memcmp(&v[k], &c->last, sizeof v[k]) == 0;
        reuse[k] = same ? sink->buf + c->at : NULL;
        len[k] = c->len;
    }
    char *p = cli_format_list(sink->buf + sink->used, v, 6, reuse, len, start);
    for (int k = 0; k < 6; k++) {
        column *c = &sink->col[k];
        c->last = v[k];
        c->len = len[k];
        c->at = (size_t)(start[k] - sink->buf);
        c->have = 1;
    }
    const char *phase = ss_phase_name(s->phase);
    size_t n = strlen(phase);
    memcpy(p, phase, n);
    p += n;
    *p++ = '\n';
    sink->used = (size_t)(p - sink->buf);
    return 0;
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
    csv_sink *sink = malloc(sizeof *sink);
    if (!sink) {
        cli_output_abort(&out);
        return cli_fail(CLI_EXIT_IO, "%s: out of memory", path);
    }
    memset(sink, 0, sizeof *sink);
    sink->fp = out.fp;
    const cli_units *u = cli_units_in_use();
    fprintf(out.fp, "t_s,theta_rel_rad,omega_rel_%s,bit_speed_%s,drive_torque_%s,friction_torque_%s,phase\n",
            u->speed_suffix, u->speed_suffix, u->torque_suffix, u->torque_suffix);
    ss_error err;
    ss_run_summary sum;
    int rs = ss_trajectory_run(sys, opts, write_row, sink, &sum, &err);
    sink_flush(sink);
    int too_many = sink->too_many;
    free(sink);
    if (rs == SS_STEADY_SLIDING && !too_many) {
        /* Only a run bounded by cycles alone stops like this. */
        cli_output_abort(&out);
        return cli_fail(CLI_EXIT_INPUT, "%s: the bit settles to steady sliding at t = %g s, so the cycles never end; "
                        "give --duration", path, sum.steady_from);
    }
    return cli_history_finish(&out, path, too_many, rs, &err);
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
