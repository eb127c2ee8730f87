#!/usr/bin/env python3
"""Field units on input (issue 12): a config written in field units gives the same results as its
SI twin, whose values are the field values times the units' exact factors (NIST SP 811), for
params, cycle (the pendulum's exact cycles, the lumped string's verdicts) and simulate on the
distributed string in the deviated well. The results agree to rounding of the unit factors
(1e-12 relative); plain numbers still mean SI. Plausibility warnings: none on any example of
the repository, one line on stderr for a mistake (exit 0), the error line with --strict.
Output units: --units field --json on params, cycle (pendulum, lumped verdicts and windows), critical
and study renames each key in rad_s, Nm or m to rpm, kft_lbf or ft with its value the SI one times the
exact factor, every other key unchanged; output.units = field leaves JSON SI but puts the text and the
map's CSV in rpm and kft.lbf; SI text shows rpm beside rad/s; params shows the sections' names.

usage: test_units.py STICKSLIP SOURCE_DIR
"""
import csv
import io
import json
import math
import os
import subprocess
import sys
import tempfile

FT, IN, LB, GN = 0.3048, 0.0254, 0.45359237, 9.80665
LBF = LB * GN
GAL = 231 * IN ** 3
failures = 0


def check(ok, what):
    global failures
    if not ok:
        failures += 1
        print("FAIL:", what)


def run(*args):
    r = subprocess.run([PROG, *args], capture_output=True, text=True)
    if r.returncode != 0:
        raise SystemExit(f"{' '.join(args)}: exit {r.returncode}: {r.stderr}")
    return r.stdout


# (section, key, field text, SI value): the SI twin is the field value times the exact factor
PAPER = [
    ("material", "density", "0.28359 lbm/in^3", 0.28359 * LB / IN ** 3),
    ("material", "shear_modulus", "11.6e6 psi", 11.6e6 * LBF / IN ** 2),
    ("section.1", "length", "9186 ft", 9186 * FT),
    ("section.1", "od", "5 in", 5 * IN),
    ("section.1", "id", "4.276 in", 4.276 * IN),
    ("section.2", "length", "656 ft", 656 * FT),
    ("section.2", "od", "6.5 in", 6.5 * IN),
    ("section.2", "id", "2.25 in", 2.25 * IN),
    ("bit", "radius", "4.25 in", 4.25 * IN),
    ("bit", "wob", "36 klbf", 36e3 * LBF),
    ("drive", "rpm", "10.472 rad/s", 10.472 * 60 / (2 * math.pi)),
]


def ini(entries, field, extra=""):
    out, last = [], None
    for sec, key, text, si in entries:
        if sec != last:
            out.append(f"[{sec}]")
            last = sec
        out.append(f"{key} = {text if field else repr(si)}")
    return "\n".join(out) + "\n" + extra


def numbers(obj, path=""):
    """Every number of a JSON value, by its path."""
    if isinstance(obj, dict):
        for k, v in obj.items():
            yield from numbers(v, f"{path}.{k}")
    elif isinstance(obj, list):
        for i, v in enumerate(obj):
            yield from numbers(v, f"{path}[{i}]")
    elif isinstance(obj, (int, float)) and not isinstance(obj, bool):
        yield path, float(obj)


def same_json(a, b, what, rel=1e-12):
    na, nb = dict(numbers(a)), dict(numbers(b))
    check(na.keys() == nb.keys(), f"{what}: the same fields")
    # the verdict's own diagnostics (the distance left at acceptance, the observed contraction) are
    # differences of nearly equal states: they carry the inputs' rounding magnified, not results
    diag = ("cycle_tolerance", "contraction")
    errs = {k: abs(na[k] - nb[k]) / max(abs(nb[k]), 1e-300) for k in na
            if k in nb and nb[k] != 0 and not k.endswith(diag)}
    worst = max(errs.values(), default=0.0)
    where = max(errs, key=errs.get) if errs else ""
    check(worst <= rel, f"{what}: field and SI results differ by {worst:.3g} (relative, at {where})")
    return worst


