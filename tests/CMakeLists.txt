# Each tests/test_*.c is one CTest test linked against the static library.
function(stickslip_test name)
  add_executable(${name} ${name}.c)
  target_link_libraries(${name} PRIVATE stickslip_static)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests ${CMAKE_SOURCE_DIR}/src)
  add_test(NAME ${name} COMMAND ${name})
endfunction()

stickslip_test(test_paper)
add_test(NAME test_install COMMAND sh ${CMAKE_SOURCE_DIR}/tests/install/test_install.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
if(STICKSLIP_SANITIZE)
  # The installed static library carries the sanitizer's instrumentation.
  set_tests_properties(test_install PROPERTIES ENVIRONMENT "STICKSLIP_TEST_CFLAGS=-fsanitize=address,undefined")
endif()
stickslip_test(test_vs_ode)
stickslip_test(test_closed_forms)
# The top drive's impedance and reflection against their closed forms (issue 13).
stickslip_test(test_drive_impedance)
# ZTorque on the lumped string: exact vs CVODE, k = 0, steady slide, torque limit (issue 13).
stickslip_test(test_ztorque)
# Schedules ([schedule], run.schedule): profiles, breakaways, off bottom, superposition (issue 13).
stickslip_test(test_schedule)
stickslip_test(test_fit)
# ss_cycle_analyse against the public solver calls, bit for bit.
stickslip_test(test_cycle_paths)

# End-to-end tests of the command-line program (Python 3 standard library only).
add_test(NAME test_cli COMMAND python3 ${CMAKE_SOURCE_DIR}/tests/cli/test_cli.py $<TARGET_FILE:stickslip> ${CMAKE_SOURCE_DIR})
stickslip_test(test_boundary)
stickslip_test(test_params_patch)
# The CLI's number formatter, compiled in from cli/.
add_executable(test_format test_format.c ${CMAKE_SOURCE_DIR}/cli/format.c)
target_link_libraries(test_format PRIVATE stickslip_static)
target_include_directories(test_format PRIVATE ${CMAKE_SOURCE_DIR}/tests ${CMAKE_SOURCE_DIR}/cli)
add_test(NAME test_format COMMAND test_format)
# The figures (PLplot): SVG structure, reproducibility, PNG pixels, CSV input,
# error paths and stdin (Python 3 standard library only).
add_test(NAME test_plot COMMAND python3 ${CMAKE_SOURCE_DIR}/tests/plot/test_plot.py $<TARGET_FILE:stickslip>)
# Malformed configs and command lines as data (tests/bad_input/cases.txt): exit
# status, one stderr line, no partial output, locale independence (issue 5).
add_test(NAME test_bad_input COMMAND python3 ${CMAKE_SOURCE_DIR}/tests/bad_input/run.py $<TARGET_FILE:stickslip> ${CMAKE_SOURCE_DIR})
# Numerical invariants over >= 100 000 random parameter sets: finite fields,
# event order, continuity, the stick rule, energy balances by quadrature, no
# Zeno behaviour (issue 5).
stickslip_test(test_properties)
# 10^6 cycles of the paper's case: the period recurs exactly, memory stays
# flat (issue 5). On GNU/Linux the library's allocation calls are counted
# through ld --wrap: none may happen in the runs.
stickslip_test(test_long_run)
if(CMAKE_SYSTEM_NAME STREQUAL "Linux" AND CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_definitions(test_long_run PRIVATE STICKSLIP_WRAP_MALLOC)
  target_link_options(test_long_run PRIVATE -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc,--wrap=free)
endif()
# No global mutable state: 8 threads against one, bit for bit (issue 5);
# `make tsan` runs it under ThreadSanitizer.
find_package(Threads REQUIRED)
stickslip_test(test_threads)
target_link_libraries(test_threads PRIVATE Threads::Threads)
stickslip_test(test_chain_modes)
stickslip_test(test_chain_validation)
stickslip_test(test_chain_cvode)
# The LuGre friction law (issue 14): the 1995 example against RK4, the Coulomb limit, hysteresis.
stickslip_test(test_lugre)
stickslip_test(test_sim)
stickslip_test(test_sim_brake)
# The step API on the distributed string: intervals = one run, save/restore, a caller's PI (issue 13).
stickslip_test(test_sim_dstring)
stickslip_test(test_measured_drive)
stickslip_test(test_torque_limit)
# The lumped string through the CLI (issue 6): lumping, frequencies, gains,
# CSV history, cycle paths, map, critical, the Navarro-Lopez & Cortes case.
add_test(NAME test_lumped COMMAND python3 ${CMAKE_SOURCE_DIR}/tests/cli/test_lumped.py $<TARGET_FILE:stickslip> ${CMAKE_SOURCE_DIR})
# The top drive's controllers (issue 13): SoftSpeed's gains in closed form, its cure of stick-slip
# that the stiff drive shows.
add_test(NAME test_control COMMAND python3 ${CMAKE_SOURCE_DIR}/tests/cli/test_control.py $<TARGET_FILE:stickslip> ${CMAKE_SOURCE_DIR})
# stickslip sweep: map's rows, grids, lists, resume (issue 15).
add_test(NAME test_sweep COMMAND python3 ${CMAKE_SOURCE_DIR}/tests/cli/test_sweep.py $<TARGET_FILE:stickslip> ${CMAKE_SOURCE_DIR})
# stickslip ensemble: known answers, sensitivity, threads, resume (issue 15).
add_test(NAME test_ensemble COMMAND python3 ${CMAKE_SOURCE_DIR}/tests/cli/test_ensemble.py $<TARGET_FILE:stickslip> ${CMAKE_SOURCE_DIR})
# map, sweep and ensemble under mpirun -n 2 and 3 (issue 15); skipped with
# the reason when there is no mpirun or no MPI module.
add_test(NAME test_mpi COMMAND python3 ${CMAKE_SOURCE_DIR}/tests/cli/test_mpi.py $<TARGET_FILE:stickslip> ${CMAKE_SOURCE_DIR})
set_tests_properties(test_mpi PROPERTIES SKIP_RETURN_CODE 77)
# stickslip fit on the README's example (issue 14).
add_test(NAME test_fit_example COMMAND python3 ${CMAKE_SOURCE_DIR}/tests/cli/test_fit_example.py $<TARGET_FILE:stickslip> ${CMAKE_SOURCE_DIR})
stickslip_test(test_chain_exact)
# Verdicts of the lumped string through the CLI (issue 10 §1).
add_test(NAME test_verdict COMMAND python3 ${CMAKE_SOURCE_DIR}/tests/cli/test_verdict.py $<TARGET_FILE:stickslip> ${CMAKE_SOURCE_DIR})
# map on the lumped string by verdicts, against cycle and long simulate runs.
add_test(NAME test_map_verdict COMMAND python3 ${CMAKE_SOURCE_DIR}/tests/cli/test_map_verdict.py $<TARGET_FILE:stickslip> ${CMAKE_SOURCE_DIR})
# map --image (issue 12): labelled axes, the caption of the fixed parameters, --zrange.
add_test(NAME test_map_image COMMAND python3 ${CMAKE_SOURCE_DIR}/tests/cli/test_map_image.py $<TARGET_FILE:stickslip> ${CMAKE_SOURCE_DIR})
# stickslip drive: Z and r against their closed forms, the modes against params, the figure (issue 13).
add_test(NAME test_drive COMMAND python3 ${CMAKE_SOURCE_DIR}/tests/cli/test_drive.py $<TARGET_FILE:stickslip> ${CMAKE_SOURCE_DIR})
stickslip_test(test_chain_properties)
stickslip_test(test_chain_verdict)
# The distributed string (issue 11): quarter wave, frequency equations,
# spectrum, energy balance, the closed-form ends against Runge-Kutta.
stickslip_test(test_dstring)
# The distributed string's drive over time and its torque limit (issue 13): a measured speed against
# d'Alembert, the drive's step against hybrid Runge-Kutta, the stall, the lumped string's convergence.
stickslip_test(test_dstring_drive)
stickslip_test(test_dstring_lugre)
stickslip_test(test_dstring_ztorque)
# The motor's power limit and a speed drive's limit on the distributed string (issue 13): closed forms on a
# long string, the lumped string's convergence.
stickslip_test(test_dstring_power)
# Schedules on the distributed string (issue 13): drive.rpm rows as drive.speed_file, a set-point step against
# steep ramps and the lumped string, WOB steps and ramps breaking the bit away exactly, off bottom.
stickslip_test(test_dstring_schedule)
# The drive's switches on the distributed string (issue 13): the lumped string converging on them, bumpless,
# ZTorque switched on in stick-slip, the step API, refusals.
stickslip_test(test_dstring_switch)
target_compile_definitions(test_dstring_switch PRIVATE SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# The well's geometry (issue 11): minimum curvature against hand formulas and a
# textbook example, the soft-string normal force against closed forms, bad surveys.
stickslip_test(test_well)
# Values with units through UDUNITS-2 against the units' exact definitions (issue 12).
stickslip_test(test_units)
# A drill string from a table with units (issue 12).
stickslip_test(test_string_table)
# WITSML 1.4.1.1 tubular and trajectory objects (issue 12), libxml2 loaded on use.
stickslip_test(test_witsml)
# INI configs read by the library (ss_config_load_file / _string, issue 12).
stickslip_test(test_config_ini)
target_compile_definitions(test_config_ini PRIVATE EXAMPLES_DIR="${CMAKE_SOURCE_DIR}/examples")
target_compile_definitions(test_witsml PRIVATE EXAMPLES_DIR="${CMAKE_SOURCE_DIR}/examples")
# The layout of src/ (issue 10): no include circle and no call circle between
# the library's files (includes from the sources, calls from the objects).
add_test(NAME test_layout COMMAND python3 ${CMAKE_SOURCE_DIR}/tests/layout/check_layout.py
         ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/CMakeFiles/stickslip_objects.dir)
# What the program loads (issue 10 §2): the commands that draw nothing load
# none of PLplot, SUNDIALS, LAPACK (LD_DEBUG=libs); plot, map --image and the
# study load PLplot through the plotting module; without the module they fail
# with one line (Python 3 standard library only; no timing).
add_test(NAME test_startup COMMAND python3 ${CMAKE_SOURCE_DIR}/tests/startup/test_startup.py $<TARGET_FILE:stickslip>)
# The distributed string through the CLI (issue 11): closed forms of a straight
# inclined hole, steady rotation, off-bottom start-up (exact and band laws),
# convergence of the lumped string on it, depth profiles.
add_test(NAME test_distributed COMMAND python3 ${CMAKE_SOURCE_DIR}/tests/cli/test_distributed.py $<TARGET_FILE:stickslip> ${CMAKE_SOURCE_DIR})
# A config in field units against its SI twin, command by command (issue 12).
add_test(NAME test_units_cli COMMAND python3 ${CMAKE_SOURCE_DIR}/tests/cli/test_units.py $<TARGET_FILE:stickslip> ${CMAKE_SOURCE_DIR})
# The Python package (issue 16, python/, docs/python.md): pytest on
# python/tests against this build's CLI, and the quickstart example as a
# script. Skipped (CTest's "Not Run", with the reason in the output) when no
# interpreter with NumPy and its headers was found (python/CMakeLists.txt)
# or it has no pytest (Debian: python3-numpy python3-dev python3-pytest).
set(STICKSLIP_PYTHON_TEST_SKIP "${STICKSLIP_PYTHON_SKIP}")
if(STICKSLIP_PYTHON_EXECUTABLE)
  execute_process(COMMAND ${STICKSLIP_PYTHON_EXECUTABLE} -c "import pytest" RESULT_VARIABLE no_pytest
                  OUTPUT_QUIET ERROR_QUIET)
  if(no_pytest)
    set(STICKSLIP_PYTHON_TEST_SKIP "${STICKSLIP_PYTHON_EXECUTABLE} has no pytest (Debian: python3-pytest)")
  endif()
endif()
if(STICKSLIP_PYTHON_TEST_SKIP)
  add_test(NAME test_python COMMAND sh -c "echo test_python skipped: \"$0\"; exit 77" "${STICKSLIP_PYTHON_TEST_SKIP}")
  set_tests_properties(test_python PROPERTIES SKIP_RETURN_CODE 77)
else()
  add_test(NAME test_python COMMAND ${STICKSLIP_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
           ${CMAKE_SOURCE_DIR}/python/tests)
  add_test(NAME test_python_quickstart COMMAND ${STICKSLIP_PYTHON_EXECUTABLE}
           ${CMAKE_SOURCE_DIR}/python/examples/quickstart.py ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(test_python test_python_quickstart PROPERTIES
                       ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;STICKSLIP_CLI=$<TARGET_FILE:stickslip>;MPLBACKEND=Agg")
endif()
