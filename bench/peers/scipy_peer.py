#!/usr/bin/python3
"""scipy_peer: the map as a researcher would write it today with SciPy.

The first slip, J x'' + c x' + K x + T_K = 0 from the breakaway state
x = -T_S/K, x' = -phi, is integrated by scipy.integrate.solve_ivp (method
DOP853; --method RK45 or others of solve_ivp) with a terminal event on the
bit speed v = x' + phi (direction -1: v starts at exactly 0 and rises, so
only a decreasing crossing ends the slip). The horizon is 1.5 damped
periods, as in peer_common.h. Stick-slip iff the slip ends; period =
t1 + (T_S + K x1) / (K phi).

solve_ivp evaluates the events at the end of each accepted step and looks
for a root (brentq on the step's dense output) only between two step ends
of opposite sign: a dip of v below zero and back within one step is not
seen.

--mode naive: the event on v alone, the usual way, kept on purpose; rtol
1e-10, atol 1e-12 by default, the tightest a careful user would pick (x is
about 30 rad, x' 4 to 17 rad/s, so rtol governs), no max_step (--hmax).

--mode fair (the default; cannot miss a stick, peer_common.h): a second
terminal event on the acceleration a = x'' (direction +1: from a < 0 to
a >= 0, a trough of v). Chosen over a check of the dense output after each
step because it is the same sign test with solve_ivp's own root location,
and it cannot miss: a obeys the homogeneous slip equation, its zeros are
pi/omega_d apart, and max_step is capped there, so a step holds at most one
zero of a and a trough always shows as a sign change of a between step
ends (a dense-output check would have to sample inside the step, and can
miss what falls between samples). At the trough, v > 0 means no
stick-slip; v <= 0 means v dipped through zero inside the step: the cell is
integrated again, identically, with dense_output, and the zero of v is
found by brentq on the last step's interpolant between its start and the
trough (v decreases there). Default tolerances rtol 1e-7, atol 1e-9: the
loosest (in decades, atol = rtol / 100) at which the peer meets the
benchmark's equal-accuracy criterion (README.md; tolscan.sh).

Same command line, grid, bisection and output (CSV, one JSON line) as the
C peers (peer_common.c); run with the Debian interpreter /usr/bin/python3,
which sees python3-scipy.
"""
import argparse
import json
import math
import statistics
import sys
import time

import numpy
import scipy
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

# The seed paper's string (Sect. 3.1); equal to `stickslip params --json`.
J = 124.69237068363785       # kg m^2
K = 335.5743189767831        # N m / rad
C = 40.9113956612396         # N m s / rad, xi = 0.1
WR = 11520.0                 # W_B * Rbar = 160e3 N * 0.072 m
MU_K = 0.5
CRIT_RPM = 100.0


def horizon():
    """1.5 damped periods: the first trough of v comes within one."""
    sigma = C / (2.0 * J)
    wd = math.sqrt(K / J - sigma * sigma)
    return 1.5 * 2.0 * math.pi / wd


T_END = horizon()
MAX_STEP = T_END / 3.0  # pi / omega_d: the spacing of the zeros of the acceleration


def classify(mu_s, rpm, method, rtol, atol, hmax, fair):
    """(stick_slip, period, steps) of one cell."""
    phi = rpm * 2.0 * math.pi / 60.0
    ts = mu_s * WR
    tk = MU_K * WR

    def rhs(t, y):
        return [y[1], -(C * y[1] + K * y[0] + tk) / J]

    def bit_speed(t, y):
        return y[1] + phi
    bit_speed.terminal = True
    bit_speed.direction = -1

    def accel(t, y):
        return -(C * y[1] + K * y[0] + tk) / J
    accel.terminal = True
    accel.direction = 1

    max_step = hmax if hmax > 0.0 else math.inf
    if fair:
        max_step = min(max_step, MAX_STEP)
    events = [bit_speed, accel] if fair else [bit_speed]

    def run(dense):
        sol = solve_ivp(rhs, (0.0, T_END), [-ts / K, -phi], method=method, rtol=rtol, atol=atol,
                        max_step=max_step, events=events, dense_output=dense)
        if sol.status < 0:
            raise RuntimeError("solve_ivp failed at mu_S %r, rpm %r: %s" % (mu_s, rpm, sol.message))
        return sol

    def stick(t1, x1):
        return 1, t1 + (ts + K * x1) / (K * phi), steps

    sol = run(False)
    steps = len(sol.t) - 1
    if sol.t_events[0].size:
        return stick(float(sol.t_events[0][0]), float(sol.y_events[0][0][0]))
    if fair and sol.t_events[1].size and sol.y_events[1][0][1] + phi <= 0.0:
        # The trough is below zero: v went through zero inside the last step.
        sol = run(True)
        t_tr = float(sol.t_events[1][0])
        t1 = brentq(lambda t: sol.sol(t)[1] + phi, float(sol.t[-2]), t_tr, xtol=1e-12)
        return stick(t1, float(sol.sol(t1)[0]))
    return 0, math.nan, steps


