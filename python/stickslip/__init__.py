"""stickslip: exact torsional stick-slip of drill strings, from Python.

The project's C library behind a small API with NumPy arrays out: a
Config (the paper's case, an INI file or text, keys set one by one), and
the CLI's computations on it -- cycle, simulate, critical, map, params --
for every string model (string.model = pendulum, lumped,
distributed). Every number is the double the CLI's JSON or CSV holds: the
extension (stickslip._core, the CPython C API) makes the same library calls.
Computations release the GIL, so threads run them in parallel. Errors of
the library raise InputError or SolverError with its message. docs/python.md
has the details.
"""
import math as _math
import os as _os

import numpy as _np

from . import _core
from ._core import Error, InputError, SolverError

__all__ = ["Config", "cycle", "simulate", "critical", "map", "params", "Error", "InputError", "SolverError",
           "VERDICTS", "PHASES", "PENDULUM_COLUMNS", "STRING_COLUMNS", "MODELS"]
__version__ = _core.version

VERDICTS, PHASES = _core.names()
"""VERDICTS[code]: a string model's verdict names (map's "verdict" plane holds the code; -1: a pendulum cell
or a window, -2: an invalid cell). PHASES[code]: the phase names of simulate's "phase" column."""
MODELS = ("pendulum", "lumped", "distributed")
PENDULUM_COLUMNS = ("t_s", "theta_rel_rad", "omega_rel_rad_s", "bit_speed_rad_s", "drive_torque_Nm",
                    "friction_torque_Nm")
STRING_COLUMNS = ("t_s", "bit_angle_rad", "bit_speed_rad_s", "bit_torque_Nm", "friction_torque_Nm",
                  "drive_speed_rad_s", "set_point_rad_s", "drive_torque_Nm", "surface_torque_Nm", "twist_rad")
MAP_FIELDS = ("stick_slip", "period_s", "stick_fraction", "peak_bit_speed_rad_s", "torque_range_Nm", "ssi",
              "cycle_breakaways")

_NUMBER, _LIST, _NAME, _TEXT = 0, 1, 2, 3


class Config(_core.Config):
    """A configuration: keys "section.name" as in the INI files (stickslip keys lists them).

    Config() is empty (the library's defaults); Config.default() is the paper's case.
    """

    @classmethod
    def default(cls):
        """The embedded paper case (Sect. 3.1), as the CLI uses without -c."""
        c = cls()
        c.load_paper()
        return c

    @classmethod
    def from_file(cls, path):
        """An INI config file: a str, bytes or os.PathLike path (files it names by relative paths are
        beside it)."""
        c = cls()
        c.load_file(_os.fspath(path))
        return c

    @classmethod
    def from_string(cls, text, name=None):
        """INI text; name stands for the file in messages and relative paths."""
        c = cls()
        c.load_string(text, name)
        return c

    def set(self, key, value):
        """Set key: a number, a sequence of numbers (list keys such as friction.mu_s) or text.

        Numbers go in as their doubles (set_number); text is read as the config file reads it.
        Returns self, so that calls chain.
        """
        if isinstance(value, bool):
            raise TypeError("%s: a bool is not a value (use a number or text)" % key)
        if isinstance(value, (int, float, _np.integer, _np.floating)):
            self.set_number(key, float(value))
        elif isinstance(value, str):
            self.set_text(key, value)
        else:
            values = [float(v) for v in value]
            if not values:
                raise InputError("%s: an empty list" % key)
            self.set_text(key, " ".join(repr(v) for v in values))
        return self

    def __getitem__(self, key):
        """A key's value: float (a number), list of floats (a list key), str (a name or text), or None
        when it has no value. KeyError for no such key."""
        kind = _core.Config.kind(key)
        if kind is None:
            raise KeyError(key)
        if kind == _NUMBER:
            return self.number(key)
        if kind == _LIST:
            if self.number(key) is None:
                return None
            return _list_value(self.to_ini(), key)
        return self.name_value(key)

    def __setitem__(self, key, value):
        self.set(key, value)

    def __contains__(self, key):
        return _core.Config.kind(key) is not None and self.is_set(key)

    def params(self):
        """The resolved equivalents, as `stickslip params --json` (a dict)."""
        return _core.params(self)

    def __repr__(self):
        return "<stickslip.Config string.model=%s>" % (self.name_value("string.model") or "pendulum")


def _list_value(ini, key):
    """A list key's numbers from the config's INI text (which holds them to 17 digits)."""
    section, _, name = key.rpartition(".")
    current = None
    for line in ini.splitlines():
        line = line.strip()
        if line.startswith("[") and line.endswith("]"):
            current = line[1:-1].strip()
        elif "=" in line and current is not None:
            k, _, v = line.partition("=")
            if k.strip() == name and (current == section or current.replace(" ", ".") == section):
                return [float(t) for t in v.split(";")[0].split()]
    return None


def _config(cfg):
    if not isinstance(cfg, _core.Config):
        raise TypeError("expected a stickslip.Config, got %s" % type(cfg).__name__)
    return cfg


def params(cfg):
    """The resolved equivalents of cfg, as `stickslip params --json`."""
    return _core.params(_config(cfg))


