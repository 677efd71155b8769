# SPDX-License-Identifier: Apache-2.0
name: mandatory_indicator_fresh
description: >
  Issue 39's check of the cars that see lcp's indicator (traffic.indicator, sumo/courtesy.py)
  in mandatory changes on seeds never run before 2026-12-24: the lane drop, on-ramp and exit
  on seeds 401-402 with Krauss, IDM and EIDM cars at 1500 and 2000 veh/h/lane; lcp and
  SUMO's driver. Run once with traffic.indicator false (lcp as before: no car is asked) and
  once as shipped, true (CHANGELOG.md).
worlds: [../sumo/lane_drop.yaml, ../sumo/onramp.yaml, ../sumo/exit.yaml]
seeds: {first: 401, count: 2}
drivers: [lcp, sumo]
grid:
  traffic.car_following: [Krauss, IDM, EIDM]
  traffic.flow_vph_per_lane: [1500, 2000]
  traffic.indicator: [true]
criteria:
  collisions: 0
  overruns: 0
  off_road: 0
  max_crossings_after_abort: 0
  p95_follower_brake_mps2: 3.5
