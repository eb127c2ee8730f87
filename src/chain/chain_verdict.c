/*
 * The verdict of a lumped string (ss_chain_decide in chain.h): one run from
 * rest, up to a budget of simulated time, that ends as soon as something is
 * proven. At every breakaway the run hands its full state (twists, speeds,
 * PI integral, a friction law's internal states; not the bit angle) to the
 * model-free return-map detector of
 * src/core/return_map.h, which stops it once a k-cycle (k <= k_max) repeats
 * within the tolerance: stick-slip, with statistics over exactly those k
 * breakaway intervals (each interval's are accumulated from its samples and
 * closed at its breakaway from the switch state itself). The exact path
 * certifies phases that last for ever (chain_exact.c's certified_after:
 * the modal transient bound of a slip whose steady bit speed is positive,
 * or of a stick whose steady hold torque is inside +-T_S): sliding, stuck;
 * the CVODE path by a Lyapunov function of the phase's equilibrium
 * (chain_certify.c: the sublevel set that keeps the bit slipping, or the
 * hold torque inside +-T_S).
 * A budget that runs out with breakaways still coming and no cycle is
 * irregular (statistics over the last 3 k_max intervals) unless the return
 * map still contracts towards a k-cycle (undecided, with that k and an
 * estimate of the time the proof still needs); anything else undecided.
 * A later string model plugs in the same way: its state at breakaways to
 * the return map, its own certificates.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "chain/chain_path.h"
#include "core/error.h"
#include "core/return_map.h"
#include "chain/verdict_ring.h"

const char *ss_verdict_name(int verdict)
{
    switch (verdict) {
    case SS_VERDICT_STICK_SLIP:
        return "stick-slip";
    case SS_VERDICT_SLIDING:
        return "sliding";
    case SS_VERDICT_STUCK:
        return "stuck";
    case SS_VERDICT_IRREGULAR:
        return "irregular";
    default:
        return "undecided";
    }
}

typedef struct vrun {
    const ss_chain *c;
    ss_return_map map;
    int *group;
    double *point; /* [map size] a law with memory: the breakaway state with its friction states */
    ss_verdict_ring ring;
    int found;
    ss_return_cycle cycle;
} vrun;

static int accumulate(void *user, const ss_chain_sample *s)
{
    vrun *v = user;
    ss_verdict_ring_add(&v->ring, s, v->ring.prev.phase == SS_PHASE_STICK);
    return 0;
}

static int on_switch(void *user, double t, const double *y, int from, int to)
{
    vrun *v = user;
    if (!(from == SS_PHASE_STICK && to != SS_PHASE_STICK))
        return 0;
    /* Close the interval at the breakaway itself, from its state. */
    ss_chain_sample s;
    double friction = ss_chain_smooth(v->c) ? ss_chain_friction_at(v->c, SS_PHASE_STICK, y) : -ss_chain_hold_torque(v->c, y);
    ss_chain_sample_fill(v->c, t, y, SS_PHASE_STICK, friction, 1, &s);
    ss_verdict_ring_close(&v->ring, &s, v->ring.prev.phase == SS_PHASE_STICK);
    if (v->point) { /* twists, speeds, integral, then the law's states */
        size_t n2 = 2 * v->c->nodes, k = ss_friction_states(&v->c->friction);
        memcpy(v->point, y, n2 * sizeof *y);
        memcpy(v->point + n2, y + SS_CHAIN_FRICTION_STATE(v->c, 0), k * sizeof *y);
        y = v->point;
    }
    if (ss_return_map_push(&v->map, t, y, &v->cycle)) {
        v->found = 1;
        return 1;
    }
    return 0;
}

int ss_chain_verdict_options_check(const ss_chain_verdict_options *vo, ss_error *err)
{
    if (!(vo->max_duration > 0.0) || !isfinite(vo->max_duration))
        return ss_error_set(err, SS_ERR_INPUT, "run.max_duration", "run.max_duration = %g s: must be finite and > 0",
                            vo->max_duration);
    if (!(vo->tolerance >= 0.0 && vo->tolerance < 1.0))
        return ss_error_set(err, SS_ERR_INPUT, "verdict.tolerance",
                            "verdict.tolerance = %g: must be > 0 and < 1 (0 in the options: the default %g)", vo->tolerance,
                            SS_VERDICT_TOLERANCE);
    if (vo->k_max < 0 || vo->k_max > SS_VERDICT_K_LIMIT)
        return ss_error_set(err, SS_ERR_INPUT, "verdict.k_max", "verdict.k_max = %d: must be 0 (default %d) to %d",
                            vo->k_max, SS_VERDICT_K_MAX, SS_VERDICT_K_LIMIT);
    return SS_OK;
}

