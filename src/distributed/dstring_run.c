/*
 * Running the distributed string (include/stickslip/distributed/dstring.h,
 * docs/distributed.md). Each step every node reads the two invariants that
 * reached it (a from the node above, sent one step ago, b from the node
 * below) and sends its own: transport between nodes is exact. A massless
 * node with contact friction and drag C, between impedances Zu above and Zd
 * below, balances tau_below - tau_above = -C w - F with
 * tau_above = a_in - Zu w and tau_below = b_in + Zd w, so
 *     (Zu + Zd + C) w = D - F,   D = a_in - b_in,
 * and F is set-valued Coulomb: a stuck node stays stuck while |D| <= Fs
 * (D is the torque that holds it); a slipping one slides at F = sigma Fk
 * while that leaves w with its sign, else it stops (and sticks if
 * |D| <= Fs, or turns). The speed is a function of the arriving waves, so a
 * node cannot chatter: it switches at most once a step. Energy is counted
 * as the scheme carries it (each invariant a packet held for one step,
 * energy a^2 dt / 4Z), in which the massless nodes balance it exactly.
 * The drive in force changes at a schedule's switches
 * (src/distributed/dstring_switch.c: cut into the step between two
 * inertias' drives, else at the first grid time at or after the switch).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "distributed/dstring_impl.h"
#include "stickslip/pendulum/solver.h"

/* The per-node constants of a massless node (the bit's when it is one). */
typedef struct node_law {
    double up2, down2; /* 2 Zu, 2 Zd */
    double inv_sum;    /* 1 / (Zu + Zd + C) */
    double fs, fk, drag;
} node_law;

/* The exact contact rule: the node slides forward (+1) when D > Fs, or when
 * it slid forward and D still exceeds Fk; backward (-1) likewise; else it
 * is stuck (0). st is its state at the step before. Written without
 * branches, for the vector lanes of step_nodes_exact. */
static inline double contact_sign(double D, double fs, double fk, double st)
{
    double keep = (st * D > st * st * fk) ? st : 0.0; /* it slid that way and D still exceeds Fk */
    return D > fs ? 1.0 : D < -fs ? -1.0 : keep;
}

/* The contact rule at one massless node: its new speed and state from the
 * net arriving torque D (see the header comment); *friction gets F. */
static inline double node_speed(const node_law *L, double D, signed char *state, double w_prev, double band,
                                double *friction)
{
    double F;
    if (band > 0.0) {
        /* the published approximation: held up to Fs below the band */
        if (fabs(w_prev) < band)
            F = fmin(fmax(D, -L->fs), L->fs);
        else
            F = w_prev > 0.0 ? L->fk : -L->fk;
        double w = (D - F) * L->inv_sum;
        *state = (signed char)((w > 0.0) - (w < 0.0));
        *friction = F;
        return w;
    }
    double sign = contact_sign(D, L->fs, L->fk, (double)*state);
    *state = (signed char)sign;
    *friction = sign != 0.0 ? sign * L->fk : D;
    return (D - sign * L->fk) * L->inv_sum * fabs(sign);
}

/* The nodes along the string, k = 1 .. n-2, in arrays (one per constant,
 * so the exact rule runs without branches, in vector lanes). */
typedef struct node_arrays {
    double *z2; /* [n-1] 2 Z of each segment: node k has 2 Zu = z2[k-1] and 2 Zd = z2[k] */
    double *inv_sum, *fs, *fk, *drag;
    double *state; /* +1, 0, -1 */
} node_arrays;

#if defined(__GNUC__)
#define SS_NOINLINE __attribute__((noinline))
#else
#define SS_NOINLINE
#endif

/* One step of every node along the string by the exact rule (contact_sign),
 * in arrays; returns how many nodes with contact are stuck. Adds F w and
 * C w^2 to *contact and *drag when they are not NULL (the energy's pass:
 * only when the caller asks for a summary). A call of its own: inlined
 * into the stepping loop (GCC, -O3) it ran 20 % slower, 2.2 against 1.84 ns
 * a node and step in bench_dstring. */
