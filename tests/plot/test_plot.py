#!/usr/bin/env python3
"""Tests of the figures: `stickslip plot` and the figures of the study.

usage: test_plot.py STICKSLIP_BINARY

Checks, on the paper's case (Tang et al. 2015, Sect. 3.1):
  - golden structure of the SVGs (PLplot's svg device): one curve per
    friction case in the paper's colours, the tick labels of each axis, the
    legend entries in order, and the curves themselves read back through the
    tick labels (Fig. 2 runs between -30.68 and -7.31 rad for mu_S = 0.85 and
    settles at -17.16 rad for 0.70 and 0.65; the torque, friction and speed
    extremes of Table 1's cases; vertical jumps of the friction torque; the
    stick line of Fig. 6 at -phi);
  - the summary sheet (five panels, legend);
  - byte-reproducibility of SVG and PNG, and the study's figures equal to
    `plot`'s;
  - the PNGs (decoded here with zlib and struct): size, white background,
    curves drawn inside the axes, the five paper colours present;
  - CSV input: the curves equal those simulated from the config, overlays,
    and a strict parser (every malformed file is exit 2 naming file:line);
  - the lumped string (--model lumped, examples/navarro-lopez-cortes.ini):
    every figure from the config (one curve per case, from rest, relative to
    the top drive, the friction as the pendulum's, the stick line only for a
    speed drive), the same curves from `simulate --model lumped` CSVs, and
    malformed lumped CSVs;
  - the distributed string (a deviated well off bottom with a PI drive,
    written here): the time series from the config and from its simulate
    CSV alike; --what profile (torque and speed against md, one colour per
    time, the stuck runs in the strip equal to simulate --profile's); --what
    depth-time (md downwards, stuck cells black, colour bar, at most
    1000 x 500 cells); both byte-reproducible; their bad options rejected;
  - every error path (exit status, one "stickslip: " line on stderr, empty
    stdout, no file or temporary left, an existing target untouched), a
    missing PLplot driver (exit 1), and that nothing ever reads stdin
    (</dev/null, closed stdin, an open pipe that never delivers).

Prints one line per failed check and a last line "N passed, M failed"; exits
non-zero if any check failed. Every output goes to a temporary directory.
"""
import glob
import json
import os
import shutil
import struct
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET
import zlib

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from svg_page import SvgPage  # noqa: E402

if len(sys.argv) != 2:
    sys.stderr.write("usage: test_plot.py STICKSLIP_BINARY\n")
    sys.exit(2)
BIN = os.path.abspath(sys.argv[1])

SVG_NS = "{http://www.w3.org/2000/svg}"
# The paper's colours in its order of mu_S (blue 0.85, brown 0.80, green 0.75,
# black 0.70, red 0.65), as cli/plot.c draws them.
PAPER_COLOURS = ["#1F5AC8", "#8C5119", "#1E8C32", "#000000", "#D71E1E"]
PAPER_RGB = [(31, 90, 200), (140, 81, 25), (30, 140, 50), (0, 0, 0), (215, 30, 30)]
STICK_COLOUR = "#5A5A5A"
GRID_COLOUR = "#E1E1E1"
STICK_TEXT = "stick: \u03b8\u0307Br = \u2212\u03d5"
STRING_STICK_TEXT = "stick: \u03c9bit = 0"  # the lumped and distributed strings: the bit at rest
# The whole palette: the paper's five, then the colours that follow.
PALETTE = PAPER_COLOURS + ["#EB8200", "#7D3CA5", "#00969B", "#CD3296", "#787878"]
PAPER_LABELS = ["\u03bcS = 0.85", "\u03bcS = 0.8", "\u03bcS = 0.75", "\u03bcS = 0.7", "\u03bcS = 0.65"]
PHI = 100 * 2 * 3.141592653589793 / 60  # table speed, rad/s
FIGURES = ["fig2-displacement", "fig3-torque", "fig4-friction", "fig5-velocity", "fig6-phase"]
WHAT = ["displacement", "torque", "friction", "velocity", "phase"]
HEADER = "t_s,theta_rel_rad,omega_rel_rad_s,bit_speed_rad_s,drive_torque_Nm,friction_torque_Nm,phase"
LUMPED_HEADER = ("t_s,bit_angle_rad,bit_speed_rad_s,bit_torque_Nm,friction_torque_Nm,drive_speed_rad_s,"
                 "set_point_rad_s,drive_torque_Nm,surface_torque_Nm,twist_rad,phase")
# the lumped columns before the set point had one (still read)
LUMPED_HEADER_V1 = ("t_s,bit_angle_rad,bit_speed_rad_s,bit_torque_Nm,friction_torque_Nm,drive_speed_rad_s,"
                    "drive_torque_Nm,surface_torque_Nm,twist_rad,phase")
# The lumped string, kept short: 10 elements, 4 s (case 1 breaks away at 2.65 s).
LUMPED = ["--model", "lumped", "--elements", "10"]
LUMPED_RUN = ["--duration", "4", "--dt", "0.002"]
NLC = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "examples", "navarro-lopez-cortes.ini")

passed = 0
failed = 0
TMP = None


def check(name, ok, detail=""):
    global passed, failed
    if ok:
        passed += 1
    else:
        failed += 1
        line = "FAIL: " + name
        if detail:
            line += ": " + str(detail)
        print(line.replace("\n", "\\n")[:2000], flush=True)
    return ok


# ---------------------------------------------------------------- running

class Result:
    def __init__(self, rc, out, err):
        self.rc, self.out, self.err = rc, out, err

    def __repr__(self):
        return "exit %r, stdout %r, stderr %r" % (self.rc, self.out[:200], self.err[:300])


def run(args, cwd=None, env=None, stdin="devnull", timeout=60):
    """Runs the binary; stdin is "devnull", "closed" or "pipe" (open, never written)."""
    e = dict(os.environ)
    if env:
        e.update(env)
    cmd = [BIN] + list(args)
    if stdin == "closed":
        cmd = ["sh", "-c", 'exec "$0" "$@" <&-'] + cmd
    try:
        p = subprocess.Popen(cmd, stdin=subprocess.PIPE if stdin == "pipe" else subprocess.DEVNULL,
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, cwd=cwd or TMP, env=e)
        try:
            out, err = p.communicate(timeout=timeout) if stdin != "pipe" else _communicate_open(p, timeout)
        except subprocess.TimeoutExpired:
            p.kill()
            p.communicate()
            return Result("timeout", "", "")
        return Result(p.returncode, out.decode("utf-8", "replace"), err.decode("utf-8", "replace"))
    except OSError as exc:
        return Result("oserror", "", str(exc))


def _communicate_open(p, timeout):
    """Waits for p with its stdin pipe left open (a read would block)."""
    import threading
    out, err = [], []
    t1 = threading.Thread(target=lambda: out.append(p.stdout.read()))
    t2 = threading.Thread(target=lambda: err.append(p.stderr.read()))
    t1.start()
    t2.start()
    p.wait(timeout=timeout)
    t1.join()
    t2.join()
    p.stdin.close()
    return out[0], err[0]


def run_ok(name, args, **kw):
    r = run(args, **kw)
    check(name + ": exit 0, empty stderr", r.rc == 0 and r.err == "", repr(r))
    return r


def one_error_line(err):
    return err.endswith("\n") and err.count("\n") == 1 and err.startswith("stickslip: ")


def expect_error(name, args, status, needles=(), folder=None, before=None, untouched=None, **kw):
    """A failing command: exit status, one "stickslip: " line naming the needles,
    empty stdout; `folder` holds exactly the files `before` afterwards (nothing
    written, no temporary left); `untouched` = (path, bytes) still equal."""
    r = run(args, **kw)
    check(name + ": exit %d" % status, r.rc == status, repr(r))
    check(name + ": one stderr line starting 'stickslip: '", one_error_line(r.err), repr(r.err))
    missing = [n for n in needles if n not in r.err]
    check(name + ": the error names " + ", ".join(repr(n) for n in needles), not missing, repr(r.err))
    check(name + ": stdout empty", r.out == "", repr(r.out[:200]))
    if folder is not None:
        now = sorted(os.listdir(folder))
        check(name + ": no file or temporary left", now == sorted(before or []), repr(now))
    if untouched:
        check(name + ": the existing target is untouched", read_bytes(untouched[0]) == untouched[1])
    return r


def read_bytes(path):
    try:
        with open(path, "rb") as f:
            return f.read()
    except OSError:
        return None


def fresh_dir(name):
    d = os.path.join(TMP, name)
    os.makedirs(d)
    return d


# ---------------------------------------------------------------- SVG reading

class Svg(SvgPage):
    """A figure's page (svg_page.py) and the curves of its axes."""

    def curves(self):
        """The curves of each set of axes, as cli/plot.c draws them: after the
        grid (light grey) one run of polylines per curve, in the palette's
        order. PLplot splits a long polyline into pieces that share their end
        points; joined again. Returns a list per set of axes of (colour,
        points, continuous) and sets self.after_curves, the index of the first
        polyline after the last curve (the legend comes later)."""
        panels, lines, i = [], self.polylines, 0
        self.after_curves = 0
        while i < len(lines):
            if lines[i][0] != GRID_COLOUR:
                i += 1
                continue
            while i < len(lines) and lines[i][0] == GRID_COLOUR:
                i += 1
            panel = []
            while i < len(lines) and len(panel) < len(PALETTE) and lines[i][0] == PALETTE[len(panel)]:
                colour, pts, continuous = lines[i][0], list(lines[i][1]), True
                i += 1
                while i < len(lines) and lines[i][0] == colour:
                    continuous = continuous and lines[i][1][0] == pts[-1]
                    pts.extend(lines[i][1][1:])
                    i += 1
                panel.append((colour, pts, continuous))
                self.after_curves = i
            panels.append(panel)
        return panels


