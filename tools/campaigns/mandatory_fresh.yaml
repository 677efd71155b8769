# SPDX-License-Identifier: Apache-2.0
name: mandatory_fresh
description: >
  The mandatory campaign on seeds 31-60 (540 episodes): run once, on 1d4b4c4 (2026-12-21),
  after the failures of seeds 1-30 had been looked at; nothing was tuned on it then.
  The figures are in the README ("2026-12-21 (1d4b4c4)"); a fix found on these seeds
  makes them seen too - the next blind check is a new seed range.
worlds: [../sumo/lane_drop.yaml, ../sumo/onramp.yaml, ../sumo/exit.yaml]
seeds: {first: 31, count: 30}
drivers: [lcp, sumo]
grid:
  traffic.flow_vph_per_lane: [1000, 1500, 2000]
criteria:
  collisions: 0
  overruns: 0
  off_road: 0
