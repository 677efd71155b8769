# SPDX-License-Identifier: Apache-2.0
name: mandatory_alongside_fresh
description: >
  Issue 39's check of a courtesy rule (sumo/courtesy.py): a target-lane car alongside the
  host (its rear behind the host's front) is asked to fall back unless lcp aims for the gap
  behind it, on seeds not used by any other campaign: the lane drop, on-ramp and exit on seeds 501-502 with Krauss,
  IDM and EIDM cars at 1500 and 2000 veh/h/lane; lcp and SUMO's driver. Run once with the
  courtesy of before (commit 10b0845: only cars whose front is behind the host's front are
  asked) and once as shipped (CHANGELOG.md).
worlds: [../sumo/lane_drop.yaml, ../sumo/onramp.yaml, ../sumo/exit.yaml]
seeds: {first: 501, count: 2}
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
