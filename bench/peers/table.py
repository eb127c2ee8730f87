#!/usr/bin/env python3
"""table: the one table of the peer benchmark, from a run directory.

run.sh leaves, per row NN, NN.json (the peer's summary line) and
NN.check.json (stickslip_peer --check of the peer's CSV), plus machine.txt.
This prints the machine, then one line per tool and setting: time per map
cell, the ratio to stickslip, the critical mu_S - mu_K at 100 rpm found by
the peer's own bisection and its error against the library's exact value,
and the cells whose classification differs from stickslip's, split by the
exact first trough of the bit speed into grazing (|trough| < band * phi)
and non-grazing; then the issue's targets, as figures (not a test).
Standard library only.
"""
import glob
import json
import os
import sys


def load(path):
    with open(path) as f:
        return json.loads(f.read())


def fmt_time(s):
    if s < 1e-6:
        return "%.0f ns" % (s * 1e9)
    if s < 1e-3:
        return "%.1f us" % (s * 1e6)
    if s < 1.0:
        return "%.2f ms" % (s * 1e3)
    return "%.2f s" % s


def fmt_g(v, digits=2):
    return "-" if v is None else "%.*e" % (digits, v)


def main():
    run = sys.argv[1]
    rows = []
    for p in sorted(glob.glob(os.path.join(run, "[0-9][0-9].json"))):
        summ = load(p)
        check = load(p[:-5] + ".check.json")
        rows.append((summ, check))
    if not rows or rows[0][0]["tool"] != "stickslip":
        sys.exit("table: no stickslip row first in %s" % run)
    ref = rows[0][0]
    exact = ref["exact_critical_delta_mu"]
    band = rows[0][1]["band"]

    with open(os.path.join(run, "machine.txt")) as f:
        sys.stdout.write(f.read())
    print("model:    seed paper's string, 'paper' damping (J %.17g, K %.17g, c %.15g, W_B*Rbar 11520 N m, "
          "mu_K 0.5)" % (124.69237068363785, 335.5743189767831, 40.9113956612396))
    print("map:      mu_S in [%g, %g] x rpm in [%g, %g]; peers integrate the first slip to %.4g s "
          "(1.5 damped periods)" % (ref["mu_range"][0], ref["mu_range"][1], ref["rpm_range"][0],
                                     ref["rpm_range"][1], ref["horizon_s"]))
    print("exact:    critical mu_S - mu_K at 100 rpm = %.17g (ss_critical_torque_difference)" % exact)
    print("grazing:  |exact first trough of the bit speed| < %g * phi (ss_breakaway_trough)" % band)
    print()

    head = ("tool", "method", "rtol", "grid", "work/cell", "time/cell", "x stickslip", "critical dmu", "error",
            "differ graz.", "differ non-g.", "deepest miss", "period err")
    table = []
    for summ, check in rows:
        tol = "exact" if summ["tool"] == "stickslip" else "%g" % summ["rtol"]
        err = summ["critical_delta_mu"] - exact
        table.append((
            summ["tool"], summ["method"].split(",")[0], tol,
            "%dx%d" % tuple(summ["grid"]),
            "%.1f" % summ["mean_work"],
            fmt_time(summ["per_cell_s"]),
            "%.0f" % (summ["per_cell_s"] / ref["per_cell_s"]),
            "%.12f" % summ["critical_delta_mu"],
            "%+.1e" % err,
            "%d" % check["differ_grazing"],
            "%d" % check["differ_nongrazing"],
            fmt_g(check["max_trough_over_phi_differing"], 1) + (" phi" if check["max_trough_over_phi_differing"]
                                                                 else ""),
            fmt_g(check["max_period_rel_err"], 1),
        ))
    widths = [max(len(r[i]) for r in table + [head]) for i in range(len(head))]
    line = "  ".join("%-*s" % (w, h) for w, h in zip(widths, head))
    print(line)
    print("-" * len(line))
    for r in table:
        print("  ".join("%-*s" % (w, c) for w, c in zip(widths, r)))
    print()
    print("work/cell: mean accepted steps per cell (stickslip: closed-form phases per cycle).")
    print("time/cell: median of the timed passes over the grid (classification and period of every cell);")
    print("x stickslip: peer time per cell / stickslip time per cell. critical: bisection on the tool's own")
    print("classification at 100 rpm (peers to a bracket of %.0e, stickslip to the last bit). differ: cells"
          % max(s["critical_bracket"] for s, _ in rows[1:]))
    print("classified otherwise than by stickslip; deepest miss: largest |exact trough|/phi among them; period err:")
    print("largest relative period difference from stickslip where both find stick-slip.")
    print()

    # The targets, as figures.
    peers = [(s, c) for s, c in rows[1:]]
    tightest = {}  # per tool and integrator, the smallest rtol without a step cap
    for s, c in peers:
        key = (s["tool"], s["method"].split(",")[0].split(" h<=")[0])
        if s.get("hmax", 0.0) == 0.0 and (key not in tightest or s["rtol"] < tightest[key][0]["rtol"]):
            tightest[key] = (s, c)
    fast = min(tightest.values(), key=lambda sc: sc[0]["per_cell_s"])[0]
    speedup = fast["per_cell_s"] / ref["per_cell_s"]
    print("targets (benchmark figures, not tests):")
    print("  >= 10000x faster per cell than the fastest peer at its tightest tolerance: %.0fx "
          "(vs %s %s, rtol %g)  %s" % (speedup, fast["tool"], fast["method"].split(",")[0], fast["rtol"],
                                        "met" if speedup >= 1e4 else "NOT met"))
    own = abs(ref["critical_delta_mu"] - exact)
    print("  critical difference exact to 1e-10: stickslip's bisection is off by %.1e  %s"
          % (own, "met" if own <= 1e-10 else "NOT met"))
    for s, _ in peers:
        if s["tool"].startswith("SciPy"):
            print("  SciPy (%s, rtol %g) is off by %.1e (issue: about 2e-3)"
                  % (s["method"].split(",")[0], s["rtol"], s["critical_delta_mu"] - exact))
    bad = [(s, c) for s, c in peers if c["differ_nongrazing"]]
    print("  classification identical to every peer off grazing cells: %s"
          % ("met" if not bad else "NOT met: " + "; ".join(
              "%s %s rtol %g: %d cells, all %s, deepest |trough| %.1e phi"
              % (s["tool"], s["method"].split(",")[0], s["rtol"], c["differ_nongrazing"],
                 "missed sticks" if c["peer_extra_stick"] == 0 else "mixed",
                 c["max_trough_over_phi_differing"]) for s, c in bad)))
    missed = sum(c["peer_missed_stick"] for _, c in peers)
    extra = sum(c["peer_extra_stick"] for _, c in peers)
    print("  all disagreements: %d cells where a peer missed the bit's return to zero, %d where it saw "
          "one that is not there" % (missed, extra))


if __name__ == "__main__":
    main()
