/*
 * Property tests: numerical invariants of the exact solver over >= 100 000
 * random parameter sets (fixed-seed PRNG) spanning every regime:
 *   xi in [0, 5], with xi = 0 and xi = 1 exactly (half of the xi = 1 sets
 *     use J, K powers of 4 so that sigma = omega_n to the bit and the
 *     solver's regime is exactly critical), near-1 values 1 -+ 1e-12..1e-2,
 *     tiny values 1e-8..1e-1;
 *   J and K log-uniform over six decades each (1e-3 .. 1e3);
 *   rpm log-uniform in [0.1, 400];
 *   friction torques mu W, with a torque scale W = phi sqrt(K J) 10^U(-1, 2)
 *     (so that the breakaway distance gamma of docs/stability.md spans both
 *     sides of the stick-slip boundary), mu_K in [0, 1] (0 and 1 exactly
 *     among them), mu_S - mu_K in [1e-9, 2], half log-uniform, half
 *     uniform (and 0 exactly in 3 %);
 *   the three damping models; the starts paper, rest and state (state:
 *     theta_rel and bit speed of either sign or zero).
 * Each set runs through ss_solver_init / ss_solver_step for at most 40
 * phases or until steady sliding, and every phase is checked:
 *
 * (1) Finite numbers. Every segment field and every sampled state is
 *     finite, except t1 = +inf (and x1 = NaN) of the last, steady, phase.
 *     A second step after SS_STEADY_SLIDING returns it again.
 * (2) Event times. Slips: t1 > t0 strictly. Sticks: t1 >= t0. What the
 *     library guarantees (src/pendulum/solver.c make_stick, decide_at_rest): a stick
 *     lasts fl(t0 + max(0, (T_S - H(x0))/(K phi))) - t0, where the bit is
 *     held only if H(x0) <= T_S + tol, tol = 32 ulps of the torques H was
 *     computed from. So a zero-length stick happens only at a tie, when
 *     T_S - H(x0) is within that rounding margin or shorter than half an ulp
 *     of t0: checked as T_S - H(x0) <= tolH + K phi ulp(t0) with tolH twice
 *     the library's margin. t0 of every phase equals t1 of the previous one
 *     exactly; the first starts at t = 0.
 * (3) Continuity. x0 of a phase equals x1 of the previous exactly, and x0'
 *     = -phi after every event (the bit is at rest there). Within a phase,
 *     the state sampled just inside either end (nextafter) matches x0, x0'
 *     and x1, -phi to rounding, which checks the event location: |v| at
 *     t1- is within the rounding of v plus |v'| times a few ulps of t1.
 *     A stick ends at the breakaway angle x_b = (a - T_S)/K exactly, and
 *     x0 - phi (t1 - t0) = x_b to rounding.
 * (4) Stick. At every sample: bit speed == 0 and x' == -phi exactly, the
 *     friction torque is H(x) and lies within [-T_S, T_S] to tolH, and the
 *     drive torque equals it (the bit is in equilibrium). One documented
 *     exception (docs/model.md 5.6): the paper reading holds a bit with
 *     H < -T_S when a backward slip would accelerate forwards, i.e. when
 *     -K x + c phi + T_K >= 0; that condition is checked instead.
 * (5) Slip. At every interior sample the bit speed has the sign of the
 *     phase (to the rounding of v), the friction torque is s T_K exactly
 *     and bit_speed == x' + phi. The samples include the analytic extrema
 *     of the bit speed (zeros of y'', in closed form), so a dip through zero
 *     between samples cannot hide. Every sample lies within the phase's
 *     ss_segment_range_get, and its bit-speed range equals the extremes of
 *     the ends and the extrema. The stick rule is obeyed: a slip from rest
 *     starts only when H > T_S (forward) or H < -T_S with a backward
 *     acceleration (backward), to tolH; a stick follows a slip only when
 *     |H| <= T_S (or the 5.6 exception).
 * (6) Sequence (docs/model.md 5.1, proved there and below): a stick is
 *     followed by a forward slip, no two sticks, no two forward slips and no
 *     two backward slips follow each other.
 *     Every forward slip after a stick starts from the same state (x_b,
 *     -phi): its p, q, offset are bit-identical to the first such slip's,
 *     and its duration equals the first's to 2 ulps of t1.
 * (7) Energy balance, per phase and per stick-slip cycle, by Gauss-Legendre
 *     quadrature (20 nodes per panel) of the sampled closed form, checked to
 *     1e-9 of the sum of the magnitudes of its terms, plus the rounding
 *     floor of the end states (64 ulps of (K x + T_S + T_K + c phi) x +
 *     J v^2, x and v at the scale of the terms they are computed from: it
 *     dominates only for very short phases of a much twisted string); and
 *     each work term against its closed form from the event data alone.
 *     Derivation below.
 * (8) No Zeno behaviour: the number of completed phases by time t is at most
 *     3 + 3 t omega_d / pi for xi < 1, and at most 3 for xi >= 1 (the fourth
 *     phase is then endless). Every forward slip from rest lasts at least
 *     pi / omega_d (checked directly too). Proof below.
 *
 * ---- (7) Energy balances -------------------------------------------------
 * x = theta_B - phi t, v = x' + phi (bit speed), E = 1/2 J v^2 + 1/2 K x^2
 * (bit kinetic energy + spring energy: the spring's twist phi t - theta_B
 * is -x). The table turns at phi against the string's torque tau at the
 * top, which for a massless string equals the torque on the bit: the
 * table's power is tau phi, and tau is the reported drive torque in every
 * model (-K x - c x' for kelvin-voigt, -K x for the others). F = friction
 * torque (s T_K in slip, H in stick), so F v = T_K |v| in slip, 0 in stick.
 * Using x' = v - phi:  K x x' = K x v - K x phi.
 *
 *  kelvin-voigt (damper in parallel with the spring, on the twist rate):
 *   slip:  J v' = -K x - c x' - F. dE/dt = J v v' + K x x'
 *          = -c x' v - F v - K x phi, and tau phi = -K x phi - c x' phi, so
 *          tau phi = dE/dt + F v + c x' (v - phi) = dE/dt + F v + c x'^2.
 *   stick: v = 0, x' = -phi: dE/dt = -K x phi; tau phi = -K x phi + c phi^2.
 *          The same identity holds: tau phi = dE/dt + c x'^2 (the dashpot
 *          keeps dissipating c phi^2 while the string winds up).
 *   => W_table = Delta E + int F v + int c x'^2  over any interval.
 *  viscous-bit (damper c theta_B' on the bit, string a pure spring):
 *   slip:  J v' = -K x - c v - F; dE/dt = -c v^2 - F v - K x phi, and
 *          tau phi = -K x phi, so tau phi = dE/dt + F v + c v^2.
 *   stick: v = 0: tau phi = -K x phi = dE/dt.
 *   => W_table = Delta E + int F v + int c v^2.
 *  paper (the published reading; slip J x'' + c x' + K x + s T_K = 0, the
 *   damper acts on x' like kelvin-voigt, but the string transmits -K x and
 *   a stuck bit holds against -K x, with no damper torque):
 *   slip:  the damper torque on the bit is -c x' = -c v + c phi: a drag
 *          -c v plus a forcing c phi that this reading implies. J v' =
 *          -K x - c x' - F gives dE/dt = -K x phi - c x' v - F v, so with
 *          tau phi = -K x phi:  tau phi = dE/dt + F v + c x' v, i.e.
 *          W_table + int c phi v = Delta E + int F v + int c v^2.
 *   stick: tau phi = -K x phi = dE/dt (no damper term at all).
 *   => W_table = Delta E + int F v + int_slip c x' v.
 * Over a cycle from breakaway to breakaway Delta E = 0 exactly (the state
 * (x_b, v = 0) recurs), so the table's work equals the dissipation.
 * Closed forms from the event data (y = x - offset obeys J y'' + c y' +
 * K y = 0 in every slip, so c int y'^2 = -Delta(1/2 J y'^2 + 1/2 K y^2) and
 * K int y = -J Delta y' - c Delta y; T = t1 - t0):
 *   slip:  int F v = s T_K (x1 - x0 + phi T);
 *          W_table = -K phi (offset T + int y) [- c phi (x1 - x0) for KV];
 *          damper: KV c int y'^2; VB c phi^2 T + 2 c phi (x1 - x0) +
 *          c int y'^2; paper c int y'^2 + c phi (x1 - x0).
 *   stick: x = x0 - phi (t - t0): W_table = -K phi T (x0 - phi T/2)
 *          [+ c phi^2 T for KV]; damper c phi^2 T (KV), 0 (others).
 * (These closed forms satisfy the balance identically, whatever the
 * endpoints; the quadrature of the sampled motion is what tests the solver.
 * Each quadrature term is compared with its closed form too.)
 * Quadrature: the integrands are sums of exp(-r t) cos/sin terms with
 * |r| <= 2 omega_n (underdamped, critical; panels of 10/omega_n) or
 * exponentials with rates up to 2(sigma + k) (overdamped; panels growing
 * geometrically from 10/(sigma + k) to 10/(sigma - k)), so a 20-node rule
 * has an error below 1e-18 of the integral on every panel (|r h| <= 20).
 * An endless (steady) slip is checked over a window of 20/omega_n.
 *
 * ---- (8) A bound on the number of events ----------------------------------
 * A forward slip from rest starts with v = 0, y' = -phi, v' > 0 and ends at
 * the next time y' = -phi. In the time tau = omega_n t, eta = omega_n y/phi,
 * eta' = -R e^{-xi tau} cos(w tau + beta) with eta'(0) = -1, cos(beta) =
 * 1/R > 0, w = sqrt(1 - xi^2), and v' > 0 means beta + asin(xi) > 0. Write
 * f = e^{-xi tau} cos(psi), psi = w tau + beta; the slip ends when f =
 * cos(beta) again. f decreases while psi < pi - asin(xi), then rises, and
 * f = cos(beta) needs cos(psi) >= cos(beta) e^{xi tau} >= cos|beta|, so
 * psi >= 2 pi - |beta|: w tau >= 2 pi - |beta| - beta >= pi. So every
 * forward slip from rest lasts at least pi/omega_d (for xi >= 1 it never
 * ends: y' has at most one extremum and tends to 0 > -phi). Let D = -K x +
 * c phi - b be the torque on a bit at rest before friction in the slip
 * equation; H = D + (a + b - c phi) <= D, as a + b <= c phi in every model.
 * A forward slip ends with v falling to 0: J v' = D - T_K <= 0, so H <= T_K
 * <= T_S and no forward slip follows (a stick or a backward slip does). A
 * backward slip ends with v rising to 0: J v' = D + T_K >= 0, while a
 * backward breakaway needs D + T_K < 0 (docs/model.md 2.3): a stick or a
 * forward slip follows. A stick ends in a forward slip from rest. So after
 * the first phase at most two phases (backward slip, stick) separate two
 * forward slips from rest, at most three phases precede the first, and the
 * completed ones, each lasting >= pi/omega_d and so numbering F <= t
 * omega_d / pi by time t, bring at most two each: N(t) <= 3 + 3 F <= 3 +
 * 3 t omega_d / pi. For xi >= 1 at most 3 phases precede the endless
 * forward slip.
 */
