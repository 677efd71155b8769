# SPDX-License-Identifier: Apache-2.0
name: highway_alongside_fresh
description: >
  Issue 39's check of a courtesy rule (sumo/courtesy.py): a target-lane car alongside the
  host (its rear behind the host's front) is asked to fall back unless lcp aims for the gap
  behind it, on seeds not used by any other campaign: the highway world on seeds 501-503 with Krauss,
  IDM and EIDM cars at 1500 and 2000 veh/h/lane, left and right; lcp and SUMO's driver. Run once with the
  courtesy of before (commit 10b0845: only cars whose front is behind the host's front are
  asked) and once as shipped (CHANGELOG.md).
worlds: [../sumo/highway.yaml]
seeds: {first: 501, count: 3}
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
