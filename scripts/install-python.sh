#!/bin/sh
# Installs the Python package built in BUILD/python/stickslip (python/,
# docs/python.md) for the interpreter CMake chose for it (the one with
# NumPy, Python3_EXECUTABLE in BUILD/CMakeCache.txt). HOW is venv (default):
# a virtual environment at VENV (default .venv) created with
# --system-site-packages, so that Debian's NumPy (python3-numpy) is seen,
# and --without-pip (nothing is downloaded, ever); or user: that
# interpreter's user site (python3 -m site --user-site). The package is a
# folder copied in whole (the extension links the library statically, so it
# needs nothing of the build tree). Then it imports it and runs one cycle.
# usage: install-python.sh [BUILD [venv|user [VENV]]]
set -eu
build=${1:-build}
how=${2:-venv}
venv=${3:-.venv}
py=$(sed -n 's/^Python3_EXECUTABLE:FILEPATH=//p' "$build/CMakeCache.txt" 2>/dev/null || true)
if [ -z "$py" ] || [ ! -f "$build/python/stickslip/__init__.py" ] || ! ls "$build"/python/stickslip/_core*.so >/dev/null 2>&1; then
    echo "install-python: the package is not built in $build (cmake found no Python 3 with NumPy and its headers?" \
         "scripts/install-deps.sh --python installs them)" >&2
    exit 1
fi
case "$how" in
    venv)
        if [ ! -x "$venv/bin/python3" ]; then
            "$py" -m venv --system-site-packages --without-pip "$venv"
        fi
        target=$venv/bin/python3
        ;;
    user) target=$py ;;
    *) echo "install-python: unknown way $how (venv, user)" >&2; exit 2 ;;
esac
if [ "$how" = user ]; then
    site=$("$target" -m site --user-site)
else
    site=$("$target" -c "import sysconfig; print(sysconfig.get_paths()['purelib'])")
fi
mkdir -p "$site"
rm -rf "$site/stickslip"
cp -R "$build/python/stickslip" "$site/stickslip"
"$target" -c "import stickslip; stickslip.cycle(stickslip.Config.default())" </dev/null
if [ "$how" = venv ]; then
    echo "install-python: stickslip installed in $venv: . $venv/bin/activate, then" \
         "python3 -c \"import stickslip; print(stickslip.cycle(stickslip.Config.default()))\""
else
    echo "install-python: stickslip installed in $site for $py:" \
         "$py -c \"import stickslip; print(stickslip.cycle(stickslip.Config.default()))\""
fi
