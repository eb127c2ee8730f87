#!/usr/bin/env python3
"""The top drive's controllers (issue 13, docs/control.md), end to end.

usage: test_control.py STICKSLIP SOURCE_DIR

SoftSpeed, the soft PI with its target explicit: its gains are the closed
form kp = a Z, ki = J_td (2 pi f)^2 computed here from params' own Z and
drive inertia, so that the drive is the pure damper a Z at f (its reactance
w J_td - ki/w vanishes there) and reflects (1 - a)/(1 + a) of a torsional
wave; and it cures stick-slip that the stiff drive shows: the paper's string
lumped in 20 elements under a PI drive of 500 kg m^2 at 60 rpm, mu_S 0.72 to
0.81, is proven stick-slip under drive.tuning = stiff (SSI above 1) and
proven sliding under drive.tuning = softspeed and under drive.mode = ztorque
(the verdicts of docs/lumped.md: a proven cycle, a sliding certificate), and
ZTorque with k = 0 is the stiff PI's cycle. A measured drive speed
(examples/measured-drive.ini): the simulated drive speed is the recorded one
of examples/startup-speed.csv, interpolated here; it has no verdict, a window
measures it.
"""
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from clitest import SRC, check, finish, run  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "plot"))
from svg_page import SvgPage  # noqa: E402

CASE = ["--model", "lumped", "--elements", "20", "-s", "drive.mode=pi", "-s", "drive.inertia=500",
        "-s", "drive.rpm=60"]


