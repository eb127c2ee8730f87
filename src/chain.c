/*
 * The lumped string as a value: allocation, validation, and the choice of
 * integration path for a run (exact modal path for Coulomb friction, CVODE
 * otherwise; src/chain_impl.h).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "chain_impl.h"
#include "error.h"

ss_chain *ss_chain_create(size_t nodes)
{
    if (nodes < 2 || nodes > ((size_t)1 << 24))
        return NULL;
    ss_chain *c = calloc(1, sizeof *c);
    double *block = calloc(4 * nodes, sizeof *block);
    if (!c || !block) {
        free(c);
        free(block);
        return NULL;
    }
    c->nodes = nodes;
    c->inertia = block;
    c->stiffness = block + nodes;
    c->damping = block + 2 * nodes;
    c->ground_damping = block + 3 * nodes;
    c->friction.law = &ss_friction_coulomb;
    return c;
}

void ss_chain_free(ss_chain **chain)
{
    if (!chain || !*chain)
        return;
    free((*chain)->inertia);
    free(*chain);
    *chain = NULL;
}

static int check_array(const double *v, size_t count, size_t first, const char *name, int positive,
                       ss_error *err)
{
    for (size_t i = first; i < count; i++) {
        int bad = !isfinite(v[i]) || (positive ? !(v[i] > 0.0) : !(v[i] >= 0.0));
        if (bad) {
            char key[64];
            snprintf(key, sizeof key, "chain.%s.%zu", name, i + 1);
            return ss_error_set(err, SS_ERR_INPUT, key, "%s = %g: must be finite and %s", key, v[i],
                                positive ? "> 0" : ">= 0");
        }
    }
    return SS_OK;
}

static int check_number(double v, const char *key, int positive, ss_error *err)
{
    if (isfinite(v) && (positive ? v > 0.0 : v >= 0.0))
        return SS_OK;
    return ss_error_set(err, SS_ERR_INPUT, key, "%s = %g: must be finite and %s", key, v,
                        positive ? "> 0" : ">= 0");
}

int ss_chain_check(const ss_chain *c, ss_error *err)
{
    if (!c || c->nodes < 2 || !c->inertia)
        return ss_error_set(err, SS_ERR_INPUT, "chain", "the string needs at least two nodes (drive and bit)");
    size_t n = c->nodes;
    int speed = c->drive.mode == SS_DRIVE_SPEED;
    int st = check_array(c->inertia, n, speed ? 1 : 0, "inertia", 1, err);
    if (!st)
        st = check_array(c->stiffness, n - 1, 0, "stiffness", 1, err);
    if (!st)
        st = check_array(c->damping, n - 1, 0, "damping", 0, err);
    if (!st)
        st = check_array(c->ground_damping, n, 0, "ground_damping", 0, err);
    if (st)
        return st;
    switch (c->drive.mode) {
    case SS_DRIVE_SPEED:
        st = check_number(c->drive.speed, "drive.speed", 1, err);
        break;
    case SS_DRIVE_TORQUE:
        st = check_number(c->drive.torque, "drive.torque", 0, err);
        break;
    case SS_DRIVE_PI:
        st = check_number(c->drive.speed, "drive.speed", 1, err);
        if (!st)
            st = check_number(c->drive.kp, "drive.kp", 0, err);
        if (!st)
            st = check_number(c->drive.ki, "drive.ki", 0, err);
        break;
    default:
        return ss_error_set(err, SS_ERR_INPUT, "drive.mode", "drive mode %d: must be speed, torque or pi",
                            c->drive.mode);
    }
    if (st)
        return st;
    const ss_friction *f = &c->friction;
    st = check_number(f->kinetic_torque, "friction.kinetic_torque", 0, err);
    if (!st)
        st = check_number(f->static_torque, "friction.static_torque", 0, err);
    if (st)
        return st;
    if (f->static_torque < f->kinetic_torque)
        return ss_error_set(err, SS_ERR_INPUT, "friction.static_torque",
                            "static torque %g N m is below the kinetic torque %g N m: must be >= it",
                            f->static_torque, f->kinetic_torque);
    if (ss_friction_law_of(f)->speed_dependent)
        return check_number(f->stribeck_speed, "friction.stribeck_speed", 1, err);
    return SS_OK;
}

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
    int st = ss_chain_options_check(c, o, err);
    if (st)
        return st;
    ss_chain_summary local;
    if (!summary)
        summary = &local;
    *summary = (ss_chain_summary){0};
    if (o->method == SS_METHOD_EXACT) {
        summary->method = SS_METHOD_EXACT;
        return ss_chain_run_exact(c, o, fn, user, summary, NULL, err);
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
        st = ss_chain_run_exact(c, o, fn, user, summary, &from, &local_err);
        if (st == SS_CHAIN_HANDOVER) {
            summary->method = SS_METHOD_CVODE;
            summary->exact_until = from.t;
            st = ss_chain_run_cvode(c, o, fn, user, summary, &from, err);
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
    return ss_chain_run_cvode(c, o, fn, user, summary, NULL, err);
}
