#!/usr/bin/env python3
"""End-to-end tests of the lumped string in the stickslip CLI (issue 6).

usage: test_lumped.py STICKSLIP_BINARY SOURCE_DIR

Independent references, written here in Python from docs/lumped.md:
  - the lumping of the paper's sections (travel-time shares, half of each
    element's inertia at each end) and the chain's natural frequencies by
    Sturm-sequence bisection on the symmetric tridiagonal M^-1/2 K M^-1/2;
  - the soft PI gains kp = Z = J_p sqrt(G rho), ki = J_td w1^2;
  - the CSV history: grid rows, event pairs, the bit at rest in stick,
    Coulomb friction -T_K sign(w) in slip, the bit angle as the integral of
    the bit speed, the drive speed under a speed drive;
  - cycle: the exact and CVODE paths agree; map cells equal single runs;
    critical's boundary separates runs that do and do not stick;
  - the 4-DOF case of Navarro-Lopez & Cortes (J. Sound Vib. 2007) sticks
    and slips, as the source reports.
Prints failed checks and "N passed, M failed"; exits non-zero on failure.
"""
import csv
import io
import json
import math
import os
import subprocess
import sys
import tempfile

if len(sys.argv) != 3:
    sys.stderr.write("usage: test_lumped.py STICKSLIP_BINARY SOURCE_DIR\n")
    sys.exit(2)
BIN = os.path.abspath(sys.argv[1])
SRC = os.path.abspath(sys.argv[2])
passed = failed = 0


def check(cond, what):
    global passed, failed
    if cond:
        passed += 1
    else:
        failed += 1
        print("FAIL:", what)


def close(got, want, rel, what, abs_tol=0.0):
    check(got is not None and want is not None and abs(got - want) <= max(rel * abs(want), abs_tol),
          "%s: got %r, want %r (rel %g)" % (what, got, want, rel))


def run(*args, expect=0):
    p = subprocess.run([BIN] + list(args), stdin=subprocess.DEVNULL, capture_output=True, text=True)
    check(p.returncode == expect, "%s: exit %d, expected %d; stderr %r" % (" ".join(args), p.returncode, expect,
                                                                           p.stderr[:300]))
    return p


def run_json(*args):
    p = run(*args, "--json")
    try:
        return json.loads(p.stdout)
    except ValueError:
        check(False, "%s: not JSON: %r" % (" ".join(args), p.stdout[:200]))
        return None


# ---- the paper's string, lumped (docs/lumped.md, Sect. 1) ----
RHO, G = 7850.0, 80e9
SECTIONS = [(2800.0, 0.127, 0.1086), (200.0, 0.1651, 0.0572)]


def polar(od, id_):
    return math.pi * (od ** 4 - id_ ** 4) / 32.0


def shares(total):
    times = [L * math.sqrt(RHO / G) for L, _, _ in SECTIONS]
    s = sum(times)
    count = [1] * len(SECTIONS)
    for _ in range(total - len(SECTIONS)):
        deficits = [t / s * total - c for t, c in zip(times, count)]
        count[deficits.index(max(deficits))] += 1
    return count


def lumped_chain(elements, drive_inertia=0.0, bit_inertia=0.0):
    inertia, stiffness = [0.0] * (elements + 1), []
    e = 0
    for (L, od, id_), n in zip(SECTIONS, shares(elements)):
        jp, l = polar(od, id_), L / n
        for _ in range(n):
            stiffness.append(G * jp / l)
            inertia[e] += 0.5 * RHO * jp * l
            inertia[e + 1] += 0.5 * RHO * jp * l
            e += 1
    inertia[0] += drive_inertia
    inertia[-1] += bit_inertia
    return inertia, stiffness


