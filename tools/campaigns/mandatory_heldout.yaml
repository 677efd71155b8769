# SPDX-License-Identifier: Apache-2.0
name: mandatory_heldout
description: >
  The mandatory campaign on seeds 11-30 (360 episodes): lane drop, on-ramp and exit in
  traffic the planner was not looked at against. mandatory.yaml's seeds 1-10 were used
  to find and fix failures; this one only measures, so a fix that fits those ten seeds
  shows here.
worlds: [../sumo/lane_drop.yaml, ../sumo/onramp.yaml, ../sumo/exit.yaml]
seeds: {first: 11, count: 20}
drivers: [lcp, sumo]
grid:
  traffic.flow_vph_per_lane: [1000, 1500, 2000]
criteria:
  collisions: 0
  overruns: 0
  off_road: 0
