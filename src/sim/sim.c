/*
 * The step API (include/stickslip/sim/sim.h): a lumped string built from a
 * config (ss_config_chain) and advanced one interval at a time by the CVODE
 * path from the state where the last interval ended (ss_chain_resume), the
 * drive replaced for the interval by the caller's command: a constant motor
 * torque (drive.mode = torque), an imposed speed (drive.mode = speed, the
 * drive node's speed set at the interval's start) or the config's own
 * drive. The run's grid is the single time t_next (grid index 1 of step
 * t_next), so CVODE takes the steps it would take anyway and writes the
 * end sample there; its end state comes back through the run's hooks. The
 * PI integral is part of the state and only moves under a built-in PI.
 */
#include "stickslip/sim/sim.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "chain/chain_path.h"
#include "core/error.h"

struct ss_sim {
    ss_chain *chain;     /* the string; its drive the config's, the command's during an advance */
    int has_inertia;     /* drive.inertia given: a motor torque has an inertia to act on */
    ss_chain_options opts; /* the config's solver keys (tolerances, events) */
    double t;
    int phase;
    double *y;           /* ss_chain_state_size entries */
    double *scratch;     /* the same, for an advance's end state */
    ss_drive last_drive; /* the drive of the last interval, for samples */
};

int ss_sim_create(const ss_config *cfg, size_t case_index, ss_sim **out, ss_error *err)
{
    *out = NULL;
    ss_params p;
    int st = ss_config_resolve(cfg, &p, err);
    if (st)
        return st;
    if (p.string_model != SS_STRING_LUMPED)
        return ss_error_set(err, SS_ERR_INPUT, "string.model",
                            "the step API runs the lumped string (string.model = lumped); this config's is %s",
                            p.string_model == SS_STRING_DISTRIBUTED ? "distributed" : "pendulum");
    if (case_index >= p.n_cases)
        return ss_error_set(err, SS_ERR_INPUT, "friction.mu_s", "friction case %zu: the config has %zu", case_index + 1,
                            p.n_cases);
    ss_sim *s = calloc(1, sizeof *s);
    if (!s)
        return ss_error_set(err, SS_ERR_NOMEM, "", "out of memory");
    st = ss_config_chain(cfg, case_index, &s->chain, err);
    if (!st)
        st = ss_config_solver(cfg, 1.0, 1.0, &s->opts, err);
    if (st) {
        ss_sim_free(&s);
        return st;
    }
    size_t n = ss_chain_state_size(s->chain);
    s->y = malloc(n * sizeof *s->y);
    s->scratch = malloc(n * sizeof *s->scratch);
    if (!s->y || !s->scratch) {
        ss_sim_free(&s);
        return ss_error_set(err, SS_ERR_NOMEM, "", "out of memory for %zu states", n);
    }
    s->last_drive = s->chain->drive;
    s->has_inertia = p.chain_given || ss_config_is_set(cfg, "drive.inertia");
    ss_chain_initial_state(s->chain, s->y);
    s->phase = ss_chain_stick_decision(s->chain, s->y);
    s->t = 0.0;
    *out = s;
    return SS_OK;
}

void ss_sim_free(ss_sim **sim)
{
    if (!sim || !*sim)
        return;
    ss_chain_free(&(*sim)->chain);
    free((*sim)->y);
    free((*sim)->scratch);
    free(*sim);
    *sim = NULL;
}

double ss_sim_time(const ss_sim *sim) { return sim->t; }

size_t ss_sim_state_size(const ss_sim *sim) { return 2 + ss_chain_state_size(sim->chain); }

/* The rock's torque on the bit in the state's phase (as the CVODE path's samples have it). */
static double friction_of(const ss_chain *c, int phase, const double *y)
{
    if (phase == SS_PHASE_STICK)
        return -ss_chain_hold_torque(c, y);
    return ss_chain_slip_friction(c, phase, y[SS_CHAIN_SPEED(c, c->nodes - 1)]);
}

void ss_sim_sample(const ss_sim *sim, ss_chain_sample *out)
{
    ss_chain c = *sim->chain; /* a view with the last interval's drive, for its motor torque */
    c.drive = sim->last_drive;
    ss_chain_sample_fill(&c, sim->t, sim->y, sim->phase, friction_of(&c, sim->phase, sim->y), 0, out);
}

/* The drive of an interval under the command; SS_OK or SS_ERR_INPUT. */
static int command_drive(const ss_sim *s, const ss_sim_input *in, ss_drive *d, ss_error *err)
{
    *d = s->chain->drive;
    if (!in)
        return ss_error_set(err, SS_ERR_INPUT, "input", "no command (ss_sim_input is NULL)");
    switch (in->command) {
    case SS_SIM_BUILT_IN:
        return SS_OK;
    case SS_SIM_MOTOR_TORQUE:
        if (!s->has_inertia)
            return ss_error_set(err, SS_ERR_INPUT, "drive.inertia",
                                "a motor torque acts on the top drive's inertia: the config needs drive.inertia");
        if (!isfinite(in->value))
            return ss_error_set(err, SS_ERR_INPUT, "input", "motor torque %g N m: must be finite", in->value);
        d->mode = SS_DRIVE_TORQUE;
        d->torque = in->value;
        return SS_OK;
    case SS_SIM_DRIVE_SPEED:
        if (!isfinite(in->value))
            return ss_error_set(err, SS_ERR_INPUT, "input", "drive speed %g rad/s: must be finite", in->value);
        d->mode = SS_DRIVE_SPEED;
        d->speed = in->value;
        d->profile = NULL; /* the command's speed, not a recorded one */
        return SS_OK;
    default:
        return ss_error_set(err, SS_ERR_INPUT, "input",
                            "command %d: must be SS_SIM_MOTOR_TORQUE, SS_SIM_DRIVE_SPEED or SS_SIM_BUILT_IN",
                            in->command);
    }
}

