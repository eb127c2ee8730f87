/*
 * A top-drive controller of your own, in the loop with stickslip's lumped
 * or distributed string through the step API (include/stickslip/sim/sim.h):
 * a PI speed controller sampled every 10 ms as a drive's controller is, with
 * a motor torque limit and anti-windup (the integral stops while the torque
 * is at its limit), on the paper's string at 60 rpm, mu_S = 0.75: in 20
 * lumped elements (`controller`, or `controller lumped`) or as the
 * distributed string (`controller distributed`: the wave equation on its
 * grid of 5 m cells; each 10 ms interval ends at the first grid time at or
 * after it, and the controller samples the state there).
 * The gains are SoftSpeed's (kp = Z, ki = J w_t^2: stickslip params --model
 * lumped prints them); with the limit the drive still cures the stick-slip
 * a stiff drive shows there (docs/control.md). Build against an installed
 * stickslip:
 *   cc -std=c11 controller.c $(pkg-config --cflags stickslip) \
 *      $(pkg-config --static --libs stickslip) -o controller
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <stickslip.h>

int main(int argc, char **argv)
{
    const char *model = argc > 1 ? argv[1] : "lumped";
    int distributed = strcmp(model, "distributed") == 0;
    if (argc > 2 || (!distributed && strcmp(model, "lumped") != 0)) {
        fprintf(stderr, "controller: usage: controller [lumped|distributed]\n");
        return 2;
    }
    ss_config *cfg = ss_config_create();
    ss_error err;
    const char *const keys[][2] = {{"drive.mode", "pi"}, {"drive.inertia", "500"}, {"drive.rpm", "60"},
                                   {"friction.mu_s", "0.75"}};
    int st = ss_config_load_paper(cfg, &err);
    if (!st)
        st = ss_config_set(cfg, "string.model", model, &err);
    if (!st)
        st = distributed ? ss_config_set(cfg, "string.cell_length", "5", &err)
                         : ss_config_set(cfg, "string.elements", "20", &err);
    for (size_t i = 0; !st && i < sizeof keys / sizeof keys[0]; i++)
        st = ss_config_set(cfg, keys[i][0], keys[i][1], &err);
    ss_sim *sim = NULL;
    if (!st)
        st = ss_sim_create(cfg, 0, &sim, &err);
    ss_config_free(&cfg);
    if (st) {
        fprintf(stderr, "controller: %s\n", err.message);
        return 2;
    }
    /* the controller: set point 60 rpm, SoftSpeed gains, a 9 kN m motor */
    const double set = 60.0 * 2.0 * 3.14159265358979323846 / 60.0, kp = 297.8, ki = 825.5, limit = 9000.0;
    const double h = 0.01, t_end = 60.0;
    double integral = 0.0, torque_peak = 0.0, bit_min = INFINITY, bit_max = -INFINITY, stuck_time = 0.0;
    for (long k = 1; k * h <= t_end + 1e-9; k++) {
        ss_chain_sample s;
        ss_sim_sample(sim, &s);
        double e = set - s.drive_speed;
        double torque = kp * e + ki * integral;
        if (torque > limit)
            torque = limit;
        else if (torque < -limit)
            torque = -limit;
        else
            integral += h * e; /* anti-windup: no integration at the limit */
        ss_sim_input in = {SS_SIM_MOTOR_TORQUE, torque};
        if ((st = ss_sim_advance(sim, (double)k * h, &in, NULL, NULL, &err)) != SS_OK) {
            fprintf(stderr, "controller: %s\n", err.message);
            ss_sim_free(&sim);
            return 1;
        }
        torque_peak = fmax(torque_peak, fabs(torque));
        ss_sim_sample(sim, &s);
        if (s.t > t_end - 20.0) { /* the last 20 s */
            bit_min = fmin(bit_min, s.bit_speed);
            bit_max = fmax(bit_max, s.bit_speed);
            stuck_time += s.phase == SS_PHASE_STICK ? h : 0.0;
        }
    }
    printf("%s string, last 20 s: bit speed %.3f .. %.3f rad/s (set point %.3f), stuck %.2f s; motor torque at most %.0f N m "
           "(limit %.0f: %s)\n",
           model, bit_min, bit_max, set, stuck_time, torque_peak, limit, torque_peak <= limit ? "held" : "exceeded");
    printf("stick-slip %s\n", stuck_time > 0.0 ? "yes" : "no");
    ss_sim_free(&sim);
    return 0;
}
