"""The package's own behaviour: Config's keys and values, errors raised with
the library's message (the same text the CLI prints), the arrays' dtypes and
shapes, threads running at once giving the results of one thread, and no
memory growth over 10^5 calls (the process's peak RSS and tracemalloc)."""
import copy
import resource
import threading
import tracemalloc

import numpy as np
import pytest

import stickslip
from conftest import example


# ---- Config ----

def test_config_values_by_kind():
    c = stickslip.Config.default()
    assert isinstance(c["drive.rpm"], float)
    assert isinstance(c["friction.mu_s"], list) and len(c["friction.mu_s"]) == len(c.params()["static_torque_Nm"])
    assert isinstance(c["damping.model"], str)
    c.set("drive.rpm", 60)
    assert c["drive.rpm"] == 60.0
    c["friction.mu_s"] = [0.9, 0.7]
    assert c["friction.mu_s"] == [0.9, 0.7]
    assert len(stickslip.cycle(c)) == 2
    c.set("damping.model", "kelvin-voigt")
    assert c["damping.model"] == "kelvin-voigt"
    assert stickslip.Config()["bit.wob"] is None  # nothing set, no default
    assert "bit.wob" not in stickslip.Config() and "bit.wob" in stickslip.Config.default()
    with pytest.raises(KeyError):
        c["no.such_key"]


def test_config_list_value_is_the_mu_s_of_each_case():
    c = stickslip.Config.from_file(example("paper.ini"))
    assert [case["mu_s"] for case in stickslip.cycle(c)] == c["friction.mu_s"]


def test_config_from_file_takes_any_path():
    import pathlib
    ref = stickslip.Config.from_file(example("paper.ini")).params()
    assert stickslip.Config.from_file(pathlib.Path(example("paper.ini"))).params() == ref
    assert stickslip.Config.from_file(example("paper.ini").encode()).params() == ref


def test_config_copy_is_independent():
    a = stickslip.Config.default()
    for b in (a.copy(), copy.copy(a), copy.deepcopy(a)):
        assert type(b) is stickslip.Config
        b.set("drive.rpm", 33)
        assert a["drive.rpm"] != 33.0 and b["drive.rpm"] == 33.0


def test_config_to_ini_reads_back():
    a = stickslip.Config.default().set("drive.rpm", 61.123456789)
    b = stickslip.Config.from_string(a.to_ini())
    assert b.params() == a.params() and stickslip.cycle(b) == stickslip.cycle(a)


# ---- errors ----

def test_errors_are_the_library_messages(cli):
    c = stickslip.Config.default()
    with pytest.raises(stickslip.InputError) as e:
        c.set("drive.rpm", -5)
    assert e.value.key == "drive.rpm" and e.value.status == -1
    assert str(e.value) in cli("params", "-s", "drive.rpm=-5", check=False).stderr
    bad = stickslip.Config.default().set("friction.mu_k", 0.9)
    with pytest.raises(stickslip.InputError) as e:
        stickslip.cycle(bad)
    p = cli("cycle", "-s", "friction.mu_k=0.9", check=False)
    assert p.returncode == 2 and str(e.value) in p.stderr
    with pytest.raises(stickslip.InputError, match="unknown"):
        c.set("nope.key", 1)


def test_solver_error_is_the_library_message(cli):
    """CVODE asked for more accuracy than doubles hold fails at once: SolverError, the CLI's exit 1."""
    sets = {"string.model": "lumped", "string.elements": "3", "solver.method": "cvode", "solver.rtol": "1e-300",
            "solver.atol": "1e-300"}
    cfg = stickslip.Config.default()
    args = []
    for k, v in sets.items():
        cfg.set(k, v)
        args += ["-s", "%s=%s" % (k, v)]
    with pytest.raises(stickslip.SolverError) as e:
        stickslip.simulate(cfg, duration=1)
    p = cli("simulate", *args, "--duration", "1", "-o", "/dev/null", check=False)
    assert p.returncode == 1 and str(e.value) in p.stderr and "CVODE" in str(e.value)


