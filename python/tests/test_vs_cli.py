"""Every function of the package against the CLI on the same configuration:
params, cycle and critical against their --json output, simulate and map
against their CSV (which the CLI prints so that it reads back as the same
double), for the paper's case, random cases and each string model. The
values compared are the CLI's; nothing here is a hard-coded result."""
import math
import random

import numpy as np
import pytest

import stickslip
from conftest import example, same


def assert_same(py, ref, where="$"):
    """py equal to the CLI's parsed JSON: the same keys, the same doubles (None for null)."""
    if isinstance(ref, dict):
        assert isinstance(py, dict), where
        assert set(py) == set(ref), "%s: keys %s vs %s" % (where, sorted(py), sorted(ref))
        for k in ref:
            assert_same(py[k], ref[k], where + "." + k)
    elif isinstance(ref, list):
        assert isinstance(py, list) and len(py) == len(ref), where
        for i, (a, b) in enumerate(zip(py, ref)):
            assert_same(a, b, "%s[%d]" % (where, i))
    elif isinstance(ref, bool) or ref is None or isinstance(ref, str):
        assert py == ref and type(py) is type(ref), "%s: %r vs %r" % (where, py, ref)
    else:
        assert isinstance(py, (int, float)) and not isinstance(py, bool), where
        assert float(py) == float(ref), "%s: %r vs %r" % (where, py, ref)


# ---- configurations: (CLI arguments, Config) pairs ----

def paper():
    return [], stickslip.Config.default()


def random_cases(n, seed):
    """Random pendulum cases: friction lists, speed, damping, weight on bit."""
    rng = random.Random(seed)
    out = []
    for _ in range(n):
        mu_k = round(rng.uniform(0.2, 0.6), 3)
        mus = sorted({round(mu_k + rng.uniform(0.0, 0.6), 4) for _ in range(rng.randint(1, 4))}, reverse=True)
        sets = {"friction.mu_k": mu_k, "friction.mu_s": " ".join(repr(m) for m in mus),
                "drive.rpm": round(rng.uniform(20, 200), 2), "damping.ratio": round(rng.uniform(0.01, 0.5), 3),
                "bit.wob": round(rng.uniform(5e4, 2e5), 1)}
        if rng.random() < 0.5:
            sets["damping.model"] = rng.choice(["paper", "kelvin-voigt", "viscous-bit"])
        args, cfg = [], stickslip.Config.default()
        for k in ("friction.mu_k", "friction.mu_s", "drive.rpm", "damping.ratio", "bit.wob", "damping.model"):
            if k in sets:
                args += ["-s", "%s=%s" % (k, sets[k])]
                cfg.set(k, sets[k] if isinstance(sets[k], (str, float)) else float(sets[k]))
        out.append((args, cfg))
    return out


def random_lumped(n, seed):
    """Random lumped strings: elements, speed, friction, damping ratio, drive mode."""
    rng = random.Random(seed)
    out = []
    for _ in range(n):
        sets = [("string.model", "lumped"), ("string.elements", str(rng.randint(2, 8))),
                ("drive.rpm", repr(round(rng.uniform(30, 150), 2))), ("friction.mu_s", repr(round(rng.uniform(0.55, 1.0), 3))),
                ("damping.ratio", repr(round(rng.uniform(0.02, 0.3), 3)))]
        if rng.random() < 0.5:
            sets += [("drive.mode", "pi"), ("drive.inertia", repr(round(rng.uniform(300, 900), 1)))]
        args, cfg = [], stickslip.Config.default()
        for k, v in sets:
            args += ["-s", "%s=%s" % (k, v)]
            cfg.set(k, v)
        out.append((args, cfg))
    return out


def lumped():
    args = ["-s", "string.model=lumped", "-s", "string.elements=10"]
    cfg = stickslip.Config.default().set("string.model", "lumped").set("string.elements", 10)
    return args, cfg


def distributed():
    args = ["-c", example("deviated-well.ini"), "-s", "string.cell_length=50"]
    cfg = stickslip.Config.from_file(example("deviated-well.ini")).set("string.cell_length", 50)
    return args, cfg


CASES = [paper()] + random_cases(6, 16)
MODELS = [paper(), lumped(), distributed()]
IDS = ["paper"] + ["random%d" % i for i in range(6)]


# ---- params and cycle ----

@pytest.mark.parametrize("args,cfg", CASES + MODELS[1:], ids=IDS + ["lumped", "distributed"])
def test_params_as_cli_json(cli_json, args, cfg):
    assert_same(cfg.params(), cli_json("params", *args))
    assert_same(stickslip.params(cfg), cli_json("params", *args))


@pytest.mark.parametrize("args,cfg", CASES + MODELS[1:], ids=IDS + ["lumped", "distributed"])
def test_cycle_as_cli_json(cli_json, args, cfg):
    ref = cli_json("cycle", *args)
    assert_same(stickslip.cycle(cfg), ref["cases"])
    assert_same(stickslip.cycle(cfg, report=True), ref)


