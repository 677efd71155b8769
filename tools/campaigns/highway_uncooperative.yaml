# SPDX-License-Identifier: Apache-2.0
name: highway_uncooperative
description: >
  The highway campaign (left and right, 1000 / 1500 / 2000 veh/h/lane, lcp and SUMO's
  driver) in traffic that makes no room: the cars' SL2015 cooperation off
  (traffic.cooperation 0: lcCooperative = lcCooperativeSpeed = 0), seeds 1-30. SUMO's
  driver asks SUMO for its change and the target lane's followers make room for it;
  lcp's host sends SUMO no intention and gets none. Here neither driver gets it.
worlds: [../sumo/highway.yaml]
seeds: {first: 1, count: 30}
drivers: [lcp, sumo]
grid:
  traffic.cooperation: [0.0]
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
