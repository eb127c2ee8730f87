/*
 * The CVODE path of the lumped string (src/chain/chain_impl.h): SUNDIALS CVODE
 * (BDF, banded direct solver, analytic Jacobian) integrates the equations of
 * ss_chain_derivative phase by phase, restarted (CVodeReInit) at every mode
 * switch. Any friction law works: the slip friction is evaluated at the
 * current bit speed. A run starts from rest, or goes on from where the exact
 * path handed it over (ss_chain_resume: time, state, phase, grid index).
 *
 * CVODE's vector is the shared state in another order, interleaved along the
 * string:  z, w_0, u_0, w_1, u_1, ..., u_{n-2}, w_{n-1}, theta_bit  (z at 0,
 * w_i at 2i + 1, u_i at 2i + 2, theta_bit at 2n). Each speed couples to its
 * neighbours' speeds and twists (two places away at most), the twists to
 * their two speeds, z to w_0, theta_bit to w_{n-1}: a Jacobian of upper and
 * lower bandwidth 2, so a Newton solve costs O(n), not O(n^3) as dense.
 * ZTorque's two filter states go first (x_h, x_l, then the rest two places
 * on): x_l follows the top element (u_0, w_0, w_1), w_0 and z follow x_l
 * and x_h, a bandwidth of 4. The
 * right-hand side and the samples go through the shared layout (a gather
 * into workspace allocated once per run); the Jacobian is written into the
 * band directly from the chain's coefficients.
 *
 * Phases and their root functions (CVODE's rootfinding):
 *   stick   the bit is locked (w_bit = 0 exactly, kept so in the output);
 *           g0 = H - (T_S + band) rising, g1 = H + (T_S + band) falling,
 *           H = ss_chain_hold_torque. band = 128 eps (|k u| + |c w| + T_S)
 *           of the last element, four times the tie margin of
 *           ss_chain_stick_decision, so that at a root the decision sees
 *           the limit passed (a stick entered inside the tie margin still
 *           sees its root); it moves a breakaway by ~1e-13 relative.
 *   slip s  (s = +1 forward, -1 backward) friction ss_chain_slip_friction;
 *           g0 = s w_bit falling (the bit speed reaches zero), g1 = s dw_bit
 *           + lift either way (extrema of |w_bit|; lift = 64 eps (sum of
 *           the sizes of the torques on the bit) / J_bit, dw_bit's rounding
 *           level, keeps a steady slide free of roots). CVODE sees sign changes only at step ends, so a dip
 *           of w_bit below zero shorter than a step would go unseen; g1's
 *           sign changes are half an oscillation apart and are not missed.
 *           A trough of |w_bit| (g1 rising, after a peak in the same phase)
 *           counts as the bit reaching zero when |w_bit| <= graze =
 *           100 (atol + rtol v), v the larger of the node speeds there and
 *           the phase's largest peak of |w_bit|: 1.6e-7 rad/s, about 4 times
 *           CVODE's measured error of the trough (4.3e-8 rad/s after a peak
 *           of 15 rad/s, defaults, paper's numbers), so a touch that the
 *           error keeps above zero is not missed (tests/test_chain_cvode.c,
 *           troughs of -+4.7e-10 rad/s both stick); troughs inside the band
 *           count as sticking.
 * At a zero (or a graze) w_bit is set to 0 and ss_chain_stick_decision picks
 * the next phase (stick, or slip in the direction of H); at a stick root the
 * same decision (in a tie: the direction of the crossed limit). A switch
 * writes two samples at its time (old phase and friction, then new), after
 * a grid sample at the same time. More than 1000 consecutive restarts within
 * 1e-12 (|t| + duration) of each other are chattering: SS_ERR_NUMERIC; so
 * is a run that needs more than 10^6 + 10^5 steps per simulated second (a
 * lightly damped mode far faster than the run's time scale).
 * With hooks->certify (verdict runs) a phase that has lasted 1 s, then each
 * time its length has doubled, is offered to src/chain/chain_certify.c's
 * Lyapunov certificate; a proven one ends the run (SS_STEADY_SLIDING,
 * SS_STEADY_STUCK, sum->t_end the check's time), as the exact path's do.
 * CVODE never prints: its messages go to a handler that keeps the last one
 * for the error report.
 *
 * Accuracy: rtol (default 1e-10) and atol (default 1e-10, on every state
 * component: speeds in rad/s, twists and angles in rad) are CVODE's local
 * error controls, not bounds on the result: the global error is some tens
 * of times larger. Grid samples are CVODE's interpolant at t = k dt. Against
 * the exact 1-DOF pendulum from rest (tests/test_chain_cvode.c: the paper's
 * 5 friction cases x 2 damping models over 60 s and 50 random sets over 8
 * periods, rtol = atol = 1e-10) switch times agree to 4.6e-8 of
 * max(t, natural period) (asserted: 1e-7; the error grows with the number
 * of cycles), grid bit speeds to 1.1e-7 and bit torques to 9e-8 of their
 * largest values (asserted: 3e-7). Near the critical friction difference
 * the outcome (stick again or not) is right when the first trough of the
 * bit speed lies outside the graze band above (1.6e-7 rad/s for the
 * paper's numbers: 3.4e-8 of the critical T_S - T_K).
 *
 * A friction law with memory (friction.h; LuGre): its states z go last in
 * CVODE's vector (after theta_bit, z_j at 2n + 1 + j), coupled to w_bit
 * (two places away) and to each other, so the band stays 2 for one state
 * (states + 1 in general). The law's torque is smooth in (w_bit, z): the bit
 * is never locked, there is no stick root and no restart; the phase is a
 * label, stick while |w_bit| < friction.stick_speed, and the roots are
 * w_bit -+ stick_speed crossing (either way), which switch the label (and
 * count breakaways) without restarting CVODE. The Jacobian's friction
 * entries come from the law's analytic partials. The bristles are stiff
 * (their frequency sqrt(sigma_0 / J_bit) far above the string's): BDF steps
 * over them once damped. No certificate is tried (chain_certify.c treats the
 * friction as a memoryless curve).
 */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_band.h>
#include <sunmatrix/sunmatrix_band.h>

#include "chain/chain_certify.h"
#include "chain/chain_path.h"
#include "core/error.h"

#define CV_ZENO_RESTARTS 1000 /* consecutive restarts without time advancing */
#define CV_GRAZE_FACTOR 100.0
#define CV_LIFT_ULPS 64.0
#define CV_BAND_TIES 4.0 /* the stick band, in tie margins (128 ulps) */
#define CV_MAX_STEPS 100000L  /* per CVode call; the run goes on after more */
/* Steps a run may take: 10^6 plus 10^5 per simulated second (runs of the
 * paper's string and the NL&C case take 80 to 250 per second). Beyond, the
 * chain has a lightly damped mode too fast for BDF to step over: an error,
 * not hours of stepping. */
#define CV_STEPS_BASE 1e6
#define CV_STEPS_PER_SECOND 1e5
#define CV_BANDWIDTH 2        /* upper and lower, of the interleaved order */
#define CV_BANDWIDTH_FILTERS 4 /* the same with ZTorque's filters first */
/* Certificates (hooks->certify): a phase is checked when it has lasted
 * CV_CERT_FIRST s, then each time its length has doubled. */
#define CV_CERT_FIRST 1.0

