#!/usr/bin/env python3
"""Writes the seed corpora of the fuzz targets into fuzz/corpus/<target>/:
valid inputs (the examples, the test configs, CSVs from `stickslip simulate`)
and the broken ones the CLI tests reject. Run from anywhere after
`make build` (it needs ./build/stickslip for the CSVs):
    python3 fuzz/make-corpus.py
"""
import os
import shutil
import subprocess
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
CORPUS = os.path.join(HERE, "corpus")
STICKSLIP = os.path.join(ROOT, "build", "stickslip")


def read(*parts):
    with open(os.path.join(ROOT, *parts), "rb") as f:
        return f.read()


def put(target, name, data):
    d = os.path.join(CORPUS, target)
    os.makedirs(d, exist_ok=True)
    if isinstance(data, str):
        data = data.encode()
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)


def config_seeds():
    paper = read("examples", "paper.ini").decode()
    put("config", "examples-paper.ini", paper)
    put("config", "examples-lumped.ini", read("examples", "lumped.ini"))
    put("config", "tests-paper.ini", read("tests", "cli", "configs", "paper.ini"))
    put("config", "tests-lumped.ini", read("tests", "cli", "configs", "lumped.ini"))
    put("config", "examples-navarro-lopez-cortes.ini", read("examples", "navarro-lopez-cortes.ini"))
    put("config", "lumped-pi.ini", "[string]\nmodel = lumped\nelements = 6\n[section.1]\nlength = 2800\nod = 0.127\n"
        "id = 0.1086\n[section.2]\nlength = 200\nod = 0.1651\nid = 0.0572\n[bit]\nradius = 0.108\nwob = 160e3\n"
        "inertia = 20\n[drive]\nrpm = 100\nmode = pi\ninertia = 500\ntuning = stiff\n[friction]\nmu_s = 0.9\n"
        "mu_k = 0.5\nlaw = exponential\nstribeck_speed = 2\n[damping]\nratio = 0.1\n[solver]\nmethod = cvode\n")
    lines = paper.splitlines()
    valid = {
        "viscous-bit.ini": paper.replace("model = paper", "model = viscous-bit"),
        "kelvin-voigt.ini": paper.replace("model = paper", "model = kelvin-voigt"),
        "three-sections.ini": paper + "\n[section.3]\nname = bha\nlength = 30\nod = 0.2\nid = 0\n"
                              "density = 8000\nshear_modulus = 79e9\n",
        "start-state.ini": paper + "\n[start]\ntheta_rel = -20\nbit_speed = 5\n",
        "coefficient.ini": paper.replace("ratio = 0.1", "coefficient = 40.9"),
        "many-cases.ini": paper.replace("mu_s = 0.85 0.80 0.75 0.70 0.65",
                                        "mu_s = " + " ".join("%.2f" % (0.5 + i / 100) for i in range(64))),
        "crlf.ini": paper.replace("\n", "\r\n"),
        "bom.ini": "\ufeff" + paper,
        "hash-comments.ini": "# comment\n" + paper.replace("; ", "# "),
        "minimal-lumped.ini": "[lumped]\ninertia=1\nstiffness=1\n[drive]\nrpm=1\n[friction]\n"
                              "static_torque=2\nkinetic_torque=1\n[damping]\nratio=0\n",
        "tiny-numbers.ini": "[lumped]\ninertia = 1e-300\nstiffness = 4.9406564584124654e-324\n[drive]\n"
                            "rpm = 1e308\n[friction]\nstatic_torque = 1e308\nkinetic_torque = 0\n"
                            "[damping]\nratio = 0.999999\n",
        "spaces.ini": "  [drive]  \n  rpm   =   100  \n" + paper.replace("[drive]\nrpm = 100\n", ""),
    }
    broken = {
        "empty.ini": "",
        "dupkey.ini": paper.replace("rpm = 100", "rpm = 100\nrpm = 90"),
        "dupsec.ini": paper + "\n[bit]\nradius = 0.1\n",
        "dupsec2.ini": paper.replace("[drive]\nrpm", "[drive]\n[bit]\nrpm"),
        "outside.ini": "stray_key = 1\n" + paper,
        "long.ini": paper + "; " + "x" * 230 + "\n",
        "line-199.ini": "; " + "x" * 197 + "\n[drive]\nrpm = abc\n",
        "longv.ini": paper.replace("name = drill pipe", "name = " + "p" * 201),
        "nul.ini": paper.encode() + b"\x00\x01\x02garbage\n",
        "garbage.ini": bytes(range(1, 256)),
        "gap.ini": paper.replace("[section.2]", "[section.3]"),
        "both.ini": paper + "\n[lumped]\ninertia = 124.7\nstiffness = 335.6\n",
        "norpm.ini": "\n".join(l for l in lines if not l.startswith("rpm")),
        "nowob.ini": "\n".join(l for l in lines if not l.startswith("wob")),
        "noid.ini": paper.replace("id = 0.0572", ""),
        "nodamp.ini": paper.replace("ratio = 0.1", ""),
        "comma-decimal.ini": paper.replace("rpm = 100", "rpm = 1,5"),
        "unknown-key.ini": paper.replace("[bit]", "[bit]\ndiameter = 0.2"),
        "unknown-section.ini": paper + "\n[motor]\npower = 1\n",
        "not-ini.ini": paper + "\nthis is not ini\n",
        "lumped-no-stiffness.ini": "[lumped]\ninertia = 1\n[drive]\nrpm = 1\n",
        "mu-s-below-mu-k.ini": paper.replace("mu_k = 0.5", "mu_k = 0.9"),
        "id-above-od.ini": paper.replace("id = 0.1086", "id = 0.2"),
        "section-0.ini": paper.replace("[section.1]", "[section.0]"),
        "section-1001.ini": paper.replace("[section.2]", "[section.1001]"),
        "hex-nan-inf.ini": paper.replace("rpm = 100", "rpm = 0x1p3").replace("wob = 160e3", "wob = nan")
                           .replace("density = 7850", "density = inf"),
        "overflow.ini": paper.replace("wob = 160e3", "wob = 1e400"),
        "too-many-cases.ini": paper.replace("mu_s = 0.85 0.80 0.75 0.70 0.65", "mu_s = " + "0.9 " * 65),
        "unterminated-section.ini": "[drive\nrpm = 100\n",
        "name-control-char.ini": paper.replace("name = drill pipe", "name = drill\x01pipe"),
        "torques-and-mu.ini": paper.replace("mu_k = 0.5", "mu_k = 0.5\nstatic_torque = 9000"),
    }
    for name, text in list(valid.items()) + list(broken.items()):
        put("config", name, text)


