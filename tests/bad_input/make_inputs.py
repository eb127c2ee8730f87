#!/usr/bin/env python3
"""Writes the input files of the bad-input suite: configs/*.ini (and a few
binary files) and csv/*.csv. Run once by hand after changing it; the files
are kept in the tree, so run.py does not need this script.

usage: make_inputs.py            (writes next to this script)

Every config is the paper's case (configs/paper.ini, the same as
examples/paper.ini without the comments) with one thing broken, so that the
error the program reports can only be that one thing. Line numbers of
paper.ini that cases.txt relies on: 17 [bit], 19 wob, 21 [drive], 22 rpm,
25 mu_s, 26 mu_k, 29 ratio, 30 model.
"""
import os
import random

HERE = os.path.dirname(os.path.abspath(__file__))
CFG = os.path.join(HERE, "configs")
CSV = os.path.join(HERE, "csv")

PAPER = """\
[material]
density = 7850
shear_modulus = 80e9

[section.1]
name = drill pipe
length = 2800
od = 0.127
id = 0.1086

[section.2]
name = drill collar
length = 200
od = 0.1651
id = 0.0572

[bit]
radius = 0.108
wob = 160e3

[drive]
rpm = 100

[friction]
mu_s = 0.85 0.80 0.75 0.70 0.65
mu_k = 0.5

[damping]
ratio = 0.1
model = paper
"""
LINES = PAPER.split("\n")[:-1]  # LINES[n - 1] is line n

LUMPED = """\
[lumped]
inertia = 124.7
stiffness = 335.6

[drive]
rpm = 100

[friction]
static_torque = 9792 9216 8640
kinetic_torque = 5760

[damping]
coefficient = 40.91
"""

HEADER = "t_s,theta_rel_rad,omega_rel_rad_s,bit_speed_rad_s,drive_torque_Nm,friction_torque_Nm,phase"
ROW1 = "0,-29.179825291331262,-10.471975511965978,0,9792,5760,slip"
ROW2 = "0.01,-29.282753776862727,-10.11345597206846,0.35851953989751806,9826.5401564355325,5760,slip"


def line_of(prefix, after=0):
    """The number of the first line of paper.ini after line `after` starting with prefix."""
    for n in range(after + 1, len(LINES) + 1):
        if LINES[n - 1].startswith(prefix):
            return n
    raise KeyError(prefix)


def variant(replace=None, delete=(), append=""):
    """paper.ini with lines replaced ({line: text}), deleted, or text appended."""
    replace = replace or {}
    out = []
    for n, text in enumerate(LINES, 1):
        if n in delete:
            continue
        out.append(replace.get(n, text))
    return "\n".join(out) + "\n" + append


def write(folder, name, data):
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, name), "wb") as f:
        f.write(data.encode("utf-8") if isinstance(data, str) else data)