def frequencies_fixed_free(inertia, stiffness, count):
    """Lowest natural frequencies, node 0 held: Sturm bisection."""
    m = inertia[1:]
    n = len(m)
    diag, off = [], []
    for i in range(n):
        k_above = stiffness[i]
        k_below = stiffness[i + 1] if i + 1 < n else 0.0
        diag.append((k_above + k_below) / m[i])
        if i + 1 < n:
            off.append(-stiffness[i + 1] / math.sqrt(m[i] * m[i + 1]))

    def below(x):  # eigenvalues < x
        c, d = 0, 1.0
        for i in range(n):
            d = diag[i] - x - (off[i - 1] ** 2 / d if i else 0.0)
            if d == 0.0:
                d = 1e-300
            c += d < 0
        return c

    hi = max(abs(diag[i]) + (abs(off[i - 1]) if i else 0) + (abs(off[i]) if i < n - 1 else 0) for i in range(n))
    out = []
    for k in range(count):
        lo_, hi_ = 0.0, hi
        for _ in range(200):
            mid = 0.5 * (lo_ + hi_)
            if below(mid) > k:
                hi_ = mid
            else:
                lo_ = mid
        out.append(math.sqrt(0.5 * (lo_ + hi_)))
    return out


p = run_json("params", "--model", "lumped", "--elements", "10", "-s", "drive.mode=pi", "-s", "drive.inertia=500")
if p:
    lp = p.get("lumped", {})
    inertia, stiffness = lumped_chain(10, 500.0)
    check(lp.get("nodes") == 11, "params nodes %r" % lp.get("nodes"))
    w = frequencies_fixed_free(inertia, stiffness, 3)
    for i in range(3):
        close(lp["natural_frequencies_rad_s"][i], w[i], 1e-9, "natural frequency %d (Sturm bisection)" % (i + 1))
    z = polar(0.127, 0.1086) * math.sqrt(G * RHO)
    close(lp.get("drive_kp_Nms_per_rad"), z, 1e-12, "soft kp = Z")
    close(lp.get("drive_ki_Nm_per_rad"), inertia[0] * w[0] ** 2, 1e-9, "soft ki = J_td w1^2")
    close(lp.get("drive_inertia_kg_m2"), inertia[0], 1e-12, "drive node inertia")
    close(lp.get("bit_inertia_kg_m2"), inertia[-1], 1e-12, "bit node inertia")
    check(lp.get("drive_mode") == "pi" and lp.get("friction_law") == "coulomb", "drive and law %r" % lp)
# 200 elements: the first frequency is the continuous string's within 0.1 %; the
# pipe-over-collar frequency equation's first root, found here by bisection:
# tan(k L1) tan(k L2) = J1/J2 with k = w sqrt(rho/G).
p = run_json("params", "--model", "lumped", "--elements", "200")
if p:
    J1, J2 = polar(0.127, 0.1086), polar(0.1651, 0.0572)

    def f(w):
        k = w * math.sqrt(RHO / G)
        return J1 * math.cos(k * 2800) * math.cos(k * 200) - J2 * math.sin(k * 2800) * math.sin(k * 200)

    lo_, hi_ = 0.5, 1.5
    check(f(lo_) * f(hi_) < 0, "bracket of the continuous string's first frequency")
    for _ in range(100):
        mid = 0.5 * (lo_ + hi_)
        lo_, hi_ = (mid, hi_) if f(lo_) * f(mid) > 0 else (lo_, mid)
    close(p["lumped"]["natural_frequencies_rad_s"][0], lo_, 1e-3, "N = 200 first frequency vs continuous string")

# ---- simulate: the CSV history ----
tmp = tempfile.mkdtemp(prefix="stickslip-lumped-")
out = os.path.join(tmp, "h.csv")
run("simulate", "--model", "lumped", "--elements", "6", "--duration", "12", "--dt", "0.01", "-o", out)
with open(out) as fh:
    rows = list(csv.reader(fh))
