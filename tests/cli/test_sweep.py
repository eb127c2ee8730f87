#!/usr/bin/env python3
"""End-to-end tests of `stickslip sweep` (issue 15).

usage: test_sweep.py STICKSLIP_BINARY SOURCE_DIR

  - a 2-D sweep is `map` with its columns in the sweep's order, row for
    row and byte for byte, for the pendulum and the lumped string;
  - a 3-D grid has the product of its sizes as rows, the first key
    varying slowest, each value at its grid point;
  - --cases with the grid's points gives the grid's rows;
  - an interrupted sweep (killed while it runs, and one whose checkpoint
    ends in a torn line) finished with --resume is the uninterrupted
    run's file byte for byte; FILE never appears half-written;
  - --resume on another sweep's checkpoint is an input error; on a
    finished file it does nothing.
Prints failed checks and "N passed, M failed"; exits non-zero on failure.
"""
import os
import signal
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from clitest import BIN, check, finish, run  # noqa: E402


def swap_columns(text):
    out = []
    for line in text.splitlines():
        f = line.split(",")
        f[0], f[1] = f[1], f[0]
        out.append(",".join(f))
    return "\n".join(out) + "\n"


def main():
    for model in (["--model", "pendulum"], ["--model", "lumped", "--elements", "4"]):
        sweep = run("sweep", *model, "--param", "friction.mu_s=0.55:1:4", "--param", "drive.rpm=40:160:5", "--quiet")
        grid = run("map", *model, "--x", "drive.rpm=40:160:5", "--y", "friction.mu_s=0.55:1:4", "--quiet")
        check(sweep == swap_columns(grid), f"sweep {model} is map's rows")
    # 3-D: first key slowest
    out = run("sweep", "--param", "friction.mu_s=0.6:1:3", "--param", "drive.rpm=50:150:2", "--param",
              "damping.ratio=0.02:0.1:2", "--quiet").splitlines()
    check(out[0].startswith("friction.mu_s,drive.rpm,damping.ratio,stick_slip,"), f"header {out[0]}")
    check(len(out) == 1 + 3 * 2 * 2, f"{len(out) - 1} rows, want 12")
    rows = [list(map(float, r.split(",")[:3])) for r in out[1:]]
    check(rows[0] == [0.6, 50, 0.02] and rows[1] == [0.6, 50, 0.1] and rows[2] == [0.6, 150, 0.02]
          and rows[4] == [0.8, 50, 0.02] and rows[-1] == [1, 150, 0.1], f"order {rows[:5]} ... {rows[-1]}")
    with tempfile.TemporaryDirectory() as tmp:
        # --cases: the grid's points
        cases = os.path.join(tmp, "cases.csv")
        with open(cases, "w") as f:
            f.write("friction.mu_s,drive.rpm,damping.ratio\n")
            for line in out[1:]:
                f.write(",".join(line.split(",")[:3]) + "\n")
        listed = run("sweep", "--cases", cases, "--quiet").splitlines()
        check(listed == out, "--cases gives the grid's rows")
        # resume after a kill
        args = ["sweep", "--model", "lumped", "--elements", "6", "--param", "friction.mu_s=0.55:1.1:6", "--param",
                "drive.rpm=30:150:6", "--quiet"]
        whole = os.path.join(tmp, "whole.csv")
        run(*args, "-o", whole)
        part = os.path.join(tmp, "part.csv")
        env = dict(os.environ, OMP_NUM_THREADS="1")
        p = subprocess.Popen([BIN, *args, "-o", part], env=env, stdin=subprocess.DEVNULL,
                             stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        rows_seen = 0
        for _ in range(400):
            time.sleep(0.01)
            if os.path.exists(part + ".partial"):
                with open(part + ".partial") as f:
                    rows_seen = f.read().count("\n") - 1
                if rows_seen >= 5:
                    break
        p.send_signal(signal.SIGKILL)
        p.wait()
        check(not os.path.exists(part), "a killed sweep leaves no FILE")
        check(os.path.exists(part + ".partial") and rows_seen >= 1, f"its checkpoint holds rows ({rows_seen})")
        run(*args, "-o", part, "--resume")
        with open(whole) as a, open(part) as b:
            check(a.read() == b.read(), "killed and resumed: the same file")
        check(not os.path.exists(part + ".partial"), "the checkpoint is gone")
        # a torn last line
        with open(whole) as f:
            text = f.read()
        cut = text.index("\n", len(text) // 2) + 7
        torn = os.path.join(tmp, "torn.csv")
        with open(torn + ".partial", "w") as f:
            f.write(text[:cut])
        run(*args, "-o", torn, "--resume")
        with open(torn) as f:
            check(f.read() == text, "a torn checkpoint resumed: the same file")
        # another sweep's checkpoint
        other = os.path.join(tmp, "other.csv")
        with open(other + ".partial", "w") as f:
            f.write(text[: text.index("\n") + 1] + "9,9,1\n")
        r = subprocess.run([BIN, *args, "-o", other, "--resume"], capture_output=True, text=True)
        check(r.returncode == 2 and "not this run's row 1" in r.stderr, f"another sweep's checkpoint: {r.stderr}")
        # a finished file: nothing to do
        r = subprocess.run([BIN, *[a for a in args if a != "--quiet"], "-o", whole, "--resume"],
                           capture_output=True, text=True)
        check(r.returncode == 0 and "complete" in r.stderr, f"finished: {r.returncode} {r.stderr}")
    finish()


if __name__ == "__main__":
    main()