def tick_axes(svg, region=None):
    """The x and y tick labels of one set of axes: x labels share a row, y
    labels a column. Returns (xs, ys) as lists of (position, value) and the
    linear maps page -> data fitted through them."""
    nums = [n for n in svg.numbers() if region is None or region(n[0], n[1])]
    rows, cols = {}, {}
    for x, y, v in nums:
        rows.setdefault(round(y, 1), []).append((x, v))
        cols.setdefault(round(x, 1), []).append((y, v))
    xs = max(rows.values(), key=len)
    ys = max(cols.values(), key=len)
    return sorted(xs), sorted(ys)


def fit(pairs):
    (p0, v0), (p1, v1) = pairs[0], pairs[-1]
    k = (v1 - v0) / (p1 - p0)
    return lambda p: v0 + k * (p - p0)


def values(labels):
    return [v for _, v in labels]


# ---------------------------------------------------------------- PNG reading

def read_png(path):
    """(width, height, rows of (r, g, b)) of an 8-bit RGB or RGBA PNG."""
    data = read_bytes(path)
    if not data or data[:8] != b"\x89PNG\r\n\x1a\n":
        return None
    pos, idat, hdr = 8, b"", None
    while pos < len(data):
        n, = struct.unpack(">I", data[pos:pos + 4])
        typ, body = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + n]
        pos += 12 + n
        if typ == b"IHDR":
            hdr = struct.unpack(">IIBBBBB", body)
        elif typ == b"IDAT":
            idat += body
    w, h, depth, ctype, _, _, interlace = hdr
    if depth != 8 or ctype not in (2, 6) or interlace:
        return (w, h, None)
    bpp = 3 if ctype == 2 else 4
    raw = zlib.decompress(idat)
    stride = w * bpp
    rows, prev, p = [], bytearray(stride), 0
    for _ in range(h):
        f = raw[p]
        line = bytearray(raw[p + 1:p + 1 + stride])
        p += 1 + stride
        if f == 1:
            for i in range(bpp, stride):
                line[i] = (line[i] + line[i - bpp]) & 255
        elif f == 2:
            for i in range(stride):
                line[i] = (line[i] + prev[i]) & 255
        elif f == 3:
            for i in range(stride):
                a = line[i - bpp] if i >= bpp else 0
                line[i] = (line[i] + ((a + prev[i]) >> 1)) & 255
        elif f == 4:
            for i in range(stride):
                a = line[i - bpp] if i >= bpp else 0
                b = prev[i]
                c = prev[i - bpp] if i >= bpp else 0
                pa, pb, pc = abs(b - c), abs(a - c), abs(a + b - 2 * c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append([tuple(line[i:i + 3]) for i in range(0, stride, bpp)])
        prev = line
    return (w, h, rows)


# ---------------------------------------------------------------- tests

STUDY = None  # the study's output folder


def test_study():
    global STUDY
    work = fresh_dir("study")
    r = run_ok("study (no arguments)", [], cwd=work)
    STUDY = os.path.join(work, "stickslip-out")
    names = [f + "." + e for f in FIGURES + ["summary"] for e in ("svg", "png")]
    have = sorted(os.listdir(STUDY)) if os.path.isdir(STUDY) else []
    for n in names:
        check("study writes " + n, n in have, repr(have))
        check("study prints where " + n + " is", os.path.join("stickslip-out", n) in r.out, r.out[-900:])
    check("study leaves no temporary file", not [f for f in have if ".tmp-" in f], repr(have))
    check("study names the figures' section", "Figures" in r.out, r.out[-900:])
    r = run_ok("study --format pdf", ["-o", "pdf-out", "--duration", "2", "--format", "pdf"], cwd=work)
    for f in FIGURES + ["summary"]:
        pdf = read_bytes(os.path.join(work, "pdf-out", f + ".pdf")) or b""
        check("study --format pdf writes " + f + ".pdf", pdf.startswith(b"%PDF") and b"%%EOF" in pdf[-32:])
    expect_error("study --format gif", ["--format", "gif", "-o", "gif-out"], 2, ["--format"], cwd=work)


def expect_curves(name, svg, n_panels=1):
    panels = svg.curves()
    check(name + ": %d set(s) of axes" % n_panels, len(panels) == n_panels, len(panels))
    for k, panel in enumerate(panels):
        got = [c for c, _, _ in panel]
        check("%s, axes %d: one curve per case in the paper's colours %r" % (name, k + 1, PAPER_COLOURS),
              got == PAPER_COLOURS, got)
        check("%s, axes %d: every curve one continuous polyline" % (name, k + 1), all(ok for _, _, ok in panel))


def expect_legend(name, svg):
    texts = svg.text_list()
    want = PAPER_LABELS
    at = [texts.index(t) if t in texts else -1 for t in want]
    check(name + ": legend entries " + ", ".join(want), -1 not in at and at == sorted(at), repr(texts[-8:]))
    svg.curves()
    # the legend starts with its bounding box: a closed black polyline after the curves
    after = svg.polylines[svg.after_curves:]
    boxes = [i for i, (c, p) in enumerate(after) if c == "#000000" and len(p) == 5 and p[0] == p[-1]]
    legend = after[boxes[0] + 1:] if boxes else []
    if check(name + ": the legend has a box", bool(boxes)):
        box = after[boxes[0]][1]
        page_w, page_h = float(svg.width.replace("pt", "")), float(svg.height.replace("pt", ""))
        check(name + ": the legend lies within the page",
              all(0 < x < page_w and 0 < y < page_h for x, y in box), repr(box))
        curve_pts = [p for panel in svg.curves() for _, pts, _ in panel for p in pts]
        inside = [p for p in curve_pts if box[0][0] <= p[0] <= box[2][0] and min(box[0][1], box[1][1]) <= p[1] <=
                  max(box[0][1], box[1][1])]
        check(name + ": the legend covers no curve", not inside, repr(inside[:3]))
    for colour in PAPER_COLOURS:
        samples = [p for c, p in legend if c == colour and len(p) == 2 and p[0][1] == p[1][1]]
        check(name + ": one legend line in " + colour, len(samples) == 1, len(samples))


def curve_data(svg, colour):
    """The curve of a colour in data units, through the tick labels."""
    xs, ys = tick_axes(svg)
    fx, fy = fit(xs), fit(ys)
    for c, pts, _ in svg.curves()[0]:
        if c == colour:
            return [(fx(x), fy(y)) for x, y in pts]
    return []


def test_svg_golden():
    ticks = {  # (x tick labels, y tick labels) of the paper's default
        "fig2-displacement": ([0, 5, 10, 15, 20], [-30, -25, -20, -15, -10]),
        "fig3-torque": ([0, 5, 10, 15, 20], [2000, 4000, 6000, 8000, 10000]),
        "fig4-friction": ([0, 5, 10, 15, 20], [4000, 6000, 8000, 10000]),
        "fig5-velocity": ([0, 5, 10, 15, 20], [-10, 0, 10, 20]),
        "fig6-phase": ([-30, -25, -20, -15, -10], [-10, 0, 10, 20]),
    }
    svgs = {}
    for f in FIGURES:
        svg = Svg(os.path.join(STUDY, f + ".svg"))
        svgs[f] = svg
        if not check(f + ".svg parses as XML", svg.ok, getattr(svg, "error", "")):
            continue
        check(f + ".svg: 1000 x 700", (svg.width, svg.height) == ("1000pt", "700pt"), (svg.width, svg.height))
        expect_curves(f + ".svg", svg)
        expect_legend(f + ".svg", svg)
        xs, ys = tick_axes(svg)
        check(f + ".svg: x tick labels %r" % (ticks[f][0],), values(xs) == ticks[f][0], values(xs))
        check(f + ".svg: y tick labels %r" % (ticks[f][1],), values(ys) == ticks[f][1], values(ys))
        texts = svg.text_list()
        check(f + ".svg: the title names the case set",
              any(t.startswith("Paper's case, Tang et al. (2015) Sect. 3.1") for t in texts), repr(texts))
    if not all(s.ok for s in svgs.values()):
        return
    # Fig. 2: relative angle (MODEL.md, README: -30.676 .. -7.311; cases 4-5 settle at -17.165)
    blue = curve_data(svgs["fig2-displacement"], PAPER_COLOURS[0])
    lo, hi = min(y for _, y in blue), max(y for _, y in blue)
    check("Fig. 2: mu_S = 0.85 runs between -30.68 and -7.31 rad", abs(lo + 30.676) < 0.1 and abs(hi + 7.311) < 0.1,
          (lo, hi))
    check("Fig. 2: the curve spans t = 0 .. 20 s", abs(blue[0][0]) < 0.05 and abs(blue[-1][0] - 20) < 0.05,
          (blue[0], blue[-1]))
    for k in (3, 4):
        c = curve_data(svgs["fig2-displacement"], PAPER_COLOURS[k])
        tail = [y for t, y in c if t > 15]
        check("Fig. 2: %s settles at -17.16 rad" % PAPER_LABELS[k],
              tail and max(tail) - min(tail) < 1.5 and abs(sum(tail) / len(tail) + 17.16) < 0.3, (min(tail), max(tail)))
    # Fig. 3: driving torque range of case 1 (README: 2453.5 .. 10294 N m)
    c = curve_data(svgs["fig3-torque"], PAPER_COLOURS[0])
    lo, hi = min(y for _, y in c), max(y for _, y in c)
    check("Fig. 3: mu_S = 0.85 drive torque 2453.5 .. 10294 N m", abs(lo - 2453.5) < 25 and abs(hi - 10294) < 25,
          (lo, hi))
    # Fig. 4: friction torque: T_S = 9792, T_K = 5760, vertical jumps at events
    c = curve_data(svgs["fig4-friction"], PAPER_COLOURS[0])
    hi = max(y for _, y in c)
    check("Fig. 4: mu_S = 0.85 peaks at T_S = 9792 N m", abs(hi - 9792) < 25, hi)
    jumps = [(a, b) for a, b in zip(c, c[1:]) if abs(a[0] - b[0]) < 1e-3 and abs(a[1] - b[1]) > 1000]
    check("Fig. 4: mu_S = 0.85 jumps vertically at its 8 events (4 breakaways, 4 stops)", len(jumps) == 8,
          len(jumps))
    red = curve_data(svgs["fig4-friction"], PAPER_COLOURS[4])
    check("Fig. 4: mu_S = 0.65 slides at T_K = 5760 N m throughout", all(abs(y - 5760) < 25 for _, y in red),
          (min(y for _, y in red), max(y for _, y in red)))
    # Fig. 5: relative speed: -phi while stuck, peak 29.59 - phi
    c = curve_data(svgs["fig5-velocity"], PAPER_COLOURS[0])
    lo, hi = min(y for _, y in c), max(y for _, y in c)
    check("Fig. 5: mu_S = 0.85 between -phi and 29.59 - phi rad/s",
          abs(lo + PHI) < 0.05 and abs(hi - (29.59 - PHI)) < 0.06, (lo, hi))
    # Fig. 6: stick line at -phi across the axes
    svg = svgs["fig6-phase"]
    xs, ys = tick_axes(svg)
    fy = fit(ys)
    dashes = [p for c, p in svg.polylines if c == STICK_COLOUR]
    box_right = max(x for _, pts, _ in svg.curves()[0] for x, _ in pts)
    in_axes = [p for p in dashes if p[0][0] <= box_right + 40]
    levels = {round(fy(p[0][1]), 2) for p in in_axes}
    check("Fig. 6: the stick line is drawn (dashed) at -phi = -10.47 rad/s",
          len(in_axes) > 20 and len(levels) == 1 and abs(levels.pop() + PHI) < 0.05, (len(in_axes), levels))
    check("Fig. 6: the stick line named " + STICK_TEXT, STICK_TEXT in svg.text_list(), repr(svg.text_list()))
    c = curve_data(svg, PAPER_COLOURS[0])
    on_line = [p for p in c if abs(p[1] + PHI) < 0.02]
    check("Fig. 6: mu_S = 0.85 sticks on the line from -29.18 to -9.98 rad",
          on_line and abs(min(x for x, _ in on_line) + 29.18) < 0.1 and abs(max(x for x, _ in on_line) + 9.98) < 0.1,
          on_line[:1] + on_line[-1:])


def test_summary():
    svg = Svg(os.path.join(STUDY, "summary.svg"))
    if not check("summary.svg parses as XML", svg.ok, getattr(svg, "error", "")):
        return
    check("summary.svg: 1500 x 960", (svg.width, svg.height) == ("1500pt", "960pt"), (svg.width, svg.height))
    expect_curves("summary.svg", svg, 5)
    expect_legend("summary.svg", svg)
    check("summary.svg: the stick line named", STICK_TEXT in svg.text_list(), repr(svg.text_list()))
    texts = svg.text_list()
    for n in range(2, 7):
        check("summary.svg: panel Fig. %d" % n, any(t.startswith("Fig. %d " % n) for t in texts), repr(texts))


def test_reproducible():
    d = fresh_dir("repro")
    for fmt in ("svg", "png"):
        for what, f in zip(WHAT + ["all"], FIGURES + ["summary"]):
            a, b = os.path.join(d, "a-" + f + "." + fmt), os.path.join(d, "b-" + f + "." + fmt)
            run_ok("plot --what %s -o %s" % (what, os.path.basename(a)), ["plot", "--what", what, "-o", a])
            run_ok("plot --what %s again" % what, ["plot", "--what", what, "-o", b])
            ba = read_bytes(a)
            check("%s.%s: two renders are byte-identical" % (f, fmt), ba and ba == read_bytes(b))
            check("%s.%s: the study's figure equals plot's" % (f, fmt),
                  ba == read_bytes(os.path.join(STUDY, f + "." + fmt)))


def test_png():
    for f, size in [(f, (1000, 700)) for f in FIGURES] + [("summary", (1500, 960))]:
        png = read_png(os.path.join(STUDY, f + ".png"))
        if not check(f + ".png decodes", png is not None and png[2] is not None, repr(png and png[:2])):
            continue
        w, h, rows = png
        check(f + ".png: %d x %d" % size, (w, h) == size, (w, h))
        # white page: the corners and most pixels
        white = sum(1 for r in rows for p in r if p == (255, 255, 255))
        check(f + ".png: white background", rows[0][0] == rows[-1][-1] == (255, 255, 255) and white > 0.6 * w * h,
              white / (w * h))
        if f == "summary":
            area = [(x, y) for y in range(int(0.10 * h), int(0.90 * h), 2) for x in range(int(0.06 * w), int(0.65 * w), 2)]
        else:
            area = [(x, y) for y in range(int(0.15 * h), int(0.85 * h)) for x in range(int(0.12 * w), int(0.76 * w))]
        inked = sum(1 for x, y in area if rows[y][x] != (255, 255, 255))
        check(f + ".png: curves drawn inside the axes", inked > 0.01 * len(area), inked / len(area))
        for rgb, label in zip(PAPER_RGB, PAPER_LABELS):
            if f == "fig4-friction" and label == PAPER_LABELS[3]:
                continue  # the paper's Fig. 4 too: "the black line coincides with the red one"
            n = sum(1 for x, y in area if sum(abs(a - b) for a, b in zip(rows[y][x], rgb)) < 40)
            check("%s.png: the colour of %s %r is drawn" % (f, label, rgb), n > 150, n)


def simulate(folder, case):
    path = os.path.join(folder, "case%d.csv" % case)
    run_ok("simulate --case %d" % case, ["simulate", "--case", str(case), "-o", path])
    return path


def test_csv_input():
    d = fresh_dir("csv")
    files = [simulate(d, k) for k in range(1, 6)]
    a, b = os.path.join(d, "from-csv.svg"), os.path.join(d, "from-config.svg")
    for what in WHAT:
        run_ok("plot 5 CSVs --what " + what, ["plot", "--what", what, "--title", "T", "-o", a] + files)
        run_ok("plot --what " + what, ["plot", "--what", what, "--title", "T", "-o", b])
        sa, sb = Svg(a), Svg(b)
        check("plot --what %s: the CSVs' curves equal the simulated ones" % what,
              sa.ok and sb.ok and sa.curves() == sb.curves() and len(sa.curves()[0]) == 5)
        if what == "displacement":
            texts = sa.text_list()
            check("plot from CSV: legend = the file names", ["case%d" % k for k in range(1, 6)] ==
                  [t for t in texts if t.startswith("case")], repr(texts))
            check("plot --title T: the case-set line", "T" in texts, repr(texts))
    out = os.path.join(d, "two.svg")
    run_ok("plot two CSVs", ["plot", files[0], files[3], "--what", "velocity", "-o", out])
    svg = Svg(out)
    check("two CSVs: two curves, in the first two colours",
          svg.ok and [c for c, _, _ in svg.curves()[0]] == PAPER_COLOURS[:2])
    check("two CSVs: the title names the files", svg.ok and any(files[0] in t for t in svg.text_list()))
    # formats by extension and by --format, and the default name
    for name, magic in (("x.png", b"\x89PNG"), ("x.pdf", b"%PDF"), ("x.svg", b"<?xml")):
        run_ok("plot -o " + name, ["plot", files[0], "-o", os.path.join(d, name)])
        check("plot -o %s writes %r" % (name, magic), (read_bytes(os.path.join(d, name)) or b"").startswith(magic))
    run_ok("plot --format png -o y.img", ["plot", "--format", "png", "-o", os.path.join(d, "y.img")])
    check("--format png wins over the extension", (read_bytes(os.path.join(d, "y.img")) or b"").startswith(b"\x89PNG"))
    r = run(["plot", "--what", "phase", "-o", "-"])
    check("plot -o -: the SVG on standard output", r.rc == 0 and r.err == "" and r.out.startswith("<?xml")
          and r.out.rstrip().endswith("</svg>"), repr(r))
    cwd = fresh_dir("default-name")
    run_ok("plot --what phase (no -o)", ["plot", "--what", "phase"], cwd=cwd)
    run_ok("plot (no -o)", ["plot", "--format", "png"], cwd=cwd)
    check("the default file names: fig6-phase.svg, summary.png",
          sorted(os.listdir(cwd)) == ["fig6-phase.svg", "summary.png"], os.listdir(cwd))


def write(path, text):
    with open(path, "wb") as f:
        f.write(text if isinstance(text, bytes) else text.encode())
    return path


def test_errors():
    d = fresh_dir("errors")
    good = simulate(d, 1)
    with open(good) as f:
        lines = f.read().split("\n")
    row = lines[1]
    target = write(os.path.join(d, "existing.svg"), "keep me\n")
    keep = (target, b"keep me\n")
    before = sorted(os.listdir(d))

    def err(name, args, status, needles=()):
        expect_error(name, args, status, needles, folder=d, before=before, untouched=keep)

    err("--what bogus", ["plot", "--what", "bogus", "-o", target], 2, ["--what", "bogus"])
    err("--what without a value", ["plot", "-o", target, "--what"], 2, ["--what"])
    err("--format gif", ["plot", "--format", "gif", "-o", target], 2, ["--format", "gif"])
    err("an unknown option", ["plot", "--colour", "-o", target], 2, ["--colour"])
    err("--json", ["plot", "--json", "-o", target], 2, ["--json"])
    err("CSV files and -s together", ["plot", good, "-s", "drive.rpm=60", "-o", target], 2, ["not both"])
    err("CSV files and --dt", ["plot", good, "--dt", "0.01", "-o", target], 2, ["--dt"])
    err("a bad -s", ["plot", "-s", "drive.rpm=-1", "-o", target], 2, ["drive.rpm"])
    missing = os.path.join(d, "missing.csv")
    err("a missing CSV", ["plot", missing, "-o", target], 1, [missing])
    err("a folder as CSV", ["plot", d, "-o", target], 1, [d])
    bad = {
        "bad-header.csv": ("t_s,x\n" + row + "\n", 1),
        "empty.csv": ("", 1),
        "header-only.csv": (HEADER + "\n", 2),
        "few-fields.csv": (HEADER + "\n" + row + "\n0.5,1,2,3\n", 3),
        "many-fields.csv": (HEADER + "\n" + row + ",1\n", 2),
        "not-number.csv": (HEADER + "\n" + row + "\n" + "0.5,1,2,abc,4,5,slip\n", 3),
        "infinite.csv": (HEADER + "\n" + "0.5,inf,2,3,4,5,slip\n", 2),
        "empty-field.csv": (HEADER + "\n" + "0.5,,2,3,4,5,slip\n", 2),
        "bad-phase.csv": (HEADER + "\n" + row + "\n" + "0.5,1,2,3,4,5,stuck\n", 3),
        "backwards.csv": (HEADER + "\n" + "1,1,2,3,4,5,slip\n0.5,1,2,3,4,5,slip\n", 3),
        "blank-line.csv": (HEADER + "\n" + row + "\n\n" + row + "\n", 3),
        "nul.csv": (HEADER + "\n" + row[:5] + "\0" + row[5:] + "\n", 2),
        "long-line.csv": (HEADER + "\n" + "1" * 5000 + "\n", 2),
    }
    for name, (text, line) in bad.items():
        path = write(os.path.join(d, name), text)
        before_bad = sorted(os.listdir(d))
        expect_error("malformed CSV " + name, ["plot", good, path, "-o", target], 2, ["%s:%d:" % (path, line)],
                     folder=d, before=before_bad, untouched=keep)
        os.unlink(path)
    # unwritable outputs
    under_file = os.path.join(good, "x.svg")
    err("-o under a regular file", ["plot", "-o", under_file], 1, [under_file])
    err("-o a missing folder", ["plot", "-o", os.path.join(d, "no", "x.svg")], 1, ["x.svg"])
    err("-o a folder", ["plot", "-o", d], 1, [d])
    err("study -o under a regular file", ["-o", under_file], 1, [under_file])
    if os.path.exists("/dev/full"):
        err("-o /dev/full (a device that is always full)", ["plot", "--format", "png", "-o", "/dev/full"], 1,
            ["/dev/full"])
    # a missing driver: PLplot's drivers folder without the cairo ones
    drivers = glob.glob("/usr/lib/*/plplot*/drivers") + glob.glob("/usr/lib/plplot*/drivers")
    if check("PLplot's drivers folder found", bool(drivers), "looked in /usr/lib/*/plplot*/drivers"):
        only_svg = fresh_dir("only-svg")
        for f in glob.glob(os.path.join(drivers[0], "svg.*")):
            shutil.copy(f, only_svg)
        env = {"PLPLOT_DRV_DIR": only_svg}
        expect_error("no pngcairo driver", ["plot", "-o", os.path.join(d, "x.png")], 1, ["pngcairo"],
                     folder=d, before=before, env=env)
        expect_error("no pdfcairo driver", ["plot", "-o", os.path.join(d, "x.pdf")], 1, ["pdfcairo"],
                     folder=d, before=before, env=env)
        expect_error("no drivers at all", ["plot", "-o", target], 1, ["'svg'"], folder=d, before=before,
                     untouched=keep, env={"PLPLOT_DRV_DIR": os.path.join(d, "none")})
        run_ok("the svg driver alone draws SVG", ["plot", "-o", os.path.join(only_svg, "ok.svg")], env=env)


def stick_lines(svg):
    return [p for c, p in svg.polylines if c == STICK_COLOUR]


def test_lumped():
    d = fresh_dir("lumped")
    svgs = {}
    # from the config: every figure, one curve per friction case
    for what, f in zip(WHAT + ["all"], FIGURES + ["summary"]):
        out = os.path.join(d, f + ".svg")
        run_ok("plot --model lumped --what " + what, ["plot"] + LUMPED + LUMPED_RUN + ["--what", what, "-o", out])
        svg = svgs[f] = Svg(out)
        if not check("lumped " + f + ".svg parses as XML", svg.ok, getattr(svg, "error", "")):
            continue
        expect_curves("lumped " + f + ".svg", svg, 5 if what == "all" else 1)
        texts = svg.text_list()
        check("lumped %s.svg: the title names the chain" % f,
              any("lumped string, 11 nodes, speed drive 100 rpm" in t for t in texts), repr(texts))
        check("lumped %s.svg: the captions name neither the paper's figures nor its symbols" % f,
              not any("Tang" in t or t.startswith("Fig. ") or "Br" in t for t in texts), repr(texts))
        if what in ("displacement", "velocity", "phase", "all"):
            check("lumped %s.svg: the bit relative to the top drive" % f,
                  any("relative to the top drive" in t for t in texts), repr(texts))
        if what in ("phase", "all"):
            check("lumped %s.svg: a speed drive has the stick line" % f,
                  STRING_STICK_TEXT in texts and stick_lines(svg))
    if all(svgs[f].ok for f in FIGURES):
        # from rest: no twist, the bit still while the drive turns at phi
        c = curve_data(svgs["fig2-displacement"], PAPER_COLOURS[0])
        check("lumped Fig. 2: starts untwisted at 0 rad and winds up", abs(c[0][1]) < 0.05 and
              min(y for _, y in c) < -25, (c[0], min(y for _, y in c)))
        c = curve_data(svgs["fig5-velocity"], PAPER_COLOURS[0])
        check("lumped Fig. 5: starts at -phi (the bit at rest)", abs(c[0][0]) < 0.02 and abs(c[0][1] + PHI) < 0.05,
              c[0])
        c = curve_data(svgs["fig4-friction"], PAPER_COLOURS[0])
        hi, tail = max(y for _, y in c), [y for t, y in c if t > 3.0]
        check("lumped Fig. 4: the friction as the pendulum's, peak T_S = 9792 N m, then T_K = 5760 N m",
              abs(hi - 9792) < 25 and tail and all(abs(y - 5760) < 25 for y in tail), (hi, tail[:1]))
        c = curve_data(svgs["fig3-torque"], PAPER_COLOURS[0])
        check("lumped Fig. 3: the torque on the bit reaches T_S at breakaway", abs(max(y for _, y in c) - 9792) < 25,
              max(y for _, y in c))
    # from CSVs written by simulate --model lumped: the same curves
    files = []
    for k in range(1, 6):
        path = os.path.join(d, "lumped%d.csv" % k)
        run_ok("simulate --model lumped --case %d" % k,
               ["simulate"] + LUMPED + LUMPED_RUN + ["--case", str(k), "-o", path])
        files.append(path)
    with open(files[0]) as f:
        check("simulate --model lumped: the lumped header", f.readline().rstrip("\n") == LUMPED_HEADER)
    a, b = os.path.join(d, "from-csv.svg"), os.path.join(d, "from-config.svg")
    for what in WHAT + ["all"]:
        run_ok("plot 5 lumped CSVs --what " + what, ["plot", "--what", what, "--title", "T", "-o", a] + files)
        run_ok("plot --model lumped --what " + what,
               ["plot"] + LUMPED + LUMPED_RUN + ["--what", what, "--title", "T", "-o", b])
        sa, sb = Svg(a), Svg(b)
        check("lumped --what %s: the CSVs' curves and stick line equal the simulated ones" % what,
              sa.ok and sb.ok and sa.curves() == sb.curves() and len(sa.curves()[0]) == 5 and
              stick_lines(sa) == stick_lines(sb))
    # a file written before the set point had a column (LUMPED_HEADER_V1) draws the same curves
    v1 = os.path.join(d, "lumped1-v1.csv")
    with open(files[0]) as f, open(v1, "w") as g:
        for line in f:
            cells = line.rstrip("\n").split(",")
            g.write(",".join(cells[:6] + cells[7:]) + "\n")
    run_ok("plot a CSV without the set point", ["plot", "--what", "rig", "--title", "T", "-o", a, v1])
    run_ok("plot the same CSV with it", ["plot", "--what", "rig", "--title", "T", "-o", b, files[0]])
    sa, sb = Svg(a), Svg(b)
    check("the older lumped columns: the same curves", sa.ok and sb.ok and sa.curves() == sb.curves())
    # a torque drive (Navarro-Lopez & Cortes): no stick line, either route
    nlc_csv = os.path.join(d, "nlc.csv")
    run_ok("simulate -c navarro-lopez-cortes.ini", ["simulate", "-c", NLC, "--duration", "10", "-o", nlc_csv])
    run_ok("plot -c navarro-lopez-cortes.ini --what phase",
           ["plot", "-c", NLC, "--duration", "10", "--what", "phase", "--title", "T", "-o", b])
    run_ok("plot nlc.csv --what phase", ["plot", nlc_csv, "--what", "phase", "--title", "T", "-o", a])
    sa, sb = Svg(a), Svg(b)
    if check("navarro-lopez-cortes phase figures parse", sa.ok and sb.ok):
        check("navarro-lopez-cortes: one curve, equal from the config and from CSV",
              [c for c, _, _ in sb.curves()[0]] == PAPER_COLOURS[:1] and sa.curves() == sb.curves())
        check("navarro-lopez-cortes: a torque drive has no stick line",
              not stick_lines(sa) and not stick_lines(sb) and
              not {STICK_TEXT, STRING_STICK_TEXT} & set(sa.text_list() + sb.text_list()))
    # overlaid with a pendulum CSV
    pend = simulate(d, 1)
    run_ok("plot a pendulum and a lumped CSV", ["plot", pend, files[0], "--what", "velocity", "-o", a])
    # malformed lumped CSVs: exit 2, one line naming file:line
    with open(files[0]) as f:
        row = f.read().split("\n")[1]
    target = write(os.path.join(d, "existing.svg"), "keep me\n")
    keep = (target, b"keep me\n")
    bad = {
        "few-fields.csv": (LUMPED_HEADER + "\n" + row + "\n0.5,1,2,3,4,5,6,slip\n", 3, "expected 11"),
        "many-fields.csv": (LUMPED_HEADER + "\n" + row + ",1\n", 2, "more than 11"),
        "pendulum-row.csv": (LUMPED_HEADER + "\n" + "0.5,1,2,3,4,5,slip\n", 2, "expected 11"),
        "infinite.csv": (LUMPED_HEADER + "\n" + row + "\n" + "0.5,0,0,1,-1,10,10,1,1,inf,stick\n", 3, "twist_rad"),
        "nan.csv": (LUMPED_HEADER + "\n" + "0.5,0,0,1,-1,nan,10,1,1,0,stick\n", 2, "drive_speed_rad_s"),
        "nan-set-point.csv": (LUMPED_HEADER + "\n" + "0.5,0,0,1,-1,10,nan,1,1,0,stick\n", 2, "set_point_rad_s"),
        "not-number.csv": (LUMPED_HEADER + "\n" + "0.5,0,x,1,-1,10,10,1,1,0,stick\n", 2, "bit_speed_rad_s"),
        "bad-phase.csv": (LUMPED_HEADER + "\n" + "0.5,0,0,1,-1,10,10,1,1,0,stuck\n", 2, "phase"),
        "backwards.csv": (LUMPED_HEADER + "\n" + "1,0,0,1,-1,10,10,1,1,0,stick\n0.5,0,0,1,-1,10,10,1,1,0,stick\n",
                          3, "backwards"),
        "header-only.csv": (LUMPED_HEADER + "\n", 2, "no data rows"),
        "bad-header.csv": (LUMPED_HEADER.replace("twist_rad", "twist") + "\n" + row + "\n", 1, LUMPED_HEADER),
        "v1-many-fields.csv": (LUMPED_HEADER_V1 + "\n" + "0.5,0,0,1,-1,10,1,1,0,0,stick\n", 2, "more than 10"),
    }
    for name, (text, line, needle) in bad.items():
        path = write(os.path.join(d, name), text)
        before = sorted(os.listdir(d))
        expect_error("malformed lumped CSV " + name, ["plot", files[0], path, "-o", target], 2,
                     ["%s:%d:" % (path, line), needle], folder=d, before=before, untouched=keep)
        os.unlink(path)


# A deviated well off bottom with a PI drive (issue 11): stuck below the
# build-up for the first seconds, then turning; 1254 nodes on a 10 ms grid.
WELL_INI = """[string]
model = distributed
cell_length = 2
[section.1]
length = 2270
od = 0.1397
id = 0.1214
[section.2]
length = 230
od = 0.2032
id = 0.0714
[mud]
density = 1200
[contact]
mu_s = 0.4
mu_k = 0.25
[survey.1]
md = 0
inc = 0
[survey.2]
md = 1500
inc = 0
[survey.3]
md = 2100
inc = 60
[survey.4]
md = 2500
inc = 60
[bit]
on_bottom = false
[drive]
mode = pi
rpm = 30
inertia = 2900
"""
WELL_RUN = ["--duration", "12", "--dt", "0.01"]
PROFILE_TIMES = [2.0, 5.0, 8.0]


def svg_fills(path):
    """(fill colour, points) of every filled polyline of a PLplot SVG."""
    out = []
    try:
        root = ET.parse(path).getroot()
    except (OSError, ET.ParseError):
        return out
    for e in root.iter():
        if e.tag.replace(SVG_NS, "") == "polyline" and e.get("fill", "none") != "none":
            pts = [tuple(float(v) for v in p.split(",")) for p in e.get("points").split()]
            out.append((e.get("fill").upper(), pts))
    return out


def stuck_runs(profile_csv):
    """Per time of a simulate --profile CSV: the runs of consecutive stuck nodes."""
    runs, last = {}, {}
    with open(profile_csv) as f:
        next(f)
        for line in f:
            t, _, _, _, stuck = line.rstrip("\n").split(",")
            t = float(t)
            if stuck == "1" and last.get(t) != "1":
                runs[t] = runs.get(t, 0) + 1
            runs.setdefault(t, 0)
            last[t] = stuck
    return runs


def test_distributed():
    d = fresh_dir("distributed")
    ini = write(os.path.join(d, "well.ini"), WELL_INI)
    cfg = ["-c", ini]
    # the time series: from the config and from simulate's CSV, as the lumped string's
    csv = os.path.join(d, "well.csv")
    run_ok("simulate a distributed string", ["simulate"] + cfg + WELL_RUN + ["-o", csv])
    with open(csv) as f:
        check("simulate --model distributed: the lumped header", f.readline().rstrip("\n") == LUMPED_HEADER)
    a, b = os.path.join(d, "from-csv.svg"), os.path.join(d, "from-config.svg")
    for what in WHAT + ["all"]:
        run_ok("plot -c well.ini --what " + what, ["plot"] + cfg + WELL_RUN + ["--what", what, "-o", b])
        sb = Svg(b)
        if not check("distributed --what %s: parses as XML" % what, sb.ok, getattr(sb, "error", "")):
            continue
        panels = sb.curves()
        check("distributed --what %s: %d set(s) of axes, one curve each" % (what, 5 if what == "all" else 1),
              len(panels) == (5 if what == "all" else 1) and all(len(p) == 1 for p in panels), len(panels))
        texts = sb.text_list()
        check("distributed --what %s: the title names the string and the PI drive" % what,
              any("distributed string, " in t and "nodes (2500 m), PI drive, set point 30 rpm, bit off bottom" in t
                  for t in texts) and (what in ("torque", "friction") or
                                       any("relative to the top drive" in t for t in texts)), repr(texts))
        check("distributed --what %s: a PI drive has no stick line" % what, not stick_lines(sb))
        run_ok("plot well.csv --what " + what, ["plot", csv, "--what", what, "--title", "T", "-o", a])
        run_ok("plot -c well.ini --title T --what " + what,
               ["plot"] + cfg + WELL_RUN + ["--what", what, "--title", "T", "-o", b])
        sa, sb = Svg(a), Svg(b)
        check("distributed --what %s: the CSV's curves equal the simulated ones" % what,
              sa.ok and sb.ok and sa.curves() == sb.curves())
    c = curve_data(Svg(os.path.join(d, "from-config.svg")), PAPER_COLOURS[0]) if Svg(b).ok else []
    run_ok("plot -c well.ini --what velocity", ["plot"] + cfg + WELL_RUN + ["--what", "velocity", "-o", b])
    c = curve_data(Svg(b), PAPER_COLOURS[0])
    check("distributed Fig. 5: from rest, bit and drive still at t = 0", c and abs(c[0][0]) < 0.05 and
          abs(c[0][1]) < 0.05, c[:1])

    # depth profiles, against simulate --profile's stuck runs
    prof = os.path.join(d, "profile.svg")
    at = ",".join("%g" % t for t in PROFILE_TIMES)
    run_ok("plot --what profile --at " + at, ["plot"] + cfg + WELL_RUN + ["--what", "profile", "--at", at, "-o", prof])
    svg = Svg(prof)
    if check("profile.svg parses as XML", svg.ok, getattr(svg, "error", "")):
        check("profile.svg: 1200 x 800", (svg.width, svg.height) == ("1200pt", "800pt"), (svg.width, svg.height))
        texts = svg.text_list()
        for t in PROFILE_TIMES:
            check("profile.svg: legend entry t = %g s" % t, "t = %g s" % t in texts, repr(texts))
        for label in ("torque in the pipe above the node [N m]", "speed [rad/s]", "measured depth md [m]", "stuck",
                      "Depth profiles of the distributed string"):
            check("profile.svg: the text " + repr(label), label in texts, repr(texts))
        colours = {c for c, _ in svg.polylines}
        check("profile.svg: one colour per time", all(PALETTE[k] in colours for k in range(len(PROFILE_TIMES))),
              sorted(colours))
        # md downwards: the y tick label 0 above 2500 in the torque panel (PLplot's page y runs upwards)
        left = [(y, v) for x, y, v in svg.numbers() if x < 100]
        top = [y for y, v in left if v == 0]
        bottom = [y for y, v in left if v == 2500]
        check("profile.svg: md increases downwards (0 above 2500)", top and bottom and top[0] > bottom[0], left)
        pcsv = os.path.join(d, "profile.csv")
        run_ok("simulate --profile " + at,
               ["simulate"] + cfg + WELL_RUN + ["--profile", at, "--profile-output", pcsv, "-o", os.devnull])
        runs = stuck_runs(pcsv)
        black = [p for colour, p in svg_fills(prof) if colour == "#000000"]
        want = sum(runs.values())
        check("profile.svg: one black bar in the strip per stuck run of simulate --profile (%r)" % runs,
              want > 0 and len(black) == want, (len(black), want))
    # the time x depth picture
    dtp = os.path.join(d, "depth-time.svg")
    run_ok("plot --what depth-time", ["plot"] + cfg + WELL_RUN + ["--what", "depth-time", "-o", dtp])
    svg = Svg(dtp)
    if check("depth-time.svg parses as XML", svg.ok, getattr(svg, "error", "")):
        texts = svg.text_list()
        for label in ("time t [s]", "measured depth md [m]", "speed [rad/s]",
                      "Speed of the distributed string over time and depth"):
            check("depth-time.svg: the text " + repr(label), label in texts, repr(texts))
        info = [t for t in texts if t.startswith("black: stuck; ")]
        check("depth-time.svg: says what is black and how it was sampled", len(info) == 1, repr(texts))
        if info:
            words = info[0].replace("(", " ").split()
            rows, nodes, cols = int(words[2]), int(words[4]), int(words[-2])
            check("depth-time.svg: at most 1000 x 500 cells (%d x %d of %d nodes)" % (cols, rows, nodes),
                  0 < cols <= 1000 and 0 < rows <= 500 and rows <= nodes)
        fills = svg_fills(dtp)
        black = [p for colour, p in fills if colour == "#000000"]
        check("depth-time.svg: stuck cells in black", len(black) > 10, len(black))
        levels = {colour for colour, _ in fills} - {"#000000", "#FFFFFF"}
        check("depth-time.svg: the speed in at most 48 colours, none black", 5 < len(levels) <= 48 + 2, len(levels))
        # stuck at the bottom at the start, turning everywhere at the end (t = 12 s)
        xs, ys = tick_axes(svg)
        fx, fy = fit(xs), fit(ys)
        early = [p for p in black if fx(min(x for x, _ in p)) < 1.0 and max(fy(y) for _, y in p) > 2000]
        late = [p for p in black if fx(min(x for x, _ in p)) > 10.0]
        check("depth-time.svg: stuck near the bit in the first second, nowhere after 10 s", early and not late,
              (len(early), len(late)))
        check("depth-time.svg: md increases downwards", fy(100) > fy(500), (fy(100), fy(500)))
    # reproducible bytes, SVG and PNG
    for what, extra in (("profile", ["--at", at]), ("depth-time", [])):
        for ext in ("svg", "png"):
            outs = [os.path.join(d, "%s-%d.%s" % (what, k, ext)) for k in (1, 2)]
            for o in outs:
                run_ok("plot --what %s -o .%s" % (what, ext), ["plot"] + cfg + WELL_RUN + ["--what", what] + extra +
                       ["-o", o])
            a1, a2 = read_bytes(outs[0]), read_bytes(outs[1])
            check("plot --what %s .%s: two runs give the same bytes" % (what, ext), a1 and a1 == a2)
    png = read_png(os.path.join(d, "depth-time-1.png"))
    check("depth-time.png: 1100 x 720", png and png[:2] == (1100, 720), png and png[:2])
    cwd = fresh_dir("distributed-default-name")
    run_ok("plot --what depth-time (no -o)", ["plot"] + cfg + ["--duration", "2", "--dt", "0.01", "--what",
                                                              "depth-time"], cwd=cwd)
    run_ok("plot --what profile (no -o)", ["plot"] + cfg + ["--duration", "2", "--dt", "0.01", "--what", "profile",
                                                           "--at", "1", "--format", "png"], cwd=cwd)
    check("the default file names: depth-time.svg, profile.png",
          sorted(os.listdir(cwd)) == ["depth-time.svg", "profile.png"], os.listdir(cwd))

    # bad options: exit 2, one line, nothing written, an existing target untouched
    e = fresh_dir("distributed-errors")
    target = write(os.path.join(e, "existing.svg"), "keep me\n")
    keep = (target, b"keep me\n")
    before = sorted(os.listdir(e))

    def err(name, args, status, needles=()):
        expect_error(name, ["plot"] + args + ["-o", target], status, needles, folder=e, before=before, untouched=keep)

    prof = cfg + WELL_RUN + ["--what", "profile"]
    err("--what profile without --at", prof, 2, ["--what profile", "--at"])
    err("--at with --what velocity", cfg + ["--what", "velocity", "--at", "1"], 2, ["--at"])
    err("--at with the default figure", cfg + ["--at", "1"], 2, ["--at"])
    for bad, needle in (("2,1", "increase"), ("1,,2", "--at"), ("-1", ">= 0"), ("x", "--at"), ("1,", "missing"),
                        ("nan", "--at"), ("", "--at")):
        err("--at %r" % bad, prof + ["--at", bad], 2, [needle])
    err("--at after the end of the run", prof + ["--at", "13"], 2, ["--at", "--duration"])
    err("--at with 11 times", prof + ["--at", ",".join(str(k) for k in range(11))], 2, ["at most 10"])
    err("--at without a value", cfg + ["--what", "profile", "--at"], 2, ["--at"])
    err("--what profile from a CSV", ["--what", "profile", "--at", "1", csv], 2, ["CSV"])
    err("--what depth-time from a CSV", ["--what", "depth-time", csv], 2, ["CSV"])
    err("--what depth-time on the pendulum", ["--what", "depth-time"], 2, ["distributed"])
    err("--what profile on the lumped string", LUMPED + ["--what", "profile", "--at", "1"], 2, ["distributed"])
    err("--case 2 of one case", cfg + WELL_RUN + ["--what", "depth-time", "--case", "2"], 2, ["--case", "1 to 1"])
    err("--case 0.5", cfg + WELL_RUN + ["--what", "depth-time", "--case", "0.5"], 2, ["--case"])
    err("--case with --what velocity", cfg + ["--what", "velocity", "--case", "1"], 2, ["--case"])
    err("--what depth-map", cfg + ["--what", "depth-map"], 2, ["--what", "depth-time"])
    err("a bad distributed key", cfg + ["--what", "depth-time", "-s", "string.cell_length=-1"], 2,
        ["string.cell_length"])
    under_file = os.path.join(ini, "x.svg")
    expect_error("--what depth-time -o under a regular file", ["plot"] + cfg + WELL_RUN +
                 ["--what", "depth-time", "-o", under_file], 1, [under_file], folder=e, before=before)
    expect_error("--what profile -o a missing folder", ["plot"] + prof + ["--at", "1", "-o",
                                                                         os.path.join(e, "no", "p.svg")],
                 1, ["p.svg"], folder=e, before=before)



KFT_LBF = 1000 * 0.3048 * 0.45359237 * 9.80665  # N m, exact (NIST SP 811)
RPM = 60 / (2 * 3.141592653589793)  # rpm per rad/s


def test_rig_and_units():
    """The rig's quantities (--what surface-torque, drive-speed, bit-speed,
    rig) and the figures in field units (--units field), read back through
    the tick labels against the exact cycle of `cycle --json` (an independent
    path: the closed-form cycle, not the plotted samples); and the captions
    of a user's case, which name neither the paper nor its figure numbers."""
    d = fresh_dir("rig")
    r = run_ok("cycle --json", ["cycle", "--json"])
    cases = json.loads(r.out)["cases"]
    peak, tmax = cases[0]["peak_bit_speed_rad_s"], cases[0]["drive_torque_max_Nm"]
    out = {}
    for what in ("surface-torque", "drive-speed", "bit-speed", "torque", "velocity"):
        for units in ("si", "field"):
            path = os.path.join(d, "%s-%s.svg" % (what, units))
            run_ok("plot --what %s --units %s" % (what, units),
                   ["plot", "--what", what, "--units", units, "--duration", "10", "-o", path])
            out[what, units] = Svg(path)
    def extremes(what, units):
        c = curve_data(out[what, units], PAPER_COLOURS[0])
        return min(y for _, y in c), max(y for _, y in c)
    lo, hi = extremes("bit-speed", "si")
    check("bit-speed: mu_S = 0.85 from 0 (stuck) to the exact peak in rpm (SI too: a rig quantity)",
          abs(lo) < 0.5 and abs(hi - peak * RPM) < 0.003 * peak * RPM, (lo, hi, peak * RPM))
    lo, hi = extremes("drive-speed", "si")
    check("drive-speed: the table at 100 rpm throughout", abs(lo - 100) < 0.05 and abs(hi - 100) < 0.05, (lo, hi))
    lo, hi = extremes("surface-torque", "si")
    check("surface-torque: the spring's torque, up to the exact maximum in N m",
          abs(hi - tmax) < 0.003 * tmax, (hi, tmax))
    lo, hi = extremes("surface-torque", "field")
    check("surface-torque --units field: the same maximum in kft.lbf", abs(hi - tmax / KFT_LBF) < 0.003 * tmax /
          KFT_LBF, (hi, tmax / KFT_LBF))
    lo, hi = extremes("torque", "field")
    check("torque --units field: Fig. 3 in kft.lbf", abs(hi - tmax / KFT_LBF) < 0.003 * tmax / KFT_LBF, hi)
    lo, hi = extremes("velocity", "field")
    check("velocity --units field: Fig. 5 from -phi to the peak - phi in rpm",
          abs(lo + 100) < 0.5 and abs(hi - (peak * RPM - 100)) < 0.003 * peak * RPM, (lo, hi))
    for what, unit in (("torque", "kft\u00b7lbf]"), ("velocity", "[rpm]"), ("surface-torque", "kft\u00b7lbf]")):
        texts = out[what, "field"].text_list()
        check("%s --units field: the axis label says %s" % (what, unit), any(t.endswith(unit) for t in texts),
              repr(texts))
    for what, unit in (("torque", "[N m]"), ("velocity", "[rad/s]"), ("bit-speed", "[rpm]")):
        texts = out[what, "si"].text_list()
        check("%s: the axis label says %s" % (what, unit), any(t.endswith(unit) for t in texts), repr(texts))
    # a table speed that rounding leaves not quite constant (bit speed - relative speed) draws at once
    path = os.path.join(d, "rpm80.svg")
    run_ok("plot -s drive.rpm=80 --what drive-speed (a flat curve)",
           ["plot", "-s", "drive.rpm=80", "--what", "drive-speed", "--duration", "20", "-o", path], timeout=20)
    lo, hi = (min(y for _, y in c), max(y for _, y in c)) if (c := curve_data(Svg(path), PAPER_COLOURS[0])) else (0, 0)
    check("drive-speed at 80 rpm: flat at 80", abs(lo - 80) < 0.05 and abs(hi - 80) < 0.05, (lo, hi))
    # the rig's sheet: three panels of every case, its caption
    path = os.path.join(d, "rig.svg")
    run_ok("plot --what rig", ["plot", "--what", "rig", "--duration", "5", "-o", path])
    svg = Svg(path)
    panels = svg.curves() if svg.ok else []
    check("rig.svg: three panels of five curves each", len(panels) == 3 and all(len(p) == 5 for p in panels),
          [len(p) for p in panels])
    check("rig.svg: its caption", any(t.startswith("What the rig sees") for t in svg.text_list()),
          repr(svg.text_list()))
    # the captions of a user's case and of the paper's own
    path = os.path.join(d, "user.svg")
    run_ok("plot -s drive.rpm=90", ["plot", "-s", "drive.rpm=90", "--duration", "5", "-o", path])
    texts = Svg(path).text_list()
    check("a user's case: no paper figure numbers nor the paper in the captions",
          not any(t.startswith("Fig. ") or "Tang et al. 2015)" in t for t in texts) and
          "Torsional stick-slip of the bit relative to the rotary table" in texts, repr(texts))
    path = os.path.join(d, "lumped-rig.svg")
    run_ok("plot --model lumped --what drive-speed", ["plot", "--model", "lumped", "-s", "string.elements=10",
           "--what", "drive-speed", "--duration", "3", "-o", path])
    svg = Svg(path)
    lo, hi = (min(y for _, y in c), max(y for _, y in c)) if (c := curve_data(svg, PAPER_COLOURS[0])) else (0, 0)
    check("lumped drive-speed: the speed drive at 100 rpm, labelled the top drive's",
          abs(lo - 100) < 0.05 and abs(hi - 100) < 0.05 and "top-drive speed #gw" not in svg.text_list() and
          any(t.startswith("top-drive speed") for t in svg.text_list()), (lo, hi, svg.text_list()))


def test_data():
    """plot --data FILE --x COL --y COL[,COL]: a user's CSV (a rig log),
    its curves read back through the tick labels against the values the
    test wrote, the labels from the header's names and units, gaps left
    open, ISO 8601 times as seconds since the first row, ';' files; --size
    and --dpi; every malformed file and misuse one error line."""
    import math
    d = fresh_dir("data")
    log = os.path.join(d, "rig-log.csv")
    rows = [(i * 0.5, 100 + 80 * math.sin(i * 0.05), 12 + 3 * math.cos(i * 0.05)) for i in range(400)]
    with open(log, "w") as f:
        f.write("# exported from the rig\ntime [s],bit speed [rpm],Torque (kft.lbf),surface speed_rpm,note\n")
        for k, (t, b, q) in enumerate(rows):
            gap = 150 <= k < 160
            f.write("%r,%s,%r,120,%s\n" % (t, "" if gap else repr(b), q, "ok" if k % 2 else '"drilling, on bottom"'))
    out = os.path.join(d, "speed.svg")
    run_ok("plot --data --y 'bit speed'", ["plot", "--data", log, "--x", "time", "--y", "bit speed", "-o", out])
    svg = Svg(out)
    c = curve_data(svg, PAPER_COLOURS[0]) if svg.ok else []
    want = [b for k, (_, b, _) in enumerate(rows) if not 150 <= k < 160]
    check("--data: the curve spans the column's values", c and abs(min(y for _, y in c) - min(want)) < 0.3 and
          abs(max(y for _, y in c) - max(want)) < 0.3 and abs(max(x for x, _ in c) - rows[-1][0]) < 0.3,
          (c[:1], c[-1:]))
    panel = svg.curves()[0] if svg.ok else []
    check("--data: a blank cell leaves a gap (the curve is not continuous)", panel and not panel[0][2], panel[:1])
    texts = svg.text_list() if svg.ok else []
    check("--data: axes labelled from the header", "time [s]" in texts and "bit speed [rpm]" in texts, repr(texts))
    # two columns of one unit: the axis says the unit, the legend the names
    out = os.path.join(d, "two.svg")
    run_ok("plot --data --y two rpm columns",
           ["plot", "--data", log, "--x", "1", "--y", "bit speed,surface_speed", "-o", out])
    svg = Svg(out)
    texts = svg.text_list() if svg.ok else []
    check("--data: two rpm columns share the axis [rpm], the legend names them",
          "[rpm]" in texts and "bit speed" in texts and "surface speed" in texts and len(svg.curves()[0]) == 2,
          repr(texts))
    # a simulate CSV: the suffixes are units
    sim = os.path.join(d, "sim.csv")
    run_ok("simulate", ["simulate", "--duration", "5", "-o", sim])
    out = os.path.join(d, "sim.svg")
    run_ok("plot --data sim.csv", ["plot", "--data", sim, "--x", "t_s", "--y", "bit_speed_rad_s", "-o", out])
    svg = Svg(out)
    c = curve_data(svg, PAPER_COLOURS[0]) if svg.ok else []
    peak = json.loads(run_ok("cycle --json", ["cycle", "--json"]).out)["cases"][0]["peak_bit_speed_rad_s"]
    check("--data sim.csv: labelled 'bit speed [rad/s]', peaking at the exact cycle's peak",
          "bit speed [rad/s]" in svg.text_list() and c and abs(max(y for _, y in c) - peak) < 0.1,
          (svg.text_list(), max(y for _, y in c) if c else None, peak))
    # ISO 8601 times, ';' as the separator
    iso = os.path.join(d, "iso.csv")
    with open(iso, "w") as f:
        f.write("Time;Hook load [klbf]\n")
        for k in range(120):
            f.write("2026-12-19T10:%02d:%02d.5Z;%r\n" % (k // 60, k % 60, 250 + k * 0.1))
    out = os.path.join(d, "iso.svg")
    run_ok("plot --data iso.csv", ["plot", "--data", iso, "--x", "Time", "--y", "hook load", "-o", out])
    svg = Svg(out)
    c = curve_data(svg, PAPER_COLOURS[0]) if svg.ok else []
    check("--data: ISO times are seconds since the first row (0 to 119 s), the start in the label",
          c and abs(c[0][0]) < 0.2 and abs(c[-1][0] - 119) < 0.3 and
          "time since 2026-12-19 10:00:00 UTC [s]" in svg.text_list() and abs(c[-1][1] - 261.9) < 0.1,
          (c[:1], c[-1:], svg.text_list()))
    # the page: --size (SVG in pt), --dpi (PNG pixels)
    out = os.path.join(d, "big.svg")
    run_ok("--size 1600x900", ["plot", "--what", "torque", "--duration", "2", "--size", "1600x900", "-o", out])
    svg = Svg(out)
    check("--size 1600x900: the SVG page", svg.ok and (svg.width, svg.height) == ("1600pt", "900pt"),
          (getattr(svg, "width", None), getattr(svg, "height", None)))
    out = os.path.join(d, "dpi.png")
    run_ok("--dpi 192", ["plot", "--what", "torque", "--duration", "2", "--dpi", "192", "-o", out])
    png = read_png(out)
    check("--dpi 192: a 1000 x 700 figure is 2000 x 1400 pixels", png and png[:2] == (2000, 1400), png and png[:2])
    out = os.path.join(d, "both.png")
    run_ok("--size --dpi", ["plot", "--data", log, "--x", "1", "--y", "2", "--size", "800x400", "--dpi", "144",
                            "-o", out])
    png = read_png(out)
    check("--size 800x400 --dpi 144: 1200 x 600 pixels", png and png[:2] == (1200, 600), png and png[:2])
    # the same page options on map --image and the study: the PNG grows by dpi/96 from its own size
    sizes = []
    for extra in ([], ["--dpi", "144"]):
        out = os.path.join(d, "map%d.png" % len(extra))
        run_ok("map --image " + " ".join(extra), ["map", "--x", "friction.mu_s=0.6:1:4", "--y", "drive.rpm=40:120:3",
               "--quiet", "--image", out, "-o", os.path.join(d, "map.csv")] + extra)
        sizes.append((read_png(out) or (0, 0))[:2])
    check("map --image --dpi 144: 1.5 times the pixels of the default", sizes[1] == (round(sizes[0][0] * 1.5),
          round(sizes[0][1] * 1.5)) and sizes[0][0] > 0, sizes)
    run_ok("study --dpi 48", ["-o", os.path.join(d, "study48"), "--duration", "2", "--dpi", "48"])
    png = read_png(os.path.join(d, "study48", "summary.png"))
    check("study --dpi 48: the summary sheet at half its 1500 x 960", png and png[:2] == (750, 480), png and png[:2])
    expect_error("map --dpi without --image", ["map", "--x", "friction.mu_s=0.6:1:2", "--y", "drive.rpm=40:120:2",
                 "--dpi", "144"], 2, ["--image"])
    # errors
    bad = os.path.join(d, "bad.csv")
    write(bad, "t [s],v [rpm]\n0,1\n1,abc\n")
    expect_error("--data: a cell that is no number", ["plot", "--data", bad, "--x", "t", "--y", "v", "-o",
                 os.path.join(d, "x.svg")], 2, [bad + ":3", "'v [rpm]'", "abc"])
    write(bad, "t [s],v [rpm]\n0,1,2\n")
    expect_error("--data: more fields than the header", ["plot", "--data", bad, "--x", "t", "--y", "v"], 2,
                 [bad + ":2", "more fields"])
    write(bad, "t [s],v [rpm]\n")
    expect_error("--data: no rows", ["plot", "--data", bad, "--x", "t", "--y", "v"], 2, ["no data rows"])
    write(bad, "t [s],t [s]\n0,1\n")
    expect_error("--data: an ambiguous name", ["plot", "--data", bad, "--x", "1", "--y", "t"], 2, ["t", "two"])
    write(bad, "t,v\n2026-12-19T10:00:00,1\n5,2\n")
    expect_error("--data: numbers after ISO times", ["plot", "--data", bad, "--x", "t", "--y", "v"], 2,
                 [bad + ":3", "ISO 8601"])
    write(bad, "t,v\n0,1\x00\n")
    expect_error("--data: binary data", ["plot", "--data", bad, "--x", "t", "--y", "v"], 2, ["NUL"])
    expect_error("--data: no such column", ["plot", "--data", log, "--x", "time", "--y", "wob"], 2,
                 ["--y 'wob'", "no such column", "bit speed [rpm]"])
    expect_error("--data: a missing file", ["plot", "--data", os.path.join(d, "none.csv"), "--x", "a", "--y", "b"],
                 1, ["none.csv"])
    expect_error("--data without --y", ["plot", "--data", log, "--x", "time"], 2, ["--y"])
    expect_error("--x without --data", ["plot", "--x", "time", "--y", "v"], 2, ["--data"])
    expect_error("--data with a configuration", ["plot", "--data", log, "--x", "1", "--y", "2", "-s",
                 "drive.rpm=90"], 2, ["--data"])
    expect_error("--data with --what", ["plot", "--data", log, "--x", "1", "--y", "2", "--what", "torque"], 2,
                 ["--what"])
    expect_error("--data with --y of 11 columns", ["plot", "--data", log, "--x", "1", "--y", ",".join(["2"] * 11)],
                 2, ["more than 10"])
    for size in ("1600", "1600x", "x900", "50x900", "1600x900x2", "16e2x900", "-1600x900", "99999x900"):
        expect_error("--size " + size, ["plot", "--size", size, "-o", os.path.join(d, "s.svg")], 2,
                     ["--size '%s'" % size, "WxH"])
    for dpi in ("0", "10", "3000", "96.5", "abc", ""):
        expect_error("--dpi " + repr(dpi), ["plot", "--dpi", dpi, "-o", os.path.join(d, "s.png")], 2,
                     ["--dpi '%s'" % dpi])
    expect_error("--dpi with SVG", ["plot", "--dpi", "300", "-o", os.path.join(d, "s.svg")], 2, ["--dpi", "PNG"])


def test_depth_units_sections():
    """The distributed string's depth pictures in field units and with the
    string's sections: examples/rig-tables.ini reads its string from
    examples/rig-bha.csv, whose two components are named there and meet at
    7447.5 ft; the profile and depth-time pictures name both, draw the
    boundary at that depth (read back through the md tick labels), and say
    ft, rpm and kft.lbf under --units field."""
    d = fresh_dir("depth-units")
    cfg = os.path.join(os.path.dirname(NLC), "rig-tables.ini")
    prof, dt = os.path.join(d, "profile.svg"), os.path.join(d, "depth-time.svg")
    run_ok("plot --what profile --units field", ["plot", "-c", cfg, "--duration", "3", "--dt", "0.01", "--what",
           "profile", "--at", "1,3", "--units", "field", "-o", prof])
    run_ok("plot --what depth-time --units field", ["plot", "-c", cfg, "--duration", "3", "--dt", "0.01", "--what",
           "depth-time", "--units", "field", "-o", dt])
    for name, path in (("profile", prof), ("depth-time", dt)):
        svg = Svg(path)
        texts = svg.text_list() if svg.ok else []
        check("%s: the sections named from the string's table" % name,
              "drill pipe 5 1/2 in" in texts and "drill collars 8 in" in texts, repr(texts))
        check("%s: md in ft, speed in rpm" % name, "measured depth md [ft]" in texts and "speed [rpm]" in texts,
              repr(texts))
        # the boundary: a dashed line in the stick colour at 7447.5 ft
        ys = tick_axes(svg, lambda x, y: x < 0.4 * float(svg.width.rstrip("pt")))[1]
        fy = fit(ys)
        levels = {round(fy(p[0][1]), 0) for c, p in svg.polylines if c == STICK_COLOUR and p[0][1] == p[-1][1]}
        check("%s: the boundary between the sections at 7447.5 ft" % name,
              any(abs(v - 7447.5) < 15 for v in levels), (levels, ys[:2]))
    texts = Svg(prof).text_list()
    check("profile --units field: torque in kft.lbf", any("[kft\u00b7lbf]" in t for t in texts), repr(texts))
    check("profile --units field: the string's length in ft in the title",
          any("nodes (8202.1 ft)" in t for t in texts), repr(texts))

def test_stdin():
    d = fresh_dir("stdin")
    for mode in ("devnull", "closed", "pipe"):
        for fmt in ("svg", "png", "pdf"):
            out = os.path.join(d, "%s.%s" % (mode, fmt))
            r = run(["plot", "--what", "phase", "-o", out], stdin=mode, timeout=30)
            check("plot -o .%s with stdin %s: exit 0, no prompt, nothing on stderr" % (fmt, mode),
                  r.rc == 0 and r.err == "" and r.out == "", repr(r))
        r = run(["plot", "--what", "bogus"], stdin=mode, timeout=30)
        check("a bad --what with stdin %s: exit 2 at once" % mode, r.rc == 2, repr(r))
        r = run(["-o", os.path.join(d, "study-" + mode), "--duration", "2"], stdin=mode, timeout=60)
        check("the study with stdin %s: exit 0, empty stderr" % mode, r.rc == 0 and r.err == "", repr(r))
    drv = fresh_dir("no-drivers")
    r = run(["plot", "-o", os.path.join(d, "nodrv.svg")], stdin="pipe", env={"PLPLOT_DRV_DIR": drv}, timeout=30)
    check("no drivers, stdin an open pipe: exit 1 without PLplot's device menu",
          r.rc == 1 and one_error_line(r.err) and "Enter device" not in r.out, repr(r))


def main():
    global TMP
    check("the binary exists", os.access(BIN, os.X_OK), BIN)
    with tempfile.TemporaryDirectory(prefix="stickslip-plot-") as tmp:
        TMP = tmp
        for t in (test_study, test_svg_golden, test_summary, test_reproducible, test_png, test_csv_input,
                  test_errors, test_lumped, test_distributed, test_rig_and_units, test_data, test_depth_units_sections, test_stdin):
            if STUDY is None and t is not test_study:
                check(t.__name__ + ": needs the study's figures", False)
                continue
            try:
                t()
            except Exception as exc:  # a crash in one group must not hide the others
                import traceback
                check(t.__name__ + " ran to its end", False,
                      "%s: %s" % (type(exc).__name__, traceback.format_exc().strip().split("\n")[-3:]))
    print("%d passed, %d failed" % (passed, failed))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
