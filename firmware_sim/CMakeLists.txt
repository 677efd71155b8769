# SPDX-License-Identifier: Apache-2.0
# firmware_sim/: the ECU-sim host process lcp-ecu (thin shell around lib/).
# mbedTLS (Debian libmbedtls-dev) gives AES-128-CMAC for SecOC (secoc.c). Its static
# libmbedcrypto is linked, so lcp-ecu needs no mbedTLS shared library where it runs (the VM).
find_path(MBEDTLS_INCLUDE_DIR mbedtls/cmac.h REQUIRED)
find_library(MBEDCRYPTO_LIBRARY NAMES libmbedcrypto.a mbedcrypto REQUIRED)
add_library(lcp_ecu_core STATIC e2e.c rx.c secoc.c tx.c gate.c config_file.c ecu.c stream.c socketcan.c input_record.c)
target_include_directories(lcp_ecu_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(lcp_ecu_core SYSTEM PUBLIC ${MBEDTLS_INCLUDE_DIR})
target_link_libraries(lcp_ecu_core PUBLIC lcp lcp_dbc ${MBEDCRYPTO_LIBRARY} PRIVATE lcp_flags)
# Host code on Linux: POSIX/Linux APIs (SocketCAN, epoll, timerfd) need _GNU_SOURCE
# per file; the C standard stays C11 without extensions.

add_executable(lcp-ecu main.c)
target_link_libraries(lcp-ecu PRIVATE lcp_ecu_core lcp_flags)
target_compile_definitions(lcp-ecu PRIVATE LCP_VERSION_STRING="${PROJECT_VERSION}")

# The same ECU core as a shared library for in-process lockstep (inproc.c, loaded by
# tools/lcptools/inproc.py): host builds without sanitizers (Python loads it). The core's
# objects are linked as they are built for lcp-ecu: position-independent because the
# compiler builds PIE by default (Debian's gcc), so lcp-ecu's code is not changed for it.
execute_process(COMMAND ${CMAKE_C_COMPILER} -v ERROR_VARIABLE LCP_CC_V OUTPUT_QUIET)
if(NOT CMAKE_CROSSCOMPILING AND NOT LCP_FUZZ AND LCP_SANITIZE STREQUAL "none" AND LCP_CC_V MATCHES "enable-default-pie")
  # mbedTLS's static archive is not position-independent: its shared library comes first,
  # so no member of the archive is linked in.
  find_library(MBEDCRYPTO_SHARED NAMES libmbedcrypto.so REQUIRED)
  add_library(lcp_ecu_inproc SHARED inproc.c inproc_answer.c)
  target_link_libraries(lcp_ecu_inproc PRIVATE ${MBEDCRYPTO_SHARED} lcp_ecu_core lcp_flags)
  # PIE objects address their own globals PC-relative; -Bsymbolic binds them inside the
  # library (nothing outside may interpose them), which is what makes that valid here.
  target_link_options(lcp_ecu_inproc PRIVATE -Wl,-Bsymbolic)
endif()