typedef struct cv_run {
    const ss_chain *c; /* the run's chain: `view` */
    ss_chain view;     /* the caller's, its PI set point following a schedule (drive.profile) */
    int mode;        /* the drive's mode in force (view's is TORQUE at a torque limit) */
    ss_drive base;   /* the drive in force: the caller's, or the last switch's (ss_chain.switches) */
    size_t next_switch; /* the first of the chain's switches still to come */
    size_t lead;     /* CVODE's places before z: 2 with ZTorque's filters (x_h at 0, x_l at 1), else 0 */
    int phase;       /* enum ss_phase of the integration in progress */
    double slope;    /* a measured drive speed: its slope on the piece in progress, rad/s^2 (else 0) */
    int sat;         /* a PI at its torque limit: +1 or -1 (view.drive is then a torque drive), else 0 */
    int n_roots;     /* 2, or 4 with a torque limit (the PI's output reaching +-limit) */
    size_t bit;      /* index of w_bit in CVODE's vector */
    double rtol, atol;
    double peak;     /* slip: largest |w_bit| at the maxima so far in this phase */
    double ts0, tk0; /* the friction's static and kinetic torques at load factor 1 (ss_chain.load) */
    double stick_floor; /* the least static limit the stick roots see: 1e-12 T_S at load 1 (1e-100 N m without) */
    size_t *perm;    /* [state size] shared index of CVODE's component p */
    double *ys;      /* [state size] a state in the shared layout */
    double *dys;     /* [state size] its derivative in the shared layout */
    char msg[256];   /* CVODE's last message */
} cv_run;

/* Place of the shared components in CVODE's vector of run r (header comment). */
#define CV_HIGHPASS 0
#define CV_LOWPASS 1
#define CV_INTEGRAL (r->lead)
#define CV_SPEED(i) (r->lead + 2 * (i) + 1)
#define CV_TWIST(i) (r->lead + 2 * (i) + 2)
#define CV_BIT_ANGLE(c) (r->lead + 2 * (c)->nodes)
#define CV_FSTATE(c, j) (r->lead + 2 * (c)->nodes + 1 + (j))

static void cv_fill_perm(const cv_run *r, const ss_chain *c, size_t *perm)
{
    if (r->lead) {
        perm[CV_HIGHPASS] = SS_CHAIN_HIGHPASS(c);
        perm[CV_LOWPASS] = SS_CHAIN_LOWPASS(c);
    }
    perm[CV_INTEGRAL] = SS_CHAIN_INTEGRAL(c);
    for (size_t i = 0; i < c->nodes; i++)
        perm[CV_SPEED(i)] = SS_CHAIN_SPEED(c, i);
    for (size_t i = 0; i + 1 < c->nodes; i++)
        perm[CV_TWIST(i)] = SS_CHAIN_TWIST(c, i);
    perm[CV_BIT_ANGLE(c)] = SS_CHAIN_BIT_ANGLE(c);
    for (size_t j = 0; j < ss_friction_states(&c->friction); j++)
        perm[CV_FSTATE(c, j)] = SS_CHAIN_FRICTION_STATE(c, j);
}

/* CVODE's vector y into the shared layout, in r->ys (returned). */
static const double *cv_shared(const cv_run *r, const double *y)
{
    size_t n = ss_chain_state_size(r->c);
    for (size_t p = 0; p < n; p++)
        r->ys[r->perm[p]] = y[p];
    return r->ys;
}

static void cv_message(int code, const char *module, const char *function, char *msg, void *user)
{
    cv_run *r = user;
    (void)code;
    (void)module;
    snprintf(r->msg, sizeof r->msg, "%s: %s", function ? function : "cvode", msg ? msg : "");
    for (char *p = r->msg; *p; p++)
        if ((unsigned char)*p < 0x20 || (unsigned char)*p >= 0x7f)
            *p = ' ';
}

/* The bit's load at time t (a schedule's, ss_chain.load) on the view's
 * friction torques. */
static void cv_load_at(cv_run *r, double t)
{
    if (!r->view.load)
        return;
    double f = ss_speed_profile_at(r->view.load, t, NULL);
    r->view.friction.static_torque = r->ts0 * f;
    r->view.friction.kinetic_torque = r->tk0 * f;
}

/* The next time after t where a speed over time or the load has a point. */
static double cv_next_stop(const cv_run *r, const ss_speed_profile *profile, double t)
{
    double a = profile ? ss_speed_profile_next(profile, t) : INFINITY;
    double b = r->view.load ? ss_speed_profile_next(r->view.load, t) : INFINITY;
    double s = r->next_switch < r->view.n_switches ? r->view.switches[r->next_switch].t : INFINITY;
    return fmin(fmin(a, b), s);
}

static double cv_friction(const cv_run *r, const double *y)
{
    const ss_chain *c = r->c;
    if (ss_chain_smooth(c)) /* the law's own torque at (w_bit, z) */
        return -ss_friction_law_of(&c->friction)->state_torque(&c->friction, y[r->bit], y + CV_FSTATE(c, 0));
    return r->phase == SS_PHASE_STICK ? 0.0 : ss_chain_slip_friction(c, r->phase, y[r->bit]);
}

/* A PI's set point at time t (scheduled or constant) and its slope. */
static double cv_set_point(const cv_run *r, double t)
{
    const ss_drive *d = &r->view.drive;
    return d->profile ? ss_speed_profile_at(d->profile, t, NULL) : d->speed;
}

static double cv_set_point_slope(const cv_run *r, double t)
{
    double slope = 0.0;
    if (r->view.drive.profile)
        ss_speed_profile_at(r->view.drive.profile, t, &slope);
    return slope;
}

/* The speed the PI follows at time t: the set point, and under ZTorque
 * that less k (x_l - x_h) / zeta, whether the motor is at its limit or not. */
static double cv_reference(const cv_run *r, double t, const double *ys)
{
    double w = cv_set_point(r, t);
    if (r->mode == SS_DRIVE_ZTORQUE) {
        const ss_chain *c = r->c;
        w -= c->drive.ztorque.gain * (ys[SS_CHAIN_LOWPASS(c)] - ys[SS_CHAIN_HIGHPASS(c)]) / c->drive.ztorque.impedance;
    }
    return w;
}

/* Its slope: the set point's, and under ZTorque less k (x_l' - x_h') / zeta
 * from the filters' equations (ss_chain_derivative). */
static double cv_reference_slope(const cv_run *r, double t, const double *ys)
{
    double s = cv_set_point_slope(r, t);
    if (r->mode == SS_DRIVE_ZTORQUE) {
        const ss_chain *c = r->c;
        const ss_ztorque *z = &c->drive.ztorque;
        const double two_pi = 6.283185307179586;
        double xl = ys[SS_CHAIN_LOWPASS(c)], xh = ys[SS_CHAIN_HIGHPASS(c)];
        double dxl = two_pi / z->lowpass * (ss_chain_sensed_torque(c, ys) - xl), dxh = two_pi / z->highpass * (xl - xh);
        s -= z->gain * (dxl - dxh) / z->impedance;
    }
    return s;
}

/* The PI's own output kp (reference - w_0) + ki z at time t, whether the
 * motor is at its limit or not. */