def override_seeds():
    seeds = {
        "empty": "",
        "wob": "bit.wob=150e3",
        "mu-s-list": "friction.mu_s=0.9 0.6",
        "models": "damping.model=kelvin-voigt\ndamping.model=viscous-bit\ndamping.model = paper ",
        "section-2-length": "section.2.length=250",
        "section-1": "section.1.od=0.14\nsection.1.id=0.12\nmaterial.density=7800\nsection.2.shear_modulus=79e9",
        "drive-damping": "drive.rpm=60\ndamping.ratio=0.2",
        "twice": "bit.wob=1\nbit.wob=160e3",
        "spaces": "bit.wob = 150e3 ",
        "start": "start.theta_rel=-20\nstart.bit_speed=5",
        "section-3": "section.3.length=10\nsection.3.od=0.2\nsection.3.id=0.1\nsection.3.name=bha",
        "no-equals": "bit.wob",
        "no-key": "=5",
        "no-section": "wob=5",
        "unknown-section": "foo.bar=1",
        "unknown-key": "bit.bar=1",
        "unknown-section-key": "section.1.colour=red",
        "section-0": "section.0.length=1",
        "not-numbers": "bit.wob=abc\nbit.wob=nan\nbit.wob=inf\nbit.wob=1e400\nbit.wob=0x10\nbit.wob=1,5",
        "empty-value": "bit.wob=",
        "list-non-number": "friction.mu_s=0.9 abc",
        "out-of-range": "section.1.length=-5",
        "id-equals-od": "section.2.id=0.1651",
        "mu-s-below": "friction.mu_s=0.4",
        "mu-k-above": "friction.mu_k=0.7",
        "ratio-and-coefficient": "damping.coefficient=40",
        "unknown-model": "damping.model=coulomb",
        "zero-rpm": "drive.rpm=0",
        "lumped-with-sections": "lumped.inertia=100\nlumped.stiffness=300",
        "mu-with-torque": "friction.static_torque=9000",
        "section-gap": "section.3.length=10",
        "long-key": "section." + "1" * 300 + ".length=1",
        "section-1000": "section.1000.length=1\nsection.1000.od=1\nsection.1000.id=0",
        "huge": "bit.wob=1.7976931348623157e308\nbit.radius=1.7976931348623157e308",
        "subnormal": "drive.rpm=4.9406564584124654e-324",
    }
    for name, text in seeds.items():
        put("override", name, text)


