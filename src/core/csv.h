/*
 * Internal: the line reader every CSV file of the library shares (a survey,
 * a string table): lines of at most SS_CSV_LINE - 1 characters, blanks
 * around lines and fields, CR line ends, blank lines and '#' comment lines
 * allowed; a NUL byte or an over-long line is one SS_ERR_INPUT line
 * "PATH:LINE: ...", a read error SS_ERR_IO. Fields are split at commas.
 */
#ifndef STICKSLIP_CSV_H
#define STICKSLIP_CSV_H

#include <stddef.h>
#include <stdio.h>

#include "stickslip/core/status.h"

#define SS_CSV_LINE 512

typedef struct ss_csv {
    const char *path;
    const char *key; /* err->key of its errors ("survey", "string.file") */
    FILE *fp;
    size_t line;     /* of the line last read */
    char buf[SS_CSV_LINE];
} ss_csv;

/* SS_OK, or SS_ERR_IO naming the file. */
int ss_csv_open(ss_csv *c, const char *path, const char *key, ss_error *err);
void ss_csv_close(ss_csv *c);
/* The next line that holds something (trimmed; comments and blank lines
 * skipped): 1 with *line in c's buffer, 0 at the end, or an error. */
int ss_csv_next(ss_csv *c, char **line, ss_error *err);
/* Splits line at commas into trimmed fields (at most max kept); the number
 * of fields, which may exceed max. */
size_t ss_csv_split(char *line, char **field, size_t max);

#endif
