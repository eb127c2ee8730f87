/*
 * A minimal test harness: CHECK / CHECK_CLOSE record failures with file,
 * line and values; main returns check_report(), non-zero if any failed.
 * Each test program is one CTest test.
 */
#ifndef STICKSLIP_TEST_CHECK_H
#define STICKSLIP_TEST_CHECK_H

#include <math.h>
#include <stdio.h>

static int check_failures = 0;
static int check_count = 0;
/* Failures past this many are counted, not printed. */
#define CHECK_MAX_PRINTED 25

#define CHECK(cond, ...)                                                  \
    do {                                                                  \
        check_count++;                                                    \
        if (!(cond) && ++check_failures <= CHECK_MAX_PRINTED) {           \
            fprintf(stderr, "%s:%d: CHECK(%s) failed: ", __FILE__, __LINE__, #cond); \
            fprintf(stderr, __VA_ARGS__);                                 \
            fputc('\n', stderr);                                          \
        }                                                                 \
    } while (0)

/* |got - want| <= tol, with a message naming what is compared. */
#define CHECK_CLOSE(got, want, tol, what)                                       \
    do {                                                                        \
        double check_g_ = (got), check_w_ = (want), check_t_ = (tol);           \
        check_count++;                                                          \
        if (!(fabs(check_g_ - check_w_) <= check_t_) && ++check_failures <= CHECK_MAX_PRINTED) { \
            fprintf(stderr, "%s:%d: %s: got %.17g, want %.17g (tol %.3g, off %.3g)\n", __FILE__, \
                    __LINE__, what, check_g_, check_w_, check_t_, fabs(check_g_ - check_w_)); \
        }                                                                       \
    } while (0)

/* Relative closeness: |got - want| <= rel * |want|. */
#define CHECK_REL(got, want, rel, what) CHECK_CLOSE(got, want, (rel) * fabs((double)(want)), what)

/* Under valgrind (make memcheck runs every test) tests may shrink their
 * counts: memcheck looks for memory errors, not for rare numerics. */
#if defined(__has_include)
#if __has_include(<valgrind/valgrind.h>)
#include <valgrind/valgrind.h>
#define UNDER_VALGRIND() RUNNING_ON_VALGRIND
#endif
#endif
#ifndef UNDER_VALGRIND
#define UNDER_VALGRIND() 0
#endif

static int check_report(const char *name)
{
    printf("%s: %d checks, %d failed\n", name, check_count, check_failures);
    return check_failures ? 1 : 0;
}

#endif
