/*
 * Output files that are never left half-written: a regular file is written
 * under a temporary name in the same folder and renamed over the target
 * only when complete; a device, a pipe or "-" (stdout) is written in place.
 */
#ifndef STICKSLIP_CLI_OUTPUT_H
#define STICKSLIP_CLI_OUTPUT_H

#include <stdio.h>

typedef struct cli_output {
    FILE *fp;
    char path[4096];     /* the target */
    char tmp_path[4096]; /* the temporary file, "" when writing in place */
    int is_stdout;
} cli_output;

/* 0, or CLI_EXIT_IO with the error reported on stderr. */
int cli_output_open(cli_output *out, const char *path);
/* Flushes and closes; renames the temporary into place. 0 or CLI_EXIT_IO. */
int cli_output_commit(cli_output *out);
/* Closes and removes the temporary; the target is left untouched. */
void cli_output_abort(cli_output *out);

/* The end of a CSV history written to out (cli/history.c): rs is the run's
 * status, err its error. Too many rows or a failed run discard the file; a
 * write error is reported; else the file is committed. Exit status. */
struct ss_error;
int cli_history_finish(cli_output *out, const char *path, int too_many, int rs, const struct ss_error *err);

#endif
