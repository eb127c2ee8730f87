/*
 * Target "config": the INI text path of `stickslip -c FILE` (cli/options.c):
 * reading the file, the pre-scan, inih's parse, ss_config_set for every key,
 * then ss_config_resolve - all through cli_load_params, as the CLI calls it.
 * A file it accepts must resolve into parameters that keep the documented
 * invariants (fuzz_check_params).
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
    if (cli_load_params(&c, &p) == CLI_EXIT_OK)
        fuzz_check_params(&p);
    return 0;
}
