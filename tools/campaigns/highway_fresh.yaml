# SPDX-License-Identifier: Apache-2.0
name: highway_fresh
description: >
  The highway campaign on seeds 31-60 (360 episodes): run once, on 1d4b4c4 (2026-12-21),
  after the failures of seeds 1-30 had been looked at; nothing was tuned on it then.
  The figures are in the README ("2026-12-21 (1d4b4c4)"); a fix found on these seeds
  makes them seen too - the next blind check is a new seed range.
worlds: [../sumo/highway.yaml]
seeds: {first: 31, count: 30}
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
