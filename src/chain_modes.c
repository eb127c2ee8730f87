/* STUB (being written): natural frequencies of the lumped string. */
#include "chain_impl.h"
#include "error.h"
int ss_chain_natural_frequencies(const ss_chain *c, int top, int bit, double *omega, size_t count, size_t *found,
                                 ss_error *err)
{
    (void)c; (void)top; (void)bit; (void)omega; (void)count;
    *found = 0;
    return ss_error_set(err, SS_ERR_NUMERIC, "", "natural frequencies: not built yet");
}