static double cv_pi_output(const cv_run *r, double t, const double *ys)
{
    const ss_drive *d = &r->view.drive;
    return d->kp * (cv_reference(r, t, ys) - ys[SS_CHAIN_SPEED(r->c, 0)]) + d->ki * ys[SS_CHAIN_INTEGRAL(r->c)];
}

/* The motor's torque limit at drive speed w0: drive.torque_limit, and
 * under a power limit P no more than P / |w0| (finite: |w0| taken as at
 * least 1e-300), and its slope dL/dw0 (*slope; 0 where the torque limit
 * binds). */
static double cv_limit(const cv_run *r, double w0, double *slope)
{
    return ss_drive_limit_at(r->view.drive.torque_limit, r->view.drive.power_limit, w0, slope);
}

/* At the limit, which way the PI's own dynamics would move its output
 * against the limit's own motion: d/dt (kp e + ki z) with z free,
 * ki e - kp (w_0' - reference'), less d/dt (sat L(w_0)) = sat L' w_0', w_0'
 * that of the motor at the limit. Negative at +limit (positive at -limit):
 * the output comes back inside. */
static double cv_pi_drift(const cv_run *r, double t, const double *ys)
{
    const ss_chain *c = r->c;
    double w0 = ys[SS_CHAIN_SPEED(c, 0)], dl;
    double lim = cv_limit(r, w0, &dl);
    double dw0 = (r->sat * lim - ss_chain_surface_torque(c, ys) - c->ground_damping[0] * w0) / c->inertia[0];
    return c->drive.ki * (cv_reference(r, t, ys) - w0) - c->drive.kp * (dw0 - cv_reference_slope(r, t, ys)) -
           r->sat * dl * dw0;
}

/* A speed drive on its speed: the motor torque that keeps w_0 on the set
 * speed Omega(t), J_0 Omega' + tau_0 + d_0 w_0 (the top element's torque
 * and node 0's damper, and the inertia's share along a ramp). */
static double cv_speed_torque(const cv_run *r, double t, const double *ys)
{
    const ss_chain *c = r->c;
    return c->inertia[0] * cv_set_point_slope(r, t) + ss_chain_surface_torque(c, ys) +
           c->ground_damping[0] * ys[SS_CHAIN_SPEED(c, 0)];
}

static int cv_rhs(realtype t, N_Vector yv, N_Vector dyv, void *user)
{
    cv_run *r = user;
    const double *y = N_VGetArrayPointer(yv);
    double *dy = N_VGetArrayPointer(dyv);
    if (ss_drive_is_pi(&r->view.drive) && r->view.drive.profile) /* the set point's schedule */
        r->view.drive.speed = ss_speed_profile_at(r->view.drive.profile, t, NULL);
    cv_load_at(r, t);
    size_t n = ss_chain_state_size(r->c);
    const double *ys = cv_shared(r, y);
    double dl = 0.0;
    if (r->sat) /* the motor at its limit, at this speed under a power limit */
        r->view.drive.torque = r->sat * cv_limit(r, ys[SS_CHAIN_SPEED(r->c, 0)], &dl);
    ss_chain_derivative(r->c, r->phase, cv_friction(r, y), ys, r->dys);
    if (!r->sat)
        r->dys[SS_CHAIN_SPEED(r->c, 0)] += r->slope; /* 0 but under a measured speed (not at its limit) */
    if (r->sat && r->view.drive.ki > 0.0 && r->base.mode != SS_DRIVE_SPEED) { /* the integral keeps the output there */
        /* kp (w_r - w_0) + ki z = sat L(w_0): ki z' = sat L' w_0' - kp (w_r' - w_0') */
        double dw0 = r->dys[SS_CHAIN_SPEED(r->c, 0)];
        r->dys[SS_CHAIN_INTEGRAL(r->c)] =
            (r->sat * dl * dw0 - r->view.drive.kp * (cv_reference_slope(r, t, ys) - dw0)) / r->view.drive.ki;
    }
    for (size_t p = 0; p < n; p++)
        dy[p] = r->dys[r->perm[p]];
    return 0;
}

/* Element (i, j) of the band (signed indices: the macro takes i - j). */
static void cv_band_set(SUNMatrix jac, size_t i, size_t j, double v)
{
    SM_ELEMENT_B(jac, (sunindextype)i, (sunindextype)j) = v;
}

/* The Jacobian of ss_chain_derivative (affine in the state but for the
 * slip friction) in CVODE's order, written into the band:
 * J_i w_i' = k_{i-1} u_{i-1} + c_{i-1} (w_{i-1} - w_i) - k_i u_i
 * - c_i (w_i - w_{i+1}) - d_i w_i (+ motor at 0, + friction at the bit),
 * u_i' = w_i - w_{i+1}, z' = w_r - w_0 (PI, ZTorque), theta_bit' = w_bit,
 * ZTorque's x_l' = w_l (k_0 u_0 + c_0 (w_0 - w_1) + d_0 w_0 - x_l) and
 * x_h' = w_h (x_l - x_h), w_r = speed - g (x_l - x_h), g = k / zeta; the
 * rows that ss_chain_derivative holds at zero (w_0 under SPEED, w_bit in
 * stick, z unless PI) are zero. */
