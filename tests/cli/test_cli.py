#!/usr/bin/env python3
"""End-to-end tests of the stickslip command-line program.

usage: test_cli.py STICKSLIP_BINARY SOURCE_DIR

Runs the binary on the paper's case and on the configs in tests/cli/configs/,
compares its JSON with the golden files in tests/cli/golden/ and with an
independent re-computation written here in Python from the formulas of
/work/shared/MODEL.md (Eqs. 1-7, 15-16, the slip-phase closed form, the
stick rule), checks the published numbers of Tang et al. (2015), the CSV time
histories of `simulate` and `study`, every error path (exit status, one
"stickslip: " line on stderr, no stray output or temporary files), locale
independence, --version and --help.

Prints one line per failed check and a last line "N passed, M failed"; exits
non-zero if any check failed. Every output goes to a temporary directory.

The golden files were generated once with the binary, then verified against
the Python model below and the paper's numbers (this script re-checks both):
    stickslip params --json                              > golden/params.json
    stickslip cycle --json                               > golden/cycle.json
    stickslip critical --json                            > golden/critical.json
    stickslip critical --json -s damping.model=kelvin-voigt > golden/critical-kelvin-voigt.json
    stickslip cycle --json -c tests/cli/configs/lumped.ini  > golden/cycle-torques.json
"""
import json
import struct
import math
import os
import re
import stat
import subprocess
import sys
import tempfile

if len(sys.argv) != 3:
    sys.stderr.write("usage: test_cli.py STICKSLIP_BINARY SOURCE_DIR\n")
    sys.exit(2)
BIN = os.path.abspath(sys.argv[1])
SRC = os.path.abspath(sys.argv[2])
HERE = os.path.join(SRC, "tests", "cli")
GOLDEN = os.path.join(HERE, "golden")
CONFIGS = os.path.join(HERE, "configs")
PAPER_INI = os.path.join(CONFIGS, "paper.ini")
LUMPED_INI = os.path.join(CONFIGS, "lumped.ini")
EXAMPLE_PAPER_INI = os.path.join(SRC, "examples", "paper.ini")

REL, ABS = 1e-9, 1e-12
HEADER = "t_s,theta_rel_rad,omega_rel_rad_s,bit_speed_rad_s,drive_torque_Nm,friction_torque_Nm,phase"
MODELS = ("paper", "viscous-bit", "kelvin-voigt")
PAPER_MU_S = (0.85, 0.80, 0.75, 0.70, 0.65)

passed = 0
failed = 0


def check(name, ok, detail=""):
    global passed, failed
    if ok:
        passed += 1
    else:
        failed += 1
        line = "FAIL: " + name
        if detail:
            line += ": " + detail
        print(line.replace("\n", "\\n")[:2000], flush=True)
    return ok


# ---------------------------------------------------------------- running

class Result:
    def __init__(self, rc, out, err):
        self.rc, self.out, self.err = rc, out, err

    def __repr__(self):
        return "exit %r, stdout %r, stderr %r" % (self.rc, self.out[:200], self.err[:300])


TMP = None  # the session's temporary directory, set in main()
BASE_ENV = None


def run(args, env=None, stdout_path=None, timeout=60):
    """Runs the binary in TMP (so a default output folder never lands in the source tree)."""
    e = dict(BASE_ENV)
    if env:
        e.update(env)
    try:
        if stdout_path:
            with open(stdout_path, "w") as fo:
                p = subprocess.run([BIN] + list(args), stdout=fo, stderr=subprocess.PIPE,
                                   cwd=TMP, env=e, timeout=timeout)
            out = ""
        else:
            p = subprocess.run([BIN] + list(args), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               cwd=TMP, env=e, timeout=timeout)
            out = p.stdout.decode("utf-8", "replace")
        return Result(p.returncode, out, p.stderr.decode("utf-8", "replace"))
    except subprocess.TimeoutExpired:
        return Result("timeout", "", "")


def run_ok(name, args, env=None):
    """Runs a command that must succeed with an empty stderr; returns its Result."""
    r = run(args, env=env)
    check(name + ": exit 0 and empty stderr", r.rc == 0 and r.err == "", repr(r))
    return r


def run_json(name, args, env=None):
    r = run_ok(name, args, env)
    try:
        return json.loads(r.out)
    except ValueError as exc:
        check(name + ": stdout is JSON", False, str(exc))
        return None


def one_error_line(err):
    return err.endswith("\n") and err.count("\n") == 1 and err.startswith("stickslip: ")


def tmp_leftovers(directory):
    try:
        return [f for f in os.listdir(directory) if ".tmp-" in f]
    except OSError:
        return []


def expect_error(name, args, status, needles=(), absent=(), clean_dirs=(), env=None):
    """A failing command: its exit status, exactly one "stickslip: " line on stderr
    naming every needle, empty stdout, no output file in `absent`, no *.tmp-* file
    left in `clean_dirs`."""
    r = run(args, env=env)
    check(name + ": exit %d" % status, r.rc == status, repr(r))
    check(name + ": exactly one stderr line starting 'stickslip: '", one_error_line(r.err), repr(r.err))
    missing = [n for n in needles if n not in r.err]
    check(name + ": the error names " + ", ".join(repr(n) for n in needles), not missing,
          "missing %r in %r" % (missing, r.err))
    check(name + ": stdout empty", r.out == "", repr(r.out[:200]))
    for path in absent:
        check(name + ": no output file " + os.path.basename(path), not os.path.lexists(path))
    for d in clean_dirs:
        left = tmp_leftovers(d)
        check(name + ": no temporary file left", not left, repr(left))
    return r


# ---------------------------------------------------------------- comparing

def close(a, b, rel=REL, abs_=ABS):
    return abs(a - b) <= max(abs_, rel * max(abs(a), abs(b)))


def json_diff(got, want, path="$", rel=REL, abs_=ABS):
    """Differences between two JSON values: keys exactly, nulls, booleans, strings
    exactly, numbers within a tolerance."""
    out = []
    if isinstance(want, dict):
        if not isinstance(got, dict):
            return ["%s: expected an object, got %r" % (path, got)]
        if set(got) != set(want):
            out.append("%s: keys differ: extra %s, missing %s" % (
                path, sorted(set(got) - set(want)), sorted(set(want) - set(got))))
        for k in want:
            if k in got:
                out += json_diff(got[k], want[k], path + "." + k, rel, abs_)
    elif isinstance(want, list):
        if not isinstance(got, list) or len(got) != len(want):
            return ["%s: expected a list of %d, got %r" % (path, len(want), got)]
        for i, (g, w) in enumerate(zip(got, want)):
            out += json_diff(g, w, "%s[%d]" % (path, i), rel, abs_)
    elif want is None or isinstance(want, (bool, str)):
        if type(got) is not type(want) or got != want:
            out.append("%s: expected %r, got %r" % (path, want, got))
    elif isinstance(want, (int, float)):
        if isinstance(got, bool) or not isinstance(got, (int, float)):
            out.append("%s: expected a number %r, got %r" % (path, want, got))
        elif not close(got, want, rel, abs_):
            out.append("%s: expected %r, got %r" % (path, want, got))
    else:
        out.append("%s: unexpected value %r" % (path, want))
    return out


def check_json(name, got, want, rel=REL, abs_=ABS):
    d = json_diff(got, want, rel=rel, abs_=abs_)
    return check(name, not d, "; ".join(d[:6]))


def load_golden(name):
    with open(os.path.join(GOLDEN, name)) as f:
        return json.load(f)


# ---------------------------------------------------------------- the model, independently

PI = math.pi


def string_params(sections, rpm, bit_radius=None, wob=None, ratio=None, coefficient=None,
                  rho=7850.0, G=80e9, inertia=None, stiffness=None):
    """Eqs. 1-7, 15-16: J = sum pi rho L (D^4-d^4)/96, 1/K = sum 32 L/(pi G (D^4-d^4)),
    c = 2 xi sqrt(K J), Rbar = 2/3 R_B, phi = 2 pi rpm / 60."""
    if sections:
        J, flex = 0.0, 0.0
        for (L, D, d) in sections:
            q = D ** 4 - d ** 4
            J += PI * rho * L * q / 96.0
            flex += 32.0 * L / (PI * G * q)
        K = 1.0 / flex
    else:
        J, K = inertia, stiffness
    crit = 2.0 * math.sqrt(K * J)
    if coefficient is None:
        c, xi = ratio * crit, ratio
    else:
        c, xi = coefficient, coefficient / crit
    p = dict(J=J, K=K, c=c, xi=xi, wn=math.sqrt(K / J), phi=rpm * 2.0 * PI / 60.0)
    p["Rbar"] = 2.0 * bit_radius / 3.0 if bit_radius is not None else None
    p["arm"] = wob * p["Rbar"] if wob is not None else None
    return p


PAPER_SECTIONS = [(2800.0, 0.127, 0.1086), (200.0, 0.1651, 0.0572)]


def paper_params(**kw):
    a = dict(sections=PAPER_SECTIONS, rpm=100.0, bit_radius=0.108, wob=160e3, ratio=0.1)
    a.update(kw)
    return string_params(**a)


class Osc:
    """y'' + 2a y' + wn^2 y = 0, y(0) = A, y'(0) = v0, underdamped:
    y = e^{-a t} (A cos wd t + B sin wd t)."""

    def __init__(self, J, K, c, A, v0):
        self.a = c / (2.0 * J)
        self.wn = math.sqrt(K / J)
        self.wd = math.sqrt(self.wn ** 2 - self.a ** 2)
        self.A, self.B = A, (v0 + self.a * A) / self.wd

    def _d(self, P, Q):  # d/dt of e^{-at}(P cos + Q sin), as (P', Q')
        return (-self.a * P + self.wd * Q, -self.a * Q - self.wd * P)

    def _at(self, P, Q, t):
        return math.exp(-self.a * t) * (P * math.cos(self.wd * t) + Q * math.sin(self.wd * t))

    def y(self, t):
        return self._at(self.A, self.B, t)

    def dy(self, t):
        return self._at(*self._d(self.A, self.B), t)

    def _zeros(self, P, Q, n):
        th = math.atan2(-P, Q) % PI
        if th <= 1e-15:
            th += PI
        return [(th + k * PI) / self.wd for k in range(n)]

    def dy_zeros(self, n):   # extrema of y
        return self._zeros(*self._d(self.A, self.B), n)

    def ddy_zeros(self, n):  # extrema of y'
        return self._zeros(*self._d(*self._d(self.A, self.B)), n)


