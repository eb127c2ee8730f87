#!/bin/sh
# Installs the build into a temporary prefix, then compiles and runs
# examples/library.c and examples/chain.c against it through pkg-config: the
# installed header, libraries and stickslip.pc are complete and usable; the
# installed program draws a figure through its plotting module.
# usage: test_install.sh BUILD_DIR SOURCE_DIR
set -eu
build=$1
src=$2
prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT
cmake --install "$build" --prefix "$prefix" >/dev/null
pc=$(find "$prefix" -name stickslip.pc | head -n 1)
[ -n "$pc" ] || { echo "no stickslip.pc installed"; exit 1; }
PKG_CONFIG_PATH=$(dirname "$pc")
export PKG_CONFIG_PATH
[ -x "$prefix/bin/stickslip" ] || { echo "no stickslip program installed"; exit 1; }
# Static link so the test does not depend on the loader path.
cc -std=c11 -Wall -Wextra -Werror ${STICKSLIP_TEST_CFLAGS:-} "$src/examples/library.c" $(pkg-config --cflags stickslip) \
    "$(pkg-config --variable=libdir stickslip)/libstickslip.a" -lm -o "$prefix/library"
out=$("$prefix/library")
echo "$out"
# Table 1 (Tang et al. 2015): period 4.51 s for mu_S = 0.85; Sect. 4: 0.236.
echo "$out" | grep -q "period 4.51" || { echo "unexpected period"; exit 1; }
echo "$out" | grep -q "critical mu_S - mu_K = 0.236" || { echo "unexpected critical difference"; exit 1; }
# The README's line for the shared library, with the rpath it gives for a
# prefix that is not a system directory: runs without LD_LIBRARY_PATH.
cc -std=c11 -Wall -Wextra -Werror ${STICKSLIP_TEST_CFLAGS:-} "$src/examples/library.c" $(pkg-config --cflags stickslip) \
    $(pkg-config --libs stickslip) -Wl,-rpath,"$(pkg-config --variable=libdir stickslip)" -o "$prefix/library-shared"
env -u LD_LIBRARY_PATH "$prefix/library-shared" | grep -q "period 4.51" || { echo "the shared-library example failed"; exit 1; }
# An example of examples/ linked statically with what pkg-config --static
# lists (the lumped string needs LAPACK and CVODE), into $prefix/NAME.
build_static() {
    cc -std=c11 -Wall -Wextra -Werror ${STICKSLIP_TEST_CFLAGS:-} "$src/examples/$1.c" $(pkg-config --cflags stickslip) \
        "$(pkg-config --variable=libdir stickslip)/libstickslip.a" \
        $(pkg-config --static --libs-only-other --libs-only-l stickslip | sed 's/-lstickslip//') -o "$prefix/$1"
}
build_static chain
out=$("$prefix/chain")
echo "$out"
# Navarro-Lopez & Cortes (2007) report stick-slip at this operating point.
echo "$out" | grep -q "stick-slip yes, period 8.31" || { echo "unexpected lumped result"; exit 1; }
# A controller of the user's own in the loop through the step API (examples/controller.c):
# SoftSpeed's gains with a 9 kN m motor limit cure the stick-slip of mu_S = 0.75 at 60 rpm
# (docs/control.md: the stiff drive sticks there), and the limit holds.
build_static controller
out=$("$prefix/controller")
echo "$out"
echo "$out" | grep -q "stick-slip no" || { echo "the controller example did not cure the stick-slip"; exit 1; }
echo "$out" | grep -q "limit 9000: held" || { echo "the controller example's torque limit did not hold"; exit 1; }
# The same controller on the distributed string (the wave equation on 5 m cells), its intervals
# ending at the first grid time at or after each 10 ms.
out=$("$prefix/controller" distributed)
echo "$out"
echo "$out" | grep -q "distributed string" || { echo "the controller example did not run the distributed string"; exit 1; }
echo "$out" | grep -q "stick-slip no" || { echo "the controller example did not cure the distributed stick-slip"; exit 1; }
echo "$out" | grep -q "limit 9000: held" || { echo "the controller example's torque limit did not hold (distributed)"; exit 1; }
"$prefix/bin/stickslip" --version
# The installed program finds its plotting module (LIBDIR/stickslip/) and draws.
[ -n "$(find "$prefix" -path '*/stickslip/stickslip-plot.so')" ] || { echo "no plotting module installed"; exit 1; }
# Without LD_LIBRARY_PATH: the program needs no library of the prefix.
env -u LD_LIBRARY_PATH "$prefix/bin/stickslip" plot --what phase -o "$prefix/phase.svg" </dev/null
grep -q "</svg>" "$prefix/phase.svg" || { echo "the installed program drew no figure"; exit 1; }
echo "1 passed, 0 failed"
