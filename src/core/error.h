/* Internal: filling the caller's ss_error with a formatted one-line message. */
#ifndef STICKSLIP_ERROR_H
#define STICKSLIP_ERROR_H

#include "stickslip/core/status.h"

#if defined(__GNUC__)
#define SS_PRINTF(a, b) __attribute__((format(printf, a, b)))
#else
#define SS_PRINTF(a, b)
#endif

/* Fills err (if not NULL) and returns status, so callers can write
 * `return ss_error_set(err, SS_ERR_INPUT, key, "...", ...);`. */
int ss_error_set(ss_error *err, int status, const char *key, const char *fmt, ...) SS_PRINTF(4, 5);

#endif
