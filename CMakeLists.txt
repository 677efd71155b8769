# lcp: one build for the planner core (lib/), the ECU-sim (firmware_sim/) and tests.
cmake_minimum_required(VERSION 3.25)
project(lcp VERSION 0.1.0 LANGUAGES C CXX)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(LcpOptions)     # LCP_* options, validated
include(LcpWarnings)    # warning and floating-point flags shared by every target

# Eigen is header-only and target-independent, so the host's copy serves cross builds too.
find_package(Eigen3 3.3 REQUIRED NO_MODULE NO_CMAKE_FIND_ROOT_PATH)

add_subdirectory(lib)

if(NOT LCP_LIB_ONLY)
  include(LcpCodegen)   # C codec generated from dbc/lcp.dbc by cantools
  add_subdirectory(firmware_sim)
  if(LCP_BUILD_TESTS)
    enable_testing()
    add_subdirectory(test)
  endif()
endif()
