/*
 * The dimensionless stick-slip boundary and the boundaries in single keys.
 * gamma*(xi) (src/pendulum/boundary.c) must reproduce the paper's critical
 * difference (Sect. 4: 0.236) and the consistent models' 0.27336
 * (MODEL.md); the boundary in drive.rpm and bit.wob must match the closed
 * forms that follow from gamma = (T_S - T_K - a - b)/(phi sqrt(KJ)) =
 * gamma*(xi), which this file derives independently of the scan.
 */
#include <string.h>

#include "check.h"
#include "stickslip.h"

static ss_config *paper_config(const char *model)
{
    ss_config *cfg = ss_config_create();
    ss_error err;
    CHECK(ss_config_load_paper(cfg, &err) == 0, "paper: %s", err.message);
    if (model)
        CHECK(ss_config_set(cfg, "damping.model", model, &err) == 0, "model: %s", err.message);
    return cfg;
}

static void test_universal_curve(void)
{
    ss_error err;
    double g0, g1;
    CHECK(ss_boundary_gamma_star(0.0, &g0, &err) == 0 && g0 == 0.0, "gamma*(0) = 0 (undamped: any difference sticks)");
    CHECK(ss_boundary_gamma_star(1.0, &g1, &err) == 0 && isinf(g1), "gamma*(1) = inf");
    CHECK(ss_boundary_gamma_star(-0.1, &g1, &err) == SS_ERR_INPUT, "negative xi rejected");
    double prev = 0.0;
    for (int i = 1; i < 99; i++) {
        double g;
        ss_boundary_gamma_star(i / 100.0, &g, &err);
        CHECK(g > prev, "gamma* increases: xi %.2f gives %g after %g", i / 100.0, g, prev);
        prev = g;
    }
}

static void test_paper_values(void)
{
    /* Sect. 4 / MODEL.md: 0.23618 (paper reading), 0.27336 (consistent). */
    static const char *const models[3] = {"paper", "viscous-bit", "kelvin-voigt"};
    static const double want[3] = {0.23618, 0.27336, 0.27336};
    for (int m = 0; m < 3; m++) {
        ss_config *cfg = paper_config(models[m]);
        ss_params p;
        ss_error err;
        CHECK(ss_config_resolve(cfg, &p, &err) == 0, "resolve: %s", err.message);
        ss_system sys = ss_params_system(&p, 0);
        double g;
        CHECK(ss_boundary_gamma_star(p.damping_ratio, &g, &err) == 0, "gamma*: %s", err.message);
        const ss_damping_model *dm = ss_system_model(&sys);
        double shift = (dm->hold_offset + dm->slip_offset) * p.damping * p.table_speed;
        double dt = g * p.table_speed * sqrt(p.stiffness * p.inertia) + shift;
        CHECK_CLOSE(dt / (p.wob * p.effective_radius), want[m], 5e-6, models[m]);
        double direct;
        ss_critical_torque_difference(&sys, &direct, &err);
        CHECK_REL(dt, direct, 1e-12, "gamma* route = direct critical");
        /* gamma of the mu_S = 0.85 case is above gamma*: it sticks. */
        CHECK(ss_system_gamma(&sys) > g, "mu_S 0.85 above the boundary");
        ss_config_free(&cfg);
    }
}

static void check_one_boundary(const char *key, double want, int above, double rel)
{
    ss_config *cfg = paper_config(NULL);
    double v0;
    CHECK(ss_config_number(cfg, key, &v0), "%s has a value", key);
    ss_param_scan scan = {v0 / 1000.0, v0 * 1000.0, 601, 1, 0, NULL, NULL};
    ss_param_boundary b[8];
    int n = 0, at_lo = -1;
    ss_error err;
    CHECK(ss_param_boundaries(cfg, key, &scan, b, 8, &n, &at_lo, &err) == 0, "%s: %s", key, err.message);
    CHECK(n == 1, "%s: one boundary, got %d", key, n);
    if (n >= 1) {
        CHECK_REL(b[0].value, want, rel, key);
        CHECK(b[0].stick_slip_above == above, "%s: side", key);
        /* The predicate flips across it. */
        int s_lo, s_hi;
        ss_config_set_number(cfg, key, b[0].value * (1.0 - 1e-10), &err);
        ss_config_sticks(cfg, 0, &s_lo, &err);
        ss_config_set_number(cfg, key, b[0].value * (1.0 + 1e-10), &err);
        ss_config_sticks(cfg, 0, &s_hi, &err);
        CHECK(s_lo == !above && s_hi == above, "%s: predicate flips across the boundary", key);
    }
    ss_config_free(&cfg);
}

static void test_key_boundaries(void)
{
    ss_config *cfg = paper_config(NULL);
    ss_params p;
    ss_error err;
    ss_config_resolve(cfg, &p, &err);
    ss_config_free(&cfg);
    double g;
    ss_boundary_gamma_star(p.damping_ratio, &g, &err);
    double root_kj = sqrt(p.stiffness * p.inertia), arm = p.wob * p.effective_radius;
    double dt = p.static_torque[0] - p.kinetic_torque; /* case 1, mu_S = 0.85 */
    /* Paper reading (a + b = 0): gamma = dT / (phi sqrt(KJ)), xi fixed. */
    double phi_star = dt / (g * root_kj);
    check_one_boundary("drive.rpm", phi_star * 60.0 / (2.0 * 3.14159265358979323846), 0, 1e-10);
    /* W_B: dT = (mu_S - mu_K) W Rbar. */
    double w_star = g * p.table_speed * root_kj / ((0.85 - 0.5) * p.effective_radius);
    check_one_boundary("bit.wob", w_star, 1, 1e-10);
    /* mu_S = mu_K + gamma* phi sqrt(KJ) / (W Rbar): Sect. 4's 0.236 + 0.5. */
    check_one_boundary("friction.mu_s", 0.5 + g * p.table_speed * root_kj / arm, 1, 1e-10);
}

int main(void)
{
    test_universal_curve();
    test_paper_values();
    test_key_boundaries();
    return check_report("test_boundary");
}