static int cv_jac(realtype t, N_Vector yv, N_Vector fy, SUNMatrix jac, void *user, N_Vector t1, N_Vector t2,
                  N_Vector t3)
{
    cv_run *r = user;
    cv_load_at(r, t);
    const ss_chain *c = r->c;
    const size_t nodes = c->nodes, b = nodes - 1;
    (void)fy;
    (void)t1;
    (void)t2;
    (void)t3;
    SUNMatZero(jac);
    for (size_t i = 0; i < b; i++) {
        cv_band_set(jac, CV_TWIST(i), CV_SPEED(i), 1.0);
        cv_band_set(jac, CV_TWIST(i), CV_SPEED(i + 1), -1.0);
    }
    for (size_t i = 0; i < nodes; i++) {
        if ((i == 0 && c->drive.mode == SS_DRIVE_SPEED) ||
            (i == b && r->phase == SS_PHASE_STICK && !ss_chain_smooth(c)))
            continue;
        const size_t row = CV_SPEED(i);
        double diag = -c->ground_damping[i];
        if (i > 0) {
            cv_band_set(jac, row, CV_TWIST(i - 1), c->stiffness[i - 1] / c->inertia[i]);
            cv_band_set(jac, row, CV_SPEED(i - 1), c->damping[i - 1] / c->inertia[i]);
            diag -= c->damping[i - 1];
        }
        if (i < b) {
            cv_band_set(jac, row, CV_TWIST(i), -c->stiffness[i] / c->inertia[i]);
            cv_band_set(jac, row, CV_SPEED(i + 1), c->damping[i] / c->inertia[i]);
            diag -= c->damping[i];
        }
        if (i == 0 && ss_drive_is_pi(&c->drive)) {
            diag -= c->drive.kp;
            cv_band_set(jac, row, CV_INTEGRAL, c->drive.ki / c->inertia[0]);
        }
        if (i == 0 && r->sat) { /* the motor at sat L(w_0): its slope under a power limit */
            double dl;
            cv_limit(r, N_VGetArrayPointer(yv)[CV_SPEED(0)], &dl);
            diag += r->sat * dl;
        }
        if (i == 0 && c->drive.mode == SS_DRIVE_ZTORQUE) {
            double g = c->drive.kp * c->drive.ztorque.gain / c->drive.ztorque.impedance / c->inertia[0];
            cv_band_set(jac, row, CV_LOWPASS, -g);
            cv_band_set(jac, row, CV_HIGHPASS, g);
        }
        if (i == b && ss_chain_smooth(c)) { /* a law with memory: -T(w_bit, z) and z' */
            const ss_friction_law *law = ss_friction_law_of(&c->friction);
            const double *y = N_VGetArrayPointer(yv);
            const size_t k = law->states;
            double dt_dw, dt_dz[SS_FRICTION_MAX_STATES], dr_dw[SS_FRICTION_MAX_STATES],
                dr_dz[SS_FRICTION_MAX_STATES * SS_FRICTION_MAX_STATES];
            law->state_partials(&c->friction, y[r->bit], y + CV_FSTATE(c, 0), &dt_dw, dt_dz, dr_dw, dr_dz);
            diag -= dt_dw;
            for (size_t j = 0; j < k; j++) {
                cv_band_set(jac, row, CV_FSTATE(c, j), -dt_dz[j] / c->inertia[b]);
                cv_band_set(jac, CV_FSTATE(c, j), row, dr_dw[j]);
                for (size_t l = 0; l < k; l++)
                    cv_band_set(jac, CV_FSTATE(c, j), CV_FSTATE(c, l), dr_dz[j * k + l]);
            }
        } else if (i == b) { /* slip: the slope of the friction at the bit speed */
            double w = N_VGetArrayPointer(yv)[r->bit];
            double sw = w > 0.0 ? 1.0 : w < 0.0 ? -1.0 : (double)r->phase;
            double slope = ss_friction_law_of(&c->friction)->kinetic_slope(&c->friction, fabs(w));
            diag += -(double)r->phase * sw * slope;
        }
        cv_band_set(jac, row, row, diag / c->inertia[i]);
    }
    if (ss_drive_is_pi(&c->drive))
        cv_band_set(jac, CV_INTEGRAL, CV_SPEED(0), -1.0);
    const ss_ztorque *zt = &c->drive.ztorque;
    const double two_pi = 6.283185307179586;
    const double wl = r->lead ? two_pi / zt->lowpass : 0.0, wh = r->lead ? two_pi / zt->highpass : 0.0;
    const double g = r->mode == SS_DRIVE_ZTORQUE ? zt->gain / zt->impedance : 0.0;
    if (c->drive.mode == SS_DRIVE_ZTORQUE) {
        cv_band_set(jac, CV_INTEGRAL, CV_LOWPASS, -g);
        cv_band_set(jac, CV_INTEGRAL, CV_HIGHPASS, g);
    }
    if (r->sat && c->drive.ki > 0.0) {
        /* z' = kp/ki (w_0' - w_r'): its w_0 and u_0 terms (without filters
         * the w_1 term lies outside the band; Newton's iteration needs no
         * more), and under ZTorque w_r' = speed' - g (x_l' - x_h') */
        double dl;
        cv_limit(r, N_VGetArrayPointer(yv)[CV_SPEED(0)], &dl);
        /* ki z' = (kp + sat L') w_0' - kp w_r' under a power limit */
        double kk = c->drive.kp / c->drive.ki, f = (c->drive.kp + r->sat * dl) / c->drive.ki / c->inertia[0];
        double gl = kk * g * wl;
        cv_band_set(jac, CV_INTEGRAL, CV_SPEED(0),
                    -f * (c->damping[0] + c->ground_damping[0]) + gl * (c->damping[0] + c->ground_damping[0]));
        cv_band_set(jac, CV_INTEGRAL, CV_TWIST(0), -f * c->stiffness[0] + gl * c->stiffness[0]);
        if (r->lead) {
            cv_band_set(jac, CV_INTEGRAL, CV_SPEED(1), f * c->damping[0] - gl * c->damping[0]);
            cv_band_set(jac, CV_INTEGRAL, CV_LOWPASS, -kk * g * (wl + wh));
            cv_band_set(jac, CV_INTEGRAL, CV_HIGHPASS, kk * g * wh);
        }
    }
    if (r->lead) { /* ZTorque's filters */
        cv_band_set(jac, CV_LOWPASS, CV_LOWPASS, -wl);
        cv_band_set(jac, CV_LOWPASS, CV_SPEED(0), wl * (c->damping[0] + c->ground_damping[0]));
        cv_band_set(jac, CV_LOWPASS, CV_TWIST(0), wl * c->stiffness[0]);
        cv_band_set(jac, CV_LOWPASS, CV_SPEED(1), -wl * c->damping[0]);
        cv_band_set(jac, CV_HIGHPASS, CV_HIGHPASS, -wh);
        cv_band_set(jac, CV_HIGHPASS, CV_LOWPASS, wh);
    }
    cv_band_set(jac, CV_BIT_ANGLE(c), CV_SPEED(b), 1.0);
    return 0;
}

static double cv_speed_scale(const ss_chain *c, const double *y)
{
    double m = 0.0;
    for (size_t i = 0; i < c->nodes; i++)
        m = fmax(m, fabs(y[SS_CHAIN_SPEED(c, i)]));
    return m;
}

/* |w_bit| at or below this at a trough counts as zero (header comment). */
static double cv_graze(const cv_run *r, const double *y)
{
    return CV_GRAZE_FACTOR * (r->atol + r->rtol * fmax(cv_speed_scale(r->c, y), r->peak));
}

static double cv_band(const ss_chain *c, const double *y)
{
    return CV_BAND_TIES * ss_chain_hold_tie(c, y);
}


