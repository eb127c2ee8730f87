#!/usr/bin/env python3
"""End-to-end test of `map` on the lumped string judged by verdicts (issue 10 §1).

usage: test_map_verdict.py STICKSLIP_BINARY SOURCE_DIR

A 3 x 3 map (friction.mu_s x drive.rpm) of a 10-element string. Each cell's
verdict, stick_slip, period and cycle_breakaways are checked against
`cycle --json` on the same cell, and against a long `simulate` run from
rest (an independent explicit history): a stick-slip cell's breakaways after
its verdict time repeat k apart with its period; a sliding cell has no stick
after its verdict time in a run several times longer. Undecided cells on
purpose (run.max_duration = 0.5 s: no breakaway yet) have an empty
stick_slip; run.duration keeps the old window (measure window, no verdict);
--image draws a map with undecided cells.
Prints failed checks and "N passed, M failed"; exits non-zero on failure.
"""
import csv
import io
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import tempfile

from clitest import check, finish, run  # noqa: E402


BASE = ["--model", "lumped", "--elements", "10"]
GRID = ["--x", "friction.mu_s=0.6:1.2:3", "--y", "drive.rpm=20:60:3", "--quiet"]
COLUMNS = ["friction.mu_s", "drive.rpm", "stick_slip", "period_s", "stick_fraction", "peak_bit_speed_rad_s",
           "torque_range_Nm", "ssi", "measure", "verdict", "cycle_breakaways"]
VERDICTS = {"stick-slip", "sliding", "stuck", "irregular", "undecided"}


def cells(*extra):
    out = run("map", *BASE, *GRID, *extra)
    reader = csv.DictReader(io.StringIO(out))
    check(reader.fieldnames == COLUMNS, f"map columns {reader.fieldnames}")
    return list(reader)


def history(cell, duration):
    """Breakaway times and the times spent stuck of a long simulate run."""
    out = run("simulate", *BASE, "-s", f"friction.mu_s={cell['friction.mu_s']}", "-s",
              f"drive.rpm={cell['drive.rpm']}", "--start", "rest", "--duration", repr(duration), "--dt", "1")
    rows = list(csv.DictReader(io.StringIO(out)))
    breakaways = [float(b["t_s"]) for a, b in zip(rows, rows[1:])
                  if a["t_s"] == b["t_s"] and a["phase"] == "stick" and b["phase"] != "stick"]
    stuck = [float(r["t_s"]) for r in rows if r["phase"] == "stick"]
    return breakaways, stuck


seen = set()
for cell in cells():
    label = f"mu_s {cell['friction.mu_s']}, {cell['drive.rpm']} rpm"
    check(cell["measure"] == "verdict" and cell["verdict"] in VERDICTS, f"{label}: {cell['measure']} {cell['verdict']}")
    seen.add(cell["verdict"])
    one = json.loads(run("cycle", *BASE, "-s", f"friction.mu_s={cell['friction.mu_s']}", "-s",
                         f"drive.rpm={cell['drive.rpm']}", "--json"))
    case = one["cases"][0]
    check(one["measure"] == "verdict" and case["verdict"] == cell["verdict"],
          f"{label}: map {cell['verdict']}, cycle {case['verdict']}")
    check(cell["stick_slip"] == ("" if case["stick_slip"] is None else str(int(case["stick_slip"]))),
          f"{label}: stick_slip {cell['stick_slip']!r} vs cycle {case['stick_slip']}")
    if cell["verdict"] == "stick-slip":
        k, period = int(cell["cycle_breakaways"]), float(cell["period_s"])
        # The same computation, and both outputs round-trip (CSV and JSON): equal doubles.
        check(k == case["cycle_breakaways"] and period == case["period_s"],
              f"{label}: k {k}, period {period} vs cycle {case['cycle_breakaways']}, {case['period_s']}")
        # A long explicit run: its breakaways after the verdict repeat k apart with the period.
        t, _ = history(cell, case["verdict_time_s"] + 5 * period)
        later = [i for i in range(k, len(t)) if t[i] > case["verdict_time_s"] + 1e-6]
        check(len(later) >= 3, f"{label}: {len(later)} breakaways after the verdict")
        for i in later:
            check(abs((t[i] - t[i - k]) - period) <= 1e-6 * period,
                  f"{label}: explicit interval {t[i] - t[i - k]} vs period {period}")
    else:
        check(cell["period_s"] == "" and cell["cycle_breakaways"] == "", f"{label}: {cell}")
    if cell["verdict"] == "sliding":
        check(cell["stick_fraction"] == "0" and cell["ssi"] == "0", f"{label}: sliding cell {cell}")
        # Never stuck again after the verdict, in a run four times as long.
        _, stuck = history(cell, 4 * case["verdict_time_s"] + 100)
        check(not [s for s in stuck if s > case["verdict_time_s"]],
              f"{label}: stuck after the sliding verdict at {case['verdict_time_s']}")
check({"stick-slip", "sliding"} <= seen, f"the grid should have both stick-slip and sliding cells: {seen}")

# Undecided on purpose: a budget ending before any breakaway.
for cell in cells("-s", "run.max_duration=0.5"):
    check(cell["verdict"] == "undecided" and cell["stick_slip"] == "" and cell["period_s"] == "",
          f"tiny budget: {cell}")

# The old window when run.duration is given: it says so, and has no verdict.
for cell in cells("-s", "run.duration=60"):
    check(cell["measure"] == "window" and cell["verdict"] == "" and cell["stick_slip"] in ("0", "1"),
          f"window: {cell}")

# The picture with undecided cells (grey) is drawn.
with tempfile.TemporaryDirectory() as tmp:
    png = os.path.join(tmp, "map.png")
    run("map", *BASE, *GRID, "-s", "run.max_duration=0.5", "-o", os.path.join(tmp, "map.csv"), "--image", png)
    check(os.path.getsize(png) > 1000, "map --image with undecided cells")

finish()
