/*
 * The distributed drill string (issue 11, docs/distributed.md): the
 * torsional wave equation of each section,
 *     dtau/dt + G J_p dw/dx = 0,   rho J_p dw/dt + dtau/dx = -k_v w - f,
 * solved along its characteristics. The Riemann invariants a = tau + Z w
 * (going down) and b = tau - Z w (going up), Z = J_p sqrt(G rho), travel at
 * c = sqrt(G/rho) unchanged between nodes placed one step's travel apart,
 * so their transport is exact. The along-string friction f and drag k_v of
 * each cell act at its node: a massless node with set-valued Coulomb
 * contact (a stuck node holds any torque up to its static limit), solved
 * exactly from the waves arriving at it. The top drive (imposed speed,
 * constant or over time, or an inertia under a motor torque or a PI
 * controller, its set point constant or over time, its motor torque
 * limited or not) and the bit (an
 * inertia or a massless end, with the bit's Coulomb friction on bottom)
 * close the two ends; an end with inertia is integrated in closed form
 * over each step under the packet that arrives, and sends back the step's
 * mean of the wave it emits (exactly passive).
 */
#ifndef STICKSLIP_DSTRING_H
#define STICKSLIP_DSTRING_H

#include <stddef.h>

#include "stickslip/chain/chain.h"
#include "stickslip/core/status.h"
#include "stickslip/laws/friction.h"
#include "stickslip/model/drive.h"
#include "stickslip/model/speed_profile.h"
#include "stickslip/model/string_model.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The string on its grid. Node 0 is the top drive, node n-1 the bit;
 * segment j joins nodes j and j+1 and every segment is one step's travel
 * time long. Arrays are owned by the string (ss_dstring_create). */
typedef struct ss_dstring {
    size_t nodes;            /* n >= 3 */
    double step;             /* dt, s: the travel time of every segment */
    double *impedance;       /* [n-1] Z of segment j, N m s/rad */
    double *md;              /* [n] measured depth of node k, m (md[0] = 0) */
    double *contact_static;  /* [n] static limit of node k's contact friction, N m (0 at both ends) */
    double *contact_kinetic; /* [n] its kinetic torque, N m, <= the static limit */
    double *drag;            /* [n] viscous drag at node k, N m s/rad (0 at both ends) */
    double stick_speed;      /* 0: exact set-valued stick; > 0: the published band approximation (a
                                node slower than this at the step before is held up to its static
                                limit, faster ones slide at the kinetic torque) */
    ss_drive drive;       /* drive.profile, when set, is speed_profile or the caller's */
    ss_speed_profile *speed_profile; /* owned (ss_dstring_free frees it): the drive's speed or set point over
                                        time (drive.speed_file, drive.acceleration_limit), or NULL */
    double drive_inertia; /* kg m^2, > 0 for TORQUE and PI */
    double drive_damping; /* N m s/rad from the drive to the ground */
    double bit_inertia;   /* kg m^2 at the bit node; 0: a massless end */
    double bit_damping;   /* N m s/rad from the bit to the ground */
    ss_friction bit;      /* the bit's Coulomb friction (static, kinetic torques; zeros off bottom) */
    ss_speed_profile *load; /* owned (ss_dstring_free frees it): the bit's load factor over time (a schedule's
                               bit.wob and bit.on_bottom, >= 0), the factor on bit's torques, or NULL (1) */
    ss_drive_switch *switches; /* owned (ss_dstring_free frees it), [n_switches], times increasing and > 0:
                                * the drive's switches (a schedule's drive.mode: speed, pi, ztorque), each
                                * acting at the first grid time at or after its time (docs/control.md 7) */
    size_t n_switches;
} ss_dstring;

/* A string of `nodes` nodes with every array zeroed; NULL if nodes < 3 or
 * out of memory. Free with ss_dstring_free, which sets *s to NULL. */
ss_dstring *ss_dstring_create(size_t nodes);
void ss_dstring_free(ss_dstring **s);
/* 0 when every value is finite and in range; else SS_ERR_INPUT naming the
 * field ("dstring.impedance.3", "drive.inertia", ...). */
