#!/usr/bin/env python3
"""What the program loads at start-up (issue 10 §2); no timing.

usage: test_startup.py STICKSLIP_BINARY

Checks, through the dynamic loader's own report (LD_DEBUG=libs):
  - the commands that draw nothing (--version, params, cycle, critical,
    simulate, keys, map and drive without --image, and the lumped string's
    cycle)
    load none of PLplot, SUNDIALS, LAPACK, BLAS, the Fortran run-time,
    UDUNITS-2, expat or libxml2 (issue 12: values with units work without
    loading them; WITSML loads libxml2 when it reads a file, and then does);
  - plot, map --image, drive --image and the study load PLplot through the plotting module
    (stickslip-plot.so) and still write their figures;
  - a copy of the program without the module still runs every other
    command, and those that draw fail with exit status 1 and one
    "stickslip: " line naming the module, before any work (no file written).

Prints one line per failed check and a last line "N passed, M failed";
exits non-zero if any check failed. Every output goes to a temporary
directory.
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile

HEAVY = re.compile(r"lib(plplot|sundials_|lapack|blas|gfortran|quadmath|cairo|freetype|udunits2|expat|xml2|icu)"
                   r"[^/\s]*\.so")
passed = failed = 0


def check(ok, what):
    global passed, failed
    if ok:
        passed += 1
    else:
        failed += 1
        print("FAIL: " + what)


def run(args, cwd, debug=True):
    env = dict(os.environ)
    if debug:
        env["LD_DEBUG"] = "libs"
    return subprocess.run(args, cwd=cwd, env=env, stdin=subprocess.DEVNULL, capture_output=True, text=True,
                          timeout=300)


def loaded(stderr):
    """Shared objects the loader initialised (LD_DEBUG=libs: 'calling init: PATH')."""
    return sorted(set(m.group(1) for m in re.finditer(r"calling init: (\S+)", stderr)))


def main():
    prog = os.path.abspath(sys.argv[1])
    with tempfile.TemporaryDirectory() as tmp:
        plain = [
            ["--version"], ["params"], ["cycle"], ["critical"], ["critical", "--json"],
            ["simulate", "--duration", "1", "-o", "sim.csv"], ["keys"],
            ["map", "--x", "friction.mu_s=0.5:1:4", "--y", "drive.rpm=20:200:3", "--quiet", "-o", "map.csv"],
            ["cycle", "--model", "lumped", "--elements", "2", "--duration", "1"],
            ["plot", "--help"], ["drive"],
        ]
        for args in plain:
            r = run([prog] + args, tmp)
            libs = loaded(r.stderr)
            heavy = [lib for lib in libs if HEAVY.search(lib)]
            check(r.returncode == 0, "%s: exit %d" % (" ".join(args), r.returncode))
            check(libs != [], "%s: LD_DEBUG=libs reported nothing" % " ".join(args))
            check(heavy == [], "%s loads %s" % (" ".join(args), ", ".join(heavy)))
            check(not any("stickslip-plot" in lib for lib in libs), "%s loads the plotting module" % " ".join(args))

        # values with units need no library loaded; a WITSML config loads libxml2, and only it
        src = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
        r = run([prog, "params", "-s", "section.1.length=9186 ft", "-s", "drive.rpm=10 rad/s"], tmp)
        libs = loaded(r.stderr)
        check(r.returncode == 0 and not [lib for lib in libs if HEAVY.search(lib)],
              "params with units: exit %d, loads %s" % (r.returncode, [lib for lib in libs if HEAVY.search(lib)]))
        r = run([prog, "params", "-c", os.path.join(src, "examples", "rig-witsml.ini")], tmp)
        libs = loaded(r.stderr)
        check(r.returncode == 0 and any("libxml2" in lib for lib in libs),
              "params of a WITSML config: exit %d, libxml2 loaded: %s" % (r.returncode, any("libxml2" in l for l in libs)))

        drawing = [
            (["plot", "--what", "phase", "-o", "phase.svg"], "phase.svg"),
            (["map", "--x", "friction.mu_s=0.5:1:4", "--y", "drive.rpm=20:200:3", "--quiet", "-o", "map2.csv",
              "--image", "map.png"], "map.png"),
            (["study", "--duration", "2", "-o", "study"], "study/summary.svg"),
            (["drive", "--image", "drive.svg"], "drive.svg"),
        ]
        for args, out in drawing:
            r = run([prog] + args, tmp)
            libs = loaded(r.stderr)
            check(r.returncode == 0, "%s: exit %d" % (" ".join(args), r.returncode))
            check(any("libplplot" in lib for lib in libs), "%s does not load PLplot" % " ".join(args))
            check(any(lib.endswith("/stickslip-plot.so") for lib in libs),
                  "%s does not load the plotting module" % " ".join(args))
            check(os.path.isfile(os.path.join(tmp, out)) and os.path.getsize(os.path.join(tmp, out)) > 1000,
                  "%s: no %s" % (" ".join(args), out))

        # the program without its module
        lone = os.path.join(tmp, "lone")
        os.mkdir(lone)
        shutil.copy2(prog, lone)
        lone_prog = os.path.join(lone, os.path.basename(prog))
        r = run([lone_prog, "cycle"], lone, debug=False)
        check(r.returncode == 0 and "0.85" in r.stdout, "cycle without the module: exit %d" % r.returncode)
        for args, out in drawing:
            r = run([lone_prog] + args, lone, debug=False)
            lines = r.stderr.splitlines()
            check(r.returncode == 1, "%s without the module: exit %d, expected 1" % (" ".join(args), r.returncode))
            check(len(lines) == 1 and lines[0].startswith("stickslip: ") and "plotting module" in lines[0]
                  and "stickslip-plot.so" in lines[0],
                  "%s without the module: stderr %r" % (" ".join(args), r.stderr))
            check(r.stdout == "", "%s without the module wrote to stdout" % " ".join(args))
            check(os.listdir(lone) == [os.path.basename(prog)],
                  "%s without the module left %s" % (" ".join(args), os.listdir(lone)))
    print("%d passed, %d failed" % (passed, failed))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
