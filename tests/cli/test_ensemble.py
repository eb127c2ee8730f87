#!/usr/bin/env python3
"""End-to-end tests of `stickslip ensemble` (issue 15).

usage: test_ensemble.py STICKSLIP_BINARY SOURCE_DIR

  - the known answer: for the pendulum with mu_S uniform on [a, b] the
    probability of stick-slip is (b - mu_S*) / (b - a), mu_S* the exact
    boundary (`critical --json`); Sobol' points (a (0,1)-sequence in one
    dimension: error at most 2/N) and a Latin hypercube (one point per
    stratum: error at most 1/N) hit it so, pseudo-random points have it in
    their 95 % Wilson interval;
  - an input the pendulum does not use (drive.kp under a speed drive) has
    sensitivity 0, mu_S most of the verdict's variance;
  - normal inputs have the stated mean and sd (Sobol': to 1 %);
  - one thread and two give the same report and the same sample file, byte
    for byte; a killed run resumed gives the same file and report.
Prints failed checks and "N passed, M failed"; exits non-zero on failure.
"""
import json
import math
import os
import signal
import statistics
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from clitest import BIN, check, finish, run  # noqa: E402

A, B = 0.5, 1.0


def ensemble(*args, threads=None):
    env = dict(os.environ)
    if threads:
        env["OMP_NUM_THREADS"] = str(threads)
    p = subprocess.run([BIN, "ensemble", "--quiet", "--json", *args], capture_output=True, text=True, env=env,
                       stdin=subprocess.DEVNULL)
    check(p.returncode == 0, f"ensemble {args}: {p.stderr.strip()}")
    return json.loads(p.stdout) if p.returncode == 0 else {}


def main():
    mu_star = json.loads(run("critical", "--json"))["mu_s"]
    exact = (B - mu_star) / (B - A)
    vary = ["--vary", f"friction.mu_s=uniform:{A}:{B}"]
    n = 4096
    sob = ensemble(*vary, "--samples", str(n))
    check(abs(sob["probability"] - exact) <= 2.0 / n, f"sobol: {sob['probability']} against {exact}")
    lhs = ensemble(*vary, "--samples", str(n), "--design", "lhs", "--seed", "7")
    check(abs(lhs["probability"] - exact) <= 1.0 / n + 1e-12, f"lhs: {lhs['probability']} against {exact}")
    rnd = ensemble(*vary, "--samples", "2000", "--design", "random", "--seed", "3")
    lo, hi = rnd["probability_interval"]
    check(lo <= exact <= hi, f"random: {exact} in [{lo}, {hi}]")
    check(rnd["cases"]["decided"] == 2000 and rnd["cases"]["stick_slip"] == round(rnd["probability"] * 2000),
          "counts")
    # sensitivity: an unused input has none
    sens = ensemble(*vary, "--vary", "drive.kp=uniform:100:1000", "--samples", "2048")
    s = {x["key"]: x for x in sens["sensitivity"]}
    check(s["drive.kp"]["stick_slip"] < 0.02 and s["drive.kp"]["ssi"] < 0.02, f"drive.kp: {s['drive.kp']}")
    check(s["friction.mu_s"]["stick_slip"] > 0.8 and s["friction.mu_s"]["ssi"] > 0.8, f"mu_s: {s['friction.mu_s']}")
    with tempfile.TemporaryDirectory() as tmp:
        # normal inputs, and threads
        args = ["--vary", "friction.mu_s=uniform:0.6:1", "--vary", "damping.ratio=normal:0.08:0.01", "--samples", "3000"]
        one = ensemble(*args, "-o", os.path.join(tmp, "one.csv"), threads=1)
        two = ensemble(*args, "-o", os.path.join(tmp, "two.csv"), threads=2)
        check(one == two, "one thread and two: the same report")
        with open(os.path.join(tmp, "one.csv")) as a, open(os.path.join(tmp, "two.csv")) as b:
            rows = a.read()
            check(rows == b.read(), "one thread and two: the same samples")
        ratio = [float(r.split(",")[2]) for r in rows.splitlines()[1:]]
        check(abs(statistics.mean(ratio) - 0.08) < 0.0008 and abs(statistics.stdev(ratio) - 0.01) < 0.0001,
              f"normal input: mean {statistics.mean(ratio)}, sd {statistics.stdev(ratio)}")
        # killed and resumed (a lumped string: slow enough to be caught running)
        largs = ["--model", "lumped", "--elements", "6", "--vary", "friction.mu_s=uniform:0.55:1.1", "--vary",
                 "drive.rpm=uniform:30:150", "--samples", "48"]
        whole = ensemble(*largs, "-o", os.path.join(tmp, "whole.csv"))
        part = os.path.join(tmp, "part.csv")
        p = subprocess.Popen([BIN, "ensemble", "--quiet", *largs, "-o", part], stdin=subprocess.DEVNULL,
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                             env=dict(os.environ, OMP_NUM_THREADS="1"))
        for _ in range(400):
            time.sleep(0.01)
            if os.path.exists(part + ".partial"):
                with open(part + ".partial") as f:
                    if f.read().count("\n") >= 6:
                        break
        p.send_signal(signal.SIGKILL)
        p.wait()
        check(not os.path.exists(part), "a killed ensemble leaves no FILE")
        resumed = ensemble(*largs, "-o", part, "--resume")
        check(resumed == whole, "killed and resumed: the same report")
        with open(os.path.join(tmp, "whole.csv")) as a, open(part) as b:
            check(a.read() == b.read(), "killed and resumed: the same samples")
        again = ensemble(*largs, "-o", part, "--resume")
        check(again == whole, "a finished run resumed: the same report")
    finish()


if __name__ == "__main__":
    main()