static int cv_roots(realtype t, N_Vector yv, realtype *g, void *user)
{
    cv_run *r = user;
    cv_load_at(r, t);
    const double *y = N_VGetArrayPointer(yv), *ys = cv_shared(r, y);
    if (r->n_roots == 4 && r->base.mode == SS_DRIVE_SPEED) {
        double w0 = ys[SS_CHAIN_SPEED(r->c, 0)];
        if (!r->sat) { /* the torque that holds the speed reaching +-limit */
            double req = cv_speed_torque(r, t, ys), lim = cv_limit(r, w0, NULL);
            g[2] = req - lim;
            g[3] = req + lim;
        } else { /* at the limit: back on the set speed (from the side it fell behind on) */
            double lag = w0 - cv_set_point(r, t);
            g[2] = r->sat > 0 ? lag : 1.0;
            g[3] = r->sat < 0 ? lag : 1.0;
        }
    } else if (r->n_roots == 4 && (r->sat == 0 || r->view.drive.ki == 0.0)) {
        /* the PI's output reaching +-limit (a P drive: also leaving it) */
        double u = cv_pi_output(r, t, ys), lim = cv_limit(r, ys[SS_CHAIN_SPEED(r->c, 0)], NULL);
        g[2] = u - lim;
        g[3] = u + lim;
    } else if (r->n_roots == 4) {
        /* at the limit, held there by the integral: leave when the PI's own
         * dynamics would take the output back inside (no chattering) */
        double h = cv_pi_drift(r, t, ys);
        g[2] = r->sat > 0 ? h : 1.0;
        g[3] = r->sat < 0 ? h : 1.0;
    }
    if (ss_chain_smooth(r->c)) {
        /* a law with memory: the bit speed leaving or entering the stick
         * label's band |w_bit| < stick_speed */
        double v = r->c->friction.stick_speed;
        g[0] = y[r->bit] - v;
        g[1] = y[r->bit] + v;
    } else if (r->phase == SS_PHASE_STICK) {
        /* at least r->stick_floor: a bit with no static friction (off
         * bottom) at rest, H = 0, still sees H leave zero as a root (CVODE
         * sees a sign change as g_lo g_hi < 0, which a limit of DBL_MIN
         * would underflow to -0) */
        double h = ss_chain_hold_torque(r->c, ys), lim = fmax(r->c->friction.static_torque + cv_band(r->c, ys), r->stick_floor);
        g[0] = h - lim;
        g[1] = h + lim;
    } else {
        /* dw_bit = (H + friction) / J_bit, as ss_chain_derivative has it,
         * without the rest of the derivative */
        double f = cv_friction(r, y);
        const ss_chain *c = r->c;
        size_t b = c->nodes - 1;
        double dwb = (ss_chain_hold_torque(c, ys) + f) / c->inertia[b];
        /* s dw_bit, lifted by its rounding level so that a steady slide
         * (dw_bit = 0 to rounding) gives no roots */
        double wb = y[r->bit], wa = ys[SS_CHAIN_SPEED(c, b - 1)];
        double terms = fabs(c->stiffness[b - 1] * ys[SS_CHAIN_TWIST(c, b - 1)]) + fabs(c->damping[b - 1] * (wa - wb)) +
                       fabs(c->ground_damping[b] * wb) + fabs(f);
        double lift = CV_LIFT_ULPS * DBL_EPSILON * terms / c->inertia[b];
        g[0] = r->phase * wb;
        g[1] = r->phase * dwb + lift;
    }
    return 0;
}

/* Directions of the roots: the stick limits crossed outwards, the bit's
 * speed reaching zero and its extrema; with a torque limit, the PI's
 * output reaching +limit from below or -limit from above, and at a limit
 * coming back inside. */
static int cv_set_directions(void *mem, const cv_run *r, int phase)
{
    int dir[4];
    if (ss_chain_smooth(r->c)) { /* the label's band crossed either way */
        dir[0] = 0;
        dir[1] = 0;
    } else if (phase == SS_PHASE_STICK) {
        dir[0] = 1;
        dir[1] = -1;
    } else {
        dir[0] = -1;
        dir[1] = 0;
    }
    /* a speed drive at +limit leaves as its speed rises back to the set
     * speed, at -limit as it falls back */
    int speed = r->base.mode == SS_DRIVE_SPEED;
    dir[2] = r->sat > 0 ? (speed ? 1 : -1) : r->sat < 0 ? 0 : 1;
    dir[3] = r->sat < 0 ? (speed ? -1 : 1) : r->sat > 0 ? 0 : -1;
    return CVodeSetRootDirection(mem, dir);
}

/* The drive of the run's view for saturation state sat: the PI itself, or
 * a torque drive at +-limit (its integral then stands still). */
static void cv_saturate(cv_run *r, int sat, const double *ys)
{
    r->sat = sat;
    r->view.drive.mode = sat ? SS_DRIVE_TORQUE : r->base.mode;
    r->view.drive.torque = sat ? sat * cv_limit(r, ys[SS_CHAIN_SPEED(r->c, 0)], NULL) : r->base.torque;
}

/* A limited drive starting (or switched on) at time t in CVODE's state y:
 * at its limit already if the PI's output is beyond it, the integral then
 * clamped so that the output is the limit (anti-windup: it leaves the
 * limit without a jump; a P drive, without an integral, leaves it when its
 * output comes back), or on it (a run resumed at the limit, the step
 * API's) with the PI's own dynamics pushing outwards. */
static void cv_enter_limit(cv_run *r, double t, double *y)
{
    const double *ys = cv_shared(r, y);
    double w0 = ys[SS_CHAIN_SPEED(r->c, 0)];
    double u = cv_pi_output(r, t, ys), lim = cv_limit(r, w0, NULL);
    double tie = 1e-12 * lim;
    int sat = 0;
    for (int side = 1; side >= -1 && !sat; side -= 2) {
        if (side * u > lim + tie) {
            sat = side;
            if (r->view.drive.ki > 0.0) {
                y[CV_INTEGRAL] = (side * lim - r->view.drive.kp * (cv_reference(r, t, ys) - w0)) / r->view.drive.ki;
                ys = cv_shared(r, y);
                /* on the limit now: at it only while the PI would push outwards */
                r->sat = side;
                sat = side * cv_pi_drift(r, t, ys) > 0.0 ? side : 0;
                r->sat = 0;
            }
        } else if (side * u >= lim - tie) {
            r->sat = side;
            sat = side * cv_pi_drift(r, t, ys) > 0.0 ? side : 0;
            r->sat = 0;
        }
    }
    cv_saturate(r, sat, cv_shared(r, y));
}

/* The chain's next switch, at time t, on CVODE's vector y: the drive from
 * then on; a PI's integral set so that the motor torque goes on as it was
 * (bumpless), a speed drive's node put at its speed. */
static void cv_switch(cv_run *r, double t, double *y)
{
    const ss_drive_switch *w = &r->view.switches[r->next_switch++];
    double torque = ss_chain_motor_torque(r->c, cv_shared(r, y)); /* the motor's, before */
    r->base = w->drive;
    r->mode = w->drive.mode;
    r->sat = 0;
    r->view.drive = w->drive;
    if (w->drive.mode == SS_DRIVE_SPEED) {
        y[CV_SPEED(0)] = ss_drive_set_point(&w->drive, t);
        return;
    }
    const double *ys = cv_shared(r, y);
    if (w->drive.ki > 0.0)
        y[CV_INTEGRAL] =
            (torque - w->drive.kp * (cv_reference(r, t, ys) - ys[SS_CHAIN_SPEED(r->c, 0)])) / w->drive.ki;
    if (ss_drive_limited(&w->drive))
        cv_enter_limit(r, t, y);
}

/* The rock's torque on the bit in `phase` at state y. */
static double cv_sample_friction(const ss_chain *c, int phase, const double *y)
{
    if (ss_chain_smooth(c))
        return ss_chain_friction_at(c, phase, y);
    if (phase == SS_PHASE_STICK)
        return -ss_chain_hold_torque(c, y);
    return ss_chain_slip_friction(c, phase, y[SS_CHAIN_SPEED(c, c->nodes - 1)]);
}

/* The sample of CVODE's vector y at time t in `phase`. */
static int cv_emit(const cv_run *r, double t, const double *y, int phase, int event, ss_chain_sample_fn fn,
                   void *user, ss_chain_summary *sum)
{
    ss_chain_sample s;
    const double *ys = cv_shared(r, y);
    ss_chain view = *r->c; /* the motor torque at the set point of time t, the friction at its load */
    if (r->sat) /* at the limit of this speed */
        view.drive.torque = r->sat * cv_limit(r, ys[SS_CHAIN_SPEED(r->c, 0)], NULL);
    if (ss_drive_is_pi(&view.drive) && view.drive.profile)
        view.drive.speed = ss_speed_profile_at(view.drive.profile, t, NULL);
    if (view.load) {
        double f = ss_speed_profile_at(view.load, t, NULL);
        view.friction.static_torque = r->ts0 * f;
        view.friction.kinetic_torque = r->tk0 * f;
    }
    ss_chain_sample_fill(&view, t, ys, phase, cv_sample_friction(&view, phase, ys), event, &s);
    if (!r->sat && r->base.mode == SS_DRIVE_SPEED && r->n_roots == 4)
        s.drive_torque = cv_speed_torque(r, t, ys); /* a limited speed drive: its inertia's share too */
    sum->rows++;
    sum->t_end = t;
    return fn ? fn(user, &s) : 0;
}