def bisect(f, lo, hi, n=300):
    flo = f(lo)
    for _ in range(n):
        mid = 0.5 * (lo + hi)
        if mid == lo or mid == hi:
            break
        fm = f(mid)
        if (fm < 0) == (flo < 0):
            lo, flo = mid, fm
        else:
            hi = mid
    return 0.5 * (lo + hi)


def slip_setup(p, TS, TK, model):
    """Particular solution xp and breakaway twist x0 of the forward slip
    J x'' + c x' + K x + T_K (+ c phi for viscous-bit) = 0 (x = theta_B - phi t),
    starting at the stick->slip threshold with x' = -phi."""
    K, c, phi = p["K"], p["c"], p["phi"]
    if model == "paper":          # the published solution: no c phi term
        return -TK / K, -TS / K
    if model == "viscous-bit":    # Eq. 13 exactly: viscous drag c theta_B' on the bit
        return -(TK + c * phi) / K, -TS / K
    return -TK / K, (c * phi - TS) / K   # kelvin-voigt: damper in the string, in the threshold


def cycle_model(p, TS, TK, model="paper"):
    J, K, c, phi = p["J"], p["K"], p["c"], p["phi"]
    xp, x0 = slip_setup(p, TS, TK, model)
    o = Osc(J, K, c, x0 - xp, -phi)
    speed = lambda t: o.dy(t) + phi
    t_peak, t_trough = o.ddy_zeros(2)
    z_min, z_max = o.dy_zeros(2)
    r = dict(osc=o, xp=xp, x0=x0, peak=speed(t_peak),
             xmin=xp + o.y(z_min), xmax=xp + o.y(z_max))
    if speed(t_trough) < 0.0:
        ts = bisect(speed, t_peak, t_trough)
        x_end = xp + o.y(ts)
        stick = (x_end - x0) / phi
        r.update(stick_slip=True, slip=ts, stick=stick, period=ts + stick, steady=None, x_end=x_end)
    else:
        r.update(stick_slip=False, slip=None, stick=None, period=None, steady=xp)
    return r


def critical_model(p, model="paper"):
    """The delta torque T_S - T_K at which the first trough of the bit speed after a
    breakaway touches zero."""
    J, K, c, phi = p["J"], p["K"], p["c"], p["phi"]

    def trough(dT):
        A = -dT / K if model == "paper" else (c * phi - dT) / K
        o = Osc(J, K, c, A, -phi)
        return o.dy(o.ddy_zeros(2)[1]) + phi
    return bisect(trough, 0.0, 1e9)


def expected_cycle_json(p, cases, TK, model, mu_s=None, mu_k=None):
    """The cycle --json cases the Python model predicts (paper / viscous-bit drive
    torque -K x; not used for kelvin-voigt's drive torque)."""
    out = []
    for i, TS in enumerate(cases):
        r = cycle_model(p, TS, TK, model)
        e = {"mu_s": mu_s[i] if mu_s else None, "mu_k": mu_k, "static_torque_Nm": TS,
             "kinetic_torque_Nm": TK, "stick_slip": r["stick_slip"], "slip_time_s": r["slip"],
             "stick_time_s": r["stick"], "period_s": r["period"], "peak_bit_speed_rad_s": r["peak"],
             "theta_rel_min_rad": r["xmin"], "theta_rel_max_rad": r["xmax"],
             "drive_torque_min_Nm": -p["K"] * r["xmax"], "drive_torque_max_Nm": -p["K"] * r["xmin"],
             "steady_twist_rad": r["steady"]}
        out.append(e)
    return out


# ---------------------------------------------------------------- CSV

def parse_csv(name, text):
    """Returns the rows as [t, theta_rel, omega_rel, bit_speed, drive, friction, phase]."""
    lines = text.split("\n")
    check(name + ": CSV header", lines and lines[0] == HEADER, repr(lines[0] if lines else text[:100]))
    check(name + ": CSV ends with a newline", text.endswith("\n"))
    rows, bad = [], []
    for ln in lines[1:]:
        if not ln:
            continue
        f = ln.split(",")
        try:
            if len(f) != 7:
                raise ValueError("not 7 fields")
            rows.append([float(x) for x in f[:6]] + [f[6]])
        except ValueError:
            bad.append(ln)
    check(name + ": every CSV row has 6 numbers and a phase", not bad, repr(bad[:3]))
    return rows


def csv_events(rows):
    """(time, old phase, new phase) of every phase change."""
    ev = []
    for a, b in zip(rows, rows[1:]):
        if a[6] != b[6]:
            ev.append((b[0], a[6], b[6], a, b))
    return ev


def check_csv_structure(name, rows, dt, duration=None, ends_at_event=False):
    phases = set(r[6] for r in rows)
    check(name + ": phases only stick, slip, back-slip", phases <= {"stick", "slip", "back-slip"}, repr(phases))
    times = [r[0] for r in rows]
    check(name + ": times never decrease", all(b >= a for a, b in zip(times, times[1:])))
    # a time appears twice exactly where the phase changes
    dup_ok = True
    detail = ""
    for a, b in zip(rows, rows[1:]):
        if (a[0] == b[0]) != (a[6] != b[6]):
            dup_ok = False
            detail = "rows %r / %r" % (a, b)
            break
    check(name + ": duplicated times exactly at phase changes", dup_ok, detail)
    event_times = set(e[0] for e in csv_events(rows))
    if ends_at_event and rows:
        event_times.add(rows[-1][0])  # a run that stops at a breakaway (--cycles) ends on that instant
    grid = [t for t in times if t not in event_times]
    off = [t for t in grid if t != round(t / dt) * dt]
    check(name + ": rows off the events lie on t = k dt", not off, repr(off[:5]))
    if duration is not None:
        want = [k * dt for k in range(int(math.floor(duration / dt + 1e-9)) + 1)]
        got = sorted(set(grid))
        check(name + ": every grid time k dt from 0 to the duration is written once",
              got == want and len(grid) == len(want),
              "%d grid rows, expected %d" % (len(grid), len(want)))
    stick = [r for r in rows if r[6] == "stick"]
    check(name + ": bit speed 0 in every stick row", all(r[3] == 0.0 for r in stick),
          repr([r for r in stick if r[3] != 0.0][:2]))


def check_csv_against_model(name, rows, p, TS, TK, t_start, t_stop, tol=1e-8):
    """Rows of one breakaway-to-breakaway cycle, paper model, against the closed form:
    slip x = xp + y(t - t_start), stick x = x_end - phi (t - t_slip_end)."""
    r = cycle_model(p, TS, TK, "paper")
    o, xp, K, phi = r["osc"], r["xp"], p["K"], p["phi"]
    worst, where = 0.0, None
    for row in rows:
        t, ph = row[0], row[6]
        if t < t_start or t > t_stop:
            continue
        tau = t - t_start
        if r["slip"] is not None and ((ph == "slip" and tau > r["slip"]) or (ph == "stick" and tau < r["slip"])):
            continue  # the event rows at t_start and t_stop that belong to the cycles around this one
        if ph == "slip":
            x, v, fr = xp + o.y(tau), o.dy(tau), TK
        elif ph == "stick":
            x = r["x_end"] - phi * (tau - r["slip"])
            v, fr = -phi, -K * x
        else:
            worst, where = float("inf"), row
            break
        want = (x, v, v + phi, -K * x, fr)
        for got_v, want_v in zip(row[1:6], want):
            e = abs(got_v - want_v) / (1.0 + abs(want_v))
            if e > worst:
                worst, where = e, (row, want)
    check(name + ": every row equals the closed-form solution (rel 1e-8)", worst <= tol,
          "worst %g at %r" % (worst, where))


# ---------------------------------------------------------------- the checks