SS_NOINLINE static size_t step_nodes_exact(size_t n, const node_arrays *restrict L, const double *restrict a_prev,
                             const double *restrict b_prev, double *restrict a, double *restrict b,
                             double *restrict w_out, double *contact, double *drag)
{
    double *restrict state = L->state;
    const double *restrict fk_of = L->fk, *restrict fs_of = L->fs, *restrict inv = L->inv_sum;
    const double *restrict z2 = L->z2;
    size_t stuck = 0;
    for (size_t k = 1; k + 1 < n; k++) {
        double ai = a_prev[k - 1], bi = b_prev[k + 1], D = ai - bi;
        double fs = fs_of[k], fk = fk_of[k], sign = contact_sign(D, fs, fk, state[k]);
        double w = (D - sign * fk) * inv[k] * fabs(sign); /* 0 when stuck */
        state[k] = sign;
        w_out[k] = w;
        a[k] = bi + z2[k] * w;
        b[k] = ai - z2[k - 1] * w;
        stuck += (size_t)((sign == 0.0) & (fs > 0.0));
    }
    if (!contact)
        return stuck;
    /* the energy, in a pass of its own (two partial sums) */
    double f0 = 0.0, f1 = 0.0, c0 = 0.0, c1 = 0.0;
    const double *restrict dr = L->drag;
    size_t k = 1;
    for (; k + 2 < n; k += 2) {
        f0 += state[k] * fk_of[k] * w_out[k];
        f1 += state[k + 1] * fk_of[k + 1] * w_out[k + 1];
        c0 += dr[k] * w_out[k] * w_out[k];
        c1 += dr[k + 1] * w_out[k + 1] * w_out[k + 1];
    }
    for (; k + 1 < n; k++) {
        f0 += state[k] * fk_of[k] * w_out[k];
        c0 += dr[k] * w_out[k] * w_out[k];
    }
    *contact += f0 + f1;
    *drag += c0 + c1;
    return stuck;
}

/* The bit with inertia over the step from t0 (the arriving wave a constant
 * over it): without a load over time, ss_dstring_bit_step; with one, the
 * step cut at the load's points inside it, the factor linear on each piece
 * (ss_dstring_bit_piece), so the friction is the load's exactly. */
static int bit_load_step(const ss_speed_profile *load, const ss_bit_node *b, double t0, double *w, int *sigma,
                         double a, ss_bit_step *out)
{
    if (!load)
        return ss_dstring_bit_step(b, w, sigma, a, a, out);
    const double h = b->h;
    double at = t0, u = 0.0; /* the piece from u (its factor taken at the time `at`: t0, then each point's) */
    memset(out, 0, sizeof *out);
    while (u < h) {
        double slope, next = ss_speed_profile_next(load, at), c0 = ss_speed_profile_at(load, at, &slope);
        double end = next - t0 < h ? next - t0 : h, d = end - u;
        if (d > 0.0) { /* (points closer than rounding of the step's time: nothing between them) */
            ss_bit_step part;
            int st = ss_dstring_bit_piece(b, d, c0, c0 + slope * d, w, sigma, a, a, &part);
            if (st)
                return st;
            out->angle += part.angle;
            out->dissipated += part.dissipated;
            out->breakaways += part.breakaways;
        }
        u = end;
        at = next;
    }
    return SS_OK;
}

typedef struct run_buffers {
    double *block; /* the one allocation the arrays share (a and b swap with a_prev and b_prev) */
    double *a, *b, *a_prev, *b_prev, *w;
    node_arrays law;
    signed char *state; /* the view's: 0 stuck, +-1 slipping */
} run_buffers;

static void free_buffers(run_buffers *r)
{
    free(r->block);
    free(r->state);
}

static int alloc_buffers(run_buffers *r, size_t n)
{
    memset(r, 0, sizeof *r);
    r->block = calloc(11 * n, sizeof *r->block);
    r->state = calloc(n, sizeof *r->state);
    if (!r->block || !r->state) {
        free_buffers(r);
        return SS_ERR_NOMEM;
    }
    double *p = r->block;
    double **arrays[11] = {&r->a, &r->b, &r->a_prev, &r->b_prev, &r->w, &r->law.z2,
                           &r->law.inv_sum, &r->law.fs, &r->law.fk, &r->law.drag, &r->law.state};
    for (int i = 0; i < 11; i++)
        *arrays[i] = p + (size_t)i * n;
    return SS_OK;
}

