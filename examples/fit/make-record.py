#!/usr/bin/env python3
"""Writes examples/fit/record.csv, the synthetic record of the README's fit example.

The "rig" is the 10-element lumped string of examples/fit/truth.ini (mu_S 0.8, mu_K 0.5,
damping ratio 0.1) run by `stickslip simulate` from rest for 14 s at 1 kHz. The record keeps
every second sample (500 Hz, so the record's rate differs from the model's 1 kHz), writes the
speeds in rpm and the torques in kN m (as rig exports do), and adds Gaussian noise of a stated
sigma: 2 % of each channel's range over the record, from Python's random with seed 14.
Run from the repository's root after building: python3 examples/fit/make-record.py
"""
import csv
import os
import random
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
SIGMA = 0.02  # of each channel's range
RPM = 60.0 / (2.0 * 3.141592653589793)  # rad/s -> rpm


def main():
    program = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "build", "stickslip")
    with tempfile.TemporaryDirectory() as tmp:
        sim = os.path.join(tmp, "truth.csv")
        subprocess.run([program, "simulate", "-c", os.path.join(HERE, "truth.ini"), "--duration", "14",
                        "--dt", "0.001", "-o", sim], check=True)
        with open(sim, newline="") as f:
            rows = list(csv.DictReader(f))
    # one row per time (an event's second row stands), then every second millisecond
    by_time = {}
    for r in rows:
        by_time[round(float(r["t_s"]), 9)] = r
    keep = [by_time[t] for t in sorted(by_time) if abs(t * 500.0 - round(t * 500.0)) < 1e-6]
    channels = [("drive_speed_rad_s", "drive_speed[rpm]", RPM), ("bit_speed_rad_s", "bit_speed[rpm]", RPM),
                ("surface_torque_Nm", "surface_torque[kN.m]", 1e-3)]
    rng = random.Random(14)
    sigma = {}
    for src, _, scale in channels:
        v = [float(r[src]) * scale for r in keep]
        sigma[src] = SIGMA * (max(v) - min(v))
    out = os.path.join(HERE, "record.csv")
    with open(out, "w", newline="") as f:
        f.write("# synthetic record: examples/fit/truth.ini, 500 Hz, Gaussian noise sigma = 2 % of each range\n")
        f.write("t[s]," + ",".join(h for _, h, _ in channels) + "\n")
        for r in keep:
            vals = [float(r[src]) * scale + rng.gauss(0.0, sigma[src]) for src, _, scale in channels]
            f.write("%.3f," % float(r["t_s"]) + ",".join("%.6g" % v for v in vals) + "\n")
    print("wrote %s (%d rows)" % (out, len(keep)))


if __name__ == "__main__":
    main()
