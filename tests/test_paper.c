/*
 * The seed paper's published numbers (Tang et al., Arab J Sci Eng 2015),
 * reproduced from its own inputs (Sect. 3.1) through the config path:
 * equivalent parameters (Sect. 3.1), the slip closed form (Eqs. 19-28),
 * Table 1 and the critical difference (Sect. 4). Tolerances are the
 * paper's printed rounding unless stated.
 */
#include <string.h>

#include "check.h"
#include "stickslip.h"

static ss_params paper_params(const char *model)
{
    ss_params p;
    ss_error err;
    ss_config *cfg = ss_config_create();
    CHECK(ss_config_load_paper(cfg, &err) == 0, "load paper: %s", err.message);
    if (model)
        CHECK(ss_config_set(cfg, "damping.model", model, &err) == 0, "model: %s", err.message);
    CHECK(ss_config_resolve(cfg, &p, &err) == 0, "resolve: %s", err.message);
    ss_config_free(&cfg);
    CHECK(cfg == NULL, "ss_config_free nulls the pointer");
    return p;
}

static void test_equivalent_parameters(void)
{
    ss_params p = paper_params(NULL);
    /* Sect. 3.1: K_D = 335.6 N m/rad, J = 124.7 kg m^2, omega_n = 1.64 rad/s. */
    CHECK_CLOSE(p.stiffness, 335.6, 0.05, "K_D (Sect. 3.1)");
    CHECK_CLOSE(p.inertia, 124.7, 0.05, "J (Sect. 3.1)");
    CHECK_CLOSE(p.natural_frequency, 1.64, 0.005, "omega_n (Sect. 3.1)");
    CHECK_CLOSE(p.damping_ratio, 0.1, 1e-15, "xi");
    CHECK_CLOSE(p.effective_radius, 0.072, 1e-15, "Rbar = 2/3 R_B (Eq. 7)");
    CHECK_CLOSE(p.table_speed, 100.0 * 2.0 * 3.14159265358979323846 / 60.0, 1e-14, "phi");
    CHECK(p.n_cases == 5, "five cases, got %zu", p.n_cases);
    /* Eqs. 19-28 print -17.16 rad for the offset -T_K/K. */
    ss_system sys = ss_params_system(&p, 0);
    CHECK_CLOSE(ss_system_slip_equilibrium(&sys, +1), -17.16, 0.005, "offset of Eqs. 19-28");
}

static void test_slip_closed_form(void)
{
    ss_params p = paper_params(NULL);
    /* Eqs. 19-28: theta_Br = -A e^{-0.164 t} sin(1.63 t + psi) - 17.16 and
     * theta_Br' = -A omega_n e^{...}[0.995 cos - 0.1 sin]. The paper rounds
     * its constants (K_D, J, omega_n) before computing A, and truncates
     * psi to two decimals: A agrees to 0.025 rad, psi to 0.01 rad. */
    static const double amplitude[5] = {14.21, 12.73, 11.23, 9.87, 8.62};
    static const double phase[5] = {1.0, 0.94, 0.86, 0.76, 0.63};
    static const double speed_amplitude[5] = {23.3, 20.87, 18.42, 16.19, 14.14};
    for (size_t i = 0; i < 5; i++) {
        ss_system sys = ss_params_system(&p, i);
        ss_slip_form f;
        ss_error err;
        CHECK(ss_system_slip_form(&sys, &f, &err) == 0, "slip form: %s", err.message);
        CHECK_CLOSE(f.amplitude, amplitude[i], 0.025, "A of Eqs. 19-28");
        CHECK_CLOSE(f.phase, phase[i], 0.01, "psi of Eqs. 19-28");
        CHECK_CLOSE(f.decay, 0.164, 0.0005, "decay 0.164 of Eqs. 19-28");
        CHECK_CLOSE(f.frequency, 1.63, 0.005, "frequency 1.63 of Eqs. 19-28");
        CHECK_CLOSE(f.offset, -17.16, 0.005, "offset -17.16 of Eqs. 19-28");
        /* The printed speed amplitude is the printed A times omega_n = 1.64:
         * its tolerance carries A's 0.025 and omega_n's rounding 0.005. */
        CHECK_CLOSE(f.amplitude * p.natural_frequency, speed_amplitude[i], 0.025 * 1.64 + 0.005 * amplitude[i],
                    "A omega_n of Eqs. 20-28");
    }
}

