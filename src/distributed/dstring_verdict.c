/*
 * The verdict of a distributed string (ss_dstring_decide in dstring.h,
 * docs/distributed.md "Verdicts"): one run from rest, step by step through
 * the run's probe, up to the budget. The string breaks away when the last
 * part with friction that was stuck moves (as the window measure has it).
 * At each breakaway its state goes to the return map of
 * src/core/return_map.h as a signature that a step's shift of the grid
 * moves little: the twist and the angular momentum summed from the bit up
 * (segment j holds twist tau_j dt/Z_j and momentum Z_j w_j dt), the drive
 * and bit speeds, the PI integral, ZTorque's filter states, LuGre's bristle state z at the bit. Breakaways fall on the grid's steps, so
 * two returns of one cycle are up to a step apart in phase: each return
 * carries its grid floor (the distance of its signature from the one a step
 * before), and a cycle repeats within twice that or the tolerance. Its
 * statistics are taken over as many whole cycles as the ring holds that
 * repeat as closely (the period is their mean, to a step over their
 * number). Sliding comes from the energy certificate of
 * src/distributed/dstring_certify.c, checked once every n steps while
 * everything slides. No stuck verdict: under a speed or PI drive a stuck
 * string always breaks away, and under a motor torque no certificate is
 * built yet (such a run ends undecided).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "chain/verdict_ring.h"
#include "core/error.h"
#include "distributed/dstring_impl.h"

typedef struct dverdict {
    const ss_dstring *s;
    ss_return_map map;
    int *group;
    double *sig, *sig_prev; /* [size] the signatures at a breakaway and a step before it */
    ss_verdict_ring ring;
    ss_dstring_certificate cert;
    long check_every;
    int prev_stuck, started;
    int found, sliding;
    double sliding_time;
    ss_return_cycle cycle;
} dverdict;

/* The signature of a state: entries 0 .. n-2 twist above segment j's top
 * down to the bit, n-1 .. 2n-3 momentum likewise, then drive speed, bit
 * speed, PI integral. */
static void signature(const ss_dstring *s, const double *a, const double *b, const double drive[4], double bit_speed,
                      double bit_z, double *out)
{
    size_t n = s->nodes, m = n - 1;
    double twist = 0.0, momentum = s->bit_inertia * bit_speed, h = s->step;
    for (size_t j = m; j-- > 0;) {
        double Z = s->impedance[j];
        twist += 0.5 * (a[j] + b[j + 1]) * h / Z;
        momentum += 0.5 * (a[j] - b[j + 1]) * h;
        out[j] = twist;
        out[m + j] = momentum;
    }
    /* the ends' speeds where they are states (a massless bit's follows from the waves) */
    out[2 * m] = drive[0];
    out[2 * m + 1] = s->bit_inertia > 0.0 ? bit_speed : 0.0;
    out[2 * m + 2] = drive[1];
    out[2 * m + 3] = drive[2]; /* ZTorque's filters (0 without them) */
    out[2 * m + 4] = drive[3];
    out[2 * m + 5] = bit_z; /* LuGre's bristle state (0 without it), a group of its own */
}

static int on_step(void *user, const ss_dstring_probe *p)
{
    dverdict *v = user;
    int stuck = p->stuck;
    if (!v->started) {
        v->started = 1;
        v->prev_stuck = stuck;
        ss_verdict_ring_add(&v->ring, p->sample, 0);
        return 0;
    }
    int breakaway = v->prev_stuck && !stuck;
    if (breakaway) {
        ss_verdict_ring_close(&v->ring, p->sample, v->prev_stuck);
        signature(v->s, p->a, p->b, p->drive, p->bit_speed, p->bit_z, v->sig);
        signature(v->s, p->a_prev, p->b_prev, p->drive_prev, p->bit_speed_prev, p->bit_z_prev, v->sig_prev);
        v->prev_stuck = stuck;
        if (ss_return_map_push_on_grid(&v->map, p->sample->t, v->sig, v->sig_prev, &v->cycle)) {
            v->found = 1;
            return 1;
        }
        return 0;
    }
    ss_verdict_ring_add(&v->ring, p->sample, v->prev_stuck);
    v->prev_stuck = stuck;
    if (!stuck && p->step % v->check_every == 0 && ss_dstring_certified(v->s, &v->cert, p)) {
        v->sliding = 1;
        v->sliding_time = p->sample->t;
        return 1;
    }
    return 0;
}