def grid_value(lo, hi, i, n):
    return lo if n == 1 else lo + (hi - lo) * i / (n - 1)


def rng(text):
    lo, hi = (float(s) for s in text.split(":"))
    if not lo <= hi:
        raise argparse.ArgumentTypeError("need LO:HI with LO <= HI")
    return lo, hi


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n-mu", type=int, default=12)
    ap.add_argument("--n-rpm", type=int, default=7)
    ap.add_argument("--mu", type=rng, default=(0.55, 1.0))
    ap.add_argument("--rpm", type=rng, default=(40.0, 160.0))
    ap.add_argument("--mode", choices=("fair", "naive"), default="fair")
    ap.add_argument("--rtol", type=float, help="default: 1e-7 (fair), 1e-10 (naive)")
    ap.add_argument("--atol", type=float, help="default: 1e-9 (fair), 1e-12 (naive)")
    ap.add_argument("--hmax", type=float, default=0.0, help="largest step, s (0: none, the default)")
    ap.add_argument("--method", default="DOP853")
    ap.add_argument("--crit-tol", type=float, default=1e-9)
    ap.add_argument("--reps", type=int, default=1)
    ap.add_argument("--out")
    a = ap.parse_args()
    (mu_lo, mu_hi), (rpm_lo, rpm_hi) = a.mu, a.rpm
    fair = a.mode == "fair"
    if a.rtol is None:
        a.rtol = 1e-7 if fair else 1e-10
    if a.atol is None:
        a.atol = 1e-9 if fair else 1e-12

    def cell(mu_s, rpm):
        return classify(mu_s, rpm, a.method, a.rtol, a.atol, a.hmax, fair)

    cell(mu_lo, rpm_lo)  # warm-up: imports, caches
    cells = [(grid_value(mu_lo, mu_hi, i, a.n_mu), grid_value(rpm_lo, rpm_hi, j, a.n_rpm))
             for j in range(a.n_rpm) for i in range(a.n_mu)]
    times = []
    for _ in range(a.reps):
        t0 = time.perf_counter()
        res = [cell(mu, rpm) for mu, rpm in cells]
        times.append(time.perf_counter() - t0)
    map_s = statistics.median(times)
    if a.out:
        with open(a.out, "w") as f:
            f.write("mu_s,rpm,stick_slip,period\n")
            for (mu, rpm), (ss, period, _) in zip(cells, res):
                f.write("%r,%r,%d,%r\n" % (mu, rpm, ss, period))

    # The critical mu_S - mu_K at 100 rpm by bisection on this classification.
    lo, hi = MU_K + 0.05, MU_K + 0.5
    tc0 = time.perf_counter()
    if cell(lo, CRIT_RPM)[0] or not cell(hi, CRIT_RPM)[0]:
        sys.exit("scipy_peer: the bisection bracket does not hold")
    solves = 2
    while hi - lo > a.crit_tol:
        mid = lo + 0.5 * (hi - lo)
        if mid <= lo or mid >= hi:
            break
        solves += 1
        if cell(mid, CRIT_RPM)[0]:
            hi = mid
        else:
            lo = mid
    crit_s = time.perf_counter() - tc0

    n = len(cells)
    print(json.dumps({
        "tool": "SciPy solve_ivp",
        "method": "%s%s, terminal events on %s"
                  % (a.method, " h<=%g s" % a.hmax if a.hmax > 0.0 else "",
                     "v (direction -1) and the acceleration (+1)" if fair else "v (direction -1)"),
        "mode": a.mode,
        "rtol": a.rtol, "atol": a.atol, "hmax": a.hmax,
        "versions": "scipy %s, numpy %s, python %s" % (scipy.__version__, numpy.__version__,
                                                       sys.version.split()[0]),
        "grid": [a.n_mu, a.n_rpm], "cells": n, "mu_range": [mu_lo, mu_hi], "rpm_range": [rpm_lo, rpm_hi],
        "horizon_s": T_END, "reps": a.reps, "map_s": map_s, "per_cell_s": map_s / n,
        "stick_cells": sum(r[0] for r in res), "mean_work": sum(r[2] for r in res) / n,
        "critical_delta_mu": 0.5 * (lo + hi) - MU_K, "critical_bracket": hi - lo,
        "critical_solves": solves, "critical_s": crit_s,
    }))


if __name__ == "__main__":
    main()
