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
 * conversion. For speed the decimal exponent comes from the binary one and
 * a table of powers of ten (floor(log10) only within 1e-12 of a power of
 * ten, where the two could differ); a scaling up (values below 1e17) is
 * done in integers, the exact product M 5^k 2^(E+k) rounded to 64 bits as
 * the long double product is, and the x87 path rounds with fistp, never a
 * cast (a cast switches the rounding mode twice, which stalls); the 17
 * digits stay in registers (eight per 64-bit word, converted in all lanes
 * at once) and are stored whole, so that no load waits on byte stores. The
 * text is the same as with log10, long double scaling and digit-by-digit
 * assembly (tests/test_format.c compares with that plain reference).
 * Values whose scale needs a power of ten beyond 1e27 fall back to printf's
 * %.17g, which is exact but slower. Requires a long double wider than
 * double, 128-bit integers and little-endian order (x86-64); elsewhere it
 * uses %.17g.
 */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"

#if LDBL_MANT_DIG >= 64 && defined(__SIZEOF_INT128__) && defined(__BYTE_ORDER__) && \
    __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
#define FORMAT_FAST 1
static const long double pow10_exact[28] = {
    1e0L,  1e1L,  1e2L,  1e3L,  1e4L,  1e5L,  1e6L,  1e7L,  1e8L,  1e9L,  1e10L, 1e11L, 1e12L, 1e13L,
    1e14L, 1e15L, 1e16L, 1e17L, 1e18L, 1e19L, 1e20L, 1e21L, 1e22L, 1e23L, 1e24L, 1e25L, 1e26L, 1e27L,
};

/* a * 10^k in long double, for |k| <= 27: one correctly rounded operation. */
static long double scale(double a, int k)
{
    return k >= 0 ? (long double)a * pow10_exact[k] : (long double)a / pow10_exact[-k];
}

/* 10^j as the nearest double, j = P10_LO .. P10_HI: the decimal exponents
 * the scaling handles (16 - e within +-27) and one beyond at each end. */
#define P10_LO (-12)
#define P10_HI 45
static const double pow10_double[P10_HI - P10_LO + 1] = {
    1e-12, 1e-11, 1e-10, 1e-9, 1e-8, 1e-7, 1e-6, 1e-5, 1e-4, 1e-3, 1e-2, 1e-1, 1e0,  1e1,  1e2,
    1e3,   1e4,   1e5,   1e6,  1e7,  1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16, 1e17,
    1e18,  1e19,  1e20,  1e21, 1e22, 1e23, 1e24, 1e25, 1e26, 1e27, 1e28, 1e29, 1e30, 1e31, 1e32,
    1e33,  1e34,  1e35,  1e36, 1e37, 1e38, 1e39, 1e40, 1e41, 1e42, 1e43, 1e44, 1e45,
};

/* floor(log10(a)) for finite a > 0, as the C library's log10 gives it. */
static int decimal_exponent(double a)
{
    uint64_t bits;
    memcpy(&bits, &a, sizeof bits);
    int b = (int)((bits >> 52) & 0x7ff) - 1023; /* a in [2^b, 2^(b+1)) for normal a */
    /* floor(b log10 2) for |b| < 1000 (315653 / 2^20 = log10 2 to 1e-7);
     * the true exponent is that or one more. */
    int e = (int)(((long)b * 315653L) >> 20);
    if (b > -1022 && e >= P10_LO && e < P10_HI) {
        if (a >= pow10_double[e + 1 - P10_LO])
            e++;
        /* Away from a power of ten log10 cannot round across an integer
         * (its error is below 1e-14 here): the comparison is its floor. */
        if (e >= P10_LO && e < P10_HI && a > pow10_double[e - P10_LO] * (1.0 + 1e-12) &&
            a < pow10_double[e + 1 - P10_LO] * (1.0 - 1e-12))
            return e;
    }
    return (int)floor(log10(a));
}

/* x rounded to an integer in the current rounding mode (fistp: no switch
 * of the x87 control word, unlike a cast). */
static inline long long round_current(long double x)
{
#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
    long long r;
    __asm__("fistpll %0" : "=m"(r) : "t"(x) : "st");
    return r;
#else
    return llrintl(x);
#endif
}

__extension__ typedef unsigned __int128 u128;

static const uint64_t pow5[28] = {
    1ULL,
    5ULL,
    25ULL,
    125ULL,
    625ULL,
    3125ULL,
    15625ULL,
    78125ULL,
    390625ULL,
    1953125ULL,
    9765625ULL,
    48828125ULL,
    244140625ULL,
    1220703125ULL,
    6103515625ULL,
    30517578125ULL,
    152587890625ULL,
    762939453125ULL,
    3814697265625ULL,
    19073486328125ULL,
    95367431640625ULL,
    476837158203125ULL,
    2384185791015625ULL,
    11920928955078125ULL,
    59604644775390625ULL,
    298023223876953125ULL,
    1490116119384765625ULL,
    7450580596923828125ULL,
};

