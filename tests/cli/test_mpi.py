#!/usr/bin/env python3
"""stickslip under mpirun (issue 15): the same files as one process.

usage: test_mpi.py STICKSLIP_BINARY SOURCE_DIR

Skipped (exit 77, CTest's SKIP_RETURN_CODE) with the reason when mpirun or
the MPI module (stickslip-mpi.so beside the program) is not there.

  - `mpirun -n 2` and `-n 3` (--oversubscribe) of map (with its picture),
    sweep and ensemble write what the single process writes, byte for byte,
    for the pendulum and the lumped string;
  - a command that is not farmed (critical) prints once, as alone;
  - a sweep under mpirun whose ranks are all killed while it runs, resumed
    under mpirun, gives the uninterrupted file.
Prints failed checks and "N passed, M failed"; exits non-zero on failure.
"""
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from clitest import BIN, check, finish, run  # noqa: E402

# Under mpirun as root (CI), without single-copy shared memory (containers),
# oversubscribed (2 cores). Open MPI's components keep what they allocate to
# the process's end and are unloaded before LeakSanitizer looks (make asan):
# leak checking is off in the ranks; the same code is leak-checked alone.
ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_btl_vader_single_copy_mechanism="none", OMPI_MCA_rmaps_base_oversubscribe="1",
           ASAN_OPTIONS=(os.environ.get("ASAN_OPTIONS", "") + ":detect_leaks=0").lstrip(":"))


def mpirun(n, *args, cwd=None):
    p = subprocess.run(["mpirun", "-n", str(n), "--oversubscribe", BIN, *args], capture_output=True, text=True,
                       env=ENV, cwd=cwd, stdin=subprocess.DEVNULL, timeout=300)
    ours = [ln for ln in p.stderr.splitlines() if ln.startswith("stickslip:") or "ERROR" in ln]
    check(p.returncode == 0, f"mpirun -n {n} {args}: exit {p.returncode}: {ours or p.stderr.strip()[-300:]}")
    return p.stdout


def same_files(tmp, name, args, ranks=(2, 3)):
    run(*args, "-o", os.path.join(tmp, f"{name}-1.csv"))
    with open(os.path.join(tmp, f"{name}-1.csv"), "rb") as f:
        want = f.read()
    for n in ranks:
        mpirun(n, *args, "-o", os.path.join(tmp, f"{name}-{n}.csv"))
        path = os.path.join(tmp, f"{name}-{n}.csv")
        got = open(path, "rb").read() if os.path.exists(path) else b""
        check(got == want, f"{name}: mpirun -n {n} writes the single process's file")


def main():
    if not shutil.which("mpirun"):
        print("skipped: no mpirun (scripts/install-deps.sh --test installs Open MPI)")
        sys.exit(77)
    if not os.path.exists(os.path.join(os.path.dirname(BIN), "stickslip-mpi.so")):
        print("skipped: this build has no MPI module (CMake found no MPI)")
        sys.exit(77)
    with tempfile.TemporaryDirectory() as tmp:
        same_files(tmp, "map", ["map", "--x", "friction.mu_s=0.5:1:40", "--y", "drive.rpm=20:200:30", "--quiet",
                                "--image", os.path.join(tmp, "map.svg")])
        same_files(tmp, "map-lumped", ["map", "--model", "lumped", "--elements", "5", "--x", "friction.mu_s=0.5:1:5",
                                       "--y", "drive.rpm=30:150:4", "--quiet"])
        same_files(tmp, "sweep", ["sweep", "--param", "friction.mu_s=0.5:1:30", "--param", "drive.rpm=20:200:20",
                                  "--param", "damping.ratio=0.05:0.1:2", "--quiet"])
        same_files(tmp, "sweep-lumped", ["sweep", "--model", "lumped", "--elements", "5", "--param",
                                         "friction.mu_s=0.55:1.1:5", "--param", "drive.rpm=30:150:4", "--quiet"])
        ens = ["ensemble", "--model", "lumped", "--elements", "5", "--vary", "friction.mu_s=uniform:0.55:1.1",
               "--vary", "drive.rpm=uniform:30:150", "--samples", "24", "--quiet"]
        same_files(tmp, "ensemble", ens)
        alone = run(*ens, "--json")
        check(mpirun(2, *ens, "--json") == alone, "ensemble: mpirun -n 2 reports as alone")
        crit = run("critical", "--json")
        check(mpirun(2, "critical", "--json") == crit, "critical under mpirun prints once, as alone")
        # killed under mpirun, resumed under mpirun
        args = ["sweep", "--model", "lumped", "--elements", "8", "--param", "friction.mu_s=0.55:1.1:8", "--param",
                "drive.rpm=30:150:8", "--quiet"]
        whole = os.path.join(tmp, "whole.csv")
        run(*args, "-o", whole)
        part = os.path.join(tmp, "part.csv")
        p = subprocess.Popen(["mpirun", "-n", "2", "--oversubscribe", BIN, *args, "-o", part], env=ENV,
                             stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                             start_new_session=True)
        for _ in range(1000):
            time.sleep(0.01)
            if os.path.exists(part + ".partial"):
                with open(part + ".partial") as f:
                    if f.read().count("\n") >= 4:
                        break
        # every rank first (mpirun starts them in sessions of their own), then mpirun
        subprocess.run(["pkill", "-KILL", "-f", part], stdin=subprocess.DEVNULL)
        os.killpg(p.pid, signal.SIGKILL)
        p.wait()
        for _ in range(100):
            if subprocess.run(["pgrep", "-f", part], stdout=subprocess.DEVNULL).returncode != 0:
                break
            time.sleep(0.05)
        check(not os.path.exists(part), "a killed mpirun leaves no FILE")
        mpirun(2, *args, "-o", part, "--resume")
        got = open(part, "rb").read() if os.path.exists(part) else b""
        check(got == open(whole, "rb").read(), "killed and resumed under mpirun: the same file")
    finish()


if __name__ == "__main__":
    main()
