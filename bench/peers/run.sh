#!/bin/sh
# The peer benchmark (issues 4 and 10), run by `make bench-peers`: stickslip beside
# the way a researcher would compute the same map today, on the same model,
# grid ranges and machine, in one run. Installs the benchmark-only Debian
# packages (scripts/install-deps.sh --bench: python3-scipy, libgsl-dev,
# libsundials-dev), builds the C peers with bench/peers/Makefile against the
# library in build/, runs every row, referees each peer's cells with
# stickslip_peer --check, and prints one table (table.py).
#
# Every peer is measured both ways (peer_common.h):
#   fair   cannot miss a stick (sign tests on v and on the acceleration),
#          at the loosest tolerances that meet equal accuracy (tolscan.sh);
#   naive  the step-end sign test on v, at what a careful user picks.
# Rows: tool, mode, method, rtol/atol, map grid mu_S x rpm (points, ends
# included).
#   stickslip   ss_cycle_analyse, exact                     901 x 481
#   GSL odeiv2  fair  rk8pd 1e-6/1e-8                       901 x 481
#               naive rk8pd 1e-10/1e-12                     451 x 241
#   CVODE       fair  Adams, Newton/dense 1e-7/1e-9         451 x 121
#               naive Adams, Newton/dense 1e-10/1e-12       226 x 61
#   SciPy       fair  DOP853 1e-7/1e-9                      226 x 17
#               naive DOP853 1e-10/1e-12                    226 x 17
# Grids are sized so each row takes a few seconds (SciPy's are finer in
# mu_S than in rpm, to put cells near the stick-slip boundary); time per
# cell is the figure, single thread (median of 5 passes for stickslip, of 3
# for the GSL rows and fair CVODE, 1 pass otherwise). Each row also
# classifies three boundary strips (rpm 40, 100, 160; 201 points of mu_S
# within 2e-5 of the exact critical value, troughs from about -1e-4 to
# +1e-4 phi), not timed;
# stickslip_peer --check referees map and strips together: cells differing
# outside the band |trough| < BAND * phi, and the largest relative period
# error (equal accuracy: none, and at most 1e-6). A benchmark, not a test:
# exits 0 whatever it shows. The full run takes about 1-2 minutes.
#
# usage: bench/peers/run.sh [--quick]   (--quick: grids and strips / 10,
#                                        a smoke run of a few seconds)
# environment: BAND (equal-accuracy band in units of phi, default 1e-6),
#              STICKSLIP_BUILD (the library's build directory, default build)
set -eu
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
band=${BAND:-1e-6}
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

# The boundary strips: rpm:critical mu_S, from the library's closed form
# (the cells are the referee's choice; the peers are not told the answer).
strip_points=201
[ "$quick" -eq 1 ] && strip_points=21
strips=""
for r in 40 100 160; do
    strips="$strips $r:$("$lib/stickslip" critical -s drive.rpm="$r" --json |
        $py -c 'import json, sys; print(repr(json.load(sys.stdin)["mu_s"]))')"
done

n=0
# row N_MU N_RPM COMMAND...: runs one peer on the map (timed) and on the
# strips, then referees all its cells.
row() {
    id=$(printf '%02d' "$n")
    n=$((n + 1))
    n_mu=$1
    n_rpm=$2
    shift 2
    echo "bench-peers: [$id] $*" >&2
    # shellcheck disable=SC2046
    "$@" $(grid "$n_mu" "$n_rpm") --out "$out/$id.csv" > "$out/$id.json"
    files="$out/$id.csv"
    k=0
    for s in $strips; do
        r=${s%%:*}
        c=${s#*:}
        range=$($py -c "import sys; c = float(sys.argv[1]); print('%r:%r' % (c - 2e-5, c + 2e-5))" "$c")
        "$@" --n-mu "$strip_points" --n-rpm 1 --rpm "$r:$r" --mu "$range" --out "$out/$id.strip$k.csv" > /dev/null
        files="$files $out/$id.strip$k.csv"
        k=$((k + 1))
    done
    # shellcheck disable=SC2086
    "$here/build/stickslip_peer" --check $files --band "$band" --period-tol 1e-6 > "$out/$id.check.json"
}

{
    cpu=$(grep -m1 -E '^(model name|Processor|cpu model)' /proc/cpuinfo 2>/dev/null | sed 's/^[^:]*: *//')
    echo "machine:  $(uname -srm), ${cpu:-unknown cpu}, $(nproc) cores online, load average at start: $(cut -d' ' -f1-3 /proc/loadavg)"
    echo "compiler: $(${CC:-cc} --version | head -n1); peers -O2; library $(grep -E '^CMAKE_BUILD_TYPE:' "$lib/CMakeCache.txt" 2>/dev/null | cut -d= -f2) build ($(grep -E '^CMAKE_C_FLAGS_RELEASE:' "$lib/CMakeCache.txt" 2>/dev/null | cut -d= -f2))"
    echo "versions: GSL $(pkg-config --modversion gsl), SUNDIALS $(sed -n 's/^#define SUNDIALS_VERSION "\(.*\)"/\1/p' /usr/include/sundials/sundials_config.h), $($py -c 'import sys, numpy, scipy; print("SciPy %s, NumPy %s, Python %s" % (scipy.__version__, numpy.__version__, sys.version.split()[0]))')"
} > "$out/machine.txt"

b=$here/build
row 901 481 "$b/stickslip_peer" --reps 5 --crit-tol 0
row 901 481 "$b/gsl_peer" --reps 3 --mode fair --method rk8pd --rtol 1e-6 --atol 1e-8
row 451 241 "$b/gsl_peer" --reps 3 --mode naive --method rk8pd --rtol 1e-10 --atol 1e-12
row 451 121 "$b/cvode_peer" --reps 3 --mode fair --method adams --rtol 1e-7 --atol 1e-9
row 226 61 "$b/cvode_peer" --mode naive --method adams --rtol 1e-10 --atol 1e-12
row 226 17 $py "$here/scipy_peer.py" --mode fair --method DOP853 --rtol 1e-7 --atol 1e-9
row 226 17 $py "$here/scipy_peer.py" --mode naive --method DOP853 --rtol 1e-10 --atol 1e-12

{
    echo "load average at end: $(cut -d' ' -f1-3 /proc/loadavg)"
    if [ -x "$lib/stickslip" ]; then
        echo "CLI:      stickslip critical --json: delta_mu $("$lib/stickslip" critical --json | $py -c 'import json, sys; print(repr(json.load(sys.stdin)["delta_mu"]))')"
    fi
} >> "$out/machine.txt"
$py "$here/table.py" "$out"
echo
echo "(per-row JSON and CSV in $out)"
