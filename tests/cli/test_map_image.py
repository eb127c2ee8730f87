#!/usr/bin/env python3
"""End-to-end tests of the stability map's picture, `map --image` (issue 12).

usage: test_map_image.py STICKSLIP_BINARY SOURCE_DIR

On tests/cli/configs/paper.ini (PLplot's svg device keeps every text as a
<text> element and every image cell as a filled polyline):
  - the axes of a friction.mu_s x drive.rpm map and of a section.2.od x
    bit.wob map are named by quantity, symbol and unit (the unit as
    `stickslip keys` gives it, rev/min shown as rpm; the section by number
    and by the name the config gives it);
  - the caption under the title holds the config file, the fixed W_B, mu_K
    and xi as the config gives them, and none of the swept keys (not even
    through an -s override of one);
  - --zrange LO:HI: the colour bar's tick labels run from LO to HI; two maps
    of different data (one a part of the other) colour their common cells
    alike with the same --zrange (and not without it); values outside are
    clipped to the colour of the nearer end, no cell left out;
  - --zrange refused without --image and with bad values (exit 2, one line
    naming the option).
Prints failed checks and "N passed, M failed"; exits non-zero on failure.
"""
import configparser
import csv
import io
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from clitest import BIN, SRC, check, finish, run  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "plot"))
from svg_page import SvgPage  # noqa: E402

PAPER_INI = os.path.join(SRC, "tests", "cli", "configs", "paper.ini")
MU_S_GRID = "friction.mu_s=0.55:1.0:10"


def ini_number(section, key):
    """A number of paper.ini as the config gives it (inline ; comments off)."""
    cp = configparser.ConfigParser(inline_comment_prefixes=(";",))
    cp.read(PAPER_INI)
    return float(cp[section][key].split()[0])


def ini_text(section, key):
    cp = configparser.ConfigParser(inline_comment_prefixes=(";",))
    cp.read(PAPER_INI)
    return cp[section][key].strip()


def key_unit(key):
    """The unit `stickslip keys` lists for key (section.N.od for section.2.od)."""
    parts = key.split(".")
    if parts[0] == "section":
        key = "section.N." + parts[-1]
    for line in run("keys").splitlines():
        words = line.split()
        if words and words[0] == key:
            return words[1]
    return None


class Svg(SvgPage):
    """A map's page (tests/plot/svg_page.py): its colour bar and its cells."""

    def colorbar_ticks(self):
        """The tick labels of the colour bar: the column of numbers furthest right."""
        cols = {}
        for x, y, v in self.numbers():
            cols.setdefault(round(x, 1), []).append((y, v))
        return [v for _, v in sorted(cols[max(cols)])]

    def colorbar_range(self, nx, ny):
        """The values at the colour bar's two ends, read through its tick
        labels (fitted from their positions): its extent is that of the
        filled polylines right of the image's cells."""
        cols = {}
        for x, y, v in self.numbers():
            cols.setdefault(round(x, 1), []).append((y, v))
        ticks = sorted(cols[max(cols)])
        right = max(f[2] for f in self.fills[:nx * ny])
        bar = [f for f in self.fills[nx * ny:] if f[1] >= right]
        if len(ticks) < 2 or not bar:
            return None
        (p0, v0), (p1, v1) = ticks[0], ticks[-1]
        k = (v1 - v0) / (p1 - p0)
        return v0 + k * (min(f[3] for f in bar) - p0), v0 + k * (max(f[4] for f in bar) - p0)

    def cells(self, nx, ny):
        """The image's nx x ny cells: {(i, j): fill}, i along x, j along y, from
        the first nx * ny filled polylines (the image is drawn first), placed
        by their centres."""
        first = self.fills[:nx * ny]
        xs = sorted({round(0.5 * (f[1] + f[2]), 1) for f in first})
        ys = sorted({round(0.5 * (f[3] + f[4]), 1) for f in first})
        if len(xs) != nx or len(ys) != ny:
            return None
        return {(xs.index(round(0.5 * (f[1] + f[2]), 1)), ys.index(round(0.5 * (f[3] + f[4]), 1))): f[0]
                for f in first}


def draw(tmp, name, *args):
    """Runs map --image NAME.svg with args; returns (Svg, CSV rows)."""
    svg, out = os.path.join(tmp, name + ".svg"), os.path.join(tmp, name + ".csv")
    run("map", *args, "--quiet", "-o", out, "--image", svg)
    with open(out) as f:
        rows = list(csv.DictReader(io.StringIO(f.read())))
    return Svg(svg), rows


