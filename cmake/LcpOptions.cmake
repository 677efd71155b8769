# SPDX-License-Identifier: Apache-2.0
# LCP_* options. Every value is validated: an unknown LCP_* variable or a bad value
# stops configuration with a message that names it.

set(LCP_KNOWN_OPTIONS LCP_LIB_ONLY LCP_BUILD_TESTS LCP_SANITIZE LCP_COVERAGE LCP_PYTHON
    LCP_EIGEN_RUNTIME_CHECK LCP_MAX_OBJECTS LCP_FUZZ LCP_REAL LCP_EMBEDDED)

option(LCP_LIB_ONLY "Build only lib/ (cross builds)" OFF)
option(LCP_BUILD_TESTS "Build the cmocka unit tests" ON)
option(LCP_COVERAGE "Instrument for gcov coverage" OFF)
option(LCP_FUZZ "Build the libFuzzer targets (clang; implies ASan + UBSan)" OFF)
option(LCP_EMBEDDED "Embedded build of lib/: no names of config fields and enum values (lcp_config_field_name(), lcp_*_name())" OFF)
option(LCP_EIGEN_RUNTIME_CHECK "Tests run with EIGEN_RUNTIME_NO_MALLOC checks" ON)
set(LCP_SANITIZE "none" CACHE STRING "Sanitizers: none or address,undefined")
set_property(CACHE LCP_SANITIZE PROPERTY STRINGS none address,undefined)
set(LCP_PYTHON "${CMAKE_CURRENT_SOURCE_DIR}/.venv/bin/python" CACHE FILEPATH
    "Python with cantools (the project venv made by tools/lcp)")

foreach(opt LCP_LIB_ONLY LCP_BUILD_TESTS LCP_COVERAGE LCP_EIGEN_RUNTIME_CHECK LCP_FUZZ LCP_EMBEDDED)
  if(NOT "${${opt}}" MATCHES "^(ON|OFF|TRUE|FALSE|0|1|YES|NO)$")
    message(FATAL_ERROR "${opt}=${${opt}} is not a boolean (use ON or OFF)")
  endif()
endforeach()
if(NOT LCP_SANITIZE MATCHES "^(none|address,undefined)$")
  message(FATAL_ERROR "LCP_SANITIZE=${LCP_SANITIZE}: expected none or address,undefined")
endif()
set(LCP_MAX_OBJECTS 32 CACHE STRING "Neighbour objects per tick (1..64); part of the library ABI")
if(NOT LCP_MAX_OBJECTS MATCHES "^[0-9]+$" OR LCP_MAX_OBJECTS LESS 1 OR LCP_MAX_OBJECTS GREATER 64)
  message(FATAL_ERROR "LCP_MAX_OBJECTS=${LCP_MAX_OBJECTS}: expected a whole number in 1..64")
endif()
set(LCP_REAL "double" CACHE STRING "The core's real type (lcp_real_t): double or float; part of the library ABI")
set_property(CACHE LCP_REAL PROPERTY STRINGS double float)
if(NOT LCP_REAL MATCHES "^(double|float)$")
  message(FATAL_ERROR "LCP_REAL=${LCP_REAL}: expected double or float")
endif()
if(LCP_FUZZ AND NOT CMAKE_C_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "LCP_FUZZ needs clang (libFuzzer): use the fuzz preset")
endif()
if(LCP_COVERAGE AND NOT LCP_SANITIZE STREQUAL "none")
  message(FATAL_ERROR "LCP_COVERAGE and LCP_SANITIZE cannot be combined")
endif()

get_cmake_property(_lcp_vars CACHE_VARIABLES)
foreach(v ${_lcp_vars})
  if(v MATCHES "^LCP_" AND NOT v IN_LIST LCP_KNOWN_OPTIONS)
    message(FATAL_ERROR "unknown option ${v}; known LCP_* options: ${LCP_KNOWN_OPTIONS}")
  endif()
endforeach()
