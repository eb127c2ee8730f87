/*
 * What the C peers of the benchmark share: the model (the seed paper's
 * string with the "paper" damping reading), the map grid mu_S x rpm, the
 * command line, the timed map loop, the bisection for the critical friction
 * difference at 100 rpm, and the output (one CSV row per cell, one JSON
 * summary line on stdout). A peer supplies only its classifier of one cell.
 * scipy_peer.py repeats the same definitions in Python; keep them in step.
 *
 * The model, with x = theta_B - phi t and bit speed v = x' + phi:
 *   slip (v > 0):  J x'' + c x' + K x + T_K = 0,
 *   start (t = 0): the breakaway state x = -T_S/K, x' = -phi.
 * A cell is stick-slip iff v returns to 0 during this first slip; then
 * period = t1 + (T_S + K x1) / (K phi), with t1, x1 at that event.
 *
 * Two modes of the peers (--mode):
 *   naive  the usual way: a sign test of v at the end of each accepted step
 *          (or the integrator's root finding on v, which looks at the same
 *          step ends); a dip of v below zero and back within one step is
 *          not seen, so sticks near the boundary are missed.
 *   fair   a peer that cannot miss a stick: after each accepted step it also
 *          tests the sign of the bit's acceleration a = x''. A change from
 *          a < 0 to a >= 0 is a trough of v inside the step; the peer
 *          locates it, reads v there and stops: v > 0 there means no
 *          stick-slip (later troughs are shallower), v <= 0 means
 *          stick-slip, and the zero of v is located between the step's
 *          start and the trough (v decreases there). A zero of v at a step
 *          end ends the slip as in the naive mode. a obeys the homogeneous
 *          slip equation, so its zeros are pi/omega_d apart; a step shorter
 *          than that holds at most one, and the sign test on a cannot miss
 *          it (peer_max_step caps the step there, a safeguard: the
 *          integrators' own steps average under 1 s).
 */
#ifndef PEER_COMMON_H
#define PEER_COMMON_H

/* The seed paper's string (Sect. 3.1); equal to `stickslip params --json`. */
#define PEER_J 124.69237068363785   /* kg m^2 */
#define PEER_K 335.5743189767831    /* N m / rad */
#define PEER_C 40.9113956612396     /* N m s / rad, xi = 0.1 */
#define PEER_WR 11520.0             /* W_B * Rbar = 160e3 N * 0.072 m */
#define PEER_MU_K 0.5
#define PEER_CRIT_RPM 100.0         /* rpm of the critical difference */
#define PEER_PI 3.14159265358979323846 /* M_PI is not in strict C11 */

/* One map cell, in the units of the ODE. */
typedef struct peer_case {
    double mu_s, rpm;
    double phi;     /* table speed, rad/s */
    double ts, tk;  /* static and kinetic torque, N m */
    double x0;      /* breakaway angle -T_S/K, rad */
    double t_end;   /* integration horizon, s (peer_horizon) */
} peer_case;

void peer_case_make(peer_case *pc, double mu_s, double rpm);

/* Horizon of the first slip: 1.5 damped periods. The first trough of the
 * bit speed after a breakaway comes within one damped period; later troughs
 * are shallower, so a slip that has not ended by then never ends. */
double peer_horizon(void);

/* pi / omega_d: the spacing of the zeros of the bit's acceleration. */
double peer_max_step(void);

typedef struct peer_result {
    int stick_slip;  /* 1: v returned to 0 in the first slip */
    double period;   /* s; NAN without stick-slip */
    long work;       /* peer-specific effort (steps, RHS calls), for the log */
} peer_result;

/* period from the end of the first slip (t1, x1). */
double peer_period(const peer_case *pc, double t1, double x1);

/* Classifies one cell: 0 on success, else non-zero (the run stops). */
typedef int (*peer_classify_fn)(void *ctx, const peer_case *pc, peer_result *r);

typedef struct peer_options {
    int n_mu, n_rpm;            /* grid points; the ends are included */
    double mu_lo, mu_hi;        /* mu_S range */
    double rpm_lo, rpm_hi;      /* rpm range */
    int fair;                   /* 1: --mode fair (trough test), 0: --mode naive */
    double rtol, atol;          /* the integrator's tolerances; NAN: the peer's
                                 * default for its mode (peer_default_tolerances) */
    double hmax;                /* largest step, s; 0: the integrator's own choice */
    double crit_tol;            /* bisection stops at this width in mu_S */
    int reps;                   /* timed passes over the grid (median) */
    const char *method;         /* peer-specific method name, or NULL */
    const char *out;            /* CSV of the cells, or NULL */
} peer_options;

/* Defaults, then the command line. Prints usage and returns non-zero on a
 * bad option (or --help). */
int peer_options_parse(int argc, char **argv, peer_options *o, const char *tool);

/* Fills rtol and atol left unset (NAN) on the command line with the peer's
 * defaults for the chosen mode. */
void peer_default_tolerances(peer_options *o, double naive_rtol, double naive_atol, double fair_rtol,
                             double fair_atol);

/* Runs the map (timed, reps passes), writes the CSV, bisects for the
 * critical difference and prints the JSON summary line. settings is a JSON
 * object body (without braces) describing the method and tolerances.
 * Returns the process exit status. */
int peer_run(const char *tool, const char *settings, peer_classify_fn fn, void *ctx, const peer_options *o);

double peer_now(void); /* monotonic seconds */

#endif
