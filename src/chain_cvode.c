/* STUB (being written): the CVODE path of the lumped string. */
#include "chain_impl.h"
#include "error.h"
int ss_chain_run_cvode(const ss_chain *c, const ss_chain_options *o, ss_chain_sample_fn fn, void *user,
                       ss_chain_summary *sum, ss_error *err)
{
    (void)c; (void)o; (void)fn; (void)user; (void)sum;
    return ss_error_set(err, SS_ERR_NUMERIC, "solver.method", "cvode path: not built yet");
}
