#!/usr/bin/env python3
"""Benchmark of sweeps across processes (issue 15; docs/scale.md quotes it).

usage: bench_scale.py [STICKSLIP_BINARY]   (default build/stickslip)

1. The cost of one case: 40 cases of a 100-element lumped string drawn over
   mu_S 0.55-1.1 and 30-150 rpm (Sobol' points), each timed alone as
   `sweep --cases` of one row (a process start each, measured and taken off).
2. Strong scaling on this machine: the same 40 cases as one sweep, one
   process with 1 and 2 threads, and under mpirun -n 2 (rank 0 serves, one
   worker of 2 threads) and -n 3 (two workers of 1 thread), wall time of
   the median of 3 runs, and the bytes sent per case.
"""
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

BIN = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else "build/stickslip")
ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_btl_vader_single_copy_mechanism="none")
MODEL = ["--model", "lumped", "--elements", "100"]


def timed(cmd, threads):
    env = dict(ENV, OMP_NUM_THREADS=str(threads))
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, env=env, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL)
    return time.perf_counter() - t0


def main():
    with tempfile.TemporaryDirectory() as tmp:
        samples = os.path.join(tmp, "samples.csv")
        subprocess.run([BIN, "ensemble", *MODEL, "--vary", "friction.mu_s=uniform:0.55:1.1", "--vary",
                        "drive.rpm=uniform:30:150", "--samples", "40", "--quiet", "-o", samples], check=True,
                       stdout=subprocess.DEVNULL, env=ENV)
        rows = [r.split(",")[1:3] for r in open(samples).read().splitlines()[1:]]
        cases = os.path.join(tmp, "cases.csv")
        with open(cases, "w") as f:
            f.write("friction.mu_s,drive.rpm\n" + "".join(",".join(r) + "\n" for r in rows))
        start = min(timed([BIN, "params"], 1) for _ in range(5))
        costs = []
        for k, r in enumerate(rows):
            one = os.path.join(tmp, f"one{k}.csv")
            with open(one, "w") as f:
                f.write("friction.mu_s,drive.rpm\n" + ",".join(r) + "\n")
            costs.append(max(timed([BIN, "sweep", *MODEL, "--cases", one, "--quiet", "-o", os.devnull], 1) - start,
                             0.0))
        costs.sort()
        print(f"case cost, 100-element string, 40 cases: min {costs[0]:.3f} s, median {statistics.median(costs):.3f} s,"
              f" 90 % {costs[int(0.9 * len(costs))]:.3f} s, max {costs[-1]:.3f} s, total {sum(costs):.2f} s"
              f" (process start {start * 1e3:.1f} ms taken off)")
        out = os.path.join(tmp, "out.csv")
        sweep = [BIN, "sweep", *MODEL, "--cases", cases, "--quiet", "-o", out]
        runs = {"1 process, 1 thread": (sweep, 1), "1 process, 2 threads": (sweep, 2)}
        if shutil.which("mpirun") and os.path.exists(os.path.join(os.path.dirname(BIN), "stickslip-mpi.so")):
            runs["mpirun -n 2 (1 worker x 2 threads)"] = (["mpirun", "-n", "2", "--oversubscribe", *sweep], 2)
            runs["mpirun -n 3 (2 workers x 1 thread)"] = (["mpirun", "-n", "3", "--oversubscribe", *sweep], 1)
        base = None
        for name, (cmd, threads) in runs.items():
            t = statistics.median(timed(cmd, threads) for _ in range(3))
            base = base or t
            print(f"{name:40s} {t:7.2f} s   speed-up {base / t:.2f}")
        row_bytes = (os.path.getsize(out) - len(open(out).readline())) / len(rows)
        print(f"sent per case: a task of 16 bytes out, {row_bytes:.0f} bytes of row (+ 24 of header) back")


if __name__ == "__main__":
    main()
