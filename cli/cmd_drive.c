/*
 * `stickslip drive`: the top drive seen from the string (issue 13). Over a
 * log-spaced range of frequencies, the drive's impedance Z(omega) and its
 * reflection coefficient r = (zeta - Z) / (zeta + Z)
 * (include/stickslip/control/impedance.h) for the configured controller
 * and string (ss_config_drive_facts), the string's first modes (drive held,
 * bit free) and |r| there; as text, JSON, or a figure (--image, drawn by
 * the plotting module: drive_plot.h).
 */
#include <cjson/cJSON.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "drive_plot.h"

static const char help[] =
    "usage: stickslip drive [OPTIONS]\n"
    "\n"
    "The top drive's impedance Z (torque per unit speed it opposes to the string at frequency f) and\n"
    "its reflection coefficient r = (zeta - Z) / (zeta + Z) of a torsional wave coming up the string,\n"
    "zeta the string's impedance at the top (J_p sqrt(G rho) of the top section; sqrt(k0 J1) for\n"
    "[chain]). PI: Z = kp + i (omega J - ki / omega); torque: Z = i omega J (|r| = 1); speed (and the\n"
    "pendulum's rotary table): Z infinite, r = -1. drive.damping is not part of Z. The string's first\n"
    "modes are its natural frequencies with the drive held and the bit free (params --model lumped).\n"
    "JSON keys: string_model, drive_mode, string_impedance_Nms_per_rad, drive_inertia_kg_m2,\n"
    "drive_kp_Nms_per_rad, drive_ki_Nm_per_rad, natural_frequencies_rad_s, natural_frequencies_hz,\n"
    "first_mode: {frequency_hz, omega_rad_s, reflection_magnitude, reflection_phase_deg},\n"
    "points: [{frequency_hz, omega_rad_s, impedance_re_Nms_per_rad, impedance_im_Nms_per_rad,\n"
    "impedance_ratio, reflection_re, reflection_im, reflection_magnitude, reflection_phase_deg}]\n"
    "(null where infinite or undefined). Frequencies are in Hz and rad/s whatever --units.\n"
    "\n"
    "options:\n"
    "  --from F              lowest frequency in Hz (default 0.01)\n"
    "  --to F                highest frequency in Hz (default 10 times the first mode)\n"
    "  --points N            frequencies, log-spaced (default 200, 2 to 100000)\n"
    "  --image FILE          also draw |r| and |Z|/zeta against frequency (.svg, .png, .pdf)\n"
    "  --size WxH, --dpi N   the image's page in px at 96 dpi and a PNG's resolution (plot --help)\n"
    "%s";

static const double pi = 3.14159265358979323846;

static const char *model_name(int model)
{
    return model == SS_STRING_LUMPED ? "lumped" : model == SS_STRING_DISTRIBUTED ? "distributed" : "pendulum";
}

typedef struct drive_options {
    double from, to; /* Hz; to NAN: 10 times the first mode */
    long points;
    const char *image;
    plot_format image_format;
    int page_given, dpi_given;
} drive_options;

/* One frequency's values. */
typedef struct drive_point {
    double f, omega, z_re, z_im, r_re, r_im, r_mag;
} drive_point;

/* arg (re + i im) in degrees, (-180, 180]; NAN at 0, where it has none. */
static double degrees(double re, double im)
{
    if (re == 0.0 && im == 0.0)
        return NAN;
    double a = atan2(im, re) * 180.0 / pi;
    return a == -180.0 ? 180.0 : a + 0.0; /* no -0 */
}

/* ", arg r 12.5 deg", or " (nothing reflected)" when r = 0. */
static void print_phase(double re, double im)
{
    double a = degrees(re, im);
    if (isnan(a))
        printf(" (nothing reflected)");
    else
        printf(", arg r %.4g deg", a);
}

