/*
 * Numbers for programs (CSV): text that reads back as exactly the same
 * double, fast. The value is scaled into [1e16, 1e17) in long double
 * arithmetic (64-bit mantissa; powers of ten up to 1e27 are exact there),
 * one rounding of relative size 2^-64, and rounded to a 17-digit integer:
 * the result lies within 0.51 units of the 17th digit of the value, well
 * inside half an ulp of a double (at least 1.1 such units), so any correct
 * decimal reader returns the same double. Trailing zeros are dropped (20,
 * 0.5, 1e-06 print short). The text is assembled by hand: this runs for
 * every number of a map or a time history, and printf costs more than the
 * conversion. Values whose scale needs a power of ten beyond
 * 1e27 fall back to printf's %.17g, which is exact but slower. Requires a
 * long double wider than double (x86-64); elsewhere it uses %.17g.
 */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"

#if LDBL_MANT_DIG >= 64
static const long double pow10_exact[28] = {
    1e0L,  1e1L,  1e2L,  1e3L,  1e4L,  1e5L,  1e6L,  1e7L,  1e8L,  1e9L,  1e10L, 1e11L, 1e12L, 1e13L,
    1e14L, 1e15L, 1e16L, 1e17L, 1e18L, 1e19L, 1e20L, 1e21L, 1e22L, 1e23L, 1e24L, 1e25L, 1e26L, 1e27L,
};

/* a * 10^k in long double, for |k| <= 27: one correctly rounded operation. */
static long double scale(double a, int k)
{
    return k >= 0 ? (long double)a * pow10_exact[k] : (long double)a / pow10_exact[-k];
}
#endif

/* Appends text to out (capacity size, used *len); keeps it terminated. */
static void put(char *out, size_t size, size_t *len, const char *text, size_t n)
{
    if (*len + n >= size)
        n = *len + 1 < size ? size - 1 - *len : 0;
    memcpy(out + *len, text, n);
    *len += n;
    out[*len] = '\0';
}

static void put_zeros(char *out, size_t size, size_t *len, int n)
{
    static const char zeros[] = "000000000000000000000000";
    put(out, size, len, zeros, (size_t)(n < 24 ? n : 24));
}

size_t cli_format_double(char *out, size_t size, double v)
{
    if (size == 0)
        return 0;
#if LDBL_MANT_DIG >= 64
    size_t len = 0;
    if (v == 0.0) {
        put(out, size, &len, "0", 1);
        return len;
    }
    if (!isfinite(v))
        return (size_t)snprintf(out, size, "%.17g", v);
    double a = fabs(v);
    int e = (int)floor(log10(a)); /* decimal exponent, maybe off by one */
    uint64_t d = 0;
    int ok = 0;
    for (int tries = 0; tries < 3 && !ok; tries++) {
        int k = 16 - e;
        if (k > 27 || k < -27)
            break;
        long double m = scale(a, k);
        if (m >= 1e17L - 0.5L)
            e++;
        else if (m < 1e16L - 0.5L)
            e--;
        else {
            d = (uint64_t)(m + 0.5L);
            if (d >= 100000000000000000ULL) { /* rounded up to 10^17 */
                d /= 10;
                e++;
            }
            ok = 1;
        }
    }
    if (!ok)
        return (size_t)snprintf(out, size, "%.17g", v);
    char digits[18];
    for (int i = 16; i >= 0; i--, d /= 10)
        digits[i] = (char)('0' + d % 10);
    int n = 17;
    while (n > 1 && digits[n - 1] == '0')
        n--;
    if (v < 0.0)
        put(out, size, &len, "-", 1);
    if (e >= 17 || e < -5) {
        /* d.ddde+XX, as %g writes it */
        char exp[8];
        int ae = e < 0 ? -e : e;
        put(out, size, &len, digits, 1);
        if (n > 1) {
            put(out, size, &len, ".", 1);
            put(out, size, &len, digits + 1, (size_t)(n - 1));
        }
        int el = 0;
        exp[el++] = 'e';
        exp[el++] = e < 0 ? '-' : '+';
        if (ae >= 100)
            exp[el++] = (char)('0' + ae / 100);
        exp[el++] = (char)('0' + ae / 10 % 10);
        exp[el++] = (char)('0' + ae % 10);
        put(out, size, &len, exp, (size_t)el);
    } else if (e >= 0 && n <= e + 1) {
        /* an integer: the digits, then zeros up to the units */
        put(out, size, &len, digits, (size_t)n);
        put_zeros(out, size, &len, e + 1 - n);
    } else if (e >= 0) {
        put(out, size, &len, digits, (size_t)(e + 1));
        put(out, size, &len, ".", 1);
        put(out, size, &len, digits + e + 1, (size_t)(n - e - 1));
    } else {
        /* 0.000ddd: -e - 1 zeros after the point */
        put(out, size, &len, "0.", 2);
        put_zeros(out, size, &len, -e - 1);
        put(out, size, &len, digits, (size_t)n);
    }
    return len;
#else
    return (size_t)snprintf(out, size, "%.17g", v);
#endif
}
