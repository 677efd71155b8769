# SPDX-License-Identifier: Apache-2.0
name: category_a_gap_beside
description: >
  Category A: target front and target back occupied, the side free, a 22 m gap beside
  the host that is opening (front car 3 m/s faster, back car 1 m/s slower).
  Accelerating or decelerating would close on one of them: the planner waits (or changes)
  and moves into the gap once following the new leader needs no more than 1 m/s² of
  braking and the new follower none to speak of.
duration_s: 20
road: {lanes: 3, lane_width_m: 3.5}
host: {lane: 1, speed_mps: 25}
request: {direction: right, at_s: 0.5}
planner: {v_set_mps: 25}
neighbours:
  - {id: 1, lane: 0, gap_m: 9.5, speed_mps: 28}
  - {id: 2, lane: 0, gap_m: -13, speed_mps: 24}
expect:
  categories: [A]
  behaviours: [lane_change, wait]
  final_lane: 0
  complete_before_s: 18
  no_collision: true
  limiting_rules: [motion_plan]
