/*
 * Target "number": ss_number_parse, the parser of every config number (and
 * of the CSV reader's fields). What it accepts must be a finite double
 * written with decimal digits only (no hex, inf or nan: config.h), and
 * cli_format_double (cli/format.c, the CSV writer) must give text that
 * reads back as the same double. The first 8 bytes are also taken as the
 * bits of a double and put through the same round trip.
 */
#include <math.h>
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
    fuzz_init("number");
    return 0;
}

static void round_trip(double v)
{
    char text[64];
    memset(text, 'x', sizeof text);
    size_t len = cli_format_double(text, sizeof text, v);
    if (len >= sizeof text || strlen(text) != len)
        fuzz_fail("cli_format_double(%a): length %zu, text '%.63s'", v, len, text);
    double back;
    ss_error err;
    if (ss_number_parse(text, &back, &err))
        fuzz_fail("cli_format_double(%a) = '%s' does not parse: %s", v, text, err.message);
    if (!(back == v))
        fuzz_fail("cli_format_double(%a) = '%s' reads back as %a", v, text, back);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *text = malloc(size + 1);
    if (!text)
        abort();
    memcpy(text, data, size);
    text[size] = '\0';
    double v;
    ss_error err;
    if (ss_number_parse(text, &v, &err) == 0) {
        if (!isfinite(v))
            fuzz_fail("'%s' accepted as %g", text, v);
        for (const char *p = text; *p; p++)
            if (!strchr("0123456789+-.eE \t\n\v\f\r", *p))
                fuzz_fail("'%s' accepted although it holds '%c'", text, *p);
        round_trip(v);
    } else if (err.status != SS_ERR_INPUT || !err.message[0]) {
        fuzz_fail("'%.60s' rejected with status %d, message '%s'", text, err.status, err.message);
    }
    free(text);
    if (size >= sizeof(double)) {
        double bits;
        memcpy(&bits, data, sizeof bits);
        if (isfinite(bits))
            round_trip(bits);
    }
    return 0;
}
