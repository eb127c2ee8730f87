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
 * PI integral is part of the state and only moves under a built-in PI. A
 * motor torque command may be of either sign (a motor that brakes): the
 * chain is checked as the config's drive with that torque set aside, the
 * config's own torque drive keeping drive.torque >= 0.
 *
 * The distributed string (string.model = distributed, ss_config_dstring at
 * the grid of string.cell_length) steps on its fixed grid: an advance runs
 * the stepping loop of src/distributed/dstring_run.c from the state where
 * the last one ended (ss_dstring_carry: every node's waves and stuck flag,
 * the drive's and the bit's state, the angles, the step and the energy
 * sums) to the first grid step at or after t_next, the string's drive
 * replaced by the command's (a torque drive on drive.inertia, a speed drive
 * whose speed is set at the interval's start, or the config's own). Its
 * state is that loop's, so intervals of the built-in drive are one run.
 */
#include "stickslip/sim/sim.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "chain/chain_path.h"
#include "core/error.h"
#include "distributed/dstring_impl.h"

struct ss_sim {
    ss_chain *chain;     /* the string; its drive the config's, the command's during an advance */
    int has_inertia;     /* drive.inertia given: a motor torque has an inertia to act on */
    ss_chain_options opts; /* the config's solver keys (tolerances, events) */
    double t;
    int phase;
    double *y;           /* ss_chain_state_size entries */
    double *scratch;     /* the same, for an advance's end state */
    ss_drive last_drive; /* the drive of the last interval, for samples */
    ss_dstring *ds;      /* distributed (chain NULL): the string, its drive the config's */
    double *block;       /* the two carries' arrays */
    ss_dstring_carry now, work; /* the state; an advance's copy */
};

/* The distributed string's number of saved doubles after its 6 arrays of n. */
enum { DIST_SCALARS = 24 };

static int create_dstring(const ss_config *cfg, size_t case_index, ss_sim *s, ss_error *err)
{
    int st = ss_config_dstring(cfg, case_index, 0.0, &s->ds, err);
    if (st)
        return st;
    size_t n = s->ds->nodes;
    s->block = calloc(12 * n, sizeof *s->block);
    if (!s->block)
        return ss_error_set(err, SS_ERR_NOMEM, "", "out of memory for a string of %zu nodes", n);
    ss_dstring_carry *c[2] = {&s->now, &s->work};
    for (int i = 0; i < 2; i++) {
        double *p = s->block + (size_t)i * 6 * n;
        c[i]->a = p;
        c[i]->b = p + n;
        c[i]->a_prev = p + 2 * n;
        c[i]->b_prev = p + 3 * n;
        c[i]->w = p + 4 * n;
        c[i]->state = p + 5 * n;
    }
    s->has_inertia = s->ds->drive_inertia > 0.0;
    ss_dstring_carry_start(s->ds, &s->now);
    return SS_OK;
}

static int phase_of_sigma(int sigma)
{
    return sigma == 0 ? SS_PHASE_STICK : sigma > 0 ? SS_PHASE_SLIP_FORWARD : SS_PHASE_SLIP_BACKWARD;
}

/* b = a, arrays and all (each its own). */
static void carry_copy(size_t n, ss_dstring_carry *b, const ss_dstring_carry *a)
{
    double *const dst[6] = {b->a, b->b, b->a_prev, b->b_prev, b->w, b->state};
    const double *const src[6] = {a->a, a->b, a->a_prev, a->b_prev, a->w, a->state};
    ss_dstring_carry keep = *b;
    *b = *a;
    for (int i = 0; i < 6; i++)
        memcpy(dst[i], src[i], n * sizeof *dst[i]);
    b->a = keep.a;
    b->b = keep.b;
    b->a_prev = keep.a_prev;
    b->b_prev = keep.b_prev;
    b->w = keep.w;
    b->state = keep.state;
}