def test_golden_and_model():
    p = paper_params()
    arm = p["arm"]
    TK = 0.5 * arm
    TS = [mu * arm for mu in PAPER_MU_S]

    # ---- params
    gp = load_golden("params.json")
    got = run_json("params --json", ["params", "--json"])
    check_json("params --json equals golden/params.json", got, gp)
    want = {"inertia_kg_m2": p["J"], "stiffness_Nm_per_rad": p["K"], "damping_Nms_per_rad": p["c"],
            "natural_frequency_rad_s": p["wn"], "damping_ratio": 0.1, "effective_radius_m": p["Rbar"],
            "table_speed_rad_s": p["phi"], "kinetic_torque_Nm": TK, "static_torque_Nm": TS,
            "damping_model": "paper", "sections": 2,
            "section_list": [{"name": n, "length_m": L, "od_m": D, "id_m": d, "density_kg_m3": 7850.0,
                              "shear_modulus_Pa": 80e9}
                             for n, (L, D, d) in zip(("drill pipe", "drill collar"), PAPER_SECTIONS)]}
    check_json("golden/params.json equals the Python Eqs. 1-7, 15-16", gp, want)
    check("J = 124.7 kg m^2 (paper)", abs(gp["inertia_kg_m2"] - 124.7) < 0.05, repr(gp["inertia_kg_m2"]))
    check("K_D = 335.6 N m/rad (paper)", abs(gp["stiffness_Nm_per_rad"] - 335.6) < 0.05,
          repr(gp["stiffness_Nm_per_rad"]))
    check("omega_n = 1.64 rad/s (paper)", abs(gp["natural_frequency_rad_s"] - 1.64) < 0.005,
          repr(gp["natural_frequency_rad_s"]))
    check("Rbar = 72 mm, T_K = 5760 N m", close(gp["effective_radius_m"], 0.072) and
          close(gp["kinetic_torque_Nm"], 5760.0), repr(gp))
    check("c = 2 xi sqrt(K J) = 40.91 N m s/rad", abs(gp["damping_Nms_per_rad"] - 40.91) < 0.005)

    # ---- cycle
    gc = load_golden("cycle.json")
    got = run_json("cycle --json", ["cycle", "--json"])
    check_json("cycle --json equals golden/cycle.json", got, gc)
    want = {"cases": expected_cycle_json(p, TS, TK, "paper", list(PAPER_MU_S), 0.5), "damping_model": "paper"}
    check_json("golden/cycle.json equals the Python closed form", gc, want)
    table1 = [(2.68, 1.83, 4.515), (2.81, 1.50, 4.316), (3.03, 1.12, 4.146)]
    for i, (slip, stick, period) in enumerate(table1):
        c = gc["cases"][i]
        check("Table 1 case %d: stick-slip, slip %.2f s, stick %.2f s, period %.3f s" % (i + 1, slip, stick, period),
              c["stick_slip"] is True and abs(c["slip_time_s"] - slip) <= 0.005
              and abs(c["stick_time_s"] - stick) <= 0.005 and abs(c["period_s"] - period) <= 0.0005, repr(c))
        check("case %d: period = slip + stick" % (i + 1),
              close(c["period_s"], c["slip_time_s"] + c["stick_time_s"], 1e-12))
    for i in (3, 4):
        c = gc["cases"][i]
        check("case %d: no stick-slip, timings null" % (i + 1),
              c["stick_slip"] is False and c["slip_time_s"] is None and c["stick_time_s"] is None
              and c["period_s"] is None, repr(c))
        check("case %d: steady sliding at -T_K/K = -17.16 rad" % (i + 1),
              c["steady_twist_rad"] is not None and abs(c["steady_twist_rad"] + 17.16) < 0.005, repr(c))
    for i in (0, 1, 2):
        check("case %d: steady_twist_rad null" % (i + 1), gc["cases"][i]["steady_twist_rad"] is None)

    # ---- critical
    gk = load_golden("critical.json")
    got = run_json("critical --json", ["critical", "--json"])
    check_json("critical --json equals golden/critical.json", got, gk)
    dT = critical_model(p, "paper")
    want = {"delta_mu": dT / arm, "mu_s": 0.5 + dT / arm, "delta_torque_Nm": dT, "static_torque_Nm": TK + dT,
            "stick_slip_possible": True, "damping_model": "paper"}
    check_json("golden/critical.json equals the Python criterion", gk, want)
    check("critical difference 0.23618 (paper's reading; paper prints 0.236)",
          abs(gk["delta_mu"] - 0.23618) <= 5e-6 and abs(gk["delta_mu"] - 0.236) <= 5e-4, repr(gk["delta_mu"]))

    gkv = load_golden("critical-kelvin-voigt.json")
    got = run_json("critical --json kelvin-voigt", ["critical", "--json", "-s", "damping.model=kelvin-voigt"])
    check_json("critical -s damping.model=kelvin-voigt equals golden/critical-kelvin-voigt.json", got, gkv)
    dT = critical_model(p, "kelvin-voigt")
    want = {"delta_mu": dT / arm, "mu_s": 0.5 + dT / arm, "delta_torque_Nm": dT, "static_torque_Nm": TK + dT,
            "stick_slip_possible": True, "damping_model": "kelvin-voigt"}
    check_json("golden/critical-kelvin-voigt.json equals the Python criterion", gkv, want)
    check("critical difference 0.27336 (consistent reading)", abs(gkv["delta_mu"] - 0.27336) <= 5e-6,
          repr(gkv["delta_mu"]))
    vb = run_json("critical --json viscous-bit", ["critical", "--json", "-s", "damping.model=viscous-bit"])
    if vb:
        check("viscous-bit critical equals kelvin-voigt's", close(vb.get("delta_mu", 0), gkv["delta_mu"]) and
              vb.get("damping_model") == "viscous-bit", repr(vb))

    # ---- the consistent models' cycles against the Python model
    for model in ("viscous-bit", "kelvin-voigt"):
        got = run_json("cycle --json " + model, ["cycle", "--json", "-s", "damping.model=" + model])
        if not got:
            continue
        want = expected_cycle_json(p, TS, TK, model, list(PAPER_MU_S), 0.5)
        keys = ["mu_s", "mu_k", "static_torque_Nm", "kinetic_torque_Nm", "stick_slip", "slip_time_s",
                "stick_time_s", "period_s", "peak_bit_speed_rad_s", "theta_rel_min_rad", "theta_rel_max_rad",
                "steady_twist_rad"]
        if model == "viscous-bit":
            keys += ["drive_torque_min_Nm", "drive_torque_max_Nm"]
        sub = [{k: c.get(k) for k in keys} for c in got["cases"]]
        check_json("cycle %s equals the Python closed form" % model, sub, [{k: w[k] for k in keys} for w in want])
        check("cycle %s: mu_s = 0.75 no longer sticks" % model,
              got["cases"][2]["stick_slip"] is False and got["damping_model"] == model, repr(got["cases"][2]))
    vb = run_json("cycle --json viscous-bit (2)", ["cycle", "--json", "-s", "damping.model=viscous-bit"])
    kv = run_json("cycle --json kelvin-voigt (2)", ["cycle", "--json", "-s", "damping.model=kelvin-voigt"])
    if vb and kv:
        shift = p["c"] * p["phi"] / p["K"]
        ok = all(close(a["slip_time_s"], b["slip_time_s"]) and close(a["period_s"], b["period_s"])
                 and close(a["theta_rel_min_rad"], b["theta_rel_min_rad"] - shift)
                 for a, b in zip(vb["cases"][:2], kv["cases"][:2]))
        check("viscous-bit and kelvin-voigt: same durations, twist offset by c phi / K", ok)

    # ---- torques and a lumped string
    gt = load_golden("cycle-torques.json")
    got = run_json("cycle --json -c configs/lumped.ini", ["cycle", "--json", "-c", LUMPED_INI])
    check_json("cycle -c lumped.ini equals golden/cycle-torques.json", got, gt)
    pl = string_params(None, 100.0, inertia=124.7, stiffness=335.6, coefficient=40.91)
    TSl = [9792.0, 9216.0, 8640.0, 8064.0]
    want = {"cases": expected_cycle_json(pl, TSl, 5760.0, "paper"), "damping_model": "paper"}
    check_json("golden/cycle-torques.json equals the Python closed form", gt, want)
    check("cycle-torques: case 4 has null timings",
          gt["cases"][3]["period_s"] is None and gt["cases"][3]["slip_time_s"] is None
          and gt["cases"][3]["stick_time_s"] is None and gt["cases"][0]["mu_s"] is None)
    lp = run_json("params --json -c lumped.ini", ["params", "--json", "-c", LUMPED_INI])
    if lp:
        check_json("params -c lumped.ini", lp, {
            "inertia_kg_m2": 124.7, "stiffness_Nm_per_rad": 335.6, "damping_Nms_per_rad": 40.91,
            "natural_frequency_rad_s": pl["wn"], "damping_ratio": pl["xi"], "effective_radius_m": None,
            "table_speed_rad_s": pl["phi"], "kinetic_torque_Nm": 5760, "static_torque_Nm": TSl,
            "damping_model": "paper", "sections": 0, "section_list": []})
    lc = run_json("critical --json -c lumped.ini", ["critical", "--json", "-c", LUMPED_INI])
    if lc:
        dT = critical_model(pl, "paper")
        check_json("critical -c lumped.ini: torques only, delta_mu and mu_s null", lc, {
            "delta_mu": None, "mu_s": None, "delta_torque_Nm": dT, "static_torque_Nm": 5760 + dT,
            "stick_slip_possible": True, "damping_model": "paper"})
    # damping ratio >= 1: no stick-slip at all
    over = run_json("critical --json -s damping.ratio=1", ["critical", "--json", "-s", "damping.ratio=1"])
    if over:
        check_json("critical with damping ratio 1: every value null", over, {
            "delta_mu": None, "mu_s": None, "delta_torque_Nm": None, "static_torque_Nm": None,
            "stick_slip_possible": False, "damping_model": "paper"})


def test_config_files():
    default = {c: run_ok("default " + c, [c, "--json"]).out for c in ("params", "cycle", "critical")}
    default_text = run_ok("default cycle (text)", ["cycle"]).out
    files = [PAPER_INI]
    if os.path.exists(EXAMPLE_PAPER_INI):
        files.append(EXAMPLE_PAPER_INI)
    for path in files:
        rel = os.path.relpath(path, SRC)
        for c in ("params", "cycle", "critical"):
            r = run_ok("%s -c %s" % (c, rel), [c, "--json", "-c", path])
            check("%s --json -c %s is identical to the embedded default" % (c, rel), r.out == default[c],
                  "differs")
        for model in ("kelvin-voigt",):
            a = run_ok("critical -c %s -s model" % rel, ["critical", "--json", "-c", path,
                                                          "-s", "damping.model=" + model]).out
            b = run_ok("critical -s model", ["critical", "--json", "-s", "damping.model=" + model]).out
            check("critical -c %s -s damping.model=%s is identical to the default's" % (rel, model), a == b)
        r = run_ok("cycle (text) -c " + rel, ["cycle", "-c", path])
        # the text output marks the paper's published values only for the embedded default
        check("cycle (text) -c %s gives the same numbers" % rel,
              all(line in r.out for line in default_text.split("\n") if "Table 1" not in line and line.strip()
                  and not line.startswith("Stick-slip")), "")


