/*
 * The limit cycle of one friction case (Table 1). From the breakaway state
 * the solver runs phase by phase until the next breakaway, which restores
 * that state exactly; without stick-slip it runs until steady sliding and
 * reports the transient's extremes and the sliding twist -T_K/K (Sect. 3.2).
 */
#include <math.h>

#include "core/error.h"
#include "pendulum/solver_note.h"
#include "stickslip/pendulum/analysis.h"

/* fmax and fmin as the C library gives them here (x86-64: maxsd/minsd,
 * the other operand when one is NaN), inline: as calls they cost more
 * than the comparison. */
static inline double max_of(double x, double y)
{
    return (x > y || isnan(y)) ? x : y;
}

static inline double min_of(double x, double y)
{
    return (x < y || isnan(y)) ? x : y;
}

int ss_cycle_analyse(const ss_system *sys, long max_phases, ss_cycle *cy, ss_error *err)
{
    ss_solver s;
    ss_start start = {SS_START_PAPER, 0.0, 0.0};
    int st = ss_solver_init(&s, sys, &start, err);
    if (st)
        return st;
    if (max_phases <= 0)
        max_phases = 10000;
    cy->stick_slip = 0;
    cy->slip_time = cy->stick_time = 0.0;
    cy->peak_bit_speed = -INFINITY;
    cy->theta_min = cy->torque_min = INFINITY;
    cy->theta_max = cy->torque_max = -INFINITY;
    cy->steady_twist = NAN;
    cy->backward_slips = 0;
    cy->phases = 0;
    for (long k = 0; k < max_phases; k++) {
        ss_segment seg;
        ss_slip_note note;
        st = ss_solver_step_noted(&s, &seg, &note, err);
        if (st < 0)
            return st;
        ss_segment_range r;
        ss_segment_range_noted(&s, &seg, &note, &r);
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
    return ss_error_set(err, SS_ERR_EVENT_LIMIT, "", "no breakaway and no steady sliding within %ld phases",
                        max_phases);
}
