/* STUB (being written): limit-cycle statistics of the lumped string. */
#include "chain_impl.h"
#include "error.h"
int ss_chain_analyse(const ss_chain *c, const ss_chain_options *o, double settle, ss_chain_cycle *cycle, ss_error *err)
{
    (void)c; (void)o; (void)settle; (void)cycle;
    return ss_error_set(err, SS_ERR_NUMERIC, "", "not built yet");
}
