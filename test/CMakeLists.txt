# SPDX-License-Identifier: Apache-2.0
# Tests: cmocka unit tests (test/unit), run through ctest. Python tests live in test/py
# and test/vcan and are run by `tools/lcp test`.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)

add_library(lcp_test_support STATIC unit/sim_helper.c)
# Unit tests may include lib/'s private headers by path (lib/src/private_api.h).
target_include_directories(lcp_test_support PUBLIC unit ${PROJECT_SOURCE_DIR}/lib/src)
target_link_libraries(lcp_test_support PUBLIC lcp PRIVATE lcp_flags)

# lcp_unit_test(NAME SOURCES...): one cmocka executable, one ctest entry.
function(lcp_unit_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE lcp lcp_test_support PkgConfig::CMOCKA lcp_flags m)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "CMOCKA_MESSAGE_OUTPUT=stdout")
endfunction()

lcp_unit_test(test_poly unit/test_poly.c)
lcp_unit_test(test_math_edges unit/test_math_edges.c)
lcp_unit_test(test_control_law unit/test_control_law.c)
lcp_unit_test(test_grid unit/test_grid.c)
lcp_unit_test(test_grid_boundaries unit/test_grid_boundaries.c)
lcp_unit_test(test_pattern_rows unit/test_pattern_rows.c)
lcp_unit_test(test_predict unit/test_predict.c)
lcp_unit_test(test_world_edges unit/test_world_edges.c)
lcp_unit_test(test_collision unit/test_collision.c)
lcp_unit_test(test_collision_edges unit/test_collision_edges.c)
lcp_unit_test(test_segments unit/test_segments.c)
lcp_unit_test(test_seg1_edges unit/test_seg1_edges.c)
lcp_unit_test(test_change_edges unit/test_change_edges.c)
lcp_unit_test(test_start_share unit/test_start_share.c)
lcp_unit_test(test_candidate_counts unit/test_candidate_counts.c)
lcp_unit_test(test_plan_costs unit/test_plan_costs.c)
lcp_unit_test(test_behaviour unit/test_behaviour.c)
lcp_unit_test(test_behaviour_scores unit/test_behaviour_scores.c)
lcp_unit_test(test_config unit/test_config.c)
lcp_unit_test(test_config_table unit/test_config_table.c)
lcp_unit_test(test_config_names unit/test_config_names.c)
lcp_unit_test(test_names_embedded unit/test_names_embedded.c)
lcp_unit_test(test_planner unit/test_planner.c)
lcp_unit_test(test_planner_edges unit/test_planner_edges.c)
lcp_unit_test(test_rules unit/test_rules.c)
lcp_unit_test(test_rules_edges unit/test_rules_edges.c)
lcp_unit_test(test_inputs unit/test_inputs.c)
lcp_unit_test(test_input_ranges unit/test_input_ranges.c)
lcp_unit_test(test_fsm unit/test_fsm.c)
lcp_unit_test(test_check_profiles unit/test_check_profiles.c)
lcp_unit_test(test_follower_response unit/test_follower_response.c)
lcp_unit_test(test_state_edges unit/test_state_edges.c)
lcp_unit_test(test_edges unit/test_edges.c)
lcp_unit_test(test_small_edges unit/test_small_edges.c)
lcp_unit_test(test_reasons unit/test_reasons.c)
lcp_unit_test(test_decisions unit/test_decisions.c)
lcp_unit_test(test_plan_order unit/test_plan_order.c)
lcp_unit_test(test_fmath unit/test_fmath.c)

# Determinism across optimisation levels: the same 60+ s closed-loop run, built from the
# same sources at -O0 and at -O2, must print the same hash of every output.
set(LCP_CORE_SOURCES_FOR_O0 "")
get_target_property(_lcp_srcs lcp SOURCES)
foreach(s ${_lcp_srcs})
  list(APPEND LCP_CORE_SOURCES_FOR_O0 ${PROJECT_SOURCE_DIR}/lib/${s})
