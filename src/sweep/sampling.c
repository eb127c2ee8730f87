/*
 * Ensemble designs and distributions (include/stickslip/sweep/sampling.h):
 * GSL's quasi-random generators for Sobol' and Niederreiter points, a Latin
 * hypercube of seeded permutations with jitter, counter-based pseudo-random
 * points (SplitMix64), and the quantiles of the four distributions (the
 * normal's from GSL's gsl_cdf_ugaussian_Pinv).
 */
#include "stickslip/sweep/sampling.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "core/gsl_library.h"
#include "stickslip/core/number.h"

static const char *const design_names[] = {"sobol", "niederreiter", "lhs", "random"};

const char *ss_design_name(int design)
{
    return design >= 0 && design < 4 ? design_names[design] : NULL;
}

int ss_design_find(const char *name)
{
    for (int k = 0; name && k < 4; k++)
        if (strcmp(name, design_names[k]) == 0)
            return k;
    return -1;
}

/* SplitMix64 (Steele, Lea and Flood 2014): a 64-bit mix of a counter. */
static uint64_t mix(uint64_t z)
{
    z += 0x9E3779B97F4A7C15ull;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

/* A uniform in (0, 1) from (seed, stream, index). */
static double uniform_of(uint64_t seed, uint64_t stream, uint64_t index)
{
    uint64_t z = mix(mix(mix(seed) ^ stream) ^ index);
    return ((double)(z >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}

int ss_distribution_parse(const char *text, const char *key, ss_distribution_spec *d, ss_error *err)
{
    static const struct {
        const char *name;
        int kind, params;
    } kinds[] = {{"uniform", SS_DIST_UNIFORM, 2}, {"normal", SS_DIST_NORMAL, 2}, {"lognormal", SS_DIST_LOGNORMAL, 2},
                 {"triangular", SS_DIST_TRIANGULAR, 3}};
    memset(d, 0, sizeof *d);
    char buf[256];
    if (!text || strlen(text) >= sizeof buf)
        return ss_error_set(err, SS_ERR_INPUT, key, "%s: expected uniform:LO:HI, normal:MEAN:SD, "
                            "lognormal:MEDIAN:SIGMA or triangular:LO:MODE:HI", key);
    strcpy(buf, text);
    char *part[5];
    int n = 0;
    for (char *p = buf; p && n < 5; n++) {
        part[n] = p;
        p = strchr(p, ':');
        if (p)
            *p++ = '\0';
    }
    int kind = -1, want = 0;
    for (size_t k = 0; k < sizeof kinds / sizeof kinds[0]; k++)
        if (strcmp(part[0], kinds[k].name) == 0) {
            kind = kinds[k].kind;
            want = kinds[k].params;
        }
    if (kind < 0 || n != want + 1)
        return ss_error_set(err, SS_ERR_INPUT, key, "%s = '%.60s': expected uniform:LO:HI, normal:MEAN:SD, "
                            "lognormal:MEDIAN:SIGMA or triangular:LO:MODE:HI", key, text);
    double v[3] = {0, 0, 0};
    for (int k = 0; k < want; k++) {
        ss_error perr;
        if (ss_number_parse(part[k + 1], &v[k], &perr))
            return ss_error_set(err, SS_ERR_INPUT, key, "%s = '%.60s': '%.30s' is not a finite number", key, text,
                                part[k + 1]);
    }
    d->kind = kind;
    if (kind == SS_DIST_TRIANGULAR) {
        d->a = v[0];
        d->c = v[1];
        d->b = v[2];
        if (!(d->a <= d->c && d->c <= d->b && d->a < d->b))
            return ss_error_set(err, SS_ERR_INPUT, key, "%s = '%.60s': needs LO <= MODE <= HI, LO < HI", key, text);
        return SS_OK;
    }
    d->a = v[0];
    d->b = v[1];
    if (kind == SS_DIST_UNIFORM && !(d->a < d->b))
        return ss_error_set(err, SS_ERR_INPUT, key, "%s = '%.60s': needs LO < HI", key, text);
    if ((kind == SS_DIST_NORMAL || kind == SS_DIST_LOGNORMAL) && !(d->b > 0.0))
        return ss_error_set(err, SS_ERR_INPUT, key, "%s = '%.60s': the spread must be > 0", key, text);
    if (kind == SS_DIST_LOGNORMAL && !(d->a > 0.0))
        return ss_error_set(err, SS_ERR_INPUT, key, "%s = '%.60s': the median must be > 0", key, text);
    return SS_OK;
}

double ss_distribution_quantile(const ss_distribution_spec *d, double p)
{
    switch (d->kind) {
    case SS_DIST_NORMAL:
    case SS_DIST_LOGNORMAL: {
        const ss_gsl_library *gsl;
        ss_error err;
        if (ss_gsl_library_get(&gsl, &err))
            return NAN;
        double z = gsl->ugaussian_pinv(p);
        return d->kind == SS_DIST_NORMAL ? d->a + d->b * z : d->a * exp(d->b * z);
    }
    case SS_DIST_TRIANGULAR: {
        double w = d->b - d->a, f = (d->c - d->a) / w;
        return p < f ? d->a + sqrt(p * w * (d->c - d->a)) : d->b - sqrt((1.0 - p) * w * (d->b - d->c));
    }
    default:
        return d->a + (d->b - d->a) * p;
    }
}

/* A Latin hypercube: in each coordinate the n strata in a seeded order
 * (Fisher-Yates on the stream of that coordinate), a jitter inside each. */
static int latin_hypercube(size_t d, size_t n, uint64_t seed, double *u, ss_error *err)
{
    size_t *perm = malloc(n * sizeof *perm);
    if (!perm)
        return ss_error_set(err, SS_ERR_NOMEM, "", "out of memory for the design");
    for (size_t k = 0; k < d; k++) {
        for (size_t i = 0; i < n; i++)
            perm[i] = i;
        for (size_t i = n; i-- > 1;) {
            size_t j = (size_t)(uniform_of(seed, 2 * k + 1, i) * (double)(i + 1));
            j = j > i ? i : j;
            size_t t = perm[i];
            perm[i] = perm[j];
            perm[j] = t;
        }
        for (size_t i = 0; i < n; i++)
            u[i * d + k] = ((double)perm[i] + uniform_of(seed, 2 * k + 2, i)) / (double)n;
    }
    free(perm);
    return SS_OK;
}

int ss_design_points(int design, size_t d, size_t n, uint64_t seed, double *u, ss_error *err)
{
    if (d == 0 || d > SS_DESIGN_MAX_DIMENSION)
        return ss_error_set(err, SS_ERR_INPUT, "--vary", "%zu uncertain inputs: 1 to %d", d, SS_DESIGN_MAX_DIMENSION);
    if (design == SS_DESIGN_LHS)
        return latin_hypercube(d, n, seed, u, err);
    if (design == SS_DESIGN_RANDOM) {
        for (size_t i = 0; i < n; i++)
            for (size_t k = 0; k < d; k++)
                u[i * d + k] = uniform_of(seed, 1000 + k, i);
        return SS_OK;
    }
    if (design != SS_DESIGN_SOBOL && design != SS_DESIGN_NIEDERREITER)
        return ss_error_set(err, SS_ERR_INPUT, "--design", "no such design %d", design);
    const ss_gsl_library *gsl;
    int st = ss_gsl_library_get(&gsl, err);
    if (st)
        return st;
    if (design == SS_DESIGN_NIEDERREITER && d > 12)
        return ss_error_set(err, SS_ERR_INPUT, "--design", "niederreiter: at most 12 uncertain inputs (GSL's)");
    gsl_qrng *q = gsl->qrng_alloc(design == SS_DESIGN_SOBOL ? gsl->qrng_sobol : gsl->qrng_niederreiter_2, (unsigned)d);
    if (!q)
        return ss_error_set(err, SS_ERR_NOMEM, "", "out of memory for the design");
    double shift[SS_DESIGN_MAX_DIMENSION] = {0};
    for (size_t k = 0; seed && k < d; k++)
        shift[k] = uniform_of(seed, 5000 + k, 0);
    double x[SS_DESIGN_MAX_DIMENSION];
    gsl->qrng_get(q, x); /* the origin */
    for (size_t i = 0; i < n; i++) {
        gsl->qrng_get(q, x);
        for (size_t k = 0; k < d; k++) {
            double v = x[k] + shift[k];
            v -= floor(v);
            /* (0, 1): a point on a face moved in by half an ulp of the design */
            u[i * d + k] = v > 0.0 ? v : 0.5 / (double)(n + 1);
        }
    }
    gsl->qrng_free(q);
    return SS_OK;
}
