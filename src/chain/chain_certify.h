/*
 * Internal: Lyapunov certificates of the phases that last for ever, for the
 * CVODE path of the lumped string (src/chain/chain_certify.c has the method:
 * Bartels-Stewart for A_L^T P + P A_L = -I, the sublevel set V <= rho).
 * One ss_chain_cert per run; each phase kind (stick, slip forward, slip
 * backward) is prepared on its first check and cached; no global state.
 */
#ifndef STICKSLIP_CHAIN_CERTIFY_H
#define STICKSLIP_CHAIN_CERTIFY_H

#include "chain/chain_impl.h"

typedef struct ss_chain_cert ss_chain_cert;

/* A certifier for chain c integrated with CVODE's tolerances rtol, atol
 * (they size the margin for the integration's error). NULL: out of memory. */
ss_chain_cert *ss_chain_cert_create(const ss_chain *c, double rtol, double atol);
void ss_chain_cert_free(ss_chain_cert *k);
/* 1 when the phase `phase` at state y (the shared layout, chain_impl.h) is
 * proven to last for ever (a slip that never returns to w_bit = 0, a stick
 * whose hold torque stays inside +-T_S); 0 when not (or no certificate for
 * this phase kind exists); SS_ERR_NOMEM (message in err) out of memory. */
int ss_chain_cert_check(ss_chain_cert *k, int phase, const double *y, ss_error *err);
/* For tests: V(y) = (y - y*)^T P (y - y*) of the phase kind, and its level:
 * rho of the invariant set (slip), or the V(t0) bound of the stick's proof
 * is not kept, so *level = rho for slips and INFINITY for the stick.
 * Returns 1 when the phase kind has a certificate, 0 when not, < 0 error. */
int ss_chain_cert_level(ss_chain_cert *k, int phase, const double *y, double *v, double *level, ss_error *err);

#endif