static int options_check(const ss_dstring *s, const ss_dstring_options *o, long *steps, ss_error *err)
{
    if (!o || !(isfinite(o->duration) && o->duration > 0.0))
        return ss_error_set(err, SS_ERR_INPUT, "run.duration", "duration %g s: must be finite and > 0",
                            o ? o->duration : NAN);
    if (o->sample_every < 1)
        return ss_error_set(err, SS_ERR_INPUT, "dt", "samples every %ld steps: must be >= 1", o->sample_every);
    double n = floor(o->duration / s->step * (1.0 + 1e-12));
    if (!(n <= 1e12))
        return ss_error_set(err, SS_ERR_INPUT, "run.duration",
                            "duration %g s is %.3g steps of %g s: more than 1e12", o->duration, n, s->step);
    *steps = (long)n;
    return SS_OK;
}

/* Energy in flight: every invariant a packet of one step, a^2 dt / 4Z. */
static double line_energy(const ss_dstring *s, const double *a, const double *b)
{
    double e = 0.0;
    for (size_t j = 0; j + 1 < s->nodes; j++)
        e += (a[j] * a[j] + b[j + 1] * b[j + 1]) / (4.0 * s->impedance[j]);
    return e * s->step;
}

/* A massive bit's step (Coulomb or LuGre) in the run's account: its angle,
 * the friction's dissipation and breakaways, the bit damper's by the
 * trapezoid rule over the speeds w0 and w1; the step's mean speed. */
static inline double account_bit_step(const ss_bit_step *out, double w0, double w1, double bit_damping, double h,
                                      double *bit_angle, ss_dstring_summary *sum)
{
    *bit_angle += out->angle;
    sum->dissipated_bit += out->dissipated;
    sum->dissipated_drag += 0.5 * bit_damping * (w0 * w0 + w1 * w1) * h;
    sum->breakaways += out->breakaways;
    return out->angle / h;
}

int ss_dstring_run(const ss_dstring *s, const ss_dstring_options *opts, ss_chain_sample_fn fn, void *user,
                   ss_dstring_view_fn view_fn, void *view_user, ss_dstring_summary *summary, ss_error *err)
{
    return ss_dstring_run_probed(s, opts, fn, user, view_fn, view_user, NULL, NULL, summary, err);
}

/* The sample of a state (t, the ends, the waves at the top and the bit). */
static void fill_sample(ss_chain_sample *smp, double t, double bit_angle, double bit_speed, double bit_torque,
                        double bit_friction, double w0, double motor, double tau_top, double top_angle, int bit_sigma)
{
    smp->t = t;
    smp->bit_angle = bit_angle;
    smp->bit_speed = bit_speed;
    smp->bit_torque = bit_torque;
    smp->friction_torque = bit_friction;
    smp->drive_speed = w0;
    smp->drive_torque = motor;
    smp->surface_torque = tau_top;
    smp->twist = top_angle - bit_angle;
    smp->phase = bit_sigma == 0 ? SS_PHASE_STICK : bit_sigma > 0 ? SS_PHASE_SLIP_FORWARD : SS_PHASE_SLIP_BACKWARD;
    smp->event = 0;
}

void ss_dstring_carry_sample(const ss_dstring *s, const ss_dstring_carry *c, ss_chain_sample *out)
{
    size_t n = s->nodes;
    fill_sample(out, (double)c->step * s->step, c->bit_angle, c->bit_speed, 0.5 * (c->a_prev[n - 2] + c->b[n - 1]),
                c->bit_friction, c->w0, c->motor, 0.5 * (c->a[0] + c->b_prev[1]), c->top_angle, c->bit_sigma);
}

/* The motor torque of an inertia's drive m at state x and time t, the
 * wave b arriving from below (the limited drives' torque may depend on it). */
