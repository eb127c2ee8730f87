/*
 * The top drive of the distributed string over one step (dstring_impl.h,
 * docs/control.md): an imposed speed (constant, measured or slewed: the
 * profile's value at each node time, the angle its exact integral), a
 * constant motor torque, a PI, or ZTorque (the PI on a reference that gives
 * way to the sensed torque b + R w0 through two filters), its set point
 * constant or scheduled, its motor torque limited or not. Between events
 * the drive (speed, integral, filters) is a linear system x' = A x + g(s)
 * whose input g is linear over each piece of the step (the wave from below
 * and the set point are), so a piece is exact in closed form through
 * e^{Ad} and phi_1..3(Ad): by their series when ||Ad|| <= 1/2, else
 * through the exponential of the block matrix [[Ad, I, 0, 0], [0, 0, I, 0],
 * [0, 0, 0, I], [0, 0, 0, 0]] (8 x 8, or 16 x 16 with the filters; Taylor
 * after scaling, then squaring), whose first block row is (E, P1, P2, P3).
 * A step is cut at the set point's knots (its slope changes there) and at
 * the limit's events, each the first root inside the piece of a function
 * F(u) = c.x + e.x' + p0 + p1 u: the PI's output reaching +-limit, or, at
 * the limit, its own drift ki (ref - w0) - kp (w0' - ref') turning inwards
 * (the lumped string's rule, cv_pi_drift). The first root cannot be stepped
 * over: F''' = (c + A^T e).e^{A(u-a)} x'''(a), so on [a, a + D]
 * |F'''| <= K = |S (c + A^T e)|_inf |S^-1 x'''(a)|_1 e^{|S^-1 A S|_1 D}
 * (S any positive diagonal: the one that balances A) and F stays below
 * the cubic F(a) + F'(a) s + F''(a) s^2/2 + K s^3/6. A stretch where that
 * cubic stays negative holds no root; one where F' provably stays positive
 * and F ends above zero holds exactly one (Newton's method inside the
 * shrinking bracket, bisection when a step leaves it); any other stretch is
 * halved, the earlier half searched first.
 */
#include <float.h>
#include <math.h>
#include <string.h>

#include "distributed/dstring_impl.h"

#define DIM SS_DRIVE_DIM

/* Switches of the limit in one step beyond which the step is refused. */
#define DRIVE_MAX_EVENTS 16

static const double two_pi = 6.283185307179586;

/* e^B for an n x n matrix (n <= 16), row-major: Taylor to degree 18 on
 * B / 2^k with ||B / 2^k||_1 <= 1/2 (truncation below 1e-22), then k
 * squarings. */
static void small_expm(int n, const double *B, double *E)
{
    double norm = 0.0;
    for (int j = 0; j < n; j++) {
        double col = 0.0;
        for (int i = 0; i < n; i++)
            col += fabs(B[i * n + j]);
        norm = fmax(norm, col);
    }
    int k = 0;
    double scale = 1.0;
    while (norm * scale > 0.5) {
        scale *= 0.5;
        k++;
    }
    double A[256], T[256], R[256];
    for (int i = 0; i < n * n; i++) {
        A[i] = B[i] * scale;
        R[i] = (i % (n + 1) == 0) ? 1.0 : 0.0;
    }
    /* R = I + A (I + A/2 (I + A/3 (...))) by Horner */
    for (int d = 18; d >= 1; d--) {
        for (int i = 0; i < n; i++)
            for (int j = 0; j < n; j++) {
                double acc = 0.0;
                for (int l = 0; l < n; l++)
                    acc += A[i * n + l] * R[l * n + j];
                T[i * n + j] = acc / d + (i == j ? 1.0 : 0.0);
            }
        memcpy(R, T, (size_t)(n * n) * sizeof *R);
    }
    for (int s = 0; s < k; s++) {
        for (int i = 0; i < n; i++)
            for (int j = 0; j < n; j++) {
                double acc = 0.0;
                for (int l = 0; l < n; l++)
                    acc += R[i * n + l] * R[l * n + j];
                T[i * n + j] = acc;
            }
        memcpy(R, T, (size_t)(n * n) * sizeof *R);
    }
    memcpy(E, R, (size_t)(n * n) * sizeof *E);
}

