# SPDX-License-Identifier: Apache-2.0
name: highway
description: >
  Discretionary lane changes left and right on a straight three-lane highway, SUMO
  traffic at 1000 / 1500 / 2000 veh/h/lane, 10 seeds each, lcp and SUMO's driver.
worlds: [../sumo/highway.yaml]
seeds: {first: 1, count: 10}
drivers: [lcp, sumo]
grid:
  traffic.flow_vph_per_lane: [1000, 1500, 2000]
  request.direction: [left, right]
criteria:
  collisions_by_host: 0
  off_road: 0
  max_aborts_after_crossing: 0
  success_min: 0.95
  success_vs_sumo: true
  min_follower_time_gap_s: 0.5
  max_switches_per_2s: 1
  max_abort_share: 0.01
