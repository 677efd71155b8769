# SPDX-License-Identifier: Apache-2.0
# lib/: the planner core. Pure computation: no heap, no I/O, no clock.
# Rooms (lib/src/): math/ (polynomials, least squares), world/ (tracks, predictions,
# scene, lane and gap queries), decide/ (grid, state table, pattern, classifier),
# plan/ (segment-1 and segment-2 candidate search), segments/ (state machine and the
# segment steps), control/ (following law, tracking, envelope); planner.c runs the tick.
add_library(lcp STATIC
  src/error.c
  src/config.c
  src/names.c
  src/inputs.c
  src/input_hold.c
  src/math/poly.c
  src/math/poly_zero.c
  src/math/lsq_fit.cpp
  src/world/predict.c
  src/world/tracks.c
  src/world/collision.c
  src/world/world.c
  src/world/odometry.c
  src/decide/grid.c
  src/decide/state_table.c
  src/decide/pattern.c
  src/decide/behaviour.c
  src/plan/longitudinal.c
  src/plan/lateral.c
  src/plan/lat_eval.c
  src/plan/follower.c
  src/plan/response.c
  src/plan/check.c
  src/control/control.c
  src/segments/fsm.c
  src/segments/change.c
  src/segments/behaviour_step.c
  src/segments/seg1_edges.c
  src/segments/lateral_step.c
  src/segments/paced.c
  src/rules/follow.c
  src/rules/seg1.c
  src/rules/wait.c
  src/rules/seg2.c
  src/outputs.c
  src/planner.c)
# The float build's own sin/cos kernels (math/real.h); host builds keep them in double too,
# for their test against libm (test_fmath).
if(LCP_REAL STREQUAL "float" OR NOT CMAKE_CROSSCOMPILING)
  target_sources(lcp PRIVATE src/math/fmath.c)
endif()
add_library(lcp::lcp ALIAS lcp)
target_include_directories(lcp PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                      $<INSTALL_INTERFACE:include>
                               PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(lcp PRIVATE $<BUILD_INTERFACE:lcp_flags>)
# Capacities are part of the ABI (struct sizes): every user of the library sees them.
target_compile_definitions(lcp PUBLIC LCP_MAX_OBJECTS=${LCP_MAX_OBJECTS})
# The real type too (lcp/lcp_real.h): float for the Cortex-M4F, double on hosts.
if(LCP_REAL STREQUAL "float")
  target_compile_definitions(lcp PUBLIC LCP_REAL_FLOAT=1)
else()
  target_compile_definitions(lcp PUBLIC LCP_REAL_FLOAT=0)
endif()
# An embedded build carries no names: of config fields (lcp_config_field_name()) and of
# enum values (lcp_*_name(), names.c).
if(LCP_EMBEDDED)
  target_compile_definitions(lcp PRIVATE LCP_EMBEDDED=1)
endif()
# No expression in the core is computed in double behind the real type's back.
target_compile_options(lcp PRIVATE -Wdouble-promotion -Wfloat-conversion)

# Eigen: header-only, fixed-size only, never allocating, no exceptions/RTTI, no asserts
# (the core never prints or aborts), no vectorisation (same arithmetic on every target).
target_include_directories(lcp SYSTEM PRIVATE ${EIGEN3_INCLUDE_DIRS})
target_compile_definitions(lcp PRIVATE EIGEN_NO_MALLOC EIGEN_NO_DEBUG EIGEN_DONT_VECTORIZE
                           EIGEN_MAX_STATIC_ALIGN_BYTES=0 EIGEN_NO_IO)
target_compile_options(lcp PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-fno-exceptions -fno-rtti>)
if(NOT CMAKE_CROSSCOMPILING)
  target_link_libraries(lcp PUBLIC m)
endif()

# Install: headers, liblcp.a, lcpConfig.cmake (find_package(lcp) -> lcp::lcp), lcp.pc.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS lcp EXPORT lcpTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/lcp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
install(EXPORT lcpTargets NAMESPACE lcp:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lcp)
configure_package_config_file(${CMAKE_CURRENT_SOURCE_DIR}/lcpConfig.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/lcpConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lcp)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/lcpConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/lcpConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/lcpConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lcp)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/lcp.pc.in ${CMAKE_CURRENT_BINARY_DIR}/lcp.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/lcp.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
