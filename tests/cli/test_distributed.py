#!/usr/bin/env python3
"""End-to-end tests of the distributed string (issue 11) through the CLI.

usage: test_distributed.py STICKSLIP_BINARY SOURCE_DIR

Values from elsewhere:
- a straight hole inclined at alpha from the surface: the soft-string
  contact force is w sin(alpha) per metre, so `params` must give the
  break-off torque mu_s w sin(alpha) r_o L, the rotating torque
  mu_k w sin(alpha) r_o L, the twist mu_s w sin(alpha) r_o L^2 / (2 G J_p)
  (to the grid's O(dx / L)) and the period 4L/c; a steady rotation under a
  speed drive with drag k_v has the surface torque
  mu_k w sin(alpha) r_o L + k_v L phi (to 1e-9);
- off-bottom start-up of examples/deviated-well.ini under a speed drive:
  with the published stick band (contact.stick_speed = 1 rad/s, Aarsnes &
  Shor 2018) the motor torque breaks the string free at about tau_m and
  then swings by about 2 tau_m (1 - mu_k/mu_s), within 15 % (their estimate
  is quasi-static: it leaves out the drive's own wave, Z phi, 6 % of tau_m
  here, and the overshoot of the release); with the exact set-valued law
  the cells above the break-free front slide at mu_k, so the peak stays
  between the rotating torque and tau_m;
- a vertical well with friction only at the bit: the lumped string of
  issue 6 (string.mass_damping alpha) converges on the distributed one
  (viscous drag alpha rho J_p, bit.damping alpha J_bit) as elements are
  added: period and stick fraction, under the Coulomb law (exact path)
  and the exponential law (CVODE against the distributed bit's
  Runge-Kutta);
- `map` cells are `cycle`'s windows on the same cell, bit for bit, and
  `critical --param drive.rpm` finds one boundary with windows either side
  that stick and do not as it says;
- simulate --profile: one row per node and time, the profile's torque at
  md 0 the history's surface torque at that time.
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

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from clitest import BIN, SRC, check, finish, run  # noqa: E402

G, RHO, MUD, GRAV = 80e9, 7850.0, 1200.0, 9.80665
OD, ID, L = 0.1397, 0.1214, 3000.0
ALPHA = math.radians(35.0)
MU_S, MU_K = 0.4, 0.25


INCLINED = f"""[string]
model = distributed
cell_length = 5
[section.1]
length = {L}
od = {OD}
id = {ID}
[mud]
density = {MUD}
[contact]
mu_s = {MU_S}
mu_k = {MU_K}
[survey.1]
md = 0
inc = 35
[survey.2]
md = {L}
inc = 35
[bit]
on_bottom = false
[drive]
rpm = 30
"""
WORK = tempfile.mkdtemp(prefix="test_distributed_")


def inclined(extra=()):
    """A straight hole at ALPHA from the surface, one pipe, off bottom."""
    path = os.path.join(WORK, "inclined.ini")
    with open(path, "w") as f:
        f.write(INCLINED)
    return ["-c", path, *extra]


def closed_forms():
    area = math.pi / 4 * (OD ** 2 - ID ** 2)
    w = (RHO - MUD) * GRAV * area
    r = OD / 2
    Jp = math.pi * (OD ** 4 - ID ** 4) / 32
    return w * math.sin(ALPHA), r, Jp


def rel(a, b):
    return abs(a - b) / abs(b)


def test_params_closed_forms():
    n, r, Jp = closed_forms()
    d = json.loads(run("params", "--json", *inclined()))["distributed"]
    check(rel(d["breakoff_torque_Nm"], MU_S * n * r * L) < 1e-9,
          f"break-off torque {d['breakoff_torque_Nm']} vs mu_s w sin(a) r L = {MU_S * n * r * L}")
    check(rel(d["rotating_torque_Nm"], MU_K * n * r * L) < 1e-9,
          f"rotating torque {d['rotating_torque_Nm']} vs mu_k w sin(a) r L = {MU_K * n * r * L}")
    twist = MU_S * n * r * L ** 2 / (2 * G * Jp)
    check(rel(d["breakoff_twist_rad"], twist) < 2 * d["cell_max_m"] / L,
          f"break-off twist {d['breakoff_twist_rad']} vs mu_s w sin(a) r L^2 / 2GJ = {twist}")
    c = math.sqrt(G / RHO)
    check(rel(d["period_uniform_s"], 4 * L / c) < 1e-12, f"4L/c {d['period_uniform_s']}")
    check(rel(d["period_s"], 4 * L / c) < 1e-9, f"transcendental period {d['period_s']} vs 4L/c {4 * L / c}")
    check(rel(d["torque_swing_Nm"], 2 * MU_S * n * r * L * (1 - MU_K / MU_S)) < 1e-9, "torque swing")


def test_section_coefficients():
    """section.N.mu_s / mu_k over [contact]: two pipes in the inclined hole, each its own pair."""
    n, r, _ = closed_forms()
    text = INCLINED.replace(f"length = {L}\n", f"length = {L / 2}\nmu_s = 0.6\nmu_k = 0.3\n", 1)
    text = text.replace("[mud]", f"[section.2]\nlength = {L / 2}\nod = {OD}\nid = {ID}\n[mud]", 1)
    path = os.path.join(WORK, "sections.ini")
    with open(path, "w") as f:
        f.write(text)
    d = json.loads(run("params", "--json", "-c", path))["distributed"]
    want_s = (0.6 + MU_S) * n * r * L / 2
    want_k = (0.3 + MU_K) * n * r * L / 2
    check(rel(d["breakoff_torque_Nm"], want_s) < 1e-9, f"per-section break-off {d['breakoff_torque_Nm']} vs {want_s}")
    check(rel(d["rotating_torque_Nm"], want_k) < 1e-9, f"per-section rotating {d['rotating_torque_Nm']} vs {want_k}")
    check(rel(d["torque_swing_Nm"], 2 * (want_s - want_k)) < 1e-9, "per-section swing 2 (tau_m - tau_k)")


def history(args, duration, dt):
    out = run("simulate", *args, "--duration", str(duration), "--dt", str(dt))
    return list(csv.DictReader(io.StringIO(out)))


def test_steady_rotation():
    n, r, Jp = closed_forms()
    kv = 3.0 * RHO * Jp  # transients decay at k_v / (rho J_p) = 3 /s
    phi = 30 * 2 * math.pi / 60
    rows = history(inclined(["-s", f"string.viscous_drag={kv!r}", "-s", "drive.mode=speed"]), 20, 0.5)
    want = MU_K * n * r * L + kv * L * phi
    got = float(rows[-1]["surface_torque_Nm"])
    check(rel(got, want) < 1e-9, f"steady surface torque {got} vs mu_k w sin(a) r L + k_v L phi = {want}")
    check(abs(float(rows[-1]["bit_speed_rad_s"]) - phi) < 1e-9 * phi, "steady bit speed is the drive's")


def test_off_bottom_startup():
    ex = os.path.join(SRC, "examples", "deviated-well.ini")
    d = json.loads(run("params", "--json", "-c", ex, "-s", "drive.mode=speed"))["distributed"]
    tau_m, rotating, swing = d["breakoff_torque_Nm"], d["rotating_torque_Nm"], d["torque_swing_Nm"]

    def torques(extra):
        rows = history(["-c", ex, "-s", "drive.mode=speed", *extra], 80, 0.005)
        return [(float(x["t_s"]), float(x["drive_torque_Nm"])) for x in rows]

    band = torques(["-s", "contact.stick_speed=1"])
    peak = max(tq for t, tq in band if t < 40)
    check(1.0 <= peak / tau_m <= 1.15, f"band law: break-free peak {peak} vs tau_m {tau_m}")
    late = [tq for t, tq in band if t > 40]
    check(abs((max(late) - min(late)) / swing - 1) < 0.15,
          f"band law: swing {max(late) - min(late)} vs 2 tau_m (1 - mu_k/mu_s) = {swing}")
    # cycle's window under the example's PI drive: the band keeps sticking after 30 s, the exact law
    # does not (its cells are all free from about 9 s on, as the profiles show)
    band_cycle = json.loads(run("cycle", "--json", "-c", ex, "-s", "contact.stick_speed=1", "--duration", "60",
                                "--settle", "30"))
    exact_cycle = json.loads(run("cycle", "--json", "-c", ex, "--duration", "60", "--settle", "30"))
    check(band_cycle["cases"][0]["stick_slip"] is True and band_cycle["cases"][0]["breakaways"] > 3,
          "band law: stick-slip over the window")
    check(exact_cycle["cases"][0]["stick_slip"] is False and exact_cycle["cases"][0]["stick_fraction"] == 0,
          "exact law under the PI drive: no stick after 30 s")
    exact = torques([])
    peak = max(tq for t, tq in exact if t < 40)
    check(rotating < peak < tau_m, f"exact law: peak {peak} between the rotating {rotating} and tau_m {tau_m}")


def stick_slip_of(rows, after):
    t = [float(x["t_s"]) for x in rows]
    ph = [x["phase"] for x in rows]
    brk = [t[i] for i in range(1, len(t)) if ph[i - 1] == "stick" and ph[i] != "stick" and t[i] > after]
    a, b = brk[0], brk[-1]
    span = [i for i in range(len(t)) if a <= t[i] < b]
    return (b - a) / (len(brk) - 1), sum(ph[i] == "stick" for i in span) / len(span)


def test_lumped_convergence():
    alpha, jb = 0.5, 50.0
    jp = math.pi * (OD ** 4 - ID ** 4) / 32
    path = os.path.join(WORK, "vertical.ini")
    with open(path, "w") as f:
        f.write(f"[section.1]\nlength = 1000\nod = {OD}\nid = {ID}\n[bit]\nradius = 0.1\nwob = 100000\n"
                f"inertia = {jb}\n[friction]\nmu_s = 0.8\nmu_k = 0.5\n[drive]\nrpm = 20\n[damping]\nratio = 0\n")
    base = ["-c", path]
    # the distributed string's period to a step: samples every step over 40 cycles
    rows = history([*base, "--model", "distributed", "-s", "string.cell_length=10",
                    "-s", f"string.viscous_drag={alpha * RHO * jp!r}", "-s", f"bit.damping={alpha * jb!r}"], 150, 1e-9)
    period, stuck = stick_slip_of(rows, 60)
    # cycle's window on the same string measures the same, to its 1 ms samples
    w = json.loads(run("cycle", "--json", *base, "--model", "distributed", "-s", "string.cell_length=10",
                       "-s", f"string.viscous_drag={alpha * RHO * jp!r}", "-s", f"bit.damping={alpha * jb!r}",
                       "--duration", "150", "--settle", "60"))
    wc = w["cases"][0]
    check(w["measure"] == "window" and wc["stick_slip"] is True, f"distributed cycle: {w['measure']}, {wc['stick_slip']}")
    check(abs(wc["period_s"] - period) < 2e-3, f"distributed cycle period {wc['period_s']} vs simulate {period}")
    check(abs(wc["stick_fraction"] - stuck) < 2e-3, f"distributed cycle stick fraction {wc['stick_fraction']} vs {stuck}")
    errors = []
    for e in (25, 50, 200):
        c = json.loads(run("cycle", "--json", *base, "--model", "lumped", "--elements", str(e),
                           "-s", f"string.mass_damping={alpha}"))["cases"][0]
        check(c["verdict"] == "stick-slip", f"lumped {e}: {c['verdict']}")
        errors.append((rel(c["period_s"], period), abs(c["stick_fraction"] - stuck)))
    print("lumped vs distributed, 25/50/200 elements: period", ["%.2g" % p for p, _ in errors],
          "stick fraction", ["%.2g" % s for _, s in errors])
    check(errors[0][0] > errors[1][0] > errors[2][0], f"lumped period converges on the distributed: {errors}")
    check(errors[2][0] < 1e-3, f"200 elements: period within 1e-3 of the distributed ({errors[2][0]})")
    check(errors[2][1] < 2e-3, f"200 elements: stick fraction within 2e-3 ({errors[2][1]})")

    # the exponential (Stribeck) law at the bit: the lumped string's CVODE path converges on the
    # distributed string's Runge-Kutta bit as well
    law = ["-s", "friction.law=exponential", "-s", "friction.stribeck_speed=2"]
    rows = history([*base, *law, "--model", "distributed", "-s", "string.cell_length=10",
                    "-s", f"string.viscous_drag={alpha * RHO * jp!r}", "-s", f"bit.damping={alpha * jb!r}"], 150, 1e-9)
    period, stuck = stick_slip_of(rows, 60)
    errors = []
    for e in (25, 50):
        c = json.loads(run("cycle", "--json", *base, *law, "--model", "lumped", "--elements", str(e),
                           "-s", f"string.mass_damping={alpha}"))["cases"][0]
        check(c["verdict"] == "stick-slip", f"lumped {e}, exponential law: {c['verdict']}")
        errors.append((rel(c["period_s"], period), abs(c["stick_fraction"] - stuck)))
    print("exponential law, lumped vs distributed, 25/50 elements: period", ["%.2g" % p for p, _ in errors])
    check(errors[0][0] > errors[1][0] and errors[1][0] < 2e-3,
          f"exponential law: the lumped period converges on the distributed ({errors})")
    check(errors[1][1] < 2e-3, f"exponential law, 50 elements: stick fraction within 2e-3 ({errors[1][1]})")


WINDOWED = f"""[string]
model = distributed
cell_length = 20
[section.1]
length = 1000
od = {OD}
id = {ID}
[bit]
radius = 0.1
wob = 100000
inertia = 50
damping = 25
[friction]
mu_s = 0.8
mu_k = 0.5
[drive]
rpm = 20
[run]
duration = 40
settle = 20
"""


def test_map_and_critical():
    """map cells are cycle's windows on the same cell; critical's boundary separates windows that
    stick from windows that do not."""
    path = os.path.join(WORK, "windowed.ini")
    with open(path, "w") as f:
        f.write(WINDOWED)
    out = os.path.join(WORK, "map.csv")
    run("map", "-c", path, "--x", "drive.rpm=10:200:3", "--y", "friction.mu_s=0.55:0.9:2", "-o", out)
    cells = list(csv.DictReader(open(out)))
    check(len(cells) == 6 and all(c["measure"] == "window" for c in cells), "map: six window cells")
    sticks = 0
    for c in cells:
        w = json.loads(run("cycle", "--json", "-c", path, "-s", f"drive.rpm={c['drive.rpm']}",
                           "-s", f"friction.mu_s={c['friction.mu_s']}"))["cases"][0]
        check(c["stick_slip"] == ("1" if w["stick_slip"] else "0"), f"map cell {c['drive.rpm']}: stick-slip as cycle's")
        check(float(c["stick_fraction"]) == w["stick_fraction"], f"map cell {c['drive.rpm']}: stick fraction as cycle's")
        if w["stick_slip"]:
            sticks += 1
            check(float(c["period_s"]) == w["period_s"], f"map cell {c['drive.rpm']}: period as cycle's")
    check(0 < sticks < 6, f"the map holds both kinds of cell ({sticks} stick)")
    res = json.loads(run("critical", "--json", "-c", path, "--param", "drive.rpm", "--points", "9"))
    res = res if isinstance(res, list) else [res]
    check(len(res) == 1 and res[0]["value"] is not None, f"critical: one boundary ({res})")
    v, above = res[0]["value"], res[0]["stick_slip_above"]
    # just either side of it (the set is not monotone in rpm: windows far from it may differ)
    for side, rpm in ((above, v * (1 + 1e-9)), (not above, v * (1 - 1e-9))):
        w = json.loads(run("cycle", "--json", "-c", path, "-s", f"drive.rpm={rpm!r}"))["cases"][0]
        check(w["stick_slip"] == side, f"critical: the window at {rpm:.6g} rpm sticks: {w['stick_slip']}, want {side}")


def test_verdicts():
    """cycle, map and critical judge the distributed string by its verdict (docs/distributed.md,
    Verdicts): on the vertical string of test_lumped_convergence the stick-slip cycle's period and
    stick fraction agree with the lumped string's verdict at 200 elements and with a long simulate
    run; a sliding verdict is borne out by a run well past it; map cells are cycle's verdicts."""
    alpha, jb = 0.5, 50.0
    jp = math.pi * (OD ** 4 - ID ** 4) / 32
    path = os.path.join(WORK, "vertical.ini")
    dist = ["-c", path, "--model", "distributed", "-s", "string.cell_length=10",
            "-s", f"string.viscous_drag={alpha * RHO * jp!r}", "-s", f"bit.damping={alpha * jb!r}"]
    lumped = ["-c", path, "--model", "lumped", "--elements", "200", "-s", f"string.mass_damping={alpha}"]
    d = json.loads(run("cycle", "--json", *dist))
    check(d["measure"] == "verdict" and d["model"] == "distributed", f"distributed cycle: {d['measure']}")
    dc = d["cases"][0]
    lc = json.loads(run("cycle", "--json", *lumped))["cases"][0]
    check(dc["verdict"] == "stick-slip" and dc["cycle_breakaways"] == 1, f"20 rpm: {dc['verdict']} k {dc['cycle_breakaways']}")
    check(rel(dc["period_s"], lc["period_s"]) < 1e-3, f"verdict period {dc['period_s']} vs lumped {lc['period_s']}")
    check(abs(dc["stick_fraction"] - lc["stick_fraction"]) < 2e-3,
          f"verdict stick fraction {dc['stick_fraction']} vs lumped {lc['stick_fraction']}")
    rows = history(dist[:], 150, 1e-9)
    period, stuck = stick_slip_of(rows, 60)
    h = 10.0 / math.sqrt(G / RHO)  # the grid's step, s
    check(abs(dc["period_s"] - period) <= 2 * h, f"verdict period {dc['period_s']} vs simulate's mean {period} (2 steps)")
    check(dc["verdict_time_s"] < 150, f"the cycle proven after {dc['verdict_time_s']} s")
    # sliding at 40 rpm, in both models, and no stick in a run well past the proof
    fast = ["-s", "drive.rpm=40"]
    dc = json.loads(run("cycle", "--json", *dist, *fast))["cases"][0]
    lc = json.loads(run("cycle", "--json", *lumped, *fast))["cases"][0]
    check(dc["verdict"] == "sliding" and lc["verdict"] == "sliding", f"40 rpm: {dc['verdict']}, lumped {lc['verdict']}")
    t0 = dc["verdict_time_s"]
    rows = history([*dist, *fast], t0 + 100, 1e-3)
    late = [x for x in rows if float(x["t_s"]) > t0]
    check(late and all(x["phase"] != "stick" and float(x["bit_speed_rad_s"]) > 0 for x in late),
          f"sliding proven at {t0:.4g} s: the bit never sticks in the 100 s after it")
    # map cells are cycle's verdicts
    out = os.path.join(WORK, "map_verdicts.csv")
    run("map", *dist, "--x", "drive.rpm=20:40:2", "--y", "friction.mu_s=0.8:0.9:2", "-o", out)
    cells = list(csv.DictReader(open(out)))
    check(len(cells) == 4 and all(c["measure"] == "verdict" for c in cells), "map: four verdict cells")
    for c in cells:
        w = json.loads(run("cycle", "--json", *dist, "-s", f"drive.rpm={c['drive.rpm']}",
                           "-s", f"friction.mu_s={c['friction.mu_s']}"))["cases"][0]
        check(c["verdict"] == w["verdict"], f"map cell {c['drive.rpm']}, {c['friction.mu_s']}: {c['verdict']} vs {w['verdict']}")
        if w["verdict"] == "stick-slip":
            check(float(c["period_s"]) == w["period_s"], f"map cell {c['drive.rpm']}: period as cycle's")
    # the off-bottom example: the start-up's stick-slip ends; sliding proven
    ex = os.path.join(SRC, "examples", "deviated-well.ini")
    e = json.loads(run("cycle", "--json", "-c", ex))["cases"][0]
    check(e["verdict"] == "sliding" and e["breakaways"] >= 1, f"deviated-well example: {e['verdict']}, {e['breakaways']}")


