/*
 * Reading back the CSV time histories that `stickslip simulate` writes, as
 * curves to plot (plot.h). The parser is strict: the header must be exactly
 * the simulate columns of the pendulum (every row seven fields: six finite
 * numbers and the phase name) or of the lumped string (eleven fields: ten
 * finite numbers, of which the set point may be empty, and the phase; or
 * the ten of the files written before the set point had a column), times
 * never decreasing. The first error is
 * reported as one line naming the file and the line: exit status 2; a file
 * that cannot be read is status 1.
 */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "plot.h"

#define CSV_MAX_LINE 1024

/* The two layouts: the pendulum's (cli_history_write) and the lumped
 * string's (cli_lumped_history_write). */
typedef struct csv_layout {
    const char *header;
    size_t numbers; /* fields before the phase */
    const char *const *names;
    int optional;   /* the field that may be empty (NAN), or -1 */
} csv_layout;

static const char *const pendulum_names[] = {"t_s", "theta_rel_rad", "omega_rel_rad_s", "bit_speed_rad_s",
                                             "drive_torque_Nm", "friction_torque_Nm"};
static const char *const lumped_names[] = {"t_s", "bit_angle_rad", "bit_speed_rad_s", "bit_torque_Nm",
                                           "friction_torque_Nm", "drive_speed_rad_s", "set_point_rad_s",
                                           "drive_torque_Nm", "surface_torque_Nm", "twist_rad"};
static const char *const lumped_v1_names[] = {"t_s", "bit_angle_rad", "bit_speed_rad_s", "bit_torque_Nm",
                                              "friction_torque_Nm", "drive_speed_rad_s", "drive_torque_Nm",
                                              "surface_torque_Nm", "twist_rad"};
#define MAX_NUMBERS 10
#define LAYOUTS 3

static const csv_layout layouts[LAYOUTS] = {
    {"t_s,theta_rel_rad,omega_rel_rad_s,bit_speed_rad_s,drive_torque_Nm,friction_torque_Nm,phase", 6,
     pendulum_names, -1},
    {"t_s,bit_angle_rad,bit_speed_rad_s,bit_torque_Nm,friction_torque_Nm,drive_speed_rad_s,set_point_rad_s,"
     "drive_torque_Nm,surface_torque_Nm,twist_rad,phase",
     10, lumped_names, 6},
    {"t_s,bit_angle_rad,bit_speed_rad_s,bit_torque_Nm,friction_torque_Nm,drive_speed_rad_s,drive_torque_Nm,"
     "surface_torque_Nm,twist_rad,phase",
     9, lumped_v1_names, -1},
};
#define PENDULUM (&layouts[0])
#define LUMPED (&layouts[1])
#define LUMPED_V1 (&layouts[2]) /* before the set point had a column */

/* The same columns in field units (simulate --units field): rpm and kft.lbf,
 * turned back into SI as they are read. */
static const char *const field_headers[LAYOUTS] = {
    "t_s,theta_rel_rad,omega_rel_rpm,bit_speed_rpm,drive_torque_kft_lbf,friction_torque_kft_lbf,phase",
    "t_s,bit_angle_rad,bit_speed_rpm,bit_torque_kft_lbf,friction_torque_kft_lbf,drive_speed_rpm,set_point_rpm,"
    "drive_torque_kft_lbf,surface_torque_kft_lbf,twist_rad,phase",
    "t_s,bit_angle_rad,bit_speed_rpm,bit_torque_kft_lbf,friction_torque_kft_lbf,drive_speed_rpm,drive_torque_kft_lbf,"
    "surface_torque_kft_lbf,twist_rad,phase"};
/* per column: 0 as is, 1 a speed, 2 a torque */
static const int field_kind[LAYOUTS][MAX_NUMBERS] = {
    {0, 0, 1, 1, 2, 2}, {0, 0, 1, 2, 2, 1, 1, 2, 2, 0}, {0, 0, 1, 2, 2, 1, 2, 2, 0}};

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

/* Splits one data line of layout lay in place into v (the numbers) and
 * *phase; NULL, or what is wrong. */
static const char *parse_row(char *line, const csv_layout *lay, double *v, int *phase)
{
    static char why[160];
    const size_t want = lay->numbers + 1;
    char *field[MAX_NUMBERS + 1];
    size_t n = 0;
    char *p = line;
    for (;;) {
        if (n == want) {
            snprintf(why, sizeof why, "more than %zu fields (expected the simulate columns)", want);
            return why;
        }
        field[n++] = p;
        char *comma = strchr(p, ',');
        if (!comma)
            break;
        *comma = '\0';
        p = comma + 1;
    }
    if (n < want) {
        snprintf(why, sizeof why, "%zu field%s, expected %zu (the simulate columns)", n, n == 1 ? "" : "s", want);
        return why;
    }
    for (size_t i = 0; i < lay->numbers; i++) {
        ss_error err;
        if (!field[i][0] && (int)i == lay->optional) {
            v[i] = NAN;
            continue;
        }
        if (!field[i][0] || ss_number_parse(field[i], &v[i], &err)) {
            snprintf(why, sizeof why, "%s = '%.30s': not a finite number", lay->names[i], field[i]);
            return why;
        }
    }
    *phase = parse_phase(field[lay->numbers]);
    if (*phase == 99) {
        snprintf(why, sizeof why, "phase = '%.30s': must be stick, slip or back-slip", field[lay->numbers]);
        return why;
    }
    return NULL;
}

