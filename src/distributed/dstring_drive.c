/*
 * The top drive of the distributed string over one step (dstring_impl.h,
 * docs/control.md): an imposed speed (constant, measured or slewed: the
 * profile's value at each node time, the angle its exact integral), a
 * constant motor torque, or a PI with a constant or scheduled set point and
 * an optional motor torque limit. Between events the drive's inertia and
 * integral are a linear system x' = A x + g(s) whose input g is linear over
 * each piece of the step (the wave from below and the set point are), so a
 * piece is exact in closed form through e^{Ad} and phi_1..3(Ad): by the
 * series of the 2 x 2 matrix when ||Ad|| <= 1/2, else through the
 * exponential of the 8 x 8 block matrix [[Ad, I, 0, 0], [0, 0, I, 0],
 * [0, 0, 0, I], [0, 0, 0, 0]] (Taylor after scaling, then squaring), whose
 * first block row is (E, P1, P2, P3). A step is cut at the set point's
 * knots (its slope changes there) and at the limit's events, each the first
 * root inside the piece of a function F(u) = c.x + e.x' + p0 + p1 u: the
 * PI's output reaching +-limit, or, at the limit, its own drift
 * ki (set point - w0) - kp (w0' - set point') turning inwards (the lumped
 * string's rule, cv_pi_drift). F'' = (c + A^T e).e^{Au} x''(0) has at most
 * one zero on a piece shorter than pi over A's oscillation rate, so the
 * piece splits where F'' and then F' change sign into stretches where F is
 * monotone, and the root is bracketed and found by Newton's method inside
 * the shrinking bracket (bisection when a step leaves it).
 */
#include <float.h>
#include <math.h>
#include <string.h>

#include "distributed/dstring_impl.h"

/* Switches of the limit in one step beyond which the step is refused. */
#define DRIVE_MAX_EVENTS 16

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

