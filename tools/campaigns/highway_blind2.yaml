# SPDX-License-Identifier: Apache-2.0
name: highway_blind2
description: >
  The highway campaign on seeds 91-120 (360 episodes), the next blind check after seeds
  61-90 had been looked at (2026-12-21): run once on 8f2e6eb, nothing tuned on it. Its
  figures are in the README ("2026-12-21, fourth part"); the fix found on it (7daedf4)
  makes these seeds seen too.
worlds: [../sumo/highway.yaml]
seeds: {first: 91, count: 30}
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
