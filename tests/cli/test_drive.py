#!/usr/bin/env python3
"""End-to-end tests of `stickslip drive` (issue 13), the top drive's
impedance Z and reflection coefficient r = (zeta - Z) / (zeta + Z).

usage: test_drive.py STICKSLIP_BINARY SOURCE_DIR

  - every row of `drive --json` equals the closed form computed here from
    the JSON's own kp, ki, J and zeta (PI: Z = kp + i (omega J - ki / omega);
    torque: Z = i omega J, |r| = 1; speed: r = -1), to 1e-12 relative, on
    the paper's case as a lumped string, on examples/navarro-lopez-cortes.ini
    ([chain], zeta = sqrt(k0 J1)) as given (torque) and with a PI drive;
  - the first modes are those `params --json` reports (lumped:
    natural_frequencies_rad_s, drive held and bit free; distributed: 2 pi /
    period_s), and the default range is 0.01 Hz to 10 times the first mode
    in 200 log-spaced points;
  - the default (soft) tuning matches the string at its first mode: kp =
    zeta, ki = J w1^2, |r| < 1e-9 there (lumped and distributed);
  - the text names the controller and prints a table of about 20 rows;
  - --image writes an SVG with both panels' labels and the modes'.
Prints failed checks and "N passed, M failed"; exits non-zero on failure.
"""
import cmath
import json
import math
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from clitest import SRC, check, finish, run  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "plot"))
from svg_page import SvgPage  # noqa: E402

NAVARRO = os.path.join(SRC, "examples", "navarro-lopez-cortes.ini")
LUMPED_PI = ["--model", "lumped", "-s", "drive.mode=pi", "-s", "drive.inertia=2900"]


def close(got, want, scale, what, rel=1e-12):
    ok = got is not None and abs(got - want) <= rel * scale
    check(ok, f"{what}: got {got}, want {want} (scale {scale})")


def check_rows(doc, what):
    """Every row against the closed form of the document's own drive."""
    mode, zeta = doc["drive_mode"], doc["string_impedance_Nms_per_rad"]
    kp, ki, J = doc["drive_kp_Nms_per_rad"], doc["drive_ki_Nm_per_rad"], doc["drive_inertia_kg_m2"]
    for p in doc["points"]:
        f, w = p["frequency_hz"], p["omega_rad_s"]
        close(w, 2.0 * math.pi * f, w, f"{what}: omega = 2 pi f", 1e-15)
        if mode == "speed":
            check(p["impedance_re_Nms_per_rad"] is None and p["impedance_ratio"] is None,
                  f"{what}: speed drive, Z infinite (null) at {f} Hz")
            check(p["reflection_re"] == -1.0 and p["reflection_im"] == 0.0 and p["reflection_magnitude"] == 1.0,
                  f"{what}: speed drive r = -1 at {f} Hz: {p}")
            continue
        if mode == "ztorque":
            # (i w J + C) / (1 + C k F / zeta), C = kp + ki / (i w), F = HP LP (corners 2 pi / T)
            s = 1j * w
            c = kp + ki / s
            wh, wl = 2 * math.pi / doc["ztorque_highpass_s"], 2 * math.pi / doc["ztorque_lowpass_s"]
            f_hl = s / (s + wh) * wl / (s + wl)
            z = (J * s + c) / (1 + c * doc["ztorque_gain"] * f_hl / zeta)
        elif mode == "pi":
            z = complex(kp, w * J - ki / w)
        else:
            z = complex(0.0, w * J)
        r = (zeta - z) / (zeta + z)
        rel = 1e-11 if mode == "ztorque" else 1e-12  # complex division in two orders
        close(p["impedance_re_Nms_per_rad"], z.real, abs(z), f"{what}: Re Z at {f} Hz", rel)
        close(p["impedance_im_Nms_per_rad"], z.imag, abs(z), f"{what}: Im Z at {f} Hz", rel)
        close(p["impedance_ratio"], abs(z) / zeta, abs(z) / zeta, f"{what}: |Z|/zeta at {f} Hz")
        close(p["reflection_re"], r.real, 1.0, f"{what}: Re r at {f} Hz")
        close(p["reflection_im"], r.imag, 1.0, f"{what}: Im r at {f} Hz")
        close(p["reflection_magnitude"], abs(r), 1.0, f"{what}: |r| at {f} Hz")
        close(p["reflection_phase_deg"], math.degrees(cmath.phase(r)), 180.0, f"{what}: arg r at {f} Hz", 1e-11)
        if mode == "torque":
            check(p["reflection_magnitude"] == 1.0, f"{what}: a free inertia reflects all: |r| = {p['reflection_magnitude']}")


