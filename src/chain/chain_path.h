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

/* What a caller beyond the samples may ask of a run (src/chain/chain_verdict.c):
 * on_switch gets the full state at every mode switch (w_bit = 0 at a slip's
 * end; the old phase and the new), and may stop the run by returning
 * non-zero (SS_STOPPED). certify ends the run, once a phase is proven to
 * last for ever, with SS_STEADY_SLIDING (a slip whose bit speed provably
 * never returns to zero) or SS_STEADY_STUCK (a stick whose hold torque
 * provably stays inside +-T_S); sum->t_end is then the time from which it
 * is proven. The exact path proves it by its modal transient bound
 * (chain_exact.c, certified_after), CVODE by a Lyapunov function
 * (chain_certify.c). certified_state, if not NULL (CVODE path only, for
 * tests), gets the full state at a CVODE certificate (ss_chain_state_size
 * entries). end_state and end_phase, if not NULL (CVODE path only, for the
 * step API of src/sim/sim.c), get the state and the phase where the run
 * ended (SS_OK: at opts->duration; SS_STOPPED: at the last sample). NULL
 * hooks: none of these. */
typedef struct ss_chain_hooks {
    int (*on_switch)(void *user, double t, const double *y, int from_phase, int to_phase);
    void *user;
    int certify;
    double *certified_state;
    double *end_state;
    int *end_phase;
} ss_chain_hooks;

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
                       void *user, ss_chain_summary *sum, ss_chain_resume *handover,
                       const ss_chain_hooks *hooks, ss_error *err);
int ss_chain_run_cvode(const ss_chain *c, const ss_chain_options *o, ss_chain_sample_fn fn,
                       void *user, ss_chain_summary *sum, const ss_chain_resume *from,
                       const ss_chain_hooks *hooks, ss_error *err);
/* ss_chain_run with hooks (NULL: ss_chain_run itself). */
int ss_chain_run_hooked(const ss_chain *c, const ss_chain_options *o, ss_chain_sample_fn fn, void *user,
                        const ss_chain_hooks *hooks, ss_chain_summary *summary, ss_error *err);
/* 1 when the exact path can take this chain (Coulomb law; the caller
 * learns of non-diagonalisable phases from ss_chain_run_exact's error). */
int ss_chain_exact_applies(const ss_chain *c);

#endif
