/*
 * The step API (issue 13): a lumped or a distributed string advanced
 * interval by interval under the caller's command, so that a user's own top-drive controller, or
 * a rig simulator, closes the loop. Created from a config (its string, bit
 * friction, dampers, tolerances and, for SS_SIM_BUILT_IN, its own drive),
 * the simulation starts at rest with the bit stuck (t = 0) and each
 * ss_sim_advance runs it to t_next holding the command for the interval: a
 * motor torque on the drive's inertia, an imposed drive speed, or the
 * config's drive. A motor torque may be of either sign on both strings (a
 * motor that brakes; only the config's own torque drive keeps
 * drive.torque >= 0). Every interval is integrated by the CVODE path (any
 * friction law; stick and slip switches are events inside it), so the
 * state at t_next is a pure function of the state at the interval's start
 * and the command: a state saved with ss_sim_save and put back with
 * ss_sim_restore advances bit for bit as it did the first time. One long
 * interval and the same time in several are equal to CVODE's tolerances,
 * not bit for bit (each interval restarts the integrator).
 *
 * The distributed string (string.model = distributed) steps on its fixed
 * grid, the step h (ss_sim_grid_step) a cell's travel time
 * (string.cell_length): an interval ends at the first grid time at or
 * after t_next (a t_next within 1e-12 relative of a grid time is that
 * time), which must be past the current time (ss_sim_time tells where an
 * advance ended); fn gets the sample of every grid step in the interval,
 * its end included. The state is the scheme's whole state (the waves on
 * every node, each node's stuck flag, the drive's speed, integral,
 * ZTorque filters, profile cursor and limit flag, the bit's speed and
 * phase, the angles, the step and the energy sums), so the built-in drive
 * in any intervals on the grid is ss_dstring_run bit for bit, and a
 * restored state advances bit for bit as it did; a schedule's drive.mode
 * switches are found again on resuming (the drive in force is a function
 * of the grid step). A motor torque holds over
 * the interval's steps as the torque drive's (the motor's torque limits do
 * not apply to it); an imposed speed sets the drive's speed at the
 * interval's start and holds it (with the config's torque or power limit:
 * a limited speed drive, which needs drive.inertia). A caller's command between two built-in intervals leaves the
 * built-in PI's integral where it was; a torque-limited PI then resumes
 * with the limit's flag it had, and its motor within the limit.
 */
#ifndef STICKSLIP_SIM_H
#define STICKSLIP_SIM_H

#include <stddef.h>

#include "stickslip/chain/chain.h"
#include "stickslip/config/config.h"
#include "stickslip/core/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct ss_sim ss_sim;

enum ss_sim_command {
    SS_SIM_MOTOR_TORQUE = 0, /* value: the motor's torque on the drive inertia, N m (drive.inertia needed) */
    SS_SIM_DRIVE_SPEED = 1,  /* value: the drive's speed, rad/s, imposed from the interval's start */
    SS_SIM_BUILT_IN = 2      /* the config's own drive (drive.mode); value unused */
};

typedef struct ss_sim_input {
    int command;  /* enum ss_sim_command */
    double value; /* N m or rad/s */
} ss_sim_input;

/* The lumped or distributed string of friction case case_index of cfg
 * (string.model = lumped or distributed), at rest at t = 0. SS_OK, or an
 * error (a config error, the pendulum); *out is freed with ss_sim_free. */
int ss_sim_create(const ss_config *cfg, size_t case_index, ss_sim **out, ss_error *err);
void ss_sim_free(ss_sim **sim);

/* Runs from the current time to t_next (> it, finite) under the command,
 * held over the interval. fn, if not NULL, gets a sample at every stick or
 * slip switch inside the interval (twice: the old phase, then the new) and
 * the sample at t_next (distributed: at every grid step of the interval, to
 * the first grid time at or after t_next). SS_OK, SS_STOPPED (fn returned non-zero: the state
 * is then that of the last sample given) or an error (the state is
 * unchanged). */
int ss_sim_advance(ss_sim *sim, double t_next, const ss_sim_input *in, ss_chain_sample_fn fn, void *user,
                   ss_error *err);

/* The current time and state as a sample (drive_torque: the last
 * command's motor torque, or the built-in drive's). */
double ss_sim_time(const ss_sim *sim);
/* The distributed string's grid step h, s (0 for the lumped string). */
double ss_sim_grid_step(const ss_sim *sim);
void ss_sim_sample(const ss_sim *sim, ss_chain_sample *out);

/* The state as numbers: ss_sim_state_size doubles (time, phase, then the
 * string's state; distributed: 2 + 6 n + 24 for n nodes), to keep and to
 * put back. restore checks the numbers
 * (finite, a phase that exists, the bit still when stuck): SS_OK or
 * SS_ERR_INPUT, the state unchanged then. */
size_t ss_sim_state_size(const ss_sim *sim);
void ss_sim_save(const ss_sim *sim, double *state);
int ss_sim_restore(ss_sim *sim, const double *state, ss_error *err);

#ifdef __cplusplus
}
#endif
#endif