/* floor(m + 0.5) for m = scale(a, k), 0 <= k <= 27, a normal and m below
 * 2^64, in integers: a 10^k = M 5^k 2^(E + k) exactly (M 5^k < 2^116),
 * rounded to 64 significant bits to nearest, ties to even, as the long
 * double product is. No x87 instruction: faster than scale(). */
static uint64_t scaled_half_up(double a, int k)
{
    uint64_t bits;
    memcpy(&bits, &a, sizeof bits);
    uint64_t mant = (bits & ((1ULL << 52) - 1)) | (1ULL << 52);
    int s = (int)((bits >> 52) & 0x7ff) - 1075 + k; /* a 10^k = n 2^s */
    u128 n = (u128)mant * pow5[k];
    uint64_t hi = (uint64_t)(n >> 64), r = (uint64_t)n;
    if (hi) {
        /* more than 64 bits: keep the top 64, rounded (sh <= 52 bits go) */
        int sh = 64 - __builtin_clzll(hi);
        uint64_t rem = r & ((1ULL << sh) - 1), half = 1ULL << (sh - 1);
        r = (uint64_t)(n >> sh);
        r += (uint64_t)((rem > half) | ((rem == half) & (r & 1u))); /* no branch: a coin toss */
        if (r == 0) { /* carried into bit 64 */
            r = 1ULL << 63;
            sh++;
        }
        s += sh;
    }
    /* m = r 2^s; floor(m + 0.5) */
    if (s >= 0)
        return r << s;
    int t = -s;
    if (t >= 64)
        return t == 64 ? r >> 63 : 0;
    return (r >> t) + ((r >> (t - 1)) & 1u);
}

/* The digits of x (< 10^8) as eight ASCII bytes, most significant first
 * in memory (little-endian): division by 100 and by 10 in all lanes at once
 * (10486 / 2^20 and 103 / 2^10 are exact quotients below 10^4 and 10^2). */
static inline uint64_t eight_digits(uint32_t x)
{
    uint64_t v = (uint64_t)(x / 10000u) | ((uint64_t)(x % 10000u) << 32);
    uint64_t q = ((v * 10486u) >> 20) & 0x0000007F0000007FULL;
    v = q | ((v - q * 100u) << 16);
    q = ((v * 103u) >> 10) & 0x000F000F000F000FULL;
    return q | ((v - q * 10u) << 8);
}

static void store16(char *p, u128 w)
{
    memcpy(p, &w, sizeof w);
}

#define FORMAT_ROOM 64
/* The 17 digits d and decimal exponent e of v (finite, nonzero); 0 when
 * the scaling is out of range (then %.17g prints it). */
static inline __attribute__((always_inline)) int decode(double v, uint64_t *dp, int *ep)
{
    double a = fabs(v);
    int e = decimal_exponent(a);
    uint64_t d = 0;
    int ok = 0;
    for (int tries = 0; tries < 3 && !ok; tries++) {
        int k = 16 - e;
        if (k > 27 || k < -27)
            break;
        if (k >= 0 && a >= DBL_MIN) {
            /* the same decisions on D = floor(m + 0.5): m >= 1e17 - 0.5
             * exactly when D >= 1e17, m < 1e16 - 0.5 when D < 1e16 */
            uint64_t dd = scaled_half_up(a, k);
            if (dd >= 100000000000000000ULL)
                e++;
            else if (dd < 10000000000000000ULL)
                e--;
            else {
                d = dd;
                ok = 1;
            }
            continue;
        }
        long double m = scale(a, k);
        if (m >= 1e17L - 0.5L)
            e++;
        else if (m < 1e16L - 0.5L)
            e--;
        else {
            /* floor(m + 0.5) (exact: m + 0.5 < 1e17 < 2^63) by rounding in
             * the current mode, not by a cast: a cast switches the x87
             * rounding mode twice, which stalls the pipeline */
            long double x = m + 0.5L;
            long long r = round_current(x);
            d = (uint64_t)((long double)r > x ? r - 1 : r);
            if (d >= 100000000000000000ULL) { /* rounded up to 10^17 */
                d /= 10;
                e++;
            }
            ok = 1;
        }
    }
    *dp = d;
    *ep = e;
    return ok;
}

/* The text of v from its digits d and exponent e (decode) into out, which
 * has room for FORMAT_ROOM bytes; its length. The digits stay in registers
 * (the first, then 16 in one 128-bit word) and are stored whole, so no load
 * waits on the byte stores before it; stores may write scratch bytes past
 * the end of the text. */
