# SPDX-License-Identifier: Apache-2.0
name: highway_blind3
description: >
  The highway campaign on seeds 121-150 (360 episodes), the next blind check after seeds
  91-120 had been looked at: run once on 40737c8 (2026-12-21, session 15), nothing tuned
  on it. Its figures are in the README; a fix found on these seeds makes them seen too.
worlds: [../sumo/highway.yaml]
seeds: {first: 121, count: 30}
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