@pytest.mark.parametrize("args,cfg", random_lumped(4, 11), ids=["lumped%d" % i for i in range(4)])
def test_random_lumped_as_cli(cli_json, cli_csv, args, cfg):
    assert_same(cfg.params(), cli_json("params", *args))
    assert_same(stickslip.cycle(cfg, report=True), cli_json("cycle", *args))
    assert_history(stickslip.simulate(cfg, duration=5, dt=0.01), *cli_csv("simulate", *args, "--duration", "5", "--dt", "0.01"))


@pytest.mark.parametrize("args,cfg", MODELS[1:], ids=["lumped", "distributed"])
def test_cycle_window_as_cli_json(cli_json, args, cfg):
    ref = cli_json("cycle", *args, "--duration", "8", "--settle", "3")
    assert_same(stickslip.cycle(cfg, duration=8, settle=3, report=True), ref)


def test_cycle_from_file_as_cli_json(cli_json):
    for name in ("paper.ini", "lumped.ini", "three-sections.ini"):
        ref = cli_json("cycle", "-c", example(name))
        assert_same(stickslip.cycle(stickslip.Config.from_file(example(name)), report=True), ref)


def test_lugre_as_cli(cli_json, cli_csv):
    """examples/lugre.ini (friction.law = lugre on the lumped string, CVODE): params, cycle, simulate."""
    args = ["-c", example("lugre.ini")]
    cfg = stickslip.Config.from_file(example("lugre.ini"))
    assert_same(cfg.params(), cli_json("params", *args))
    assert "lugre_stiffness_Nm_per_rad" in cfg.params()["lumped"]
    assert_history(stickslip.simulate(cfg, duration=3, dt=0.01), *cli_csv("simulate", *args, "--duration", "3", "--dt", "0.01"))


def test_cycle_reproduces_table1_columns(cli_json):
    """The paper's case: the CLI's slip, stick and period per case, as floats."""
    rows = stickslip.cycle(stickslip.Config.default())
    ref = cli_json("cycle")["cases"]
    for r, c in zip(rows, ref):
        assert (r["slip_time_s"], r["stick_time_s"], r["period_s"]) == (c["slip_time_s"], c["stick_time_s"], c["period_s"])


# ---- critical ----

@pytest.mark.parametrize("args,cfg", CASES, ids=IDS)
def test_critical_as_cli_json(cli_json, args, cfg):
    assert_same(stickslip.critical(cfg), cli_json("critical", *args))


@pytest.mark.parametrize("param", ["drive.rpm", "damping.ratio", "bit.wob", "section.2.length"])
def test_critical_param_as_cli_json(cli_json, param):
    ref = cli_json("critical", "--param", param)
    py = stickslip.critical(stickslip.Config.default(), param=param)
    assert_same(py, ref if isinstance(ref, list) else [ref])


def test_critical_param_range_points_case(cli_json):
    ref = cli_json("critical", "--param", "drive.rpm", "--range", "30:400", "--points", "50", "--case", "2")
    py = stickslip.critical(stickslip.Config.default(), param="drive.rpm", range=(30, 400), points=50, case=1)
    assert_same(py, ref if isinstance(ref, list) else [ref])


def test_critical_lumped_as_cli_json(cli_json):
    args = ["-s", "string.model=lumped", "-s", "string.elements=4"]
    cfg = stickslip.Config.default().set("string.model", "lumped").set("string.elements", 4)
    ref = cli_json("critical", *args)
    assert_same(stickslip.critical(cfg), ref if isinstance(ref, list) else [ref])


def test_critical_distributed_param_as_cli_json(cli_json):
    args, cfg = distributed()
    ref = cli_json("critical", *args, "--param", "drive.rpm", "--points", "5", "--range", "40:160")
    py = stickslip.critical(cfg, param="drive.rpm", points=5, range=(40, 160))
    assert_same(py, ref if isinstance(ref, list) else [ref])


# ---- simulate ----

def assert_history(arr, header, rows):
    names = [n for n in arr.dtype.names if n != "phase"]
    assert names == header[:-1] and header[-1] == "phase"
    assert len(arr) == len(rows)
    ref = np.array([r[:-1] for r in rows], dtype=float)
    for k, n in enumerate(names):
        a, b = arr[n], ref[:, k]
        assert np.array_equal(a, b, equal_nan=True), n
    assert [stickslip.PHASES[p] for p in arr["phase"].tolist()] == [r[-1] for r in rows]


@pytest.mark.parametrize("args,cfg", CASES[:4], ids=IDS[:4])
def test_simulate_as_cli_csv(cli_csv, args, cfg):
    header, rows = cli_csv("simulate", *args, "--duration", "12", "--dt", "0.01", "--case", "1")
    assert_history(stickslip.simulate(cfg, duration=12, dt=0.01, case=0), header, rows)