def csv_difference(a_text, b_text, what):
    """The largest relative difference between two simulate outputs (numbers; the rest equal)."""
    a = list(csv.reader(io.StringIO(a_text)))
    b = list(csv.reader(io.StringIO(b_text)))
    check(len(a) == len(b) and a[0] == b[0], f"{what}: the same rows and columns")
    diff = 0.0
    for ra, rb in zip(a[1:], b[1:]):
        for x, y in zip(ra, rb):
            try:
                fx, fy = float(x), float(y)
            except ValueError:
                check(x == y, f"{what}: {x} vs {y}")
                continue
            diff = max(diff, abs(fx - fy) / max(abs(fy), 1.0))
    return diff


# --units field on the output (issue 12): the SI unit of a key's suffix, its field counterpart and the
# exact factor from one to the other (1 rev = 2 pi rad, 1 ft = 0.3048 m, 1 lbf = 0.45359237 kg x g_n)
FIELD_SUFFIX = {"rad_s": ("rpm", 60 / (2 * math.pi)), "Nm": ("kft_lbf", 1 / (1000 * FT * LBF)), "m": ("ft", 1 / FT)}


def field_key(key):
    """The key's name under --units field and the factor of its value (1 and the same name: unchanged)."""
    for si, (fld, factor) in FIELD_SUFFIX.items():
        if key.endswith("_" + si):
            return key[: -len(si)] + fld, factor
    return key, 1.0


def compare_field(si, fld, what, path="", rel=1e-12):
    """fld must be si with each unit-suffixed key renamed and its value times the exact factor, every
    other key and value unchanged. Returns the number of converted numbers."""
    converted = 0
    if isinstance(si, dict):
        check(isinstance(fld, dict), f"{what}: {path} is an object")
        if not isinstance(fld, dict):
            return 0
        want = {}
        for k, v in si.items():
            nk, factor = field_key(k)
            want[nk] = (k, factor)
        check(set(want) == set(fld), f"{what}: keys at {path or '/'}: {sorted(set(want) ^ set(fld))}")
        for nk, (k, factor) in want.items():
            if nk not in fld:
                continue
            if factor == 1.0:
                converted += compare_field(si[k], fld[nk], what, f"{path}.{k}", rel)
            else:
                converted += compare_values(si[k], fld[nk], factor, what, f"{path}.{nk}", rel)
    elif isinstance(si, list):
        check(isinstance(fld, list) and len(fld) == len(si), f"{what}: {path} has the same items")
        for i, (a, b) in enumerate(zip(si, fld or [])):
            converted += compare_field(a, b, what, f"{path}[{i}]", rel)
    else:
        check(si == fld, f"{what}: {path} unchanged ({si!r} vs {fld!r})")
    return converted


def compare_values(si, fld, factor, what, path, rel):
    """A converted value (or list of them): fld = si * factor to rel; null stays null."""
    if isinstance(si, list):
        check(isinstance(fld, list) and len(fld) == len(si), f"{what}: {path} has the same items")
        return sum(compare_values(a, b, factor, what, f"{path}[{i}]", rel) for i, (a, b) in enumerate(zip(si, fld)))
    if si is None:
        check(fld is None, f"{what}: {path} null in both")
        return 0
    expected = si * factor
    ok = abs(fld - expected) <= rel * abs(expected) if expected else fld == 0
    check(ok, f"{what}: {path} = {fld!r}, expected {si!r} x {factor!r} = {expected!r}")
    return 1


