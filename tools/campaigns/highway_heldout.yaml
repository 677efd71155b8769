# SPDX-License-Identifier: Apache-2.0
name: highway_heldout
description: >
  The highway campaign on seeds 11-30 (240 episodes): traffic the planner was not
  looked at against. highway.yaml's seeds 1-10 were used to find and fix failures;
  this one only measures, so a fix that fits those ten seeds shows here.
worlds: [../sumo/highway.yaml]
seeds: {first: 11, count: 20}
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
