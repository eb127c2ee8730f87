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
  src/core/status.c
  src/core/return_map.c
  src/laws/damping_kelvin_voigt.c
  src/laws/damping_paper.c
  src/laws/damping_registry.c
  src/laws/damping_viscous_bit.c
  src/laws/friction_coulomb.c
  src/laws/friction_exponential.c
  src/laws/friction_registry.c
  src/model/string_model.c
  src/pendulum/boundary.c
  src/pendulum/critical.c
  src/pendulum/cycle.c
  src/pendulum/oscillator.c
  src/pendulum/solver.c
  src/pendulum/system.c
  src/pendulum/trajectory.c
  src/config/config.c
  src/config/config_chain.c
  src/config/number.c
  src/config/paper_case.c
  src/config/settings.c
  src/sweep/param_boundary.c
  src/chain/chain.c
  src/chain/chain_analysis.c
  src/chain/chain_build.c
  src/chain/chain_cvode.c
  src/chain/chain_dynamics.c
  src/chain/chain_exact.c
  src/chain/chain_modes.c
  src/chain/chain_run.c
  src/chain/chain_verdict.c
)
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

add_library(stickslip_objects OBJECT ${STICKSLIP_SOURCES})
target_include_directories(stickslip_objects PRIVATE ${SUNDIALS_INCLUDE_DIR})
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
  target_link_libraries(${lib} PUBLIC ${STICKSLIP_SUNDIALS_LIBS} PkgConfig::LAPACK m)
endforeach()
set_target_properties(stickslip_shared PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})

pkg_check_modules(INIH REQUIRED IMPORTED_TARGET inih)
pkg_check_modules(CJSON REQUIRED IMPORTED_TARGET libcjson)
find_package(OpenMP REQUIRED COMPONENTS C) # stickslip map runs its cells in parallel
# The figures (cli/plot*.c, cli/figures.c, cli/cmd_plot.c): PLplot, CLI only.
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)

add_executable(stickslip
  cli/main.c
  cli/options.c
  cli/output.c
  cli/json_out.c
  cli/cmd_study.c
  cli/cmd_params.c
  cli/cmd_cycle.c
  cli/cmd_critical.c
  cli/cmd_simulate.c
  cli/cmd_keys.c
  cli/cmd_map.c
  cli/map_image.c
  cli/format.c
  cli/history.c
  cli/plot.c
  cli/plot_data.c
  cli/plot_csv.c
  cli/figures.c
  cli/cmd_plot.c
  cli/lumped.c
)
target_include_directories(stickslip PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cli)
target_compile_definitions(stickslip PRIVATE
  STICKSLIP_VERSION="${PROJECT_VERSION}" STICKSLIP_REVISION="${STICKSLIP_REVISION}")
target_link_libraries(stickslip PRIVATE stickslip_static PkgConfig::INIH PkgConfig::CJSON PkgConfig::PLPLOT OpenMP::OpenMP_C)

if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
add_subdirectory(bench)
# bench_plot: drawing time of the study's figures (README, "Figures"); not in ctest.
add_executable(bench_plot bench/bench_plot.c cli/plot.c cli/plot_data.c cli/output.c cli/options.c cli/history.c cli/format.c)
target_include_directories(bench_plot PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cli)
target_link_libraries(bench_plot PRIVATE stickslip_static PkgConfig::INIH PkgConfig::PLPLOT)
set_target_properties(bench_plot PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/bench)

# Installation: headers, libraries, CLI, pkg-config file.
install(FILES include/stickslip.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/stickslip DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS stickslip_static stickslip_shared stickslip
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
file(RELATIVE_PATH STICKSLIP_PC_TO_PREFIX "/prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/prefix")
configure_file(stickslip.pc.in ${CMAKE_CURRENT_BINARY_DIR}/stickslip.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/stickslip.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
