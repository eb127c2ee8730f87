/*
 * Locale-independent parsing of config numbers. The grammar is checked by
 * hand (decimal only: no hex, no inf/nan, no locale decimal comma), then the
 * text is converted by strtod_l in the "C" locale, so "0.85" means 0.85
 * under any LC_NUMERIC.
 */
#define _GNU_SOURCE
#include <ctype.h>
#include <errno.h>
#include <locale.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "stickslip/core/number.h"

static const char *skip_digits(const char *p, int *count)
{
    *count = 0;
    while (*p >= '0' && *p <= '9') {
        p++;
        (*count)++;
    }
    return p;
}

/* Length of a decimal floating constant at s, or 0 if there is none. */
static size_t decimal_length(const char *s)
{
    const char *p = s;
    int whole, frac, exp;
    if (*p == '+' || *p == '-')
        p++;
    p = skip_digits(p, &whole);
    frac = 0;
    if (*p == '.')
        p = skip_digits(p + 1, &frac);
    if (whole + frac == 0)
        return 0;
    if (*p == 'e' || *p == 'E') {
        const char *q = p + 1;
        if (*q == '+' || *q == '-')
            q++;
        q = skip_digits(q, &exp);
        if (exp == 0)
            return 0;
        p = q;
    }
    return (size_t)(p - s);
}

int ss_number_parse_prefix(const char *text, double *value, const char **rest, ss_error *err)
{
    while (text && isspace((unsigned char)*text))
        text++;
    size_t n = text ? decimal_length(text) : 0;
    if (n == 0 || n >= 512)
        return ss_error_set(err, SS_ERR_INPUT, "", "not a decimal number");
    char head[512];
    memcpy(head, text, n);
    head[n] = '\0';
    int st = ss_number_parse(head, value, err);
    if (st)
        return st;
    const char *r = text + n;
    while (isspace((unsigned char)*r))
        r++;
    *rest = r;
    return SS_OK;
}

int ss_number_parse(const char *text, double *value, ss_error *err)
{
    if (!text)
        return ss_error_set(err, SS_ERR_INPUT, "", "no value");
    while (isspace((unsigned char)*text))
        text++;
    if (*text == '\0')
        return ss_error_set(err, SS_ERR_INPUT, "", "empty value");
    size_t n = decimal_length(text);
    const char *rest = text + n;
    while (isspace((unsigned char)*rest))
        rest++;
    if (n == 0 || *rest != '\0')
        return ss_error_set(err, SS_ERR_INPUT, "", "not a decimal number");
    locale_t c_locale = newlocale(LC_ALL_MASK, "C", (locale_t)0);
    if (c_locale == (locale_t)0)
        return ss_error_set(err, SS_ERR_NOMEM, "", "cannot create the C locale");
    errno = 0;
    double v = strtod_l(text, NULL, c_locale);
    /* ERANGE is overflow, or underflow: a subnormal result is still the
     * nearest double, zero from non-zero digits is not. */
    int range = errno == ERANGE && (isinf(v) || v == 0.0);
    freelocale(c_locale);
    if (range || !isfinite(v))
        return ss_error_set(err, SS_ERR_INPUT, "", "out of the range of a double");
    *value = v;
    return SS_OK;
}
