# stickslip: exact torsional stick-slip of drill strings.
# The library (static and shared) needs libm, LAPACK and SUNDIALS CVODE (the
# lumped string); the CLI adds inih, cJSON, PLplot and OpenMP.
cmake_minimum_required(VERSION 3.25)
project(stickslip VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(STICKSLIP_WERROR "Treat warnings as errors" OFF)
option(STICKSLIP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

include(GNUInstallDirs)
include(CTest)
find_package(PkgConfig REQUIRED)

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow)
if(STICKSLIP_WERROR)
  add_compile_options(-Werror)
endif()
if(STICKSLIP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# Source revision for --version.
execute_process(COMMAND git describe --always --dirty --abbrev=12
                WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
                OUTPUT_VARIABLE STICKSLIP_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET)
if(NOT STICKSLIP_REVISION)
  set(STICKSLIP_REVISION "unknown")
endif()

set(STICKSLIP_SOURCES
  src/core/error.c
  src/core/number.c
  src/core/csv.c
  src/core/status.c
  src/core/return_map.c
  src/core/gsl_library.c
  src/laws/damping_kelvin_voigt.c
  src/laws/damping_paper.c
  src/laws/damping_registry.c
  src/laws/damping_viscous_bit.c
  src/laws/friction_coulomb.c
  src/laws/friction_exponential.c
  src/laws/friction_lugre.c
  src/laws/friction_registry.c
  src/model/string_model.c
  src/model/string_table.c
  src/model/speed_profile.c
  src/control/drive_impedance.c
  src/formats/xml_library.c
  src/formats/witsml.c
  src/well/soft_string.c
  src/well/survey.c
  src/well/survey_csv.c
  src/pendulum/boundary.c
  src/pendulum/critical.c
  src/pendulum/cycle.c
  src/pendulum/oscillator.c
  src/pendulum/solver.c
  src/pendulum/system.c
  src/pendulum/trajectory.c
  src/config/config.c
  src/units/units.c
  src/units/oilfield.c
  src/units/unit_columns.c
  src/config/config_chain.c
  src/config/config_schedule.c
  src/config/config_distributed.c
  src/config/config_drive_profile.c
  src/config/config_drive_facts.c
  src/config/config_ini.c
  src/config/config_write.c
  src/config/config_verdict.c
  src/config/config_warnings.c
  src/config/config_string_verdict.c
  src/config/paper_case.c
  src/config/settings.c
  src/sweep/param_boundary.c
  src/sweep/map_cell.c
  src/sweep/sampling.c
  src/sim/sim.c
  src/chain/chain.c
  src/chain/chain_analysis.c
  src/chain/chain_build.c
  src/chain/chain_certify.c
  src/chain/chain_cvode.c
  src/chain/chain_dynamics.c
  src/chain/chain_exact.c
  src/chain/chain_modes.c
  src/chain/chain_run.c
  src/chain/chain_verdict.c
  src/chain/chain_window.c
  src/chain/verdict_ring.c
  src/distributed/dstring.c
  src/distributed/dstring_analysis.c
  src/distributed/dstring_drive.c
  src/distributed/dstring_drive_limit.c
  src/distributed/dstring_profile.c
  src/distributed/dstring_ends.c
  src/distributed/dstring_switch.c
  src/distributed/dstring_modes.c
  src/distributed/dstring_run.c
  src/distributed/dstring_verdict.c
  src/distributed/dstring_certify.c
  src/fit/record.c
  src/fit/fit_model.c
  src/fit/fit_compare.c
  src/fit/fit.c
)
# The distributed string's node loop is written without branches; the
# compiler puts it in vector lanes only when it may take FP comparisons as
# not trapping (no exception flags are read anywhere; values are the same).
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(src/distributed/dstring_run.c PROPERTIES COMPILE_OPTIONS -fno-trapping-math)
endif()
# LAPACK (eigen-decompositions of the lumped string) and SUNDIALS CVODE with
# its serial vector and dense solver (Debian: liblapack-dev, libsundials-dev,
# which ships no pkg-config file).
pkg_check_modules(LAPACK REQUIRED IMPORTED_TARGET lapack)
set(STICKSLIP_SUNDIALS_LIBS "")
foreach(component cvode nvecserial sunmatrixdense sunlinsoldense sunmatrixband sunlinsolband)
  find_library(SUNDIALS_${component}_LIBRARY NAMES sundials_${component} REQUIRED)
  list(APPEND STICKSLIP_SUNDIALS_LIBS ${SUNDIALS_${component}_LIBRARY})
endforeach()
find_path(SUNDIALS_INCLUDE_DIR cvode/cvode.h REQUIRED)
# UDUNITS-2 (values with units, issue 12; Debian: libudunits2-dev, no
# pkg-config file) and the expat it reads its XML database with.
find_library(UDUNITS2_LIBRARY NAMES udunits2 REQUIRED)
find_path(UDUNITS2_INCLUDE_DIR udunits2.h PATH_SUFFIXES udunits2 REQUIRED)
find_library(EXPAT_LIBRARY NAMES expat REQUIRED)
find_package(Threads REQUIRED)
# libxml2 (WITSML, issue 12): its headers at build time; the library itself
# is loaded with dlopen when a WITSML file is read (src/formats/xml_library.c).
pkg_check_modules(LIBXML2 REQUIRED libxml-2.0)
# GSL (nonlinear least squares and quasi-random points, issue 14; Debian:
# libgsl-dev): its headers at build time; the library is loaded with dlopen
# on the first fit (src/core/gsl_library.c).
find_path(GSL_INCLUDE_DIR gsl/gsl_multifit_nlinear.h REQUIRED)
# inih reads INI configs (ss_config_load_file, src/config/config_ini.c).
pkg_check_modules(INIH REQUIRED IMPORTED_TARGET inih)

add_library(stickslip_objects OBJECT ${STICKSLIP_SOURCES})
target_include_directories(stickslip_objects PRIVATE ${SUNDIALS_INCLUDE_DIR} ${UDUNITS2_INCLUDE_DIR}
                           ${LIBXML2_INCLUDE_DIRS} ${INIH_INCLUDE_DIRS} ${GSL_INCLUDE_DIR})
set_target_properties(stickslip_objects PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(stickslip_objects
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_definitions(stickslip_objects PRIVATE
  STICKSLIP_VERSION="${PROJECT_VERSION}" STICKSLIP_REVISION="${STICKSLIP_REVISION}")

add_library(stickslip_static STATIC $<TARGET_OBJECTS:stickslip_objects>)
add_library(stickslip_shared SHARED $<TARGET_OBJECTS:stickslip_objects>)
foreach(lib stickslip_static stickslip_shared)
  set_target_properties(${lib} PROPERTIES OUTPUT_NAME stickslip)
  target_include_directories(${lib} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${lib} PUBLIC ${STICKSLIP_SUNDIALS_LIBS} PkgConfig::LAPACK PkgConfig::INIH ${UDUNITS2_LIBRARY}
                        ${EXPAT_LIBRARY}
                        Threads::Threads ${CMAKE_DL_LIBS} m)
endforeach()
set_target_properties(stickslip_shared PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})

# The program links SUNDIALS, LAPACK, BLAS and their Fortran run-time
# statically when Debian ships the archives (libsundials-dev, liblapack-dev,
# libblas-dev, libgfortran-NN-dev through gfortran): the pendulum's commands
# then load none of them at start-up (issue 10 §2), and the lumped string's
# code is in the program, mapped but only read when used. Where an archive is
# missing it falls back to the shared library (named in a configure message).
option(STICKSLIP_STATIC_NUMERICS "Link the program's SUNDIALS/LAPACK/BLAS statically when the archives exist" ON)
set(STICKSLIP_CLI_NUMERICS "")
set(STICKSLIP_CLI_NUMERICS_SHARED "")
function(stickslip_static_or_shared var name shared)
  set(found "")
  if(STICKSLIP_STATIC_NUMERICS)
    find_library(STICKSLIP_STATIC_${name} NAMES lib${name}.a)
    if(NOT STICKSLIP_STATIC_${name})
      # The compiler's own run-time archives (libgfortran.a, libquadmath.a).
      execute_process(COMMAND ${CMAKE_C_COMPILER} -print-file-name=lib${name}.a
                      OUTPUT_VARIABLE compiler_archive OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
      if(IS_ABSOLUTE "${compiler_archive}" AND EXISTS "${compiler_archive}")
        set(STICKSLIP_STATIC_${name} "${compiler_archive}" CACHE FILEPATH "lib${name}.a" FORCE)
      endif()
    endif()
    set(found ${STICKSLIP_STATIC_${name}})
  endif()
  if(found)
    set(${var} ${${var}} ${found} PARENT_SCOPE)
  else()
    if(STICKSLIP_STATIC_NUMERICS)
      message(STATUS "stickslip: no lib${name}.a, the program loads ${shared} at start-up")
    endif()
    set(${var} ${${var}} ${shared} PARENT_SCOPE)
  endif()
endfunction()
foreach(component cvode sunlinsoldense sunlinsolband sunmatrixdense sunmatrixband nvecserial)
  stickslip_static_or_shared(STICKSLIP_CLI_NUMERICS sundials_${component} ${SUNDIALS_${component}_LIBRARY})
endforeach()
stickslip_static_or_shared(STICKSLIP_CLI_NUMERICS lapack PkgConfig::LAPACK)
stickslip_static_or_shared(STICKSLIP_CLI_NUMERICS blas PkgConfig::LAPACK)
stickslip_static_or_shared(STICKSLIP_CLI_NUMERICS gfortran gfortran)
stickslip_static_or_shared(STICKSLIP_CLI_NUMERICS quadmath quadmath)
# UDUNITS-2 and expat linked in too: a run whose values carry no unit loads
# neither (and never reads the unit database).
stickslip_static_or_shared(STICKSLIP_CLI_NUMERICS udunits2 ${UDUNITS2_LIBRARY})
stickslip_static_or_shared(STICKSLIP_CLI_NUMERICS expat ${EXPAT_LIBRARY})
list(REMOVE_DUPLICATES STICKSLIP_CLI_NUMERICS)

# inih is small and ships libinih.a: linked in, one library fewer to load.
set(STICKSLIP_CLI_INIH "")
stickslip_static_or_shared(STICKSLIP_CLI_INIH inih PkgConfig::INIH)
pkg_check_modules(CJSON REQUIRED IMPORTED_TARGET libcjson)
find_package(OpenMP REQUIRED COMPONENTS C) # stickslip map runs its cells in parallel
# The figures (cli/plot*.c, cli/figures.c, cli/cmd_plot.c): PLplot, CLI only,
# and only in the plotting module (below).
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)

add_executable(stickslip
  $<TARGET_OBJECTS:stickslip_objects>
  cli/main.c
  cli/options.c
  cli/output.c
  cli/json_out.c
  cli/progress.c
  cli/cmd_study.c
  cli/cmd_params.c
  cli/cmd_cycle.c
  cli/cmd_critical.c
  cli/cmd_simulate.c
  cli/cmd_keys.c
  cli/cmd_map.c
  cli/cells.c
  cli/cmd_sweep.c
  cli/cmd_ensemble.c
  cli/checkpoint.c
  cli/farm.c
  cli/critical_farm.c
  cli/map_image.c
  cli/map_labels.c
  cli/format.c
  cli/history.c
  cli/units_out.c
  cli/plot_names.c
  cli/plot_loader.c
  cli/plot_data.c
  cli/plot_csv.c
  cli/page.c
  cli/data_plot_read.c
  cli/depth_plot_data.c
  cli/figures.c
  cli/cmd_plot.c
  cli/cmd_drive.c
  cli/cmd_fit.c
  cli/lumped.c
  cli/distributed.c
)
target_include_directories(stickslip PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cli)
target_compile_definitions(stickslip PRIVATE
  STICKSLIP_VERSION="${PROJECT_VERSION}" STICKSLIP_REVISION="${STICKSLIP_REVISION}")
target_include_directories(stickslip PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include ${INIH_INCLUDE_DIRS})
target_link_libraries(stickslip PRIVATE "$<LINK_GROUP:RESCAN,${STICKSLIP_CLI_NUMERICS}>" m
                      ${STICKSLIP_CLI_INIH} PkgConfig::CJSON OpenMP::OpenMP_C ${CMAKE_DL_LIBS})
# libgfortran.a's unwinder from libgcc_eh.a, not libgcc_s.so: one library
# fewer at start-up. libgomp (the map's threads) and cJSON (no archive in
# Debian) stay shared: bench_startup puts each at about 0.1 ms.
if(STICKSLIP_STATIC_gfortran AND CMAKE_C_COMPILER_ID MATCHES "GNU|Clang" AND NOT STICKSLIP_SANITIZE)
  target_link_options(stickslip PRIVATE -static-libgcc)
endif()

# The plotting module (cli/plot_module.h): every PLplot call, loaded by the
# program with dlopen only when it draws, so that PLplot and its libraries
# never slow the start of the commands that do not. stickslip-plot.so sits
# beside the program in the build tree and in LIBDIR/stickslip when installed;
# the program looks in both, the second by this path from its own folder.
file(RELATIVE_PATH STICKSLIP_PLOT_MODULE_REL "/prefix/${CMAKE_INSTALL_BINDIR}" "/prefix/${CMAKE_INSTALL_LIBDIR}/stickslip")
set_source_files_properties(cli/plot_loader.c PROPERTIES
  COMPILE_DEFINITIONS "STICKSLIP_PLOT_MODULE_REL=\"${STICKSLIP_PLOT_MODULE_REL}\"")
add_library(stickslip_plot MODULE cli/plot_module.c cli/plot.c cli/plot_names.c cli/map_image_draw.c
            cli/depth_plot_draw.c cli/data_plot_draw.c cli/drive_plot_draw.c)
set_target_properties(stickslip_plot PROPERTIES OUTPUT_NAME stickslip-plot PREFIX "" SUFFIX ".so"
                      C_VISIBILITY_PRESET hidden)
target_include_directories(stickslip_plot PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cli ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(stickslip_plot PRIVATE PkgConfig::PLPLOT m)
if(NOT STICKSLIP_SANITIZE AND NOT CMAKE_C_FLAGS MATCHES "sanitize")
  target_link_options(stickslip_plot PRIVATE -Wl,--no-undefined) # all it needs is PLplot, libm and libc
endif()
add_dependencies(stickslip stickslip_plot) # building the program builds what it draws with

# The MPI module (cli/mpi_module.h): MPI_Init and point-to-point calls,
# loaded by the program only under mpirun (cli/farm.c), built when an MPI is
# found (Debian: libopenmpi-dev, scripts/install-deps.sh --mpi). Without it
# the program is the same and refuses to run under mpirun with several ranks.
option(STICKSLIP_MPI "Build the MPI module when an MPI is found" ON)
if(STICKSLIP_MPI)
  find_package(MPI COMPONENTS C QUIET)
endif()
if(STICKSLIP_MPI AND MPI_C_FOUND)
  add_library(stickslip_mpi MODULE cli/mpi_module.c)
  set_target_properties(stickslip_mpi PROPERTIES OUTPUT_NAME stickslip-mpi PREFIX "" SUFFIX ".so"
                        C_VISIBILITY_PRESET hidden)
  target_include_directories(stickslip_mpi PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cli)
  target_link_libraries(stickslip_mpi PRIVATE MPI::MPI_C)
  add_dependencies(stickslip stickslip_mpi)
  install(TARGETS stickslip_mpi LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/stickslip)
  set(STICKSLIP_HAVE_MPI 1)
  message(STATUS "stickslip: MPI module built (${MPI_C_LIB_NAMES})")
else()
  set(STICKSLIP_HAVE_MPI 0)
  message(STATUS "stickslip: no MPI found: the program runs alone (install libopenmpi-dev for mpirun)")
endif()

# The Python package (python/, docs/python.md): when an interpreter with NumPy is found.
add_subdirectory(python)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
add_subdirectory(bench)
# bench_plot: drawing time of the study's figures (README, "Figures"); not in ctest.
add_executable(bench_plot bench/bench_plot.c cli/plot.c cli/plot_names.c cli/plot_data.c cli/page.c cli/output.c cli/options.c cli/history.c cli/units_out.c cli/format.c
               cli/distributed.c cli/lumped.c cli/json_out.c)
target_include_directories(bench_plot PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cli)
target_link_libraries(bench_plot PRIVATE stickslip_static PkgConfig::INIH PkgConfig::CJSON PkgConfig::PLPLOT)
set_target_properties(bench_plot PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/bench)

# Installation: headers, libraries, CLI, pkg-config file.
install(FILES include/stickslip.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/stickslip DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS stickslip_static stickslip_shared stickslip
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS stickslip_plot LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/stickslip)
file(RELATIVE_PATH STICKSLIP_PC_TO_PREFIX "/prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/prefix")
configure_file(stickslip.pc.in ${CMAKE_CURRENT_BINARY_DIR}/stickslip.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/stickslip.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
