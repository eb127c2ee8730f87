"""pytest fixtures of the Python package's tests: the CLI to compare with
(STICKSLIP_CLI, set by tests/CMakeLists.txt; else build/stickslip), the
source tree (examples), and the comparison helpers: the CLI's JSON read with
the standard json module (numbers as the doubles they print) and its CSV
with empty fields as NaN."""
import csv
import io
import json
import math
import os
import subprocess

import pytest

SOURCE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


@pytest.fixture(scope="session")
def cli():
    path = os.environ.get("STICKSLIP_CLI") or os.path.join(SOURCE, "build", "stickslip")
    if not os.path.exists(path):
        pytest.skip("no stickslip program to compare with (STICKSLIP_CLI)")

    def run(*args, check=True):
        p = subprocess.run([path, *args], stdin=subprocess.DEVNULL, capture_output=True, text=True)
        if check and p.returncode != 0:
            raise AssertionError("stickslip %s: exit %d: %s" % (" ".join(args), p.returncode, p.stderr))
        return p

    return run


@pytest.fixture(scope="session")
def cli_json(cli):
    return lambda *args: json.loads(cli(*args, "--json").stdout)


@pytest.fixture(scope="session")
def cli_csv(cli):
    """The CSV of a command as (header, rows), numbers as floats (empty: NaN), text kept."""
    def run(*args):
        text = cli(*args).stdout
        r = list(csv.reader(io.StringIO(text)))
        return r[0], [[_cell(v) for v in row] for row in r[1:]]
    return run


def _cell(v):
    if v == "":
        return math.nan
    try:
        return float(v)
    except ValueError:
        return v


def example(name):
    return os.path.join(SOURCE, "examples", name)


def same(a, b):
    """Equal bit for bit as doubles (NaN equal to NaN), or as other values."""
    if isinstance(a, float) and isinstance(b, float):
        return (math.isnan(a) and math.isnan(b)) or a == b
    return a == b