int ss_chain_decide(const ss_chain *c, const ss_chain_options *opts, const ss_chain_verdict_options *vo,
                    ss_chain_verdict *out, ss_error *err)
{
    ss_verdict_clear(out);
    int st = ss_chain_verdict_options_check(vo, err);
    if (st)
        return st;
    if (c->drive.mode != SS_DRIVE_TORQUE && c->drive.profile)
        return ss_error_set(err, SS_ERR_INPUT, "drive.speed_file",
                            "drive.speed_file (or a drive.rpm schedule): a speed over time has no limit cycle to prove; "
                            "measure a window instead (run.duration, run.settle) or simulate");
    if (c->load || c->n_switches)
        return ss_error_set(err, SS_ERR_INPUT, "run.schedule",
                            "run.schedule: a bit's load or a drive over time has no limit cycle to prove; measure a window instead "
                            "(run.duration, run.settle) or simulate");
    ss_chain_options o = *opts;
    o.duration = vo->max_duration;
    if ((st = ss_chain_options_check(c, &o, err)))
        return st;
    int k_max = vo->k_max > 0 ? vo->k_max : SS_VERDICT_K_MAX;
    double tol = vo->tolerance > 0.0 ? vo->tolerance : SS_VERDICT_TOLERANCE;
    vrun v;
    memset(&v, 0, sizeof v);
    v.c = c;
    /* twists, speeds, integral: all but the bit angle (and ZTorque's
     * filters); a law with memory's states as a group of their own */
    size_t n = c->nodes, m = 2 * n + ss_friction_states(&c->friction);
    v.group = malloc(m * sizeof *v.group);
    v.point = m > 2 * n ? malloc(m * sizeof *v.point) : NULL;
    if (!v.group || (m > 2 * n && !v.point) || ss_return_map_init(&v.map, m, v.group, k_max, tol) ||
        ss_verdict_ring_init(&v.ring, v.map.depth)) {
        free(v.group);
        free(v.point);
        ss_return_map_free(&v.map);
        ss_verdict_ring_free(&v.ring);
        return ss_error_set(err, SS_ERR_NOMEM, "", "verdict: out of memory");
    }
    for (size_t i = 0; i < m; i++)
        v.group[i] = i < n - 1 ? 0 : i < 2 * n - 1 ? 1 : i < 2 * n ? 2 : 3;
    /* the Lyapunov certificates are of the linear PI: none with a torque
     * limit (a cycle is still proven by its return; sliding or stuck then
     * stay undecided) */
    int certify = !ss_drive_limited(&c->drive);
    ss_chain_hooks hooks = {on_switch, &v, certify, NULL, NULL, NULL};
    ss_chain_summary sum;
    st = ss_chain_run_hooked(c, &o, accumulate, &v, &hooks, &sum, err);
    out->method = sum.method;
    out->exact_until = sum.exact_until;
    out->breakaways = v.ring.breakaways;
    out->time = sum.t_end;
    if (st < 0 && st != SS_ERR_EVENT_LIMIT) {
        /* a failure, not a budget */
    } else if (st == SS_STEADY_SLIDING || st == SS_STEADY_STUCK) {
        out->verdict = st == SS_STEADY_SLIDING ? SS_VERDICT_SLIDING : SS_VERDICT_STUCK;
        out->stats.stuck = st == SS_STEADY_STUCK;
        out->stats.stick_fraction = st == SS_STEADY_STUCK ? 1.0 : 0.0;
        st = SS_OK;
    } else {
        int found = st == SS_STOPPED && v.found;
        ss_verdict_conclude(&v.map, &v.ring, found, &v.cycle, found ? v.cycle.k : 0, sum.t_end, out);
        if (!found && st == SS_OK)
            out->time = vo->max_duration;
        st = SS_OK;
    }
    out->stats.method = sum.method;
    out->stats.exact_until = sum.exact_until;
    free(v.group);
    free(v.point);
    ss_verdict_ring_free(&v.ring);
    ss_return_map_free(&v.map);
    return st;
}
