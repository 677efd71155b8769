# lib/: the planner core. Pure computation: no heap, no I/O, no clock.
add_library(lcp STATIC
  src/error.c
  src/config.c
  src/poly.c
  src/grid.c
  src/state_table.c
  src/lsq_fit.cpp
  src/predict.c
  src/tracks.c
  src/collision.c
  src/longitudinal.c
  src/lateral.c
  src/pattern.c
  src/behaviour.c
  src/tracking.c
  src/inputs.c
  src/names.c
  src/planner.c)
target_include_directories(lcp PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                               PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(lcp PRIVATE $<BUILD_INTERFACE:lcp_flags>)

# Eigen: header-only, fixed-size only, never allocating, no exceptions/RTTI, no asserts
# (the core never prints or aborts), no vectorisation (same arithmetic on every target).
target_include_directories(lcp SYSTEM PRIVATE ${EIGEN3_INCLUDE_DIRS})
target_compile_definitions(lcp PRIVATE EIGEN_NO_MALLOC EIGEN_NO_DEBUG EIGEN_DONT_VECTORIZE
                           EIGEN_MAX_STATIC_ALIGN_BYTES=0 EIGEN_NO_IO)
target_compile_options(lcp PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-fno-exceptions -fno-rtti>)
if(NOT CMAKE_CROSSCOMPILING)
  target_link_libraries(lcp PUBLIC m)
endif()
