#!/usr/bin/env python3
"""
The layout of src/ (issue 10 §4): no include circle and no call circle
between the library's files. Includes are read from the sources (quoted
includes of src/ and include/stickslip/ headers); calls are read from the compiled objects with
nm (an object that uses a symbol another object defines depends on it).
Each folder may use only the folders before it in FOLDER_ORDER.
Includes are followed file by file (a header and its .c are two nodes: the
.c including its own header is no circle); calls object by object. Prints
each folder's dependencies on the others, and every circle it finds; exits
1 on a circle, 2 on usage.

usage: check_layout.py SOURCE_DIR OBJECT_DIR
  OBJECT_DIR: the build's CMakeFiles/stickslip_objects.dir (objects under src/)
"""
import os
import re
import subprocess
import sys


def unit_of(path):
    """src/chain/chain.c -> chain/chain.c, include/stickslip/chain/chain.h ->
    chain/chain.h, src/chain/chain.c.o -> chain/chain.c."""
    p = path.replace(os.sep, "/")
    for prefix in ("src/", "include/stickslip/"):
        if p.startswith(prefix):
            p = p[len(prefix):]
    return re.sub(r"\.c\.o$", ".c", p)


def include_graph(root):
    graph = {}
    inc = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)
    for top in ("src", "include/stickslip"):
        for d, _, files in os.walk(os.path.join(root, top)):
            for f in files:
                if not f.endswith((".c", ".h")):
                    continue
                path = os.path.relpath(os.path.join(d, f), root)
                u = unit_of(path)
                graph.setdefault(u, set())
                with open(os.path.join(root, path), encoding="utf-8") as fh:
                    for target in inc.findall(fh.read()):
                        t = target[len("stickslip/"):] if target.startswith("stickslip/") else target
                        if t != "stickslip.h":
                            graph[u].add(t)
    return graph


def call_graph(root, objdir):
    """Objects of the sources now in src/ (a stale object of a moved file is
    left out)."""
    defined, used = {}, {}
    for d, _, files in os.walk(os.path.join(root, "src")):
        for f in files:
            if not f.endswith(".c"):
                continue
            rel = os.path.relpath(os.path.join(d, f), root)
            path = os.path.join(objdir, rel + ".o")
            if not os.path.exists(path):
                raise SystemExit(f"check_layout: no object {path} for {rel}: build first")
            u = unit_of(rel)
            out = subprocess.run(["nm", "-g", path], capture_output=True, text=True, check=True).stdout
            used[u] = set()
            for line in out.splitlines():
                parts = line.split()
                if len(parts) == 2 and parts[0] == "U":
                    used[u].add(parts[1])
                elif len(parts) == 3 and parts[1] in "TDBRCV":
                    defined[parts[2]] = u
    return {u: {defined[s] for s in syms if s in defined and defined[s] != u} for u, syms in used.items()}


def circles(graph):
    """Strongly connected components of more than one unit (Tarjan)."""
    index, low, stack, on, out, counter = {}, {}, [], set(), [], [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in graph.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    sys.setrecursionlimit(10000)
    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


# The folders from the bottom up: each may use only the folders before it.
FOLDER_ORDER = ["core", "units", "laws", "model", "control", "well", "formats", "pendulum", "chain", "distributed", "config", "sweep", "sim", "fit"]


def main():
    if len(sys.argv) != 3:
        print(__doc__.strip().splitlines()[-2], file=sys.stderr)
        return 2
    root, objdir = sys.argv[1], sys.argv[2]
    bad = 0
    for name, graph in (("include", include_graph(root)), ("call", call_graph(root, objdir))):
        folders = {}
        for u, deps in graph.items():
            for t in deps:
                a, b = u.split("/")[0], t.split("/")[0]
                if a != b:
                    folders.setdefault(a, set()).add(b)
        print(f"{name} graph: {len(graph)} units; folders depend on: " +
              "; ".join(f"{a} -> {', '.join(sorted(b))}" for a, b in sorted(folders.items())))
        for a, targets in sorted(folders.items()):
            for b in sorted(targets):
                if a not in FOLDER_ORDER or b not in FOLDER_ORDER:
                    print(f"{name}: folder {a if a not in FOLDER_ORDER else b} is not in FOLDER_ORDER")
                    bad = 1
                elif FOLDER_ORDER.index(b) > FOLDER_ORDER.index(a):
                    print(f"{name}: {a} uses {b}, which comes after it in FOLDER_ORDER")
                    bad = 1
        for c in circles(graph):
            print(f"{name} circle: {' <-> '.join(c)}")
            bad = 1
    print("layout: " + ("circles found" if bad else "no include or call circle"))
    return bad


if __name__ == "__main__":
    sys.exit(main())
