/*
 * ss_cycle_analyse against the public solver calls, bit for bit. The cycle
 * takes each slip's first extrema of the bit speed and of x from the search
 * for the slip's end (src/pendulum/solver_note.h), some of them computed
 * ahead of need so that independent libm calls overlap; ss_solver_step and
 * ss_segment_range_get find them on their own. Both must give the same
 * bits: here the cycle is rebuilt from the public calls, accumulated as
 * ss_cycle_analyse does, and every field compared exactly (NaN with NaN),
 * over the paper's case on a mu_S x rpm grid under each damping model and
 * over random systems of every damping regime, torque ratio and model.
 */
#include <math.h>
#include <string.h>

#include "check.h"
#include "stickslip.h"
#include "test_random.h"

/* fmax and fmin as ss_cycle_analyse uses them (the other operand when one
 * is NaN). */
static double max_of(double x, double y)
{
    return (x > y || isnan(y)) ? x : y;
}

static double min_of(double x, double y)
{
    return (x < y || isnan(y)) ? x : y;
}

/* The cycle from the paper's start through ss_solver_step and
 * ss_segment_range_get; the status ss_cycle_analyse would return. */
static int public_cycle(const ss_system *sys, ss_cycle *cy)
{
    ss_solver s;
    ss_error err;
    ss_start start = {SS_START_PAPER, 0.0, 0.0};
    int st = ss_solver_init(&s, sys, &start, &err);
    if (st)
        return st;
    cy->stick_slip = 0;
    cy->slip_time = cy->stick_time = 0.0;
    cy->peak_bit_speed = -INFINITY;
    cy->theta_min = cy->torque_min = INFINITY;
    cy->theta_max = cy->torque_max = -INFINITY;
    cy->steady_twist = NAN;
    cy->backward_slips = 0;
    cy->phases = 0;
    for (long k = 0; k < 10000; k++) {
        ss_segment seg;
        ss_segment_range r;
        st = ss_solver_step(&s, &seg, &err);
        if (st < 0)
            return st;
        ss_segment_range_get(&s, &seg, &r);
        cy->peak_bit_speed = max_of(cy->peak_bit_speed, r.bit_speed_max);
        cy->theta_min = min_of(cy->theta_min, r.theta_min);
        cy->theta_max = max_of(cy->theta_max, r.theta_max);
        cy->torque_min = min_of(cy->torque_min, r.torque_min);
        cy->torque_max = max_of(cy->torque_max, r.torque_max);
        cy->phases++;
        if (seg.phase == SS_PHASE_SLIP_BACKWARD)
            cy->backward_slips++;
        if (st == SS_STEADY_SLIDING) {
            cy->slip_time = cy->stick_time = cy->period = NAN;
            cy->steady_twist = seg.offset;
            return SS_OK;
        }
        if (seg.phase == SS_PHASE_STICK)
            cy->stick_time += seg.t1 - seg.t0;
        else
            cy->slip_time += seg.t1 - seg.t0;
        if (s.breakaways == 1) {
            cy->stick_slip = 1;
            cy->period = seg.t1;
            return SS_OK;
        }
    }
    return SS_ERR_EVENT_LIMIT;
}

static int same(double a, double b)
{
    return (isnan(a) && isnan(b)) || (a == b && signbit(a) == signbit(b));
}

static long compared;

static void compare(const ss_system *sys, const char *what)
{
    ss_cycle a, b;
    ss_error err;
    memset(&a, 0, sizeof a);
    memset(&b, 0, sizeof b);
    int sa = ss_cycle_analyse(sys, 0, &a, &err), sb = public_cycle(sys, &b);
    CHECK(sa == sb, "%s: status %d vs %d", what, sa, sb);
    if (sa != SS_OK || sb != SS_OK)
        return;
    compared++;
    CHECK(a.stick_slip == b.stick_slip && a.backward_slips == b.backward_slips && a.phases == b.phases,
          "%s: stick-slip %d/%d, backward slips %d/%d, phases %d/%d", what, a.stick_slip, b.stick_slip,
          a.backward_slips, b.backward_slips, a.phases, b.phases);
    const double fa[] = {a.slip_time, a.stick_time, a.period, a.peak_bit_speed, a.theta_min,
                         a.theta_max, a.torque_min, a.torque_max, a.steady_twist};
    const double fb[] = {b.slip_time, b.stick_time, b.period, b.peak_bit_speed, b.theta_min,
                         b.theta_max, b.torque_min, b.torque_max, b.steady_twist};
    static const char *const names[] = {"slip_time", "stick_time", "period", "peak_bit_speed", "theta_min",
                                        "theta_max", "torque_min", "torque_max", "steady_twist"};
    for (size_t k = 0; k < sizeof fa / sizeof fa[0]; k++)
        CHECK(same(fa[k], fb[k]), "%s: %s %a vs %a from the public calls", what, names[k], fa[k], fb[k]);
}

static void paper_grid(void)
{
    ss_error err;
    ss_config *cfg = ss_config_create();
    CHECK(cfg && ss_config_load_paper(cfg, &err) == 0, "paper case");
    for (size_t m = 0; m < ss_damping_model_count(); m++)
        for (int j = 0; j < 40; j++)
            for (int i = 0; i < 40; i++) {
                ss_params p;
                char what[96];
                int st = ss_config_set_number(cfg, "friction.mu_s", 0.5 + 0.5 * i / 39.0, &err) ||
                         ss_config_set_number(cfg, "drive.rpm", 20.0 + 180.0 * j / 39.0, &err) ||
                         ss_config_resolve(cfg, &p, &err);
                CHECK(st == 0, "grid cell: %s", err.message);
                if (st)
                    continue;
                ss_system sys = ss_params_system(&p, 0);
                sys.model = ss_damping_model_at(m);
                snprintf(what, sizeof what, "paper grid %s mu_s #%d rpm #%d", sys.model->name, i, j);
                compare(&sys, what);
            }
    ss_config_free(&cfg);
}

static void random_systems(long n)
{
    rng r = {0x9e3779b97f4a7c15u};
    size_t models = ss_damping_model_count();
    for (long k = 0; k < n; k++) {
        ss_system sys;
        char what[64];
        sys.inertia = logu(&r, 10.0, 1000.0);
        sys.stiffness = logu(&r, 30.0, 3000.0);
        double wn = sqrt(sys.stiffness / sys.inertia), u = u01(&r), xi;
        /* every regime, with the undamped and the critical case exactly */
        if (u < 0.05)
            xi = 0.0;
        else if (u < 0.1)
            xi = 1.0;
        else if (u < 0.7)
            xi = logu(&r, 1e-4, 0.99);
        else
            xi = logu(&r, 1.0, 5.0);
        sys.damping = 2.0 * sys.inertia * wn * xi;
        sys.table_speed = logu(&r, 0.2, 40.0);
        sys.static_torque = logu(&r, 500.0, 50000.0);
        double t = u01(&r);
        sys.kinetic_torque = t < 0.05 ? sys.static_torque : t < 0.1 ? 0.0 : sys.static_torque * u01(&r);
        sys.model = ss_damping_model_at((size_t)(u01(&r) * (double)models) % models);
        snprintf(what, sizeof what, "random system %ld", k);
        compare(&sys, what);
    }
}

int main(void)
{
    paper_grid();
    random_systems(50000);
    CHECK(compared > 50000, "compared %ld cycles", compared);
    return check_report("test_cycle_paths");
}