def configs():
    L = line_of
    sec1, sec2 = L("[section.1]"), L("[section.2]")
    c = {
        "paper.ini": PAPER,
        "lumped.ini": LUMPED,
        # missing keys
        "missing-rpm.ini": variant(delete={L("rpm")}),
        "missing-wob.ini": variant(delete={L("wob")}),
        "missing-od.ini": variant(delete={L("od", sec2)}),
        "missing-mu_k.ini": variant(delete={L("mu_k")}),
        "missing-damping.ini": variant(delete={L("ratio")}),
        "missing-section1.ini": variant(delete=set(range(sec1, sec2))),
        # unknown keys and sections
        "unknown-key.ini": variant({L("wob"): "wob = 160e3\ndiameter = 0.2"}),
        "unknown-section.ini": variant(append="\n[motor]\npower = 1\n"),
        "unknown-section-key.ini": variant({L("id", sec1): "id = 0.1086\ncolour = red"}),
        # duplicates
        "dup-key.ini": variant({L("rpm"): "rpm = 100\nrpm = 90"}),
        "dup-section.ini": variant(append="\n[bit]\nradius = 0.1\n"),
        "dup-section-numbered.ini": variant(append="\n[section.2]\nlength = 10\n"),
        "dup-section-alias.ini": variant(append="\n[section.01]\nlength = 10\n"),
        # empty values
        "empty-value.ini": variant({L("rpm"): "rpm ="}),
        "empty-list.ini": variant({L("mu_s"): "mu_s ="}),
        "empty-name.ini": variant({L("name"): "name ="}),
        # not numbers
        "nonnumber.ini": variant({L("wob"): "wob = heavy"}),
        "nan.ini": variant({L("wob"): "wob = nan"}),
        "inf.ini": variant({L("length", sec1): "length = inf"}),
        "neg-inf.ini": variant({L("ratio"): "ratio = -inf"}),
        "huge.ini": variant({L("length", sec1): "length = 1e400"}),
        "hex.ini": variant({L("rpm"): "rpm = 0x10"}),
        "comma-decimal.ini": variant({L("rpm"): "rpm = 1,5"}),
        "unit-suffix.ini": variant({L("rpm"): "rpm = 100 ft"}),
        "hash-comment.ini": variant({L("rpm"): "rpm = 100 # rev/min"}),
        "list-bad-item.ini": variant({L("mu_s"): "mu_s = 0.85 0.8x 0.75"}),
        "too-many-cases.ini": variant({L("mu_s"): "mu_s = " + " ".join(["1"] * 65)}),
        # out of range
        "neg-length.ini": variant({L("length", sec1): "length = -2800"}),
        "zero-length.ini": variant({L("length", sec2): "length = 0"}),
        "zero-od.ini": variant({L("od", sec1): "od = 0"}),
        "od-in-kg.ini": variant({L("od", sec1): "od = 0.127 kg"}),
        "neg-od.ini": variant({L("od", sec2): "od = -0.1651"}),
        "neg-id.ini": variant({L("id", sec1): "id = -0.01"}),
        "id-eq-od.ini": variant({L("id", sec2): "id = 0.1651"}),
        "id-gt-od.ini": variant({L("id", sec1): "id = 0.2"}),
        "mus-lt-muk.ini": variant({L("mu_s"): "mu_s = 0.85 0.4"}),
        "neg-damping.ini": variant({L("ratio"): "ratio = -0.1"}),
        "neg-coefficient.ini": variant({L("ratio"): "coefficient = -40"}),
        "ratio-and-coefficient.ini": variant({L("ratio"): "ratio = 0.1\ncoefficient = 40"}),
        "zero-rpm.ini": variant({L("rpm"): "rpm = 0"}),
        "neg-rpm.ini": variant({L("rpm"): "rpm = -100"}),
        "neg-zero-rpm.ini": variant({L("rpm"): "rpm = -0"}),
        "unknown-model.ini": variant({L("model"): "model = coulomb"}),
        "model-capitalised.ini": variant({L("model"): "model = Paper"}),
        "zero-shear-modulus.ini": variant({L("shear_modulus"): "shear_modulus = 0"}),
        "neg-radius.ini": variant({L("radius"): "radius = -0.108"}),
        "neg-mu_k.ini": variant({L("mu_k"): "mu_k = -0.5"}),
        "lumped-and-sections.ini": variant(append="\n[lumped]\ninertia = 124.7\nstiffness = 335.6\n"),
        "lumped-no-stiffness.ini": LUMPED.replace("stiffness = 335.6\n", ""),
        "lumped-zero-inertia.ini": LUMPED.replace("inertia = 124.7", "inertia = 0"),
        "static-below-kinetic.ini": LUMPED.replace("9792 9216 8640", "9792 5000"),
        "mu_s-and-static-torque.ini": variant({L("mu_k"): "mu_k = 0.5\nstatic_torque = 9000"}),
        # structure
        "empty.ini": "",
        "comments-only.ini": "; a config of comments only\n# another comment\n\n   ; indented\n",
        "whitespace-only.ini": "   \n\t\n\n \t \n",
        "key-outside-section.ini": "stray_key = 1\n" + PAPER,
        "not-ini-line.ini": variant(append="this is not ini\n"),
        "unterminated-section.ini": variant({L("[bit]"): "[bit"}),
        "section-0.ini": variant({sec1: "[section.0]"}),
        "section-1001.ini": variant(append="\n[section.1001]\nlength = 1\n"),
        "section-x.ini": variant({sec2: "[section.x]"}),
        "section-gap.ini": variant({sec2: "[section.3]"}),
        "long-line.ini": variant(append="; " + "x" * 250 + "\n"),
        "long-name.ini": variant({L("name"): "name = " + "p" * 100}),
        "start-nan.ini": variant(append="\n[start]\ntheta_rel = nan\nbit_speed = 0\n"),
        # binary garbage
        "nul-byte.ini": PAPER.encode() + b"\x00\x01\x02garbage\n",
        "invalid-utf8-value.ini": variant({L("rpm"): "RPM_PLACEHOLDER"}).encode()
        .replace(b"RPM_PLACEHOLDER", b"rpm = 1\xff\xfe00"),
        "invalid-utf8-key.ini": variant({L("radius"): "RADIUS_PLACEHOLDER"}).encode()
        .replace(b"RADIUS_PLACEHOLDER", b"radi\xc3\x28us = 0.108"),
        "invalid-utf8-section.ini": variant({L("[drive]"): "DRIVE_PLACEHOLDER"}).encode()
        .replace(b"DRIVE_PLACEHOLDER", b"[dr\xe9ive]"),
    }
    # schedules ([schedule], issue 13) on the paper's string lumped in 4 elements
    lumped4 = variant({line_of("model"): "model = kelvin-voigt"}, append="\n[string]\nmodel = lumped\nelements = 4\n")
    for name, lines in {
        "schedule-ok.ini": "5 s = drive.rpm 60 rpm over 2 s\n",
        "schedule-key.ini": "5 s = drive.tuning stiff\n",
        "schedule-time.ini": "soon = drive.rpm 60\n",
        "schedule-time-unit.ini": "5 kg = drive.rpm 60\n",
        "schedule-negative-time.ini": "-5 = drive.rpm 60\n",
        "schedule-ramp.ini": "5 s = bit.on_bottom true over 2 s\n",
        "schedule-value.ini": "5 s = drive.rpm fast\n",
        "schedule-value-unit.ini": "5 s = drive.rpm 60 kg\n",
        "schedule-negative.ini": "5 s = drive.rpm -10 rpm\n",
        "schedule-no-value.ini": "5 s = drive.rpm\n",
        "schedule-on-bottom.ini": "5 s = bit.on_bottom maybe\n",
        "schedule-bad-ramp.ini": "5 s = drive.rpm 60 over a while\n",
        "schedule-mode.ini": "5 s = drive.mode turbo\n",
        "schedule-endless-ramp.ini": "1e308 s = drive.rpm 50 over 1e308 s\n",
        "schedule-mode-measured.ini": "5 s = drive.mode measured\n",
        "schedule-pi-no-inertia.ini": "5 s = drive.mode pi\n",
        "schedule-wob.ini": "5 s = bit.wob 100 kN over 2 s\n",
    }.items():
        c[name] = lumped4 + "\n[schedule]\n" + lines
    c["schedule-pendulum.ini"] = variant(append="\n[schedule]\n5 s = drive.rpm 60\n")
    c["schedule-torque-drive.ini"] = lumped4.replace("rpm = 100", "rpm = 100\nmode = torque\ntorque = 5000\ninertia = 500") + \
        "\n[schedule]\n5 s = drive.rpm 60\n"
    c["schedule-wob-torques.ini"] = LUMPED + "\n[string]\nmodel = lumped\n\n[schedule]\n5 s = bit.wob 100 kN\n"
    # the LuGre law (issue 14): a bad sigma in a file, the models that refuse it
    lugre = LUMPED.replace("kinetic_torque = 5760", "kinetic_torque = 5760\nlaw = lugre\nstribeck_speed = 1") + \
        "\n[string]\nmodel = lumped\n"
    c["lugre-negative-stiffness.ini"] = lugre.replace("law = lugre", "law = lugre\nlugre_stiffness = -1e7")
    c["lugre-infinite-damping.ini"] = lugre.replace("law = lugre", "law = lugre\nlugre_damping = inf")
    c["lugre-wob-schedule.ini"] = variant(
        replace={L("mu_k"): "mu_k = 0.5\nlaw = lugre\nstribeck_speed = 1", L("model"): "model = kelvin-voigt"},
        append="\n[string]\nmodel = lumped\nelements = 4\n\n[schedule]\n5 s = bit.wob 100 kN\n")
    c["lugre-pendulum.ini"] = variant(replace={L("mu_k"): "mu_k = 0.5\nlaw = lugre\nstribeck_speed = 1"})
    r = random.Random(20240505)
    c["random-bytes.bin"] = bytes(r.randrange(256) for _ in range(4096))
    c["random-bytes-no-nul.bin"] = bytes(r.randrange(1, 256) for _ in range(4096))
    r = random.Random(7)
    lines = [bytes(r.randrange(1, 256) for _ in range(r.randrange(1, 60))).replace(b"\n", b"") for _ in range(50)]
    c["random-lines.bin"] = b"\n".join(lines) + b"\n"
    return c


