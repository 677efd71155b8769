# SPDX-License-Identifier: Apache-2.0
# The tick benchmark for the emulated Cortex-M4F (lcp bench --target m4).
# Cross builds (cortex-m4f, cortex-m4f-double presets): lcp_m4_bench.elf, a bare-metal
# image for QEMU mps2-an386 with newlib's semihosting (rdimon). Host builds: the same
# program for the host (checked against callgrind and used as the host reference of the
# emulated commands) and the QEMU plugin that counts the instructions.
set(_m4_sources m4_bench.c ${PROJECT_SOURCE_DIR}/test/bench/bench_seq.c ${PROJECT_SOURCE_DIR}/test/unit/sim_helper.c
                ${PROJECT_SOURCE_DIR}/firmware_sim/input_record.c)
if(CMAKE_CROSSCOMPILING)
  add_executable(lcp_m4_bench ${_m4_sources} startup_mps2.c)
  target_link_options(lcp_m4_bench PRIVATE --specs=rdimon.specs -T${CMAKE_CURRENT_SOURCE_DIR}/mps2_an386.ld
                      -Wl,--gc-sections)
  set_target_properties(lcp_m4_bench PROPERTIES SUFFIX .elf
                        LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mps2_an386.ld)
  # The planner's linked flash (footprint.c): public API only, C library parts included,
  # a link map for lcp bench's breakdown by archive.
  add_executable(lcp_m4_footprint footprint.c)
  target_link_options(lcp_m4_footprint PRIVATE -nostartfiles --specs=nosys.specs -Wl,--gc-sections
                      -Wl,-e,Reset_Handler -Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/lcp_m4_footprint.map)
  set_target_properties(lcp_m4_footprint PROPERTIES SUFFIX .elf)
  target_link_libraries(lcp_m4_footprint PRIVATE lcp lcp_flags m)
else()
  add_executable(lcp_m4_bench ${_m4_sources})
  # Fixed addresses (no PIE): the plugin finds the markers at nm's addresses under qemu-user.
  target_compile_options(lcp_m4_bench PRIVATE -fno-pie)
  target_link_options(lcp_m4_bench PRIVATE -no-pie)
  add_library(insn_count_plugin MODULE insn_count_plugin.c)
  target_compile_options(insn_count_plugin PRIVATE -Wall -Wextra -Wpedantic -Wconversion -Wshadow -Werror
                         -fvisibility=hidden)
endif()
target_include_directories(lcp_m4_bench PRIVATE ${PROJECT_SOURCE_DIR}/test/bench ${PROJECT_SOURCE_DIR}/test/unit
                           ${PROJECT_SOURCE_DIR}/firmware_sim
                           ${PROJECT_SOURCE_DIR}/lib/src)
target_link_libraries(lcp_m4_bench PRIVATE lcp lcp_flags m)