/* The 1-norm (largest column sum) of the leading dim x dim block of A. */
static double norm1(int dim, const double *A)
{
    double norm = 0.0;
    for (int j = 0; j < dim; j++) {
        double col = 0.0;
        for (int i = 0; i < dim; i++)
            col += fabs(A[i * DIM + j]);
        norm = fmax(norm, col);
    }
    return norm;
}

/* A diagonal scaling S with S^-1 A S balanced (each state's off-diagonal
 * row and column sums made equal, Osborne's iteration: the state's units
 * differ by orders of magnitude, rad/s beside N m), and |S^-1 A S|_1. */
static double balanced_norm(int dim, const double *A, double *scale)
{
    for (int i = 0; i < dim; i++)
        scale[i] = 1.0;
    for (int sweep = 0; sweep < 20; sweep++) {
        int moved = 0;
        for (int i = 0; i < dim; i++) {
            double r = 0.0, c = 0.0;
            for (int j = 0; j < dim; j++)
                if (j != i) {
                    r += fabs(A[i * DIM + j]) * scale[j] / scale[i];
                    c += fabs(A[j * DIM + i]) * scale[i] / scale[j];
                }
            if (r > 0.0 && c > 0.0) {
                double f = sqrt(r / c);
                if (f < 0.9 || f > 1.1)
                    moved = 1;
                scale[i] *= f;
            }
        }
        if (!moved)
            break;
    }
    double B[DIM * DIM] = {0};
    for (int i = 0; i < dim; i++)
        for (int j = 0; j < dim; j++)
            B[i * DIM + j] = A[i * DIM + j] * scale[j] / scale[i];
    return norm1(dim, B);
}

/* E = e^{Ad}, Pk = phi_k(Ad), k = 1, 2, 3, of the leading dim x dim block
 * (the rest zero). */
static void phi_maps(int dim, const double *A, double d, ss_phi_set *out)
{
    memset(out, 0, sizeof *out);
    double X[DIM][DIM] = {{0}};
    for (int i = 0; i < dim; i++)
        for (int j = 0; j < dim; j++)
            X[i][j] = A[i * DIM + j] * d;
    double norm = norm1(dim, &X[0][0]);
    if (norm <= 0.5) {
        /* sum_j X^j / (j + k)!: the coefficients 1/(j + k)! by recurrence */
        double S[4][DIM][DIM] = {{{0}}}, Pw[DIM][DIM] = {{0}}, c[4] = {1.0, 1.0, 0.5, 1.0 / 6.0};
        for (int i = 0; i < dim; i++)
            Pw[i][i] = 1.0;
        double pnorm = 1.0; /* ||X^j|| / j! */
        for (int j = 0; j < 40; j++) {
            for (int k = 0; k < 4; k++)
                for (int a = 0; a < dim; a++)
                    for (int b = 0; b < dim; b++)
                        S[k][a][b] += c[k] * Pw[a][b];
            if (pnorm < 1e-18)
                break;
            double Q[DIM][DIM] = {{0}};
            for (int a = 0; a < dim; a++)
                for (int b = 0; b < dim; b++)
                    for (int l = 0; l < dim; l++)
                        Q[a][b] += Pw[a][l] * X[l][b];
            memcpy(Pw, Q, sizeof Pw);
            for (int k = 0; k < 4; k++)
                c[k] /= (double)(j + 1 + k);
            pnorm *= norm / (double)(j + 1);
        }
        memcpy(out->E, S[0], sizeof out->E);
        memcpy(out->P1, S[1], sizeof out->P1);
        memcpy(out->P2, S[2], sizeof out->P2);
        memcpy(out->P3, S[3], sizeof out->P3);
        return;
    }
    const int n = 4 * dim;
    double B[256] = {0}, R[256];
    for (int i = 0; i < dim; i++) {
        for (int j = 0; j < dim; j++)
            B[i * n + j] = X[i][j];
        for (int blk = 0; blk < 3; blk++)
            B[(dim * blk + i) * n + dim * (blk + 1) + i] = 1.0;
    }
    small_expm(n, B, R);
    for (int i = 0; i < dim; i++)
        for (int j = 0; j < dim; j++) {
            out->E[i][j] = R[i * n + j];
            out->P1[i][j] = R[i * n + dim + j];
            out->P2[i][j] = R[i * n + 2 * dim + j];
            out->P3[i][j] = R[i * n + 3 * dim + j];
        }
}