def main():
    # the gains: soft at the string's first mode, softspeed at 0.25 Hz with a = 0.5
    doc = json.loads(run("params", "--json", *CASE))
    soft, top = doc["lumped"], doc["section_list"][0]
    # Z = J_p sqrt(G rho) of the top section, J_p = pi (D^4 - d^4) / 32
    z = math.pi * (top["od_m"] ** 4 - top["id_m"] ** 4) / 32 * math.sqrt(top["shear_modulus_Pa"] * top["density_kg_m3"])
    w1 = soft["natural_frequencies_rad_s"][0]
    j = soft["drive_inertia_kg_m2"]
    check(abs(soft["drive_kp_Nms_per_rad"] - z) <= 1e-12 * z, f"soft: kp = Z ({soft['drive_kp_Nms_per_rad']} vs {z})")
    check(abs(soft["drive_ki_Nm_per_rad"] - j * w1 ** 2) <= 1e-12 * j * w1 ** 2,
          f"soft: ki = J_td w1^2 ({soft['drive_ki_Nm_per_rad']} vs {j * w1 ** 2})")
    tuned = json.loads(run("params", "--json", *CASE, "-s", "drive.tuning=softspeed",
                           "-s", "drive.tune_frequency=0.25 Hz", "-s", "drive.impedance_fraction=0.5"))["lumped"]
    wt = 2 * math.pi * 0.25
    kp, ki = tuned["drive_kp_Nms_per_rad"], tuned["drive_ki_Nm_per_rad"]
    check(abs(kp - 0.5 * z) <= 1e-12 * z, f"softspeed: kp = a Z ({kp} vs {0.5 * z})")
    check(abs(ki - j * wt ** 2) <= 1e-12 * j * wt ** 2, f"softspeed: ki = J_td w_t^2 ({ki} vs {j * wt ** 2})")
    reactance = wt * j - ki / wt
    check(abs(reactance) <= 1e-12 * wt * j, f"softspeed: the drive is a pure damper at 0.25 Hz ({reactance})")
    r = (z - kp) / (z + kp)
    check(abs(r - 1 / 3) < 1e-12, f"softspeed a = 0.5 reflects 1/3 of a wave at 0.25 Hz ({r})")
    # the distributed string takes the same rule: examples/deviated-well.ini's drive inertia and top pipe
    import configparser
    well = os.path.join(SRC, "examples", "deviated-well.ini")
    ini = configparser.ConfigParser(inline_comment_prefixes=(";", "#"))
    ini.read(well)
    jd = float(ini["drive"]["inertia"])
    d = json.loads(run("params", "--json", "-c", well, "-s", "drive.tuning=softspeed", "-s",
                       "drive.tune_frequency=0.3"))
    top = d["section_list"][0]
    zd = math.pi * (top["od_m"] ** 4 - top["id_m"] ** 4) / 32 * math.sqrt(top["shear_modulus_Pa"] * top["density_kg_m3"])
    kp_d, ki_d = d["distributed"]["drive_kp_Nms_per_rad"], d["distributed"]["drive_ki_Nm_per_rad"]
    check(abs(kp_d - zd) <= 1e-12 * zd, f"distributed softspeed: kp = Z of the top pipe ({kp_d} vs {zd})")
    want = jd * (2 * math.pi * 0.3) ** 2
    check(abs(ki_d - want) <= 1e-12 * want, f"distributed softspeed: ki = J_td (2 pi 0.3 Hz)^2 ({ki_d} vs {want})")
    # a measured drive speed (examples/measured-drive.ini reads examples/startup-speed.csv, in rpm):
    # the simulated drive speed is the record, linear between its rows, the last held
    import csv
    import io
    import subprocess
    rec = []
    with open(os.path.join(SRC, "examples", "startup-speed.csv")) as f:
        for row in csv.reader(line for line in f if not line.startswith("#")):
            if row and row[0] != "time[s]":
                rec.append((float(row[0]), float(row[1]) * 2 * math.pi / 60))

    def recorded(t):
        for (t0, w0), (t1, w1) in zip(rec, rec[1:]):
            if t0 <= t <= t1:
                return w0 + (w1 - w0) * (t - t0) / (t1 - t0)
        return rec[-1][1]
    ini = os.path.join(SRC, "examples", "measured-drive.ini")
    out = run("simulate", "-c", ini, "--duration", "90", "--dt", "0.25")
    rows = list(csv.DictReader(io.StringIO(out)))
    off = max(abs(float(r["drive_speed_rad_s"]) - recorded(float(r["t_s"]))) for r in rows)
    check(len(rows) > 360 and off <= 1e-12 * 4 * math.pi, f"measured: the drive speed is the record ({off} rad/s off)")
    check(any(r["phase"] != "stick" for r in rows), "measured: the bit breaks away on the ramp")
    p = subprocess.run([sys.argv[1], "cycle", "-c", ini], capture_output=True, text=True)
    check(p.returncode == 2 and "no limit cycle to prove" in p.stderr, f"measured: no verdict ({p.stderr.strip()})")
    window = run("cycle", "-c", ini, "-s", "run.duration=80", "-s", "run.settle=50")
    check("fixed window" in window, "measured: a window measures it")
    # a start-up after a connection (examples/startup.ini's [schedule]): the set point column is
    # the schedule (0 to 120 rpm over 10 s, then held), the bit off bottom until 30 s (no
    # friction), the weight on from 30 s to 40 s (mu_k W Rbar, W to 160 kN: 5760 N m)
    ini = os.path.join(SRC, "examples", "startup.ini")
    out = run("simulate", "-c", ini, "--duration", "60", "--dt", "0.5")
    rows = list(csv.DictReader(io.StringIO(out)))
    w120 = 120 * 2 * math.pi / 60
    off = max(abs(float(r["set_point_rad_s"]) - w120 * min(float(r["t_s"]) / 10.0, 1.0)) for r in rows)
    check(off <= 1e-12 * w120, f"startup: the set point column is the schedule's ramp ({off} rad/s off)")
    early = [r for r in rows if float(r["t_s"]) < 30.0]
    check(early and all(float(r["friction_torque_Nm"]) == 0.0 for r in early if r["phase"] != "stick"),
          "startup: no bit friction off bottom")
    late = [r for r in rows if float(r["t_s"]) >= 55.0 and r["phase"] == "slip"]
    check(late and all(abs(float(r["friction_torque_Nm"]) - 0.5 * 160e3 * 0.072) <= 1e-9 * 5760 for r in late),
          "startup: mu_k W Rbar on bottom, 5760 N m")
    p = subprocess.run([sys.argv[1], "cycle", "-c", ini], capture_output=True, text=True)
    check(p.returncode == 2 and "no limit cycle to prove" in p.stderr, f"startup: no verdict ({p.stderr.strip()})")
    # the figure shows the set point beside the drive speed
    import tempfile
    with tempfile.TemporaryDirectory() as tmp:
        svg = os.path.join(tmp, "s.svg")
        run("plot", "-c", ini, "--duration", "60", "--what", "drive-speed", "-o", svg)
        texts = SvgPage(svg).text_list()
        check("dashed: set point" in texts, f"startup: the drive-speed figure draws the set point ({texts})")
        run("plot", "--model", "lumped", "--elements", "6", "--duration", "5", "--what", "drive-speed", "-o", svg)
        texts = SvgPage(svg).text_list()
        check("dashed: set point" not in texts, "a speed drive's set point is its speed: not drawn twice")
    # the cure: stiff shows stick-slip, softspeed and ZTorque slide (ZTorque on both paths: the
    # exact one, and CVODE with its certificate)
    mus = "0.72 0.75 0.78 0.81"
    verdicts = {}
    drives = {"stiff": ["-s", "drive.tuning=stiff"], "softspeed": ["-s", "drive.tuning=softspeed"],
              "ztorque": ["-s", "drive.mode=ztorque"],
              "ztorque-cvode": ["-s", "drive.mode=ztorque", "-s", "solver.method=cvode"]}
    for name, keys in drives.items():
        doc = json.loads(run("cycle", "--json", *CASE, *keys, "-s", "friction.mu_s=" + mus))
        verdicts[name] = [(c["mu_s"], c["verdict"], c["ssi_speed"]) for c in doc["cases"]]
    for k, (mu, v_stiff, ssi_stiff) in enumerate(verdicts["stiff"]):
        check(v_stiff == "stick-slip" and ssi_stiff > 1.0,
              f"mu_S = {mu}: the stiff drive shows stick-slip (verdict {v_stiff}, SSI {ssi_stiff})")
        for name in ("softspeed", "ztorque", "ztorque-cvode"):
            _, v, ssi = verdicts[name][k]
            check(v == "sliding", f"mu_S = {mu}: {name} slides (verdict {v}, SSI {ssi})")
    # ZTorque's inner loop is the stiff PI: with k = 0 it shows the stiff drive's cycle
    doc = json.loads(run("cycle", "--json", *CASE, "-s", "drive.mode=ztorque", "-s", "drive.ztorque_gain=0",
                         "-s", "friction.mu_s=" + mus))
    for (mu, v, ssi), c in zip(verdicts["stiff"], doc["cases"]):
        check(c["verdict"] == v and abs(c["ssi_speed"] - ssi) <= 1e-6 * ssi,
              f"mu_S = {mu}: ZTorque with k = 0 is the stiff PI (SSI {c['ssi_speed']} vs {ssi})")
    finish()


if __name__ == "__main__":
    main()