def test_error_classes():
    assert issubclass(stickslip.InputError, stickslip.Error) and issubclass(stickslip.InputError, ValueError)
    assert issubclass(stickslip.SolverError, stickslip.Error) and issubclass(stickslip.SolverError, RuntimeError)


def test_file_and_text_errors():
    with pytest.raises(stickslip.InputError, match="cannot read"):
        stickslip.Config.from_file("/nonexistent/stickslip.ini")
    with pytest.raises(stickslip.InputError, match=r"my\.ini:2:"):
        stickslip.Config.from_string("[drive]\nrpm = x\n", "my.ini")
    with pytest.raises(stickslip.InputError):
        stickslip.Config.from_string("[drive]\nrpm = 1\0")


def test_argument_errors():
    c = stickslip.Config.default()
    with pytest.raises(stickslip.InputError, match="case 5"):
        stickslip.simulate(c, case=5)
    with pytest.raises(stickslip.InputError, match="dt"):
        stickslip.simulate(c, dt=0)
    with pytest.raises(stickslip.InputError, match="start"):
        stickslip.simulate(c, start="later")
    with pytest.raises(stickslip.InputError, match="same key"):
        stickslip.map(c, x=("drive.rpm", 1, 2, 2), y=("drive.rpm", 1, 2, 2))
    with pytest.raises(stickslip.InputError, match="not a numeric key"):
        stickslip.map(c, x=("damping.model", 1, 2, 2), y=("drive.rpm", 1, 2, 2))
    with pytest.raises(stickslip.InputError, match="LO must be below HI"):
        stickslip.map(c, x=("friction.mu_s", 1, 0.5, 3), y=("drive.rpm", 1, 2, 2))
    with pytest.raises(stickslip.InputError, match="numeric key"):
        stickslip.critical(c, param="damping.model")
    with pytest.raises(stickslip.InputError, match="duration"):
        stickslip.cycle(c, duration=10)
    with pytest.raises(TypeError):
        stickslip.cycle("not a config")


# ---- dtypes and shapes ----

def test_simulate_dtype_and_shape():
    c = stickslip.Config.default()
    s = stickslip.simulate(c, duration=2, dt=0.01)
    assert s.dtype.names == stickslip.PENDULUM_COLUMNS + ("phase",)
    assert all(s.dtype[n] == np.float64 for n in stickslip.PENDULUM_COLUMNS) and s.dtype["phase"] == np.int8
    assert s.ndim == 1 and s["t_s"][0] == 0.0 and s["t_s"][-1] == 2.0 and s.flags.writeable
    lumped = stickslip.Config.default().set("string.model", "lumped").set("string.elements", 3)
    s = stickslip.simulate(lumped, duration=1, dt=0.1)
    assert s.dtype.names == stickslip.STRING_COLUMNS + ("phase",)


def test_map_dtypes_and_shapes():
    m = stickslip.map(stickslip.Config.default(), x=("friction.mu_s", 0.5, 1, 7), y=("drive.rpm", 20, 200, 5))
    assert m["x"].shape == (7,) and m["y"].shape == (5,)
    for name in stickslip.MAP_FIELDS:
        assert m[name].shape == (5, 7) and m[name].dtype == np.float64
    assert m["verdict"].dtype == np.int8 and m["valid"].dtype == np.bool_ and m["model"] == "pendulum"
    one = stickslip.map(stickslip.Config.default(), x=("friction.mu_s", 0.8, 0.8, 1), y=("drive.rpm", 20, 200, 2))
    assert one["ssi"].shape == (2, 1)


# ---- threads ----

