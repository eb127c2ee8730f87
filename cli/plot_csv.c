/*
 * Reading back the CSV time histories that `stickslip simulate` writes, as
 * curves to plot (plot.h). The parser is strict: the header must be exactly
 * the simulate columns, every row seven fields (six finite numbers and the
 * phase name), times never decreasing. The first error is reported as one
 * line naming the file and the line: exit status 2; a file that cannot be
 * read is status 1.
 */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "plot.h"

#define CSV_MAX_LINE 1024

static const char csv_header[] =
    "t_s,theta_rel_rad,omega_rel_rad_s,bit_speed_rad_s,drive_torque_Nm,friction_torque_Nm,phase";

/* The legend entry: the file's name without folder and ".csv", with PLplot's
 * escape character doubled so that it shows literally. */
static void file_label(const char *path, char *out, size_t size)
{
    const char *base = strrchr(path, '/');
    base = base ? base + 1 : path;
    size_t len = strlen(base);
    if (len > 4 && strcmp(base + len - 4, ".csv") == 0)
        len -= 4;
    size_t k = 0;
    for (size_t i = 0; i < len && k + 3 < size; i++) {
        if (base[i] == '#')
            out[k++] = '#';
        out[k++] = base[i];
    }
    out[k] = '\0';
}

static int parse_phase(const char *text)
{
    const int phases[] = {SS_PHASE_STICK, SS_PHASE_SLIP_FORWARD, SS_PHASE_SLIP_BACKWARD};
    for (size_t i = 0; i < sizeof phases / sizeof phases[0]; i++)
        if (strcmp(text, ss_phase_name(phases[i])) == 0)
            return phases[i];
    return 99;
}

/* Splits one data line in place and fills *s; NULL, or what is wrong. */
static const char *parse_row(char *line, ss_sample *s, double *bit_speed)
{
    static const char *const names[6] = {"t_s", "theta_rel_rad", "omega_rel_rad_s", "bit_speed_rad_s",
                                         "drive_torque_Nm", "friction_torque_Nm"};
    static char why[160];
    char *field[7];
    size_t n = 0;
    char *p = line;
    for (;;) {
        if (n == 7)
            return "more than 7 fields (expected the simulate columns)";
        field[n++] = p;
        char *comma = strchr(p, ',');
        if (!comma)
            break;
        *comma = '\0';
        p = comma + 1;
    }
    if (n < 7) {
        snprintf(why, sizeof why, "%zu field%s, expected 7 (the simulate columns)", n, n == 1 ? "" : "s");
        return why;
    }
    double v[6];
    for (int i = 0; i < 6; i++) {
        ss_error err;
        if (!field[i][0] || ss_number_parse(field[i], &v[i], &err)) {
            snprintf(why, sizeof why, "%s = '%.30s': not a finite number", names[i], field[i]);
            return why;
        }
    }
    s->phase = parse_phase(field[6]);
    if (s->phase == 99) {
        snprintf(why, sizeof why, "phase = '%.30s': must be stick, slip or back-slip", field[6]);
        return why;
    }
    s->t = v[0];
    s->theta_rel = v[1];
    s->omega_rel = v[2];
    s->bit_speed = v[3];
    s->drive_torque = v[4];
    s->friction_torque = v[5];
    *bit_speed = v[3];
    return NULL;
}

int plot_set_read_csv(plot_set *set, const char *path)
{
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return cli_fail(CLI_EXIT_IO, "cannot read %s: %s", path, strerror(errno));
    char label[sizeof set->curves[0].label];
    file_label(path, label, sizeof label);
    plot_curve *c = plot_set_add(set, label, NAN);
    if (!c) {
        fclose(fp);
        return cli_fail(CLI_EXIT_INPUT, "%s: more than %d curves on one figure", path, SS_MAX_CASES);
    }
    char line[CSV_MAX_LINE + 2];
    long line_no = 0;
    int st = 0;
    double t_prev = -INFINITY;
    for (;;) {
        /* One line, at most CSV_MAX_LINE characters, NUL bytes kept. */
        size_t len = 0;
        int ch = EOF, has_nul = 0;
        errno = 0;
        while (len <= CSV_MAX_LINE && (ch = getc(fp)) != EOF) {
            has_nul |= ch == '\0';
            line[len++] = (char)ch;
            if (ch == '\n')
                break;
        }
        line[len] = '\0';
        if (ferror(fp)) {
            st = cli_fail(CLI_EXIT_IO, "cannot read %s: %s", path, strerror(errno ? errno : EIO));
            break;
        }
        if (len == 0)
            break;
        line_no++;
        if (has_nul) {
            st = cli_fail(CLI_EXIT_INPUT, "%s:%ld: holds binary data (a NUL byte); expected a CSV from simulate",
                          path, line_no);
            break;
        }
        if (len > CSV_MAX_LINE && line[len - 1] != '\n') {
            st = cli_fail(CLI_EXIT_INPUT, "%s:%ld: line longer than %d characters", path, line_no, CSV_MAX_LINE);
            break;
        }
        if (len && line[len - 1] == '\n')
            line[--len] = '\0';
        if (len && line[len - 1] == '\r')
            line[--len] = '\0';
        if (line_no == 1) {
            if (strcmp(line, csv_header) != 0) {
                st = cli_fail(CLI_EXIT_INPUT, "%s:1: header '%.60s%s' is not the simulate columns %s", path, line,
                              strlen(line) > 60 ? "..." : "", csv_header);
                break;
            }
            continue;
        }
        ss_sample s;
        double bit_speed = 0.0;
        const char *why = parse_row(line, &s, &bit_speed);
        if (!why && s.t < t_prev)
            why = "time goes backwards (rows must be in order)";
        if (why) {
            st = cli_fail(CLI_EXIT_INPUT, "%s:%ld: %s", path, line_no, why);
            break;
        }
        t_prev = s.t;
        if (c->n == 0)
            c->table_speed = bit_speed - s.omega_rel; /* phi = theta_B' - x' */
        if (plot_curve_push(c, &s)) {
            if (c->n >= (size_t)PLOT_MAX_ROWS)
                st = cli_fail(CLI_EXIT_INPUT, "%s:%ld: more than %ld rows to plot", path, line_no, PLOT_MAX_ROWS);
            else
                st = cli_fail(CLI_EXIT_IO, "%s:%ld: out of memory", path, line_no);
            break;
        }
    }
    fclose(fp);
    if (!st && line_no == 0)
        st = cli_fail(CLI_EXIT_INPUT, "%s:1: empty file; expected the header %s", path, csv_header);
    else if (!st && c->n == 0)
        st = cli_fail(CLI_EXIT_INPUT, "%s:%ld: no data rows after the header", path, line_no + 1);
    return st;
}
