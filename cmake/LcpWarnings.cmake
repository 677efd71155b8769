# SPDX-License-Identifier: Apache-2.0
# Flags for every lcp target: strict warnings as errors, reproducible floating point.
set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

add_library(lcp_flags INTERFACE)
target_compile_options(lcp_flags INTERFACE
  -Wall -Wextra -Wpedantic -Wconversion -Wshadow -Werror
  # Bit-identical results across builds: no fused multiply-add contraction,
  # and never -ffast-math.
  -ffp-contract=off)

if(NOT LCP_SANITIZE STREQUAL "none")
  target_compile_options(lcp_flags INTERFACE -fsanitize=${LCP_SANITIZE} -fno-omit-frame-pointer
                         -fno-sanitize-recover=all)
  target_link_options(lcp_flags INTERFACE -fsanitize=${LCP_SANITIZE})
endif()
if(LCP_FUZZ)
  target_compile_options(lcp_flags INTERFACE -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                         -fno-sanitize-recover=all)
  target_link_options(lcp_flags INTERFACE -fsanitize=address,undefined)
endif()
if(LCP_COVERAGE)
  target_compile_options(lcp_flags INTERFACE --coverage -O0)
  target_link_options(lcp_flags INTERFACE --coverage)
endif()