#define _POSIX_C_SOURCE 200809L /* clock_gettime */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "check.h"
#include "stickslip.h"

#define PI 3.14159265358979323846
#define MAX_PHASES 40
#define GL_N 20
#define MAX_PANELS 400

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define UNDER_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define UNDER_SANITIZER 1
#endif
#endif
#ifdef UNDER_SANITIZER
#define N_SETS 100000L /* about 12-18 s under ASan + UBSan (-O0) */
#else
#define N_SETS 200000L /* about 5 s in Release */
#endif
#define N_SETS_VALGRIND 10000L /* about 20 s under valgrind memcheck */

static const double EPS = DBL_EPSILON;

/* ---- PRNG: xoshiro256** seeded by splitmix64 (fixed seed) ---------------- */

typedef struct rng {
    uint64_t s[4];
} rng;

static uint64_t splitmix64(uint64_t *x)
{
    uint64_t z = (*x += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

static void rng_seed(rng *r, uint64_t seed)
{
    for (int i = 0; i < 4; i++)
        r->s[i] = splitmix64(&seed);
}

static uint64_t rotl(uint64_t x, int k)
{
    return (x << k) | (x >> (64 - k));
}

static uint64_t rng_next(rng *r)
{
    uint64_t *s = r->s, result = rotl(s[1] * 5, 7) * 9, t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl(s[3], 45);
    return result;
}

/* Uniform in [0, 1). */
static double u01(rng *r)
{
    return (double)(rng_next(r) >> 11) * 0x1.0p-53;
}

static double uni(rng *r, double a, double b)
{
    return a + (b - a) * u01(r);
}

static double logu(rng *r, double a, double b)
{
    return pow(10.0, uni(r, log10(a), log10(b)));
}

/* ---- Gauss-Legendre nodes and weights on [-1, 1] -------------------------- */

static double gl_x[GL_N], gl_w[GL_N];

static void gl_init(void)
{
    for (int i = 0; i < GL_N; i++) {
        double z = cos(PI * (i + 0.75) / (GL_N + 0.5)), pp = 0.0;
        for (int it = 0; it < 100; it++) {
            double p1 = 1.0, p2 = 0.0;
            for (int j = 1; j <= GL_N; j++) {
                double p3 = p2;
                p2 = p1;
                p1 = ((2.0 * j - 1.0) * z * p2 - (j - 1.0) * p3) / j;
            }
            pp = GL_N * (z * p1 - p2) / (z * z - 1.0);
            double dz = p1 / pp;
            z -= dz;
            if (fabs(dz) < 1e-16)
                break;
        }
        gl_x[i] = z;
        gl_w[i] = 2.0 / ((1.0 - z * z) * pp * pp);
    }
}

/* ---- parameter sets ------------------------------------------------------- */

enum { XI_ZERO, XI_UNDER, XI_ONE, XI_OVER, XI_CLASSES };
static const char *const XI_NAME[XI_CLASSES] = {"xi = 0", "0 < xi < 1", "xi = 1", "xi > 1"};
static const ss_damping_model *const MODELS[3] = {&ss_damping_paper, &ss_damping_viscous_bit,
                                                  &ss_damping_kelvin_voigt};
static const char *const START_NAME[3] = {"paper", "rest", "state"};

typedef struct pset {
    ss_system sys;
    ss_start start;
    double xi;
    int xi_class, model, start_kind;
} pset;

static void draw_set(rng *r, pset *ps)
{
    double u = u01(r), xi;
    int pow4 = 0;
    if (u < 0.08)
        xi = 0.0;
    else if (u < 0.16) {
        xi = 1.0;
        pow4 = u < 0.12;
    } else if (u < 0.22)
        xi = 1.0 + (u01(r) < 0.5 ? -1.0 : 1.0) * logu(r, 1e-12, 1e-2);
    else if (u < 0.32)
        xi = logu(r, 1e-8, 1e-1);
    else if (u < 0.75)
        xi = uni(r, 0.0, 1.0);
    else
        xi = uni(r, 1.0, 5.0);
    double J, K;
    if (pow4) {
        /* powers of 4: sqrt(K J) / J == sqrt(K / J) exactly: the critical regime */
        J = pow(4.0, floor(uni(r, -5.0, 5.0)));
        K = pow(4.0, floor(uni(r, -5.0, 5.0)));
    } else {
        J = logu(r, 1e-3, 1e3);
        K = logu(r, 1e-3, 1e3);
    }
    double rpm = logu(r, 0.1, 400.0), phi = rpm * 2.0 * PI / 60.0;
    double scale = phi * sqrt(K * J) * pow(10.0, uni(r, -1.0, 2.0));
    double v = u01(r), mu_k = v < 0.05 ? 0.0 : v < 0.1 ? 1.0 : u01(r);
    double d = u01(r), dmu = d < 0.03 ? 0.0 : d < 0.5 ? logu(r, 1e-9, 2.0) : uni(r, 1e-9, 2.0);
    ps->sys.inertia = J;
    ps->sys.stiffness = K;
    ps->sys.damping = 2.0 * xi * sqrt(K * J);
    ps->sys.table_speed = phi;
    ps->sys.kinetic_torque = mu_k * scale;
    ps->sys.static_torque = (mu_k + dmu) * scale;
    ps->model = (int)(rng_next(r) % 3);
    ps->sys.model = MODELS[ps->model];
    ps->xi = xi;
    ps->xi_class = xi == 0.0 ? XI_ZERO : xi < 1.0 ? XI_UNDER : xi == 1.0 ? XI_ONE : XI_OVER;
    double w = u01(r);
    ps->start_kind = w < 0.4 ? 0 : w < 0.7 ? 1 : 2;
    ps->start.kind = ps->start_kind == 0 ? SS_START_PAPER : ps->start_kind == 1 ? SS_START_REST : SS_START_STATE;
    ps->start.theta_rel = 0.0;
    ps->start.bit_speed = 0.0;
    if (ps->start_kind == 2) {
        double span = (ps->sys.static_torque + ps->sys.kinetic_torque + ps->sys.damping * phi) / K +
                      phi / sqrt(K / J);
        ps->start.theta_rel = span * uni(r, -3.0, 3.0);
        double z = u01(r);
        ps->start.bit_speed = z < 1.0 / 3.0 ? 0.0 : (z < 2.0 / 3.0 ? 1.0 : -1.0) * phi * logu(r, 1e-3, 10.0);
    }
}

/* ---- statistics ------------------------------------------------------------ */

typedef struct stats {
    long sets[XI_CLASSES][3][3]; /* xi class x model x start */
    long regime[3];              /* the solver's regime: under, critical, over */
    long steady, capped, steady_phases[MAX_PHASES + 1], cycle_sets[XI_CLASSES];
    long zero_sticks_unequal, zero_sticks_xi0;
    long phases, sticks, slips_fwd, slips_back, zero_sticks, paper_holds;
    long energy_phases, energy_cycles, energy_skipped, energy_floor;
    long most_phases_overdamped;
    long samples, extrema, ranges, recurring_slips, fwd_from_rest;
    double min_fwd_wt; /* min over forward slips from rest of omega_d T / pi */
    /* worst |residual| / tolerance of each kind */
    double worst_zeno, worst_energy, worst_energy_rel, worst_cycle_rel, worst_term, worst_vend, worst_sign;
} stats;

static stats ST;

/* ---- helpers ---------------------------------------------------------------- */

static double hold_torque(const ss_system *sys, double x)
{
    return -sys->stiffness * x + sys->model->hold_offset * sys->damping * sys->table_speed;
}

static double breakaway_angle(const ss_system *sys)
{
    return (sys->model->hold_offset * sys->damping * sys->table_speed - sys->static_torque) / sys->stiffness;
}

static double ulp(double t)
{
    return nextafter(fabs(t), INFINITY) - fabs(t);
}

static int all_finite_sample(const ss_sample *o)
{
    return isfinite(o->t) && isfinite(o->theta_rel) && isfinite(o->omega_rel) && isfinite(o->bit_speed) &&
           isfinite(o->drive_torque) && isfinite(o->friction_torque);
}

/* Magnitudes of the pieces the derivative coefficients are computed from:
 * (|q| + sigma |p|, |delta| |p| + sigma |q|), for rounding bounds. */
static void deriv_abs(const ss_solver *s, double p, double q, double *pd, double *qd)
{
    *pd = fabs(q) + s->sigma * fabs(p);
    *qd = fabs(s->delta) * fabs(p) + s->sigma * fabs(q);
}

/* The analytic extrema of the bit speed within (0, tau_max) of a slip: the
 * zeros of y'' = e^{-sigma tau} (p2 C + q2 S) (docs/model.md 3.2), at most
 * nmax of them. Returns how many. */
static int speed_extrema(const ss_solver *s, const ss_segment *g, double tau_max, double out[], int nmax)
{
    double p1 = g->q - s->sigma * g->p, q1 = -s->delta * g->p - s->sigma * g->q;
    double p2 = q1 - s->sigma * p1, q2 = -s->delta * p1 - s->sigma * q1;
    int n = 0;
    if (p2 == 0.0 && q2 == 0.0)
        return 0;
    if (s->regime == 0) {
        double th = q2 == 0.0 ? 0.5 * PI : atan(-p2 * s->w / q2);
        if (th <= 0.0)
            th += PI;
        for (int k = 0; n < nmax; k++) {
            double tau = (th + k * PI) / s->w;
            if (!(tau < tau_max))
                break;
            out[n++] = tau;
        }
    } else if (q2 != 0.0) {
        double tau = NAN;
        if (s->regime == 1) {
            tau = -p2 / q2;
        } else {
            double z = -p2 * s->w / q2;
            if (z > 0.0 && z < 1.0)
                tau = atanh(z) / s->w;
        }
        if (tau > 0.0 && tau < tau_max)
            out[n++] = tau;
    }
    return n;
}

/* Bound of the terms a response value at tau is computed from:
 * e^{-sigma tau} |C| <= 1 and e^{-sigma tau} |S| <= min(tau, 1/w). */
static double term_scale(const ss_solver *s, double p, double q, double tau)
{
    double sb = s->w > 0.0 ? fmin(tau, 1.0 / s->w) : tau;
    return fabs(p) + fabs(q) * sb;
}

/* The library's rounding margin for H at the end of a slip, times 2. */
static double tol_hold(const ss_system *sys, double x, double xscale)
{
    return 64.0 * EPS *
           (sys->stiffness * (fabs(x) + xscale) + sys->damping * sys->table_speed + sys->static_torque +
            sys->kinetic_torque);
}

/* Bound of the terms x at tau into slip g is computed from (its rounding
 * scale): |offset| + |p| + |q| min(tau, 1/w). */
static double slip_xscale_at(const ss_solver *s, const ss_segment *g, double tau)
{
    return fabs(g->offset) + fabs(g->p) + fabs(g->q) * (s->w > 0.0 ? fmin(tau, 1.0 / s->w) : tau);
}

static double slip_xscale(const ss_solver *s, const ss_segment *g)
{
    return slip_xscale_at(s, g, g->t1 - g->t0);
}

/* ---- energy ------------------------------------------------------------------ */

typedef struct works {
    double table, fric, damp;             /* quadrature */
    double table_abs, fric_abs, damp_abs; /* quadrature of |integrand| */
} works;

static void integrand(const ss_solver *s, const ss_segment *g, const ss_sample *o, double *pt, double *pf,
                      double *pd)
{
    const ss_system *sys = &s->sys;
    const ss_damping_model *m = sys->model;
    double c = sys->damping;
    *pt = o->drive_torque * sys->table_speed;
    *pf = o->friction_torque * o->bit_speed;
    if (m == &ss_damping_kelvin_voigt)
        *pd = c * o->omega_rel * o->omega_rel;
    else if (m == &ss_damping_viscous_bit)
        *pd = c * o->bit_speed * o->bit_speed;
    else
        *pd = g->phase == SS_PHASE_STICK ? 0.0 : c * o->omega_rel * o->bit_speed;
}

/* The extremes of the current phase (ss_segment_range_get) and the rounding
 * allowed against them; every sample must lie within. */
static ss_segment_range cur_range;
static double cur_tol_x, cur_tol_v, cur_tol_torque;

/* Checks one interior sample of a phase (4), (5); returns 0 if it failed. */

static int check_sample(const pset *ps, const ss_solver *s, const ss_segment *g, const ss_sample *o, int held,
                        double tol_phase)
{
    const ss_system *sys = &ps->sys;
    double phi = sys->table_speed, TS = sys->static_torque;
    ST.samples++;
    int ok = all_finite_sample(o) && o->phase == g->phase;
    CHECK(all_finite_sample(o) && o->phase == g->phase, "sample at t = %.17g: not finite or wrong phase", o->t);
    const ss_segment_range *R = &cur_range;
    int inside = o->bit_speed >= R->bit_speed_min - cur_tol_v && o->bit_speed <= R->bit_speed_max + cur_tol_v &&
                 o->theta_rel >= R->theta_min - cur_tol_x && o->theta_rel <= R->theta_max + cur_tol_x &&
                 o->drive_torque >= R->torque_min - cur_tol_torque && o->drive_torque <= R->torque_max + cur_tol_torque;
    CHECK(inside,
          "phase %d sample t = %.17g outside ss_segment_range_get: bit speed %.17g in [%.17g, %.17g], x %.17g in "
          "[%.17g, %.17g], torque %.17g in [%.17g, %.17g]",
          g->phase, o->t, o->bit_speed, R->bit_speed_min, R->bit_speed_max, o->theta_rel, R->theta_min, R->theta_max,
          o->drive_torque, R->torque_min, R->torque_max);
    if (g->phase == SS_PHASE_STICK) {
        double H = hold_torque(sys, o->theta_rel), tol = fmax(tol_hold(sys, o->theta_rel, fabs(g->x0)), tol_phase);
        double xlin = g->x0 - phi * (o->t - g->t0);
        int good = o->bit_speed == 0.0 && o->omega_rel == -phi &&
                   fabs(o->friction_torque - H) <= tol && o->friction_torque <= TS + tol &&
                   (held || o->friction_torque >= -TS - tol) &&
                   fabs(o->drive_torque - o->friction_torque) <= tol &&
                   fabs(o->theta_rel - xlin) <= 8.0 * EPS * (fabs(g->x0) + phi * (o->t - g->t0)) + phi * ulp(o->t);
        CHECK(good,
              "stick sample t = %.17g: bit speed %.17g, x' %.17g (phi %.17g), friction %.17g (H %.17g, T_S %.17g), "
              "drive %.17g, x %.17g (linear %.17g)",
              o->t, o->bit_speed, o->omega_rel, phi, o->friction_torque, H, TS, o->drive_torque, o->theta_rel,
              xlin);
        return ok && good;
    }
    double tau = o->t - g->t0, p1, q1;
    deriv_abs(s, g->p, g->q, &p1, &q1);
    double tolv = 64.0 * EPS * (phi + term_scale(s, p1, q1, tau));
    double sv = g->phase * o->bit_speed;
    if (sv < 0.0)
        ST.worst_sign = fmax(ST.worst_sign, -sv / tolv);
    int good = sv > -tolv && o->friction_torque == g->phase * sys->kinetic_torque &&
               o->bit_speed == o->omega_rel + phi;
    CHECK(good, "slip (%d) sample t = %.17g in [%.17g, %.17g]: bit speed %.17g (tol %.3g), friction %.17g", g->phase,
          o->t, g->t0, g->t1, o->bit_speed, tolv, o->friction_torque);
    return ok && good;
}

/* Integrates the three powers over [a, b] of phase g by composite
 * Gauss-Legendre, checking every node as a sample. Returns 0 if the panels
 * would be too many (not checked). */
static int quad_phase(const pset *ps, const ss_solver *s, const ss_segment *g, double a, double b, int held,
                      double tol_phase, works *W)
{
    memset(W, 0, sizeof *W);
    double T = b - a;
    if (!(T > 0.0))
        return 1;
    double h0, hmax;
    if (g->phase == SS_PHASE_STICK) {
        h0 = hmax = T; /* polynomial integrands: exact */
    } else if (s->regime == 2) {
        h0 = 10.0 / (s->sigma + s->w);
        hmax = 10.0 / (s->sigma - s->w);
        if (!isfinite(hmax) || hmax <= 0.0)
            hmax = INFINITY;
    } else {
        h0 = hmax = 10.0 / s->omega_n;
    }
    int panels = 0;
    double lo = a, h = fmin(h0, T);
    while (lo < b) {
        if (++panels > MAX_PANELS)
            return 0;
        double hi = (b - lo <= h * 1.000001) ? b : lo + h;
        double mid = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
        for (int i = 0; i < GL_N; i++) {
            double t = mid + half * gl_x[i];
            t = fmin(fmax(t, g->t0), b); /* a node rounded onto an end of a tiny phase */
            ss_sample o;
            ss_segment_sample(s, g, t, &o);
            check_sample(ps, s, g, &o, held, tol_phase);
            double pt, pf, pd;
            integrand(s, g, &o, &pt, &pf, &pd);
            double wi = gl_w[i] * half;
            W->table += wi * pt;
            W->fric += wi * pf;
            W->damp += wi * pd;
            W->table_abs += wi * fabs(pt);
            W->fric_abs += wi * fabs(pf);
            W->damp_abs += wi * fabs(pd);
        }
        lo = hi;
        h = fmin(2.0 * h, hmax);
    }
    return 1;
}

/* Closed forms of the three works over [t0, t0 + T] of phase g, ending in
 * state (xe, xde) (the slip's end, or a window's end). mags: magnitude of
 * the pieces (for the rounding floor). */
static void closed_works(const ss_system *sys, const ss_segment *g, double T, double xe, double xde, double *table,
                         double *fric, double *damp, double *mags)
{
    const ss_damping_model *m = sys->model;
    double K = sys->stiffness, J = sys->inertia, c = sys->damping, phi = sys->table_speed;
    int kv = m == &ss_damping_kelvin_voigt, vb = m == &ss_damping_viscous_bit;
    if (g->phase == SS_PHASE_STICK) {
        double xm = g->x0 - 0.5 * phi * T;
        *table = -K * phi * T * xm + (kv ? c * phi * phi * T : 0.0);
        *fric = 0.0;
        *damp = kv ? c * phi * phi * T : 0.0;
        mags[0] = K * phi * T * fabs(xm) + c * phi * phi * T;
        mags[1] = 0.0;
        mags[2] = c * phi * phi * T;
        return;
    }
    double y0 = g->x0 - g->offset, y1 = xe - g->offset, dx = xe - g->x0;
    double dy = y1 - y0, dyd = xde - g->xdot0;
    double Dy = 0.5 * J * (g->xdot0 * g->xdot0 - xde * xde) + 0.5 * K * (y0 * y0 - y1 * y1); /* c int y'^2 */
    double Dmag = 0.5 * J * (g->xdot0 * g->xdot0 + xde * xde) + 0.5 * K * (y0 * y0 + y1 * y1);
    double Kinty = -J * dyd - c * dy;
    *table = -phi * (K * g->offset * T + Kinty) - (kv ? c * phi * dx : 0.0);
    mags[0] = phi * (K * fabs(g->offset) * T + J * fabs(dyd) + c * fabs(dy)) + (kv ? c * phi * fabs(dx) : 0.0);
    *fric = g->phase * sys->kinetic_torque * (dx + phi * T);
    mags[1] = sys->kinetic_torque * (fabs(dx) + phi * T);
    if (kv) {
        *damp = Dy;
        mags[2] = Dmag;
    } else if (vb) {
        *damp = c * phi * phi * T + 2.0 * c * phi * dx + Dy;
        mags[2] = c * phi * phi * T + 2.0 * c * phi * fabs(dx) + Dmag;
    } else {
        *damp = Dy + c * phi * dx;
        mags[2] = Dmag + c * phi * fabs(dx);
    }
}

typedef struct cycle_acc {
    int open;
    double table, fric, damp, mag;
} cycle_acc;

/* (7) for one phase over [t0, b]. */
static void energy_phase(const pset *ps, const ss_solver *s, const ss_segment *g, int held, double tol_phase,
                         cycle_acc *cy, const char *what)
{
    const ss_system *sys = &ps->sys;
    double phi = sys->table_speed, K = sys->stiffness, J = sys->inertia;
    int endless = isinf(g->t1);
    double b = endless ? g->t0 + 20.0 / s->omega_n : g->t1;
    works W;
    if (!quad_phase(ps, s, g, g->t0, b, held, tol_phase, &W)) {
        ST.energy_skipped++;
        cy->open = 0;
        return;
    }
    ST.energy_phases++;
    ss_sample e0, e1;
    ss_segment_sample(s, g, g->t0, &e0);
    ss_segment_sample(s, g, b, &e1);
    double T = b - g->t0;
    double dKE = 0.5 * J * (e1.bit_speed - e0.bit_speed) * (e1.bit_speed + e0.bit_speed);
    double dPE = 0.5 * K * (e1.theta_rel - e0.theta_rel) * (e1.theta_rel + e0.theta_rel);
    double mKE = 0.5 * J * fabs(e1.bit_speed - e0.bit_speed) * fabs(e1.bit_speed + e0.bit_speed);
    double mPE = 0.5 * K * fabs(e1.theta_rel - e0.theta_rel) * fabs(e1.theta_rel + e0.theta_rel);
    /* rounding floor of the states themselves: x and v carry a few ulps of
     * the terms they are made of (offset, p, q) */
    double xs = fabs(e0.theta_rel) + fabs(e1.theta_rel) + (g->phase ? slip_xscale_at(s, g, T) : 0.0);
    double vs = phi + fabs(e0.bit_speed) + fabs(e1.bit_speed);
    double torques = K * xs + sys->static_torque + sys->kinetic_torque + sys->damping * phi;
    double floor_ = 64.0 * EPS * (torques * xs + J * vs * vs) + torques * phi * 4.0 * ulp(b);
    double resid = W.table - dKE - dPE - W.fric - W.damp;
    double scale = W.table_abs + W.fric_abs + W.damp_abs + mKE + mPE;
    double tol = 1e-9 * scale + floor_;
    if (1e-9 * scale < floor_)
        ST.energy_floor++;
    else
        ST.worst_energy_rel = fmax(ST.worst_energy_rel, fabs(resid) / scale);
    ST.worst_energy = fmax(ST.worst_energy, fabs(resid) / tol);
    CHECK(fabs(resid) <= tol,
          "%s: energy balance of phase %d over [%.17g, %.17g]: table %.17g = dKE %.17g + dPE %.17g + friction %.17g "
          "+ damper %.17g; residual %.3g, tol %.3g",
          what, g->phase, g->t0, b, W.table, dKE, dPE, W.fric, W.damp, resid, tol);
    /* each work against its closed form */
    double ct, cf, cd, mags[3];
    closed_works(sys, g, T, e1.theta_rel, e1.omega_rel, &ct, &cf, &cd, mags);
    const double q[3] = {W.table, W.fric, W.damp}, qa[3] = {W.table_abs, W.fric_abs, W.damp_abs};
    const double cl[3] = {ct, cf, cd};
    static const char *const name[3] = {"table work", "friction work", "damper work"};
    for (int k = 0; k < 3; k++) {
        double tk = 1e-9 * (qa[k] + mags[k]) + 64.0 * EPS * mags[k] + floor_;
        ST.worst_term = fmax(ST.worst_term, fabs(q[k] - cl[k]) / tk);
        CHECK(fabs(q[k] - cl[k]) <= tk, "%s: %s of phase %d over [%.17g, %.17g]: quadrature %.17g, closed form %.17g",
              what, name[k], g->phase, g->t0, b, q[k], cl[k]);
    }
    /* per cycle: from a breakaway (start of a forward slip after a stick,
     * or t = 0 from the paper's start) to the next */
    if (cy->open) {
        cy->table += W.table;
        cy->fric += W.fric;
        cy->damp += W.damp;
        cy->mag += scale;
    }
}

static void close_cycle(cycle_acc *cy, const char *what)
{
    if (!cy->open)
        return;
    double resid = cy->table - cy->fric - cy->damp;
    ST.energy_cycles++;
    ST.worst_cycle_rel = fmax(ST.worst_cycle_rel, fabs(resid) / cy->mag);
    CHECK(fabs(resid) <= 1e-9 * cy->mag,
          "%s: energy over a cycle: table %.17g = friction %.17g + damper %.17g (residual %.3g, scale %.3g)", what,
          cy->table, cy->fric, cy->damp, resid, cy->mag);
}

/* ---- one set ------------------------------------------------------------------ */

static void run_set(long index, const pset *ps)
{
    const ss_system *sys = &ps->sys;
    double phi = sys->table_speed, TS = sys->static_torque, TK = sys->kinetic_torque, K = sys->stiffness;
    double cphi = sys->damping * phi;
    char what[96];
    snprintf(what, sizeof what, "set %ld (%s, %s, %s start)", index, XI_NAME[ps->xi_class], sys->model->name,
             START_NAME[ps->start_kind]);
    ss_solver s;
    ss_error err;
    int st = ss_solver_init(&s, sys, &ps->start, &err);
    CHECK(st == SS_OK, "%s: init: %s", what, err.message);
    if (st)
        return;
    ST.sets[ps->xi_class][ps->model][ps->start_kind]++;
    ST.regime[s.regime]++;
    const double xb = breakaway_angle(sys);
    ss_segment prev, first_recurring;
    memset(&prev, 0, sizeof prev);
    memset(&first_recurring, 0, sizeof first_recurring);
    int have_recurring = 0, n = 0, backward = 0, broke = 0;
    cycle_acc cy = {ps->start_kind == 0, 0, 0, 0, 0};
    for (; n < MAX_PHASES; n++) {
        ss_segment g;
        st = ss_solver_step(&s, &g, &err);
        CHECK(st == SS_OK || st == SS_STEADY_SLIDING, "%s: step %d: status %d: %s", what, n, st, err.message);
        if (st < 0)
            return;
        int endless = st == SS_STEADY_SLIDING;
        ST.phases++;
        /* the phase's extremes, against which every sample is checked */
        ss_segment_range_get(&s, &g, &cur_range);
        {
            double tau = endless ? 20.0 / s.omega_n : g.t1 - g.t0, pa, qa;
            deriv_abs(&s, g.p, g.q, &pa, &qa);
            cur_tol_x = 64.0 * EPS * (fabs(g.x0) + (g.phase ? fabs(g.offset) + term_scale(&s, g.p, g.q, tau) : 0.0) +
                                      phi * tau) + 2.0 * phi * ulp(g.t0 + tau);
            cur_tol_v = g.phase ? 64.0 * EPS * (phi + term_scale(&s, pa, qa, tau)) : 0.0;
            cur_tol_torque = K * cur_tol_x + sys->damping * cur_tol_v +
                             64.0 * EPS * (fabs(cur_range.torque_min) + fabs(cur_range.torque_max));
            CHECK(isfinite(cur_range.bit_speed_min) && isfinite(cur_range.bit_speed_max) &&
                      isfinite(cur_range.theta_min) && isfinite(cur_range.theta_max) &&
                      isfinite(cur_range.torque_min) && isfinite(cur_range.torque_max) &&
                      cur_range.bit_speed_min <= cur_range.bit_speed_max &&
                      cur_range.theta_min <= cur_range.theta_max &&
                      cur_range.torque_min <= cur_range.torque_max,
                  "%s: phase %d: range not finite or empty", what, n);
        }
        /* (1) finite fields */
        CHECK(isfinite(g.t0) && isfinite(g.x0) && isfinite(g.xdot0) && isfinite(g.offset) && isfinite(g.p) &&
                  isfinite(g.q) &&
                  (endless ? (isinf(g.t1) && g.t1 > 0 && isnan(g.x1)) : (isfinite(g.t1) && isfinite(g.x1))),
              "%s: phase %d: fields t0 %g t1 %g x0 %g x0' %g x1 %g offset %g p %g q %g (status %d)", what, n, g.t0,
              g.t1, g.x0, g.xdot0, g.x1, g.offset, g.p, g.q, st);
        CHECK(g.phase == SS_PHASE_STICK || g.phase == SS_PHASE_SLIP_FORWARD || g.phase == SS_PHASE_SLIP_BACKWARD,
              "%s: phase %d kind %d", what, n, g.phase);
        CHECK(!endless || g.phase == SS_PHASE_SLIP_FORWARD, "%s: an endless phase %d that is not a forward slip",
              what, g.phase);
        /* (2), (3) events and continuity */
        int at_rest_start; /* the phase starts with the bit at rest */
        if (n == 0) {
            CHECK(g.t0 == 0.0, "%s: first phase at t0 = %.17g", what, g.t0);
            double x0 = ps->start_kind == 0 ? xb : ps->start_kind == 1 ? 0.0 : ps->start.theta_rel;
            double xd0 = (ps->start_kind == 2 && ps->start.bit_speed != 0.0) ? ps->start.bit_speed - phi : -phi;
            CHECK(g.x0 == x0 && g.xdot0 == xd0, "%s: start x0 %.17g (want %.17g), x0' %.17g (want %.17g)", what, g.x0,
                  x0, g.xdot0, xd0);
            at_rest_start = !(ps->start_kind == 2 && ps->start.bit_speed != 0.0);
        } else {
            CHECK(g.t0 == prev.t1 && g.x0 == prev.x1 && g.xdot0 == -phi,
                  "%s: phase %d: t0 %.17g vs previous t1 %.17g, x0 %.17g vs x1 %.17g, x0' %.17g", what, n, g.t0,
                  prev.t1, g.x0, prev.x1, g.xdot0);
            at_rest_start = 1;
        }
        double H0 = hold_torque(sys, g.x0);
        double xscale0 = (n > 0 && prev.phase != SS_PHASE_STICK) ? slip_xscale(&s, &prev) : fabs(xb);
        double tolH = tol_hold(sys, g.x0, xscale0);
        int held = 0;
        if (g.phase == SS_PHASE_STICK) {
            ST.sticks++;
            double dur = g.t1 - g.t0;
            CHECK(dur >= 0.0, "%s: stick of negative length %.17g", what, dur);
            CHECK(H0 <= TS + tolH, "%s: stick with H(x0) = %.17g > T_S = %.17g (tol %.3g)", what, H0, TS, tolH);
            if (H0 < -TS - tolH) {
                /* docs/model.md 5.6: only the paper reading, only when a
                 * backward slip would accelerate forwards */
                held = 1;
                ST.paper_holds++;
                CHECK(sys->model == &ss_damping_paper && -K * g.x0 + cphi + TK >= -tolH,
                      "%s: stick with H(x0) = %.17g < -T_S = %.17g, model %s, -K x + c phi + T_K = %.17g", what, H0,
                      -TS, sys->model->name, -K * g.x0 + cphi + TK);
            }
            if (dur == 0.0) {
                ST.zero_sticks++;
                ST.zero_sticks_unequal += TS != TK;
                ST.zero_sticks_xi0 += ps->xi == 0.0;
                CHECK(TS - H0 <= tolH + K * phi * ulp(g.t0),
                      "%s: zero-length stick with T_S - H(x0) = %.17g (tol %.3g)", what, TS - H0, tolH);
            }
            CHECK(g.x1 == xb, "%s: stick ends at x1 %.17g, not at the breakaway angle %.17g", what, g.x1, xb);
            double xe = g.x0 - phi * dur;
            CHECK(fabs(xe - xb) <= tolH / K + 8.0 * EPS * (fabs(g.x0) + fabs(xb)) + 2.0 * phi * ulp(g.t1),
                  "%s: stick: x0 - phi T = %.17g vs x_b %.17g", what, xe, xb);
            CHECK(n == 0 || prev.phase != SS_PHASE_STICK, "%s: two sticks in a row", what);
        } else {
            if (g.phase > 0)
                ST.slips_fwd++;
            else
                ST.slips_back++, backward++;
            CHECK(g.offset == -(g.phase * TK + sys->model->slip_offset * cphi) / K,
                  "%s: slip offset %.17g", what, g.offset);
            CHECK(endless || g.t1 > g.t0, "%s: slip (%d) of length %.17g at t0 = %.17g", what, g.phase, g.t1 - g.t0,
                  g.t0);
            if (g.phase > 0 && at_rest_start && !endless) {
                /* (8) the lemma: a forward slip from rest lasts >= pi / omega_d */
                double wt = (g.t1 - g.t0) * s.w;
                ST.fwd_from_rest++;
                ST.min_fwd_wt = fmin(ST.min_fwd_wt, wt / PI);
                CHECK(s.regime == 0 && wt >= PI * (1.0 - 1e-9),
                      "%s: forward slip from rest of %.17g s, omega_d T = %.17g < pi (regime %d)", what, g.t1 - g.t0,
                      wt, s.regime);
            }
            if (at_rest_start) {
                if (g.phase > 0)
                    CHECK(H0 >= TS - tolH, "%s: forward slip from rest with H = %.17g < T_S = %.17g", what, H0, TS);
                else
                    CHECK(H0 <= -TS + tolH && -K * g.x0 + (1.0 - sys->model->slip_offset) * cphi + TK <= tolH,
                          "%s: backward slip from rest with H = %.17g (T_S %.17g)", what, H0, TS);
            }
            if (n > 0 && prev.phase == SS_PHASE_STICK) {
                CHECK(g.phase == SS_PHASE_SLIP_FORWARD && g.x0 == xb, "%s: a stick followed by phase %d at x0 %.17g",
                      what, g.phase, g.x0);
                broke = 1;
                /* (6) every breakaway restores the same state */
                if (!have_recurring) {
                    first_recurring = g;
                    have_recurring = 1;
                } else {
                    ST.recurring_slips++;
                    CHECK(g.p == first_recurring.p && g.q == first_recurring.q && g.offset == first_recurring.offset,
                          "%s: slip after breakaway differs from the first: p %.17g/%.17g q %.17g/%.17g", what, g.p,
                          first_recurring.p, g.q, first_recurring.q);
                    if (!endless && isfinite(first_recurring.t1))
                        CHECK(fabs((g.t1 - g.t0) - (first_recurring.t1 - first_recurring.t0)) <= 2.0 * ulp(g.t1),
                              "%s: slip after breakaway lasts %.17g, the first %.17g", what, g.t1 - g.t0,
                              first_recurring.t1 - first_recurring.t0);
                }
            }
            if (n > 0) {
                /* (6) sequence (from the first event on) */
                CHECK(!(g.phase < 0 && prev.phase < 0), "%s: two backward slips in a row", what);
                CHECK(!(g.phase > 0 && prev.phase > 0), "%s: two forward slips in a row", what);
            }
        }
        if (n > 0 && g.phase == SS_PHASE_STICK && prev.phase != SS_PHASE_STICK) {
            /* stick rule at the end of the previous slip */
            CHECK(H0 <= TS + tolH && (H0 >= -TS - tolH || held), "%s: stick after a slip with H = %.17g (T_S %.17g)",
                  what, H0, TS);
        }
        /* (8) no Zeno behaviour */
        if (!endless) {
            double bound = s.regime == 0 ? 3.0 + 3.0 * g.t1 * s.w / PI * (1.0 + 1e-9) : 3.0;
            if (s.regime == 0)
                ST.worst_zeno = fmax(ST.worst_zeno, (n + 1) / bound);
            else
                ST.most_phases_overdamped = n + 1 > ST.most_phases_overdamped ? n + 1 : ST.most_phases_overdamped;
            CHECK(n + 1 <= bound, "%s: %d phases completed by t = %.17g (bound %.6g, omega_d %.6g)", what, n + 1, g.t1,
                  bound, s.w);
        }
        /* (3) states just inside the ends */
        if (g.phase != SS_PHASE_STICK) {
            double p1, q1, p2, q2; /* magnitudes of the speed's and acceleration's pieces */
            deriv_abs(&s, g.p, g.q, &p1, &q1);
            deriv_abs(&s, p1, q1, &p2, &q2);
            double tin = nextafter(g.t0, INFINITY);
            if (tin < g.t1) {
                ss_sample o;
                ss_segment_sample(&s, &g, tin, &o);
                double tau = tin - g.t0;
                double tx = 64.0 * EPS * (fabs(g.offset) + term_scale(&s, g.p, g.q, tau)) +
                            2.0 * fabs(g.xdot0) * tau;
                double tv = 64.0 * EPS * (phi + term_scale(&s, p1, q1, tau)) + 2.0 * term_scale(&s, p2, q2, tau) * tau;
                CHECK(fabs(o.theta_rel - g.x0) <= tx && fabs(o.omega_rel - g.xdot0) <= tv,
                      "%s: just after t0: x %.17g vs %.17g, x' %.17g vs %.17g", what, o.theta_rel, g.x0, o.omega_rel,
                      g.xdot0);
            }
            if (!endless) {
                double tend = nextafter(g.t1, -INFINITY);
                if (tend > g.t0) {
                    ss_sample o;
                    ss_segment_sample(&s, &g, tend, &o);
                    double tau = tend - g.t0, dtau = 4.0 * ulp(g.t1) + 8.0 * EPS * tau;
                    double tv = 64.0 * EPS * (phi + term_scale(&s, p1, q1, tau)) +
                                term_scale(&s, p2, q2, tau) * dtau;
                    double tx = 64.0 * EPS * (fabs(g.offset) + term_scale(&s, g.p, g.q, tau)) +
                                (phi + fabs(o.omega_rel)) * dtau;
                    ST.worst_vend = fmax(ST.worst_vend, fabs(o.bit_speed) / tv);
                    CHECK(fabs(o.bit_speed) <= tv && fabs(o.theta_rel - g.x1) <= tx,
                          "%s: phase %d just before t1 = %.17g: bit speed %.17g (tol %.3g), x %.17g vs x1 %.17g", what,
                          g.phase, g.t1, o.bit_speed, tv, o.theta_rel, g.x1);
                }
            }
        }
        /* (5) the bit speed at its analytic extrema: a dip through zero
         * between samples cannot hide there */
        if (g.phase != SS_PHASE_STICK) {
            double ext[9], tmax = endless ? 20.0 / s.omega_n : g.t1 - g.t0;
            int ne = speed_extrema(&s, &g, tmax, ext, 9);
            double vlo = fmin(g.xdot0 + phi, endless ? phi : 0.0), vhi = fmax(g.xdot0 + phi, endless ? phi : 0.0);
            for (int k = 0; k < ne && k < 8; k++) {
                double t = g.t0 + ext[k];
                if (t > g.t0 && t < g.t1) {
                    ss_sample o;
                    ss_segment_sample(&s, &g, t, &o);
                    check_sample(ps, &s, &g, &o, held, tolH);
                    vlo = fmin(vlo, o.bit_speed);
                    vhi = fmax(vhi, o.bit_speed);
                    ST.extrema++;
                }
            }
            if (!endless && ne <= 8) {
                /* every extremum of the phase was sampled: the range is attained */
                ST.ranges++;
                CHECK(fabs(cur_range.bit_speed_min - vlo) <= cur_tol_v &&
                          fabs(cur_range.bit_speed_max - vhi) <= cur_tol_v,
                      "%s: phase %d: bit speed range [%.17g, %.17g], at the ends and extrema [%.17g, %.17g]", what,
                      g.phase, cur_range.bit_speed_min, cur_range.bit_speed_max, vlo, vhi);
            }
        }
        /* (4), (5), (7) */
        int is_breakaway = g.phase == SS_PHASE_SLIP_FORWARD && n > 0 && prev.phase == SS_PHASE_STICK;
        if (is_breakaway) {
            close_cycle(&cy, what);
            cy.open = 1;
            cy.table = cy.fric = cy.damp = cy.mag = 0.0;
        }
        /* the quadrature nodes are samples too; add some close to the ends */
        energy_phase(ps, &s, &g, held, tolH, &cy, what);
        static const double FR[] = {1e-12, 1e-9, 1e-6, 1e-3, 0.5, 1.0 - 1e-3, 1.0 - 1e-6, 1.0 - 1e-9, 1.0 - 1e-12};
        double T = endless ? 20.0 / s.omega_n : g.t1 - g.t0;
        for (size_t k = 0; k < sizeof FR / sizeof FR[0]; k++) {
            double t = g.t0 + FR[k] * T;
            if (t > g.t0 && t < g.t1) {
                ss_sample o;
                ss_segment_sample(&s, &g, t, &o);
                check_sample(ps, &s, &g, &o, held, tolH);
            }
        }
        prev = g;
        if (endless) {
            ss_segment again;
            int st2 = ss_solver_step(&s, &again, &err);
            CHECK(st2 == SS_STEADY_SLIDING && again.t0 == g.t0 && isinf(again.t1),
                  "%s: step after steady sliding: status %d", what, st2);
            break;
        }
    }
    if (n == MAX_PHASES) {
        ST.capped++;
        ST.cycle_sets[ps->xi_class]++;
        /* 40 phases without steady sliding: a stick-slip limit cycle (or,
         * for xi = 0 with T_K = 0, slips to and fro for ever) */
        CHECK(broke || backward, "%s: %d phases without a breakaway or a backward slip", what, n);
    } else {
        ST.steady++;
        ST.steady_phases[n + 1]++;
    }
}

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

int main(void)
{
    double t_start = now();
    gl_init();
    /* The rule integrates x^38 exactly: check the nodes. */
    {
        double sum = 0.0, wsum = 0.0;
        for (int i = 0; i < GL_N; i++) {
            sum += gl_w[i] * pow(gl_x[i], 38);
            wsum += gl_w[i];
        }
        CHECK_REL(sum, 2.0 / 39.0, 1e-13, "Gauss-Legendre: integral of x^38");
        CHECK_REL(wsum, 2.0, 1e-14, "Gauss-Legendre: weights");
    }
    ST.min_fwd_wt = INFINITY;
    rng r;
    rng_seed(&r, 0x5717c51105ULL);
    const int valgrind = UNDER_VALGRIND() != 0;
    const long n_sets = valgrind ? N_SETS_VALGRIND : N_SETS;
    for (long i = 0; i < n_sets; i++) {
        pset ps;
        draw_set(&r, &ps);
        run_set(i, &ps);
    }
    double elapsed = now() - t_start;
    printf("test_properties: %ld parameter sets%s, %ld phases, %ld samples checked (%ld at extrema of the bit "
           "speed), %.2f s\n",
           n_sets, valgrind ? " (fewer under valgrind)" : "", ST.phases, ST.samples, ST.extrema, elapsed);
    printf("  ss_segment_range_get: every sample inside the phase's range; bit speed range attained in %ld slips\n",
           ST.ranges);
    printf("  sets per regime (paper / rest / state start):\n");
    for (int c = 0; c < XI_CLASSES; c++)
        for (int m = 0; m < 3; m++)
            printf("    %-11s %-13s %6ld %6ld %6ld\n", XI_NAME[c], MODELS[m]->name, ST.sets[c][m][0], ST.sets[c][m][1],
                   ST.sets[c][m][2]);
    printf("  solver regime: underdamped %ld, critical %ld, overdamped %ld\n", ST.regime[0], ST.regime[1],
           ST.regime[2]);
    printf("  outcome: %ld sets reach %d phases (stick-slip limit cycle), %ld end in steady sliding, after", ST.capped,
           MAX_PHASES, ST.steady);
    long b1 = 0, b2 = 0;
    for (int k = 5; k <= MAX_PHASES; k++)
        *(k < 10 ? &b1 : &b2) += ST.steady_phases[k];
    printf(" 1 / 2 / 3 / 4 / 5-9 / 10-%d phases: %ld / %ld / %ld / %ld / %ld / %ld\n", MAX_PHASES,
           ST.steady_phases[1], ST.steady_phases[2], ST.steady_phases[3], ST.steady_phases[4], b1, b2);
    printf("  stick-slip limit cycles per class:");
    for (int c = 0; c < XI_CLASSES; c++)
        printf(" %s: %ld%s", XI_NAME[c], ST.cycle_sets[c], c + 1 < XI_CLASSES ? "," : "\n");
    printf("  events: completed phases by t at most %.3f of the bound 3 + 3 t omega_d / pi (xi < 1); at most %ld "
           "before the endless slip (xi >= 1, bound 3)\n",
           ST.worst_zeno, ST.most_phases_overdamped);
    printf("  forward slips from rest that end: %ld, shortest omega_d T = %.6f pi (lemma: >= pi)\n", ST.fwd_from_rest,
           ST.min_fwd_wt);
    printf("  phases: %ld sticks (%ld of zero length, %ld paper-reading holds below -T_S), %ld forward slips, %ld "
           "backward slips; %ld breakaway slips checked bit-identical to the first\n",
           ST.sticks, ST.zero_sticks, ST.paper_holds, ST.slips_fwd, ST.slips_back, ST.recurring_slips);
    printf("  zero-length sticks: %ld with T_S > T_K, %ld with xi = 0\n", ST.zero_sticks_unequal, ST.zero_sticks_xi0);
    printf("  energy: %ld phases and %ld cycles balanced by quadrature (%ld at the rounding floor, %ld skipped: too "
           "long)\n",
           ST.energy_phases, ST.energy_cycles, ST.energy_floor, ST.energy_skipped);
    printf("  energy residual / sum of |terms|: at most %.3g per phase above the rounding floor, %.3g per cycle (no "
           "floor)\n",
           ST.worst_energy_rel, ST.worst_cycle_rel);
    printf("  worst |residual|/tolerance: energy %.3g, work terms %.3g, end bit speed %.3g, slip sign %.3g\n",
           ST.worst_energy, ST.worst_term, ST.worst_vend, ST.worst_sign);
    CHECK(valgrind || n_sets >= 100000, "at least 100000 sets");
    return check_report("test_properties");
}
