/*
 * Inside the pendulum solver: what the search for a slip's end learns that
 * the slip's extremes need again. The end is bracketed between the bit
 * speed's analytic extrema (the zeros of y''), starting with the first one
 * after the slip begins; ss_segment_range_get looks for the extremes of the
 * bit speed at those same zeros. The note carries the first zero and y'
 * there, so the range need not find and evaluate them again, and the first
 * extremum of x (the first zero of y', y there), which the search takes
 * beside its own first extremum so that the two chains of libm calls run
 * at once instead of one after the other. The values are the same bits
 * either way (same functions, same arguments). For ss_cycle_analyse, which
 * takes every phase's range; the public calls are these with no note.
 */
#ifndef STICKSLIP_PENDULUM_SOLVER_NOTE_H
#define STICKSLIP_PENDULUM_SOLVER_NOTE_H

#include "stickslip/pendulum/solver.h"

/* The first extremum of one function over a slip: a zero of its derivative
 * and the function's value there. */
typedef struct ss_first_extremum {
    double tau;   /* first zero after tau = 0 (+INFINITY: none) */
    double value; /* the function there (unused when tau is infinite) */
} ss_first_extremum;

typedef struct ss_slip_note {
    int valid;                 /* 1: the phase ss_solver_step_noted returned is a slip it solved */
    ss_first_extremum speed;   /* of y' (the bit speed less phi): at the first zero of y'' */
    ss_first_extremum angle;   /* of y (x less the offset): at the first zero of y' */
} ss_slip_note;

/* ss_solver_step, filling *note for the phase it returns. */
int ss_solver_step_noted(ss_solver *s, ss_segment *seg, ss_slip_note *note, ss_error *err);
/* ss_segment_range_get, using note (or NULL) from the step that returned seg. */
void ss_segment_range_noted(const ss_solver *s, const ss_segment *seg, const ss_slip_note *note,
                            ss_segment_range *r);

#endif
