/*
 * Internal: growing an array by doubling, for the readers that do not know
 * how many records a file holds (string tables, WITSML objects, surveys).
 */
#ifndef STICKSLIP_GROW_H
#define STICKSLIP_GROW_H

#include <stdlib.h>

/* The array (elements of `size` bytes, capacity *cap) with room for
 * element `count`: array itself, or a larger copy (`first` elements at the
 * first allocation, at most `max`); NULL when out of memory or past max,
 * array then untouched and still the caller's. */
static inline void *ss_grow(void *array, size_t *cap, size_t count, size_t size, size_t first, size_t max)
{
    if (count < *cap)
        return array;
    size_t c = *cap ? 2 * *cap : first;
    if (c > max)
        c = max;
    if (c <= count)
        return NULL;
    void *more = realloc(array, c * size);
    if (more)
        *cap = c;
    return more;
}

#endif
