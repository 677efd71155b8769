# SPDX-License-Identifier: Apache-2.0
# lcp: one build for the planner core (lib/), the ECU-sim (firmware_sim/) and tests.
cmake_minimum_required(VERSION 3.25)
# The one version source: VERSION (read by the tools too; `lcp --version`, `lcp-ecu --version`).
file(STRINGS "${CMAKE_CURRENT_SOURCE_DIR}/VERSION" LCP_VERSION LIMIT_COUNT 1)
project(lcp VERSION ${LCP_VERSION} LANGUAGES C CXX)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(LcpOptions)     # LCP_* options, validated
include(LcpWarnings)    # warning and floating-point flags shared by every target

# Eigen is header-only and target-independent, so the host's copy serves cross builds too.
find_package(Eigen3 3.3 REQUIRED NO_MODULE NO_CMAKE_FIND_ROOT_PATH)

add_subdirectory(lib)

# The tick bench for the emulated Cortex-M4F: the bare-metal image in cross builds, its
# host twin and the QEMU instruction-counting plugin in host builds.
if(NOT LCP_FUZZ AND (CMAKE_CROSSCOMPILING OR NOT LCP_LIB_ONLY))
  add_subdirectory(test/bench/m4)
endif()

if(NOT LCP_LIB_ONLY)
  # lcp-ecu carries every object slot of the DBC into the planner, so it needs
  # LCP_MAX_OBJECTS >= the slots (firmware_sim/rx.h has the #error); a smaller planner
  # is built and tested on its own.
  file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/dbc/lcp.dbc _lcp_slots REGEX "^BO_ [0-9]+ OBJ_A_[0-9]+:")
  list(LENGTH _lcp_slots LCP_DBC_OBJ_SLOTS)
  if(LCP_MAX_OBJECTS LESS LCP_DBC_OBJ_SLOTS)
    set(LCP_WITH_ECU OFF)
    message(STATUS "lcp: LCP_MAX_OBJECTS=${LCP_MAX_OBJECTS} < ${LCP_DBC_OBJ_SLOTS} DBC object slots: "
                   "building lib/ and its tests without lcp-ecu")
  else()
    set(LCP_WITH_ECU ON)
    include(LcpCodegen)   # C codec generated from dbc/lcp.dbc by cantools
    add_subdirectory(firmware_sim)
  endif()
  if(LCP_FUZZ AND LCP_WITH_ECU)
    add_subdirectory(test/fuzz)
  endif()
  if(LCP_BUILD_TESTS)
    enable_testing()
    add_subdirectory(test)
  endif()
endif()
