/*
 * Options shared by every subcommand and loading of the configuration: an
 * INI file read with inih (Debian's libinih) after a pre-scan that rejects
 * what inih would silently accept (binary data, over-long lines, repeated
 * sections), or the embedded paper's case; then the -s overrides in order.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"


#define CONFIG_HELP                                                                               \
    "  -c FILE               read the configuration from an INI file (default: the paper's case)\n" \
    "  -s SECTION.KEY=VALUE  set one key on top of it (repeatable), e.g. -s bit.wob=150e3\n" \
    "  --model NAME          pendulum (the seed's, default), lumped or distributed: -s string.model=NAME\n" \
    "  --elements N          elements of the lumped string: -s string.elements=N\n" \
    "  --strict              values far outside what the field uses are errors, not warnings\n" \
    "  --units si|field      output in SI (default: output.units, si) or field units: speeds in rpm,\n" \
    "                        torques in kft.lbf, lengths in ft; JSON stays SI unless given here\n"
#define HELP_HELP "  -h, --help            this help\n"

const char cli_common_help[] = CONFIG_HELP "  --json                machine-readable output on stdout\n" HELP_HELP;
const char cli_config_help[] = CONFIG_HELP HELP_HELP;

int cli_finish_stdout(void)
{
    if (fflush(stdout) != 0 || ferror(stdout))
        return cli_fail(CLI_EXIT_IO, "cannot write to standard output");
    return CLI_EXIT_OK;
}

int cli_print_help(const char *format, const char *options)
{
    printf(format, options);
    return cli_finish_stdout();
}

/* Length of the valid UTF-8 sequence at s (1 to 4), or 0 if it is not one. */
static int utf8_length(const unsigned char *s)
{
    int n = s[0] < 0x80 ? 1 : (s[0] & 0xE0) == 0xC0 ? 2 : (s[0] & 0xF0) == 0xE0 ? 3 : (s[0] & 0xF8) == 0xF0 ? 4 : 0;
    if (n == 2 && s[0] < 0xC2)
        return 0; /* overlong */
    for (int k = 1; k < n; k++)
        if ((s[k] & 0xC0) != 0x80)
            return 0;
    return n;
}

