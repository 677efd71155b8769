# SPDX-License-Identifier: Apache-2.0
name: smoke
description: >
  A few short episodes for `lcp test`: a discretionary change left in light traffic and
  one with no request, lcp and SUMO's driver on the same seeded traffic.
worlds: [../sumo/highway.yaml]
seeds: [1, 2]
drivers: [lcp, sumo]
grid:
  duration_s: [20]
  traffic.flow_vph_per_lane: [800]
  request.direction: [left, none]
criteria:
  collisions: 0
  overruns: 0
  success_min: 1.0
