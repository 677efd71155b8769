# SPDX-License-Identifier: Apache-2.0
name: mandatory_blind
description: >
  The mandatory campaign on seeds 61-90 (540 episodes), the next blind check after the fresh
  seeds 31-60 had been looked at (2026-12-21): run once, on the head of that session's
  second half, nothing tuned on it. Its figures are in the README ("2026-12-21, second
  half"); a fix found on these seeds makes them seen too.
worlds: [../sumo/lane_drop.yaml, ../sumo/onramp.yaml, ../sumo/exit.yaml]
seeds: {first: 61, count: 30}
drivers: [lcp, sumo]
grid:
  traffic.flow_vph_per_lane: [1000, 1500, 2000]
criteria:
  collisions: 0
  overruns: 0
  off_road: 0
