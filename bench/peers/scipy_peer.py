#!/usr/bin/python3
"""scipy_peer: the map as a researcher would write it today with SciPy.

The first slip, J x'' + c x' + K x + T_K = 0 from the breakaway state
x = -T_S/K, x' = -phi, is integrated by scipy.integrate.solve_ivp with a
terminal event on the bit speed v = x' + phi (direction -1: v starts at
exactly 0 and rises, so only a decreasing crossing ends the slip). Method
DOP853 (--method RK45 or others of solve_ivp), rtol 1e-10, atol 1e-12: the
tightest a careful user would pick (x is about 30 rad, x' 4 to 17 rad/s,
so rtol governs; SciPy accepts rtol down to 100 * machine epsilon), no
max_step (--hmax sets one). The
horizon is 1.5 damped periods, as in peer_common.h. Stick-slip iff the
event fires; period = t1 + (T_S + K x1) / (K phi).

solve_ivp evaluates the event at the end of each accepted step and looks
for a root only between two step ends of opposite sign: a dip of v below
zero and back within one step is not seen. This is the usual way, kept on
purpose.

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


def classify(mu_s, rpm, method, rtol, atol, hmax):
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

    sol = solve_ivp(rhs, (0.0, T_END), [-ts / K, -phi], method=method, rtol=rtol, atol=atol,
                    max_step=hmax if hmax > 0.0 else math.inf, events=bit_speed)
    if sol.status < 0:
        raise RuntimeError("solve_ivp failed at mu_S %r, rpm %r: %s" % (mu_s, rpm, sol.message))
    steps = len(sol.t) - 1
    if sol.t_events[0].size:
        t1 = float(sol.t_events[0][0])
        x1 = float(sol.y_events[0][0][0])
        return 1, t1 + (ts + K * x1) / (K * phi), steps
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
    ap.add_argument("--rtol", type=float, default=1e-10)
    ap.add_argument("--atol", type=float, default=1e-12)
    ap.add_argument("--hmax", type=float, default=0.0, help="largest step, s (0: none, the default)")
    ap.add_argument("--method", default="DOP853")
    ap.add_argument("--crit-tol", type=float, default=1e-9)
    ap.add_argument("--reps", type=int, default=1)
    ap.add_argument("--out")
    a = ap.parse_args()
    (mu_lo, mu_hi), (rpm_lo, rpm_hi) = a.mu, a.rpm

    def cell(mu_s, rpm):
        return classify(mu_s, rpm, a.method, a.rtol, a.atol, a.hmax)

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
        "method": "%s%s, terminal event on v (direction -1)"
                  % (a.method, " h<=%g s" % a.hmax if a.hmax > 0.0 else ""),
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
