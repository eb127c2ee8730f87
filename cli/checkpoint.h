/*
 * An output that survives an interrupted run (cli/checkpoint.c): the rows go
 * to PATH.partial, flushed after every block, and PATH appears only when the
 * last row is written (renamed into place), so PATH is never half-written.
 * A run started again with --resume reads PATH.partial back, keeps its
 * complete rows when each is the row the run would write there (the caller
 * checks), drops a torn last line, and goes on from there: the finished
 * file is the one an uninterrupted run writes. Standard output has no
 * checkpoint.
 */
#ifndef STICKSLIP_CLI_CHECKPOINT_H
#define STICKSLIP_CLI_CHECKPOINT_H

#include <stdio.h>

typedef struct cli_checkpoint {
    FILE *fp;
    char path[4096], partial[4112];
    int is_stdout;
    long rows; /* rows already in the file (resumed) */
} cli_checkpoint;

/* 1 when `line` (without its '\n') is the row the run writes as row r. */
typedef int (*cli_checkpoint_row_fn)(void *user, long r, const char *line);

/* Opens path ("-" or NULL: standard output) and writes header (with its
 * '\n') unless resuming; resume: PATH.partial's header must be `header`,
 * its rows are checked with fn. 0 or the exit status (reported). A
 * finished PATH with resume is status 0 with *done set (nothing to do). */
int cli_checkpoint_open(cli_checkpoint *c, const char *path, const char *header, int resume, long max_rows,
                        cli_checkpoint_row_fn fn, void *user, int *done);
/* Appends a block of whole rows and flushes; 0 or CLI_EXIT_IO (reported). */
int cli_checkpoint_write(cli_checkpoint *c, const char *text, size_t len);
/* Closes and renames PATH.partial to PATH; 0 or CLI_EXIT_IO (reported). */
int cli_checkpoint_commit(cli_checkpoint *c);
/* Closes, keeping PATH.partial for a --resume. */
void cli_checkpoint_close(cli_checkpoint *c);

#endif
