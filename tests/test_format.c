/*
 * The CSV number formatter (cli/format.c) against the C library's strtod:
 * every printed value must read back as exactly the same double, over
 * random bit patterns of every magnitude, integers, and decimal-looking
 * values; short values stay short. The text is also compared with a plain
 * reference of the same rule (floor(log10), scaling in long double, digits
 * one by one): the fast assembly must not change a byte.
 */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "cli.h"

static uint64_t state = 0x9e3779b97f4a7c15ULL;
static uint64_t next_random(void)
{
    state ^= state << 13;
    state ^= state >> 7;
    state ^= state << 17;
    return state;
}


#if LDBL_MANT_DIG >= 64 && defined(__SIZEOF_INT128__) && defined(__BYTE_ORDER__) && \
    __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
#define HAVE_REFERENCE 1
/* The rule of cli/format.c written plainly (its first version). */
static void reference_format(char *out, double v)
{
    if (v == 0.0) {
        strcpy(out, "0");
        return;
    }
    double a = fabs(v);
    int e = (int)floor(log10(a));
    uint64_t d = 0;
    int ok = 0;
    for (int tries = 0; tries < 3 && !ok; tries++) {
        int k = 16 - e;
        if (k > 27 || k < -27)
            break;
        long double p10 = 1.0L;
        for (int i = 0; i < (k < 0 ? -k : k); i++)
            p10 *= 10.0L; /* exact up to 1e27 */
        long double m = k >= 0 ? (long double)a * p10 : (long double)a / p10;
        if (m >= 1e17L - 0.5L)
            e++;
        else if (m < 1e16L - 0.5L)
            e--;
        else {
            d = (uint64_t)(m + 0.5L);
            if (d >= 100000000000000000ULL) {
                d /= 10;
                e++;
            }
            ok = 1;
        }
    }
    if (!ok) {
        sprintf(out, "%.17g", v);
        return;
    }
    char digits[18];
    for (int i = 16; i >= 0; i--, d /= 10)
        digits[i] = (char)('0' + d % 10);
    int n = 17;
    while (n > 1 && digits[n - 1] == '0')
        n--;
    char *p = out;
    if (v < 0.0)
        *p++ = '-';
    if (e >= 17 || e < -5) {
        p += sprintf(p, "%c", digits[0]);
        if (n > 1)
            p += sprintf(p, ".%.*s", n - 1, digits + 1);
        sprintf(p, "e%c%02d", e < 0 ? '-' : '+', e < 0 ? -e : e);
    } else if (e >= 0 && n <= e + 1) {
        sprintf(p, "%.*s%0*d", n, digits, e + 1 - n, 0);
        if (e + 1 - n == 0)
            sprintf(p, "%.*s", n, digits);
    } else if (e >= 0) {
        sprintf(p, "%.*s.%.*s", e + 1, digits, n - e - 1, digits + e + 1);
    } else {
        sprintf(p, "0.%0*d%.*s", -e - 1, 0, n, digits);
        if (-e - 1 == 0)
            sprintf(p, "0.%.*s", n, digits);
    }
}
#endif

static void round_trip(double v)
{
    char text[64];
    size_t len = cli_format_double(text, sizeof text, v);
    double back = strtod(text, NULL);
    CHECK(back == v || (v == 0.0 && back == 0.0), "%.17g printed as '%s' reads back as %.17g", v, text, back);
    CHECK(len == strlen(text), "%.17g: length %zu for '%s'", v, len, text);
#ifdef HAVE_REFERENCE
    char want[64];
    reference_format(want, v);
    CHECK(strcmp(text, want) == 0, "%.17g printed as '%s', the reference rule gives '%s'", v, text, want);
#endif
    /* a short buffer gets the same text cut to fit */
    char shorter[8];
    cli_format_double(shorter, sizeof shorter, v);
    CHECK(strncmp(shorter, text, sizeof shorter - 1) == 0 && strlen(shorter) <= sizeof shorter - 1,
          "%.17g: '%s' cut to 7 is '%s'", v, text, shorter);
}

/* cli_format_list against cli_format_double, value by value: the same
 * bytes, commas between, reused texts copied. */
static void list_same(const double *v, int n)
{
    char want[CLI_LIST_MAX * 32], got[CLI_LIST_MAX * (CLI_LIST_ROOM + 1) + CLI_LIST_ROOM];
    char *w = want;
    for (int i = 0; i < n; i++) {
        w += cli_format_double(w, CLI_LIST_ROOM, v[i]);
        *w++ = ',';
    }
    const char *reuse[CLI_LIST_MAX] = {0};
    size_t len[CLI_LIST_MAX];
    char *start[CLI_LIST_MAX];
    char *end = cli_format_list(got, v, n, reuse, len, start);
    CHECK(end - got == w - want && memcmp(got, want, (size_t)(w - want)) == 0, "list of %d from %.17g: '%.*s' vs '%.*s'",
          n, v[0], (int)(end - got), got, (int)(w - want), want);
    /* again, every other text copied from the first list */
    char again[sizeof got];
    size_t len2[CLI_LIST_MAX];
    for (int i = 0; i < n; i++) {
        reuse[i] = i % 2 ? start[i] : NULL;
        len2[i] = len[i];
    }
    end = cli_format_list(again, v, n, reuse, len2, start);
    CHECK(end - again == w - want && memcmp(again, want, (size_t)(w - want)) == 0, "reused list of %d from %.17g", n,
          v[0]);
}

