/*
 * Target "override": the -s SECTION.KEY=VALUE overrides (cli/options.c,
 * apply_override) on top of the embedded paper's case, through
 * cli_load_params. The input is split on newlines, one override per line
 * (at most CLI_MAX_OVERRIDES, as the option parser allows; an empty input is
 * the paper's case alone); a NUL byte ends its line's text, as it would end
 * an argv string.
 */
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "fuzz_common.h"

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    fuzz_init("override");
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    /* Each line in its own allocation, so ASan sees any read past its end. */
    char *lines[CLI_MAX_OVERRIDES];
    cli_common c;
    memset(&c, 0, sizeof c);
    size_t start = 0;
    while (start <= size && c.n_overrides < CLI_MAX_OVERRIDES) {
        const uint8_t *nl = memchr(data + start, '\n', size - start);
        size_t len = nl ? (size_t)(nl - data) - start : size - start;
        if (!nl && len == 0)
            break; /* nothing after the last newline: no more overrides */
        char *line = malloc(len + 1);
        if (!line)
            abort();
        memcpy(line, data + start, len);
        line[len] = '\0';
        lines[c.n_overrides] = line;
        c.overrides[c.n_overrides++] = line;
        start += len + 1;
        if (!nl)
            break;
    }
    ss_params p;
    if (cli_load_params(&c, &p) == CLI_EXIT_OK)
        fuzz_check_params(&p);
    for (size_t i = 0; i < c.n_overrides; i++)
        free(lines[i]);
    return 0;
}