def test_simulate_defaults_case_start_cycles(cli_csv):
    cfg = stickslip.Config.default()
    assert_history(stickslip.simulate(cfg), *cli_csv("simulate"))
    assert_history(stickslip.simulate(cfg, case=2, start="rest", duration=5), *cli_csv("simulate", "--case", "3", "--start", "rest", "--duration", "5"))
    assert_history(stickslip.simulate(cfg, cycles=2, dt=0.005), *cli_csv("simulate", "--cycles", "2", "--dt", "0.005"))


def test_simulate_lumped_as_cli_csv(cli_csv):
    args, cfg = lumped()
    header, rows = cli_csv("simulate", *args, "--duration", "6", "--dt", "0.01")
    assert_history(stickslip.simulate(cfg, duration=6, dt=0.01), header, rows)
    pi = ["-s", "drive.mode=pi", "-s", "drive.inertia=500"]
    cfg_pi = cfg.copy().set("drive.mode", "pi").set("drive.inertia", 500)
    assert_history(stickslip.simulate(cfg_pi, duration=4, dt=0.02), *cli_csv("simulate", *args, *pi, "--duration", "4", "--dt", "0.02"))


def test_simulate_distributed_as_cli_csv(cli_csv):
    args, cfg = distributed()
    header, rows = cli_csv("simulate", *args, "--duration", "3", "--dt", "0.01")
    assert_history(stickslip.simulate(cfg, duration=3, dt=0.01), header, rows)


# ---- map ----

MAP_COLUMNS = ["stick_slip", "period_s", "stick_fraction", "peak_bit_speed_rad_s", "torque_range_Nm", "ssi"]


def assert_map(m, header, rows, string_model):
    nx, ny = len(m["x"]), len(m["y"])
    assert len(rows) == nx * ny
    assert header[2:8] == MAP_COLUMNS
    cells = np.array([r[:8] for r in rows], dtype=float).reshape(ny, nx, 8)
    assert np.array_equal(m["x"], cells[0, :, 0]) and np.array_equal(m["y"], cells[:, 0, 1])
    for k, name in enumerate(MAP_COLUMNS):
        assert np.array_equal(m[name], cells[:, :, 2 + k], equal_nan=True), name
    if string_model:
        verdicts = [r[9] for r in rows]
        names = [stickslip.VERDICTS[v] if v >= 0 else math.nan for v in m["verdict"].ravel().tolist()]
        for a, b, valid in zip(names, verdicts, m["valid"].ravel().tolist()):
            assert (a == b) if valid and isinstance(b, str) else True
        k = np.array([r[10] for r in rows], dtype=float).reshape(ny, nx)
        assert np.array_equal(m["cycle_breakaways"], k, equal_nan=True)


@pytest.mark.parametrize("args,cfg", CASES[:3], ids=IDS[:3])
def test_map_as_cli_csv(cli_csv, args, cfg):
    header, rows = cli_csv("map", *args, "--x", "friction.mu_s=0.5:1:40", "--y", "drive.rpm=20:200:30", "--quiet")
    m = stickslip.map(cfg, x=("friction.mu_s", 0.5, 1, 40), y=("drive.rpm", 20, 200, 30))
    assert_map(m, header, rows, False)


def test_map_general_path_and_invalid_cells(cli_csv):
    """Keys that are not patched (damping.ratio) and cells with mu_s below mu_k (invalid)."""
    cfg = stickslip.Config.default()
    header, rows = cli_csv("map", "--x", "damping.ratio=0.01:0.4:12", "--y", "friction.mu_s=0.3:1:9", "--quiet")
    m = stickslip.map(cfg, x=("damping.ratio", 0.01, 0.4, 12), y=("friction.mu_s", 0.3, 1, 9))
    assert_map(m, header, rows, False)
    assert m["invalid"] > 0 and m["invalid"] == int((~m["valid"]).sum())


def test_map_lumped_as_cli_csv(cli_csv):
    args = ["-s", "string.model=lumped", "-s", "string.elements=4"]
    cfg = stickslip.Config.default().set("string.model", "lumped").set("string.elements", 4)
    header, rows = cli_csv("map", *args, "--x", "friction.mu_s=0.5:1:4", "--y", "drive.rpm=20:200:3", "--quiet")
    assert_map(stickslip.map(cfg, x=("friction.mu_s", 0.5, 1, 4), y=("drive.rpm", 20, 200, 3)), header, rows, True)


def test_map_distributed_as_cli_csv(cli_csv):
    args, cfg = distributed()
    header, rows = cli_csv("map", *args, "--x", "drive.rpm=40:160:3", "--y", "contact.mu_s=0.3:0.5:2", "--quiet")
    assert_map(stickslip.map(cfg, x=("drive.rpm", 40, 160, 3), y=("contact.mu_s", 0.3, 0.5, 2)), header, rows, True)
