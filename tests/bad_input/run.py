#!/usr/bin/env python3
"""The bad-input suite: malformed configs and command lines, as data.

usage: run.py STICKSLIP_BINARY SOURCE_DIR [-v] [-k SUBSTRING] [--cases FILE]

-v lists every case that passes, -k runs only the cases whose name holds
SUBSTRING, --cases reads another case file (to test this runner). Every case of tests/bad_input/cases.txt (the format is described at its top)
runs the binary once, in a fresh temporary folder {TMP} that is also its
working folder and its TMPDIR, and must give:
  - the case's exit status (2 usage or input error, 1 I/O failure), not a
    signal and not a timeout;
  - exactly one line on stderr, valid UTF-8 without control characters,
    starting "stickslip: " and holding every substring the case names;
  - nothing on stdout (unless the case sends stdout to a file or device);
  - no partial output: no new file anywhere in {TMP} (unless the case allows
    it), no *.tmp-* or stickslip-plot-* file even then, files present before
    unchanged, and every path the case lists as absent absent;
  - /dev/full still a character device (a device is written in place, never
    replaced).
Then a locale group: valid commands under a comma-decimal locale (an installed
one, else one built with localedef into a temporary LOCPATH) must print and
write exactly what they do in the C locale.

Prints one line per failed check ("FAIL: case: what"), one per skipped case
("SKIP: case: why"), and last "N passed, M failed" (cases and locale checks);
exits 1 if anything failed. Python 3 standard library only.
"""
import hashlib
import os
import re
import shlex
import shutil
import stat
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
CASES = os.path.join(HERE, "cases.txt")
TIMEOUT = 120  # seconds per run; generous for the sanitizer build

passed = failed = skipped = 0
verbose = False


def report(name, problems):
    global passed, failed
    if problems:
        failed += 1
        for p in problems:
            print(("FAIL: %s: %s" % (name, p)).replace("\n", "\\n")[:1500], flush=True)
    else:
        passed += 1
        if verbose:
            print("ok: " + name, flush=True)


def skip(name, why):
    global skipped
    skipped += 1
    print("SKIP: %s: %s" % (name, why), flush=True)


# ---------------------------------------------------------------- cases.txt

FIELDS = {"run", "exit", "stderr", "stdout", "absent", "new-files", "setup", "skip-if-root", "locale", "timeout"}


def parse_cases(path):
    """Blocks that start with 'case: NAME', one 'field: value' per line."""
    cases, cur = [], None
    with open(path, encoding="utf-8") as f:
        for n, raw in enumerate(f, 1):
            line = raw.rstrip("\n")
            if not line.strip() or line.lstrip().startswith("#"):
                continue
            m = re.match(r"^\s*([a-z-]+):\s?(.*)$", line)
            if not m:
                raise SystemExit("%s:%d: expected 'field: value'" % (path, n))
            key, value = m.group(1), m.group(2).strip()
            if key == "case":
                cur = {"name": value, "file": os.path.basename(path), "line": n, "setup": []}
                cases.append(cur)
                continue
            if cur is None or key not in FIELDS:
                raise SystemExit("%s:%d: unknown field '%s' (or no 'case:' before it)" % (path, n, key))
            if key == "setup":
                cur["setup"].append(value)
            elif key in cur:
                raise SystemExit("%s:%d: '%s' given twice in case '%s'" % (path, n, key, cur["name"]))
            else:
                cur[key] = value
    names = set()
    for c in cases:
        for need in ("run", "exit", "stderr"):
            if need not in c:
                raise SystemExit("%s:%d: case '%s' has no '%s:'" % (path, c["line"], c["name"], need))
        if c["name"] in names:
            raise SystemExit("%s:%d: case name '%s' used twice" % (path, c["line"], c["name"]))
        names.add(c["name"])
    return cases


def expand(text, places):
    """shlex words with {CFG} {CSV} {TMP} {SRC} {BIN} replaced; a word written
    {xN}WORD stands for N copies of WORD, {xN}A{,}B for N copies of the pair A B,
    {esc}WORD for WORD with backslash escapes (\\n, \\x1b, \\xff) made raw bytes."""
    out = []
    for word in shlex.split(text):
        for k, v in places.items():
            word = word.replace("{%s}" % k, v)
        m = re.match(r"^\{x(\d+)\}(.*)$", word)
        if m:
            out += m.group(2).split("{,}") * int(m.group(1))
        elif word.startswith("{esc}"):  # \n, \t, \x1b, \xff ...: raw bytes in the argument
            raw = word[5:].encode("ascii").decode("unicode_escape").encode("latin-1")
            out.append(os.fsdecode(raw))
        else:
            out.append(word)
    return out


