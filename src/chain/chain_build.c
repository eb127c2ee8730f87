/*
 * Lumping a string of sections into a chain of point inertias and springs
 * (see ss_chain_from_sections in chain.h): elements shared among sections by
 * wave travel time, each element's inertia split half and half between its
 * two nodes, its stiffness G J_p / l. The lumped mass converges to the
 * continuous string with an error O(1/N^2) in the natural frequencies.
 */
#include <math.h>
#include <stdlib.h>

#include "chain/chain_impl.h"
#include "core/error.h"

static double polar_moment(const ss_section *s)
{
    double d2 = s->od * s->od, i2 = s->id * s->id;
    const double pi = 3.14159265358979323846;
    return pi * (d2 * d2 - i2 * i2) / 32.0;
}

/* Elements per section: proportional to travel time, >= 1, summing to total. */
static int share_elements(const ss_section *sec, size_t n, size_t total, size_t *count)
{
    double *time = malloc(n * sizeof *time), sum = 0.0;
    if (!time)
        return SS_ERR_NOMEM;
    for (size_t i = 0; i < n; i++) {
        time[i] = sec[i].length * sqrt(sec[i].density / sec[i].shear_modulus);
        sum += time[i];
        count[i] = 1;
    }
    /* One each first, then the rest by largest remaining deficit. */
    for (size_t given = n; given < total; given++) {
        size_t best = 0;
        double best_deficit = -INFINITY;
        for (size_t i = 0; i < n; i++) {
            double deficit = time[i] / sum * (double)total - (double)count[i];
            if (deficit > best_deficit) {
                best_deficit = deficit;
                best = i;
            }
        }
        count[best]++;
    }
    free(time);
    return SS_OK;
}

int ss_chain_from_sections(const ss_section *sec, size_t n_sec, size_t elements, double drive_inertia,
                           double bit_inertia, ss_chain **out, ss_error *err)
{
    *out = NULL;
    double J, K;
    int st = ss_string_equivalent(sec, n_sec, &J, &K, err); /* checks every section */
    if (st)
        return st;
    if (elements < n_sec)
        return ss_error_set(err, SS_ERR_INPUT, "string.elements",
                            "string.elements = %zu: must be at least the number of sections (%zu)", elements, n_sec);
    if (!(drive_inertia >= 0.0) || !isfinite(drive_inertia))
        return ss_error_set(err, SS_ERR_INPUT, "drive.inertia", "drive.inertia = %g: must be finite and >= 0",
                            drive_inertia);
    if (!(bit_inertia >= 0.0) || !isfinite(bit_inertia))
        return ss_error_set(err, SS_ERR_INPUT, "bit.inertia", "bit.inertia = %g: must be finite and >= 0", bit_inertia);
    size_t *count = malloc(n_sec * sizeof *count);
    ss_chain *c = ss_chain_create(elements + 1);
    if (!count || !c || share_elements(sec, n_sec, elements, count)) {
        free(count);
        ss_chain_free(&c);
        return ss_error_set(err, SS_ERR_NOMEM, "", "out of memory for %zu elements", elements);
    }
    size_t e = 0;
    for (size_t s = 0; s < n_sec; s++) {
        double jp = polar_moment(&sec[s]), l = sec[s].length / (double)count[s];
        for (size_t k = 0; k < count[s]; k++, e++) {
            double half = 0.5 * sec[s].density * jp * l;
            c->stiffness[e] = sec[s].shear_modulus * jp / l;
            c->inertia[e] += half;
            c->inertia[e + 1] += half;
        }
    }
    c->inertia[0] += drive_inertia;
    c->inertia[elements] += bit_inertia;
    free(count);
    *out = c;
    return SS_OK;
}
