/*
 * Locale-independent parsing of a decimal number, shared by the config
 * reader, the CLI and every file reader of the library (a well survey CSV):
 * it lives in core so that any folder may use it.
 */
#ifndef STICKSLIP_NUMBER_H
#define STICKSLIP_NUMBER_H

#include "stickslip/core/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Parses a number as a config value: C syntax of a decimal floating
 * constant, whatever the locale; finite; surrounding blanks allowed.
 * 0 on success, SS_ERR_INPUT if not (err->message says why, without key). */
int ss_number_parse(const char *text, double *value, ss_error *err);
/* The decimal number that text starts with (leading spaces skipped), and in
 * *rest what follows it, spaces skipped ("9850 ft": 9850 and "ft"). */
int ss_number_parse_prefix(const char *text, double *value, const char **rest, ss_error *err);

#ifdef __cplusplus
}
#endif
#endif