def do_setup(op, places):
    """mkdir PATH | chmod OCTAL PATH | copy SRC DST | fill PATH BYTES (comment lines)."""
    w = expand(op, places)
    if w[0] == "mkdir" and len(w) == 2:
        os.makedirs(w[1], exist_ok=True)
    elif w[0] == "chmod" and len(w) == 3:
        os.chmod(w[2], int(w[1], 8))
    elif w[0] == "copy" and len(w) == 3:
        shutil.copyfile(w[1], w[2])
    elif w[0] == "fill" and len(w) == 3:
        line = b"; padding to make the file larger than a config may be\n"
        n = int(w[2])
        with open(w[1], "wb") as f:
            f.write((line * (n // len(line) + 1))[:n])
    else:
        raise SystemExit("bad setup step: %r" % op)


# ---------------------------------------------------------------- checks

def tree(root):
    """{relative path: sha256 of a regular file, or 'dir' / 'other'}."""
    out = {}
    for dirpath, dirnames, filenames in os.walk(root):
        for d in dirnames:
            p = os.path.join(dirpath, d)
            out[os.path.relpath(p, root)] = "dir"
        for fn in filenames:
            p = os.path.join(dirpath, fn)
            rel = os.path.relpath(p, root)
            try:
                st = os.lstat(p)
                if stat.S_ISREG(st.st_mode):
                    h = hashlib.sha256()
                    try:
                        with open(p, "rb") as f:
                            h.update(f.read())
                        out[rel] = h.hexdigest()
                    except OSError:  # an unreadable file (chmod 000): size and mtime then
                        out[rel] = "unreadable %d %d" % (st.st_size, st.st_mtime_ns)
                else:
                    out[rel] = "other"
            except OSError:
                out[rel] = "gone"
    return out


def stderr_problems(err_bytes, needles):
    probs = []
    try:
        err = err_bytes.decode("utf-8")
    except UnicodeDecodeError as exc:
        return ["stderr is not valid UTF-8 (%s): %r" % (exc.reason, err_bytes[:300])], None
    if not (err.endswith("\n") and err.count("\n") == 1):
        probs.append("stderr is not exactly one line: %r" % err[:600])
    elif not err.startswith("stickslip: "):
        probs.append("stderr does not start with 'stickslip: ': %r" % err[:300])
    bad = sorted({c for c in err[:-1] if ord(c) < 0x20 or ord(c) == 0x7f or 0x80 <= ord(c) < 0xa0})
    if bad:
        probs.append("stderr holds control characters %r: %r" % (bad, err[:300]))
    missing = [n for n in needles if n not in err]
    if missing:
        probs.append("stderr lacks %r: %r" % (missing, err[:400]))
    return probs, err


def is_char_device(path):
    try:
        return stat.S_ISCHR(os.stat(path).st_mode)
    except OSError:
        return False


def base_env():
    return {k: v for k, v in os.environ.items()
            if not (k.startswith("LC_") or k in ("LANG", "LANGUAGE", "LOCPATH"))}


def run_case(c, binary, src, comma_env):
    name = c["name"]
    euid = os.geteuid() if hasattr(os, "geteuid") else -1
    if "skip-if-root" in c and euid == 0:
        skip(name, "running as root (euid 0): " + c["skip-if-root"])
        return
    tmp = tempfile.mkdtemp(prefix="stickslip-bad-")
    try:
        places = {"CFG": os.path.join(HERE, "configs"), "CSV": os.path.join(HERE, "csv"),
                  "TMP": tmp, "SRC": src, "BIN": binary}
        os.mkdir(os.path.join(tmp, "tmpdir"))
        for op in c["setup"]:
            do_setup(op, places)
        argv = [binary] + expand(c["run"], places)
        want_exit = int(c["exit"])
        needles = expand(c["stderr"], places)
        absent = expand(c.get("absent", ""), places)
        allowed = [os.path.normpath(p) for p in expand(c.get("new-files", ""), places)]
        env = base_env()
        env["TMPDIR"] = os.path.join(tmp, "tmpdir")
        if c.get("locale") == "comma":
            env.update(comma_env or {})
        before = tree(tmp)
        full_before = is_char_device("/dev/full")
        stdout_path = c.get("stdout")
        probs = []
        try:
            if stdout_path:
                with open(expand(stdout_path, places)[0], "wb") as out_f:
                    p = subprocess.run(argv, stdin=subprocess.DEVNULL, stdout=out_f, stderr=subprocess.PIPE,
                                       cwd=tmp, env=env, timeout=float(c.get("timeout", TIMEOUT)))
                out = b""
            else:
                p = subprocess.run(argv, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                   cwd=tmp, env=env, timeout=float(c.get("timeout", TIMEOUT)))
                out = p.stdout
            rc, err = p.returncode, p.stderr
        except subprocess.TimeoutExpired:
            report(name, ["timed out after %s s: %s" % (c.get("timeout", TIMEOUT), shlex.join(argv[1:]))])
            return
        if rc < 0:
            probs.append("killed by signal %d" % -rc)
        elif rc != want_exit:
            probs.append("exit %d, expected %d" % (rc, want_exit))
        sp, _ = stderr_problems(err, needles)
        probs += sp
        if out:
            probs.append("stdout not empty: %r" % out[:200])
        after = tree(tmp)
        for rel in sorted(set(after) - set(before)):
            full = os.path.normpath(os.path.join(tmp, rel))
            leftover = ".tmp-" in os.path.basename(rel) or os.path.basename(rel).startswith("stickslip-plot-")
            ok = any(full == a or full.startswith(a + os.sep) for a in allowed)
            if leftover:
                probs.append("temporary file left behind: " + rel)
            elif not ok:
                probs.append("output left behind: " + rel)
        for rel in sorted(set(before) & set(after)):
            if before[rel] != after[rel]:
                probs.append("existing file changed: " + rel)
        for rel in sorted(set(before) - set(after)):
            probs.append("existing file removed: " + rel)
        for a in absent:
            if os.path.lexists(a):
                probs.append("exists afterwards: " + a)
        if full_before and not is_char_device("/dev/full"):
            probs.append("/dev/full is no longer a character device")
        if probs:
            probs.append("command: %s  (%s:%d)" % (shlex.join(argv[1:]), c["file"], c["line"]))
        report(name, probs)
    finally:
        for dirpath, dirnames, _ in os.walk(tmp):  # undo chmod 000/555 so that it can be removed
            for d in dirnames:
                try:
                    os.chmod(os.path.join(dirpath, d), 0o755)
                except OSError:
                    pass
        shutil.rmtree(tmp, ignore_errors=True)


# ---------------------------------------------------------------- locale

def comma_locale(workdir):
    """(env, description) for a comma-decimal locale, or (None, why not)."""
    probe = "import locale; locale.setlocale(locale.LC_ALL, ''); print(locale.localeconv()['decimal_point'])"

    def decimal_point(extra):
        e = base_env()
        e.update(extra)
        try:
            r = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, env=e, timeout=20)
            return r.stdout.strip()
        except (OSError, subprocess.TimeoutExpired):
            return None
    try:
        names = subprocess.run(["locale", "-a"], capture_output=True, text=True, timeout=20).stdout.split()
    except (OSError, subprocess.TimeoutExpired):
        names = []
    for n in names:
        if re.match(r"^(de_DE|fr_FR|it_IT|es_ES|nl_NL|pt_BR|ru_RU|pl_PL)\.(utf8|UTF-8)$", n):
            if decimal_point({"LC_ALL": n}) == ",":
                return {"LC_ALL": n}, "installed locale " + n
    locdir = os.path.join(workdir, "locale")
    os.makedirs(locdir, exist_ok=True)
    try:
        subprocess.run(["localedef", "-i", "de_DE", "-f", "UTF-8", os.path.join(locdir, "de_DE.UTF-8")],
                       capture_output=True, timeout=60)
    except (OSError, subprocess.TimeoutExpired) as exc:
        return None, "no comma-decimal locale installed and localedef failed (%s)" % exc
    env = {"LOCPATH": locdir, "LC_ALL": "de_DE.UTF-8"}
    if decimal_point(env) == ",":
        return env, "de_DE.UTF-8 built with localedef in a temporary LOCPATH"
    return None, "no comma-decimal locale installed and localedef could not build de_DE.UTF-8"


LOCALE_RUNS = [
    ["params"],
    ["params", "--json"],
    ["cycle", "--json"],
    ["cycle", "-c", "{CFG}/paper.ini", "-s", "friction.mu_s=0.8 0.75", "-s", "bit.wob=150.5e3"],
    ["critical", "--json", "-s", "damping.model=kelvin-voigt"],
    ["critical", "--param", "drive.rpm", "--points", "101", "--json"],
    ["keys"],
    ["simulate", "--duration", "3", "--dt", "0.01", "-s", "drive.rpm=87.5"],
    ["simulate", "--case", "2", "--duration", "2.5", "--dt", "0.005", "-o", "out.csv"],
    ["map", "--x", "friction.mu_s=0.55:0.95:5", "--y", "drive.rpm=40.5:160.5:4", "--quiet"],
    ["study", "--json", "--duration", "2", "--dt", "0.01", "-o", "study"],
    ["plot", "--what", "phase", "--duration", "5", "--dt", "0.01", "-o", "phase.svg"],
]


def test_locale(binary, workdir, comma_env, why):
    if comma_env is None:
        skip("locale independence", why)
        return
    printf = shutil.which("printf")
    if printf:  # the locale really reaches C programs
        e = base_env()
        e.update(comma_env)
        r = subprocess.run([printf, "%.1f", "1.5"], capture_output=True, text=True, env=e, timeout=20)
        report("locale: %s makes printf write 1,5" % why, [] if r.stdout == "1,5" else ["printf wrote %r" % r.stdout])
    places = {"CFG": os.path.join(HERE, "configs")}
    for args in LOCALE_RUNS:
        args = [a.replace("{CFG}", places["CFG"]) for a in args]
        name = "locale: " + shlex.join(args) + " gives the same output under " + why.split(" ")[0]
        results = []
        for label, extra in (("C", {"LC_ALL": "C"}), ("comma", comma_env)):
            d = os.path.join(workdir, label + "-" + hashlib.sha256(name.encode()).hexdigest()[:10])
            os.makedirs(d)
            e = base_env()
            e.update(extra)
            e["TMPDIR"] = d
            try:
                r = subprocess.run([binary] + args, stdin=subprocess.DEVNULL, capture_output=True, cwd=d, env=e,
                                   timeout=TIMEOUT)
                results.append((label, r.returncode, r.stdout, r.stderr, tree(d)))
            except subprocess.TimeoutExpired:
                results.append((label, "timeout", b"", b"", {}))
        probs = []
        for label, rc, out, err, files in results:
            if rc != 0 or err:
                probs.append("%s locale: exit %r, stderr %r" % (label, rc, err[:300]))
        (_, _, out_c, _, files_c), (_, _, out_k, _, files_k) = results
        if out_c != out_k:
            probs.append("stdout differs: C %r... comma %r..." % (out_c[:120], out_k[:120]))
        if not out_c and not files_c:
            probs.append("no output at all")
        if files_c != files_k:
            diff = sorted(k for k in set(files_c) | set(files_k) if files_c.get(k) != files_k.get(k))
            probs.append("files differ: %r" % diff[:10])
        report(name, probs)


# ---------------------------------------------------------------- main

def main():
    global verbose
    args = sys.argv[1:]
    verbose = "-v" in args
    args = [a for a in args if a != "-v"]
    only, cases_file = None, CASES
    for opt in ("-k", "--cases"):
        if opt in args:
            i = args.index(opt)
            if i + 1 >= len(args):
                args = []
                break
            if opt == "-k":
                only = args[i + 1]
            else:
                cases_file = os.path.abspath(args[i + 1])
            del args[i:i + 2]
    if len(args) != 2:
        sys.stderr.write("usage: run.py STICKSLIP_BINARY SOURCE_DIR [-v] [-k SUBSTRING] [--cases FILE]\n")
        return 2
    binary, src = os.path.abspath(args[0]), os.path.abspath(args[1])
    if not os.access(binary, os.X_OK):
        print("FAIL: the binary %s is not executable" % binary)
        print("0 passed, 1 failed")
        return 1
    cases = parse_cases(cases_file)
    inputs_before = tree(HERE)
    work = tempfile.mkdtemp(prefix="stickslip-bad-locale-")
    try:
        comma_env, why = comma_locale(work)
        for c in cases:
            if only is None or only in c["name"]:
                run_case(c, binary, src, comma_env)
        if only is None or only in "locale":
            test_locale(binary, work, comma_env, why)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    inputs_after = tree(HERE)
    changed = sorted(k for k in set(inputs_before) | set(inputs_after)
                     if inputs_before.get(k) != inputs_after.get(k) and "__pycache__" not in k)
    report("the suite's own input files are untouched", ["changed: %r" % changed[:10]] if changed else [])
    print("%d cases in %s, %d skipped" % (len(cases), os.path.basename(cases_file), skipped))
    print("%d passed, %d failed" % (passed, failed))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