static void test_table1(void)
{
    ss_params p = paper_params(NULL);
    /* Table 1: slip 2.69, 2.81, 3.04 s; stick 1.82, 1.51, 1.1 s; period
     * 4.51, 4.32, 4.14 s; cases 4-5 without stick-slip. */
    static const double slip[3] = {2.69, 2.81, 3.04}, stick[3] = {1.82, 1.51, 1.1},
                        period[3] = {4.51, 4.32, 4.14};
    for (size_t i = 0; i < 5; i++) {
        ss_system sys = ss_params_system(&p, i);
        ss_cycle cy;
        ss_error err;
        CHECK(ss_cycle_analyse(&sys, 0, &cy, &err) == 0, "cycle: %s", err.message);
        if (i < 3) {
            CHECK(cy.stick_slip == 1, "case %zu sticks", i + 1);
            CHECK_CLOSE(cy.slip_time, slip[i], 0.02, "Table 1 slip time");
            CHECK_CLOSE(cy.stick_time, stick[i], 0.02, "Table 1 stick time");
            CHECK_CLOSE(cy.period, period[i], 0.02, "Table 1 period");
            CHECK_CLOSE(cy.period, cy.slip_time + cy.stick_time, 1e-12, "period = slip + stick");
        } else {
            /* Sect. 3.2: cases 4 and 5 settle at -17.16 rad. */
            CHECK(cy.stick_slip == 0, "case %zu slides", i + 1);
            CHECK_CLOSE(cy.steady_twist, -17.16, 0.005, "steady twist of cases 4-5");
        }
    }
    /* Issue 3 / Fig. 2: mu_S = 0.85 runs between about -30.7 and -7.3 rad. */
    ss_system sys = ss_params_system(&p, 0);
    ss_cycle cy;
    ss_error err;
    ss_cycle_analyse(&sys, 0, &cy, &err);
    CHECK_CLOSE(cy.theta_min, -30.7, 0.05, "Fig. 2 minimum, mu_S = 0.85");
    CHECK_CLOSE(cy.theta_max, -7.3, 0.05, "Fig. 2 maximum, mu_S = 0.85");
}

static void test_critical(void)
{
    /* Sect. 4: the critical difference is 0.236. MODEL.md: the paper's
     * reading gives 0.23618, the consistent readings 0.27336. */
    static const char *const models[3] = {"paper", "viscous-bit", "kelvin-voigt"};
    static const double want[3] = {0.23618, 0.27336, 0.27336};
    for (int m = 0; m < 3; m++) {
        ss_params p = paper_params(models[m]);
        ss_system sys = ss_params_system(&p, 0);
        double dt;
        ss_error err;
        CHECK(ss_critical_torque_difference(&sys, &dt, &err) == 0, "critical: %s", err.message);
        double dmu = dt / (p.wob * p.effective_radius);
        CHECK_CLOSE(dmu, want[m], 5e-6, models[m]);
        if (m == 0)
            CHECK_CLOSE(dmu, 0.236, 0.0005, "Sect. 4: 0.236");
        /* The boundary separates the regimes just either side of it. */
        ss_cycle below, above;
        sys.static_torque = sys.kinetic_torque + dt * (1.0 - 1e-9);
        CHECK(ss_cycle_analyse(&sys, 0, &below, &err) == 0 && below.stick_slip == 0, "below critical slides");
        sys.static_torque = sys.kinetic_torque + dt * (1.0 + 1e-9);
        CHECK(ss_cycle_analyse(&sys, 0, &above, &err) == 0 && above.stick_slip == 1, "above critical sticks");
    }
    /* MODEL.md: under the consistent models mu_S = 0.75 no longer sticks. */
    ss_params p = paper_params("kelvin-voigt");
    ss_system sys = ss_params_system(&p, 2);
    ss_cycle cy;
    ss_error err;
    CHECK(ss_cycle_analyse(&sys, 0, &cy, &err) == 0 && cy.stick_slip == 0, "kelvin-voigt mu_S 0.75 slides");
}

int main(void)
{
    test_equivalent_parameters();
    test_slip_closed_form();
    test_table1();
    test_critical();
    return check_report("test_paper");
}
