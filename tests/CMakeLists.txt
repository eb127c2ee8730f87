# Each tests/test_*.c is one CTest test linked against the static library.
function(stickslip_test name)
  add_executable(${name} ${name}.c)
  target_link_libraries(${name} PRIVATE stickslip_static)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests ${CMAKE_SOURCE_DIR}/src)
  add_test(NAME ${name} COMMAND ${name})
endfunction()

stickslip_test(test_paper)
