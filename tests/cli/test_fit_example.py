#!/usr/bin/env python3
"""End-to-end test of `stickslip fit` (issue 14) on the README's example.

usage: test_fit_example.py STICKSLIP_BINARY SOURCE_DIR

  - examples/fit/record.csv is what examples/fit/make-record.py writes from
    examples/fit/truth.ini (regenerated here into a temporary folder and
    compared number for number with the committed file);
  - fitting examples/fit/model.ini to it (--json) finds mu_S, mu_K and the
    damping ratio of truth.ini within 3 of the reported standard errors,
    each flagged as identified, and the fit's and validation's
    nrmse_bit_speed lie near the noise's 2 % (below 3 %) and far below
    baseline_nrmse_bit_speed;
  - --cutoff 20 low-passes both series: the error falls below half, the
    values stay within 1 %;
  - -o writes an INI that `cycle` runs and that holds the fitted values;
  - --series writes the window's series (t_s, then each target measured
    and fitted); --image and --loop-image write SVGs.
Prints failed checks and "N passed, M failed"; exits non-zero on failure.
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from clitest import BIN, SRC, check, finish, run  # noqa: E402

EX = os.path.join(SRC, "examples", "fit")
TRUTH = {"friction.mu_s": 0.8, "friction.mu_k": 0.5, "damping.ratio": 0.1}


def main():
    with tempfile.TemporaryDirectory() as tmp:
        # the committed record is the script's output
        copy = os.path.join(tmp, "fit")
        shutil.copytree(EX, copy)
        os.remove(os.path.join(copy, "record.csv"))
        subprocess.run([sys.executable, os.path.join(copy, "make-record.py"), BIN], check=True,
                       capture_output=True)
        with open(os.path.join(copy, "record.csv")) as a, open(os.path.join(EX, "record.csv")) as b:
            check(a.read() == b.read(), "examples/fit/record.csv is make-record.py's output")
        fitted = os.path.join(tmp, "fitted.ini")
        series = os.path.join(tmp, "series.csv")
        out = run("fit", "-c", os.path.join(EX, "model.ini"), "--data", os.path.join(EX, "record.csv"),
                  "--fit", "friction.mu_s,friction.mu_k,damping.ratio", "--window", "6:10",
                  "--target", "bit_speed,surface_torque", "--validate", "10:14", "--json", "-o", fitted,
                  "--series", series, "--image", os.path.join(tmp, "s.svg"),
                  "--loop-image", os.path.join(tmp, "l.svg"))
        j = json.loads(out)
        for p in j["parameters"]:
            want = TRUTH[p["key"]]
            check(abs(p["value"] - want) <= 3 * p["std_error"],
                  f"{p['key']} = {p['value']} +- {p['std_error']}, truth {want}")
            check(p["identified"], f"{p['key']} identified")
        for part in ("fit", "validation"):
            q = j[part]
            check(q["nrmse_bit_speed"] < 0.03, f"{part} nrmse_bit_speed {q['nrmse_bit_speed']}")
            check(q["nrmse_bit_speed"] < 0.2 * q["baseline_nrmse_bit_speed"],
                  f"{part}: the model beats the baseline {q['baseline_nrmse_bit_speed']}")
            check("nrmse_surface_torque" in q, f"{part} has nrmse_surface_torque")
        # --cutoff 20 Hz: both series low-passed; the noise's share of the error
        # falls (20 Hz of the record's 250 Hz band: about sqrt(20/250)), the
        # values stay within 1 % (the errors of filtered noise are optimistic)
        lp = json.loads(run("fit", "-c", os.path.join(EX, "model.ini"), "--data", os.path.join(EX, "record.csv"),
                            "--fit", "friction.mu_s,friction.mu_k,damping.ratio", "--window", "6:10",
                            "--target", "bit_speed,surface_torque", "--cutoff", "20", "--json"))
        check(lp["fit"]["nrmse_bit_speed"] < 0.5 * j["fit"]["nrmse_bit_speed"],
              f"low-passed error {lp['fit']['nrmse_bit_speed']} against {j['fit']['nrmse_bit_speed']}")
        for p in lp["parameters"]:
            check(abs(p["value"] - TRUTH[p["key"]]) <= 0.01 * TRUTH[p["key"]], f"low-passed {p['key']} {p['value']}")
        # the fitted config runs and holds the values
        with open(fitted) as f:
            text = f.read()
        for p in j["parameters"]:
            section, key = p["key"].split(".")
            line = [ln for ln in text.splitlines() if ln.startswith(key + " = ")]
            check(line and float(line[0].split("=")[1]) == p["value"], f"{p['key']} in the fitted INI: {line}")
        cyc = json.loads(run("cycle", "-c", fitted, "--json"))
        check(isinstance(cyc, (dict, list)), "cycle runs the fitted INI")
        # the series file: time, then each target measured and fitted
        with open(series) as f:
            header = f.readline().strip().split(",")
        check(header[:3] == ["t_s", "bit_speed_measured_rad_s", "bit_speed_model_rad_s"], f"series header {header}")
        for name in ("s.svg", "l.svg"):
            path = os.path.join(tmp, name)
            check(os.path.exists(path) and os.path.getsize(path) > 1000, f"{name} written")
    finish()


if __name__ == "__main__":
    main()