void ss_dstring_drive_map(const ss_dstring *s, ss_drive_map *m)
{
    memset(m, 0, sizeof *m);
    const ss_drive *d = &s->drive;
    double J = s->drive_inertia, R = s->impedance[0] + s->drive_damping;
    int pi = ss_drive_is_pi(d);
    m->mode = d->mode;
    m->dim = ss_drive_has_filters(d) && d->mode != SS_DRIVE_SPEED ? 4 : 2;
    m->h = s->step;
    m->inertia = J;
    m->resistance = R;
    m->damping = s->drive_damping;
    m->kp = pi ? d->kp : 0.0;
    m->ki = pi ? d->ki : 0.0;
    m->set_point = d->mode == SS_DRIVE_TORQUE ? 0.0 : d->speed;
    m->u_torque = d->mode == SS_DRIVE_TORQUE ? d->torque : 0.0;
    m->limit = ss_drive_limited(d) ? d->torque_limit : 0.0;
    m->power = ss_drive_limited(d) ? d->power_limit : 0.0;
    /* a power limit (the motor's torque P / |w0| at it), a speed drive's
     * limit: src/distributed/dstring_drive_limit.c */
    m->nonlinear = m->power > 0.0 || (d->mode == SS_DRIVE_SPEED && m->limit > 0.0);
    m->profile = d->mode == SS_DRIVE_TORQUE ? NULL : d->profile;
    if (d->mode == SS_DRIVE_SPEED)
        return;
    if (m->dim == 4) {
        m->gain = d->mode == SS_DRIVE_ZTORQUE ? d->ztorque.gain / d->ztorque.impedance : 0.0;
        m->w_low = two_pi / d->ztorque.lowpass;
        m->w_high = two_pi / d->ztorque.highpass;
    }
    /* free: J w' = kp (ref - w) + ki z + torque - b - R w, z' = ref - w (PI),
     * ref = set - gain (x_l - x_h) */
    const double g = m->gain;
    m->A[0][0] = -(m->kp + R) / J;
    m->A[0][1] = m->ki / J;
    m->A[1][0] = pi ? -1.0 : 0.0;
    /* at the limit: J w' = +-limit - b - R w; z is kept at the value that
     * holds the PI's output at the limit (its ODE here is a placeholder) */
    m->A_sat[0][0] = -R / J;
    m->A_sat[1][0] = -1.0;
    if (m->dim == 4) {
        m->A[0][2] = -m->kp * g / J;
        m->A[0][3] = m->kp * g / J;
        m->A[1][2] = pi ? -g : 0.0;
        m->A[1][3] = pi ? g : 0.0;
        /* the filters, free or at the limit: x_l' = w_l (b + R w - x_l), x_h' = w_h (x_l - x_h) */
        double (*const both[2])[DIM] = {m->A, m->A_sat};
        for (int k = 0; k < 2; k++) {
            both[k][2][0] = m->w_low * R;
            both[k][2][2] = -m->w_low;
            both[k][3][2] = m->w_high;
            both[k][3][3] = -m->w_high;
        }
    }
    phi_maps(m->dim, &m->A[0][0], m->h, &m->full);
    phi_maps(m->dim, &m->A_sat[0][0], m->h, &m->full_sat);
}

void ss_dstring_drive_map_span(const ss_drive_map *m, double d, ss_drive_map *out)
{
    *out = *m;
    out->h = d;
    phi_maps(m->dim, &m->A[0][0], d, &out->full);
    phi_maps(m->dim, &m->A_sat[0][0], d, &out->full_sat);
}

double ss_dstring_imposed_speed(const ss_drive_map *m, ss_drive_state *x, double t, double *angle)
{
    const ss_speed_profile *p = m->profile;
    if (!p) {
        *angle = m->set_point * t;
        return m->set_point;
    }
    ss_dstring_profile_cursor(p, x, t);
    double slope, dt = t - p->t[x->knot], w = ss_dstring_profile_piece(p, x->knot, t, &slope);
    *angle = x->knot_angle + (x->knot + 1 < p->n ? 0.5 * (p->speed[x->knot] + w) : w) * dt;
    return w;
}

/* ---- one piece of a step: x' = A x + g0 + g1 u/d on [0, d] ---- */

typedef struct piece {
    int dim;
    double A[DIM][DIM];
    double x0[DIM], g0[DIM], g1[DIM], d;
    double scale[DIM]; /* a diagonal S that balances A (Osborne's iteration) */
    double norm;       /* |S^-1 A S|_1 */
    ss_phi_set at_end; /* the maps at d */
} piece;