static double m_motor_of(const ss_drive_map *m, const ss_drive_state *x, double t, double b)
{
    return m->nonlinear ? ss_dstring_drive_limit_motor(m, x, t, b) : ss_dstring_drive_motor(m, x, t);
}

/* A speed drive without a limit: its speed imposed (no inertia stepped). */
static int imposed_speed_mode(const ss_dstring *s)
{
    return s->drive.mode == SS_DRIVE_SPEED && !ss_drive_limited(&s->drive);
}

void ss_dstring_carry_start(const ss_dstring *s, ss_dstring_carry *c)
{
    size_t n = s->nodes;
    double *arrays[6] = {c->a, c->b, c->a_prev, c->b_prev, c->w, c->state};
    for (int i = 0; i < 6; i++)
        memset(arrays[i], 0, n * sizeof *arrays[i]);
    ss_drive_map dm;
    ss_dstring_drive_map(s, &dm);
    ss_dstring_drive_start(&dm, &c->drive);
    int speed_mode = imposed_speed_mode(s);
    c->top_angle = c->bit_angle = c->bit_speed = c->bit_friction = 0.0;
    c->bit_sigma = 0;
    c->bit_z = 0.0;
    c->step = 0;
    memset(&c->sum, 0, sizeof c->sum);
    c->pending_work = c->pending_damper = 0.0;
    const double Z0 = s->impedance[0];
    c->w0 = speed_mode ? ss_dstring_imposed_speed(&dm, &c->drive, 0.0, &c->top_angle) : c->drive.w;
    if (speed_mode)
        c->drive.w = c->w0;
    c->a[0] = 2.0 * Z0 * c->w0;
    c->motor = speed_mode ? Z0 * c->w0 + s->drive_damping * c->w0 : ss_dstring_drive_motor(&dm, &c->drive, 0.0);
}

/* The stepping loop from rest (from NULL) or from a state (*from: no
 * sample at its step, the energy an imposed speed counted for the coming
 * step redone if it changed), to step `steps`; the end state into *to
 * when not NULL (on SS_OK and SS_STOPPED). */
