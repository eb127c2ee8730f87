#!/usr/bin/env python3
"""table: the one table of the peer benchmark, from a run directory.

run.sh leaves, per row NN, NN.json (the peer's summary line of its timed
map) and NN.check.json (stickslip_peer --check of the peer's map and
boundary-strip cells), plus machine.txt. This prints the machine, then one
line per tool and mode: time per map cell, the ratio to stickslip, the
critical mu_S - mu_K at 100 rpm found by the peer's own bisection and its
error against the library's exact value, the cells whose classification
differs from stickslip's outside and inside the band |exact first trough|
< band * phi, the largest relative period error, and whether the row meets
equal accuracy (no cell differs outside the band, period error at most the
referee's tolerance). Then the ratios of each peer to stickslip and the
issue's target, stickslip >= 20x faster per cell than the fair GSL peer,
as figures (not a test). Standard library only.
"""
import glob
import json
import os
import sys

TARGET_VS_FAIR_GSL = 20.0  # issue 10, section 3


def load(path):
    with open(path) as f:
        return json.loads(f.read())


def fmt_time(s):
    if s < 1e-6:
        return "%.0f ns" % (s * 1e9)
    if s < 1e-3:
        return "%.2f us" % (s * 1e6)
    if s < 1.0:
        return "%.2f ms" % (s * 1e3)
    return "%.2f s" % s


def fmt_ratio(r):
    return "%.1fx" % r if r < 100 else "%.0fx" % r


def mode_label(summ):
    if summ["tool"] == "stickslip":
        return "exact"
    return "fair" if summ.get("mode") == "fair" else "naive (step-end sign test)"


def integrator(summ):
    """The tool's integrator name, short: 'GSL rk8pd', 'CVODE Adams', ..."""
    tool = {"GSL odeiv2": "GSL", "SUNDIALS CVODE": "CVODE", "SciPy solve_ivp": "SciPy"}.get(summ["tool"],
                                                                                          summ["tool"])
    return "%s %s" % (tool, summ["method"].split(",")[0].split(" Newton")[0])


def main():
    run = sys.argv[1]
    rows = []
    for p in sorted(glob.glob(os.path.join(run, "[0-9][0-9].json"))):
        rows.append((load(p), load(p[:-5] + ".check.json")))
    if not rows or rows[0][0]["tool"] != "stickslip":
        sys.exit("table: no stickslip row first in %s" % run)
    ref = rows[0][0]
    exact = ref["exact_critical_delta_mu"]
    band = rows[0][1]["band"]
    period_tol = rows[0][1]["period_tol"]

    with open(os.path.join(run, "machine.txt")) as f:
        sys.stdout.write(f.read())
    print("model:    seed paper's string, 'paper' damping (J %.17g, K %.17g, c %.15g, W_B*Rbar 11520 N m, "
          "mu_K 0.5)" % (124.69237068363785, 335.5743189767831, 40.9113956612396))
    print("map:      mu_S in [%g, %g] x rpm in [%g, %g]; peers integrate the first slip to %.4g s "
          "(1.5 damped periods) at most" % (ref["mu_range"][0], ref["mu_range"][1], ref["rpm_range"][0],
                                            ref["rpm_range"][1], ref["horizon_s"]))
    print("exact:    critical mu_S - mu_K at 100 rpm = %.17g (ss_critical_torque_difference)" % exact)
    print("equal accuracy: no cell differs from the exact verdict where |exact first trough of the bit speed| "
          ">= %g * phi (ss_breakaway_trough), and periods within %g relative;" % (band, period_tol))
    print("          refereed on each row's map and on %d boundary-strip cells (rpm 40, 100, 160)"
          % (rows[0][1]["cells"] - ref["cells"]))
    print()

    head = ("tool", "mode", "rtol/atol", "grid", "steps/cell", "time/cell", "x stickslip", "critical dmu",
            "error", "differ out/in band", "deepest miss", "period err", "equal accuracy")
    table = []
    for summ, check in rows:
        exact_row = summ["tool"] == "stickslip"
        deepest = check["max_trough_over_phi_differing"]
        table.append((
            "stickslip ss_cycle_analyse" if exact_row else integrator(summ),
            mode_label(summ),
            "-" if exact_row else "%g/%g" % (summ["rtol"], summ["atol"]),
            "%dx%d" % tuple(summ["grid"]),
            "%.1f" % summ["mean_work"],
            fmt_time(summ["per_cell_s"]),
            fmt_ratio(summ["per_cell_s"] / ref["per_cell_s"]),
            "%.12f" % summ["critical_delta_mu"],
            "%+.1e" % (summ["critical_delta_mu"] - exact),
            "%d / %d" % (check["differ_outside_band"], check["differ_in_band"]),
            "-" if deepest is None else "%.1e phi" % deepest,
            "-" if check["max_period_rel_err"] is None else "%.1e" % check["max_period_rel_err"],
            "yes" if check["equal_accuracy"] else "NO",
        ))
    widths = [max(len(r[i]) for r in table + [head]) for i in range(len(head))]
    line = "  ".join("%-*s" % (w, h) for w, h in zip(widths, head))
    print(line)
    print("-" * len(line))
    for r in table:
        print("  ".join("%-*s" % (w, c) for w, c in zip(widths, r)).rstrip())
    print()
    print("steps/cell: mean accepted steps per map cell (stickslip: closed-form phases per cycle). time/cell:")
    print("median of the timed passes over the map grid, single thread (classification and period of every")
    print("cell). x stickslip: peer time per cell / stickslip time per cell. critical: bisection on the tool's")
    print("own classification at 100 rpm (peers to a bracket of %.0e, stickslip to the last bit). differ: map"
          % max(s["critical_bracket"] for s, _ in rows[1:]))
    print("and strip cells classified otherwise than by stickslip, outside / inside the band; deepest miss:")
    print("largest |exact trough|/phi among them; period err: largest relative period difference from")
    print("stickslip where both find stick-slip. fair: sign tests on v and on the acceleration, cannot miss")
    print("a stick; naive: the usual step-end sign test on v.")
    print()

    print("per cell, each peer / stickslip (%s per cell):" % fmt_time(ref["per_cell_s"]))
    for summ, check in rows[1:]:
        print("  %-5s %-16s / stickslip = %8s   (rtol %g; %s)"
              % (summ.get("mode", "?"), integrator(summ), fmt_ratio(summ["per_cell_s"] / ref["per_cell_s"]),
                 summ["rtol"], "meets equal accuracy" if check["equal_accuracy"] else "does NOT meet equal accuracy"))
    print()
    fair_gsl = [(s, c) for s, c in rows[1:] if s["tool"] == "GSL odeiv2" and s.get("mode") == "fair"]
    print("target (issue 10, a benchmark figure, not a test):")
    if fair_gsl:
        s, c = fair_gsl[0]
        ratio = s["per_cell_s"] / ref["per_cell_s"]
        print("  ==> stickslip is %.1fx faster per cell than the fair %s peer (rtol %g, %s), single thread;"
              % (ratio, integrator(s), s["rtol"], "equal accuracy" if c["equal_accuracy"] else "NOT at equal accuracy"))
        print("      target >= %gx: %s" % (TARGET_VS_FAIR_GSL,
                                          "met" if ratio >= TARGET_VS_FAIR_GSL and c["equal_accuracy"] else "NOT met"))
    else:
        print("  no fair GSL row in this run")
    own = abs(ref["critical_delta_mu"] - exact)
    print("  critical difference exact to 1e-10: stickslip's bisection is off by %.1e  %s"
          % (own, "met" if own <= 1e-10 else "NOT met"))


if __name__ == "__main__":
    main()
