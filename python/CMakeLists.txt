# The Python package (issue 16, docs/python.md): the extension stickslip._core
# (python/stickslip/_core.c, the CPython C API) with the static library linked
# in, and the package's Python files beside it in build/python/stickslip, so
# that PYTHONPATH=build/python imports it (the tests) and scripts/
# install-python.sh copies that folder into a virtual environment.
# The interpreter is the first of $PYTHON (or -DPYTHON=...), /usr/bin/python3
# and python3 on PATH that imports NumPy and has its C headers (Debian:
# python3-numpy, python3-dev): a python3 on PATH without NumPy (pyenv, say)
# does not hide Debian's. Without one the package is not built and
# test_python says why (STICKSLIP_PYTHON_SKIP). Not with the sanitizers: the
# extension would need their run-time loaded before the interpreter starts.
set(STICKSLIP_PYTHON AUTO CACHE STRING "Build the Python package: AUTO (when an interpreter with NumPy and headers is found), ON or OFF")
set(PYTHON "$ENV{PYTHON}" CACHE STRING "The Python interpreter for the package (default: /usr/bin/python3, then python3)")
set(STICKSLIP_PYTHON_SKIP "" PARENT_SCOPE)
set(STICKSLIP_PYTHON_EXECUTABLE "" PARENT_SCOPE)

if(STICKSLIP_PYTHON STREQUAL "OFF")
  message(STATUS "stickslip: the Python package is not built (-DSTICKSLIP_PYTHON=OFF)")
  set(STICKSLIP_PYTHON_SKIP "the Python package is switched off (-DSTICKSLIP_PYTHON=OFF)" PARENT_SCOPE)
  return()
endif()
if(STICKSLIP_SANITIZE OR CMAKE_C_FLAGS MATCHES "sanitize")
  message(STATUS "stickslip: the Python package is not built in a sanitizer build")
  set(STICKSLIP_PYTHON_SKIP "a sanitizer build: the extension needs the sanitizer run-time before the interpreter" PARENT_SCOPE)
  return()
endif()

set(candidates "")
if(PYTHON)
  list(APPEND candidates "${PYTHON}")
endif()
find_program(STICKSLIP_PATH_PYTHON3 NAMES python3)
list(APPEND candidates /usr/bin/python3 ${STICKSLIP_PATH_PYTHON3})
set(chosen "")
set(tried "")
foreach(py IN LISTS candidates)
  if(NOT EXISTS "${py}")
    continue()
  endif()
  execute_process(COMMAND "${py}" -c "import numpy, sysconfig, os; h = sysconfig.get_paths()['include']; assert os.path.exists(os.path.join(h, 'Python.h')), h; print(numpy.__version__)"
                  RESULT_VARIABLE bad OUTPUT_VARIABLE numpy_version OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(NOT bad)
    set(chosen "${py}")
    break()
  endif()
  list(APPEND tried "${py}")
endforeach()
if(NOT chosen)
  set(why "no Python 3 with NumPy and its headers (tried: ${tried}; Debian: python3-numpy python3-dev, scripts/install-deps.sh --python)")
  if(STICKSLIP_PYTHON STREQUAL "ON")
    message(FATAL_ERROR "stickslip: ${why}")
  endif()
  message(STATUS "stickslip: the Python package is not built: ${why}")
  set(STICKSLIP_PYTHON_SKIP "${why}" PARENT_SCOPE)
  return()
endif()
set(Python3_EXECUTABLE "${chosen}" CACHE FILEPATH "The interpreter of the Python package" FORCE)
find_package(Python3 COMPONENTS Interpreter Development.Module REQUIRED)
message(STATUS "stickslip: Python package for ${Python3_EXECUTABLE} (Python ${Python3_VERSION}, NumPy ${numpy_version})")

set(STICKSLIP_PYTHON_DIR ${CMAKE_BINARY_DIR}/python/stickslip)
Python3_add_library(stickslip_python MODULE WITH_SOABI stickslip/_core.c)
set_target_properties(stickslip_python PROPERTIES OUTPUT_NAME _core LIBRARY_OUTPUT_DIRECTORY ${STICKSLIP_PYTHON_DIR}
                      C_VISIBILITY_PRESET hidden)
target_compile_definitions(stickslip_python PRIVATE STICKSLIP_VERSION="${PROJECT_VERSION}")
target_link_libraries(stickslip_python PRIVATE stickslip_static)
# The library's symbols stay inside the extension (no clash with another copy).
target_link_options(stickslip_python PRIVATE -Wl,--exclude-libs,ALL)
# the package's Python files beside the extension, copied at every build when changed
add_custom_target(stickslip_python_files ALL
                  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/stickslip/__init__.py
                          ${STICKSLIP_PYTHON_DIR}/__init__.py
                  DEPENDS stickslip_python)
set(STICKSLIP_PYTHON_EXECUTABLE "${Python3_EXECUTABLE}" PARENT_SCOPE)