def caption_of(svg):
    """The caption: the text that names the config file."""
    found = [t for t in svg.text_list() if os.path.basename(PAPER_INI) in t]
    return found[0] if len(found) == 1 else None


def grid(rows, xkey, ykey, field="ssi"):
    """{(x text, y text): value} of the CSV, and the sorted axes' texts."""
    xs = sorted({r[xkey] for r in rows}, key=float)
    ys = sorted({r[ykey] for r in rows}, key=float)
    values = {(r[xkey], r[ykey]): float(r[field]) if r[field] else None for r in rows}
    return values, xs, ys


def test_labels_and_caption(tmp):
    svg, _ = draw(tmp, "mu-rpm", "-c", PAPER_INI, "--x", MU_S_GRID, "--y", "drive.rpm=40:160:7",
                  "-s", "drive.rpm=120")
    texts = svg.text_list()
    check(key_unit("drive.rpm") == "rev/min", f"drive.rpm's unit in `stickslip keys`: {key_unit('drive.rpm')}")
    check("static friction coefficient μS" in texts, f"x label with symbol mu_S: {texts}")
    check("rotary speed [rpm]" in texts, f"y label with its unit: {texts}")
    cap = caption_of(svg)
    check(cap is not None, f"one caption names the config file: {texts}")
    cap = cap or ""
    wob = ini_number("bit", "wob")
    fixed = cap.split("WB = ")[1].split(" N")[0] if "WB = " in cap else ""
    check(fixed != "" and float(fixed) == wob, f"the caption's W_B is the config's {wob:g} N: {cap!r}")
    mu_k = ini_number("friction", "mu_k")
    check(f"μK = {mu_k:g}" in cap, f"the caption's mu_K is the config's {mu_k:g}: {cap!r}")
    xi = ini_number("damping", "ratio")
    check(f"ξ = {xi:g}" in cap, f"the caption's xi is the config's {xi:g}: {cap!r}")
    check("μS" not in cap and "rpm" not in cap and "drive.rpm" not in cap,
          f"the swept mu_S and rotary speed (nor the -s override of drive.rpm) are not in the caption: {cap!r}")
    title = [t for t in texts if "boundary" in t]
    check(len(title) == 1 and svg.texts[texts.index(title[0])][1] > svg.texts[texts.index(cap)][1],
          f"the caption is under the title: {title}")

    # a section key: its number, the config's name for it, its unit
    svg, _ = draw(tmp, "od-wob", "-c", PAPER_INI, "--x", "section.2.od=0.15:0.2:3", "--y", "bit.wob=1e5:2e5:3")
    texts = svg.text_list()
    name, od_unit, wob_unit = ini_text("section.2", "name"), key_unit("section.2.od"), key_unit("bit.wob")
    want = f"outer diameter of section 2 ({name}) [{od_unit}]"
    check(want in texts, f"section key's label {want!r}: {texts}")
    check(f"weight on bit WB [{wob_unit}]" in texts, f"bit.wob's label with symbol and unit: {texts}")
    cap = caption_of(svg) or ""
    rpm = ini_number("drive", "rpm")
    check("WB" not in cap and f"{rpm:g} rpm" in cap,
          f"the swept W_B is not in the caption, the fixed {rpm:g} rpm is: {cap!r}")
    # a key the table does not name: KEY [unit]
    svg, _ = draw(tmp, "atol", "-c", PAPER_INI, "--x", "solver.atol=1e-10:2e-10:2", "--y", "bit.wob=1e5:2e5:2")
    want = f"solver.atol [{key_unit('solver.atol')}]"
    check(want in svg.text_list(), f"fallback label {want!r}: {svg.text_list()}")


