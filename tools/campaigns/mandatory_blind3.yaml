# SPDX-License-Identifier: Apache-2.0
name: mandatory_blind3
description: >
  The mandatory campaign on seeds 121-150 (540 episodes), the next blind check after
  seeds 61-90 had been looked at: run once on 40737c8 (2026-12-21, session 15), nothing
  tuned on it. Its figures are in the README; a fix found on these seeds makes them seen too.
worlds: [../sumo/lane_drop.yaml, ../sumo/onramp.yaml, ../sumo/exit.yaml]
seeds: {first: 121, count: 30}
drivers: [lcp, sumo]
grid:
  traffic.flow_vph_per_lane: [1000, 1500, 2000]
criteria:
  collisions: 0
  overruns: 0
  off_road: 0
