# SPDX-License-Identifier: Apache-2.0
name: highway_idm
description: >
  The highway campaign (discretionary changes left and right, 1000 / 1500 / 2000
  veh/h/lane, 10 seeds each, lcp and SUMO's driver) with IDM cars instead of Krauss
  (traffic.car_following IDM): followers that brake by another law. Besides the highway
  criteria: no crossing after an abort decision, and the new follower never brakes
  harder than 3.5 m/s^2 in these discretionary changes.
worlds: [../sumo/highway.yaml]
seeds: {first: 1, count: 10}
drivers: [lcp, sumo]
grid:
  traffic.car_following: [IDM]
  traffic.flow_vph_per_lane: [1000, 1500, 2000]
  request.direction: [left, right]
criteria:
  collisions_by_host: 0
  off_road: 0
  max_aborts_after_crossing: 0
  max_crossings_after_abort: 0
  max_follower_brake_mps2: 3.5
  success_min: 0.95
  success_vs_sumo: true
  min_follower_time_gap_s: 0.5
  max_switches_per_2s: 1
  max_abort_share: 0.01
