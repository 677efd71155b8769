# SPDX-License-Identifier: Apache-2.0
name: highway_followers_fresh
description: >
  Issue 39's blind check of the new follower's braking in discretionary changes: the
  highway world on seeds 301-302, never run before 2026-12-23, in every traffic family
  (Krauss, IDM and EIDM cars; cooperative and uncooperative, traffic.cooperation 1 and 0)
  at 1500 and 2000 veh/h/lane, left and right; lcp and SUMO's driver. Run once before
  the follower response model and once after (CHANGELOG.md).
worlds: [../sumo/highway.yaml]
seeds: {first: 301, count: 2}
drivers: [lcp, sumo]
grid:
  traffic.car_following: [Krauss, IDM, EIDM]
  traffic.cooperation: [1.0, 0.0]
  traffic.flow_vph_per_lane: [1500, 2000]
  request.direction: [left, right]
criteria:
  collisions_by_host: 0
  off_road: 0
  max_aborts_after_crossing: 0
  max_crossings_after_abort: 0
  max_follower_brake_mps2: 3.5
  success_min: 0.95
  success_vs_sumo: true
  max_switches_per_2s: 1
