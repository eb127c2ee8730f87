# Benchmarks: built with the project, run by `make bench`; never part of ctest.
# bench_core reports the compile flags it was built with: the global C flags
# plus those of the build type.
string(TOUPPER "${CMAKE_BUILD_TYPE}" STICKSLIP_BENCH_BUILD_TYPE)
string(STRIP "${CMAKE_C_FLAGS} ${CMAKE_C_FLAGS_${STICKSLIP_BENCH_BUILD_TYPE}}" STICKSLIP_BENCH_FLAGS)
if(STICKSLIP_BENCH_FLAGS STREQUAL "")
  set(STICKSLIP_BENCH_FLAGS "(none)")
endif()
set(STICKSLIP_BENCH_FLAGS "${STICKSLIP_BENCH_FLAGS} [build type ${CMAKE_BUILD_TYPE}]")

add_executable(bench_core bench_core.c)
target_link_libraries(bench_core PRIVATE stickslip_static)
target_compile_definitions(bench_core PRIVATE STICKSLIP_BENCH_FLAGS="${STICKSLIP_BENCH_FLAGS}")

# bench_chain: the lumped string's two paths (issue 6).
add_executable(bench_chain bench_chain.c)
target_link_libraries(bench_chain PRIVATE stickslip_static)

# bench_startup: process start of the program's commands beside an empty C
# program's (issue 10 §2); `make bench` runs it on build/stickslip.
add_executable(bench_startup bench_startup.c)
add_executable(startup_floor startup_floor.c)
add_dependencies(bench_startup startup_floor)
# bench_map: the pendulum map and the time history against their floors
# (issue 10 section 2): in process, then the CLI itself as a child process.
add_executable(bench_map bench_map.c)
target_link_libraries(bench_map PRIVATE stickslip_static)
target_compile_definitions(bench_map PRIVATE STICKSLIP_CLI="$<TARGET_FILE:stickslip>")
add_dependencies(bench_map stickslip)
# bench_dstring: the distributed string's real-time factor at 1 m and 10 m
# cells and its memory (issue 11).
add_executable(bench_dstring bench_dstring.c)
target_link_libraries(bench_dstring PRIVATE stickslip_static)
# bench_fit: `fit` of 3 parameters on a 4 s window of 1 kHz data, pendulum
# and 20-element lumped string (issue 14).
add_executable(bench_fit bench_fit.c)
target_link_libraries(bench_fit PRIVATE stickslip_static)