def csv_seeds():
    header = ("t_s,theta_rel_rad,omega_rel_rad_s,bit_speed_rad_s,drive_torque_Nm,friction_torque_Nm,phase")
    runs = {
        "case1.csv": ["--duration", "0.05"],
        "case4.csv": ["--case", "4", "--duration", "0.05"],
        "rest.csv": ["--start", "rest", "--duration", "0.05"],
        "events.csv": ["--duration", "5", "--dt", "0.1"],
        "back-slip.csv": ["--start", "state", "-s", "start.theta_rel=40", "-s", "start.bit_speed=0",
                          "--duration", "3", "--dt", "0.05"],
        "lumped.csv": ["-c", os.path.join(ROOT, "examples", "lumped.ini"), "--duration", "0.05"],
        "viscous-bit.csv": ["-s", "damping.model=viscous-bit", "--duration", "2", "--dt", "0.05"],
        "chain.csv": ["--model", "lumped", "--elements", "4", "--duration", "3", "--dt", "0.05"],
        "chain-pi.csv": ["--model", "lumped", "--elements", "4", "-s", "drive.mode=pi", "-s", "drive.inertia=500",
                         "--duration", "3", "--dt", "0.1"],
    }
    with tempfile.TemporaryDirectory() as d:
        for name, args in runs.items():
            out = os.path.join(d, name)
            subprocess.run([STICKSLIP, "simulate", "-o", out] + args, check=True, stdin=subprocess.DEVNULL)
            with open(out, "rb") as f:
                put("csv", name, f.read())
    with open(os.path.join(CORPUS, "csv", "case1.csv")) as f:
        lines = f.read().splitlines()
    row = lines[1]
    broken = {
        "bad-header.csv": "t_s,x\n" + row + "\n",
        "empty.csv": "",
        "header-only.csv": header + "\n",
        "few-fields.csv": header + "\n" + row + "\n0.5,1,2,3\n",
        "many-fields.csv": header + "\n" + row + ",1\n",
        "not-number.csv": header + "\n" + row + "\n0.5,1,2,abc,4,5,slip\n",
        "infinite.csv": header + "\n0.5,inf,2,3,4,5,slip\n",
        "empty-field.csv": header + "\n0.5,,2,3,4,5,slip\n",
        "bad-phase.csv": header + "\n" + row + "\n0.5,1,2,3,4,5,stuck\n",
        "backwards.csv": header + "\n1,1,2,3,4,5,slip\n0.5,1,2,3,4,5,slip\n",
        "blank-line.csv": header + "\n" + row + "\n\n" + row + "\n",
        "nul.csv": header + "\n" + row[:5] + "\0" + row[5:] + "\n",
        "long-line.csv": header + "\n" + "1" * 1500 + "\n",
        "line-1024.csv": header + "\n" + "0," * 5 + "0" * (1024 - 16) + ",stick\n",
        "crlf.csv": "\r\n".join(lines[:8]) + "\r\n",
        "no-final-newline.csv": "\n".join(lines[:5]),
        "phases.csv": header + "\n0,0,0,0,0,0,stick\n0,0,0,0,0,0,slip\n1,1e308,-1e308,4.9e-324,0,0,back-slip\n",
        "hex.csv": header + "\n0x1p3,1,2,3,4,5,slip\n",
    }
    for name, text in broken.items():
        put("csv", name, text)


def number_seeds():
    seeds = ["0.85", "-1.5e-3", "  7850 ", "80e9", "160e3", "1e400", "1e-400", "4.9406564584124654e-324",
             "2.2250738585072014e-308", "1.7976931348623157e308", "1.7976931348623159e308", "nan", "inf",
             "-inf", "0x1p3", "1,5", ".5", "5.", "+.5e+3", "-0", "", " ", "1e", "e5", "1.5.2", "5m",
             "0" * 40 + "1", "0." + "0" * 330 + "1", "1" * 320, "\t1\n", "1e-5", "123456789012345678",
             "0.1 0.2", "+-1", "."]
    for i, s in enumerate(seeds):
        put("number", "seed-%02d" % i, s)
    # A few doubles as raw bits (the round trip of cli_format_double).
    import struct
    for i, v in enumerate([0.1, 1e16, 9.999999999999999e22, 5e-324, 1.7976931348623157e308, -2.5e-6, 1e27, 1e-28]):
        put("number", "bits-%02d" % i, struct.pack("<d", v))


if __name__ == "__main__":
    if os.path.isdir(CORPUS):
        shutil.rmtree(CORPUS)
    config_seeds()
    override_seeds()
    csv_seeds()
    number_seeds()
    for t in sorted(os.listdir(CORPUS)):
        files = os.listdir(os.path.join(CORPUS, t))
        print("%s: %d seeds, largest %d bytes" % (t, len(files),
              max(os.path.getsize(os.path.join(CORPUS, t, f)) for f in files)))
