# SPDX-License-Identifier: Apache-2.0
name: highway_indicator_fresh
description: >
  Issue 39's check of the cars that see lcp's indicator (traffic.indicator, sumo/courtesy.py)
  on seeds never run before 2026-12-24: the highway world on seeds 401-403 with Krauss, IDM
  and EIDM cars at 1500 and 2000 veh/h/lane, left and right; lcp and SUMO's driver. Run once
  with traffic.indicator false (lcp as before: no car is asked) and once as shipped, true
  (CHANGELOG.md).
worlds: [../sumo/highway.yaml]
seeds: {first: 401, count: 3}
drivers: [lcp, sumo]
grid:
  traffic.car_following: [Krauss, IDM, EIDM]
  traffic.flow_vph_per_lane: [1500, 2000]
  request.direction: [left, right]
  traffic.indicator: [true]
criteria:
  collisions_by_host: 0
  off_road: 0
  max_aborts_after_crossing: 0
  max_crossings_after_abort: 0
  max_follower_brake_mps2: 3.5
  success_min: 0.95
  success_vs_sumo: true
  max_switches_per_2s: 1