int ss_sim_advance(ss_sim *sim, double t_next, const ss_sim_input *in, ss_chain_sample_fn fn, void *user,
                   ss_error *err)
{
    if (!(t_next > sim->t) || !isfinite(t_next))
        return ss_error_set(err, SS_ERR_INPUT, "t_next", "t_next %.17g s: must be finite and after the current %.17g s",
                            t_next, sim->t);
    ss_drive d;
    int st = command_drive(sim, in, &d, err);
    if (st)
        return st;
    ss_chain *c = sim->chain;
    size_t n = ss_chain_state_size(c);
    memcpy(sim->scratch, sim->y, n * sizeof *sim->y);
    if (in->command == SS_SIM_DRIVE_SPEED)
        sim->scratch[SS_CHAIN_SPEED(c, 0)] = d.speed; /* imposed from the interval's start */
    ss_chain_options o = sim->opts;
    o.method = SS_METHOD_CVODE;
    o.duration = t_next;
    o.dt = t_next; /* the grid is t_next alone (index 1) */
    /* a stuck bit may break away at once (the new speed changes the damper's torque of a one-element string) */
    int phase = sim->phase == SS_PHASE_STICK ? ss_chain_stick_decision(c, sim->scratch) : sim->phase;
    ss_chain_resume from = {sim->t, sim->scratch, phase, 1};
    ss_chain_hooks hooks = {NULL, NULL, 0, NULL, sim->scratch, &phase};
    ss_chain_summary sum = {0};
    ss_drive keep = c->drive;
    size_t keep_switches = c->n_switches;
    c->drive = d;
    if (in->command != SS_SIM_BUILT_IN)
        c->n_switches = 0; /* the caller's command holds over the interval */
    st = ss_chain_options_check(c, &o, err);
    if (!st)
        st = ss_chain_run_cvode(c, &o, fn, user, &sum, &from, &hooks, err);
    c->drive = keep;
    c->n_switches = keep_switches;
    if (st != SS_OK && st != SS_STOPPED)
        return st;
    /* A stop on the first of a switch's two samples leaves the old phase
     * with the bit at rest: the switch's own decision picks the next. */
    if (st == SS_STOPPED && phase != SS_PHASE_STICK && sim->scratch[SS_CHAIN_SPEED(c, c->nodes - 1)] == 0.0)
        phase = ss_chain_stick_decision(c, sim->scratch);
    memcpy(sim->y, sim->scratch, n * sizeof *sim->y);
    sim->phase = phase;
    sim->t = st == SS_OK ? t_next : sum.t_end;
    sim->last_drive = d;
    /* the built-in drive: the last of the schedule's switches by now */
    for (size_t k = 0; in->command == SS_SIM_BUILT_IN && k < c->n_switches && c->switches[k].t <= sim->t; k++)
        sim->last_drive = c->switches[k].drive;
    return st;
}

void ss_sim_save(const ss_sim *sim, double *state)
{
    state[0] = sim->t;
    state[1] = (double)sim->phase;
    memcpy(state + 2, sim->y, ss_chain_state_size(sim->chain) * sizeof *state);
}

int ss_sim_restore(ss_sim *sim, const double *state, ss_error *err)
{
    const ss_chain *c = sim->chain;
    size_t n = ss_chain_state_size(c);
    for (size_t i = 0; i < n + 2; i++)
        if (!isfinite(state[i]))
            return ss_error_set(err, SS_ERR_INPUT, "state", "state[%zu] = %g: must be finite", i, state[i]);
    if (!(state[0] >= 0.0))
        return ss_error_set(err, SS_ERR_INPUT, "state", "time %g s: must be >= 0", state[0]);
    double phase = state[1];
    if (phase != SS_PHASE_STICK && phase != SS_PHASE_SLIP_FORWARD && phase != SS_PHASE_SLIP_BACKWARD)
        return ss_error_set(err, SS_ERR_INPUT, "state", "phase %g: must be %d (stick), %d or %d (slip)", phase,
                            SS_PHASE_STICK, SS_PHASE_SLIP_FORWARD, SS_PHASE_SLIP_BACKWARD);
    if (phase == SS_PHASE_STICK && state[2 + SS_CHAIN_SPEED(c, c->nodes - 1)] != 0.0)
        return ss_error_set(err, SS_ERR_INPUT, "state", "a stuck bit with speed %g rad/s: must be 0",
                            state[2 + SS_CHAIN_SPEED(c, c->nodes - 1)]);
    sim->t = state[0];
    sim->phase = (int)phase;
    memcpy(sim->y, state + 2, n * sizeof *sim->y);
    return SS_OK;
}
