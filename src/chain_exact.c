/* STUB (being written): the exact modal path of the lumped string. */
#include "chain_impl.h"
#include "error.h"
int ss_chain_exact_applies(const ss_chain *c)
{
    (void)c;
    return 0;
}
int ss_chain_run_exact(const ss_chain *c, const ss_chain_options *o, ss_chain_sample_fn fn, void *user,
                       ss_chain_summary *sum, ss_error *err)
{
    (void)c; (void)o; (void)fn; (void)user; (void)sum;
    return ss_error_set(err, SS_ERR_NUMERIC, "solver.method", "exact path: not built yet");
}