def output_units(ex):
    """--units si|field on every command, and output.units: JSON, text and map CSV."""
    rpm, kft = FIELD_SUFFIX["rad_s"][1], FIELD_SUFFIX["Nm"][1]
    lumped = ["--model", "lumped", "--elements", "10", "-s", "damping.model=kelvin-voigt", "-s", "run.max_duration=200",
              "-s", "friction.mu_s=0.85 0.6"]
    with tempfile.TemporaryDirectory() as tmp:
        torques = os.path.join(tmp, "torques.ini")
        with open(os.path.join(ex, "paper.ini")) as f:
            text = f.read()
        # the paper's case with its friction given as torques (T_S, T_K in N m)
        text = text[: text.index("[friction]")] + "[friction]\nstatic_torque = 9000 8000\nkinetic_torque = 5000\n" + \
            text[text.index("[damping]"):]
        with open(torques, "w") as f:
            f.write(text)
        well = ["-c", os.path.join(ex, "deviated-well.ini"), "-s", "string.cell_length=20"]
        commands = [["params"], ["params", "-c", torques],
                    ["params", "--model", "lumped", "--elements", "5", "-s", "drive.mode=torque", "-s",
                     "drive.torque=9000", "-s", "drive.inertia=500", "-s", "damping.model=kelvin-voigt"],
                    ["params", *well], ["cycle"], ["cycle", "-c", torques], ["cycle", *lumped],
                    ["cycle", *lumped, "--duration", "20"], ["critical"], ["critical", "-c", torques]]
        total = 0
        for args in commands:
            what = " ".join(args)
            si_text = run(*args, "--json")
            fld = json.loads(run(*args, "--json", "--units", "field"))
            total += compare_field(json.loads(si_text), fld, what + " --units field --json")
            check(json.loads(run(*args, "--json", "--units", "si")) == json.loads(si_text), f"{what}: --units si")
            # output.units is for people: JSON stays SI
            check(run(*args, "--json", "-s", "output.units=field") == si_text,
                  f"{what} --json -s output.units=field: the SI JSON")
        # study: its params, cases and critical torques (the files are in each run's own folder)
        studies = []
        for units in ("si", "field"):
            out = os.path.join(tmp, "study-" + units)
            doc = json.loads(run("study", "--json", "--units", units, "-o", out, "--duration", "2", "--dt", "0.01"))
            check(all(f.startswith(out) for f in doc.pop("files")), f"study {units}: files in {out}")
            studies.append(doc)
        total += compare_field(studies[0], studies[1], "study --units field --json")
        check(total > 100, f"--units field --json: {total} values converted")
        print(f"--units field --json: {total} values, each the SI value times the exact factor")

        # SI text: speeds in rad/s with the rpm beside them
        p = json.loads(run("params", "--json"))
        t = run("params")
        line = next(l for l in t.splitlines() if "natural frequency" in l)
        check(f"{p['natural_frequency_rad_s']:.5g}" in line and "rad/s" in line and
              f"({p['natural_frequency_rad_s'] * rpm:.5g} rpm)" in line, f"params, SI: rpm beside rad/s: {line}")
        cy = json.loads(run("cycle", "--json"))["cases"]
        t = run("cycle").splitlines()
        check("[rad/s]  [rpm]" in t[2], f"cycle, SI: rad/s and rpm columns: {t[2]}")
        for c in cy:
            row = next(l for l in t if l.split()[1:2] == [f"{c['mu_s']:.4g}"])
            check(f" {c['peak_bit_speed_rad_s']:.4g} " in row and f" {c['peak_bit_speed_rad_s'] * rpm:.4g} " in row,
                  f"cycle, SI: peak bit speed in rad/s and rpm: {row}")
        v = json.loads(run("cycle", *lumped, "--json"))["cases"][0]
        t = run("cycle", *lumped)
        check("range [rad/s]" in t and "range [rpm]" in t and
              f"0 .. {v['bit_speed_max_rad_s']:.4g}" in t and f"0 .. {v['bit_speed_max_rad_s'] * rpm:.4g}" in t,
              f"cycle --model lumped, SI: the bit speed's range in rad/s and rpm\n{t}")

        # output.units = field: the text in rpm and kft.lbf (the numbers: the SI JSON's times the factors)
        for how in (["-s", "output.units=field"], ["--units", "field"]):
            t = run("cycle", *how).splitlines()
            check("[rpm]" in t[2] and "[rad/s]" not in t[2] and "range [kft.lbf]" in t[2], f"cycle {how}: {t[2]}")
            for c in cy:
                row = next(l for l in t if l.split()[1:2] == [f"{c['mu_s']:.4g}"])
                want = (f" {c['peak_bit_speed_rad_s'] * rpm:.4g} ", f" {c['drive_torque_min_Nm'] * kft:.5g} .. "
                        f"{c['drive_torque_max_Nm'] * kft:.5g}")
                check(all(w in row for w in want) and f"{c['peak_bit_speed_rad_s']:.4g} " not in row,
                      f"cycle {how}: {row} (want {want})")
            t = run("params", *how)
            line = next(l for l in t.splitlines() if "natural frequency" in l)
            check(f"{p['natural_frequency_rad_s'] * rpm:.5g}     rpm" in line, f"params {how}: {line}")
            line = next(l for l in t.splitlines() if "kinetic torque" in l)
            check(f"{p['kinetic_torque_Nm'] * kft:.5g}" in line and "kft.lbf" in line, f"params {how}: {line}")
            line = next(l for l in t.splitlines() if "drill pipe" in l)
            check(f"L {p['section_list'][0]['length_m'] / FT:.6g} ft" in line, f"params {how}: {line}")
            cr = json.loads(run("critical", "-c", torques, "--json"))
            t = run("critical", "-c", torques, *how)
            check(f"T_S - T_K = {cr['delta_torque_Nm'] * kft:.6g} kft.lbf" in t, f"critical {how}: {t}")
            t = run("cycle", *lumped, *how)
            check("range [rpm]" in t and "range [rad/s]" not in t and f"0 .. {v['bit_speed_max_rad_s'] * rpm:.4g}" in t,
                  f"cycle --model lumped {how}\n{t}")

        # map: the CSV's peak and torque range in rpm and kft.lbf (values times the factors), the
        # swept keys' values as given; output.units = field writes the same CSV as --units field
        grid = ["map", "--x", "friction.mu_s=0.6:0.9:4", "--y", "drive.rpm=60:120:3"]
        maps = {u: list(csv.reader(io.StringIO(run(*grid, *a))))
                for u, a in (("si", []), ("field", ["--units", "field"]), ("key", ["-s", "output.units=field"]))}
        si_rows, field_rows = maps["si"], maps["field"]
        check(maps["key"] == field_rows, "map -s output.units=field: the CSV of --units field")
        check(si_rows[0][5:7] == ["peak_bit_speed_rad_s", "torque_range_Nm"] and
              field_rows[0][5:7] == ["peak_bit_speed_rpm", "torque_range_kft_lbf"] and
              [h for k, h in enumerate(si_rows[0]) if k not in (5, 6)] ==
              [h for k, h in enumerate(field_rows[0]) if k not in (5, 6)], f"map header: {field_rows[0]}")
        check(len(si_rows) == len(field_rows) == 13, "map: 12 cells in both")
        for a, b in zip(si_rows[1:], field_rows[1:]):
            for k, (x, y) in enumerate(zip(a, b)):
                factor = {5: rpm, 6: kft}.get(k)
                if factor and x:
                    check(abs(float(y) - float(x) * factor) <= 1e-12 * abs(float(x) * factor),
                          f"map: {field_rows[0][k]} {y} vs {x} x {factor}")
                else:
                    check(x == y, f"map: {si_rows[0][k]} unchanged ({x} vs {y})")

    # params shows each section's name, in the text and as "name" in section_list
    names = ["upper pipe", "heavy collars 8 in"]
    args = ["params", "-s", f"section.1.name={names[0]}", "-s", f"section.2.name={names[1]}"]
    t = run(*args)
    doc = json.loads(run(*args, "--json"))
    check([s["name"] for s in doc["section_list"]] == names, f"params --json: section names {doc['section_list']}")
    for name, sec in zip(names, doc["section_list"]):
        line = next((l for l in t.splitlines() if l.strip().startswith(name)), "")
        check(f"L {sec['length_m']:.6g} m" in line, f"params: section {name!r} shown with its length: {line!r}")


