/*
 * Target "config": the INI text path of `stickslip -c FILE` (cli/options.c):
 * reading the file, the pre-scan, inih's parse, ss_config_set for every key,
 * then ss_config_resolve - as the CLI calls them. A file it accepts must
 * resolve into parameters that keep the documented invariants
 * (fuzz_check_params), and a lumped string into a valid chain.
 */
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
    }
    ss_config_free(&cfg);
    return 0;
}