def test_zrange(tmp):
    lo, hi = 0.0, 3.0
    # the colour bar runs from LO to HI
    big, rows_big = draw(tmp, "big", "--x", MU_S_GRID, "--y", "drive.rpm=40:160:7", "--zrange", f"{lo:g}:{hi:g}")
    ticks = big.colorbar_ticks()
    check(ticks and min(ticks) == lo and max(ticks) == hi, f"colour bar ticks from {lo:g} to {hi:g}: {ticks}")
    ends = big.colorbar_range(10, 7)
    check(ends and abs(ends[0] - lo) < 0.01 * (hi - lo) and abs(ends[1] - hi) < 0.01 * (hi - lo),
          f"colour bar's ends at {lo:g} and {hi:g}: {ends}")
    # a part of the same map: different data (a smaller largest value)
    small, rows_small = draw(tmp, "small", "--x", MU_S_GRID, "--y", "drive.rpm=100:160:4", "--zrange",
                             f"{lo:g}:{hi:g}")
    v_big, xs, ys_big = grid(rows_big, "friction.mu_s", "drive.rpm")
    v_small, _, ys_small = grid(rows_small, "friction.mu_s", "drive.rpm")
    check(max(v for v in v_small.values() if v is not None) < max(v for v in v_big.values() if v is not None),
          "the two maps' data differ")
    cb, cs = big.cells(len(xs), len(ys_big)), small.cells(len(xs), len(ys_small))
    check(cb is not None and cs is not None, "one filled cell per map cell")
    common = [(x, y) for (x, y) in v_small if (x, y) in v_big]
    check(len(common) == len(xs) * len(ys_small), f"the small map's cells are the big one's: {len(common)}")
    if cb and cs:
        same = all(cb[xs.index(x), ys_big.index(y)] == cs[xs.index(x), ys_small.index(y)] for x, y in common)
        check(same, "with the same --zrange the common cells have the same colours")
        # without it each map has its own scale (0 to its largest value)
        big0, _ = draw(tmp, "big0", "--x", MU_S_GRID, "--y", "drive.rpm=40:160:7")
        small0, _ = draw(tmp, "small0", "--x", MU_S_GRID, "--y", "drive.rpm=100:160:4")
        cb0, cs0 = big0.cells(len(xs), len(ys_big)), small0.cells(len(xs), len(ys_small))
        differ = cb0 and cs0 and any(cb0[xs.index(x), ys_big.index(y)] != cs0[xs.index(x), ys_small.index(y)]
                                     for x, y in common if v_big[x, y])
        check(differ, "without --zrange the common cells' colours differ (the scales differ)")

    # values outside are clipped to the ends, not left out
    lo, hi = 0.5, 1.5
    svg, rows = draw(tmp, "clip", "--x", MU_S_GRID, "--y", "drive.rpm=40:160:7", "--zrange", f"{lo:g}:{hi:g}")
    values, xs, ys = grid(rows, "friction.mu_s", "drive.rpm")
    cells = svg.cells(len(xs), len(ys))
    check(cells is not None and len(cells) == len(values), "every cell drawn under --zrange")
    ticks = svg.colorbar_ticks()
    ends = svg.colorbar_range(len(xs), len(ys))
    check(ticks and lo <= min(ticks) and max(ticks) <= hi and ends and abs(ends[0] - lo) < 0.01 * (hi - lo) and
          abs(ends[1] - hi) < 0.01 * (hi - lo), f"colour bar from {lo:g} to {hi:g}: ticks {ticks}, ends {ends}")
    if cells:
        colour = {(x, y): cells[xs.index(x), ys.index(y)] for (x, y) in values}
        below = {colour[k] for k, v in values.items() if v <= lo}
        above = {colour[k] for k, v in values.items() if v >= hi}
        inside = {colour[k] for k, v in values.items() if lo < v < hi}
        check(any(v < lo for v in values.values()) and any(v > hi for v in values.values()),
              "the map has values below LO and above HI")
        check(len(below) == 1 and len(above) == 1 and below != above,
              f"values below LO share one colour, above HI another: {below} {above}")
        check(not (inside & (below | above)), "values inside the range have colours of their own")


def test_bad(tmp):
    out = os.path.join(tmp, "bad.csv")
    base = ["map", "--x", "drive.rpm=50:60:2", "--y", "bit.wob=1e5:2e5:2", "-o", out]
    cases = [["--zrange", "0:1"], ["--image", os.path.join(tmp, "b.svg"), "--zrange", "1:0"],
             ["--image", os.path.join(tmp, "b.svg"), "--zrange", "0:inf"],
             ["--image", os.path.join(tmp, "b.svg"), "--zrange", "nan:1"],
             ["--image", os.path.join(tmp, "b.svg"), "--zrange", "2"],
             ["--image", os.path.join(tmp, "b.svg"), "--zrange", "1:1"]]
    for extra in cases:
        p = subprocess.run([BIN, *base, *extra], stdin=subprocess.DEVNULL, capture_output=True, text=True)
        lines = p.stderr.splitlines()
        check(p.returncode == 2 and len(lines) == 1 and "--zrange" in lines[0] and extra[-1] in lines[0]
              and not os.path.exists(out) and not os.path.exists(os.path.join(tmp, "b.svg")),
              f"{extra}: exit 2, one line naming --zrange and the value: {p.returncode} {p.stderr!r}")


def main():
    with tempfile.TemporaryDirectory() as tmp:
        test_labels_and_caption(tmp)
        test_zrange(tmp)
        test_bad(tmp)
    finish()


main()
