# SPDX-License-Identifier: Apache-2.0
name: mandatory_eidm
description: >
  The mandatory campaign (a lane drop, an on-ramp merge and an exit, 1000 / 1500 / 2000
  veh/h/lane, 10 seeds each, lcp and SUMO's driver) with EIDM cars instead of Krauss
  (traffic.car_following EIDM). Besides the mandatory criteria: no crossing after an
  abort decision, and the new follower's braking at most 3.5 m/s^2 at the 95th
  percentile of the changes.
worlds: [../sumo/lane_drop.yaml, ../sumo/onramp.yaml, ../sumo/exit.yaml]
seeds: {first: 1, count: 10}
drivers: [lcp, sumo]
grid:
  traffic.car_following: [EIDM]
  traffic.flow_vph_per_lane: [1000, 1500, 2000]
criteria:
  collisions: 0
  overruns: 0
  off_road: 0
  max_crossings_after_abort: 0
  p95_follower_brake_mps2: 3.5
