# SPDX-License-Identifier: Apache-2.0
name: mandatory_uncooperative
description: >
  The mandatory campaign (lane drop, on-ramp, exit; 1000 / 1500 / 2000 veh/h/lane, 10
  seeds each, lcp and SUMO's driver) in traffic that makes no room: the cars' SL2015
  cooperation off (traffic.cooperation 0). It found a return that crept past the end of
  the on-ramp (seed 2 at 2000 veh/h/lane), fixed in 7fb02d0.
worlds: [../sumo/lane_drop.yaml, ../sumo/onramp.yaml, ../sumo/exit.yaml]
seeds: {first: 1, count: 10}
drivers: [lcp, sumo]
grid:
  traffic.cooperation: [0.0]
  traffic.flow_vph_per_lane: [1000, 1500, 2000]
criteria:
  collisions: 0
  overruns: 0
  off_road: 0