/* The state at u and its first three derivatives (the maps P at u). */
static void piece_state(const piece *S, const ss_phi_set *P, double u, double x[4][DIM])
{
    const int n = S->dim;
    double r = u / S->d;
    memset(x, 0, 4 * sizeof x[0]);
    for (int i = 0; i < n; i++) {
        double acc = 0.0;
        for (int j = 0; j < n; j++)
            acc += P->E[i][j] * S->x0[j] + u * P->P1[i][j] * S->g0[j] + u * r * P->P2[i][j] * S->g1[j];
        x[0][i] = acc;
    }
    for (int k = 1; k < 4; k++)
        for (int i = 0; i < n; i++) {
            double acc = 0.0;
            for (int j = 0; j < n; j++)
                acc += S->A[i][j] * x[k - 1][j];
            x[k][i] = acc + (k == 1 ? S->g0[i] + S->g1[i] * r : k == 2 ? S->g1[i] / S->d : 0.0);
        }
}

/* The maps at u: I at 0, the stored ones at d, else computed. */
static const ss_phi_set *maps_at(const piece *S, double u, ss_phi_set *room)
{
    if (u == S->d)
        return &S->at_end;
    if (u == 0.0) {
        memset(room, 0, sizeof *room);
        for (int i = 0; i < S->dim; i++) {
            room->E[i][i] = room->P1[i][i] = 1.0;
            room->P2[i][i] = 0.5;
            room->P3[i][i] = 1.0 / 6.0;
        }
        return room;
    }
    phi_maps(S->dim, &S->A[0][0], u, room);
    return room;
}

/* An event function F(u) = c.x + e.x' + p0 + p1 u. */
typedef struct event_fn {
    double c[DIM], e[DIM], p0, p1;
} event_fn;

/* F and its first three derivatives at u: f[0..3]; f[4] =
 * |S (c + A^T e)|_inf |S^-1 x'''(u)|_1, the bound on |F'''| from u on
 * before its growth e^{|S^-1 A S|_1 s} (F''' = v.S e^{S^-1 A S s} S^-1 x'''). */
static void event_at(const piece *S, const event_fn *f, double u, double out[5])
{
    const int n = S->dim;
    ss_phi_set room;
    double x[4][DIM];
    piece_state(S, maps_at(S, u, &room), u, x);
    double x4[DIM] = {0}, v_inf = 0.0, x3_1 = 0.0; /* x'''' = A x''' */
    for (int i = 0; i < n; i++) {
        double v = f->c[i];
        for (int j = 0; j < n; j++) {
            x4[i] += S->A[i][j] * x[3][j];
            v += S->A[j][i] * f->e[j];
        }
        v_inf = fmax(v_inf, fabs(v) * S->scale[i]);
        x3_1 += fabs(x[3][i]) / S->scale[i];
    }
    for (int k = 0; k < 4; k++) {
        double acc = 0.0;
        for (int i = 0; i < n; i++)
            acc += f->c[i] * x[k][i] + f->e[i] * (k < 3 ? x[k + 1][i] : x4[i]);
        out[k] = acc;
    }
    out[0] += f->p0 + f->p1 * u;
    out[1] += f->p1;
    out[4] = v_inf * x3_1;
}

/* The size of F's terms at the piece's start: its rounding is about
 * DBL_EPSILON times this. */
static double event_size(const piece *S, const event_fn *f)
{
    double size = fabs(f->p0);
    for (int i = 0; i < S->dim; i++) {
        double dx = S->g0[i];
        for (int j = 0; j < S->dim; j++)
            dx += S->A[i][j] * S->x0[j];
        size += fabs(f->c[i] * S->x0[i]) + fabs(f->e[i] * dx);
    }
    return size;
}

/* Where F changes sign in (lo, hi], F(lo) <= 0 < F(hi) and F increasing
 * between: the first point past the change (to 4 ulps of d), Newton inside
 * the bracket. */
