# SPDX-License-Identifier: Apache-2.0
cmake_policy(SET CMP0057 NEW)
# Fail if the archive LIB has an undefined reference to a forbidden symbol.
execute_process(COMMAND ${NM} -u ${LIB} OUTPUT_VARIABLE undef RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "nm failed on ${LIB}")
endif()
set(forbidden malloc calloc realloc free aligned_alloc posix_memalign
    _Znwm _Znam _ZdlPv _ZdaPv _ZdlPvm _ZnwmRKSt9nothrow_t
    printf fprintf puts fputs fwrite sprintf snprintf vprintf fopen
    time clock clock_gettime gettimeofday exit abort _exit __assert_fail
    __cxa_throw __cxa_allocate_exception rand srand)
set(found "")
string(REGEX MATCHALL "[ \t]U [A-Za-z0-9_@.]+" refs "${undef}")
foreach(r ${refs})
  string(REGEX REPLACE ".*U " "" sym "${r}")
  string(REGEX REPLACE "@.*" "" sym "${sym}")
  if(sym IN_LIST forbidden)
    list(APPEND found ${sym})
  endif()
endforeach()
if(found)
  list(REMOVE_DUPLICATES found)
  message(FATAL_ERROR "lib/ references forbidden symbols: ${found}")
endif()
string(REGEX MATCHALL "[ \t]U [A-Za-z0-9_@.]+" all "${undef}")
list(LENGTH all n)
message(STATUS "lib/ undefined references checked: ${n}, none forbidden")