/* E = e^{Ad}, Pk = phi_k(Ad), k = 1, 2, 3. */
static void phi_maps(const double *A, double d, ss_phi_set *out)
{
    double X[2][2] = {{A[0] * d, A[1] * d}, {A[2] * d, A[3] * d}};
    double norm = fmax(fabs(X[0][0]) + fabs(X[1][0]), fabs(X[0][1]) + fabs(X[1][1]));
    if (norm <= 0.5) {
        /* sum_j X^j / (j + k)!: the coefficients 1/(j + k)! by recurrence */
        double S[4][2][2] = {{{0}}}, Pw[2][2] = {{1.0, 0.0}, {0.0, 1.0}}, c[4] = {1.0, 1.0, 0.5, 1.0 / 6.0};
        double pnorm = 1.0; /* ||X^j|| / j! */
        for (int j = 0; j < 40; j++) {
            for (int k = 0; k < 4; k++)
                for (int a = 0; a < 2; a++)
                    for (int b = 0; b < 2; b++)
                        S[k][a][b] += c[k] * Pw[a][b];
            if (pnorm < 1e-18)
                break;
            double Q[2][2];
            for (int a = 0; a < 2; a++)
                for (int b = 0; b < 2; b++)
                    Q[a][b] = Pw[a][0] * X[0][b] + Pw[a][1] * X[1][b];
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
    double B[64] = {0}, R[64];
    for (int i = 0; i < 2; i++) {
        for (int j = 0; j < 2; j++)
            B[i * 8 + j] = X[i][j];
        for (int blk = 0; blk < 3; blk++)
            B[(2 * blk + i) * 8 + 2 * (blk + 1) + i] = 1.0;
    }
    small_expm(8, B, R);
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++) {
            out->E[i][j] = R[i * 8 + j];
            out->P1[i][j] = R[i * 8 + 2 + j];
            out->P2[i][j] = R[i * 8 + 4 + j];
            out->P3[i][j] = R[i * 8 + 6 + j];
        }
}

/* The imaginary part of the eigenvalues of A (0 when they are real). */
static double oscillation(const double *A)
{
    double tr = A[0] + A[3], det = A[0] * A[3] - A[1] * A[2];
    double q = 4.0 * det - tr * tr;
    return q > 0.0 ? 0.5 * sqrt(q) : 0.0;
}

void ss_dstring_drive_map(const ss_dstring *s, ss_drive_map *m)
{
    memset(m, 0, sizeof *m);
    const ss_drive *d = &s->drive;
    double J = s->drive_inertia, R = s->impedance[0] + s->drive_damping;
    int pi = d->mode == SS_DRIVE_PI;
    m->mode = d->mode;
    m->h = s->step;
    m->inertia = J;
    m->resistance = R;
    m->damping = s->drive_damping;
    m->kp = pi ? d->kp : 0.0;
    m->ki = pi ? d->ki : 0.0;
    m->set_point = d->mode == SS_DRIVE_TORQUE ? 0.0 : d->speed;
    m->u_torque = d->mode == SS_DRIVE_TORQUE ? d->torque : 0.0;
    m->limit = pi ? d->torque_limit : 0.0;
    m->profile = d->mode == SS_DRIVE_TORQUE ? NULL : d->profile;
    if (d->mode == SS_DRIVE_SPEED)
        return;
    /* free: J w' = kp (set - w) + ki z + torque - b - R w, z' = set - w (PI) */
    m->A[0][0] = -(m->kp + R) / J;
    m->A[0][1] = m->ki / J;
    m->A[1][0] = pi ? -1.0 : 0.0;
    /* at the limit: J w' = +-limit - b - R w; z is kept at the value that
     * holds the PI's output at the limit (its ODE here is a placeholder) */
    m->A_sat[0][0] = -R / J;
    m->A_sat[1][0] = -1.0;
    phi_maps(&m->A[0][0], m->h, &m->full);
    phi_maps(&m->A_sat[0][0], m->h, &m->full_sat);
    m->osc = oscillation(&m->A[0][0]);
}

double ss_dstring_set_point(const ss_drive_map *m, double t, double *slope)
{
    if (slope)
        *slope = 0.0;
    return m->profile ? ss_speed_profile_at(m->profile, t, slope) : m->set_point;
}

/* The profile's piece at cursor k: its value at t >= t[k] (the formula of
 * ss_speed_profile_at) and slope. */
static double piece_value(const ss_speed_profile *p, size_t k, double t, double *slope)
{
    if (k + 1 >= p->n) {
        *slope = 0.0;
        return p->speed[k];
    }
    double s = (p->speed[k + 1] - p->speed[k]) / (p->t[k + 1] - p->t[k]);
    *slope = s;
    return t <= p->t[k] ? p->speed[k] : p->speed[k] + s * (t - p->t[k]);
}

/* Moves the cursor past every knot at or before t (SPEED: adding each
 * piece's exact area to the angle). */
static void cursor_to(const ss_speed_profile *p, ss_drive_state *x, double t)
{
    while (x->knot + 1 < p->n && p->t[x->knot + 1] <= t) {
        size_t k = x->knot;
        x->knot_angle += 0.5 * (p->speed[k] + p->speed[k + 1]) * (p->t[k + 1] - p->t[k]);
        x->knot++;
    }
}

double ss_dstring_imposed_speed(const ss_drive_map *m, ss_drive_state *x, double t, double *angle)
{
    const ss_speed_profile *p = m->profile;
    if (!p) {
        *angle = m->set_point * t;
        return m->set_point;
    }
    cursor_to(p, x, t);
    double slope, dt = t - p->t[x->knot], w = piece_value(p, x->knot, t, &slope);
    *angle = x->knot_angle + (x->knot + 1 < p->n ? 0.5 * (p->speed[x->knot] + w) : w) * dt;
    return w;
}

/* ---- one piece of a step: x' = A x + g0 + g1 u/d on [0, d] ---- */

typedef struct piece {
    double A[2][2];
    double x0[2], g0[2], g1[2], d;
    ss_phi_set at_end; /* the maps at d */
} piece;

/* The state at u and its first three derivatives (the maps P at u). */
static void piece_state(const piece *S, const ss_phi_set *P, double u, double x[4][2])
{
    double r = u / S->d;
    for (int i = 0; i < 2; i++)
        x[0][i] = P->E[i][0] * S->x0[0] + P->E[i][1] * S->x0[1] +
                  u * (P->P1[i][0] * S->g0[0] + P->P1[i][1] * S->g0[1]) +
                  u * r * (P->P2[i][0] * S->g1[0] + P->P2[i][1] * S->g1[1]);
    for (int i = 0; i < 2; i++)
        x[1][i] = S->A[i][0] * x[0][0] + S->A[i][1] * x[0][1] + S->g0[i] + S->g1[i] * r;
    for (int i = 0; i < 2; i++)
        x[2][i] = S->A[i][0] * x[1][0] + S->A[i][1] * x[1][1] + S->g1[i] / S->d;
    for (int i = 0; i < 2; i++)
        x[3][i] = S->A[i][0] * x[2][0] + S->A[i][1] * x[2][1];
}

/* The maps at u: I at 0, the stored ones at d, else computed. */
static const ss_phi_set *maps_at(const piece *S, double u, ss_phi_set *room)
{
    if (u == S->d)
        return &S->at_end;
    if (u == 0.0) {
        static const ss_phi_set zero = {{{1.0, 0.0}, {0.0, 1.0}}, {{1.0, 0.0}, {0.0, 1.0}},
                                        {{0.5, 0.0}, {0.0, 0.5}}, {{1.0 / 6.0, 0.0}, {0.0, 1.0 / 6.0}}};
        return &zero;
    }
    phi_maps(&S->A[0][0], u, room);
    return room;
}

/* An event function F(u) = c.x + e.x' + p0 + p1 u. */
typedef struct event_fn {
    double c[2], e[2], p0, p1;
} event_fn;

/* F and its first three derivatives at u: f[0..3]. */
static void event_at(const piece *S, const event_fn *f, double u, double out[4])
{
    ss_phi_set room;
    double x[4][2];
    piece_state(S, maps_at(S, u, &room), u, x);
    for (int k = 0; k < 3; k++)
        out[k] = f->c[0] * x[k][0] + f->c[1] * x[k][1] + f->e[0] * x[k + 1][0] + f->e[1] * x[k + 1][1];
    /* x'''' = A x''' */
    double x4[2] = {S->A[0][0] * x[3][0] + S->A[0][1] * x[3][1], S->A[1][0] * x[3][0] + S->A[1][1] * x[3][1]};
    out[3] = f->c[0] * x[3][0] + f->c[1] * x[3][1] + f->e[0] * x4[0] + f->e[1] * x4[1];
    out[0] += f->p0 + f->p1 * u;
    out[1] += f->p1;
}

/* The size of F's terms at the piece's start: its rounding is about
 * DBL_EPSILON times this. */
static double event_size(const piece *S, const event_fn *f)
{
    double dx[2];
    for (int i = 0; i < 2; i++)
        dx[i] = S->A[i][0] * S->x0[0] + S->A[i][1] * S->x0[1] + S->g0[i];
    return fabs(f->c[0] * S->x0[0]) + fabs(f->c[1] * S->x0[1]) + fabs(f->e[0] * dx[0]) + fabs(f->e[1] * dx[1]) +
           fabs(f->p0);
}

/* Where derivative k of F (0: F itself) changes sign in (lo, hi], its sign
 * at lo being sign_lo and at hi the other: the first point past the change
 * (the bracket's far end, to 4 ulps of d), Newton inside the bracket. */
static double sign_change(const piece *S, const event_fn *f, int k, double lo, double hi, double sign_lo)
{
    double u = 0.5 * (lo + hi);
    for (int it = 0; it < 200; it++) {
        double v[4];
        event_at(S, f, u, v);
        if (sign_lo * v[k] > 0.0 || (k == 0 && v[0] <= 0.0 && sign_lo < 0.0))
            lo = u;
        else
            hi = u;
        if (hi - lo <= 4.0 * DBL_EPSILON * S->d)
            break;
        double next = v[k + 1] != 0.0 ? u - v[k] / v[k + 1] : 0.5 * (lo + hi);
        if (!(next > lo && next < hi))
            next = 0.5 * (lo + hi);
        u = next;
    }
    return hi;
}

/* The first u in (a, b] where F > 0, F having one sign of F'' on [a, b]
 * (so F' is monotone there); F(a) <= 0. va, vb: F and derivatives at the
 * ends. -1 if none. */
static double crossing_convex(const piece *S, const event_fn *f, double a, double b, const double va[4],
                              const double vb[4])
{
    if (vb[0] > 0.0)
        return sign_change(S, f, 0, a, b, -1.0); /* {F > 0} is one interval holding b */
    if (!(va[1] > 0.0 && vb[1] < 0.0))
        return -1.0; /* monotone, or a minimum inside: below zero throughout */
    /* a maximum inside: the tangents at the ends bound it */
    double um = (vb[0] - va[0] + va[1] * a - vb[1] * b) / (va[1] - vb[1]);
    if (!(va[0] + va[1] * (um - a) > 0.0))
        return -1.0;
    double c = sign_change(S, f, 1, a, b, 1.0), vc[4];
    event_at(S, f, c, vc);
    if (!(vc[0] > 0.0))
        return -1.0;
    return sign_change(S, f, 0, a, c, -1.0);
}

/* The first u in (0, d] where F > 0, given F(0) <= 0 (v0: F and its
 * derivatives at 0, vd at d), or -1. */
static double first_crossing(const piece *S, const event_fn *f, double osc, const double v0[4], const double vd[4])
{
    /* pieces on which F'' has at most one zero: shorter than pi / osc */
    int n = osc * S->d > 3.0 ? (int)ceil(osc * S->d / 3.0) : 1;
    double a = 0.0, va[4];
    memcpy(va, v0, sizeof va);
    for (int i = 1; i <= n; i++) {
        double b = i == n ? S->d : S->d * (double)i / (double)n, vb[4];
        if (i == n)
            memcpy(vb, vd, sizeof vb);
        else
            event_at(S, f, b, vb);
        double r;
        if (va[2] * vb[2] < 0.0) {
            double c = sign_change(S, f, 2, a, b, va[2] > 0.0 ? 1.0 : -1.0), vc[4];
            event_at(S, f, c, vc);
            if (vc[0] > 0.0)
                return sign_change(S, f, 0, a, c, -1.0) ;
            if ((r = crossing_convex(S, f, a, c, va, vc)) >= 0.0 || (r = crossing_convex(S, f, c, b, vc, vb)) >= 0.0)
                return r;
        } else if ((r = crossing_convex(S, f, a, b, va, vb)) >= 0.0) {
            return r;
        }
        a = b;
        memcpy(va, vb, sizeof va);
    }
    return -1.0;
}

/* The events' functions at the set point (value w_s, slope ws) of the piece:
 * free, F = sigma (kp (set - w) + ki z) - limit (the output beyond it); at
 * the limit with ki > 0, F = -sigma (ki (set - w) - kp (w' - set')) (the
 * PI's own drift turned inwards); at the limit of a P drive,
 * F = limit - sigma kp (set - w). */
static event_fn event_of(const ss_drive_map *m, int free_side, int sat, double ws, double slope)
{
    event_fn f;
    memset(&f, 0, sizeof f);
    double L = m->limit;
    if (!sat) {
        double g = (double)free_side;
        f.c[0] = -g * m->kp;
        f.c[1] = g * m->ki;
        f.p0 = g * m->kp * ws - L;
        f.p1 = g * m->kp * slope;
    } else if (m->ki > 0.0) {
        double g = (double)sat;
        f.c[0] = g * m->ki;
        f.e[0] = g * m->kp;
        f.p0 = -g * (m->ki * ws + m->kp * slope);
        f.p1 = -g * m->ki * slope;
    } else {
        double g = (double)sat;
        f.c[0] = g * m->kp;
        f.p0 = L - g * m->kp * ws;
        f.p1 = -g * m->kp * slope;
    }
    return f;
}

static double motor_at(const ss_drive_map *m, int sat, double w, double z, double set)
{
    if (sat)
        return (double)sat * m->limit;
    return m->kp * (set - w) + m->ki * z + m->u_torque;
}

double ss_dstring_drive_motor(const ss_drive_map *m, const ss_drive_state *x, double t)
{
    return motor_at(m, x->sat, x->w, x->z, m->mode == SS_DRIVE_PI ? ss_dstring_set_point(m, t, NULL) : 0.0);
}

void ss_dstring_drive_start(const ss_drive_map *m, ss_drive_state *x)
{
    memset(x, 0, sizeof *x);
    if (m->mode != SS_DRIVE_PI || !(m->limit > 0.0))
        return;
    /* from rest: the output kp set(0); on the limit (to a tie), at it if the
     * PI's own drift pushes outwards (the motor at the limit, b = 0) */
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
    memset(out, 0, sizeof *out);
    const double h = m->h, J = m->inertia, b_slope = (b1 - b0) / h;
    const ss_speed_profile *p = m->mode == SS_DRIVE_PI ? m->profile : NULL;
    const int pi = m->mode == SS_DRIVE_PI, limited = pi && m->limit > 0.0;
    double s = 0.0, set = m->set_point, slope = 0.0;
    if (p) {
        cursor_to(p, x, t0);
        set = piece_value(p, x->knot, t0, &slope);
    }
    double motor = motor_at(m, x->sat, x->w, x->z, set);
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
        S.d = d;
        S.x0[0] = x->w;
        S.x0[1] = x->z;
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
        double used = d; /* how far the piece goes: to an event, or to its end */
        int next_sat = x->sat;
        if (d > 0.0) {
            if (s == 0.0 && d == h)
                S.at_end = x->sat ? m->full_sat : m->full;
            else
                phi_maps(&S.A[0][0], d, &S.at_end);
            if (limited) {
                double best = INFINITY;
                for (int side = 1; side >= -1; side -= 2) {
                    if (x->sat && side != x->sat)
                        continue;
                    event_fn f = event_of(m, x->sat ? 0 : side, x->sat, set, slope);
                    double v0[4], vd[4];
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
                    double r = first_crossing(&S, &f, x->sat ? 0.0 : m->osc, v0, vd);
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
        double w_end = x->w, z_end = x->z, angle = 0.0;
        if (used > 0.0) {
            ss_phi_set room;
            const ss_phi_set *P = maps_at(&S, used, &room);
            double st[4][2];
            piece_state(&S, P, used, st);
            double r = used / d;
            angle = used * (P->P1[0][0] * S.x0[0] + P->P1[0][1] * S.x0[1] +
                            used * (P->P2[0][0] * S.g0[0] + P->P2[0][1] * S.g0[1]) +
                            used * r * (P->P3[0][0] * S.g1[0] + P->P3[0][1] * S.g1[1]));
            w_end = st[0][0];
            z_end = st[0][1];
        }
        double set_end = set + slope * used;
        if (x->sat && m->ki > 0.0) /* the integral holds the output at the limit */
            z_end = ((double)x->sat * m->limit - m->kp * (set_end - w_end)) / m->ki;
        double motor_end = motor_at(m, x->sat, w_end, z_end, set_end);
        out->angle += angle;
        /* the motor's work: at the limit exactly (a constant torque), else the trapezoid */
        out->work += x->sat ? (double)x->sat * m->limit * angle : 0.5 * used * (motor * x->w + motor_end * w_end);
        out->damper += 0.5 * used * m->damping * (x->w * x->w + w_end * w_end);
        x->w = w_end;
        x->z = z_end;
        if (used < d || (next_sat != x->sat)) {
            if (++out->events > DRIVE_MAX_EVENTS)
                return SS_ERR_NUMERIC;
            x->sat = next_sat;
            s = used < d ? s + used : end;
            set = set_end;
            motor = motor_at(m, x->sat, x->w, x->z, set);
            if (used < d)
                continue;
        } else {
            s = end;
            set = set_end;
            motor = motor_end;
        }
        if (at_knot && s >= end) {
            x->knot++;
            set = piece_value(p, x->knot, p->t[x->knot], &slope);
            motor = motor_at(m, x->sat, x->w, x->z, set);
        }
    }
    out->motor = motor;
    return SS_OK;
}