static double sign_change(const piece *S, const event_fn *f, double lo, double hi)
{
    double u = 0.5 * (lo + hi);
    for (int it = 0; it < 200; it++) {
        double v[5];
        event_at(S, f, u, v);
        if (v[0] <= 0.0)
            lo = u;
        else
            hi = u;
        if (hi - lo <= 4.0 * DBL_EPSILON * S->d)
            break;
        double next = v[1] != 0.0 ? u - v[0] / v[1] : 0.5 * (lo + hi);
        if (!(next > lo && next < hi))
            next = 0.5 * (lo + hi);
        u = next;
    }
    return hi;
}

/* 1 when q(s) = f0 + f1 s + f2 s^2/2 + K s^3/6 < 0 for every s in (0, D]
 * (f0 <= 0; at s -> 0 the first non-zero coefficient decides). */
static int cubic_negative(double f0, double f1, double f2, double K, double D)
{
    if (!(f0 < 0.0 || (f0 == 0.0 && (f1 < 0.0 || (f1 == 0.0 && f2 < 0.0)))))
        return 0;
    double q_end = f0 + D * (f1 + D * (0.5 * f2 + D * K / 6.0));
    if (!(q_end < 0.0))
        return 0;
    /* q' = f1 + f2 s + K s^2 / 2: its roots inside (0, D) */
    double roots[2];
    int nr = 0;
    if (K > 0.0) {
        double disc = f2 * f2 - 2.0 * K * f1;
        if (disc >= 0.0) {
            double sq = sqrt(disc);
            roots[nr++] = (-f2 - sq) / K;
            roots[nr++] = (-f2 + sq) / K;
        }
    } else if (f2 != 0.0) {
        roots[nr++] = -f1 / f2;
    }
    for (int i = 0; i < nr; i++) {
        double s = roots[i];
        if (s > 0.0 && s < D && !(f0 + s * (f1 + s * (0.5 * f2 + s * K / 6.0)) < 0.0))
            return 0;
    }
    return 1;
}

/* The first u in (a, b] where F > 0, F(a) <= 0 (va, vb: event_at at the
 * ends), or -1: the search of the header comment. */
static double first_crossing(const piece *S, const event_fn *f, double a, double b, const double va[5],
                             const double vb[5], int depth)
{
    double D = b - a, K = va[4] * exp(S->norm * D);
    if (cubic_negative(va[0], va[1], va[2], K, D))
        return -1.0;
    /* F' >= F'(a) + F''(a) s - K s^2/2 > 0 on [0, D]: one root, if F(b) > 0 */
    if (va[1] > 0.0 && va[1] + D * (va[2] - 0.5 * K * D) > 0.0)
        return vb[0] > 0.0 ? sign_change(S, f, a, b) : -1.0;
    if (depth > 60 || D <= 4.0 * DBL_EPSILON * S->d)
        return vb[0] > 0.0 ? b : -1.0; /* a graze to rounding */
    double m = 0.5 * (a + b), vm[5];
    event_at(S, f, m, vm);
    double r = first_crossing(S, f, a, m, va, vm, depth + 1);
    if (r >= 0.0)
        return r;
    if (vm[0] > 0.0)
        return m;
    return first_crossing(S, f, m, b, vm, vb, depth + 1);
}

/* The events' functions at the set point (value w_s, slope ws) of the
 * piece, ref = set - gain (x_l - x_h): free, F = sigma (kp (ref - w) + ki z)
 * - limit (the output beyond it); at the limit with ki > 0,
 * F = -sigma (ki (ref - w) - kp (w' - ref')) (the PI's own drift turned
 * inwards); at the limit of a P drive, F = limit - sigma kp (ref - w). */
static event_fn event_of(const ss_drive_map *m, int free_side, int sat, double ws, double slope)
{
    event_fn f;
    memset(&f, 0, sizeof f);
    double L = m->limit, g = m->gain;
    if (!sat) {
        double s = (double)free_side;
        f.c[0] = -s * m->kp;
        f.c[1] = s * m->ki;
        f.c[2] = -s * m->kp * g;
        f.c[3] = s * m->kp * g;
        f.p0 = s * m->kp * ws - L;
        f.p1 = s * m->kp * slope;
    } else if (m->ki > 0.0) {
        double s = (double)sat;
        f.c[0] = s * m->ki;
        f.c[2] = s * m->ki * g;
        f.c[3] = -s * m->ki * g;
        f.e[0] = s * m->kp;
        f.e[2] = s * m->kp * g;
        f.e[3] = -s * m->kp * g;
        f.p0 = -s * (m->ki * ws + m->kp * slope);
        f.p1 = -s * m->ki * slope;
    } else {
        double s = (double)sat;
        f.c[0] = s * m->kp;
        f.c[2] = s * m->kp * g;
        f.c[3] = -s * m->kp * g;
        f.p0 = L - s * m->kp * ws;
        f.p1 = -s * m->kp * slope;
    }
    return f;
}

