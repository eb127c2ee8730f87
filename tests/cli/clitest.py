"""
What the lumped string's CLI tests share (tests/cli/test_verdict.py,
test_map_verdict.py): the program under test from argv, a check counter and
its closing line "N passed, M failed", and a run helper that checks the exit
status and returns standard output.
"""
import os
import subprocess
import sys

BIN = os.path.abspath(sys.argv[1])
SRC = os.path.abspath(sys.argv[2]) if len(sys.argv) > 2 else ""
_count = {"passed": 0, "failed": 0}


def check(cond, what):
    if cond:
        _count["passed"] += 1
    else:
        _count["failed"] += 1
        print("FAIL:", what)


def run(*args):
    p = subprocess.run([BIN, *args], stdin=subprocess.DEVNULL, capture_output=True, text=True)
    check(p.returncode == 0, f"{args}: exit {p.returncode}: {p.stderr.strip()}")
    return p.stdout


def finish():
    print(f"{_count['passed']} passed, {_count['failed']} failed")
    sys.exit(1 if _count["failed"] else 0)
