# libFuzzer targets (preset `fuzz`: clang, -fsanitize=fuzzer,address,undefined). Run by
# `tools/lcp fuzz` (and 60 s each in `tools/lcp test`), seeded from corpus/<target>/.
foreach(t stream planner config)
  add_executable(fuzz_${t} fuzz_${t}.c)
  target_link_libraries(fuzz_${t} PRIVATE lcp_ecu_core lcp_dbc_check lcp lcp_flags m)
  target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
endforeach()