static int parse_frequency(int argc, char **argv, int *i, double *v)
{
    const char *name = argv[*i];
    if (*i + 1 >= argc)
        return cli_fail(CLI_EXIT_INPUT, "option %s needs a frequency in Hz (a number > 0)", name);
    const char *text = argv[*i + 1];
    ss_error err;
    if (ss_number_parse(text, v, &err) || !(*v > 0.0) || !isfinite(*v))
        return cli_fail(CLI_EXIT_INPUT, "option %s = '%.40s': must be a frequency in Hz, a finite number > 0", name,
                        text);
    ++*i;
    return 0;
}

static int parse_options(int argc, char **argv, cli_common *c, drive_options *o)
{
    memset(c, 0, sizeof *c);
    *o = (drive_options){0.01, NAN, 200, NULL, PLOT_PNG, 0, 0};
    for (int i = 1; i < argc; i++) {
        int r = cli_common_option(c, argc, argv, &i);
        if (r < 0)
            return CLI_EXIT_INPUT;
        if (r == 1)
            continue;
        const char *a = argv[i];
        int st = 0;
        if (strcmp(a, "--from") == 0) {
            st = parse_frequency(argc, argv, &i, &o->from);
        } else if (strcmp(a, "--to") == 0) {
            st = parse_frequency(argc, argv, &i, &o->to);
        } else if (strcmp(a, "--points") == 0) {
            const char *text = i + 1 < argc ? argv[i + 1] : "";
            char *end;
            long n = strtol(text, &end, 10);
            if (i + 1 >= argc || end == text || *end || n < 2 || n > 100000)
                return cli_fail(CLI_EXIT_INPUT, "option --points = '%.40s': must be a whole number from 2 to 100000",
                                text);
            o->points = n;
            i++;
        } else if (strcmp(a, "--image") == 0) {
            if (i + 1 >= argc)
                return cli_fail(CLI_EXIT_INPUT, "option --image needs a file name ending in .svg, .png or .pdf");
            const char *v = argv[++i];
            const char *dot = strrchr(v, '.');
            if (!dot || plot_format_parse(dot + 1, &o->image_format))
                return cli_fail(CLI_EXIT_INPUT, "--image '%.60s': the name must end in .svg, .png or .pdf", v);
            o->image = v;
        } else if (strcmp(a, "--size") == 0 || strcmp(a, "--dpi") == 0) {
            o->page_given = 1;
            o->dpi_given |= a[2] == 'd';
            if (cli_page_option(argc, argv, &i) < 0)
                return CLI_EXIT_INPUT;
        } else {
            return cli_fail(CLI_EXIT_INPUT, "drive: unknown option '%.40s' (see stickslip drive --help)", a);
        }
        if (st)
            return st;
    }
    if (c->help)
        return -2;
    if (o->page_given && !o->image)
        return cli_fail(CLI_EXIT_INPUT, "drive: --size and --dpi are the page of --image FILE");
    if (o->dpi_given && o->image_format != PLOT_PNG)
        return cli_fail(CLI_EXIT_INPUT, "--dpi: the resolution of a PNG; %s is drawn to scale (--size sets its page)",
                        plot_format_name(o->image_format));
    return -1;
}

/* Z and r at angular frequency omega (rad/s), f = omega / (2 pi) in Hz. */
static int evaluate(const ss_drive_facts *facts, double omega, double f, drive_point *p)
{
    ss_error err;
    p->f = f;
    p->omega = omega;
    if (ss_drive_impedance(&facts->drive, facts->drive_inertia, p->omega, &p->z_re, &p->z_im, &err) ||
        ss_drive_reflection(&facts->drive, facts->drive_inertia, facts->impedance, p->omega, &p->r_re, &p->r_im,
                            &p->r_mag, &err))
        return cli_fail(CLI_EXIT_INPUT, "drive: %s", err.message);
    return 0;
}

static double impedance_ratio(const drive_point *p, double zeta)
{
    return isinf(p->z_re) || isinf(p->z_im) ? INFINITY : hypot(p->z_re, p->z_im) / zeta;
}

static void print_gain(const char *label, double v, const char *unit)
{
    if (isfinite(v))
        printf("  %-22s %-10.5g %s\n", label, v, unit);
    else
        printf("  %-22s -\n", label);
}

