# SPDX-License-Identifier: Apache-2.0
# An out-of-tree user of the installed planner core: find_package(lcp) and one tick.
cmake_minimum_required(VERSION 3.16)
project(lcp_consumer C)
find_package(lcp 0.1 REQUIRED CONFIG)
add_executable(consumer main.c)
target_link_libraries(consumer PRIVATE lcp::lcp)