def test_overrides():
    p = paper_params()
    base = run_json("cycle --json (overrides)", ["cycle", "--json"])
    one = run_json("cycle -s friction.mu_s=0.8", ["cycle", "--json", "-s", "friction.mu_s=0.8"])
    if base and one:
        check("-s friction.mu_s=0.8 gives one case", len(one["cases"]) == 1, repr(one))
        check_json("-s friction.mu_s=0.8 equals case 2", one["cases"], [base["cases"][1]], rel=0, abs_=0)
    got = run_json("params -s section.2.length=250", ["params", "--json", "-s", "section.2.length=250"])
    p250 = paper_params(sections=[(2800.0, 0.127, 0.1086), (250.0, 0.1651, 0.0572)])
    if got:
        check_json("-s section.2.length=250: J, K, c, omega_n from Eqs. 1-6, 16", {
            k: got[k] for k in ("inertia_kg_m2", "stiffness_Nm_per_rad", "damping_Nms_per_rad",
                                "natural_frequency_rad_s")},
            {"inertia_kg_m2": p250["J"], "stiffness_Nm_per_rad": p250["K"], "damping_Nms_per_rad": p250["c"],
             "natural_frequency_rad_s": p250["wn"]})
        check("-s section.2.length=250: J up, K down", got["inertia_kg_m2"] > p["J"] and
              got["stiffness_Nm_per_rad"] < p["K"])
    got = run_json("params -s bit.wob=150e3", ["params", "--json", "-s", "bit.wob=150e3"])
    if got:
        f = 150.0 / 160.0
        check_json("-s bit.wob=150e3 scales the torques by 150/160", {
            "kinetic_torque_Nm": got["kinetic_torque_Nm"], "static_torque_Nm": got["static_torque_Nm"],
            "inertia_kg_m2": got["inertia_kg_m2"]},
            {"kinetic_torque_Nm": 5760 * f, "static_torque_Nm": [mu * 150e3 * 0.072 for mu in PAPER_MU_S],
             "inertia_kg_m2": p["J"]})
    got = run_json("params -s section.1.od/id, material", ["params", "--json", "-s", "section.1.od=0.14",
                                                           "-s", "section.1.id=0.12", "-s", "material.density=7800",
                                                           "-s", "section.2.shear_modulus=79e9"])
    if got:
        q1, q2 = 0.14 ** 4 - 0.12 ** 4, 0.1651 ** 4 - 0.0572 ** 4
        J = PI * 7800 * (2800 * q1 + 200 * q2) / 96
        K = 1 / (32 * 2800 / (PI * 80e9 * q1) + 32 * 200 / (PI * 79e9 * q2))
        check_json("-s section.1.od, section.1.id, material.density, section.2.shear_modulus", [
            got["inertia_kg_m2"], got["stiffness_Nm_per_rad"]], [J, K])
    got = run_json("params -s drive.rpm=60 -s damping.ratio=0.2", ["params", "--json", "-s", "drive.rpm=60",
                                                                   "-s", "damping.ratio=0.2"])
    if got:
        check_json("-s drive.rpm=60 -s damping.ratio=0.2", [got["table_speed_rad_s"], got["damping_Nms_per_rad"],
                                                            got["damping_ratio"]],
                   [2 * PI, 0.2 * 2 * math.sqrt(p["K"] * p["J"]), 0.2])
    got = run_json("params -s bit.radius=0.1", ["params", "--json", "-s", "bit.radius=0.1"])
    if got:
        check_json("-s bit.radius=0.1: Rbar = 2/3 R_B", [got["effective_radius_m"], got["kinetic_torque_Nm"]],
                   [0.2 / 3, 0.5 * 160e3 * 0.2 / 3])
    # the last -s of a key wins; -s applies on top of -c
    a = run_ok("-s twice", ["params", "--json", "-s", "bit.wob=1", "-s", "bit.wob=160e3"]).out
    check("the last -s of a key wins", a == run_ok("params --json", ["params", "--json"]).out)
    a = run_ok("-c paper.ini -s friction.mu_s=0.8", ["cycle", "--json", "-c", PAPER_INI, "-s", "friction.mu_s=0.8"])
    b = run_ok("-s friction.mu_s=0.8", ["cycle", "--json", "-s", "friction.mu_s=0.8"])
    check("-s applies on top of -c", a.out == b.out)
    a = run_ok("-s with spaces", ["params", "--json", "-s", "bit.wob = 150e3 "])
    b = run_ok("-s bit.wob=150e3", ["params", "--json", "-s", "bit.wob=150e3"])
    check("-s 'bit.wob = 150e3 ' (blanks around '=') is accepted", a.out == b.out)
    # torques instead of coefficients on the command line
    got = run_json("-s torques", ["cycle", "--json", "-c", LUMPED_INI, "-s", "friction.static_torque=9000",
                                  "-s", "damping.coefficient=30"])
    if got:
        pl = string_params(None, 100.0, inertia=124.7, stiffness=335.6, coefficient=30.0)
        check_json("-c lumped.ini -s friction.static_torque=9000 -s damping.coefficient=30", got,
                   {"cases": expected_cycle_json(pl, [9000.0], 5760.0, "paper"), "damping_model": "paper"})


def test_simulate():
    p = paper_params()
    arm = p["arm"]
    TK = 0.5 * arm
    TS1 = 0.85 * arm
    cyc = run_json("cycle --json (simulate)", ["cycle", "--json"])
    period = cyc["cases"][0]["period_s"] if cyc else float("nan")
    slip = cyc["cases"][0]["slip_time_s"] if cyc else float("nan")

    r = run_ok("simulate", ["simulate"])
    rows = parse_csv("simulate", r.out)
    check_csv_structure("simulate", rows, 1e-3, 20.0)
    check("simulate: starts at t = 0 at the stick->slip threshold",
          rows and rows[0][0] == 0.0 and rows[0][6] == "slip" and close(rows[0][1], -TS1 / p["K"])
          and rows[0][3] == 0.0 and close(rows[0][4], TS1), repr(rows[:1]))
    ev = csv_events(rows)
    first_stick = [e for e in ev if e[2] == "stick"][:1]
    check("simulate: the first stick begins where the bit speed is 0 (at slip_time_s)",
          first_stick and abs(first_stick[0][3][3]) <= 1e-9 and close(first_stick[0][0], slip),
          repr(first_stick[:1]))
    breaks = [e[0] for e in ev if e[1] == "stick" and e[2] == "slip"]
    check("simulate: 4 breakaways in 20 s", len(breaks) == 4, repr(breaks))
    gaps = [b - a for a, b in zip([0.0] + breaks, breaks)]
    check("simulate: breakaway to breakaway equals cycle's period_s (1e-9)",
          gaps and all(abs(g - period) <= 1e-9 for g in gaps), "%r vs %r" % (gaps, period))
    check("simulate: at each breakaway the drive torque is T_S",
          all(close(e[3][4], TS1, 1e-12, 1e-9) for e in ev if e[2] == "slip"), "")
    check("simulate: the friction torque jumps T_S -> T_K at a breakaway",
          all(close(e[3][5], TS1, 1e-12, 1e-9) and close(e[4][5], TK) for e in ev if e[2] == "slip"), "")
    check_csv_against_model("simulate case 1, first cycle", rows, p, TS1, TK, 0.0, period)
    last = rows[-1] if rows else [None]
    check("simulate: the last row is t = 20 (--duration default)", last[0] == 20.0, repr(last))

    # case 4: steady sliding, all slip, the closed form over 20 s
    r = run_ok("simulate --case 4", ["simulate", "--case", "4", "--dt", "0.01"])
    rows4 = parse_csv("simulate --case 4", r.out)
    check_csv_structure("simulate --case 4", rows4, 0.01, 20.0)
    check("simulate --case 4: slip only", set(x[6] for x in rows4) == {"slip"})
    check_csv_against_model("simulate --case 4", rows4, p, 0.70 * arm, TK, 0.0, 20.0)

    # -o FILE: the same bytes in the file, nothing on stdout, no temporary file
    d = tempfile.mkdtemp(dir=TMP)
    out = os.path.join(d, "x.csv")
    r = run(["simulate", "--duration", "5", "-o", out])
    check("simulate -o FILE: exit 0, stdout and stderr empty", r.rc == 0 and r.out == "" and r.err == "", repr(r))
    ref = run_ok("simulate --duration 5", ["simulate", "--duration", "5"]).out
    try:
        with open(out) as f:
            content = f.read()
    except OSError:
        content = None
    check("simulate -o FILE writes what stdout gets", content == ref)
    check("simulate -o FILE: no temporary file left", os.listdir(d) == ["x.csv"], repr(os.listdir(d)))
    # replacing an existing file
    r = run(["simulate", "--duration", "1", "-o", out])
    with open(out) as f:
        check("simulate -o FILE replaces an existing file", r.rc == 0 and f.read() ==
              run_ok("simulate --duration 1", ["simulate", "--duration", "1"]).out)
    check("simulate -o FILE (again): no temporary file left", os.listdir(d) == ["x.csv"], repr(os.listdir(d)))
    r = run(["simulate", "--duration", "1", "-o", "-"])
    check("simulate -o - writes to stdout", r.rc == 0 and r.out.startswith(HEADER + "\n"), repr(r))

    # --start rest
    r = run_ok("simulate --start rest", ["simulate", "--start", "rest", "--duration", "10"])
    rr = parse_csv("simulate --start rest", r.out)
    check_csv_structure("simulate --start rest", rr, 1e-3, 10.0)
    check("--start rest: begins in stick at theta_rel 0, torques 0",
          rr and rr[0][:6] == [0.0, 0.0, -p["phi"], 0.0, 0.0, 0.0] and rr[0][6] == "stick",
          repr(rr[:1]))
    t_break = TS1 / (p["K"] * p["phi"])
    evr = csv_events(rr)
    check("--start rest: the first breakaway at T_S / (K phi)",
          evr and evr[0][2] == "slip" and close(evr[0][0], t_break), repr(evr[:1]))
    br = [e[0] for e in evr if e[2] == "slip"]
    check("--start rest: then breakaways every period_s",
          len(br) >= 2 and all(abs((b - a) - period) <= 1e-9 for a, b in zip(br, br[1:])), repr(br))
    check_csv_against_model("--start rest, first cycle", rr, p, TS1, TK, br[0] if br else 0.0,
                            (br[0] + period) if br else 0.0)

    # --cycles 2
    r = run_ok("simulate --cycles 2", ["simulate", "--cycles", "2"])
    rc2 = parse_csv("simulate --cycles 2", r.out)
    check_csv_structure("simulate --cycles 2", rc2, 1e-3, ends_at_event=True)
    check("--cycles 2 stops at the second breakaway (t = 2 period)",
          rc2 and abs(rc2[-1][0] - 2 * period) <= 1e-9 and rc2[-1][6] == "stick"
          and close(rc2[-1][4], TS1, 1e-12, 1e-9), repr(rc2[-1:]))
    check("--cycles 2: one breakaway inside the run",
          len([e for e in csv_events(rc2) if e[2] == "slip"]) == 1)
    r = run_ok("simulate --cycles 2 --duration 5", ["simulate", "--cycles", "2", "--duration", "5"])
    x = parse_csv("simulate --cycles 2 --duration 5", r.out)
    check("--cycles 2 --duration 5 stops at 5 s", x and x[-1][0] == 5.0, repr(x[-1:]))
    r = run_ok("simulate --start rest --cycles 1", ["simulate", "--start", "rest", "--cycles", "1"])
    x = parse_csv("simulate --start rest --cycles 1", r.out)
    check("--start rest --cycles 1 runs breakaway to breakaway",
          x and abs(x[-1][0] - (t_break + period)) <= 1e-9, repr(x[-1:]))

    # --start state
    r = run_ok("simulate --start state", ["simulate", "--start", "state", "-s", "start.theta_rel=-20",
                                          "-s", "start.bit_speed=5", "--duration", "3"])
    xs = parse_csv("simulate --start state", r.out)
    check_csv_structure("simulate --start state", xs, 1e-3, 3.0)
    check("--start state: first row theta_rel -20, bit speed 5, slip",
          xs and xs[0][:2] == [0.0, -20.0] and close(xs[0][2], 5.0 - p["phi"], 1e-15) and xs[0][3] == 5.0
          and xs[0][6] == "slip"
          and close(xs[0][4], 20.0 * p["K"]) and close(xs[0][5], TK), repr(xs[:1]))
    if xs:
        o = Osc(p["J"], p["K"], p["c"], -20.0 + TK / p["K"], 5.0 - p["phi"])
        t = 1.0
        row = [x for x in xs if x[0] == 1.0]
        check("--start state: the slip follows the closed form",
              row and close(row[0][1], -TK / p["K"] + o.y(t), 1e-9) and close(row[0][2], o.dy(t), 1e-9),
              repr(row))
    # back-slip: twisted backwards beyond T_S, the bit turns backwards then sticks
    r = run_ok("simulate back-slip", ["simulate", "--start", "state", "-s", "start.theta_rel=40",
                                      "-s", "start.bit_speed=0", "--duration", "3", "--dt", "0.01"])
    xb = parse_csv("simulate back-slip", r.out)
    check_csv_structure("simulate back-slip", xb, 0.01, 3.0)
    ob = Osc(p["J"], p["K"], p["c"], 40.0 - TK / p["K"], -p["phi"])   # J x'' + c x' + K x - T_K = 0
    t_end = bisect(lambda t: ob.dy(t) + p["phi"], ob.ddy_zeros(1)[0], ob.ddy_zeros(2)[1])
    evb = csv_events(xb)
    check("back-slip: first phase back-slip with friction torque -T_K",
          xb and xb[0][6] == "back-slip" and close(xb[0][5], -TK), repr(xb[:1]))
    check("back-slip: ends in stick where the bit speed returns to 0 (closed form)",
          evb and evb[0][1] == "back-slip" and evb[0][2] == "stick" and close(evb[0][0], t_end, 1e-9)
          and close(evb[0][3][1], TK / p["K"] + ob.y(t_end), 1e-9), "%r vs %r" % (evb[:1], t_end))