int ss_dstring_check(const ss_dstring *s, ss_error *err);

typedef struct ss_dstring_options {
    double duration;   /* s, > 0 and finite */
    long sample_every; /* steps between samples, >= 1 (a sample at t = 0 and every that many steps) */
} ss_dstring_options;

/* The whole string at a sample, for depth profiles. */
typedef struct ss_dstring_view {
    const ss_dstring *string;
    double t;
    const double *a, *b; /* [n] the invariants each node sends down (a) and up (b) now */
    const double *a_prev, *b_prev; /* [n] those it sent one step before (arriving at its neighbours now) */
    const double *speed; /* [n] rad/s */
    const signed char *state; /* [n] 0 stuck, +1 / -1 slipping forwards / backwards */
} ss_dstring_view;

/* The torque in the pipe just above node k (k >= 1; the surface torque
 * for k = 0: just below the drive), N m. */
double ss_dstring_view_torque(const ss_dstring_view *v, size_t k);

typedef int (*ss_dstring_view_fn)(void *user, const ss_dstring_view *view);

typedef struct ss_dstring_summary {
    long steps;      /* steps taken */
    long rows;       /* samples written */
    long breakaways; /* of the bit: stick -> slip switches */
    double t_end;    /* time of the last step */
    /* Energy (J) from t = 0 to t_end: the work of the drive on the string,
     * what contact friction, drag, the bit's friction and the drive's
     * damper dissipated, and what the string holds at the end (waves in
     * flight and the two inertias). */
    double work_in, dissipated_contact, dissipated_drag, dissipated_bit, dissipated_drive, stored;
} ss_dstring_summary;

/* Runs from rest (untwisted, every node stuck) to opts->duration (the
 * energy is counted only when summary is not NULL: it costs a pass over the
 * nodes every step): a sample
 * (ss_chain_sample; phase is the bit's, event always 0) at t = 0 and every
 * opts->sample_every steps through fn, and the whole string at the same
 * instants through view_fn (either may be NULL). SS_OK, SS_STOPPED (a
 * callback returned non-zero) or an error. */
int ss_dstring_run(const ss_dstring *s, const ss_dstring_options *opts, ss_chain_sample_fn fn, void *user,
                   ss_dstring_view_fn view_fn, void *view_user, ss_dstring_summary *summary, ss_error *err);

/* Runs as ss_dstring_run and measures over [settle, duration]
 * (src/distributed/dstring_analysis.c): the string sticks while a part that
 * carries friction (a node with contact, the bit with friction) is stuck,
 * breaks away when the last such part moves; stick fraction, breakaways,
 * the mean interval between them (period, to the sampling step), ranges and
 * means of the bit speed and the surface torque. A window, not a verdict. */
int ss_dstring_analyse(const ss_dstring *s, const ss_dstring_options *opts, double settle, ss_chain_cycle *cycle,
                       ss_error *err);

/* The verdict of a run from rest (src/distributed/dstring_verdict.c,
 * docs/distributed.md "Verdicts"), as the lumped string's ss_chain_decide:
 * stick-slip when the state at breakaways repeats as a k-cycle within the
 * tolerance or the grid's resolution (a step's shift of the state: *out's
 * tolerance says which was reached), sliding by an energy certificate,
 * irregular or undecided when the budget vo->max_duration runs out; never
 * stuck (see the file). SS_OK with *out filled, or an error of the run. */
int ss_dstring_decide(const ss_dstring *s, const ss_chain_verdict_options *vo, ss_chain_verdict *out,
                      ss_error *err);

/* The lowest `count` natural frequencies (rad/s, ascending) of the
 * continuous string of sections (top to bottom) with its top held and an
 * inertia bit_inertia (0: free) at the bit: the roots of the sections'
 * transfer-matrix equation (src/distributed/dstring_modes.c). *found gets
 * how many were written. */
int ss_sections_natural_frequencies(const ss_section *sections, size_t n, double bit_inertia, double *omega,
                                    size_t count, size_t *found, ss_error *err);

#ifdef __cplusplus
}
#endif
#endif