/* The PI's reference at set point `set` and filter states (x_l, x_h). */
static double reference(const ss_drive_map *m, double set, double xl, double xh)
{
    return set - m->gain * (xl - xh);
}

static double motor_at(const ss_drive_map *m, int sat, const double x[DIM], double set)
{
    if (sat)
        return (double)sat * m->limit;
    return m->kp * (reference(m, set, x[2], x[3]) - x[0]) + m->ki * x[1] + m->u_torque;
}

double ss_dstring_drive_motor(const ss_drive_map *m, const ss_drive_state *x, double t)
{
    if (m->nonlinear)
        return ss_dstring_drive_limit_motor(m, x, t, 0.0);
    double v[DIM] = {x->w, x->z, x->xl, x->xh};
    int pi = m->mode == SS_DRIVE_PI || m->mode == SS_DRIVE_ZTORQUE;
    return motor_at(m, x->sat, v, pi ? ss_dstring_set_point(m, t, NULL) : 0.0);
}

void ss_dstring_drive_start(const ss_drive_map *m, ss_drive_state *x)
{
    memset(x, 0, sizeof *x);
    if (m->mode == SS_DRIVE_SPEED) {
        if (m->nonlinear)
            ss_dstring_drive_limit_start(m, x);
        return;
    }
    if (!(m->mode == SS_DRIVE_PI || m->mode == SS_DRIVE_ZTORQUE) || !(m->limit > 0.0))
        return;
    /* from rest (the filters at 0): the output kp set(0); on the limit (to a
     * tie), at it if the PI's own drift pushes outwards (the motor at the
     * limit, b = 0) */
    double slope, set = ss_dstring_set_point(m, 0.0, &slope), u = m->kp * set, L = m->limit, tie = 1e-12 * L;
    for (int side = 1; side >= -1 && !x->sat; side -= 2) {
        if (side * u > L + tie) {
            x->sat = side;
        } else if (side * u >= L - tie) {
            double dw = side * L / m->inertia;
            x->sat = side * (m->ki * set - m->kp * (dw - slope)) > 0.0 ? side : 0;
        }
    }
    if (x->sat && m->ki > 0.0)
        x->z = (x->sat * L - m->kp * set) / m->ki;
}