endforeach()
# Both real types: lcp_real_t = double (det_run_O0/O2) and float (det_run_float_O0/O2).
foreach(real double float)
  foreach(opt O0 O2)
    if(real STREQUAL "double")
      set(_det det_run_${opt})
      set(_float 0)
    else()
      set(_det det_run_float_${opt})
      set(_float 1)
    endif()
    add_executable(${_det} unit/det_run.c unit/sim_helper.c ${LCP_CORE_SOURCES_FOR_O0})
    target_include_directories(${_det} PRIVATE ${PROJECT_SOURCE_DIR}/lib/include
                               ${PROJECT_SOURCE_DIR}/lib/src unit)
    target_include_directories(${_det} SYSTEM PRIVATE ${EIGEN3_INCLUDE_DIRS})
    # Eigen asserts on, EIGEN_RUNTIME_NO_MALLOC (instead of EIGEN_NO_MALLOC, which Eigen
    # gives precedence): an allocation inside the fit would abort this run.
    # LCP_FSM_TRAP: an illegal segment transition stops the run.
    target_compile_definitions(${_det} PRIVATE EIGEN_RUNTIME_NO_MALLOC EIGEN_DONT_VECTORIZE
                               EIGEN_MAX_STATIC_ALIGN_BYTES=0 EIGEN_NO_IO LCP_FSM_TRAP
                               LCP_MAX_OBJECTS=${LCP_MAX_OBJECTS} LCP_REAL_FLOAT=${_float})
    target_compile_options(${_det} PRIVATE -${opt}
                           $<$<COMPILE_LANGUAGE:CXX>:-fno-exceptions -fno-rtti>)
    target_link_libraries(${_det} PRIVATE lcp_flags m)
  endforeach()
endforeach()
add_test(NAME determinism_O0_vs_O2
         COMMAND ${CMAKE_COMMAND} -DA=$<TARGET_FILE:det_run_O0> -DB=$<TARGET_FILE:det_run_O2>
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/compare_outputs.cmake)
# The float core's prediction fit (conditioning in single precision): built from the
# core's sources with LCP_REAL_FLOAT=1, like det_run_float_*.
add_executable(test_float_fit unit/test_float_fit.c ${LCP_CORE_SOURCES_FOR_O0})
target_include_directories(test_float_fit PRIVATE ${PROJECT_SOURCE_DIR}/lib/include ${PROJECT_SOURCE_DIR}/lib/src unit)
target_include_directories(test_float_fit SYSTEM PRIVATE ${EIGEN3_INCLUDE_DIRS})
target_compile_definitions(test_float_fit PRIVATE EIGEN_NO_MALLOC EIGEN_DONT_VECTORIZE EIGEN_MAX_STATIC_ALIGN_BYTES=0
                           EIGEN_NO_IO LCP_MAX_OBJECTS=${LCP_MAX_OBJECTS} LCP_REAL_FLOAT=1)
target_compile_options(test_float_fit PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-fno-exceptions -fno-rtti>)
target_link_libraries(test_float_fit PRIVATE lcp_flags PkgConfig::CMOCKA m)
add_test(NAME test_float_fit COMMAND test_float_fit)
add_test(NAME determinism_float_O0_vs_O2
         COMMAND ${CMAKE_COMMAND} -DA=$<TARGET_FILE:det_run_float_O0> -DB=$<TARGET_FILE:det_run_float_O2>
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/compare_outputs.cmake)

# lib/ must not reference an allocator, stdio, a clock or exit.
add_test(NAME lib_no_forbidden_symbols
         COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DLIB=$<TARGET_FILE:lcp>
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/check_symbols.cmake)

# ECU side (firmware_sim): E2E, validity, encode clamps, gate, config, candump lines.
if(LCP_WITH_ECU)
  lcp_unit_test(test_ecu unit/test_ecu.c)
  target_link_libraries(test_ecu PRIVATE lcp_ecu_core)
  lcp_unit_test(test_fw_edges unit/test_fw_edges.c)
  target_link_libraries(test_fw_edges PRIVATE lcp_ecu_core)
  lcp_unit_test(test_input_record unit/test_input_record.c)
  target_link_libraries(test_input_record PRIVATE lcp_ecu_core)
  # SecOC: RFC 4493 vectors, key files, receive rules (mbedTLS through firmware_sim/secoc.c),
  # and a CMAC probe for the differential test against the Python signer (test_secoc.py).
  lcp_unit_test(test_secoc unit/test_secoc.c)
  target_link_libraries(test_secoc PRIVATE lcp_ecu_core)
  add_executable(secoc_probe unit/secoc_probe.c)
  target_link_libraries(secoc_probe PRIVATE lcp_ecu_core lcp_flags)
endif()