def main():
    extra = "[friction]\nmu_s = 85 80 75 %\nmu_k = 0.5\n[damping]\nratio = 0.1\nmodel = paper\n"
    with tempfile.TemporaryDirectory() as tmp:
        field, si = os.path.join(tmp, "field.ini"), os.path.join(tmp, "si.ini")
        with open(field, "w") as f:
            f.write(ini(PAPER, True, extra))
        with open(si, "w") as f:
            f.write(ini(PAPER, False, extra.replace("85 80 75 %", "0.85 0.80 0.75")))
        worst = []
        for args in (["params", "--json"], ["cycle", "--json"],
                     ["params", "--json", "--model", "lumped", "-s", "damping.model=kelvin-voigt"],
                     ["cycle", "--json", "--model", "lumped", "--elements", "10", "-s", "damping.model=kelvin-voigt",
                      "-s", "run.max_duration=200"]):
            a = json.loads(run(*args, "-c", field))
            b = json.loads(run(*args, "-c", si))
            worst.append(same_json(a, b, " ".join(args)))
        # the other commands on the same twins: critical, the study, a map, a figure
        for args in (["critical", "--json"], ["critical", "--json", "--param", "drive.rpm"]):
            worst.append(same_json(json.loads(run(*args, "-c", field)), json.loads(run(*args, "-c", si)),
                                   " ".join(args)))
        study = [json.loads(run("study", "--json", "-c", cfg, "-o", os.path.join(tmp, "study-" + name),
                                "--duration", "2", "--dt", "0.01")) for name, cfg in (("f", field), ("s", si))]
        worst.append(same_json(study[0], study[1], "study --json"))
        grid = ["map", "--x", "friction.mu_s=0.6:0.9:4", "--y", "bit.wob=100e3:200e3:3"]
        diff = csv_difference(run(*grid, "-c", field), run(*grid, "-c", si), "map")
        check(diff <= 1e-9, f"map: field and SI cells differ by {diff:.3g}")
        worst.append(diff)
        svgs = []
        for cfg in (field, si):
            path = os.path.join(tmp, "fig-%d.svg" % len(svgs))
            run("plot", "-c", cfg, "--what", "velocity", "--title", "T", "--duration", "5", "-o", path)
            with open(path) as f:
                svgs.append(f.read())
        check(svgs[0] == svgs[1], "plot: the field config's figure is the SI twin's, byte for byte")
        # the deviated well in field units: survey in feet, mud in ppg, pipe in inches
        well = [
            ("string", "model", "distributed", "distributed"),
            ("section.1", "length", "7447 ft", 7447 * FT),
            ("section.1", "od", "5.5 in", 5.5 * IN),
            ("section.1", "id", "4.78 in", 4.78 * IN),
            ("section.2", "length", "755 ft", 755 * FT),
            ("section.2", "od", "8 in", 8 * IN),
            ("section.2", "id", "2.8125 in", 2.8125 * IN),
            ("mud", "density", "10 ppg", 10 * LB / GAL),
            ("contact", "mu_s", "0.4", 0.4),
            ("contact", "mu_k", "0.25", 0.25),
            ("survey.1", "md", "0 ft", 0.0),
            ("survey.1", "inc", "0 deg", 0.0),
            ("survey.2", "md", "4921 ft", 4921 * FT),
            ("survey.2", "inc", "0 deg", 0.0),
            ("survey.3", "md", "6890 ft", 6890 * FT),
            ("survey.3", "inc", "1.0472 rad", 1.0472 * 180 / math.pi),
            ("survey.4", "md", "8300 ft", 8300 * FT),
            ("survey.4", "inc", "1.0472 rad", 1.0472 * 180 / math.pi),
            ("bit", "on_bottom", "false", "false"),
            ("drive", "mode", "pi", "pi"),
            ("drive", "rpm", "30 rpm", 30.0),
            ("drive", "inertia", "68800 lbm ft^2", 68800 * LB * FT ** 2),
        ]
        fw, sw = os.path.join(tmp, "wf.ini"), os.path.join(tmp, "ws.ini")
        with open(fw, "w") as f:
            f.write(ini(well, True).replace("model = 'distributed'", "model = distributed"))
        with open(sw, "w") as f:
            f.write(ini(well, False).replace("'distributed'", "distributed").replace("'false'", "false")
                    .replace("'pi'", "pi"))
        worst.append(same_json(json.loads(run("params", "--json", "-c", fw)), json.loads(run("params", "--json", "-c", sw)),
                               "params --json, distributed"))
        diff = csv_difference(run("simulate", "-c", fw, "--duration", "3", "--dt", "0.01"),
                              run("simulate", "-c", sw, "--duration", "3", "--dt", "0.01"), "simulate")
        check(diff <= 1e-9, f"simulate, distributed: field and SI rows differ by {diff:.3g}")
        print("field vs SI twins, worst relative difference:", ", ".join("%.2g" % w for w in worst),
              "; simulate %.2g" % diff)
    # the rig's tables: examples/rig-tables.ini (string and survey from CSVs in field units) against
    # its SI twin written out here from the same tables with the units' exact factors
    ex = os.path.join(SRC, "examples")
    twin = ["[string]", "model = distributed", "cell_length = 2"]
    with open(os.path.join(ex, "rig-bha.csv")) as f:
        rows = [r for r in csv.reader(line for line in f if not line.startswith("#"))][1:]
    for i, (name, length, od, id_, w) in enumerate(rows, 1):
        od_m, id_m = float(od) * IN, float(id_) * IN
        rho = float(w) * LB / FT / (0.25 * math.pi * (od_m * od_m - id_m * id_m))
        twin += [f"[section.{i}]", f"name = {name.strip()}", f"length = {float(length) * FT!r}", f"od = {od_m!r}",
                 f"id = {id_m!r}", f"density = {rho!r}"]
    with open(os.path.join(ex, "rig-survey.csv")) as f:
        rows = [r for r in csv.reader(line for line in f if not line.startswith("#"))][1:]
    for i, (md, inc, azi, _tvd, _dls) in enumerate(rows, 1):
        twin += [f"[survey.{i}]", f"md = {float(md) * FT!r}", f"inc = {float(inc)!r}", f"azi = {float(azi)!r}"]
    twin += ["[mud]", f"density = {10 * LB / GAL!r}", "[contact]", "mu_s = 0.4", "mu_k = 0.25", "[bit]",
             "on_bottom = false", "[drive]", "mode = pi", "rpm = 30", f"inertia = {68800 * LB * FT * FT!r}"]
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "twin.ini")
        with open(path, "w") as f:
            f.write("\n".join(twin) + "\n")
        rig = os.path.join(ex, "rig-tables.ini")
        # (the travel-time rounding is a difference of nearly equal times: 1e-10 of it is an ulp of theirs)
        w = same_json(json.loads(run("params", "--json", "-c", rig)), json.loads(run("params", "--json", "-c", path)),
                      "params --json, the rig's tables", rel=1e-10)
        d = csv_difference(run("simulate", "-c", rig, "--duration", "2", "--dt", "0.01"),
                           run("simulate", "-c", path, "--duration", "2", "--dt", "0.01"), "simulate, the rig's tables")
        check(d <= 1e-9, f"simulate, the rig's tables: {d:.3g} from their SI twin")
        print(f"the rig's tables vs their SI twin: params {w:.2g}, simulate {d:.2g}")

    # WITSML: examples/rig-witsml.ini reads the same string and survey from a tubular and a
    # trajectory object, and gives the same numbers as the CSV tables, to the last digit
    a = run("params", "--json", "-c", os.path.join(ex, "rig-witsml.ini"))
    b = run("params", "--json", "-c", os.path.join(ex, "rig-tables.ini"))
    check(a == b, "params --json: the WITSML objects and the CSV tables agree exactly")

    # --units field: simulate's columns in rpm, kft.lbf and ft, each SI value times its exact factor
    rpm, kftlbf, per_ft = 60 / (2 * math.pi), 1 / (1000 * FT * LBF), 1 / FT
    factor = {"rad_s": 1.0, "rpm": rpm, "Nm": 1.0, "kft_lbf": kftlbf, "m": 1.0, "ft": per_ft}
    cases = [["simulate", "--duration", "5", "--dt", "0.01"],
             ["simulate", "--model", "lumped", "--elements", "10", "--duration", "5", "--dt", "0.01"],
             ["simulate", "-c", os.path.join(ex, "deviated-well.ini"), "-s", "string.cell_length=20", "--duration",
              "2", "--dt", "0.01"]]
    with tempfile.TemporaryDirectory() as tmp:
        for args in cases:
            extra = []
            if "deviated-well.ini" in " ".join(args):
                extra = ["--profile", "1", "--profile-output"]
            outs = []
            for units in ("si", "field"):
                prof = os.path.join(tmp, f"p-{units}.csv")
                text = run(*args, "--units", units, *(extra + [prof] if extra else []))
                outs.append((list(csv.reader(io.StringIO(text))),
                             list(csv.reader(open(prof))) if extra else None))
            for k, (si_rows, field_rows) in enumerate(((outs[0][0], outs[1][0]), (outs[0][1], outs[1][1]))):
                if si_rows is None:
                    continue
                check(len(si_rows) == len(field_rows), f"{args[0:3]}: the same rows in both units")
                worst = 0.0
                def split(h):
                    for u in ("rad_s", "rpm", "kft_lbf", "Nm", "ft", "m"):
                        if h.endswith("_" + u) and not h.endswith("_rad") and not (u == "m" and h == "t_s"):
                            return h[: -len(u) - 1], u
                    return h, ""

                for j, (hs, hf) in enumerate(zip(si_rows[0], field_rows[0])):
                    (base_s, us), (base_f, uf) = split(hs), split(hf)
                    check(base_s == base_f, f"column {j}: {hs} vs {hf}")
                    if us in factor and uf in factor:
                        f = factor[uf] / factor[us]
                        check((us != uf) == ("speed" in hs or "torque" in hs or hs.startswith("md") or
                                             hs.startswith("omega") or hs.startswith("set_point")), f"{hs} -> {hf}")
                        for rs, rf in zip(si_rows[1:], field_rows[1:]):
                            a, b = float(rs[j]), float(rf[j])
                            worst = max(worst, abs(a * f - b) / max(abs(b), 1e-300) if b else abs(a))
                    else:
                        check(all(rs[j] == rf[j] for rs, rf in zip(si_rows[1:], field_rows[1:])), f"{hs} unchanged")
                check(worst <= 4e-16 * 4, f"{' '.join(args[:3])}: field columns are SI times the factor ({worst:.3g})")
    # plot reads a history in field units back into SI: the same curves as the SI file's
    with tempfile.TemporaryDirectory() as tmp:
        svgs = []
        for units in ("si", "field"):
            path = os.path.join(tmp, "h.csv")
            run("simulate", "--duration", "5", "--units", units, "-o", path)
            svg = os.path.join(tmp, f"{units}.svg")
            run("plot", path, "--what", "velocity", "-o", svg)
            svgs.append(open(svg).read())
        check(svgs[0] == svgs[1], "plot: a field-unit history draws the SI history's figure")
    # the field column names the issue asks for
    head = run("simulate", "--model", "lumped", "--elements", "5", "--duration", "0.1", "--units", "field").split("\n")[0]
    check("bit_speed_rpm" in head and "surface_torque_kft_lbf" in head, f"field header: {head}")

    # plausibility: no example of the repository (nor the embedded default) warns; a mistake
    # warns on stderr and still runs (exit 0); --strict makes it the one error line (exit 2)
    examples = sorted(f for f in os.listdir(os.path.join(SRC, "examples")) if f.endswith(".ini"))
    for args in [[]] + [["-c", os.path.join(SRC, "examples", f)] for f in examples]:
        r = subprocess.run([PROG, "params", *args], capture_output=True, text=True)
        check(r.returncode == 0 and r.stderr == "", f"params {' '.join(args)}: no warning ({r.stderr.strip()})")
    r = subprocess.run([PROG, "params", "-s", "section.1.od=127"], capture_output=True, text=True)
    check(r.returncode == 0 and r.stdout and r.stderr.count("\n") == 1 and "did you mean mm?" in r.stderr,
          f"od = 127: a warning and the run ({r.returncode}, {r.stderr!r})")
    r = subprocess.run([PROG, "params", "--strict", "-s", "bit.wob=160"], capture_output=True, text=True)
    check(r.returncode == 2 and not r.stdout and r.stderr.count("\n") == 1 and "did you mean kN?" in r.stderr,
          f"--strict: the warning is the error ({r.returncode}, {r.stderr!r})")
    output_units(ex)
    print(f"test_units: {'ok' if failures == 0 else f'{failures} failed'}")
    return 1 if failures else 0


if __name__ == "__main__":
    if len(sys.argv) != 3:
        raise SystemExit(__doc__)
    PROG, SRC = sys.argv[1], sys.argv[2]
    sys.exit(main())
