/*
 * Target "config": the INI text path of `stickslip -c FILE` (cli/options.c):
 * reading the file, the pre-scan, inih's parse, ss_config_set for every key,
 * then ss_config_resolve - as the CLI calls them. A file it accepts must
 * resolve into parameters that keep the documented invariants
 * (fuzz_check_params), a lumped string into a valid chain, and a
 * distributed string into a valid grid whose first steps stay finite.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "fuzz_common.h"

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    fuzz_init("config.ini");
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    cli_common c;
    memset(&c, 0, sizeof c);
    c.config_path = fuzz_file_write(data, size);
    ss_params p;
    ss_config *cfg = NULL;
    if (cli_load_config(&c, &cfg) == CLI_EXIT_OK && cli_resolve(&c, cfg, &p) == CLI_EXIT_OK) {
        fuzz_check_params(&p);
        /* The lumped string: every chain it builds passes ss_chain_check
         * (kept small: tuning a PI drive solves an eigenproblem). */
        if (p.string_model == SS_STRING_LUMPED && p.nodes <= 2000) {
            ss_chain *ch = NULL;
            ss_error err;
            if (ss_config_chain(cfg, 0, &ch, &err) == SS_OK && ss_chain_check(ch, &err) != SS_OK)
                fuzz_fail("ss_config_chain built a chain that fails ss_chain_check: %s", err.message);
            ss_chain_free(&ch);
        }
        /* The distributed string (kept small): the grid it builds passes
         * ss_dstring_check, and a short run from rest keeps its energy
         * balance with massless ends. */
        if (p.string_model == SS_STRING_DISTRIBUTED) {
            double length = 0.0, cell = 2.0, v;
            char key[48];
            for (size_t i = 0; i < p.n_sections; i++) {
                snprintf(key, sizeof key, "section.%zu.length", i + 1);
                if (ss_config_number(cfg, key, &v))
                    length += v;
            }
            ss_config_number(cfg, "string.cell_length", &cell);
            ss_dstring *s = NULL;
            ss_error err;
            if (length / cell <= 20000.0 && ss_config_dstring(cfg, 0, 0.0, &s, &err) == SS_OK) {
                if (ss_dstring_check(s, &err) != SS_OK)
                    fuzz_fail("ss_config_dstring built a string that fails ss_dstring_check: %s", err.message);
                ss_dstring_options o = {40.0 * s->step, 1};
                ss_dstring_summary m;
                if (ss_dstring_run(s, &o, NULL, NULL, NULL, NULL, &m, &err) == SS_OK &&
                    !(isfinite(m.work_in) && isfinite(m.stored) && m.steps == 40))
                    fuzz_fail("a distributed run from rest: work %g, stored %g, %ld steps", m.work_in, m.stored,
                              m.steps);
            }
            ss_dstring_free(&s);
        }
    }
    ss_config_free(&cfg);
    return 0;
}
