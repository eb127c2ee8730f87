/*
 * Running the lumped string (ss_chain_run in chain.h): the run's options are
 * checked, then one of the two integration paths of src/chain/chain_path.h is
 * chosen (the exact modal path for Coulomb chains up to
 * SS_CHAIN_EXACT_AUTO_NODES nodes under auto, CVODE otherwise), and when the
 * exact path hands a run over, CVODE goes on from where it stopped. The
 * paths depend on the chain (src/chain/chain_impl.h), never on this file.
 */
#include <math.h>
#include <stdlib.h>

#include "chain/chain_path.h"
#include "core/error.h"

int ss_chain_options_check(const ss_chain *c, const ss_chain_options *o, ss_error *err)
{
    int st = ss_chain_check(c, err);
    if (st)
        return st;
    if (!(o->duration > 0.0) || !isfinite(o->duration))
        return ss_error_set(err, SS_ERR_INPUT, "duration", "duration %g s: must be finite and > 0", o->duration);
    if (!(o->dt > 0.0) || !isfinite(o->dt))
        return ss_error_set(err, SS_ERR_INPUT, "dt", "dt %g s: must be finite and > 0", o->dt);
    if (!(o->rtol >= 0.0 && o->rtol < 1.0) || !(o->atol >= 0.0) || !isfinite(o->atol))
        return ss_error_set(err, SS_ERR_INPUT, "solver.rtol",
                            "tolerances rtol %g, atol %g: need 0 <= rtol < 1 and 0 <= atol (0: default)", o->rtol,
                            o->atol);
    if (o->method == SS_METHOD_EXACT && ss_drive_limited(&c->drive))
        return ss_error_set(err, SS_ERR_INPUT, "solver.method",
                            "solver.method = exact: a drive at its torque limit (drive.torque_limit, drive.power_limit) runs "
                            "on cvode (or auto)");
    if (o->method == SS_METHOD_EXACT && c->n_switches)
        return ss_error_set(err, SS_ERR_INPUT, "solver.method",
                            "solver.method = exact: a schedule of the drive's mode runs on cvode (or auto)");
    if (o->method == SS_METHOD_EXACT && c->load)
        return ss_error_set(err, SS_ERR_INPUT, "solver.method",
                            "solver.method = exact: a schedule of the bit's load (bit.wob, bit.on_bottom) runs on cvode "
                            "(or auto)");
    if (o->method == SS_METHOD_EXACT && c->drive.mode != SS_DRIVE_TORQUE && c->drive.profile)
        return ss_error_set(err, SS_ERR_INPUT, "solver.method",
                            "solver.method = exact: a speed over time (drive.speed_file) runs on cvode (or auto)");
    if (o->method == SS_METHOD_EXACT && !ss_chain_exact_applies(c))
        return ss_error_set(err, SS_ERR_INPUT, "solver.method",
                            "solver.method = exact needs friction.law = coulomb (law here: %s); use cvode or auto",
                            ss_friction_law_of(&c->friction)->name);
    if (o->method == SS_METHOD_EXACT && c->nodes > SS_CHAIN_EXACT_MAX_NODES)
        return ss_error_set(err, SS_ERR_INPUT, "solver.method",
                            "solver.method = exact takes at most %d nodes (its decomposition is O(nodes^3)); this chain "
                            "has %zu: use cvode or auto",
                            SS_CHAIN_EXACT_MAX_NODES, c->nodes);
    if (o->method < SS_METHOD_AUTO || o->method > SS_METHOD_CVODE)
        return ss_error_set(err, SS_ERR_INPUT, "solver.method", "method %d: must be auto, exact or cvode", o->method);
    return SS_OK;
}

int ss_chain_run(const ss_chain *c, const ss_chain_options *o, ss_chain_sample_fn fn, void *user,
                 ss_chain_summary *summary, ss_error *err)
{
    return ss_chain_run_hooked(c, o, fn, user, NULL, summary, err);
}

int ss_chain_run_hooked(const ss_chain *c, const ss_chain_options *o, ss_chain_sample_fn fn, void *user,
                        const ss_chain_hooks *hooks, ss_chain_summary *summary, ss_error *err)
{
    int st = ss_chain_options_check(c, o, err);
    if (st)
        return st;
    ss_chain_summary local;
    if (!summary)
        summary = &local;
    *summary = (ss_chain_summary){0};
    if (o->method == SS_METHOD_EXACT) {
        summary->method = SS_METHOD_EXACT;
        return ss_chain_run_exact(c, o, fn, user, summary, NULL, hooks, err);
    }
    if (o->method == SS_METHOD_AUTO && ss_chain_exact_applies(c) && c->nodes <= SS_CHAIN_EXACT_AUTO_NODES) {
        ss_error local_err;
        ss_chain_resume from = {0.0, malloc(ss_chain_state_size(c) * sizeof(double)), 0, 0};
        if (!from.y)
            return ss_error_set(err, SS_ERR_NOMEM, "", "out of memory");
        summary->method = SS_METHOD_EXACT;
        /* An exact run refuses before its first sample (status
         * SS_ERR_NUMERIC, key "solver.method") when a phase is not
         * diagonalisable; CVODE takes over then from rest. When the exact
         * path's rounding cannot follow the bit any more, CVODE goes on from
         * where it stopped. */
        st = ss_chain_run_exact(c, o, fn, user, summary, &from, hooks, &local_err);
        if (st == SS_CHAIN_HANDOVER) {
            summary->method = SS_METHOD_CVODE;
            summary->exact_until = from.t;
            st = ss_chain_run_cvode(c, o, fn, user, summary, &from, hooks, err);
            free(from.y);
            return st;
        }
        free(from.y);
        if (!(st == SS_ERR_NUMERIC && summary->rows == 0)) {
            if (st < 0 && err)
                *err = local_err;
            return st;
        }
        *summary = (ss_chain_summary){0};
    }
    /* SS_METHOD_CVODE, or AUTO without the exact path (methods were checked). */
    summary->method = SS_METHOD_CVODE;
    return ss_chain_run_cvode(c, o, fn, user, summary, NULL, hooks, err);
}