int cli_fail(int status, const char *fmt, ...)
{
    /* One line, whatever the user's text holds: control characters and
     * bytes that are not UTF-8 are shown as '?'. */
    char msg[1024], clean[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    size_t j = 0;
    for (const unsigned char *p = (const unsigned char *)msg; *p && j + 5 < sizeof clean;) {
        int n = utf8_length(p);
        if (n == 1 && (*p < 0x20 || *p == 0x7f))
            n = 0;
        if (n == 0) {
            clean[j++] = '?';
            p++;
        } else {
            memcpy(clean + j, p, (size_t)n);
            j += (size_t)n;
            p += n;
        }
    }
    clean[j] = '\0';
    fprintf(stderr, "stickslip: %s\n", clean);
    return status;
}

int cli_common_option(cli_common *c, int argc, char **argv, int *i)
{
    const char *a = argv[*i];
    if (strcmp(a, "-h") == 0 || strcmp(a, "--help") == 0) {
        c->help = 1;
        return 1;
    }
    if (strcmp(a, "--json") == 0) {
        c->json = 1;
        return 1;
    }
    if (strcmp(a, "--strict") == 0) {
        c->strict = 1;
        return 1;
    }
    if (strcmp(a, "--units") == 0) {
        if (*i + 1 >= argc || !cli_units_known(argv[*i + 1])) {
            cli_fail(CLI_EXIT_INPUT, "option --units %.40s: must be si or field", *i + 1 < argc ? argv[*i + 1] : "");
            return -1;
        }
        c->units = argv[++*i];
        return 1;
    }
    if (strcmp(a, "--model") == 0 || strcmp(a, "--elements") == 0) {
        /* Shorthands for -s string.model=NAME and -s string.elements=N, in
         * their place among the overrides. */
        if (*i + 1 >= argc) {
            cli_fail(CLI_EXIT_INPUT, "option %s needs a value (%s)", a,
                     a[2] == 'm' ? "pendulum or lumped" : "a whole number of elements");
            return -1;
        }
        if (c->n_overrides == CLI_MAX_OVERRIDES) {
            cli_fail(CLI_EXIT_INPUT, "more than %d -s overrides", CLI_MAX_OVERRIDES);
            return -1;
        }
        char *buf = a[2] == 'm' ? c->model_override : c->elements_override;
        const char *v = argv[++*i];
        if (strlen(v) > 60) {
            cli_fail(CLI_EXIT_INPUT, "option %s: value of %zu characters is too long", a, strlen(v));
            return -1;
        }
        snprintf(buf, sizeof c->model_override, "string.%s=%s", a[2] == 'm' ? "model" : "elements", v);
        c->overrides[c->n_overrides++] = buf;
        return 1;
    }
    if (strcmp(a, "-c") == 0 || strcmp(a, "-s") == 0 || strcmp(a, "-o") == 0) {
        if (*i + 1 >= argc) {
            cli_fail(CLI_EXIT_INPUT, "option %s needs a value", a);
            return -1;
        }
        const char *v = argv[++*i];
        if (a[1] == 'c') {
            if (c->config_path) {
                cli_fail(CLI_EXIT_INPUT, "option -c given twice: one config file stands alone");
                return -1;
            }
            c->config_path = v;
        } else if (a[1] == 'o') {
            c->output = v;
        } else {
            if (c->n_overrides == CLI_MAX_OVERRIDES) {
                cli_fail(CLI_EXIT_INPUT, "more than %d -s overrides", CLI_MAX_OVERRIDES);
                return -1;
            }
            c->overrides[c->n_overrides++] = v;
        }
        return 1;
    }
    return 0;
}

int cli_parse_simple(const char *cmd, int argc, char **argv, const char *help, cli_common *c)
{
    memset(c, 0, sizeof *c);
    for (int i = 1; i < argc; i++) {
        int r = cli_common_option(c, argc, argv, &i);
        if (r < 0)
            return CLI_EXIT_INPUT;
        if (r == 0)
            return cli_fail(CLI_EXIT_INPUT, "%s: unknown option '%.40s' (see stickslip %s --help)", cmd, argv[i], cmd);
    }
    if (c->help)
        return cli_print_help(help, cli_common_help);
    if (c->output)
        return cli_fail(CLI_EXIT_INPUT, "%s: -o is not an option of %s", cmd, cmd);
    return -1;
}

int cli_number_option(int argc, char **argv, int *i, double *value)
{
    const char *name = argv[*i];
    if (*i + 1 >= argc)
        return cli_fail(CLI_EXIT_INPUT, "option %s needs a value", name);
    const char *text = argv[++*i];
    ss_error err;
    if (ss_number_parse(text, value, &err))
        return cli_fail(CLI_EXIT_INPUT, "option %s = '%.40s': %s", name, text, err.message);
    return 0;
}

int cli_parse_times(const char *option, const char *text, double *t, size_t max, size_t *n)
{
    *n = 0;
    const char *p = text;
    while (*p) {
        char *end;
        double v = strtod(p, &end);
        if (end == p || !isfinite(v) || v < 0.0 || (*end != ',' && *end != '\0'))
            return cli_fail(CLI_EXIT_INPUT, "%s '%.40s': must be times in s >= 0 separated by commas", option, text);
        if (*n == max)
            return cli_fail(CLI_EXIT_INPUT, "%s: at most %zu times", option, max);
        if (*n && !(v > t[*n - 1]))
            return cli_fail(CLI_EXIT_INPUT, "%s '%.40s': times must increase", option, text);
        t[(*n)++] = v;
        p = *end ? end + 1 : end;
        if (*end == ',' && !*p)
            return cli_fail(CLI_EXIT_INPUT, "%s '%.40s': a time is missing after the last comma", option, text);
    }
    if (*n == 0)
        return cli_fail(CLI_EXIT_INPUT, "%s needs at least one time (s)", option);
    return 0;
}

int cli_is_paper_default(const cli_common *c)
{
    return !c->config_path && c->n_overrides == 0;
}

/* ---- the INI file (ss_config_load_file) ---- */

static int load_file(const char *path, ss_config *cfg)
{
    ss_error err;
    if (ss_config_load_file(cfg, path, &err))
        return cli_fail(err.status == SS_ERR_IO || err.status == SS_ERR_NOMEM ? CLI_EXIT_IO : CLI_EXIT_INPUT, "%s",
                        err.message);
    return 0;
}

static int apply_override(ss_config *cfg, const char *text)
{
    const char *eq = strchr(text, '=');
    if (!eq || eq == text)
        return cli_fail(CLI_EXIT_INPUT, "-s '%.60s': expected SECTION.KEY=VALUE, e.g. -s bit.wob=150e3", text);
    char key[256];
    size_t klen = (size_t)(eq - text);
    while (klen && (text[klen - 1] == ' ' || text[klen - 1] == '\t'))
        klen--;
    if (klen >= sizeof key)
        return cli_fail(CLI_EXIT_INPUT, "-s: key too long");
    memcpy(key, text, klen);
    key[klen] = '\0';
    const char *value = eq + 1;
    while (*value == ' ' || *value == '\t')
        value++;
    ss_error err;
    if (ss_config_set(cfg, key, value, &err))
        return cli_fail(err.status == SS_ERR_IO || err.status == SS_ERR_NOMEM ? CLI_EXIT_IO : CLI_EXIT_INPUT, "-s: %s",
                        err.message);
    return 0;
}

/* The warnings of the first config a command loads (a command may load it
 * again: map, critical), for cli_flush_warnings. */
#define CLI_MAX_WARNINGS 8
static ss_config_warning pending[CLI_MAX_WARNINGS];
static size_t pending_count;
static int pending_taken;

/* The config's plausibility warnings (ss_config_warnings): kept for the
 * end of the command, or with --strict the first is the error. */
static int warn_implausible(const cli_common *c, const ss_config *cfg)
{
    ss_config_warning w[CLI_MAX_WARNINGS];
    size_t n = ss_config_warnings(cfg, w, CLI_MAX_WARNINGS);
    if (n && c->strict)
        return cli_fail(CLI_EXIT_INPUT, "%s%s%s (--strict)", c->config_path ? c->config_path : "",
                        c->config_path ? ": " : "", w[0].message);
    if (!pending_taken) {
        pending_taken = 1;
        pending_count = n;
        memcpy(pending, w, (n < CLI_MAX_WARNINGS ? n : CLI_MAX_WARNINGS) * sizeof *w);
    }
    return 0;
}

int cli_flush_warnings(int status)
{
    if (status != 0)
        return status;
    for (size_t i = 0; i < pending_count && i < CLI_MAX_WARNINGS; i++)
        fprintf(stderr, "stickslip: warning: %s\n", pending[i].message);
    if (pending_count > CLI_MAX_WARNINGS)
        fprintf(stderr, "stickslip: warning: and %zu more values far outside what the field uses\n",
                pending_count - CLI_MAX_WARNINGS);
    return status;
}

int cli_load_config(const cli_common *c, ss_config **out)
{
    ss_config *cfg = ss_config_create();
    if (!cfg)
        return cli_fail(CLI_EXIT_IO, "out of memory");
    ss_error err;
    int st = 0;
    if (c->config_path)
        st = load_file(c->config_path, cfg);
    else if (ss_config_load_paper(cfg, &err))
        st = cli_fail(CLI_EXIT_INPUT, "embedded default: %s", err.message);
    for (size_t i = 0; !st && i < c->n_overrides; i++)
        st = apply_override(cfg, c->overrides[i]);
    if (!st)
        st = warn_implausible(c, cfg);
    if (!st) {
        /* the output's unit system: --units, else output.units (validated when set) */
        const char *units = c->units ? c->units : ss_config_name_value(cfg, "output.units");
        cli_units_select(units ? units : "si", c->units != NULL);
    }
    if (st)
        ss_config_free(&cfg);
    *out = cfg;
    return st;
}

int cli_load_case(const cli_common *c, double case_no, ss_config **cfg, ss_params *params)
{
    int st = cli_load_config(c, cfg);
    if (!st)
        st = cli_resolve(c, *cfg, params);
    if (!st && !(case_no >= 1 && case_no <= (double)params->n_cases && case_no == floor(case_no)))
        st = cli_fail(CLI_EXIT_INPUT, "--case %g: must be a whole number from 1 to %zu", case_no, params->n_cases);
    if (st)
        ss_config_free(cfg);
    return st;
}

int cli_config_fail(const cli_common *c, const ss_error *err)
{
    return cli_fail(err->status == SS_ERR_NOMEM || err->status == SS_ERR_IO ? CLI_EXIT_IO : CLI_EXIT_INPUT, "%s%s%s",
                    c->config_path ? c->config_path : "", c->config_path ? ": " : "", err->message);
}

int cli_resolve(const cli_common *c, const ss_config *cfg, ss_params *params)
{
    ss_error err;
    return ss_config_resolve(cfg, params, &err) ? cli_config_fail(c, &err) : 0;
}

int cli_load_params(const cli_common *c, ss_params *params)
{
    ss_config *cfg = NULL;
    int st = cli_load_config(c, &cfg);
    if (!st)
        st = cli_resolve(c, cfg, params);
    ss_config_free(&cfg);
    return st;
}

void cli_case_label(const ss_params *p, size_t i, char *out, size_t size)
{
    if (p->friction_from_torques)
        snprintf(out, size, "T_S = %.6g N m", p->static_torque[i]);
    else
        snprintf(out, size, "mu_S = %.6g", p->mu_s[i]);
}