int ss_sim_create(const ss_config *cfg, size_t case_index, ss_sim **out, ss_error *err)
{
    *out = NULL;
    ss_params p;
    int st = ss_config_resolve(cfg, &p, err);
    if (st)
        return st;
    if (p.string_model != SS_STRING_LUMPED && p.string_model != SS_STRING_DISTRIBUTED)
        return ss_error_set(err, SS_ERR_INPUT, "string.model",
                            "the step API runs the lumped or the distributed string (string.model = lumped or "
                            "distributed); this config's is the pendulum");
    if (case_index >= p.n_cases)
        return ss_error_set(err, SS_ERR_INPUT, "friction.mu_s", "friction case %zu: the config has %zu", case_index + 1,
                            p.n_cases);
    ss_sim *s = calloc(1, sizeof *s);
    if (!s)
        return ss_error_set(err, SS_ERR_NOMEM, "", "out of memory");
    if (p.string_model == SS_STRING_DISTRIBUTED) {
        st = create_dstring(cfg, case_index, s, err);
        if (!st && ss_friction_states(&s->ds->bit))
            st = ss_error_set(err, SS_ERR_INPUT, "friction.law",
                              "friction.law = %s: the step API takes coulomb or exponential (a law with memory runs on "
                              "simulate and cycle)", ss_friction_law_of(&s->ds->bit)->name);
        if (st) {
            ss_sim_free(&s);
            return st;
        }
        s->last_drive = s->ds->drive;
        s->phase = phase_of_sigma(s->now.bit_sigma);
        *out = s;
        return SS_OK;
    }
    st = ss_config_chain(cfg, case_index, &s->chain, err);
    if (!st && ss_friction_states(&s->chain->friction))
        st = ss_error_set(err, SS_ERR_INPUT, "friction.law",
                          "friction.law = %s: the step API takes coulomb or exponential (a law with memory runs on "
                          "simulate and cycle)", ss_friction_law_of(&s->chain->friction)->name);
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
    ss_dstring_free(&(*sim)->ds);
    free((*sim)->block);
    free((*sim)->y);
    free((*sim)->scratch);
    free(*sim);
    *sim = NULL;
}

double ss_sim_time(const ss_sim *sim) { return sim->ds ? (double)sim->now.step * sim->ds->step : sim->t; }

double ss_sim_grid_step(const ss_sim *sim) { return sim->ds ? sim->ds->step : 0.0; }

size_t ss_sim_state_size(const ss_sim *sim)
{
    return sim->ds ? 2 + 6 * sim->ds->nodes + DIST_SCALARS : 2 + ss_chain_state_size(sim->chain);
}

/* The rock's torque on the bit in the state's phase (as the CVODE path's samples have it). */
static double friction_of(const ss_chain *c, int phase, const double *y)
{
    if (phase == SS_PHASE_STICK)
        return -ss_chain_hold_torque(c, y);
    return ss_chain_slip_friction(c, phase, y[SS_CHAIN_SPEED(c, c->nodes - 1)]);
}

void ss_sim_sample(const ss_sim *sim, ss_chain_sample *out)
{
    if (sim->ds) {
        ss_dstring_carry_sample(sim->ds, &sim->now, out);
        return;
    }
    ss_chain c = *sim->chain; /* a view with the last interval's drive, for its motor torque */
    c.drive = sim->last_drive;
    ss_chain_sample_fill(&c, sim->t, sim->y, sim->phase, friction_of(&c, sim->phase, sim->y), 0, out);
}