def test_profiles():
    ex = os.path.join(SRC, "examples", "deviated-well.ini")
    with tempfile.TemporaryDirectory() as tmp:
        hist, prof = os.path.join(tmp, "h.csv"), os.path.join(tmp, "p.csv")
        run("simulate", "-c", ex, "--duration", "10", "--dt", "0.01", "-o", hist, "--profile", "2,5.5",
            "--profile-output", prof)
        # simulate's grid: the config's step shortened to divide --dt (cells of 2 m at most)
        cells = sum(math.ceil(x / 2 - 1e-9) for x in (2270, 230))
        h = list(csv.DictReader(open(hist)))
        p = list(csv.DictReader(open(prof)))
        nodes = len(p) // 2
        check(len(p) == 2 * nodes and nodes > cells, f"profile rows {len(p)}: 2 x {nodes} nodes, more than {cells} cells")
        for when in (2.0, 5.5):
            rows = [x for x in p if abs(float(x["t_s"]) - when) < 1e-9]
            md = [float(x["md_m"]) for x in rows]
            check(len(rows) == nodes and md == sorted(md) and md[0] == 0 and abs(md[-1] - 2500) < 1e-9,
                  f"profile at {when}: md from 0 to 2500")
            top = [x for x in h if abs(float(x["t_s"]) - when) < 1e-9][0]
            check(float(rows[0]["torque_Nm"]) == float(top["surface_torque_Nm"]),
                  f"profile at {when}: torque at md 0 is the surface torque")
            check(set(x["stuck"] for x in rows) <= {"0", "1"}, "stuck is 0 or 1")
        stuck_at_2 = sum(x["stuck"] == "1" for x in p[:nodes])
        check(stuck_at_2 > 0, "at 2 s part of the string is still stuck")


def main():
    import shutil
    try:
        run_all()
    finally:
        shutil.rmtree(WORK, ignore_errors=True)
    finish()


def run_all():
    test_params_closed_forms()
    test_section_coefficients()
    test_steady_rotation()
    test_off_bottom_startup()
    test_lumped_convergence()
    test_map_and_critical()
    test_verdicts()
    test_profiles()


main()
