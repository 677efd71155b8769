# SPDX-License-Identifier: Apache-2.0
# libFuzzer targets (preset `fuzz`: clang, -fsanitize=fuzzer,address,undefined). Run by
# `tools/lcp fuzz` (and 60 s each in `tools/lcp test`), seeded from corpus/<target>/.
foreach(t stream planner config)
  add_executable(fuzz_${t} fuzz_${t}.c)
  target_link_libraries(fuzz_${t} PRIVATE lcp_ecu_core lcp_dbc_check lcp lcp_flags m)
  target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
endforeach()
# Seed writer for fuzz_planner (struct layout of this build).
add_executable(seed_planner seed_planner.c ${PROJECT_SOURCE_DIR}/test/unit/sim_helper.c)
target_include_directories(seed_planner PRIVATE ${PROJECT_SOURCE_DIR}/test/unit ${PROJECT_SOURCE_DIR}/lib/src)
target_link_libraries(seed_planner PRIVATE lcp lcp_flags m)
