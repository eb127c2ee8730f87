/*
 * Inside the pendulum solver: what the search for a slip's end learns that
 * the slip's extremes need again. The end is bracketed between the bit
 * speed's analytic extrema (the zeros of y''), starting with the first one
 * after the slip begins; ss_segment_range_get looks for the extremes of the
 * bit speed at those same zeros. The note carries the first zero and y'
 * there, so the range need not find and evaluate them again; the values
 * are the same bits either way (same functions, same arguments). For
 * ss_cycle_analyse, which takes every phase's range; the public calls are
 * these with no note.
 */
#ifndef STICKSLIP_PENDULUM_SOLVER_NOTE_H
#define STICKSLIP_PENDULUM_SOLVER_NOTE_H

#include "stickslip/pendulum/solver.h"

typedef struct ss_slip_note {
    int valid;       /* 1: the phase ss_solver_step_noted returned is a slip it solved */
    double extremum; /* first zero of y'' after tau = 0 (+INFINITY: none) */
    double d1_value; /* y' there (unused when extremum is infinite) */
} ss_slip_note;

/* ss_solver_step, filling *note for the phase it returns. */
int ss_solver_step_noted(ss_solver *s, ss_segment *seg, ss_slip_note *note, ss_error *err);
/* ss_segment_range_get, using note (or NULL) from the step that returned seg. */
void ss_segment_range_noted(const ss_solver *s, const ss_segment *seg, const ss_slip_note *note,
                            ss_segment_range *r);

#endif
