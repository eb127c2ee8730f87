#!/bin/sh
# The peer benchmark (issue 4), run by `make bench-peers`: stickslip beside
# the way a researcher would compute the same map today, on the same model,
# grid ranges and machine, in one run. Installs the benchmark-only Debian
# packages (scripts/install-deps.sh --bench: python3-scipy, libgsl-dev,
# libsundials-dev), builds the C peers with bench/peers/Makefile against the
# library in build/, runs every row, referees each peer's cells with
# stickslip_peer --check, and prints one table (table.py).
#
# Rows: tool, method, rtol/atol, grid mu_S x rpm (points, ends included).
#   stickslip   ss_cycle_analyse, exact                          901 x 481
#   GSL odeiv2  rk8pd 1e-10/1e-12 (what a careful user picks)    901 x 481
#               rk8pd 1e-13/1e-15 (the tightest that is sensible) 901 x 241
#               rk8pd 1e-10/1e-12, step capped at 0.02 s          451 x 121
#   CVODE       Adams, Newton/dense 1e-10/1e-12                  451 x 121
#               Adams, Newton/dense 1e-13/1e-15                   226 x 61
#   SciPy       DOP853 1e-10/1e-12                                226 x 17
#               DOP853 1e-13/1e-15                                181 x 9
#               RK45 1e-10/1e-12                                   91 x 7
# Grids are sized so each row takes roughly 5-20 s (SciPy's are finer in
# mu_S than in rpm, to put cells near the stick-slip boundary); time per
# cell is the figure. A benchmark, not a test: exits 0 whatever it shows.
#
# usage: bench/peers/run.sh [--quick]   (--quick: small grids, a smoke run)
# environment: BAND (grazing band in units of phi, default 1e-3),
#              STICKSLIP_BUILD (the library's build directory, default build)
set -eu
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
band=${BAND:-1e-3}
lib=${STICKSLIP_BUILD:-$root/build}
quick=0
[ "${1:-}" = "--quick" ] && quick=1
# Debian's interpreter: python3-scipy lives in its dist-packages, which a
# python3 earlier on PATH (pyenv, venv) would not see.
py=/usr/bin/python3

sh "$root/scripts/install-deps.sh" --bench
if [ ! -f "$lib/libstickslip.a" ]; then
    make -C "$root" build
fi
make -s -C "$here" STICKSLIP_BUILD="$lib"

out=$here/build/run
rm -rf "$out"
mkdir -p "$out"

# grid N_MU N_RPM -> scaled down for --quick
grid() {
    if [ "$quick" -eq 1 ]; then
        echo "--n-mu $(( ($1 + 9) / 10 )) --n-rpm $(( ($2 + 9) / 10 ))"
    else
        echo "--n-mu $1 --n-rpm $2"
    fi
}

n=0
# row COMMAND...: runs one peer, then referees its CSV.
row() {
    id=$(printf '%02d' "$n")
    n=$((n + 1))
    echo "bench-peers: [$id] $*" >&2
    "$@" --out "$out/$id.csv" > "$out/$id.json"
    "$here/build/stickslip_peer" --check "$out/$id.csv" --band "$band" > "$out/$id.check.json"
}

{
    cpu=$(grep -m1 -E '^(model name|Processor|cpu model)' /proc/cpuinfo 2>/dev/null | sed 's/^[^:]*: *//')
    echo "machine:  $(uname -srm), ${cpu:-unknown cpu}, $(nproc) cores online, load average at start: $(cut -d' ' -f1-3 /proc/loadavg)"
    echo "compiler: $(${CC:-cc} --version | head -n1); peers -O2; library $(grep -E '^CMAKE_BUILD_TYPE:' "$lib/CMakeCache.txt" 2>/dev/null | cut -d= -f2) build ($(grep -E '^CMAKE_C_FLAGS_RELEASE:' "$lib/CMakeCache.txt" 2>/dev/null | cut -d= -f2))"
    echo "versions: GSL $(pkg-config --modversion gsl), SUNDIALS $(sed -n 's/^#define SUNDIALS_VERSION "\(.*\)"/\1/p' /usr/include/sundials/sundials_config.h), $($py -c 'import sys, numpy, scipy; print("SciPy %s, NumPy %s, Python %s" % (scipy.__version__, numpy.__version__, sys.version.split()[0]))')"
} > "$out/machine.txt"

b=$here/build
# shellcheck disable=SC2046
row "$b/stickslip_peer" $(grid 901 481) --reps 5 --crit-tol 0
# shellcheck disable=SC2046
row "$b/gsl_peer" $(grid 901 481) --method rk8pd --rtol 1e-10 --atol 1e-12
# shellcheck disable=SC2046
row "$b/gsl_peer" $(grid 901 241) --method rk8pd --rtol 1e-13 --atol 1e-15
# shellcheck disable=SC2046
row "$b/gsl_peer" $(grid 451 121) --method rk8pd --rtol 1e-10 --atol 1e-12 --hmax 0.02
# shellcheck disable=SC2046
row "$b/cvode_peer" $(grid 451 121) --method adams --rtol 1e-10 --atol 1e-12
# shellcheck disable=SC2046
row "$b/cvode_peer" $(grid 226 61) --method adams --rtol 1e-13 --atol 1e-15
# shellcheck disable=SC2046
row $py "$here/scipy_peer.py" $(grid 226 17) --method DOP853 --rtol 1e-10 --atol 1e-12
# shellcheck disable=SC2046
row $py "$here/scipy_peer.py" $(grid 181 9) --method DOP853 --rtol 1e-13 --atol 1e-15
# shellcheck disable=SC2046
row $py "$here/scipy_peer.py" $(grid 91 7) --method RK45 --rtol 1e-10 --atol 1e-12

{
    echo "load average at end: $(cut -d' ' -f1-3 /proc/loadavg)"
    if [ -x "$lib/stickslip" ]; then
        echo "CLI:      stickslip critical --json: delta_mu $("$lib/stickslip" critical --json | $py -c 'import json, sys; print(repr(json.load(sys.stdin)["delta_mu"]))')"
    fi
} >> "$out/machine.txt"
$py "$here/table.py" "$out"
echo
echo "(per-row JSON and CSV in $out)"