static void print_text(const ss_drive_facts *fa, const drive_point *pts, size_t n, const drive_point *first)
{
    int pi_mode = ss_drive_is_pi(&fa->drive), speed = fa->drive.mode == SS_DRIVE_SPEED;
    int ztorque = fa->drive.mode == SS_DRIVE_ZTORQUE;
    printf("Top drive impedance and reflection, r = (zeta - Z) / (zeta + Z)\n");
    printf("  string                 %s%s\n", model_name(fa->string_model),
           fa->string_model == SS_STRING_PENDULUM ? " (its rotary table imposes the speed)" : "");
    printf("  controller             %s", ss_drive_mode_name(fa->drive.mode));
    printf(ztorque   ? " (Z = (i omega J + C) / (1 + C k F / zeta), C = kp - i ki / omega, F = HP LP)\n"
           : pi_mode ? " (Z = kp + i (omega J - ki / omega))\n"
           : speed   ? " (Z infinite: r = -1)\n"
                     : " (Z = i omega J: |r| = 1)\n");
    printf("  string impedance zeta  %-10.5g N m s/rad\n", fa->impedance);
    print_gain("drive inertia J", speed ? NAN : fa->drive_inertia, "kg m^2");
    print_gain("kp", pi_mode ? fa->drive.kp : NAN, "N m s/rad");
    print_gain("ki", pi_mode ? fa->drive.ki : NAN, "N m/rad");
    if (ztorque) {
        print_gain("ZTorque gain k", fa->drive.ztorque.gain, "");
        print_gain("high-pass period", fa->drive.ztorque.highpass, "s");
        print_gain("low-pass period", fa->drive.ztorque.lowpass, "s");
    }
    printf("  first modes            ");
    for (size_t k = 0; k < fa->n_modes; k++)
        printf("%s%.5g", k ? ", " : "", fa->modes[k] / (2.0 * pi));
    printf(" Hz (");
    for (size_t k = 0; k < fa->n_modes; k++)
        printf("%s%.5g", k ? ", " : "", fa->modes[k]);
    printf(" rad/s; drive held, bit free)\n");
    if (first) {
        printf("  at the first mode      |r| %.3g", first->r_mag);
        print_phase(first->r_re, first->r_im);
        printf("\n");
    }
    printf("\n  %10s  %10s  %11s  %9s  %11s\n", "f (Hz)", "|Z|/zeta", "arg Z (deg)", "|r|", "arg r (deg)");
    size_t every = n > 20 ? (n + 19) / 20 : 1;
    for (size_t i = 0; i < n; i++) {
        if (i % every && i + 1 != n)
            continue;
        const drive_point *p = &pts[i];
        double ratio = impedance_ratio(p, fa->impedance);
        char ratio_text[32], arg_text[32], phase_text[32];
        double phase = degrees(p->r_re, p->r_im);
        snprintf(phase_text, sizeof phase_text, isnan(phase) ? "-" : "%.4g", phase);
        if (isinf(ratio)) {
            snprintf(ratio_text, sizeof ratio_text, "inf");
            snprintf(arg_text, sizeof arg_text, "-");
        } else {
            snprintf(ratio_text, sizeof ratio_text, "%.4g", ratio);
            snprintf(arg_text, sizeof arg_text, "%.4g", degrees(p->z_re, p->z_im));
        }
        printf("  %10.4g  %10s  %11s  %9.4f  %11s\n", p->f, ratio_text, arg_text, p->r_mag, phase_text);
    }
}