def test_threads_give_the_results_of_one_thread():
    cfgs = [stickslip.Config.default().set("drive.rpm", 40 + 10 * i) for i in range(4)]
    lumped = stickslip.Config.default().set("string.model", "lumped").set("string.elements", 6)

    def work(c):
        return (stickslip.cycle(c), stickslip.critical(c), stickslip.simulate(c, duration=10).tobytes(),
                stickslip.map(c, x=("friction.mu_s", 0.5, 1, 30), y=("damping.ratio", 0.02, 0.3, 20))["ssi"].tobytes(),
                stickslip.cycle(lumped))

    serial = [work(c) for c in cfgs]
    results = [None] * 8

    def run(i):
        results[i] = work(cfgs[i % 4])

    threads = [threading.Thread(target=run, args=(i,)) for i in range(8)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for i in range(8):
        assert results[i] == serial[i % 4]


@pytest.mark.parametrize("model", ["pendulum", "lumped"])
def test_map_threads_give_the_map_of_one_thread(model):
    """map(threads=N) shares the cells among N threads: every plane the same bytes as with one."""
    c = stickslip.Config.default()
    if model == "lumped":
        c.set("string.model", "lumped").set("string.elements", 4)
        axes = dict(x=("friction.mu_s", 0.5, 1, 5), y=("drive.rpm", 20, 200, 3))
    else:
        axes = dict(x=("friction.mu_s", 0.3, 1, 90), y=("damping.ratio", 0.02, 0.3, 70))  # invalid cells too
    one = stickslip.map(c, threads=1, **axes)
    for n in (2, 3, 16):
        m = stickslip.map(c, threads=n, **axes)
        for k in stickslip.MAP_FIELDS + ("verdict",):
            assert m[k].tobytes() == one[k].tobytes(), (n, k)
        assert m["invalid"] == one["invalid"]
    with pytest.raises(stickslip.InputError, match="threads"):
        stickslip.map(c, threads=0, **axes)


def test_config_changed_while_another_thread_computes():
    """A computation works on a copy: setting keys meanwhile changes nothing of its result."""
    c = stickslip.Config.default()
    ref = stickslip.map(c, x=("friction.mu_s", 0.5, 1, 60), y=("drive.rpm", 20, 200, 40))["ssi"].tobytes()
    out = []
    t = threading.Thread(target=lambda: out.append(
        stickslip.map(c, x=("friction.mu_s", 0.5, 1, 60), y=("drive.rpm", 20, 200, 40))["ssi"].tobytes()))
    t.start()
    for i in range(200):
        c.set("drive.rpm", 50 + i % 7)
    t.join()
    assert out[0] == ref


# ---- memory ----

def _rss_kib():
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss


def test_no_leak_over_1e5_calls():
    """10^5 calls through every kind of result and an error, after a warm-up: the process's RSS grows by
    less than 4 MiB (a C leak of 40 bytes a call would pass it), and Python's own allocations left over
    between call 10^4 and call 10^5 are below 256 KiB (under 3 bytes a call; a leaked object is 16 or
    more). tracemalloc compares two points of one session: CPython's own tables (the dict of interned
    strings, resized now and then as the result dicts' keys come and go) are there at both."""
    base = stickslip.Config.default().set("friction.mu_s", 0.8)

    def calls(n):
        for i in range(n):
            k = i % 10
            if k < 5:
                stickslip.cycle(base)
            elif k == 5:
                base.params()
            elif k == 6:
                stickslip.simulate(base, duration=0.05, dt=0.01)
            elif k == 7:
                c = stickslip.Config.default()
                c["drive.rpm"] = 50.0 + i % 13
                c["friction.mu_s"]
            elif k == 8:
                stickslip.map(base, x=("friction.mu_s", 0.6, 0.9, 2), y=("drive.rpm", 50, 60, 2))
            else:
                try:
                    base.set("drive.rpm", -1)
                except stickslip.InputError:
                    pass

    calls(5000)
    rss0 = _rss_kib()
    tracemalloc.start()
    calls(10000)
    at_1e4, _ = tracemalloc.get_traced_memory()
    calls(90000)
    at_1e5, _ = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    grown = _rss_kib() - rss0
    print("1e5 calls: RSS grew by %d KiB; Python allocations %+d bytes from call 1e4 to 1e5" % (grown, at_1e5 - at_1e4))
    assert grown < 4 * 1024, "RSS grew by %d KiB over 1e5 calls" % grown
    assert at_1e5 - at_1e4 < 256 * 1024, "Python allocations grew by %d bytes over 9e4 calls" % (at_1e5 - at_1e4)
