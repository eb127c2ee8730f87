/*
 * Using the library from C: the paper's case as a lumped system, its limit
 * cycle and its critical friction difference. Build against an installed
 * stickslip with
 *   cc library.c $(pkg-config --cflags --libs stickslip) -o library
 */
#include <stdio.h>
#include <stickslip.h>

int main(void)
{
    /* J, K and c of Sect. 3.1 (xi = 0.1), 100 rpm, T_S = 0.85 W_B Rbar, T_K = 0.5 W_B Rbar. */
    ss_system sys = {124.69, 335.57, 40.911, 10.471975511965978, 9792.0, 5760.0, &ss_damping_paper};
    ss_cycle cycle;
    ss_error err;
    if (ss_cycle_analyse(&sys, 0, &cycle, &err) != SS_OK) {
        fprintf(stderr, "library: %s\n", err.message);
        return 1;
    }
    double delta;
    if (ss_critical_torque_difference(&sys, &delta, &err) != SS_OK) {
        fprintf(stderr, "library: %s\n", err.message);
        return 1;
    }
    printf("stick-slip: %s, slip %.3f s, stick %.3f s, period %.3f s\n", cycle.stick_slip ? "yes" : "no",
           cycle.slip_time, cycle.stick_time, cycle.period);
    printf("critical mu_S - mu_K = %.5f\n", delta / (160e3 * 0.072));
    return 0;
}
