# SPDX-License-Identifier: Apache-2.0
name: gap_relaxes_after_the_change
description: >
  Headway relaxation (config gap_relax_s): a left change at 25 m/s into a gap whose leader
  drives 22 m ahead at the host's speed (0.9 s, more than the change's leader_time_gap_s,
  less than the lane law's time_gap_s) with a car 40 m behind. Once in the new lane the
  host keeps the gap it accepted and lets it grow back to time_gap_s over gap_relax_s: it
  does not brake at the crossing or at the completion to open the whole difference at once
  (that braking falls on the new follower).
duration_s: 16
road: {lanes: 2, lane_width_m: 3.5}
host: {lane: 0, speed_mps: 25}
request: {direction: left, at_s: 0.5, release: complete}
planner: {v_set_mps: 25}
neighbours:
  - {id: 1, lane: 1, gap_m: 22, speed_mps: 25}
  - {id: 2, lane: 1, gap_m: -40, speed_mps: 25}
expect:
  final_lane: 1
  complete_before_s: 10
  no_collision: true
  max_abs_accel_mps2: 1.0
  limiting_rules: [lane_law, target_leader]