# Benchmarks (figures, not tests): tools/lcp bench runs them.
add_executable(bench_tick bench/bench_tick.c bench/bench_seq.c)
target_link_libraries(bench_tick PRIVATE lcp lcp_test_support lcp_flags m pthread)

# Probe of the shared following law (test/py/test_idm.py compares the Python twin).
add_executable(law_probe unit/law_probe.c)
target_link_libraries(law_probe PRIVATE lcp lcp_test_support lcp_flags m)
add_executable(sim_probe unit/sim_probe.c)
target_link_libraries(sim_probe PRIVATE lcp lcp_test_support lcp_flags m)

# LD_PRELOAD shim failing one named system call (test/vcan/test_ecu_vcan.py).
if(NOT LCP_SANITIZE STREQUAL "none" OR LCP_COVERAGE)
  # sanitizer / coverage runtimes do not mix with a preloaded shim: dev builds only
else()
  add_library(lcp_fail_shim SHARED unit/fail_shim.c)
  target_link_libraries(lcp_fail_shim PRIVATE dl)
endif()

# The C example of README.md (docs/examples/minimal.c, test/py/test_readme.py checks the
# README shows exactly this file): built against the public API and run.
add_executable(example_minimal ${PROJECT_SOURCE_DIR}/docs/examples/minimal.c)
target_link_libraries(example_minimal PRIVATE lcp lcp_flags m)
add_test(NAME example_minimal COMMAND example_minimal)
set_tests_properties(example_minimal PROPERTIES PASS_REGULAR_EXPRESSION "lateral motion of [0-9.]+ s to the left")

# Input faults in every phase of a change (the matrix of docs/faults.md), double and float.
lcp_unit_test(test_faults_motion unit/test_faults_motion.c)
add_executable(test_faults_motion_float unit/test_faults_motion.c unit/sim_helper.c ${LCP_CORE_SOURCES_FOR_O0})
target_include_directories(test_faults_motion_float PRIVATE ${PROJECT_SOURCE_DIR}/lib/include ${PROJECT_SOURCE_DIR}/lib/src unit)
target_include_directories(test_faults_motion_float SYSTEM PRIVATE ${EIGEN3_INCLUDE_DIRS})
target_compile_definitions(test_faults_motion_float PRIVATE EIGEN_NO_MALLOC EIGEN_DONT_VECTORIZE EIGEN_MAX_STATIC_ALIGN_BYTES=0
                           EIGEN_NO_IO LCP_MAX_OBJECTS=${LCP_MAX_OBJECTS} LCP_REAL_FLOAT=1)
target_compile_options(test_faults_motion_float PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-fno-exceptions -fno-rtti>)
target_link_libraries(test_faults_motion_float PRIVATE lcp_flags PkgConfig::CMOCKA m)
add_test(NAME test_faults_motion_float COMMAND test_faults_motion_float)
set_tests_properties(test_faults_motion_float PROPERTIES ENVIRONMENT "CMOCKA_MESSAGE_OUTPUT=stdout")

# Odometry over a 24 h drive (double and float).
lcp_unit_test(test_odometry unit/test_odometry.c)
target_compile_definitions(test_odometry PRIVATE ODO_HOURS=1.0)
add_executable(test_odometry_float unit/test_odometry.c ${LCP_CORE_SOURCES_FOR_O0})
target_include_directories(test_odometry_float PRIVATE ${PROJECT_SOURCE_DIR}/lib/include ${PROJECT_SOURCE_DIR}/lib/src unit)
target_include_directories(test_odometry_float SYSTEM PRIVATE ${EIGEN3_INCLUDE_DIRS})
target_compile_definitions(test_odometry_float PRIVATE EIGEN_NO_MALLOC EIGEN_DONT_VECTORIZE EIGEN_MAX_STATIC_ALIGN_BYTES=0
                           EIGEN_NO_IO LCP_MAX_OBJECTS=${LCP_MAX_OBJECTS} LCP_REAL_FLOAT=1)
target_compile_options(test_odometry_float PRIVATE -O2 $<$<COMPILE_LANGUAGE:CXX>:-fno-exceptions -fno-rtti>)
target_link_libraries(test_odometry_float PRIVATE lcp_flags PkgConfig::CMOCKA m)
add_test(NAME test_odometry_float COMMAND test_odometry_float)
set_tests_properties(test_odometry_float PROPERTIES ENVIRONMENT "CMOCKA_MESSAGE_OUTPUT=stdout")