/* Whole cycles back from the last return that repeat as closely as the
 * cycle was accepted (at least one; as many as the ring holds). */
static long whole_cycles(const dverdict *v, int k, double tol)
{
    double accept = fmax(tol, v->cycle.bound);
    long j = 1;
    while ((j + 1) * k <= v->map.depth - 1 && (j + 1) * k <= v->map.count - 1 &&
           ss_return_map_distance_back(&v->map, (j + 1) * k) <= accept)
        j++;
    return j;
}

static void free_verdict(dverdict *v)
{
    free(v->group);
    free(v->sig);
    free(v->sig_prev);
    ss_return_map_free(&v->map);
    ss_verdict_ring_free(&v->ring);
    ss_dstring_certificate_free(&v->cert);
}

int ss_dstring_decide(const ss_dstring *s, const ss_chain_verdict_options *vo, ss_chain_verdict *out, ss_error *err)
{
    ss_verdict_clear(out);
    int st = ss_chain_verdict_options_check(vo, err);
    if (st || (st = ss_dstring_check(s, err)))
        return st;
    if (s->drive.mode != SS_DRIVE_TORQUE && s->drive.profile)
        return ss_error_set(err, SS_ERR_INPUT, "drive.speed_file",
                            "drive.speed_file (or a drive.rpm schedule): a speed over time has no limit cycle to "
                            "prove; measure a window instead (run.duration, run.settle) or simulate");
    if (s->n_switches)
        return ss_error_set(err, SS_ERR_INPUT, "run.schedule",
                            "run.schedule: a drive.mode schedule has no limit cycle to prove; measure a window "
                            "instead (run.duration, run.settle) or simulate");
    if (s->load)
        return ss_error_set(err, SS_ERR_INPUT, "run.schedule",
                            "run.schedule: a bit's load over time has no limit cycle to prove; measure a window "
                            "instead (run.duration, run.settle) or simulate");
    int k_max = vo->k_max > 0 ? vo->k_max : SS_VERDICT_K_MAX;
    double tol = vo->tolerance > 0.0 ? vo->tolerance : SS_VERDICT_TOLERANCE;
    dverdict v;
    memset(&v, 0, sizeof v);
    v.s = s;
    size_t n = s->nodes, m = 2 * (n - 1) + 6;
    v.group = malloc(m * sizeof *v.group);
    v.sig = malloc(m * sizeof *v.sig);
    v.sig_prev = malloc(m * sizeof *v.sig_prev);
    if (!v.group || !v.sig || !v.sig_prev || ss_return_map_init(&v.map, m, v.group, k_max, tol) ||
        ss_verdict_ring_init(&v.ring, v.map.depth) || ss_dstring_certificate_init(s, &v.cert)) {
        free_verdict(&v);
        return ss_error_set(err, SS_ERR_NOMEM, "", "verdict: out of memory for a string of %zu nodes", n);
    }
    for (size_t i = 0; i < m; i++)
        v.group[i] = i < n - 1 ? 0 : i < 2 * (n - 1) ? 1 : i < 2 * (n - 1) + 2 ? 2 : i < 2 * (n - 1) + 3 ? 3 : i < 2 * (n - 1) + 5 ? 4 : 5;
    v.check_every = (long)n > 64 ? (long)n : 64;
    double steps = floor(vo->max_duration / s->step * (1.0 + 1e-12));
    ss_dstring_options o = {vo->max_duration, steps < 1e12 ? (long)steps + 1 : 1};
    st = ss_dstring_run_probed(s, &o, NULL, NULL, NULL, NULL, on_step, &v, NULL, err);
    double t_end = v.ring.prev.t;
    out->method = SS_METHOD_AUTO;
    out->breakaways = v.ring.breakaways;
    out->time = t_end;
    if (st < 0) {
        /* a failure of the run */
    } else if (v.sliding) {
        out->verdict = SS_VERDICT_SLIDING;
        out->time = v.sliding_time;
        out->stats.stuck = 0;
        out->stats.stick_fraction = 0.0;
        st = SS_OK;
    } else {
        long intervals = v.found ? v.cycle.k * whole_cycles(&v, v.cycle.k, tol) : 0;
        ss_verdict_conclude(&v.map, &v.ring, v.found, &v.cycle, intervals, t_end, out);
        out->at_grid_resolution = v.found && v.cycle.on_grid;
        st = SS_OK;
    }
    out->stats.method = SS_METHOD_AUTO;
    free_verdict(&v);
    return st;
}