def drive_json(*args):
    out = run("drive", "--json", *args)
    try:
        return json.loads(out)
    except ValueError:
        check(False, f"drive --json {args}: not JSON: {out[:200]}")
        return None


def test_closed_forms():
    doc = drive_json(*LUMPED_PI, "-s", "drive.kp=500", "-s", "drive.ki=2000")
    if doc:
        check(doc["drive_mode"] == "pi" and doc["drive_kp_Nms_per_rad"] == 500 and doc["drive_ki_Nm_per_rad"] == 2000,
              f"given gains: {doc['drive_kp_Nms_per_rad']}, {doc['drive_ki_Nm_per_rad']}")
        check_rows(doc, "paper lumped, given PI")
    doc = drive_json("-c", NAVARRO)
    if doc:
        check(doc["drive_mode"] == "torque" and doc["drive_inertia_kg_m2"] == 930, "navarro: torque drive on J_r")
        close(doc["string_impedance_Nms_per_rad"], math.sqrt(698.063 * 2782.25), 1.0e3, "navarro: zeta = sqrt(k0 J1)")
        check_rows(doc, "navarro, torque")
    doc = drive_json("-c", NAVARRO, "-s", "drive.mode=pi", "-s", "drive.rpm=60", "-s", "drive.kp=2000",
                     "-s", "drive.ki=300", "--from", "0.001", "--to", "50", "--points", "57")
    if doc:
        check(len(doc["points"]) == 57, f"--points 57: {len(doc['points'])}")
        close(doc["points"][0]["frequency_hz"], 0.001, 0.001, "--from", 1e-15)
        close(doc["points"][-1]["frequency_hz"], 50.0, 50.0, "--to", 1e-15)
        check_rows(doc, "navarro, PI")
    doc = drive_json(*LUMPED_PI, "-s", "drive.mode=ztorque", "-s", "drive.ztorque_gain=0.6",
                     "-s", "drive.ztorque_highpass=40", "-s", "drive.ztorque_lowpass=0.02", "--to", "200")
    if doc:
        check(doc["drive_mode"] == "ztorque" and doc["ztorque_gain"] == 0.6 and doc["ztorque_highpass_s"] == 40
              and doc["ztorque_lowpass_s"] == 0.02, f"ztorque's filters in the JSON: {doc.get('ztorque_gain')}")
        check_rows(doc, "paper lumped, ZTorque")
        # a stiff inner loop: between the corners (0.025 and 50 Hz) Z ~ zeta / k, |r| ~ (1 - 1/k) / (1 + 1/k) = 0.25 at k = 0.6
        fm = doc["first_mode"]
        check(abs(fm["reflection_magnitude"] - 0.25) < 0.05, f"ZTorque k = 0.6 at the first mode: |r| {fm}")
    doc = drive_json()
    if doc:
        check(doc["string_model"] == "pendulum" and doc["drive_mode"] == "speed", "the pendulum: a speed drive")
        check_rows(doc, "pendulum")