static int run_core(const ss_dstring *s, long steps, long sample_every, ss_chain_sample_fn fn, void *user,
                    ss_dstring_view_fn view_fn, void *view_user, ss_dstring_probe_fn probe, void *probe_user,
                    int energy, const ss_dstring_carry *from, ss_dstring_carry *to, ss_dstring_summary *summary,
                    ss_error *err)
{
    ss_dstring_summary sum;
    memset(&sum, 0, sizeof sum);
    int st = SS_OK;
    size_t n = s->nodes;
    run_buffers r;
    if (alloc_buffers(&r, n))
        return ss_error_set(err, SS_ERR_NOMEM, "", "out of memory for a string of %zu nodes", n);
    for (size_t k = 1; k + 1 < n; k++) {
        r.law.z2[k - 1] = 2.0 * s->impedance[k - 1];
        r.law.z2[k] = 2.0 * s->impedance[k];
        r.law.inv_sum[k] = 1.0 / (s->impedance[k - 1] + s->impedance[k] + s->drag[k]);
        r.law.fs[k] = s->contact_static[k];
        r.law.fk[k] = s->contact_kinetic[k];
        r.law.drag[k] = s->drag[k];
    }
    /* a massless bit is a node with nothing below it */
    node_law bit_law = {2.0 * s->impedance[n - 2], 0.0, 1.0 / (s->impedance[n - 2] + s->bit_damping),
                        s->bit.static_torque, s->bit.kinetic_torque, s->bit_damping};
    ss_bit_node bit = {s->bit_inertia, s->impedance[n - 2] + s->bit_damping, s->bit.static_torque,
                       s->bit.kinetic_torque, s->step,
                       ss_friction_law_of(&s->bit)->speed_dependent ? &s->bit : NULL};
    int bit_massive = s->bit_inertia > 0.0;
    const double h = s->step, Z0 = s->impedance[0], band = s->stick_speed;
    /* the drives of the run (the string's, then a schedule's switches) */
    ss_drive_plan plan;
    if (ss_dstring_plan_init(s, &plan)) {
        free_buffers(&r);
        return ss_error_set(err, SS_ERR_NOMEM, "", "out of memory for the drive's %zu switches", s->n_switches);
    }
    size_t in_force = 0;
    const ss_drive_map *dm = &plan.maps[0];
    /* (a speed drive with a limit is an inertia: it steps as the others) */
    int speed_mode = ss_dstring_map_imposed(dm);
    ss_drive_state ds; /* the drive's speed, PI integral, limit and profile cursor */
    ss_dstring_drive_start(dm, &ds);
    double top_angle = 0.0, bit_angle = 0.0, bit_friction = 0.0;
    int bit_sigma = 0;
    double bit_speed = 0.0;
    /* a law with memory (LuGre): the bristle state z, stepped implicitly (dstring_ends.c) */
    const int bit_memory = ss_friction_states(&s->bit) > 0;
    double bit_z = 0.0, bit_z_prev = 0.0;
    /* the probe's: the ends the step before, stuck nodes with contact */
    double x_prev[4] = {0.0, 0.0, 0.0, 0.0}, bit_speed_prev = 0.0;
    size_t stuck_nodes = 0;
    for (size_t k = 1; k + 1 < n; k++)
        stuck_nodes += s->contact_static[k] > 0.0;
    const int bit_has_friction = s->bit.static_torque > 0.0;

    /* t = 0: at rest, the drive turns (SPEED: at the profile's first speed) or its motor starts */
    double w0 = speed_mode ? ss_dstring_imposed_speed(dm, &ds, 0.0, &top_angle) : ds.w;
    r.a[0] = 2.0 * Z0 * w0;
    double motor = speed_mode ? Z0 * w0 + s->drive_damping * w0 : ss_dstring_drive_motor(dm, &ds, 0.0);
    long step = 0;
    double pend_work = 0.0, pend_damper = 0.0; /* what an imposed speed counted for the coming step */
    double angle_offset = 0.0; /* resumed under an imposed speed: its angle there less the speed's from 0 */
    if (from) {
        double *const dst[6] = {r.a, r.b, r.a_prev, r.b_prev, r.w, r.law.state};
        const double *const src[6] = {from->a, from->b, from->a_prev, from->b_prev, from->w, from->state};
        for (int i = 0; i < 6; i++)
            memcpy(dst[i], src[i], n * sizeof *dst[i]);
        ds = from->drive;
        w0 = from->w0;
        motor = from->motor;
        top_angle = from->top_angle;
        bit_angle = from->bit_angle;
        bit_speed = from->bit_speed;
        bit_friction = from->bit_friction;
        bit_sigma = from->bit_sigma;
        bit_z = from->bit_z;
        step = from->step;
        sum = from->sum;
        /* the drive in force at this step (its switch applied where the last run reached it) */
        in_force = ss_dstring_plan_at(&plan, step);
        dm = &plan.maps[in_force];
        speed_mode = ss_dstring_map_imposed(dm);
        if (speed_mode) { /* the imposed angle from where the last interval left it */
            ss_drive_state cursor = ds;
            double angle_then;
            (void)ss_dstring_imposed_speed(dm, &cursor, (double)step * h, &angle_then);
            angle_offset = top_angle - angle_then;
        }
        /* the coming step's work under this interval's drive, replacing what
         * the last one counted when it differs */
        if (speed_mode) {
            double tau_top = 0.5 * (r.a[0] + r.b_prev[1]);
            pend_work = (tau_top + s->drive_damping * w0) * w0 * h;
            pend_damper = s->drive_damping * w0 * w0 * h;
        }
        if (pend_work != from->pending_work || pend_damper != from->pending_damper) {
            sum.work_in += pend_work - from->pending_work;
            sum.dissipated_drive += pend_damper - from->pending_damper;
        }
    }
    for (int resumed = from != NULL;; resumed = 0) {
        double t = (double)step * h;
        if (!resumed) { /* (resumed: the state at the start was sampled, its energy counted) */
            /* the drive's switches due at this grid time: bumpless, from now on */
            while (in_force + 1 < plan.count && plan.from_step[in_force + 1] <= step) {
                dm = &plan.maps[++in_force];
                int was_imposed = speed_mode;
                ss_dstring_switch_to(dm, &ds, t, w0, motor);
                speed_mode = ss_dstring_map_imposed(dm);
                if (speed_mode != was_imposed) {
                    /* an imposed speed's motor gives the inertia its energy as it lets go of it, and
                     * takes it back as it picks it up (the inertia stores none under it) */
                    sum.work_in += 0.5 * s->drive_inertia * (speed_mode ? -w0 * w0 : ds.w * ds.w);
                    /* the packet sent at this step: an imposed speed pays for it over the coming
                     * step (below), an inertia has paid in the step just ended: paid once */
                    double tau_top = 0.5 * (r.a[0] + r.b_prev[1]), sign = speed_mode ? -1.0 : 1.0;
                    sum.work_in += sign * (tau_top + s->drive_damping * w0) * w0 * h;
                    sum.dissipated_drive += sign * s->drive_damping * w0 * w0 * h;
                }
                if (speed_mode) { /* the imposed angle goes on from the angle turned */
                    ss_drive_state cursor = ds;
                    double angle_then;
                    (void)ss_dstring_imposed_speed(dm, &cursor, t, &angle_then);
                    angle_offset = top_angle - angle_then;
                } else {
                    motor = m_motor_of(dm, &ds, t, r.b[1]);
                }
            }
            /* the work of the drive and its damper over the coming step (SPEED:
             * constant over it, as the packets it sends; else the trapezoid of
             * the step just ended, counted below) */
            if (speed_mode) {
                double tau_top = 0.5 * (r.a[0] + r.b_prev[1]);
                pend_work = (tau_top + s->drive_damping * w0) * w0 * h;
                pend_damper = s->drive_damping * w0 * w0 * h;
                sum.work_in += pend_work;
                sum.dissipated_drive += pend_damper;
            }
            int due = step % sample_every == 0;
            if (due || probe) {
                double tau_top = 0.5 * (r.a[0] + r.b_prev[1]);
                ss_chain_sample smp;
                fill_sample(&smp, t, bit_angle, bit_speed, 0.5 * (r.a_prev[n - 2] + r.b[n - 1]), bit_friction, w0,
                            motor, tau_top, top_angle, bit_sigma);
                int stop = 0;
                if (probe) {
                    double xs[4] = {speed_mode ? w0 : ds.w, speed_mode ? 0.0 : ds.z, ds.xl, ds.xh};
                    ss_dstring_probe pr = {step, &smp, stuck_nodes > 0 || (bit_has_friction && bit_sigma == 0),
                                           r.a, r.b, r.a_prev, r.b_prev, r.law.state,
                                           {xs[0], xs[1], xs[2], xs[3]}, {x_prev[0], x_prev[1], x_prev[2], x_prev[3]},
                                           bit_speed, bit_speed_prev, bit_sigma, bit_z, bit_z_prev};
                    stop = probe(probe_user, &pr);
                    memcpy(x_prev, xs, sizeof x_prev);
                    bit_speed_prev = bit_speed;
                    bit_z_prev = bit_z;
                }
                if (due && !stop) {
                    sum.rows++;
                    stop = fn && fn(user, &smp);
                }
                if (due && !stop && view_fn) {
                    for (size_t k = 1; k + 1 < n; k++)
                        r.state[k] = (signed char)r.law.state[k];
                    r.w[0] = w0;
                    r.w[n - 1] = bit_speed;
                    r.state[0] = (signed char)((w0 > 0.0) - (w0 < 0.0));
                    r.state[n - 1] = (signed char)bit_sigma;
                    ss_dstring_view v = {s, t, r.a, r.b, r.a_prev, r.b_prev, r.w, r.state};
                    stop = view_fn(view_user, &v);
                }
                if (stop) {
                    st = SS_STOPPED;
                    break;
                }
            }
            if (step == steps)
                break;
        }
        step++;
        /* what was sent is now what arrives */
        double *tmp = r.a_prev;
        r.a_prev = r.a;
        r.a = tmp;
        tmp = r.b_prev;
        r.b_prev = r.b;
        r.b = tmp;

        /* the top drive: an imposed speed takes its value at the node time
         * (its angle the exact integral); an inertia is integrated over the
         * step under the packet that arrived, split at the set point's knots
         * and the torque limit's events */
        double b_top = r.b_prev[1], w_mean;
        if (speed_mode) {
            if (plan.filters) /* ZTorque's filters measure b + R w0 held over the step */
                ss_dstring_filters_held(&plan, &ds, b_top + (Z0 + s->drive_damping) * w0, h);
            w0 = w_mean = ss_dstring_imposed_speed(dm, &ds, (double)step * h, &top_angle);
            top_angle += angle_offset;
        } else {
            ss_drive_out dout;
            /* (a switch inside the step between two inertias' drives: cut in at its time) */
            int failed = ss_dstring_plan_advance(&plan, &in_force, step, &ds, (double)(step - 1) * h, b_top, &dout);
            dm = &plan.maps[in_force];
            if (failed) {
                st = ss_error_set(err, SS_ERR_NUMERIC, "drive.torque_limit",
                                  "the drive switched at its torque limit more than 16 times in the step at t = %g s",
                                  (double)(step - 1) * h);
                break;
            }
            w_mean = dout.angle / h;
            w0 = ds.w;
            motor = dout.motor;
            top_angle += dout.angle;
            sum.work_in += dout.work;
            sum.dissipated_drive += dout.damper;
        }
        r.a[0] = b_top + 2.0 * Z0 * w_mean;
        if (speed_mode)
            motor = (b_top + Z0 * w0) + s->drive_damping * w0;

        /* the massless nodes along the string */
        double contact = 0.0, drag = 0.0;
        stuck_nodes = 0;
        if (band > 0.0) {
            for (size_t k = 1; k + 1 < n; k++) {
                node_law L = {r.law.z2[k - 1], r.law.z2[k], r.law.inv_sum[k], r.law.fs[k], r.law.fk[k], r.law.drag[k]};
                double ai = r.a_prev[k - 1], bi = r.b_prev[k + 1], F;
                signed char state = (signed char)r.law.state[k];
                double w = node_speed(&L, ai - bi, &state, r.w[k], band, &F);
                r.law.state[k] = state;
                stuck_nodes += state == 0 && r.law.fs[k] > 0.0;
                r.w[k] = w;
                r.a[k] = bi + L.down2 * w;
                r.b[k] = ai - L.up2 * w;
                contact += F * w;
                drag += L.drag * w * w;
            }
        } else {
            stuck_nodes = step_nodes_exact(n, &r.law, r.a_prev, r.b_prev, r.a, r.b, r.w, energy ? &contact : NULL,
                             energy ? &drag : NULL);
        }
        sum.dissipated_contact += contact * h;
        sum.dissipated_drag += drag * h;

        /* the bit */
        double a_bit = r.a_prev[n - 2], bit_mean = 0.0;
        double load = s->load ? ss_speed_profile_at(s->load, (double)step * h, NULL) : 1.0; /* at the node time */
        if (bit_massive && bit_memory) {
            /* LuGre: never locked, bit_sigma the stuck label (ss_dstring_check refuses a load over time) */
            ss_bit_step out;
            double w_before = bit_speed;
            if (ss_dstring_bit_memory(&bit, &bit_speed, &bit_z, &bit_sigma, a_bit, &out)) {
                st = ss_error_set(err, SS_ERR_NUMERIC, "",
                                  "the bit's LuGre step at t = %g s did not converge (Newton failed on every substep)",
                                  t);
                break;
            }
            bit_mean = account_bit_step(&out, w_before, bit_speed, s->bit_damping, h, &bit_angle, &sum);
            bit_friction = ss_friction_law_of(&s->bit)->state_torque(&s->bit, bit_speed, &bit_z);
        } else if (bit_massive) {
            ss_bit_step out;
            double w_before = bit_speed;
            if (bit_load_step(s->load, &bit, t, &bit_speed, &bit_sigma, a_bit, &out)) {
                st = ss_error_set(err, SS_ERR_NUMERIC, "",
                                  "the bit switched more than 16 times in the step at t = %g s", t);
                break;
            }
            bit_mean = account_bit_step(&out, w_before, bit_speed, s->bit_damping, h, &bit_angle, &sum);
            bit_friction = bit_sigma == 0 ? a_bit
                           : bit.law  ? bit_sigma * load * ss_friction_kinetic(&s->bit, fabs(bit_speed))
                                      : bit_sigma * load * s->bit.kinetic_torque;
        } else {
            bit_angle += bit_speed * h; /* the speed held over the step before */
            signed char state = (signed char)bit_sigma;
            double F;
            node_law at = bit_law; /* a massless bit's rule acts at the node time: its friction there */
            at.fs *= load;
            at.fk *= load;
            bit_speed = node_speed(&at, a_bit, &state, bit_speed, band, &F);
            if (bit_sigma == 0 && state != 0)
                sum.breakaways++;
            bit_sigma = state;
            bit_friction = F;
            sum.dissipated_bit += F * bit_speed * h;
            sum.dissipated_drag += s->bit_damping * bit_speed * bit_speed * h;
        }
        /* a massless bit sends back its speed's reflection; one with inertia its mean speed's */
        r.b[n - 1] = a_bit - 2.0 * s->impedance[n - 2] * (bit_massive ? bit_mean : bit_speed);
    }
    sum.steps = step;
    sum.t_end = (double)step * h;
    sum.stored = line_energy(s, r.a, r.b) + 0.5 * s->bit_inertia * bit_speed * bit_speed +
                 (bit_memory ? 0.5 * s->bit.bristle_stiffness * bit_z * bit_z : 0.0) +
                 (speed_mode ? 0.0 : 0.5 * s->drive_inertia * w0 * w0);
    if (to && (st == SS_OK || st == SS_STOPPED)) {
        double *const dst[6] = {to->a, to->b, to->a_prev, to->b_prev, to->w, to->state};
        const double *const src[6] = {r.a, r.b, r.a_prev, r.b_prev, r.w, r.law.state};
        for (int i = 0; i < 6; i++)
            memmove(dst[i], src[i], n * sizeof *dst[i]);
        to->drive = ds;
        if (speed_mode)
            to->drive.w = w0; /* an inertia after it starts at the imposed speed */
        to->w0 = w0;
        to->motor = motor;
        to->top_angle = top_angle;
        to->bit_angle = bit_angle;
        to->bit_speed = bit_speed;
        to->bit_friction = bit_friction;
        to->bit_sigma = bit_sigma;
        to->bit_z = bit_z;
        to->step = step;
        to->sum = sum;
        to->pending_work = speed_mode ? pend_work : 0.0;
        to->pending_damper = speed_mode ? pend_damper : 0.0;
    }
    free_buffers(&r);
    ss_dstring_plan_free(&plan);
    if (summary)
        *summary = sum;
    return st;
}

int ss_dstring_run_probed(const ss_dstring *s, const ss_dstring_options *opts, ss_chain_sample_fn fn, void *user,
                          ss_dstring_view_fn view_fn, void *view_user, ss_dstring_probe_fn probe, void *probe_user,
                          ss_dstring_summary *summary, ss_error *err)
{
    if (summary)
        memset(summary, 0, sizeof *summary);
    int st = ss_dstring_check(s, err);
    long steps = 0;
    if (st || (st = options_check(s, opts, &steps, err)))
        return st;
    return run_core(s, steps, opts->sample_every, fn, user, view_fn, view_user, probe, probe_user, summary != NULL,
                    NULL, NULL, summary, err);
}

int ss_dstring_run_carry(const ss_dstring *s, const ss_dstring_carry *from, long end_step, ss_chain_sample_fn fn,
                         void *user, ss_dstring_carry *to, ss_error *err)
{
    if (!(end_step > from->step))
        return ss_error_set(err, SS_ERR_INPUT, "t_next", "step %ld: must be after the current %ld", end_step,
                            from->step);
    return run_core(s, end_step, 1, fn, user, NULL, NULL, NULL, NULL, 1, from, to, NULL, err);
}