static cJSON *json_of(const ss_drive_facts *fa, const drive_point *pts, size_t n, const drive_point *first)
{
    int pi_mode = ss_drive_is_pi(&fa->drive);
    cJSON *root = cJSON_CreateObject();
    cJSON_AddStringToObject(root, "string_model", model_name(fa->string_model));
    cJSON_AddStringToObject(root, "drive_mode", ss_drive_mode_name(fa->drive.mode));
    cli_json_number(root, "string_impedance_Nms_per_rad", fa->impedance);
    cli_json_number(root, "drive_inertia_kg_m2", fa->drive.mode == SS_DRIVE_SPEED ? NAN : fa->drive_inertia);
    cli_json_number(root, "drive_kp_Nms_per_rad", pi_mode ? fa->drive.kp : NAN);
    cli_json_number(root, "drive_ki_Nm_per_rad", pi_mode ? fa->drive.ki : NAN);
    if (fa->drive.mode == SS_DRIVE_ZTORQUE) {
        cli_json_number(root, "ztorque_gain", fa->drive.ztorque.gain);
        cli_json_number(root, "ztorque_highpass_s", fa->drive.ztorque.highpass);
        cli_json_number(root, "ztorque_lowpass_s", fa->drive.ztorque.lowpass);
    }
    /* angular frequencies, not shaft speeds: rad/s whatever --units */
    cJSON *w = cJSON_AddArrayToObject(root, "natural_frequencies_rad_s");
    cJSON *h = cJSON_AddArrayToObject(root, "natural_frequencies_hz");
    for (size_t k = 0; k < fa->n_modes; k++) {
        cJSON_AddItemToArray(w, cli_json_number_item(fa->modes[k]));
        cJSON_AddItemToArray(h, cli_json_number_item(fa->modes[k] / (2.0 * pi)));
    }
    if (first) {
        cJSON *o = cJSON_AddObjectToObject(root, "first_mode");
        cli_json_number(o, "frequency_hz", first->f);
        cli_json_number(o, "omega_rad_s", first->omega);
        cli_json_number(o, "reflection_magnitude", first->r_mag);
        cli_json_number(o, "reflection_phase_deg", degrees(first->r_re, first->r_im));
    } else {
        cJSON_AddNullToObject(root, "first_mode");
    }
    cJSON *a = cJSON_AddArrayToObject(root, "points");
    for (size_t i = 0; i < n; i++) {
        const drive_point *p = &pts[i];
        cJSON *o = cJSON_CreateObject();
        cli_json_number(o, "frequency_hz", p->f);
        cli_json_number(o, "omega_rad_s", p->omega);
        cli_json_number(o, "impedance_re_Nms_per_rad", p->z_re);
        cli_json_number(o, "impedance_im_Nms_per_rad", isinf(p->z_re) ? NAN : p->z_im);
        cli_json_number(o, "impedance_ratio", impedance_ratio(p, fa->impedance));
        cli_json_number(o, "reflection_re", p->r_re);
        cli_json_number(o, "reflection_im", p->r_im);
        cli_json_number(o, "reflection_magnitude", p->r_mag);
        cli_json_number(o, "reflection_phase_deg", degrees(p->r_re, p->r_im));
        cJSON_AddItemToArray(a, o);
    }
    return root;
}

/* The figure: the grid's points with the modes inside its range added in
 * order (a matched drive's dip to |r| = 0 is as narrow as the grid is coarse). */