int main(void)
{
    long n = 0;
    for (int i = 0; i < 1000000; i++, n++) {
        uint64_t bits = next_random();
        double v;
        memcpy(&v, &bits, sizeof v);
        if (isfinite(v))
            round_trip(v);
    }
    for (int i = 0; i < 200000; i++, n++) {
        /* values of the size a simulation writes */
        double u = (double)(next_random() >> 11) / 9007199254740992.0;
        round_trip((u - 0.5) * pow(10.0, (double)(i % 40) - 20.0));
        round_trip((double)(i % 1000) * 0.001);
        round_trip(0.1 * i);
    }
    for (int e = -320; e <= 308; e++, n++) {
        /* powers of ten and their neighbours, where the exponent is decided */
        double p = pow(10.0, e);
        round_trip(p);
        for (int k = 1; k <= 3; k++, n += 2) {
            round_trip(nextafter(p, 0.0) * (1.0 - 1e-16 * (k - 1)));
            round_trip(nextafter(p, INFINITY) * (1.0 + 1e-16 * (k - 1)));
        }
    }
    for (int j = 0; j < 6; j++) {
        /* the time grids of simulate: k dt and t0 + k dt */
        static const double dts[6] = {1e-4, 1e-3, 1e-5, 2.5e-5, 0.0037, 1.0 / 3.0};
        for (int k = 0; k < 200000; k++, n += 2) {
            round_trip(k * dts[j]);
            round_trip(0.5 + k * dts[j]);
        }
    }
    for (int i = 0; i < 300000; i++, n++) {
        /* decimal values with few digits, and their neighbours: the rounding
         * of the 17th digit (near-halfway cases) */
        double x = (double)(long long)(next_random() % 100000000000000000ULL) * pow(10.0, (double)(i % 30) - 25.0);
        round_trip(x);
        round_trip(nextafter(x, 0.0));
        round_trip(nextafter(x, INFINITY));
        double u = (double)(long long)(next_random() % 1000000) * pow(10.0, (double)(i % 20) - 10.0);
        round_trip(u);
        round_trip(nextafter(u, INFINITY));
    }
    for (int i = 0; i < 200000; i++, n++) {
        /* rows of six, as simulate writes them: the list formatter */
        double v[CLI_LIST_MAX];
        for (int k = 0; k < CLI_LIST_MAX; k++) {
            uint64_t bits = next_random();
            memcpy(&v[k], &bits, sizeof v[k]);
            if (!isfinite(v[k]) || k % 3 == 1)
                v[k] = ((double)(next_random() >> 11) / 9007199254740992.0 - 0.5) * pow(10.0, (double)(i % 40) - 20.0);
            if (i % 7 == k)
                v[k] = i % 2 ? 0.0 : -0.0;
            if (i % 11 == k)
                v[k] = i % 3 ? INFINITY : NAN;
        }
        list_same(v, 6);
        list_same(v, 1 + i % CLI_LIST_MAX);
    }
    for (int e = -324; e <= 308; e++) {
        /* subnormals and the largest values through the list too */
        double v[4] = {pow(10.0, e), -pow(10.0, e), nextafter(pow(10.0, e), 0.0), 4.9406564584124654e-324 * (e + 325)};
        list_same(v, 4);
    }
    round_trip(DBL_MAX);
    round_trip(DBL_MIN);
    round_trip(4.9406564584124654e-324);
    round_trip(-0.0);
    round_trip(9007199254740993.0);
    static const struct {
        double v;
        const char *text;
    } shortest[] = {{20.0, "20"}, {0.5, "0.5"}, {-2.25, "-2.25"}, {1e-6, "1e-06"}, {0.001, "0.001"},
                    {123456.0, "123456"}, {1e20, "1e+20"}, {0.0, "0"}, {5760.0, "5760"}};
    for (size_t i = 0; i < sizeof shortest / sizeof shortest[0]; i++) {
        char text[64];
        cli_format_double(text, sizeof text, shortest[i].v);
        CHECK(strcmp(text, shortest[i].text) == 0, "%.17g: want '%s', got '%s'", shortest[i].v, shortest[i].text,
              text);
    }
    printf("round trips checked: %ld\n", n);
    return check_report("test_format");
}