int ss_dstring_drive_advance(const ss_drive_map *m, ss_drive_state *x, double t0, double b0, double b1,
                             ss_drive_out *out)
{
    if (m->nonlinear)
        return ss_dstring_drive_limit_advance(m, x, t0, b0, b1, out);
    memset(out, 0, sizeof *out);
    const double h = m->h, J = m->inertia, b_slope = (b1 - b0) / h;
    const int pi = m->mode == SS_DRIVE_PI || m->mode == SS_DRIVE_ZTORQUE, limited = pi && m->limit > 0.0;
    const int dim = m->dim;
    const ss_speed_profile *p = pi ? m->profile : NULL;
    double s = 0.0, set = m->set_point, slope = 0.0;
    if (p) {
        ss_dstring_profile_cursor(p, x, t0);
        set = ss_dstring_profile_piece(p, x->knot, t0, &slope);
    }
    double xv[DIM] = {x->w, x->z, x->xl, x->xh};
    double motor = motor_at(m, x->sat, xv, set);
    while (s < h) {
        /* the piece's end: the next knot inside the step, or the step's end */
        double end = h;
        int at_knot = 0;
        if (p && x->knot + 1 < p->n) {
            double k = p->t[x->knot + 1] - t0;
            if (k < h) {
                end = k > s ? k : s; /* a knot within rounding of the last: a piece of length 0 */
                at_knot = 1;
            }
        }
        double d = end - s, ba = b0 + b_slope * s;
        piece S;
        memset(&S, 0, sizeof S);
        S.dim = dim;
        S.d = d;
        memcpy(S.x0, xv, sizeof S.x0);
        if (x->sat) {
            memcpy(S.A, m->A_sat, sizeof S.A);
            S.g0[0] = ((double)x->sat * m->limit - ba) / J;
        } else {
            memcpy(S.A, m->A, sizeof S.A);
            S.g0[0] = (m->kp * set + m->u_torque - ba) / J;
        }
        S.g0[1] = pi ? set : 0.0;
        S.g1[0] = d * ((x->sat ? 0.0 : m->kp * slope) - b_slope) / J;
        S.g1[1] = pi ? d * slope : 0.0;
        if (dim == 4) { /* the sensed torque b + R w drives the low-pass */
            S.g0[2] = m->w_low * ba;
            S.g1[2] = m->w_low * d * b_slope;
        }
        S.norm = balanced_norm(dim, &S.A[0][0], S.scale);
        double used = d; /* how far the piece goes: to an event, or to its end */
        int next_sat = x->sat;
        if (d > 0.0) {
            if (s == 0.0 && d == h)
                S.at_end = x->sat ? m->full_sat : m->full;
            else
                phi_maps(dim, &S.A[0][0], d, &S.at_end);
            if (limited) {
                double best = INFINITY;
                for (int side = 1; side >= -1; side -= 2) {
                    if (x->sat && side != x->sat)
                        continue;
                    event_fn f = event_of(m, x->sat ? 0 : side, x->sat, set, slope);
                    double v0[5], vd[5];
                    event_at(&S, &f, 0.0, v0);
                    /* the drift already turned inwards (b jumped, a knot), beyond rounding: a
                     * P drive's test is the output's own, which the entry just crossed */
                    if (x->sat && v0[0] > 1e-12 * event_size(&S, &f)) {
                        best = 0.0;
                        next_sat = 0;
                        break;
                    }
                    /* a start beyond the threshold by rounding: the threshold moves with it */
                    f.p0 -= fmax(v0[0], 0.0);
                    v0[0] = fmin(v0[0], 0.0);
                    event_at(&S, &f, d, vd);
                    double r = first_crossing(&S, &f, 0.0, d, v0, vd, 0);
                    if (r >= 0.0 && r < best) {
                        best = r;
                        next_sat = x->sat ? 0 : side;
                    }
                }
                if (best <= d)
                    used = best;
            }
        }
        /* advance to used */
        double x_end[DIM], angle = 0.0;
        memcpy(x_end, xv, sizeof x_end);
        if (used > 0.0) {
            ss_phi_set room;
            const ss_phi_set *P = maps_at(&S, used, &room);
            double st[4][DIM];
            piece_state(&S, P, used, st);
            double r = used / d, acc = 0.0;
            for (int j = 0; j < dim; j++)
                acc += P->P1[0][j] * S.x0[j] + used * P->P2[0][j] * S.g0[j] + used * r * P->P3[0][j] * S.g1[j];
            angle = used * acc;
            memcpy(x_end, st[0], sizeof x_end);
        }
        double set_end = set + slope * used;
        if (x->sat && m->ki > 0.0) /* the integral holds the output at the limit */
            x_end[1] = ((double)x->sat * m->limit - m->kp * (reference(m, set_end, x_end[2], x_end[3]) - x_end[0])) /
                       m->ki;
        double motor_end = motor_at(m, x->sat, x_end, set_end);
        out->angle += angle;
        /* the motor's work: at the limit exactly (a constant torque), else the trapezoid */
        out->work += x->sat ? (double)x->sat * m->limit * angle : 0.5 * used * (motor * xv[0] + motor_end * x_end[0]);
        out->damper += 0.5 * used * m->damping * (xv[0] * xv[0] + x_end[0] * x_end[0]);
        memcpy(xv, x_end, sizeof xv);
        if (used < d || (next_sat != x->sat)) {
            if (++out->events > DRIVE_MAX_EVENTS)
                return SS_ERR_NUMERIC;
            x->sat = next_sat;
            s = used < d ? s + used : end;
            set = set_end;
            motor = motor_at(m, x->sat, xv, set);
            if (used < d)
                continue;
        } else {
            s = end;
            set = set_end;
            motor = motor_end;
        }
        if (at_knot && s >= end) {
            x->knot++;
            set = ss_dstring_profile_piece(p, x->knot, p->t[x->knot], &slope);
            motor = motor_at(m, x->sat, xv, set);
        }
    }
    x->w = xv[0];
    x->z = xv[1];
    x->xl = xv[2];
    x->xh = xv[3];
    out->motor = motor;
    return SS_OK;
}