def test_study():
    d = os.path.join(tempfile.mkdtemp(dir=TMP), "out")
    r = run(["study", "-o", d, "--duration", "5"])
    check("study -o DIR: exit 0, empty stderr", r.rc == 0 and r.err == "", repr(r))
    names = ["case1-mu_s-0.85.csv", "case2-mu_s-0.8.csv", "case3-mu_s-0.75.csv", "case4-mu_s-0.7.csv",
             "case5-mu_s-0.65.csv"]
    figures = [stem + ext for stem in ("fig2-displacement", "fig3-torque", "fig4-friction", "fig5-velocity",
                                       "fig6-phase", "summary") for ext in (".svg", ".png")]
    got = sorted(os.listdir(d)) if os.path.isdir(d) else []
    check("study -o DIR writes the 5 CSV files and the figures, nothing else", got == sorted(names + figures),
          repr(got))
    for n in names:
        check("study text output lists " + n, os.path.join(d, n) in r.out)
    for i, n in enumerate(names):
        ref = run_ok("simulate --case %d --duration 5" % (i + 1),
                     ["simulate", "--case", str(i + 1), "--duration", "5"]).out
        try:
            with open(os.path.join(d, n)) as f:
                content = f.read()
        except OSError:
            content = None
        check("study %s equals simulate --case %d" % (n, i + 1), content == ref)
    check("study text output: critical differences 0.23618 and 0.27336",
          "0.23618" in r.out and "0.27336" in r.out, r.out[-800:])

    # the default command is the study
    d2 = os.path.join(tempfile.mkdtemp(dir=TMP), "out")
    r = run(["-o", d2, "--duration", "5"])
    check("stickslip -o DIR (no command): exit 0", r.rc == 0 and r.err == "", repr(r))
    check("stickslip -o DIR (no command) writes the same files",
          os.path.isdir(d2) and sorted(os.listdir(d2)) == sorted(names + figures))

    d3 = os.path.join(tempfile.mkdtemp(dir=TMP), "out")
    js = run_json("study --json", ["study", "--json", "-o", d3, "--duration", "2", "--dt", "0.01"])
    if js:
        check("study --json: keys params, cases, critical, files",
              set(js) == {"params", "cases", "critical", "files"}, repr(sorted(js)))
        study_params = {k: v for k, v in load_golden("params.json").items() if k != "section_list"}
        check_json("study --json params equals golden/params.json (its section list is params' own)",
                   js.get("params"), study_params)
        check_json("study --json cases equal golden/cycle.json", js.get("cases"), load_golden("cycle.json")["cases"])
        crit = js.get("critical", {})
        check("study --json critical: paper, viscous-bit, kelvin-voigt", set(crit) == set(MODELS), repr(crit))
        for m in MODELS:
            k = run_json("critical " + m, ["critical", "--json", "-s", "damping.model=" + m])
            if k and m in crit:
                check_json("study --json critical." + m, crit[m],
                           {"delta_mu": k["delta_mu"], "mu_s": k["mu_s"], "delta_torque_Nm": k["delta_torque_Nm"]})
        check("study --json files", js.get("files") == [os.path.join(d3, n) for n in names], repr(js.get("files")))
        rows = []
        try:
            with open(os.path.join(d3, names[0])) as f:
                rows = parse_csv("study --dt 0.01 --duration 2", f.read())
        except OSError:
            pass
        check_csv_structure("study --dt 0.01 --duration 2", rows, 0.01, 2.0)
    # study of a torque config: files named caseN.csv
    d4 = os.path.join(tempfile.mkdtemp(dir=TMP), "out")
    js = run_json("study --json -c lumped.ini", ["study", "--json", "-c", LUMPED_INI, "-o", d4, "--duration", "1"])
    if js:
        check("study -c lumped.ini: files case1..4.csv",
              sorted(f for f in os.listdir(d4) if f.endswith(".csv")) == ["case%d.csv" % i for i in range(1, 5)],
              repr(os.listdir(d4)))
        check("study -c lumped.ini: critical delta_mu null, delta torque given",
              all(js["critical"][m]["delta_mu"] is None and js["critical"][m]["delta_torque_Nm"] > 0
                  for m in MODELS), repr(js["critical"]))


def write(path, text, mode="w"):
    with open(path, mode) as f:
        f.write(text)
    return path