/* CVODE's tolerances: rtol, and atol on every component but a friction
 * law's states, whose atol is atol k / sigma_0 (k the last spring's
 * stiffness) when that is smaller: an error of the bristles' deflection z
 * then weighs on the bit's torque (sigma_0 dz) no more than the same atol
 * on the last twist (k du). z is of order T_S / sigma_0, far below the
 * twists: with atol alone, 1e-10 rad of a z of 1.5e-5 rad left 1.6e-5 of
 * the bit speed's range as error in the 1995 example (tests/test_lugre.c). */
static int cv_tolerances(void *mem, const cv_run *r, N_Vector like, double rtol, double atol)
{
    const ss_chain *c = r->c;
    size_t k = ss_friction_states(&c->friction);
    if (!k)
        return CVodeSStolerances(mem, rtol, atol);
    N_Vector av = N_VClone(like);
    if (!av)
        return CV_MEM_FAIL;
    double *a = N_VGetArrayPointer(av);
    size_t n = ss_chain_state_size(c);
    for (size_t p = 0; p < n; p++)
        a[p] = atol;
    double s0 = c->friction.bristle_stiffness, ks = c->stiffness[c->nodes - 2];
    for (size_t j = 0; j < k; j++)
        a[CV_FSTATE(c, j)] = s0 > ks ? atol * ks / s0 : atol;
    int st = CVodeSVtolerances(mem, rtol, av);
    N_VDestroy(av);
    return st;
}

