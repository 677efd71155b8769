# SPDX-License-Identifier: Apache-2.0
name: left_overtake
description: >
  Left change to overtake: a slow truck ahead in the host lane, the left lane free but
  for a car far behind. Category B; the planner changes left at once.
duration_s: 15
road: {lanes: 2, lane_width_m: 3.5}
host: {lane: 0, speed_mps: 28}
request: {direction: left, at_s: 0.5}
planner: {v_set_mps: 28}
neighbours:
  - {id: 1, lane: 0, gap_m: 60, speed_mps: 22, length_m: 16, width_m: 2.5}
  - {id: 2, lane: 1, gap_m: -90, speed_mps: 30}
expect:
  behaviours: [lane_change, accelerate, wait]
  categories: [B]
  final_lane: 1
  complete_before_s: 10
  no_collision: true
  limiting_rules: [leaving_leader]