def test_errors():
    d = tempfile.mkdtemp(dir=TMP)
    with open(PAPER_INI) as f:
        paper = f.read()
    plines = paper.split("\n")

    expect_error("unknown command", ["bogus"], 2, ["bogus"])
    expect_error("unknown option (no command)", ["--bogus"], 2, ["--bogus"])
    for cmd in ("study", "params", "cycle", "critical", "simulate", "keys"):
        expect_error("%s: unknown option" % cmd, [cmd, "--bogus"], 2, ["--bogus"])
        expect_error("%s: stray argument" % cmd, [cmd, "extra"], 2, ["extra"])
    for cmd, opt in (("params", "-c"), ("params", "-s"), ("cycle", "-c"), ("critical", "-s"),
                     ("simulate", "-o"), ("simulate", "--dt"), ("simulate", "--duration"), ("simulate", "--cycles"),
                     ("simulate", "--case"), ("simulate", "--start"), ("study", "-o"), ("study", "--dt"),
                     ("study", "--duration"), ("study", "-s")):
        expect_error("%s %s without its value" % (cmd, opt), [cmd, opt], 2, [opt])
    for cmd in ("params", "cycle", "critical"):
        expect_error("%s -o (not an option of it)" % cmd, [cmd, "-o", os.path.join(d, "x.json")], 2, ["-o"],
                     [os.path.join(d, "x.json")])
    expect_error("-c given twice", ["params", "-c", PAPER_INI, "-c", PAPER_INI], 2, ["-c"])

    # -s
    expect_error("-s without '='", ["params", "-s", "bit.wob"], 2, ["bit.wob"])
    expect_error("-s without a key", ["params", "-s", "=5"], 2, ["=5"])
    expect_error("-s without a section", ["params", "-s", "wob=5"], 2, ["wob"])
    expect_error("-s unknown section", ["params", "-s", "foo.bar=1"], 2, ["foo.bar"])
    expect_error("-s unknown key", ["params", "-s", "bit.bar=1"], 2, ["bit.bar"])
    expect_error("-s unknown section key", ["params", "-s", "section.1.colour=red"], 2, ["section.1.colour"])
    expect_error("-s section 0", ["params", "-s", "section.0.length=1"], 2, ["section.0.length"])
    for v in ("abc", "nan", "inf", "-inf", "1e400", "0x10", "1,5", "1.5.2", "5m"):
        expect_error("-s bit.wob=%s (not a number)" % v, ["params", "-s", "bit.wob=" + v], 2, ["bit.wob", v])
    expect_error("-s bit.wob= (empty)", ["params", "-s", "bit.wob="], 2, ["bit.wob"])
    expect_error("-s friction.mu_s list with a non-number", ["params", "-s", "friction.mu_s=0.9 abc"], 2,
                 ["friction.mu_s", "abc"])
    for key, v in (("section.1.length", "-5"), ("section.1.length", "0"), ("section.2.od", "0"),
                   ("section.2.od", "-0.1"), ("section.1.id", "-0.01"), ("material.density", "0"),
                   ("material.shear_modulus", "-1"), ("bit.radius", "0"), ("bit.wob", "-1")):
        expect_error("-s %s=%s (out of range)" % (key, v), ["params", "-s", "%s=%s" % (key, v)], 2, [key, v])
    expect_error("id = od", ["params", "-s", "section.2.id=0.1651"], 2, ["section.2.id"])
    expect_error("id > od", ["params", "-s", "section.1.od=0.1"], 2, ["section.1.id"])
    expect_error("mu_s < mu_k", ["params", "-s", "friction.mu_s=0.4"], 2, ["friction.mu_s", "0.4"])
    expect_error("mu_k above some mu_s", ["cycle", "-s", "friction.mu_k=0.7"], 2, ["friction.mu_s", "friction.mu_k"])
    expect_error("negative mu_k", ["params", "-s", "friction.mu_k=-0.1"], 2, ["friction.mu_k"])
    expect_error("negative damping ratio", ["params", "-s", "damping.ratio=-0.1"], 2, ["damping.ratio"])
    expect_error("damping ratio and coefficient", ["params", "-s", "damping.coefficient=40"], 2,
                 ["damping.ratio", "damping.coefficient"])
    expect_error("unknown damping model", ["params", "-s", "damping.model=coulomb"], 2, ["damping.model", "coulomb"])
    expect_error("zero rpm", ["params", "-s", "drive.rpm=0"], 2, ["drive.rpm"])
    expect_error("negative rpm", ["cycle", "-s", "drive.rpm=-100"], 2, ["drive.rpm"])
    expect_error("[lumped] with [section.N]", ["params", "-s", "lumped.inertia=100"], 2, ["lumped"])
    expect_error("mu_s with static_torque", ["params", "-s", "friction.static_torque=9000"], 2,
                 ["friction.mu_s", "friction.static_torque"])
    expect_error("section.3 without od and id", ["params", "-s", "section.3.length=10"], 2, ["section.3.od"])
    expect_error("static torque below kinetic", ["params", "-c", LUMPED_INI, "-s", "friction.static_torque=5000"], 2,
                 ["friction.static_torque"])

    # config files
    expect_error("config file missing", ["params", "-c", os.path.join(d, "none.ini")], 1, ["none.ini"])
    expect_error("a directory as config", ["params", "-c", d], 1, [d])
    empty = write(os.path.join(d, "empty.ini"), "")
    expect_error("empty config", ["params", "-c", empty], 2, ["empty.ini", "section.1", "missing"])
    dupkey = write(os.path.join(d, "dupkey.ini"), paper.replace("rpm = 100", "rpm = 100\nrpm = 90"))
    n = plines.index(next(l for l in plines if l.startswith("rpm"))) + 2
    expect_error("config with a duplicate key", ["params", "-c", dupkey], 2, ["drive.rpm", "dupkey.ini:%d" % n])
    dupsec = write(os.path.join(d, "dupsec.ini"), paper + "\n[bit]\nradius = 0.1\n")
    expect_error("config with a duplicate section", ["params", "-c", dupsec], 2, ["[bit]", "dupsec.ini:"])
    dupsec2 = write(os.path.join(d, "dupsec2.ini"), paper.replace("[drive]\nrpm", "[drive]\n[bit]\nrpm"))
    expect_error("config with a section repeated (different keys)", ["params", "-c", dupsec2], 2, ["bit"])
    outside = write(os.path.join(d, "outside.ini"), "stray_key = 1\n" + paper)
    expect_error("config key outside any section", ["params", "-c", outside], 2, ["stray_key", "outside.ini:1"])
    longl = write(os.path.join(d, "long.ini"), paper + "; " + "x" * 230 + "\n")
    expect_error("config line longer than 200 characters", ["params", "-c", longl], 2,
                 ["long.ini:%d" % len(plines)])
    longv = write(os.path.join(d, "longv.ini"), paper.replace("name = drill pipe", "name = " + "p" * 201))
    expect_error("config value line longer than 200 characters", ["params", "-c", longv], 2, ["longv.ini:"])
    nul = write(os.path.join(d, "nul.ini"), paper.encode() + b"\x00\x01\x02garbage\n", "wb")
    expect_error("config with a NUL byte", ["params", "-c", nul], 2, ["nul.ini", "NUL"])
    garbage = write(os.path.join(d, "garbage.ini"), bytes(range(1, 256)) * 3, "wb")
    expect_error("config of binary garbage", ["params", "-c", garbage], 2, ["garbage.ini"])
    gap = write(os.path.join(d, "gap.ini"), paper.replace("[section.2]", "[section.3]"))
    expect_error("config with a gap in the section numbers", ["params", "-c", gap], 2, ["section.2"])
    both = write(os.path.join(d, "both.ini"), paper + "\n[lumped]\ninertia = 124.7\nstiffness = 335.6\n")
    expect_error("config with [lumped] and [section.1]", ["params", "-c", both], 2, ["lumped", "section"])
    norpm = write(os.path.join(d, "norpm.ini"), "\n".join(l for l in plines if not l.startswith("rpm")))
    expect_error("config lacking drive.rpm", ["params", "-c", norpm], 2, ["drive.rpm"])
    nowob = write(os.path.join(d, "nowob.ini"), "\n".join(l for l in plines if not l.startswith("wob")))
    expect_error("config lacking bit.wob", ["cycle", "-c", nowob], 2, ["bit.wob"])
    noid = write(os.path.join(d, "noid.ini"), paper.replace("id = 0.0572", ""))
    expect_error("config lacking section.2.id", ["params", "-c", noid], 2, ["section.2.id"])
    nodamp = write(os.path.join(d, "nodamp.ini"), paper.replace("ratio = 0.1", ""))
    expect_error("config lacking damping", ["params", "-c", nodamp], 2, ["damping.ratio"])
    badv = write(os.path.join(d, "badv.ini"), paper.replace("rpm = 100", "rpm = 1,5"))
    expect_error("config with a comma decimal", ["params", "-c", badv], 2, ["drive.rpm", "1,5", "badv.ini:%d" % (n - 1)])
    badk = write(os.path.join(d, "badk.ini"), paper.replace("[bit]", "[bit]\ndiameter = 0.2"))
    expect_error("config with an unknown key", ["params", "-c", badk], 2, ["bit.diameter"])
    bads = write(os.path.join(d, "bads.ini"), paper + "\n[motor]\npower = 1\n")
    expect_error("config with an unknown section", ["params", "-c", bads], 2, ["motor.power"])
    notini = write(os.path.join(d, "notini.ini"), paper + "\nthis is not ini\n")
    expect_error("config with a line that is not INI", ["params", "-c", notini], 2, ["notini.ini:"])
    lumped_sec = write(os.path.join(d, "lumped1.ini"), "[lumped]\ninertia = 1\n[drive]\nrpm = 1\n")
    expect_error("[lumped] without stiffness", ["params", "-c", lumped_sec], 2, ["lumped.stiffness"])

    # simulate's options (with -o FILE: no file, no temporary file)
    out = os.path.join(d, "sim.csv")
    so = ["simulate", "-o", out]
    expect_error("simulate --dt larger than --duration", so + ["--dt", "2", "--duration", "1"], 2, ["--dt"],
                 [out], [d])
    expect_error("simulate --dt 1e-12 (too many rows)", so + ["--dt", "1e-12"], 2, ["--dt"], [out], [d])
    expect_error("simulate --dt 0", so + ["--dt", "0"], 2, ["--dt"], [out], [d])
    expect_error("simulate --dt abc", so + ["--dt", "abc"], 2, ["--dt", "abc"], [out], [d])
    expect_error("simulate --duration -1", so + ["--duration", "-1"], 2, ["--duration"], [out], [d])
    expect_error("simulate --case 0", so + ["--case", "0"], 2, ["--case"], [out], [d])
    expect_error("simulate --case 6", so + ["--case", "6"], 2, ["--case", "6"], [out], [d])
    expect_error("simulate --case 1.5", so + ["--case", "1.5"], 2, ["--case"], [out], [d])
    expect_error("simulate --cycles -1", so + ["--cycles", "-1"], 2, ["--cycles"], [out], [d])
    expect_error("simulate --cycles 1.5", so + ["--cycles", "1.5"], 2, ["--cycles"], [out], [d])
    expect_error("simulate --start bogus", so + ["--start", "bogus"], 2, ["bogus"], [out], [d])
    expect_error("simulate --start state without start.*", so + ["--start", "state"], 2, ["start.theta_rel"],
                 [out], [d])
    expect_error("simulate --start state without start.bit_speed",
                 so + ["--start", "state", "-s", "start.theta_rel=-20"], 2, ["start.bit_speed"], [out], [d])
    expect_error("simulate --start state without start.theta_rel",
                 so + ["--start", "state", "-s", "start.bit_speed=1"], 2, ["start.theta_rel"], [out], [d])
    expect_error("simulate -s start.theta_rel=nan", so + ["--start", "state", "-s", "start.theta_rel=nan",
                                                          "-s", "start.bit_speed=0"], 2, ["start.theta_rel"],
                 [out], [d])
    expect_error("simulate --json", so + ["--json"], 2, ["--json"], [out], [d])
    expect_error("simulate with a bad -s", so + ["-s", "bit.wob=abc"], 2, ["bit.wob"], [out], [d])
    expect_error("simulate -c missing", so + ["-c", os.path.join(d, "none.ini")], 1, ["none.ini"], [out], [d])

    # output that cannot be written
    expect_error("simulate -o into a missing directory", ["simulate", "-o", "/nonexistent/dir/x.csv"], 1,
                 ["/nonexistent/dir/x.csv"])
    expect_error("simulate -o a directory", ["simulate", "-o", d], 1, [d], clean_dirs=[d])
    if os.path.exists("/dev/full"):
        expect_error("simulate -o /dev/full", ["simulate", "--duration", "2", "-o", "/dev/full"], 1, ["/dev/full"])
        check("/dev/full is still a character device", stat.S_ISCHR(os.stat("/dev/full").st_mode))
        for args in (["simulate", "--duration", "2"], ["cycle", "--json"], ["params"], ["critical"]):
            r = run(args, stdout_path="/dev/full")
            check("%s > /dev/full: exit 1 and one error line" % " ".join(args),
                  r.rc == 1 and one_error_line(r.err), repr(r))
    sd = os.path.join(d, "study")
    expect_error("study -o into a missing directory", ["study", "-o", "/nonexistent/dir/out"], 1,
                 ["/nonexistent/dir/out"])
    reg = write(os.path.join(d, "regular"), "keep me\n")
    expect_error("study -o an existing regular file", ["study", "-o", reg, "--duration", "1"], 1, [reg], clean_dirs=[d])
    with open(reg) as f:
        check("study -o FILE leaves the file unchanged", f.read() == "keep me\n")
    expect_error("study with a bad -s", ["study", "-o", sd, "-s", "bit.wob=abc"], 2, ["bit.wob"], [sd])
    expect_error("study --dt 1e-12", ["study", "-o", sd, "--dt", "1e-12"], 2, ["--dt"], [sd])
    expect_error("study --duration 0", ["study", "-o", sd, "--duration", "0"], 2, ["--duration"], [sd])
    expect_error("study --dt larger than --duration", ["study", "-o", sd, "--dt", "2", "--duration", "1"], 2,
                 ["--dt"], [sd])
    check("no temporary files left in the test folder", not tmp_leftovers(d), repr(tmp_leftovers(d)))


