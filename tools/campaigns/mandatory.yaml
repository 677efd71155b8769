# SPDX-License-Identifier: Apache-2.0
name: mandatory
description: >
  Mandatory lane changes: a lane drop, an on-ramp merge and an exit, SUMO traffic at
  1000 / 1500 / 2000 veh/h/lane, 10 seeds each, lcp and SUMO's driver.
worlds: [../sumo/lane_drop.yaml, ../sumo/onramp.yaml, ../sumo/exit.yaml]
seeds: {first: 1, count: 10}
drivers: [lcp, sumo]
grid:
  traffic.flow_vph_per_lane: [1000, 1500, 2000]
criteria:
  collisions: 0
  overruns: 0
  off_road: 0
