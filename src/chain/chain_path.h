/*
 * Internal: the two integration paths of the lumped string, as ss_chain_run
 * (src/chain/chain_run.c) calls them: where a run stands when the exact path
 * hands it over to CVODE, and each path's entry point. The paths depend on
 * the chain's model (src/chain/chain_impl.h) and on nothing above it.
 */
#ifndef STICKSLIP_CHAIN_PATH_H
#define STICKSLIP_CHAIN_PATH_H

#include "chain/chain_impl.h"

/* Where a run stands between two phases: its time, its full state (w_bit =
 * 0 at a slip's end), the phase it goes on in, and the next grid index. */
typedef struct ss_chain_resume {
    double t;
    double *y; /* ss_chain_state_size entries, owned by the caller */
    int phase;
    long grid;
} ss_chain_resume;

/* ss_chain_run_exact's status when it hands the run over (see below). */
#define SS_CHAIN_HANDOVER 100

/* The two paths, after ss_chain_check and option checks by ss_chain_run;
 * both add to *sum. The exact path, when its rounding can no longer resolve
 * the bit's speed (a string whose state is many orders of magnitude above
 * the friction's scale: slips that end with the bit accelerating), fails
 * with SS_ERR_NUMERIC, or, given a resume, fills it and returns
 * SS_CHAIN_HANDOVER (its samples so far written). CVODE starts from rest,
 * or from a resume. */
int ss_chain_run_exact(const ss_chain *c, const ss_chain_options *o, ss_chain_sample_fn fn,
                       void *user, ss_chain_summary *sum, ss_chain_resume *handover, ss_error *err);
int ss_chain_run_cvode(const ss_chain *c, const ss_chain_options *o, ss_chain_sample_fn fn,
                       void *user, ss_chain_summary *sum, const ss_chain_resume *from, ss_error *err);
/* 1 when the exact path can take this chain (Coulomb law; the caller
 * learns of non-diagonalisable phases from ss_chain_run_exact's error). */
int ss_chain_exact_applies(const ss_chain *c);

#endif