def comma_locale():
    """Environment for a comma-decimal locale: an installed one, else one built with
    localedef in the temporary folder, else LC_NUMERIC=de_DE.UTF-8 regardless."""
    probe = "import locale; locale.setlocale(locale.LC_ALL, ''); print(locale.localeconv()['decimal_point'])"

    def decimal_point(env):
        e = dict(BASE_ENV)
        e.update(env)
        try:
            p = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, env=e, timeout=10)
            return p.stdout.strip()
        except (OSError, subprocess.TimeoutExpired):
            return None
    try:
        names = subprocess.run(["locale", "-a"], capture_output=True, text=True, timeout=10).stdout.split()
    except (OSError, subprocess.TimeoutExpired):
        names = []
    for name in names:
        if re.match(r"^(de_DE|fr_FR|it_IT|es_ES|nl_NL|pt_BR|ru_RU|pl_PL)\.(utf8|UTF-8)$", name):
            if decimal_point({"LC_ALL": name}) == ",":
                return {"LC_ALL": name}
    locdir = os.path.join(TMP, "locale")
    try:
        os.makedirs(locdir, exist_ok=True)
        subprocess.run(["localedef", "-i", "de_DE", "-f", "UTF-8", os.path.join(locdir, "de_DE.UTF-8")],
                       capture_output=True, timeout=30)
    except (OSError, subprocess.TimeoutExpired):
        pass
    env = {"LOCPATH": locdir, "LC_ALL": "de_DE.UTF-8"}
    if decimal_point(env) == ",":
        return env
    return {"LC_NUMERIC": "de_DE.UTF-8"}


def test_locale():
    env = comma_locale()
    for args in (["cycle", "--json"], ["params", "--json"], ["critical", "--json"], ["params"], ["cycle"],
                 ["simulate", "--duration", "3", "--dt", "0.01"], ["cycle", "--json", "-c", PAPER_INI],
                 ["params", "--json", "-s", "friction.mu_s=0.8 0.75", "-s", "bit.wob=150.5e3"],
                 ["keys"]):
        a = run_ok(" ".join(args) + " (C locale)", args)
        b = run_ok(" ".join(args) + " (%s)" % env, args, env=env)
        check("%s: identical output under %s" % (" ".join(args), env), a.out == b.out and a.out != "")
    expect_error("-s bit.wob=1,5 under a comma locale", ["params", "-s", "bit.wob=1,5"], 2, ["bit.wob", "1,5"],
                 env=env)


def test_version_help():
    r = run_ok("--version", ["--version"])
    m = re.match(r"^stickslip (\d+\.\d+\.\d+\S*) \(revision (\S+)\)\n$", r.out)
    check("--version prints 'stickslip <version> (revision <something>)'", m is not None, repr(r.out))
    try:
        with open(os.path.join(SRC, "CMakeLists.txt")) as f:
            pv = re.search(r"project\(\s*stickslip\s+VERSION\s+([0-9.]+)", f.read())
    except OSError:
        pv = None
    if m and pv:
        check("--version matches the project's VERSION", m.group(1) == pv.group(1), "%s vs %s" % (m.group(1),
                                                                                                  pv.group(1)))
    common = ["-c FILE", "-s SECTION.KEY=VALUE", "--json", "--help"]
    wants = {
        None: ["study", "params", "cycle", "critical", "simulate", "keys", "--version"] + common,
        "study": ["-o DIR", "--duration", "--dt"] + common,
        "params": common,
        "cycle": common,
        "critical": common,
        "simulate": ["--duration", "--dt", "--cycles", "--start", "--case", "-o FILE", "-c FILE",
                     "-s SECTION.KEY=VALUE"],
        "keys": ["keys"],
    }
    for cmd, needles in wants.items():
        for flag in ("--help", "-h"):
            args = ([cmd] if cmd else []) + [flag]
            r = run_ok(" ".join(args), args)
            miss = [n for n in needles if n not in r.out]
            check("%s: usage and its options %s" % (" ".join(args), "" if not miss else miss),
                  r.out.startswith("usage: stickslip") and not miss, r.out[:200])
    r = run_ok("help", ["help"])
    check("'stickslip help' is --help", r.out == run_ok("--help", ["--help"]).out)
    r = run_ok("keys", ["keys"])
    keys = ["material.density", "material.shear_modulus", "section.N.length", "section.N.od", "section.N.id",
            "section.N.name", "bit.radius", "bit.wob", "drive.rpm", "friction.mu_s", "friction.mu_k",
            "friction.static_torque", "friction.kinetic_torque", "damping.ratio", "damping.coefficient",
            "damping.model", "lumped.inertia", "lumped.stiffness", "start.theta_rel", "start.bit_speed"]
    miss = [k for k in keys if k not in r.out]
    check("keys lists every configuration key", not miss, repr(miss))


def test_regressions():
    """Behaviours fixed after the first review of the CLI (each was a bug)."""
    d = os.path.join(TMP, "regressions")
    os.makedirs(d, exist_ok=True)
    # The first error in a config file is the one reported, at its own line.
    g = write(os.path.join(d, "syntax-first.ini"), "garbage line\n[drive]\nrpm = abc\n")
    expect_error("syntax error before a bad value", ["params", "-c", g], 2, [g + ":1:", "not an INI line"])
    g = write(os.path.join(d, "dup-first.ini"), "[drive]\nrpm = 1\nrpm = 2\n[bit]\nwob = -5\n")
    expect_error("duplicate key before a bad value", ["params", "-c", g], 2, [g + ":3:", "given twice"])
    # A repeated section is found however many sections come before it.
    text = "".join("[section.%d]\nlength = 10\nod = 0.2\nid = 0.1\n" % i for i in range(1, 71))
    text += "[section.70]\nname = again\n[drive]\nrpm = 100\n"
    g = write(os.path.join(d, "dup-70.ini"), text)
    expect_error("repeated [section.70] after 69 others", ["params", "-c", g], 2, ["[section.70] appears twice"])
    # Help and version report write errors.
    for args in (["--help"], ["--version"], ["params", "--help"], ["simulate", "--help"], ["keys", "--help"]):
        r = run(args, stdout_path="/dev/full")
        check("%s > /dev/full: exit 1 and one error line" % " ".join(args), r.rc == 1 and one_error_line(r.err),
              repr(r))
    # Cycles that never end are an input error, before anything is written.
    out = os.path.join(d, "never.csv")
    expect_error("simulate --cycles on a case that never sticks", ["simulate", "--case", "4", "--cycles", "1", "-o", out],
                 2, ["--cycles", "--duration"], [out], [d])
    expect_error("simulate --cycles 1e12 (too many rows)", ["simulate", "--cycles", "1e12", "-o", out], 2,
                 ["--cycles", "rows"], [out], [d])
    # simulate writes CSV: its help does not offer --json.
    r = run(["simulate", "--help"])
    check("simulate --help does not offer --json", r.rc == 0 and "--json" not in r.out.replace("not --json", ""), r.out)
    # A subnormal value is the nearest double, not an error; zero from 1e-400 is.
    r = run(["params", "--json", "-s", "friction.mu_k=1e-310", "-s", "friction.mu_s=1e-310"])
    check("mu_k = 1e-310 is accepted", r.rc == 0, repr(r))
    expect_error("mu_k = 1e-400 underflows", ["params", "-s", "friction.mu_k=1e-400"], 2, ["friction.mu_k"])
    expect_error("a bad finite-range value says 'finite'", ["params", "-s", "start.theta_rel=abc"], 2,
                 ["start.theta_rel", "finite number"])


