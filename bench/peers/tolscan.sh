#!/bin/sh
# How the fair peers' default tolerances were chosen (bench/peers/README.md):
# for each fair peer and rtol = 1e-4 ... 1e-11 (atol = rtol / 100), classify
# a map grid and three boundary strips (rpm 40, 100, 160; mu_S within 2e-5
# of the exact critical value, 201 points, so the exact first trough of the
# bit speed runs from about -1e-4 phi to +1e-4 phi in steps of 1e-6 phi),
# referee them together with stickslip_peer --check (band 1e-6 phi, period
# tolerance 1e-6) and print one line per setting. The default of each peer
# is the loosest rtol from which every tighter one meets equal accuracy.
# Run after `make build` and one `sh bench/peers/run.sh --quick` (which
# installs the packages and builds the peers). Takes a few minutes.
#
# usage: bench/peers/tolscan.sh [PEER...]   (gsl cvode scipy; default all)
set -eu
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
lib=${STICKSLIP_BUILD:-$root/build}
b=$here/build
py=/usr/bin/python3
out=$b/tolscan
mkdir -p "$out"
peers=${*:-gsl cvode scipy}

crit() { "$lib/stickslip" critical -s drive.rpm="$1" --json | $py -c 'import json, sys; print(repr(json.load(sys.stdin)["mu_s"]))'; }
strips=""
for r in 40 100 160; do
    strips="$strips $r:$(crit "$r")"
done

for peer in $peers; do
    case $peer in
        gsl) cmd="$b/gsl_peer"; map="--n-mu 226 --n-rpm 121" ;;
        cvode) cmd="$b/cvode_peer"; map="--n-mu 226 --n-rpm 31" ;;
        scipy) cmd="$py $here/scipy_peer.py"; map="--n-mu 46 --n-rpm 7" ;;
        *) echo "tolscan: unknown peer $peer" >&2; exit 2 ;;
    esac
    for e in 4 5 6 7 8 9 10 11; do
        rtol=1e-$e
        atol=1e-$((e + 2))
        tol="--mode fair --rtol $rtol --atol $atol"
        # shellcheck disable=SC2086
        per_cell=$($cmd $tol $map --out "$out/$peer-map.csv" | $py -c 'import json, sys; print("%.3g" % json.load(sys.stdin)["per_cell_s"])')
        files="$out/$peer-map.csv"
        for s in $strips; do
            r=${s%%:*}
            c=${s#*:}
            lo=$($py -c "print(repr($c - 2e-5))")
            hi=$($py -c "print(repr($c + 2e-5))")
            # shellcheck disable=SC2086
            $cmd $tol --n-mu 201 --n-rpm 1 --rpm "$r:$r" --mu "$lo:$hi" --out "$out/$peer-strip$r.csv" > /dev/null
            files="$files $out/$peer-strip$r.csv"
        done
        # shellcheck disable=SC2086
        "$b/stickslip_peer" --check $files | $py -c '
import json, sys
c = json.load(sys.stdin)
print("%-5s rtol %-6s atol %-6s  %s s/cell  cells %5d (in band %3d)  differ outside band %3d  in band %2d  max period err %.1e  %s"
      % (sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4], c["cells"], c["cells_in_band"], c["differ_outside_band"],
         c["differ_in_band"], c["max_period_rel_err"], "equal accuracy" if c["equal_accuracy"] else "NOT equal"))' \
            "$peer" "$rtol" "$atol" "$per_cell"
    done
done
