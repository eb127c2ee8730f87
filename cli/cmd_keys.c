/* `stickslip keys`: the configuration reference, printed from the one table
 * of settings in the library (src/config/settings.c). */
#include <string.h>

#include "cli.h"

static const char help[] =
    "usage: stickslip keys\n"
    "\n"
    "Lists every configuration key (INI section and key, or -s SECTION.KEY=VALUE), with its unit,\n"
    "default and allowed values. A config file stands alone: keys without a default must be given.\n";

int cli_cmd_keys(int argc, char **argv)
{
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            return cli_print_help("%s", help);
        }
        return cli_fail(CLI_EXIT_INPUT, "keys: unknown option '%.40s' (see stickslip keys --help)", argv[i]);
    }
    printf("%-26s %-10s %-22s %-24s %s\n", "key", "unit", "default", "allowed", "meaning");
    for (size_t i = 0; i < ss_setting_count(); i++) {
        const ss_setting *s = ss_setting_at(i);
        char key[64];
        int numbered = strcmp(s->section, "section") == 0 ||
                       (strcmp(s->section, "survey") == 0 && strcmp(s->name, "file") != 0);
        snprintf(key, sizeof key, "%s%s.%s", s->section, numbered ? ".N" : "", s->name);
        printf("%-26s %-10s %-22s %-24s %s\n", key, *s->unit ? s->unit : "-",
               s->default_value ? s->default_value : "none", s->allowed, s->doc);
    }
    printf("\nEither [section.N], [lumped] or [chain] (node by node, string.model = lumped); either\n"
           "mu_s/mu_k (with bit.radius and bit.wob) or static_torque/kinetic_torque; either\n"
           "damping.ratio or damping.coefficient ([chain] may give its dampers instead). Lists hold\n"
           "whitespace-separated numbers (friction: one case each; chain: one per node or spring, at\n"
           "most 64). Numbers use '.' as decimal point. The lumped string: docs/lumped.md. The\n"
           "distributed string (string.model = distributed) takes [section.N], its well from\n"
           "[survey.N] stations (md, inc, azi; minimum curvature) or survey.file, and needs no\n"
           "damping keys: docs/distributed.md.\n");
    return cli_finish_stdout();
}