def csvs():
    good = HEADER + "\n" + ROW1 + "\n" + ROW2 + "\n"
    return {
        "good.csv": good,
        "empty.csv": "",
        "header-only.csv": HEADER + "\n",
        "wrong-header.csv": "t,theta\n0,1\n",
        "table-no-id.csv": "component,length[ft],od[in]\npipe,9000,5\n",
        "table-id-above-od.csv": "length[ft],od[in],id[in]\n9000,5,5.5\n",
        "table-bad-unit.csv": "length[ft],od[lbm],id[in]\n9000,5,4.276\n",
        "table-good.csv": "component,length[ft],od[in],id[in]\npipe,9000,5,4.276\n",
        "speed-ok.csv": "time[s],speed[rpm]\n0,0\n5,100\n20,100\n",
        "speed-backwards.csv": "time[s],speed[rpm]\n0,0\n5,100\n4,100\n",
        "speed-no-speed.csv": "time[s],torque[kNm]\n0,0\n5,10\n",
        "speed-hz.csv": "time[s],speed[Hz]\n0,0\n5,1.5\n",
        "schedule-ok.csv": "time[s],key,value,ramp[s]\n0,drive.rpm,0 rpm,\n0,drive.rpm,100 rpm,5\n",
        "schedule-no-key.csv": "time[s],value\n0,100 rpm\n",
        "schedule-bad-key.csv": "time[s],key,value\n0,drive.tuning,stiff\n",
        "schedule-bad-time.csv": "time[s],key,value\n-1,drive.rpm,60\n",
        "schedule-bad-unit.csv": "time[kg],key,value\n1,drive.rpm,60\n",
        "header-trailing-space.csv": HEADER + " \n" + ROW1 + "\n",
        "few-fields.csv": HEADER + "\n0,1,2\n",
        "many-fields.csv": HEADER + "\n" + ROW1 + ",extra\n",
        "non-number.csv": HEADER + "\n0,abc,0,0,0,0,stick\n",
        "nan.csv": HEADER + "\n0,nan,0,0,0,0,stick\n",
        "inf.csv": HEADER + "\n0,0,inf,0,0,0,stick\n",
        "empty-field.csv": HEADER + "\n0,,0,0,0,0,stick\n",
        "comma-decimal.csv": HEADER + "\n0,1,5,0,0,0,0,stick\n",
        "unknown-phase.csv": HEADER + "\n0,0,0,0,0,0,sliding\n",
        "time-backwards.csv": HEADER + "\n1,0,0,0,0,0,stick\n0.5,0,0,0,0,0,stick\n",
        "blank-line.csv": HEADER + "\n" + ROW1 + "\n\n" + ROW2 + "\n",
        "long-line.csv": HEADER + "\n0," + "1" * 2000 + ",0,0,0,0,stick\n",
        "nul-byte.csv": (HEADER + "\n" + ROW1 + "\n").encode() + b"0.01,0,0\x00,0,0,0,slip\n",
        # records for `fit` (issue 14)
        "fit-good.csv": "t[s],bit_speed[rpm],bit_torque[kNm]\n0,0,1\n0.5,10,2\n1,20,3\n1.5,0,4\n2,5,5\n",
        "fit-no-time.csv": "bit_speed[rpm],bit_torque[kNm]\n0,1\n10,2\n20,3\n",
        "fit-no-channel.csv": "t[s],pressure[psi]\n0,1\n1,2\n2,3\n",
        "fit-backwards.csv": "t[s],bit_speed[rpm]\n0,0\n1,10\n0.5,20\n2,0\n",
        "fit-nan.csv": "t[s],bit_speed[rpm]\n0,0\n1,NaN\n2,0\n",
        "fit-wrong-unit.csv": "t[s],bit_speed[m]\n0,0\n1,10\n2,0\n",
        "fit-two-rows.csv": "t[s],bit_speed[rpm]\n0,0\n1,10\n",
        # case lists for `sweep --cases` (issue 15)
        "cases-bad-key.csv": "friction.mu_s,drive.nope\n0.8,60\n",
        "cases-bad-number.csv": "friction.mu_s,drive.rpm\n0.8,sixty\n",
        "cases-few-fields.csv": "friction.mu_s,drive.rpm\n0.8\n",
        "cases-header-only.csv": "friction.mu_s,drive.rpm\n",
    }


def main():
    for name, data in configs().items():
        write(CFG, name, data)
    for name, data in csvs().items():
        write(CSV, name, data)


if __name__ == "__main__":
    main()