def test_critical_param():
    """critical --param KEY agrees with `cycle` just either side of the value it
    reports, for every numeric key of the paper's case (issue 4)."""
    keys = ["friction.mu_s", "friction.mu_k", "drive.rpm", "bit.wob", "bit.radius", "damping.ratio",
            "section.1.length", "section.1.od", "section.1.id", "section.2.length", "section.2.od",
            "material.density", "material.shear_modulus"]
    for key in keys:
        r = run(["critical", "--param", key, "--json"])
        ok = r.rc == 0
        check("critical --param %s runs" % key, ok, repr(r))
        if not ok:
            continue
        doc = json.loads(r.out)
        items = doc if isinstance(doc, list) else [doc]
        for item in items:
            check("critical --param %s names its key" % key, item.get("param") == key, repr(item))
            v = item.get("value")
            if v is None:
                continue
            sides = {}
            for label, f in (("below", 1 - 1e-9), ("above", 1 + 1e-9)):
                c = run(["cycle", "--json", "-s", "%s=%.17g" % (key, v * f)] +
                        (["-s", "friction.mu_s=0.85"] if key != "friction.mu_s" else []))
                sides[label] = json.loads(c.out)["cases"][0]["stick_slip"] if c.rc == 0 else None
            want_above = item["stick_slip_above"]
            check("critical --param %s = %.12g: cycle sticks %s it" % (key, v, "above" if want_above else "below"),
                  sides["above"] == want_above and sides["below"] == (not want_above), repr(sides))
    # the paper's own numbers through --param
    r = run(["critical", "--param", "friction.mu_s", "--json"])
    check("--param friction.mu_s = mu_K + 0.23618 (Sect. 4, MODEL.md)",
          r.rc == 0 and abs(json.loads(r.out)["value"] - 0.73618) < 5e-6, r.out)
    r = run(["critical", "--param", "friction.mu_s", "--json", "-s", "damping.model=kelvin-voigt"])
    check("--param friction.mu_s, kelvin-voigt = mu_K + 0.27336", r.rc == 0 and abs(json.loads(r.out)["value"] - 0.77336) < 5e-6, r.out)
    # errors
    expect_error("--param of an unknown key", ["critical", "--param", "bit.wobb"], 2, ["bit.wobb"])
    expect_error("--param of a text key", ["critical", "--param", "damping.model"], 2, ["damping.model"])
    expect_error("--param with a bad range", ["critical", "--param", "drive.rpm", "--range", "10"], 2, ["--range"])
    expect_error("--param with a reversed range", ["critical", "--param", "drive.rpm", "--range", "10:1"], 2, ["--range"])
    expect_error("--range without --param", ["critical", "--range", "1:10"], 2, ["--range"])
    expect_error("--param of a key with no value", ["critical", "--param", "section.1.density"], 2,
                 ["section.1.density", "--range"])


def test_map():
    """stickslip map (issue 4): cells agree with single `cycle` runs, the exact
    boundary from `critical --param` separates the cells, errors are clean."""
    d = os.path.join(TMP, "map")
    os.makedirs(d, exist_ok=True)
    out = os.path.join(d, "map.csv")
    r = run(["map", "--x", "friction.mu_s=0.55:1.0:10", "--y", "drive.rpm=40:160:7", "-o", out, "--quiet"])
    check("map runs", r.rc == 0 and r.out == "", repr(r))
    if r.rc != 0:
        return
    with open(out) as f:
        lines = f.read().splitlines()
    check("map header", lines[0] == "friction.mu_s,drive.rpm,stick_slip,period_s,stick_fraction,"
          "peak_bit_speed_rad_s,torque_range_Nm,ssi", lines[0])
    check("map has one row per cell", len(lines) == 1 + 70, len(lines))
    rows = [l.split(",") for l in lines[1:]]
    by_rpm = {}
    for k, row in enumerate(rows):
        mu, rpm = float(row[0]), float(row[1])
        by_rpm.setdefault(rpm, []).append((mu, row))
        if k % 5 != 2:  # every fifth cell against a single cycle run
            continue
        c = run(["cycle", "--json", "-s", "friction.mu_s=%s" % row[0], "-s", "drive.rpm=%s" % row[1]])
        case = json.loads(c.out)["cases"][0]
        phi = rpm * 2 * math.pi / 60
        ok = int(row[2]) == int(case["stick_slip"])
        if case["stick_slip"]:
            ok = ok and close(float(row[3]), case["period_s"]) and \
                close(float(row[4]), case["stick_time_s"] / case["period_s"]) and \
                close(float(row[5]), case["peak_bit_speed_rad_s"]) and \
                close(float(row[6]), case["drive_torque_max_Nm"] - case["drive_torque_min_Nm"]) and \
                close(float(row[7]), case["peak_bit_speed_rad_s"] / (2 * phi))
        else:
            ok = ok and row[3] == "" and close(float(row[5]), phi) and float(row[6]) == 0 and float(row[7]) == 0
        check("map cell mu_s=%s rpm=%s agrees with cycle" % (row[0], row[1]), ok, repr((row, case)))
        if case["stick_slip"]:
            # The same computation written by two printers that both round-trip
            # (the map's CSV, cycle's JSON): the same doubles, to the last bit.
            check("map cell mu_s=%s rpm=%s: period and peak read back as cycle's JSON doubles" % (row[0], row[1]),
                  float(row[3]) == case["period_s"] and float(row[5]) == case["peak_bit_speed_rad_s"],
                  repr((row[3], case["period_s"], row[5], case["peak_bit_speed_rad_s"])))
    for rpm, cells in by_rpm.items():
        c = run(["critical", "--param", "friction.mu_s", "--json", "-s", "drive.rpm=%r" % rpm])
        crit = json.loads(c.out)["value"]
        wrong = [mu for mu, row in cells if int(row[2]) != (1 if mu > crit else 0)]
        check("the exact boundary mu_s* = %.6f separates the cells at %g rpm" % (crit, rpm), not wrong, repr(wrong))
    # invalid cells have empty fields, the run still succeeds
    r = run(["map", "--x", "friction.mu_s=0.3:0.9:4", "--y", "drive.rpm=50:100:2", "--quiet"])
    rows = [l.split(",") for l in r.out.splitlines()[1:]]
    check("cells with mu_s < mu_k are empty", r.rc == 0 and all(
        (row[2] == "") == (float(row[0]) < 0.5) for row in rows), repr(r.out[:300]))
    for name, args, needles in (
            ("map without --y", ["map", "--x", "drive.rpm=1:2:3"], ["--y"]),
            ("map with a bad axis", ["map", "--x", "drive.rpm=1:2", "--y", "bit.wob=1:2:3"], ["--x"]),
            ("map with N = 0", ["map", "--x", "drive.rpm=1:2:0", "--y", "bit.wob=1:2:3"], ["--x"]),
            ("map with an unknown key", ["map", "--x", "drive.rpmm=1:2:3", "--y", "bit.wob=1:2:3"], ["drive.rpmm"]),
            ("map with the same key twice", ["map", "--x", "drive.rpm=1:2:3", "--y", "drive.rpm=1:2:3"], ["drive.rpm"]),
            ("map with LO > HI", ["map", "--x", "drive.rpm=2:1:3", "--y", "bit.wob=1:2:3"], ["--x"]),
            ("map --json", ["map", "--json", "--x", "drive.rpm=1:2:3", "--y", "bit.wob=1:2:3"], ["--json"])):
        expect_error(name, args + ["-o", os.path.join(d, "bad.csv")], 2, needles, [os.path.join(d, "bad.csv")], [d])
    # the heat map: a PNG of the documented size, the CSV unchanged by --image
    img = os.path.join(d, "map.png")
    out2 = os.path.join(d, "map2.csv")
    r = run(["map", "--x", "friction.mu_s=0.55:1.0:10", "--y", "drive.rpm=40:160:7", "-o", out2, "--quiet",
             "--image", img])
    ok = r.rc == 0 and os.path.exists(img)
    if ok:
        with open(img, "rb") as f:
            head = f.read(24)
        ok = head[:8] == b"\x89PNG\r\n\x1a\n" and struct.unpack(">II", head[16:24]) == (1000, 760)
        with open(out, "rb") as f1, open(out2, "rb") as f2:
            check("map --image leaves the CSV as it was", f1.read() == f2.read())
    check("map --image writes a 1000x760 PNG", ok, repr(r))
    expect_error("map --image with an unknown extension", ["map", "--x", "drive.rpm=50:60:2", "--y",
                 "bit.wob=1e5:2e5:2", "--image", os.path.join(d, "m.gif")], 2, ["--image"])
    expect_error("map --field unknown", ["map", "--x", "drive.rpm=50:60:2", "--y", "bit.wob=1e5:2e5:2",
                 "--field", "colour"], 2, ["--field"])
    expect_error("map into a missing folder", ["map", "--x", "drive.rpm=50:60:2", "--y", "bit.wob=1e5:2e5:2",
                                               "-o", "/nonexistent/m.csv"], 1, ["/nonexistent/m.csv"])


def main():
    global TMP, BASE_ENV
    check("the binary exists", os.access(BIN, os.X_OK), BIN)
    check("golden files exist", all(os.path.exists(os.path.join(GOLDEN, g)) for g in (
        "params.json", "cycle.json", "critical.json", "critical-kelvin-voigt.json", "cycle-torques.json")))
    BASE_ENV = {k: v for k, v in os.environ.items() if not (k.startswith("LC_") or k in ("LANG", "LANGUAGE"))}
    with tempfile.TemporaryDirectory(prefix="stickslip-cli-") as tmp:
        TMP = tmp
        for t in (test_golden_and_model, test_config_files, test_overrides, test_simulate, test_study,
                  test_errors, test_locale, test_version_help, test_regressions,
                  test_critical_param, test_map):
            try:
                t()
            except Exception as exc:  # a crash in one group must not hide the others
                import traceback
                check(t.__name__ + " ran to its end", False,
                      "%s: %s" % (type(exc).__name__, traceback.format_exc().strip().split("\n")[-3:]))
        stray = [f for f in os.listdir(tmp) if f not in ("locale", "regressions", "map") and not f.startswith("tmp")]
        check("nothing written into the working folder", not stray, repr(stray))
    print("%d passed, %d failed" % (passed, failed))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