def test_first_modes_and_soft_tuning():
    params = json.loads(run("params", "--json", *LUMPED_PI))
    doc = drive_json(*LUMPED_PI)
    if doc:
        check(doc["natural_frequencies_rad_s"] == params["lumped"]["natural_frequencies_rad_s"],
              f"lumped modes {doc['natural_frequencies_rad_s']} vs params {params['lumped']['natural_frequencies_rad_s']}")
        w1 = doc["natural_frequencies_rad_s"][0]
        check(len(doc["points"]) == 200, f"default 200 points: {len(doc['points'])}")
        close(doc["points"][0]["frequency_hz"], 0.01, 0.01, "default --from 0.01 Hz", 1e-15)
        close(doc["points"][-1]["frequency_hz"], 10 * w1 / (2 * math.pi), w1, "default --to 10 f1", 1e-15)
        check(doc["drive_kp_Nms_per_rad"] == doc["string_impedance_Nms_per_rad"], "soft tuning: kp = zeta")
        close(doc["drive_ki_Nm_per_rad"], doc["drive_inertia_kg_m2"] * w1 * w1, doc["drive_ki_Nm_per_rad"],
              "soft tuning: ki = J w1^2")
        check(doc["drive_inertia_kg_m2"] == params["lumped"]["drive_inertia_kg_m2"], "J as params gives it")
        close(doc["first_mode"]["omega_rad_s"], w1, w1, "first mode", 0.0)
        check(doc["first_mode"]["reflection_magnitude"] < 1e-9,
              f"soft tuning: |r| = {doc['first_mode']['reflection_magnitude']} at the first mode")
    dist = ["--model", "distributed", "-s", "drive.mode=pi", "-s", "drive.inertia=2900"]
    params = json.loads(run("params", "--json", *dist))
    doc = drive_json(*dist, "--points", "20")
    if doc:
        w1 = doc["natural_frequencies_rad_s"][0]
        close(w1, 2 * math.pi / params["distributed"]["period_s"], w1, "distributed first mode = 2 pi / period_s")
        check(doc["drive_kp_Nms_per_rad"] == params["distributed"]["drive_kp_Nms_per_rad"], "distributed kp as params")
        check(doc["first_mode"]["reflection_magnitude"] < 1e-9,
              f"distributed soft tuning: |r| = {doc['first_mode']['reflection_magnitude']}")
        check_rows(doc, "distributed, soft PI")
    # frequencies stay in Hz and rad/s under field units
    field = drive_json(*LUMPED_PI, "--units", "field", "--points", "20")
    if field:
        check("natural_frequencies_rad_s" in field and "omega_rad_s" in field["points"][0], "--units field: rad/s kept")


def test_text():
    out = run("drive", *LUMPED_PI)
    lines = out.splitlines()
    check(any(l.split()[:2] == ["controller", "pi"] for l in lines if l.strip()), "text names the controller")
    for word in ("string impedance zeta", "drive inertia J", "kp", "ki", "first modes", "at the first mode"):
        check(any(l.strip().startswith(word) for l in lines), f"text has '{word}'")
    table = [l for l in lines if l.strip() and l.split()[0].replace(".", "").replace("e-", "").isdigit()]
    check(18 <= len(table) <= 22, f"about 20 table rows: {len(table)}")


def test_image():
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "drive.svg")
        out = run("drive", *LUMPED_PI, "--image", path)
        check(out.startswith("Top drive"), "--image also prints the text")
        svg = SvgPage(path)
        check(svg.ok, f"the SVG reads: {getattr(svg, 'error', '')}")
        if svg.ok:
            texts = svg.text_list()
            check("reflection |r|" in texts, f"|r| panel labelled: {texts}")
            check(any(t.startswith("impedance |Z| / ") for t in texts), "|Z|/zeta panel labelled")
            check("frequency f [Hz]" in texts, "frequency axis labelled")
            check(any(t.startswith("mode 1, ") for t in texts) and any(t.startswith("mode 3, ") for t in texts),
                  "the first modes labelled")
            check(any("PI controller" in t for t in texts), "title names the controller")
            check(any("the paper's case" in t and "lumped" in t for t in texts), "caption names the case")


test_closed_forms()
test_first_modes_and_soft_tuning()
test_text()
test_image()
finish()
