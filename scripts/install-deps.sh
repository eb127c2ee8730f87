#!/bin/sh
# Installs the Debian packages stickslip needs, only those that are missing.
# Run as root, or with sudo available. Without options: what building and
# running need (make run). --test adds what the tests need (make test, CI:
# Python for the CLI tests, clang and its sanitizer run-time for the fuzzers,
# valgrind). --bench adds the benchmark-only packages of bench/peers/ (NumPy,
# SciPy); nothing else needs them. SUNDIALS (CVODE) and LAPACK are needed by
# the library for the lumped string (issue 6); GSL's headers for `fit` (issue
# 14: the library itself is loaded only by a fit). --mpi adds Open MPI for the
# MPI build (mpirun stickslip map/sweep/ensemble, issue 15); the tests install
# it too, to run under mpirun; a plain build and run never need it. --python:
# what the Python package needs to build and install (make python, issue 16:
# the headers, NumPy, venv); --test includes its tests' (NumPy, pytest) so
# that make test runs them. Debian's packages only: nothing from PyPI.
set -eu
packages="gcc make cmake pkg-config libinih-dev libcjson-dev libplplot-dev plplot-driver-cairo libsundials-dev liblapack-dev libudunits2-dev libexpat1-dev libxml2-dev libgsl-dev"
test_packages="python3 clang libclang-rt-dev valgrind procps libopenmpi-dev openmpi-bin python3-dev python3-numpy python3-pytest"
mpi_packages="libopenmpi-dev openmpi-bin"
python_packages="python3 python3-dev python3-numpy python3-venv"
case "${1:-}" in
    --test) packages="$packages $test_packages" ;;
    --bench) packages="$packages $test_packages python3-numpy python3-scipy" ;;
    --mpi) packages="$packages $mpi_packages" ;;
    --python) packages="$packages $python_packages" ;;
    "") ;;
    *) echo "install-deps: unknown option $1 (--test, --bench, --mpi, --python)" >&2; exit 2 ;;
esac
missing=""
for p in $packages; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
        missing="$missing $p"
    fi
done
[ -z "$missing" ] && exit 0
echo "install-deps: installing$missing" >&2
if [ "$(id -u)" -eq 0 ]; then sudo=""; else sudo="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
# shellcheck disable=SC2086
$sudo apt-get install -y -qq --no-install-recommends $missing