def cycle(cfg, duration=None, settle=None, report=False):
    """The stick-slip cycle of each friction case, as `stickslip cycle --json`: a list of dicts.

    The pendulum: Table 1's slip, stick, period and more per case. The lumped and distributed strings:
    each case's verdict from rest, or with duration/settle (or run.duration/run.settle) a window.
    report=True returns the whole JSON object (model, measure, ... and "cases").
    """
    root = _core.cycle(_config(cfg), _nan(duration), _nan(settle))
    return root if report else root["cases"]


def simulate(cfg, duration=None, dt=1e-3, case=0, cycles=0, start="paper"):
    """A time history of friction case `case` (0: the first; the CLI's --case 1) as a NumPy structured
    array: the columns of `stickslip simulate` (SI), float64, and "phase" (int8, PHASES names it).

    The pendulum: PENDULUM_COLUMNS, start "paper" (the breakaway), "rest" or "state", duration 20 s
    or `cycles` breakaway-to-breakaway cycles. The lumped and distributed strings: STRING_COLUMNS from
    rest (set_point_rad_s NaN for a torque drive); the distributed string samples its wave grid.
    """
    if isinstance(case, bool) or not isinstance(case, (int, _np.integer)):
        raise TypeError("case: an int (0: the first friction case)")
    model, buf = _core.simulate(_config(cfg), _nan(duration), float(dt), int(case), float(cycles), str(start))
    names = PENDULUM_COLUMNS if model == 0 else STRING_COLUMNS
    dtype = _np.dtype([(n, "<f8") for n in names] + [("phase", "i1")])
    return _np.frombuffer(buf, dtype=dtype)


def critical(cfg, param=None, range=None, points=None, case=0):
    """Where stick-slip begins, as `stickslip critical --json`.

    Without param (the pendulum): a dict with the critical friction difference (delta_mu, mu_s,
    delta_torque_Nm, static_torque_Nm, stick_slip_possible, damping_model); the lumped string scans
    friction.mu_s as the CLI does. With param="drive.rpm" (any numeric key): a list of dicts {param,
    value, stick_slip_above} (or {param, value, verdict} for undecided/irregular grid points; one
    {param, value: None, stick_slip_above: None, stick_slip} when there is no boundary), found on a
    grid over range=(lo, hi) (default the key's value /1000 to *1000; string models /10 to *10) of
    `points` points (default 601; string models 41), refined to adjacent doubles.
    """
    lo = hi = _math.nan
    if range is not None:
        lo, hi = (float(v) for v in range)
    if param is None and (range is not None or points is not None or case != 0):
        raise InputError("critical: range, points and case need param=KEY")
    result = _core.critical(_config(cfg), param, lo, hi, _nan(points), int(case))
    return result


def map(cfg, x, y, case=0, threads=None):
    """A stability map over two keys, as `stickslip map` (its CSV's columns as 2-D arrays).

    x, y: (key, lo, hi, n), n points from lo to hi inclusive. Returns a dict: "x" and "y" (the axis
    values, 1-D), and arrays of shape (len(y), len(x)), float64 with NaN where the CSV's field is
    empty: stick_slip (1, 0), period_s, stick_fraction, peak_bit_speed_rad_s, torque_range_Nm, ssi,
    cycle_breakaways (string models' proven cycles); "verdict" (int8: VERDICTS code, -1 pendulum or
    window, -2 invalid cell), "valid" (bool), "model" and "invalid" (the count of invalid cells).
    threads: how many threads share the cells (default: the CPUs this process may use, as the CLI's
    OpenMP map); the result is the same for any number.
    """
    if threads is None:
        threads = _cpus()
    xk, xlo, xhi, xn = _axis("x", x)
    yk, ylo, yhi, yn = _axis("y", y)
    model, xs, ys, planes, verdict, invalid = _core.map(_config(cfg), xk, xlo, xhi, xn, yk, ylo, yhi, yn, int(case),
                                                            int(threads))
    shape = (len(ys), len(xs))
    data = _np.frombuffer(planes, dtype="<f8").reshape((len(MAP_FIELDS),) + shape)
    v = _np.frombuffer(verdict, dtype="i1").reshape(shape)
    out = {"x": _np.array(xs), "y": _np.array(ys), "x_key": xk, "y_key": yk, "model": MODELS[model],
           "invalid": invalid, "verdict": v, "valid": v != -2}
    for i, name in enumerate(MAP_FIELDS):
        out[name] = data[i]
    return out


def _axis(name, a):
    try:
        key, lo, hi, n = a
    except (TypeError, ValueError):
        raise InputError("%s: expected (KEY, LO, HI, N)" % name) from None
    if isinstance(n, bool) or float(n) != int(n):
        raise InputError("%s: N must be a whole number from 1 to 1e6" % name)
    return str(key), float(lo), float(hi), int(n)


def _cpus():
    try:
        return max(1, len(_os.sched_getaffinity(0)))
    except (AttributeError, OSError):
        return _os.cpu_count() or 1


def _nan(v):
    return _math.nan if v is None else float(v)
