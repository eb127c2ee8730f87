/* Formatting of error reports into the caller's ss_error (see error.h). */
#include "core/error.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

int ss_error_set(ss_error *err, int status, const char *key, const char *fmt, ...)
{
    if (err) {
        va_list ap;
        err->status = status;
        snprintf(err->key, sizeof err->key, "%s", key ? key : "");
        va_start(ap, fmt);
        vsnprintf(err->message, sizeof err->message, fmt, ap);
        va_end(ap);
    }
    return status;
}
