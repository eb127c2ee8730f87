#!/usr/bin/env python3
"""End-to-end tests of the lumped string's verdicts (issue 10 §1).

usage: test_verdict.py STICKSLIP_BINARY SOURCE_DIR

The three cases of the issue, with no --duration: on the default string
(20 elements, mu_S = 1) at 2 and 6 rpm, `cycle` proves stick-slip with a
period; the period is checked against the breakaways of a long explicit
`simulate` run (intervals between its last breakaways), and the cycle's
mean bit speed against the table speed (a periodic twist: exact). On the
three-section string of examples/three-sections.ini, `critical --param
drive.rpm` gives one boundary, and runs on either side of it have the
verdicts it claims. A tiny run.max_duration is undecided (stick_slip
null); run.duration keeps the old window and says so.
Prints failed checks and "N passed, M failed"; exits non-zero on failure.
"""
import csv
import io
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from clitest import SRC, check, finish, run  # noqa: E402


BASE = ["--model", "lumped", "--elements", "20", "-s", "friction.mu_s=1.0"]


def breakaways(rpm, duration):
    out = run("simulate", *BASE, "-s", f"drive.rpm={rpm}", "--duration", str(duration), "--dt", "1")
    rows = list(csv.DictReader(io.StringIO(out)))
    times = []
    for a, b in zip(rows, rows[1:]):
        if a["t_s"] == b["t_s"] and a["phase"] == "stick" and b["phase"] != "stick":
            times.append(float(b["t_s"]))
    return times


for rpm in (2, 6):
    case = json.loads(run("cycle", *BASE, "-s", f"drive.rpm={rpm}", "--json"))["cases"][0]
    check(case["verdict"] == "stick-slip" and case["stick_slip"] is True, f"{rpm} rpm: {case['verdict']}")
    k, period = case["cycle_breakaways"], case["period_s"]
    check(k >= 1 and period is not None and period > 0, f"{rpm} rpm: k {k}, period {period}")
    if period is None:
        continue
    check(case["cycle_tolerance"] <= 1e-8, f"{rpm} rpm: tolerance {case['cycle_tolerance']}")
    w = 2 * math.pi * rpm / 60
    check(abs(case["bit_speed_mean_rad_s"] - w) <= 1e-7 * w, f"{rpm} rpm: mean bit speed {case['bit_speed_mean_rad_s']}")
    # A long explicit run: its breakaways after the proof repeat with the period.
    t = breakaways(rpm, case["verdict_time_s"] + 5 * period)
    later = [i for i in range(k, len(t)) if t[i] > case["verdict_time_s"] + 1e-6]
    check(len(later) >= 3, f"{rpm} rpm: {len(later)} breakaways after the proof")
    for i in later:
        check(abs((t[i] - t[i - k]) - period) <= 1e-6 * period,
              f"{rpm} rpm: explicit interval {t[i] - t[i - k]} vs period {period}")

# The three-section string: one boundary in the table speed, both sides proven.
ini = os.path.join(SRC, "examples", "three-sections.ini")
found = json.loads(run("critical", "-c", ini, "--param", "drive.rpm", "--range", "1:300", "--points", "41", "--json"))
found = found if isinstance(found, list) else [found]
bounds = [f for f in found if "stick_slip_above" in f and f["value"] is not None]
check(len(bounds) == 1 and len(found) == 1, f"three sections: {found}")
if bounds:
    b = bounds[0]
    for v, want in ((b["value"] * 0.98, not b["stick_slip_above"]), (b["value"] * 1.02, b["stick_slip_above"])):
        case = json.loads(run("cycle", "-c", ini, "-s", f"drive.rpm={v!r}", "--json"))["cases"][0]
        check(case["stick_slip"] is want and case["verdict"] in ("stick-slip", "sliding"),
              f"three sections at {v} rpm: {case['verdict']}, want stick-slip {want}")

# Undecided on purpose; the window override says so.
case = json.loads(run("cycle", *BASE, "-s", "drive.rpm=2", "-s", "run.max_duration=10", "--json"))["cases"][0]
check(case["verdict"] == "undecided" and case["stick_slip"] is None and case["verdict_time_s"] == 10,
      f"tiny budget: {case['verdict']}, stick_slip {case['stick_slip']}")
root = json.loads(run("cycle", *BASE, "-s", "drive.rpm=6", "--duration", "60", "--json"))
check(root.get("measure") == "window" and "verdict" not in root["cases"][0], "window override: measure window")

finish()
