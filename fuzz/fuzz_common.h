/*
 * Shared pieces of the libFuzzer targets (fuzz/README.md): a file that holds
 * the current input (the CLI's readers take a path), quiet stdio stderr, and
 * checks on what the readers accept.
 */
#ifndef STICKSLIP_FUZZ_COMMON_H
#define STICKSLIP_FUZZ_COMMON_H

#include <stddef.h>
#include <stdint.h>

#include "stickslip.h"

/* Creates the input file (a memfd, else an unlinked-at-exit temp file) and,
 * unless FUZZ_VERBOSE is set to something other than 0, points the stdio
 * stream stderr at /dev/null so that the CLI's error lines (cli_fail) do not
 * flood the output. libFuzzer and the sanitizers write to descriptor 2
 * directly and still show. */
void fuzz_init(const char *name);

/* Replaces the file's contents with data; returns its path. */
const char *fuzz_file_write(const uint8_t *data, size_t size);

/* Reports a broken invariant on descriptor 2 and aborts (libFuzzer saves the
 * input as a crash). */
void fuzz_fail(const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 1, 2), noreturn))
#endif
    ;

/* What ss_config_resolve promises on success (config.h, system.h). */
void fuzz_check_params(const ss_params *p);

#endif
