# Benchmarks: built with the project, run by `make bench`; never part of ctest.