static int draw(const cli_common *c, const drive_options *o, const ss_drive_facts *fa, const drive_point *pts,
                size_t n)
{
    size_t room = n + SS_DRIVE_FACTS_MODES;
    double *buf = malloc(3 * room * sizeof *buf);
    if (!buf)
        return cli_fail(CLI_EXIT_IO, "out of memory for the figure");
    drive_plot d;
    memset(&d, 0, sizeof d);
    d.frequency_hz = buf;
    d.reflection = buf + room;
    d.impedance_ratio = buf + 2 * room;
    size_t m = 0, k = 0;
    for (size_t i = 0; i < n; i++) {
        drive_point extra;
        while (k < fa->n_modes && fa->modes[k] / (2.0 * pi) < pts[i].f) {
            double f = fa->modes[k] / (2.0 * pi);
            if (i > 0 && !evaluate(fa, fa->modes[k], f, &extra)) {
                buf[m] = f;
                buf[room + m] = extra.r_mag;
                buf[2 * room + m++] = impedance_ratio(&extra, fa->impedance);
            }
            k++;
        }
        buf[m] = pts[i].f;
        buf[room + m] = pts[i].r_mag;
        buf[2 * room + m++] = impedance_ratio(&pts[i], fa->impedance);
    }
    d.n = m;
    for (size_t j = 0; j < fa->n_modes && j < DRIVE_PLOT_MAX_MODES; j++)
        d.modes_hz[d.n_modes++] = fa->modes[j] / (2.0 * pi);
    if (fa->drive.mode == SS_DRIVE_ZTORQUE)
        snprintf(d.title, sizeof d.title, "Top drive: ZTorque, k %.3g, high-pass %.3g s, low-pass %.3g s",
                 fa->drive.ztorque.gain, fa->drive.ztorque.highpass, fa->drive.ztorque.lowpass);
    else if (fa->drive.mode == SS_DRIVE_PI)
        snprintf(d.title, sizeof d.title, "Top drive: PI controller, kp %.5g N m s/rad, ki %.5g N m/rad",
                 fa->drive.kp, fa->drive.ki);
    else if (fa->drive.mode == SS_DRIVE_TORQUE)
        snprintf(d.title, sizeof d.title, "Top drive: constant torque on its inertia (Z = i#gvJ)");
    else
        snprintf(d.title, sizeof d.title, "Top drive: imposed speed (Z infinite, r = -1)");
    char inertia[64] = "";
    if (fa->drive.mode != SS_DRIVE_SPEED)
        snprintf(inertia, sizeof inertia, ", J %.5g kg m#u2#d", fa->drive_inertia);
    snprintf(d.caption, sizeof d.caption, "%.120s, %s string: #gz %.5g N m s/rad%s",
             c->config_path ? c->config_path : "the paper's case", model_name(fa->string_model), fa->impedance, inertia);
    int st = drive_plot_render(&d, o->image_format, o->image);
    free(buf);
    return st;
}

int cli_cmd_drive(int argc, char **argv)
{
    cli_common c;
    drive_options o;
    int st = parse_options(argc, argv, &c, &o);
    if (st == -2)
        return cli_print_help(help, cli_common_help);
    if (st >= 0)
        return st;
    ss_config *cfg = NULL;
    ss_params p;
    st = cli_load_config(&c, &cfg);
    if (!st)
        st = cli_resolve(&c, cfg, &p);
    ss_drive_facts facts;
    if (!st) {
        ss_error err;
        if (ss_config_drive_facts(cfg, 0, &facts, &err))
            st = cli_config_fail(&c, &err);
    }
    ss_config_free(&cfg);
    if (st)
        return st;
    double to = isnan(o.to) ? (facts.n_modes ? 10.0 * facts.modes[0] / (2.0 * pi) : 10.0) : o.to;
    if (!(to > o.from))
        return cli_fail(CLI_EXIT_INPUT, "drive: --from %g Hz must be below --to %g Hz%s", o.from, to,
                        isnan(o.to) ? " (10 times the first mode)" : "");
    size_t n = (size_t)o.points;
    drive_point *pts = malloc((n + 1) * sizeof *pts);
    if (!pts)
        return cli_fail(CLI_EXIT_IO, "out of memory for %zu frequencies", n);
    for (size_t i = 0; !st && i < n; i++) {
        double f = i + 1 == n ? to : o.from * pow(to / o.from, (double)i / (double)(n - 1));
        st = evaluate(&facts, 2.0 * pi * f, f, &pts[i]);
    }
    const drive_point *first = NULL;
    if (!st && facts.n_modes) {
        st = evaluate(&facts, facts.modes[0], facts.modes[0] / (2.0 * pi), &pts[n]);
        first = &pts[n];
    }
    if (!st && o.image)
        st = draw(&c, &o, &facts, pts, n);
    if (!st) {
        if (c.json) {
            st = cli_json_print(json_of(&facts, pts, n, first));
        } else {
            print_text(&facts, pts, n, first);
            st = cli_finish_stdout();
        }
    }
    free(pts);
    return st;
}
