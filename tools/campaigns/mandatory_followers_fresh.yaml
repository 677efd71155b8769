# SPDX-License-Identifier: Apache-2.0
name: mandatory_followers_fresh
description: >
  Issue 39's blind check of the new follower's braking in mandatory changes: the lane
  drop, on-ramp and exit on seed 301, never run before 2026-12-23, in every traffic family
  (Krauss, IDM and EIDM cars; cooperative and uncooperative, traffic.cooperation 1 and 0)
  at 1500 and 2000 veh/h/lane; lcp and SUMO's driver. Run once before the follower
  response model and once after (CHANGELOG.md).
worlds: [../sumo/lane_drop.yaml, ../sumo/onramp.yaml, ../sumo/exit.yaml]
seeds: {first: 301, count: 1}
drivers: [lcp, sumo]
grid:
  traffic.car_following: [Krauss, IDM, EIDM]
  traffic.cooperation: [1.0, 0.0]
  traffic.flow_vph_per_lane: [1500, 2000]
criteria:
  collisions: 0
  overruns: 0
  off_road: 0
  max_crossings_after_abort: 0
  p95_follower_brake_mps2: 3.5
