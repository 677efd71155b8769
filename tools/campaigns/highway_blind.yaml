# SPDX-License-Identifier: Apache-2.0
name: highway_blind
description: >
  The highway campaign on seeds 61-90 (360 episodes), the next blind check after the fresh
  seeds 31-60 had been looked at (2026-12-21): run once, on the head of that session's
  second half, nothing tuned on it. Its figures are in the README ("2026-12-21, second
  half"); a fix found on these seeds makes them seen too.
worlds: [../sumo/highway.yaml]
seeds: {first: 61, count: 30}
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