/* Pushes one parsed row; 0 or -1 as plot_curve_push. */
static int push_parsed(plot_curve *c, const csv_layout *lay, const double *v, int phase)
{
    if (lay == PENDULUM) {
        ss_sample s;
        memset(&s, 0, sizeof s);
        s.t = v[0];
        s.theta_rel = v[1];
        s.omega_rel = v[2];
        s.bit_speed = v[3];
        s.drive_torque = v[4];
        s.friction_torque = v[5];
        s.phase = phase;
        return plot_curve_push(c, &s);
    }
    ss_chain_sample s;
    memset(&s, 0, sizeof s);
    size_t k = lay == LUMPED ? 1 : 0; /* the set point's column before the drive torque */
    s.t = v[0];
    s.bit_angle = v[1];
    s.bit_speed = v[2];
    s.bit_torque = v[3];
    s.friction_torque = v[4];
    s.drive_speed = v[5];
    s.drive_torque = v[6 + k];
    s.surface_torque = v[7 + k];
    s.twist = v[8 + k];
    s.phase = phase;
    return plot_curve_push_chain(c, &s, k ? v[6] : NAN);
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
    const csv_layout *lay = NULL;
    const int *field = NULL; /* the columns' kinds when the file is in field units */
    const double kft_lbf = 1000.0 * 0.3048 * 0.45359237 * 9.80665; /* N m */
    int constant_drive = 1; /* lumped: every row's drive speed the first's */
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
            for (int k = 0; !lay && k < LAYOUTS; k++)
                if (strcmp(line, layouts[k].header) == 0)
                    lay = &layouts[k];
            for (int k = 0; !lay && k < LAYOUTS; k++)
                if (strcmp(line, field_headers[k]) == 0) {
                    lay = &layouts[k];
                    field = field_kind[k];
                }
            if (!lay) {
                st = cli_fail(CLI_EXIT_INPUT, "%s:1: header '%.60s%s' is not the simulate columns %s (pendulum) or %s "
                              "(lumped)", path, line, strlen(line) > 60 ? "..." : "", PENDULUM->header,
                              LUMPED->header);
                break;
            }
            if (lay != PENDULUM)
                set->lumped = 1;
            continue;
        }
        double v[MAX_NUMBERS];
        int phase = 0;
        const char *why = parse_row(line, lay, v, &phase);
        for (size_t k = 0; !why && field && k < lay->numbers; k++)
            v[k] *= field[k] == 1 ? 2.0 * 3.14159265358979323846 / 60.0 : field[k] == 2 ? kft_lbf : 1.0;
        if (!why && v[0] < t_prev)
            why = "time goes backwards (rows must be in order)";
        if (why) {
            st = cli_fail(CLI_EXIT_INPUT, "%s:%ld: %s", path, line_no, why);
            break;
        }
        t_prev = v[0];
        if (lay == PENDULUM && c->n == 0)
            c->table_speed = v[3] - v[2]; /* phi = theta_B' - x' */
        else if (lay != PENDULUM && c->n == 0)
            c->table_speed = v[5]; /* the drive speed, while it stays constant */
        else if (lay != PENDULUM && v[5] != c->table_speed)
            constant_drive = 0;
        if (push_parsed(c, lay, v, phase)) {
            if (c->n >= (size_t)PLOT_MAX_ROWS)
                st = cli_fail(CLI_EXIT_INPUT, "%s:%ld: more than %ld rows to plot", path, line_no, PLOT_MAX_ROWS);
            else
                st = cli_fail(CLI_EXIT_IO, "%s:%ld: out of memory", path, line_no);
            break;
        }
    }
    fclose(fp);
    if (lay && lay != PENDULUM && !constant_drive)
        c->table_speed = NAN; /* no stick line: the drive's speed varies */
    if (!st && line_no == 0)
        st = cli_fail(CLI_EXIT_INPUT, "%s:1: empty file; expected the header %s (pendulum) or %s (lumped)", path,
                      PENDULUM->header, LUMPED->header);
    else if (!st && c->n == 0)
        st = cli_fail(CLI_EXIT_INPUT, "%s:%ld: no data rows after the header", path, line_no + 1);
    return st;
}
