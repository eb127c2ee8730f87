/*
 * Internal: the header of a CSV file whose columns carry units (a survey,
 * a string table; src/units/unit_columns.c): each column the reader wants
 * found by one of its names (any case, any order, other columns ignored),
 * its unit read from the heading as rig exports write it ("md[ft]",
 * "inc (deg)", "md_m", "shear_modulus[GPa]"; none: the reader's unit) and
 * turned into a factor by UDUNITS-2, and the values of a row read through
 * it, each in the reader's unit.
 */
#ifndef STICKSLIP_UNIT_COLUMNS_H
#define STICKSLIP_UNIT_COLUMNS_H

#include <stddef.h>

#include "stickslip/core/status.h"

#define SS_UNIT_COLUMNS_MAX 8
#define SS_UNIT_FIELDS_MAX 64

/* A column a reader wants: up to three names (unused ones NULL) and the
 * unit its values are wanted in ("" for a text column). */
typedef struct ss_unit_column {
    const char *names[3];
    const char *unit;
} ss_unit_column;

typedef struct ss_unit_header {
    const char *key, *path; /* err->key of every error, and the file for messages */
    size_t line;            /* the header's line */
    size_t fields;          /* in the header */
    int col[SS_UNIT_COLUMNS_MAX];      /* the field of each wanted column, -1: absent */
    double factor[SS_UNIT_COLUMNS_MAX]; /* from its unit to the wanted one */
    char heading[SS_UNIT_COLUMNS_MAX][48];
} ss_unit_header;

/* Reads the header `line` (split in place) for the n <= SS_UNIT_COLUMNS_MAX
 * columns wanted. SS_ERR_INPUT "PATH:LINE: ..." for too many fields, a
 * column given twice, or a unit unknown or of another dimension; the
 * caller checks which columns it needs. */
int ss_unit_header_read(ss_unit_header *h, const ss_unit_column *wanted, int n, char *line, const char *key,
                        const char *path, size_t line_no, ss_error *err);
/* The value of wanted column c in a row of `fields` (split by ss_csv_split
 * from the line line_no), in the wanted unit; SS_ERR_INPUT naming the
 * heading for a field that is no finite number. */
int ss_unit_header_value(const ss_unit_header *h, int c, char **fields, size_t line_no, double *v, ss_error *err);

/* A whole file of that kind: its header read for the wanted columns and
 * handed to `header` (which checks the columns it needs), then each row
 * split into the header's count of fields (else "PATH:LINE: N fields,
 * expected M as in the header") and handed to `row` with its line. */
typedef struct ss_unit_csv {
    const char *path, *key;           /* the file, and err->key of every error */
    const ss_unit_column *wanted;
    int n_wanted;
    const char *example;              /* a header, for the empty file's error */
    int (*header)(void *user, const ss_unit_header *h, const char *text, ss_error *err);
    int (*row)(void *user, const ss_unit_header *h, char **fields, size_t line, ss_error *err);
    void *user;
} ss_unit_csv;
/* SS_OK (rows read into *rows, the file's lines into *lines), or the first
 * error: the file's, "PATH: empty: no header (EXAMPLE)", or the callbacks'. */
int ss_unit_csv_read(const ss_unit_csv *spec, size_t *rows, size_t *lines, ss_error *err);

#endif