static inline __attribute__((always_inline)) size_t emit(char *out, double v, uint64_t d, int e)
{
    char *p = out;
    /* d = d0 (one digit), then 16 digits: hi (8) and lo (8) */
    uint32_t top = (uint32_t)(d / 100000000u), lo = (uint32_t)(d % 100000000u);
    char d0 = (char)('0' + top / 100000000u);
    uint64_t dh = eight_digits(top % 100000000u), dl = eight_digits(lo);
    /* n significant digits: 17 less the trailing zeros (zero bytes at the
     * top of dl, then of dh) */
    int n = dl ? 17 - __builtin_clzll(dl) / 8 : dh ? 9 - __builtin_clzll(dh) / 8 : 1;
    const uint64_t ascii = 0x3030303030303030ULL;
    u128 w = (u128)(dh + ascii) | ((u128)(dl + ascii) << 64);
    if (v < 0.0)
        *p++ = '-';
    if (e >= 17 || e < -5) {
        /* d.ddde+XX, as %g writes it */
        int ae = e < 0 ? -e : e;
        p[0] = d0;
        p[1] = '.';
        store16(p + 2, w);
        p += n > 1 ? n + 1 : 1;
        *p++ = 'e';
        *p++ = e < 0 ? '-' : '+';
        if (ae >= 100)
            *p++ = (char)('0' + ae / 100);
        *p++ = (char)('0' + ae / 10 % 10);
        *p++ = (char)('0' + ae % 10);
    } else if (e >= 0 && n <= e + 1) {
        /* an integer: the digits, then zeros up to the units (the digits
         * after the n-th are zeros) */
        p[0] = d0;
        store16(p + 1, w);
        p += e + 1;
    } else if (e >= 0) {
        /* e + 1 digits, the point, the rest (e <= 15 here) */
        p[0] = d0;
        store16(p + 1, w);
        p[e + 1] = '.';
        store16(p + e + 2, w >> (8 * e));
        p += n + 1;
    } else {
        /* 0.000ddd: -e - 1 zeros after the point */
        memcpy(p, "0.00000", 8);
        p += 1 - e;
        p[0] = d0;
        store16(p + 1, w);
        p += n;
    }
    *p = '\0';
    return (size_t)(p - out);
}
/* The text of v (finite, nonzero) into out (FORMAT_ROOM bytes); its length. */
static size_t format_into(char *out, double v)
{
    uint64_t d;
    int e;
    if (!decode(v, &d, &e))
        return (size_t)snprintf(out, FORMAT_ROOM, "%.17g", v);
    return emit(out, v, d, e);
}
#endif

size_t cli_format_double(char *out, size_t size, double v)
{
    if (size == 0)
        return 0;
#ifdef FORMAT_FAST
    if (v == 0.0) {
        if (size > 1)
            *out++ = '0';
        *out = '\0';
        return size > 1 ? 1 : 0;
    }
    if (!isfinite(v))
        return (size_t)snprintf(out, size, "%.17g", v);
    if (size >= FORMAT_ROOM)
        return format_into(out, v);
    /* A short buffer: the text is cut to fit, always terminated. */
    char text[FORMAT_ROOM];
    size_t len = format_into(text, v);
    if (len >= size)
        len = size - 1;
    memcpy(out, text, len);
    out[len] = '\0';
    return len;
#else
    return (size_t)snprintf(out, size, "%.17g", v);
#endif
}

char *cli_format_list(char *p, const double *v, int n, const char *const *reuse, size_t *len, char **start)
{
#ifdef FORMAT_FAST
    /* All the digits first, then all the texts: the conversions of a row
     * are independent and overlap in the pipeline, which the store of one
     * text (its place depends on the text before) would serialise. */
    uint64_t d[CLI_LIST_MAX];
    int e[CLI_LIST_MAX], ok[CLI_LIST_MAX];
    for (int i = 0; i < n; i++) {
        ok[i] = !reuse[i] && v[i] != 0.0 && isfinite(v[i]);
        if (ok[i])
            ok[i] = decode(v[i], &d[i], &e[i]);
    }
#endif
    for (int i = 0; i < n; i++) {
        start[i] = p;
        if (reuse[i])
            memmove(p, reuse[i], CLI_LIST_COPY); /* fixed size: the bytes past the text are overwritten */
#ifdef FORMAT_FAST
        else if (ok[i])
            len[i] = emit(p, v[i], d[i], e[i]);
#endif
        else
            len[i] = cli_format_double(p, CLI_LIST_ROOM, v[i]);
        p += len[i];
        *p++ = ',';
    }
    return p;
}
