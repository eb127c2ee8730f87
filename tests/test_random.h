/*
 * Test helper: a small deterministic generator (xorshift64) for the random
 * chains of test_chain_properties.c and test_chain_verdict.c: uniform on
 * [0, 1) and log-uniform on [a, b]. Seeded by the caller; no global state.
 */
#ifndef STICKSLIP_TEST_RANDOM_H
#define STICKSLIP_TEST_RANDOM_H

#include <math.h>
#include <stdint.h>

typedef struct rng {
    uint64_t s;
} rng;

static inline double u01(rng *r)
{
    r->s ^= r->s << 13;
    r->s ^= r->s >> 7;
    r->s ^= r->s << 17;
    return (double)(r->s >> 11) * (1.0 / 9007199254740992.0);
}

static inline double logu(rng *r, double a, double b)
{
    return a * pow(b / a, u01(r));
}

#endif