header = rows[0]
check(header == ["t_s", "bit_angle_rad", "bit_speed_rad_s", "bit_torque_Nm", "friction_torque_Nm",
                 "drive_speed_rad_s", "set_point_rad_s", "drive_torque_Nm", "surface_torque_Nm", "twist_rad",
                 "phase"],
      "lumped CSV header %r" % header)
data = [[float(x) for x in r[:-1]] + [r[-1]] for r in rows[1:]]
phi = 100 * 2 * math.pi / 60
T_K, T_S = 0.5 * 160e3 * 0.072, 0.85 * 160e3 * 0.072
grid = [r for r in data if abs(r[0] / 0.01 - round(r[0] / 0.01)) < 1e-9]
check(len(grid) >= 1201, "grid rows %d" % len(grid))
check(all(abs(r[5] - phi) <= 1e-12 * phi for r in data), "drive speed = phi under a speed drive")
check(all(r[6] == r[5] for r in data), "the set point of a speed drive is its speed")
check(all(b[0] >= a[0] for a, b in zip(data, data[1:])), "time never decreases")
stick_rows = [r for r in data if r[10] == "stick"]
slip_rows = [r for r in data if r[10] in ("slip", "back-slip")]
check(stick_rows and slip_rows, "both sticks and slips in 12 s")
check(all(r[2] == 0.0 for r in stick_rows), "the bit is at rest in stick")
check(all(abs(r[4]) <= T_S * (1 + 1e-12) for r in stick_rows), "stick friction within the static limit")
check(all(abs(r[4] - math.copysign(T_K, 1 if r[10] == "slip" else -1)) <= 1e-9 * T_K for r in slip_rows),
      "Coulomb friction T_K sign(w) in slip (the resisting torque, as the pendulum)")
# Events come in pairs at one instant: old phase, then new.
pairs = [(a, b) for a, b in zip(data, data[1:]) if a[0] == b[0]]
check(pairs and all(a[10] != b[10] for a, b in pairs), "every switch writes two rows with different phases")
# Bit angle = integral of the bit speed (trapezoid on 10 ms; the speed is smooth in each phase).
angle = 0.0
worst = 0.0
for a, b in zip(data, data[1:]):
    angle += 0.5 * (b[0] - a[0]) * (a[2] + b[2])
    worst = max(worst, abs(angle - b[1]))
check(worst < 2e-3, "bit angle = integral of bit speed (worst %.3g rad)" % worst)

# ---- cycle: exact against CVODE ----
base = ["cycle", "--model", "lumped", "--elements", "8", "--duration", "40", "--settle", "20", "-s", "friction.mu_s=0.85"]
ex = run_json(*base, "-s", "solver.method=exact")
cv = run_json(*base, "-s", "solver.method=cvode")
if ex and cv:
    a, b = ex["cases"][0], cv["cases"][0]
    check(a["method"] == "exact" and b["method"] == "cvode", "methods %s %s" % (a["method"], b["method"]))
    check(a["stick_slip"] and b["stick_slip"] and a["breakaways"] == b["breakaways"],
          "stick-slip and breakaways agree: %r %r" % (a["breakaways"], b["breakaways"]))
    for k in ("period_s", "stick_fraction", "bit_speed_max_rad_s", "surface_torque_max_Nm", "bit_speed_mean_rad_s"):
        close(b[k], a[k], 1e-5, "exact vs cvode " + k)
    close(a["ssi_speed"], (a["bit_speed_max_rad_s"] - a["bit_speed_min_rad_s"]) / (2 * a["bit_speed_mean_rad_s"]),
          1e-12, "SSI speed = (max - min)/(2 mean)")
    close(a["ssi_torque"], (a["surface_torque_max_Nm"] - a["surface_torque_min_Nm"]) / a["surface_torque_mean_Nm"],
          1e-12, "SSI torque = (max - min)/mean")
    # A periodic state turns the bit at the drive's speed on average.
    close(a["bit_speed_mean_rad_s"], phi, 0.05, "mean bit speed near phi")

