# SPDX-License-Identifier: Apache-2.0
# lib/ as a package, end to end: configure lib/ alone (LCP_LIB_ONLY, no Python: LCP_PYTHON
# points nowhere), build, install to a prefix, then build test/consumer against it with
# find_package(lcp) and with pkg-config, and run both. Usage:
#   cmake -DSRC=<repo> -DWORK=<scratch dir> -P test/cmake/consumer_test.cmake
file(REMOVE_RECURSE ${WORK})
set(prefix ${WORK}/prefix)
function(step)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "consumer test: `${ARGN}` failed (${rc}):\n${out}\n${err}")
  endif()
  set(step_out "${out}" PARENT_SCOPE)
endfunction()
step(${CMAKE_COMMAND} -S ${SRC} -B ${WORK}/lib -G Ninja -DCMAKE_BUILD_TYPE=Release -DLCP_LIB_ONLY=ON
     -DLCP_PYTHON=/nonexistent/python -DCMAKE_INSTALL_PREFIX=${prefix})
step(${CMAKE_COMMAND} --build ${WORK}/lib)
step(${CMAKE_COMMAND} --install ${WORK}/lib)
foreach(f include/lcp/lcp.h include/lcp/lcp_planner.h lib/liblcp.a lib/cmake/lcp/lcpConfig.cmake lib/pkgconfig/lcp.pc)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "consumer test: ${f} not installed")
  endif()
endforeach()
if(EXISTS ${prefix}/include/lcp/lcp_grid.h OR EXISTS ${prefix}/include/world)
  message(FATAL_ERROR "consumer test: a private header was installed")
endif()
step(${CMAKE_COMMAND} -S ${SRC}/test/consumer -B ${WORK}/consumer -G Ninja -DCMAKE_PREFIX_PATH=${prefix})
step(${CMAKE_COMMAND} --build ${WORK}/consumer)
step(${WORK}/consumer/consumer)
message(STATUS "find_package: ${step_out}")
# pkg-config: the flags a Makefile user would take.
set(ENV{PKG_CONFIG_PATH} ${prefix}/lib/pkgconfig)
step(pkg-config --cflags --libs lcp)
string(STRIP "${step_out}" pc_flags)
separate_arguments(pc_list UNIX_COMMAND "${pc_flags}")
step(cc -std=c11 -Wall -Wextra -Werror ${SRC}/test/consumer/main.c ${pc_list} -o ${WORK}/consumer_pc)
step(${WORK}/consumer_pc)
message(STATUS "pkg-config: ${step_out}")
message(STATUS "consumer test: 2 passed, 0 failed")