int ss_chain_run_cvode(const ss_chain *c, const ss_chain_options *o, ss_chain_sample_fn fn, void *user,
                       ss_chain_summary *sum, const ss_chain_resume *from, const ss_chain_hooks *hooks,
                       ss_error *err)
{
    const size_t n = ss_chain_state_size(c);
    const double rtol = o->rtol > 0.0 ? o->rtol : 1e-10, atol = o->atol > 0.0 ? o->atol : 1e-10;
    const long max_events = o->max_events > 0 ? o->max_events : 10000000L;
    const double duration = o->duration, dt = o->dt;
    const size_t lead = ss_drive_has_filters(&c->drive) ? 2 : 0;
    const int smooth = ss_chain_smooth(c);
    sunindextype band = lead ? CV_BANDWIDTH_FILTERS : CV_BANDWIDTH;
    if ((sunindextype)ss_friction_states(&c->friction) + 1 > band) /* the law's states after theta_bit */
        band = (sunindextype)ss_friction_states(&c->friction) + 1;
    cv_run run = {NULL, *c, c->drive.mode, c->drive, 0, lead, SS_PHASE_STICK, 0.0, 0, 2, lead + 2 * c->nodes - 1,
                  rtol, atol, 0.0, 0.0, 0.0, 0.0, NULL, NULL, NULL, ""};
    run.c = &run.view;
    const cv_run *r = &run; /* for the CV_ places */
    SUNContext ctx = NULL;
    N_Vector yv = NULL;
    SUNMatrix mat = NULL;
    SUNLinearSolver ls = NULL;
    void *mem = NULL;
    ss_chain_cert *cert = NULL;
    int st = SS_OK;

    run.perm = malloc(n * sizeof *run.perm);
    run.ys = malloc(n * sizeof *run.ys);
    run.dys = malloc(n * sizeof *run.dys);
    if (!run.perm || !run.ys || !run.dys || SUNContext_Create(NULL, &ctx) != 0 || !ctx) {
        st = ss_error_set(err, SS_ERR_NOMEM, "", "cvode path: out of memory (%zu states)", n);
        goto done;
    }
    yv = N_VNew_Serial((sunindextype)n, ctx);
    mat = yv ? SUNBandMatrix((sunindextype)n, band, band, ctx) : NULL;
    ls = mat ? SUNLinSol_Band(yv, mat, ctx) : NULL;
    mem = ls ? CVodeCreate(CV_BDF, ctx) : NULL;
    if (!mem) {
        st = ss_error_set(err, SS_ERR_NOMEM, "", "cvode path: out of memory (%zu states)", n);
        goto done;
    }
    if (hooks && hooks->certify && !smooth && !(cert = ss_chain_cert_create(c, rtol, atol))) {
        st = ss_error_set(err, SS_ERR_NOMEM, "", "cvode path: out of memory (%zu states)", n);
        goto done;
    }
    double *y = N_VGetArrayPointer(yv);
    cv_fill_perm(&run, c, run.perm);
    run.ts0 = c->friction.static_torque;
    run.tk0 = c->friction.kinetic_torque;
    run.stick_floor = run.ts0 > 0.0 ? 1e-12 * run.ts0 : 1e-100;
    double t = 0.0;     /* time of the state in y */
    double kgrid = 0.0; /* next grid index (exact as a double up to 2^53) */
    if (from) {
        memcpy(run.ys, from->y, n * sizeof *run.ys);
        run.phase = from->phase;
        t = from->t;
        kgrid = (double)from->grid;
    } else {
        ss_chain_initial_state(c, run.ys);
        cv_load_at(&run, 0.0);
        run.phase = ss_chain_stick_decision(run.c, run.ys);
    }
    if (smooth) { /* the label of the bit's speed */
        double w = run.ys[SS_CHAIN_SPEED(c, c->nodes - 1)], v = c->friction.stick_speed;
        run.phase = w >= v ? SS_PHASE_SLIP_FORWARD : w <= -v ? SS_PHASE_SLIP_BACKWARD : SS_PHASE_STICK;
    }
    for (size_t p = 0; p < n; p++)
        y[p] = run.ys[run.perm[p]];
    /* A run resumed after some of the drive's switches: the last of them in force. */
    while (run.next_switch < c->n_switches && c->switches[run.next_switch].t <= t) {
        run.base = c->switches[run.next_switch++].drive;
        run.mode = run.base.mode;
        run.view.drive = run.base;
    }
    /* A PI with a torque limit (now or after a switch): two more roots,
     * and the motor at its limit already if the output starts beyond it. */
    int limited = ss_drive_limited(&c->drive);
    for (size_t k = 0; k < c->n_switches; k++)
        limited |= ss_drive_limited(&c->switches[k].drive);
    if (limited)
        run.n_roots = 4;
    if (ss_drive_limited(&run.base))
        cv_enter_limit(&run, t, y);
    if (CVodeSetErrHandlerFn(mem, cv_message, &run) != CV_SUCCESS || CVodeSetUserData(mem, &run) != CV_SUCCESS ||
        CVodeInit(mem, cv_rhs, t, yv) != CV_SUCCESS || cv_tolerances(mem, &run, yv, rtol, atol) != CV_SUCCESS ||
        CVodeSetLinearSolver(mem, ls, mat) != CVLS_SUCCESS || CVodeSetJacFn(mem, cv_jac) != CVLS_SUCCESS ||
        CVodeSetMaxNumSteps(mem, CV_MAX_STEPS) != CV_SUCCESS || CVodeRootInit(mem, run.n_roots, cv_roots) != CV_SUCCESS ||
        CVodeSetNoInactiveRootWarn(mem) != CV_SUCCESS || cv_set_directions(mem, &run, run.phase) != CV_SUCCESS) {
        st = ss_error_set(err, SS_ERR_NUMERIC, "", "cvode path: setup failed: %s",
                          run.msg[0] ? run.msg : "(no message)");
        goto done;
    }

    /* A measured drive speed: the piece t is on (its slope drives w_0), and
     * a stop at its end, where CVODE restarts on the next piece; a PI's
     * scheduled set point: the same stops (its slope changes there). */
    const ss_speed_profile *profile = c->drive.mode == SS_DRIVE_TORQUE ? NULL : c->drive.profile;
#define CV_MEASURED (profile && run.base.mode == SS_DRIVE_SPEED) /* w_0 follows the profile now */
    const int stops = profile || c->load || c->n_switches; /* and the bit's load, the drive's switches */
    /* after the last point, a stop beyond the run's end (SUNDIALS 6.4 has
     * no CVodeClearStopTime, and keeps a stop time it has returned at) */
    const double no_stop = 2.0 * duration + 1.0;
    double knot = INFINITY;
    if (stops) {
        if (profile)
            ss_speed_profile_at(profile, t, &run.slope);
        if (!CV_MEASURED)
            run.slope = 0.0;
        knot = cv_next_stop(&run, profile, t);
        if (CVodeSetStopTime(mem, isfinite(knot) ? knot : no_stop) != CV_SUCCESS) {
            st = ss_error_set(err, SS_ERR_NUMERIC, "", "cvode path: cannot stop at t = %.9g s", knot);
            goto done;
        }
    }
    int peaked = 0;         /* slip: |w_bit| has had a maximum in this phase */
    double t_restart = t;   /* time of the last restart */
    const double t_begin = t;
    long steps_before = 0; /* steps taken before the last restart */
    long stalls = 0;        /* consecutive restarts without time advancing */
    double cert_next = CV_CERT_FIRST; /* phase length of the next certificate check */
    for (;;) {
        double tk = kgrid * dt;
        int grid_left = tk <= duration;
        /* A grid time at (or within rounding of) the state's time. */
        while (grid_left && tk - t <= 4.0 * DBL_EPSILON * fabs(tk)) {
            if (cv_emit(&run, tk, y, run.phase, 0, fn, user, sum)) {
                st = SS_STOPPED;
                goto done;
            }
            kgrid += 1.0;
            tk = kgrid * dt;
            grid_left = tk <= duration;
        }
        /* A phase proven to last for ever (src/chain/chain_certify.c) ends
         * the run at the time of its proof, as the exact path's do. */
        if (cert && t - t_restart >= cert_next) {
            cert_next = 2.0 * (t - t_restart);
            int proven = ss_chain_cert_check(cert, run.phase, cv_shared(&run, y), err);
            if (proven < 0) {
                st = proven;
                goto done;
            }
            if (proven) {
                if (hooks->certified_state)
                    memcpy(hooks->certified_state, cv_shared(&run, y), n * sizeof *hooks->certified_state);
                sum->t_end = t;
                st = run.phase == SS_PHASE_STICK ? SS_STEADY_STUCK : SS_STEADY_SLIDING;
                goto done;
            }
        }
        if (!grid_left && duration - t <= 4.0 * DBL_EPSILON * duration)
            break;
        double tout = grid_left ? tk : duration, tret = t;
        int flag = CVode(mem, tout, yv, &tret, CV_NORMAL);
        long steps_now = 0;
        CVodeGetNumSteps(mem, &steps_now);
        if ((double)(steps_before + steps_now) > CV_STEPS_BASE + CV_STEPS_PER_SECOND * (tret - t_begin)) {
            st = ss_error_set(err, SS_ERR_NUMERIC, "solver.method",
                              "cvode path: %ld steps by t = %.6g s: the chain has a lightly damped mode too fast to "
                              "step over (use solver.method = exact with Coulomb friction, or add damping)",
                              steps_before + steps_now, tret);
            goto done;
        }
        if (flag == CV_TOO_MUCH_WORK)
            continue; /* time advanced: a step budget, not a failure */
        if (flag < 0 && smooth && flag == CV_ERR_FAILURE) { /* docs/lumped.md, section 4: stiffness */
            st = ss_error_set(err, SS_ERR_NUMERIC, "solver.atol",
                              "cvode path: CVODE failed at t = %.9g s under friction.law = %s (the bristles' tolerance "
                              "solver.atol k/sigma_0 = %.3g rad too tight for their stiffness): raise solver.atol or "
                              "lower friction.lugre_stiffness", tret, ss_friction_law_of(&c->friction)->name,
                              atol * fmin(1.0, c->stiffness[c->nodes - 2] / c->friction.bristle_stiffness));
            goto done;
        }
        if (flag < 0) {
            st = ss_error_set(err, SS_ERR_NUMERIC, "", "cvode path: CVODE failed at t = %.9g s (flag %d): %s", tret,
                              flag, run.msg[0] ? run.msg : "(no message)");
            goto done;
        }
        if (run.phase == SS_PHASE_STICK && !smooth)
            y[run.bit] = 0.0;
        t = tret;
        /* the roots found, read before any restart (which clears them) */
        int found[4] = {0, 0, 0, 0};
        if (flag == CV_ROOT_RETURN && CVodeGetRootInfo(mem, found) != CV_SUCCESS) {
            st = ss_error_set(err, SS_ERR_NUMERIC, "", "cvode path: no root information at t = %.9g s", t);
            goto done;
        }
        /* The motor reaching its torque limit, or leaving it: the drive
         * becomes a torque drive at the limit (its integral stands still) or
         * the PI again, from this time on. */
        int sat = run.sat;
        if (run.sat == 0 && found[2] > 0)
            sat = 1;
        else if (run.sat == 0 && found[3] < 0)
            sat = -1;
        else if ((run.sat > 0 && found[2] != 0) || (run.sat < 0 && found[3] != 0)) /* (the directions set) */
            sat = 0;
        if (sat == 0 && run.sat && run.base.mode == SS_DRIVE_SPEED) {
            /* back on its speed: held there, unless it needs more than the limit right away */
            y[CV_SPEED(0)] = cv_set_point(&run, t);
            if (profile)
                ss_speed_profile_at(profile, t, &run.slope);
            const double *ys = cv_shared(&run, y);
            double req = cv_speed_torque(&run, t, ys), lim = cv_limit(&run, ys[SS_CHAIN_SPEED(c, 0)], NULL);
            if (run.sat * req > lim)
                sat = run.sat;
        }
        if (sat != run.sat) {
            cv_saturate(&run, sat, cv_shared(&run, y));
            /* (at a point of a profile too: its restart below, with the next stop) */
            if (!found[0] && !found[1] && !(stops && t >= knot)) {
                steps_before += steps_now;
                steps_now = 0;
                if (CVodeReInit(mem, t, yv) != CV_SUCCESS || cv_set_directions(mem, &run, run.phase) != CV_SUCCESS ||
                    (stops && CVodeSetStopTime(mem, isfinite(knot) ? knot : no_stop) != CV_SUCCESS)) {
                    st = ss_error_set(err, SS_ERR_NUMERIC, "", "cvode path: restart failed at t = %.9g s: %s", t,
                                      run.msg[0] ? run.msg : "(no message)");
                    goto done;
                }
                continue;
            }
        }
        int broke = 0; /* the bit's load stepped down at a point: a stuck bit breaks away there */
        if (stops && t >= knot) {
            /* the end of a piece of the measured speed (w_0 on its point
             * exactly, the next piece's slope), of the set point's or of
             * the load's: a restart */
            t = knot;
            int switched = 0;
            while (run.next_switch < c->n_switches && c->switches[run.next_switch].t <= t) {
                cv_switch(&run, t, y); /* the drive from now on */
                switched = 1;
            }
            /* a limited PI whose set point stepped here: its output may have jumped beyond the
             * limit (a root at the stop, but not a crossing): the integral clamped on it, as at a
             * start (so that it leaves the limit without a jump of the motor torque) */
            if (!switched && ss_drive_is_pi(&run.base) && ss_drive_limited(&run.base))
                cv_enter_limit(&run, t, y);
            double w = profile ? ss_speed_profile_at(profile, knot, &run.slope) : 0.0;
            if (CV_MEASURED && !run.sat)
                y[CV_SPEED(0)] = w;
            else
                run.slope = 0.0;
            knot = cv_next_stop(&run, profile, knot);
            steps_before += steps_now;
            steps_now = 0;
            if (CVodeReInit(mem, t, yv) != CV_SUCCESS || cv_set_directions(mem, &run, run.phase) != CV_SUCCESS ||
                CVodeSetStopTime(mem, isfinite(knot) ? knot : no_stop) != CV_SUCCESS) {
                st = ss_error_set(err, SS_ERR_NUMERIC, "", "cvode path: restart failed at t = %.9g s: %s", t,
                                  run.msg[0] ? run.msg : "(no message)");
                goto done;
            }
            if ((c->load || switched) && run.phase == SS_PHASE_STICK) {
                cv_load_at(&run, t);
                broke = ss_chain_stick_decision(run.c, cv_shared(&run, y)) != SS_PHASE_STICK;
            }
            if (flag != CV_ROOT_RETURN && !broke)
                continue; /* a grid sample at the point is written at the top */
        }
        if (flag != CV_ROOT_RETURN && !broke) {
            if (!grid_left)
                break;
            continue; /* the grid sample at tout is written at the top */
        }
        /* A root: the grid sample at the same time comes first. */
        if (grid_left && tk == t) {
            if (cv_emit(&run, tk, y, run.phase, 0, fn, user, sum)) {
                st = SS_STOPPED;
                goto done;
            }
            kgrid += 1.0;
        }
        int next;
        cv_load_at(&run, t); /* the friction of this time for the decisions */
        if (smooth) {
            /* the label's band: w_bit rising through +v slips forward,
             * falling through -v backward, coming back inside sticks */
            if (!found[0] && !found[1])
                continue;
            next = found[0] > 0 ? SS_PHASE_SLIP_FORWARD : found[1] < 0 ? SS_PHASE_SLIP_BACKWARD : SS_PHASE_STICK;
        } else if (run.phase == SS_PHASE_STICK) {
            next = ss_chain_stick_decision(run.c, cv_shared(&run, y));
            /* no root of the bit's: the drive's limit at a stop of the profile (its restart
             * done above), the bit held */
            if (next == SS_PHASE_STICK && !found[0] && !found[1])
                continue;
            if (next == SS_PHASE_STICK) /* a tie at the limit just crossed */
                next = found[0] ? SS_PHASE_SLIP_FORWARD : SS_PHASE_SLIP_BACKWARD;
        } else {
            int at_zero = found[0] != 0;
            if (!at_zero && found[1] < 0) {
                peaked = 1; /* a maximum of |w_bit| */
                run.peak = fmax(run.peak, fabs(y[run.bit]));
            }
            if (!at_zero && found[1] > 0 && peaked &&
                fabs(y[run.bit]) <= cv_graze(&run, cv_shared(&run, y)))
                at_zero = 1; /* a trough that grazes zero */
            if (!at_zero)
                continue;
            y[run.bit] = 0.0;
            next = ss_chain_stick_decision(run.c, cv_shared(&run, y));
        }
        /* Restart (a switch, or a slip going on from w_bit = 0). */
        if (t - t_restart <= 1e-12 * (fabs(t) + duration)) {
            if (++stalls >= CV_ZENO_RESTARTS) {
                st = ss_error_set(err, SS_ERR_NUMERIC, "",
                                  "cvode path: %ld mode switches at t = %.9g s without time advancing "
                                  "(chattering); try other tolerances",
                                  stalls, t);
                goto done;
            }
        } else {
            stalls = 0;
        }
        t_restart = t;
        cert_next = CV_CERT_FIRST;
        if (next != run.phase) {
            if (sum->events >= max_events) {
                st = ss_error_set(err, SS_ERR_EVENT_LIMIT, "solver.max_events",
                                  "more than %ld mode switches before t = %g s (at t = %.9g s)", max_events,
                                  duration, t);
                goto done;
            }
            /* The state at the switch, for the caller's return map (chain_path.h). */
            int stop = hooks && hooks->on_switch &&
                       hooks->on_switch(hooks->user, t, cv_shared(&run, y), run.phase, next);
            if (stop || cv_emit(&run, t, y, run.phase, 1, fn, user, sum) || cv_emit(&run, t, y, next, 1, fn, user, sum)) {
                sum->events++;
                sum->breakaways += run.phase == SS_PHASE_STICK;
                st = SS_STOPPED;
                goto done;
            }
            sum->events++;
            sum->breakaways += run.phase == SS_PHASE_STICK;
        }
        run.phase = next;
        peaked = 0;
        run.peak = 0.0;
        if (smooth)
            continue; /* a label: CVODE goes on without a restart */
        steps_before += steps_now;
        if (CVodeReInit(mem, t, yv) != CV_SUCCESS || cv_set_directions(mem, &run, next) != CV_SUCCESS ||
            (stops && CVodeSetStopTime(mem, isfinite(knot) ? knot : no_stop) != CV_SUCCESS)) {
            st = ss_error_set(err, SS_ERR_NUMERIC, "", "cvode path: restart failed at t = %.9g s: %s", t,
                              run.msg[0] ? run.msg : "(no message)");
            goto done;
        }
    }

#undef CV_MEASURED
done:
    if (hooks && hooks->end_state && yv && (st == SS_OK || st == SS_STOPPED)) {
        memcpy(hooks->end_state, cv_shared(&run, N_VGetArrayPointer(yv)), n * sizeof *hooks->end_state);
        if (hooks->end_phase)
            *hooks->end_phase = run.phase;
    }
    ss_chain_cert_free(cert);
    CVodeFree(&mem);
    if (ls)
        SUNLinSolFree(ls);
    if (mat)
        SUNMatDestroy(mat);
    if (yv)
        N_VDestroy(yv);
    if (ctx)
        SUNContext_Free(&ctx);
    free(run.perm);
    free(run.ys);
    free(run.dys);
    return st;
}