/* The drive of an interval under the command; SS_OK or SS_ERR_INPUT. */
static int command_drive(const ss_sim *s, const ss_sim_input *in, ss_drive *d, ss_error *err)
{
    *d = s->ds ? s->ds->drive : s->chain->drive;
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

/* The distributed string over the interval: the grid's steps to the first
 * at or after t_next, under the command's drive. */
static int advance_dstring(ss_sim *sim, double t_next, const ss_sim_input *in, const ss_drive *d,
                           ss_chain_sample_fn fn, void *user, ss_error *err)
{
    const ss_dstring *s = sim->ds;
    const double h = s->step, now = (double)sim->now.step * h;
    double q = ceil(t_next / h * (1.0 - 1e-12)); /* a time within rounding of a grid time is that time */
    if (!(q <= 1e15))
        return ss_error_set(err, SS_ERR_INPUT, "t_next", "t_next %.17g s is %.3g steps of %g s: more than 1e15",
                            t_next, q, h);
    long end = (long)q;
    if (end <= sim->now.step)
        return ss_error_set(err, SS_ERR_INPUT, "t_next",
                            "t_next %.17g s: the first grid time at or after it is the current %.17g s (grid step "
                            "%.17g s); an interval must reach the next grid time",
                            t_next, now, h);
    ss_dstring view = *s;
    view.drive = *d;
    view.drive.torque = 0.0; /* checked as the config's drive; a command's torque is of either sign (a brake) */
    if (in->command == SS_SIM_MOTOR_TORQUE)
        view.drive.torque_limit = view.drive.power_limit = 0.0; /* the caller's torque, as it is */
    if (in->command != SS_SIM_BUILT_IN) {
        view.switches = NULL; /* the caller's command holds over the interval */
        view.n_switches = 0;
    }
    int st = ss_dstring_check(&view, err);
    if (st)
        return st;
    view.drive.torque = d->torque;
    size_t n = s->nodes;
    carry_copy(n, &sim->work, &sim->now);
    if (in->command == SS_SIM_DRIVE_SPEED) {
        /* imposed from the interval's start: the drive's speed, and the
         * packet it sends over the first step when the speed is held */
        sim->work.drive.w = d->speed;
        if (!ss_drive_limited(d)) {
            double b_top = sim->work.b_prev[1], Z0 = s->impedance[0];
            sim->work.w0 = d->speed;
            sim->work.a[0] = b_top + 2.0 * Z0 * d->speed;
            sim->work.motor = b_top + Z0 * d->speed + s->drive_damping * d->speed;
        }
    }
    st = ss_dstring_run_carry(&view, &sim->work, end, fn, user, &sim->work, err);
    if (st != SS_OK && st != SS_STOPPED)
        return st;
    ss_dstring_carry keep = sim->now;
    sim->now = sim->work;
    sim->work = keep;
    sim->phase = phase_of_sigma(sim->now.bit_sigma);
    sim->last_drive = *d;
    return st;
}

int ss_sim_advance(ss_sim *sim, double t_next, const ss_sim_input *in, ss_chain_sample_fn fn, void *user,
                   ss_error *err)
{
    double t_now = ss_sim_time(sim);
    if (!(t_next > t_now) || !isfinite(t_next))
        return ss_error_set(err, SS_ERR_INPUT, "t_next", "t_next %.17g s: must be finite and after the current %.17g s",
                            t_next, t_now);
    ss_drive d;
    int st = command_drive(sim, in, &d, err);
    if (st)
        return st;
    if (sim->ds)
        return advance_dstring(sim, t_next, in, &d, fn, user, err);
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
    /* checked as the config's drive (a torque drive's drive.torque >= 0);
     * a command's torque is of either sign (a motor that brakes) */
    c->drive.torque = in->command == SS_SIM_MOTOR_TORQUE ? 0.0 : d.torque;
    st = ss_chain_options_check(c, &o, err);
    c->drive.torque = d.torque;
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

/* The distributed string's scalars, in the saved order (after time, phase
 * and the 6 arrays). */
static void dist_scalars(const ss_dstring_carry *c, double *v)
{
    const double x[DIST_SCALARS] = {c->drive.w, c->drive.z, (double)c->drive.sat, (double)c->drive.knot,
                                    c->drive.knot_angle, c->drive.xl, c->drive.xh, c->w0, c->motor, c->top_angle,
                                    c->bit_angle, c->bit_speed, c->bit_friction, (double)c->step,
                                    (double)c->sum.steps, (double)c->sum.rows, (double)c->sum.breakaways,
                                    c->sum.work_in, c->sum.dissipated_contact, c->sum.dissipated_drag,
                                    c->sum.dissipated_bit, c->sum.dissipated_drive, c->pending_work,
                                    c->pending_damper};
    memcpy(v, x, sizeof x);
}

static int whole(double x, double hi) { return x >= 0.0 && x <= hi && x == floor(x); }

static int restore_dstring(ss_sim *sim, const double *state, ss_error *err)
{
    const ss_dstring *s = sim->ds;
    size_t n = s->nodes, m = ss_sim_state_size(sim);
    for (size_t i = 0; i < m; i++)
        if (!isfinite(state[i]))
            return ss_error_set(err, SS_ERR_INPUT, "state", "state[%zu] = %g: must be finite", i, state[i]);
    const double *v = state + 2 + 6 * n; /* the scalars */
    double phase = state[1];
    if (phase != SS_PHASE_STICK && phase != SS_PHASE_SLIP_FORWARD && phase != SS_PHASE_SLIP_BACKWARD)
        return ss_error_set(err, SS_ERR_INPUT, "state", "phase %g: must be %d (stick), %d or %d (slip)", phase,
                            SS_PHASE_STICK, SS_PHASE_SLIP_FORWARD, SS_PHASE_SLIP_BACKWARD);
    if (!whole(v[13], 1e15) || state[0] != v[13] * s->step)
        return ss_error_set(err, SS_ERR_INPUT, "state", "time %g s at step %g: must be a step >= 0 of the grid's %g s",
                            state[0], v[13], s->step);
    if (phase == SS_PHASE_STICK && v[11] != 0.0)
        return ss_error_set(err, SS_ERR_INPUT, "state", "a stuck bit with speed %g rad/s: must be 0", v[11]);
    for (size_t k = 0; k < n; k++) {
        double f = state[2 + 5 * n + k];
        if (f != 0.0 && f != 1.0 && f != -1.0)
            return ss_error_set(err, SS_ERR_INPUT, "state", "node %zu's state %g: must be -1, 0 or 1", k, f);
    }
    const ss_speed_profile *p = s->drive.profile;
    if (v[2] != 0.0 && v[2] != 1.0 && v[2] != -1.0)
        return ss_error_set(err, SS_ERR_INPUT, "state", "the drive's limit flag %g: must be -1, 0 or 1", v[2]);
    if (!whole(v[3], p ? (double)(p->n - 1) : 0.0))
        return ss_error_set(err, SS_ERR_INPUT, "state", "the drive's profile point %g: must be one of its %zu", v[3],
                            p ? p->n : (size_t)1);
    for (int i = 14; i < 17; i++)
        if (!whole(v[i], 1e15))
            return ss_error_set(err, SS_ERR_INPUT, "state", "a count %g: must be a whole number >= 0", v[i]);
    ss_dstring_carry *c = &sim->now;
    double *const dst[6] = {c->a, c->b, c->a_prev, c->b_prev, c->w, c->state};
    for (int i = 0; i < 6; i++)
        memcpy(dst[i], state + 2 + (size_t)i * n, n * sizeof *dst[i]);
    c->drive.w = v[0];
    c->drive.z = v[1];
    c->drive.sat = (int)v[2];
    c->drive.knot = (size_t)v[3];
    c->drive.knot_angle = v[4];
    c->drive.xl = v[5];
    c->drive.xh = v[6];
    c->w0 = v[7];
    c->motor = v[8];
    c->top_angle = v[9];
    c->bit_angle = v[10];
    c->bit_speed = v[11];
    c->bit_friction = v[12];
    c->step = (long)v[13];
    c->sum.steps = (long)v[14];
    c->sum.rows = (long)v[15];
    c->sum.breakaways = (long)v[16];
    c->sum.work_in = v[17];
    c->sum.dissipated_contact = v[18];
    c->sum.dissipated_drag = v[19];
    c->sum.dissipated_bit = v[20];
    c->sum.dissipated_drive = v[21];
    c->pending_work = v[22];
    c->pending_damper = v[23];
    c->bit_sigma = phase == SS_PHASE_STICK ? 0 : phase == SS_PHASE_SLIP_FORWARD ? 1 : -1;
    sim->phase = (int)phase;
    return SS_OK;
}

void ss_sim_save(const ss_sim *sim, double *state)
{
    if (sim->ds) {
        const ss_dstring_carry *c = &sim->now;
        size_t n = sim->ds->nodes;
        state[0] = (double)c->step * sim->ds->step;
        state[1] = (double)phase_of_sigma(c->bit_sigma);
        const double *const src[6] = {c->a, c->b, c->a_prev, c->b_prev, c->w, c->state};
        for (int i = 0; i < 6; i++)
            memcpy(state + 2 + (size_t)i * n, src[i], n * sizeof *state);
        dist_scalars(c, state + 2 + 6 * n);
        return;
    }
    state[0] = sim->t;
    state[1] = (double)sim->phase;
    memcpy(state + 2, sim->y, ss_chain_state_size(sim->chain) * sizeof *state);
}

int ss_sim_restore(ss_sim *sim, const double *state, ss_error *err)
{
    if (sim->ds)
        return restore_dstring(sim, state, err);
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