# ---- Navarro-Lopez & Cortes: stick-slip, as the source reports ----
nl = run_json("cycle", "-c", os.path.join(SRC, "examples", "navarro-lopez-cortes.ini"), "--duration", "1000",
              "--settle", "500")
if nl:
    c = nl["cases"][0]
    check(c["stick_slip"] and c["method"] == "cvode", "NL&C: stick-slip by CVODE: %r" % c)
    check(c["bit_speed_min_rad_s"] == 0.0 and c["period_spread_s"] < 1e-5 * c["period_s"],
          "NL&C: the bit stops each cycle, one settled period: %r" % c)

# ---- map and critical accept the lumped string ----
short = ["--model", "lumped", "--elements", "4", "-s", "run.duration=20", "-s", "run.settle=10"]
mp = os.path.join(tmp, "map.csv")
run("map", "--x", "friction.mu_s=0.6:0.9:3", "--y", "drive.rpm=60:120:2", "-o", mp, "--quiet", *short)
with open(mp) as fh:
    cells = list(csv.DictReader(fh))
check(len(cells) == 6, "map cells %d" % len(cells))
for cell in cells[::2]:
    one = run_json("cycle", *short, "-s", "friction.mu_s=%s" % cell["friction.mu_s"], "-s",
                   "drive.rpm=%s" % cell["drive.rpm"])
    if one:
        check(int(cell["stick_slip"]) == int(one["cases"][0]["stick_slip"]),
              "map cell %r = cycle run %r" % (cell, one["cases"][0]["stick_slip"]))
cr = run_json("critical", "--param", "friction.mu_s", "--range", "0.5:1", "--points", "6", *short)
if cr and cr.get("value") is not None:
    v = cr["value"]
    for value, want in ((v * (1 + 1e-3), cr["stick_slip_above"]), (v * (1 - 1e-3), not cr["stick_slip_above"])):
        one = run_json("cycle", *short, "-s", "friction.mu_s=%.17g" % value)
        if one:
            check(one["cases"][0]["stick_slip"] == want, "critical boundary %.6g: at %.6g stick-slip %r" % (
                v, value, one["cases"][0]["stick_slip"]))
else:
    check(False, "critical --param on the lumped string found no boundary: %r" % cr)

# ---- the LuGre law (docs/lumped.md, section 4): cycle and simulate run examples/lugre.ini ----
lug = os.path.join(SRC, "examples", "lugre.ini")
lc = run_json("cycle", "-c", lug)
if lc:
    phi = 100 * 2 * math.pi / 60
    for c in lc["cases"]:
        check(c["verdict"] == "stick-slip" and c["method"] == "cvode", "lugre: stick-slip by CVODE: %r" % c)
        close(c["bit_speed_mean_rad_s"], phi, 1e-6, "lugre: a cycle turns the bit at the drive's speed on average")
    p = run("simulate", "-c", lug, "--duration", "80", "--dt", "0.01")
    rows = list(csv.DictReader(io.StringIO(p.stdout)))
    v_st = 1.0  # friction.stick_speed's default, the Stribeck speed
    bad = [r for r in rows if abs(abs(float(r["bit_speed_rad_s"])) - v_st) > 1e-9 and
           (r["phase"] == "stick") != (abs(float(r["bit_speed_rad_s"])) < v_st)]
    check(rows and not bad, "lugre: the stick label is |w| < friction.stick_speed: %r" % bad[:2])
    starts = [float(rows[i]["t_s"]) for i in range(1, len(rows))
              if rows[i - 1]["phase"] == "stick" and rows[i]["phase"] != "stick"]
    check(len(starts) > 3, "lugre: breakaways in simulate %d" % len(starts))
    if len(starts) > 3:
        close(starts[-1] - starts[-2], lc["cases"][0]["period_s"], 1e-6, "lugre: simulate's last period = cycle's")

print("%d passed, %d failed" % (passed, failed))
sys.exit(1 if failed else 0)
