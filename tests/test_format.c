/*
 * The CSV number formatter (cli/format.c) against the C library's strtod:
 * every printed value must read back as exactly the same double, over
 * random bit patterns of every magnitude, integers, and decimal-looking
 * values; short values stay short.
 */
#include <float.h>
#include <stdint.h>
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

static void round_trip(double v)
{
    char text[64];
    cli_format_double(text, sizeof text, v);
    double back = strtod(text, NULL);
    CHECK(back == v || (v == 0.0 && back == 0.0), "%.17g printed as '%s' reads back as %.17g", v, text, back);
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
    for (int e = -320; e <= 308; e++, n++)
        round_trip(pow(10.0, e));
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
