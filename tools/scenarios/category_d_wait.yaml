# SPDX-License-Identifier: Apache-2.0
name: category_d_wait
description: >
  Category D: the target lane is full around the host (front, side and back occupied);
  only waiting is allowed. The right lane is a little slower, so the host drifts ahead
  and changes once it is past the front car.
duration_s: 45
road: {lanes: 3, lane_width_m: 3.5}
host: {lane: 1, speed_mps: 25}
request: {direction: right, at_s: 0.0}
planner: {v_set_mps: 25}
neighbours:
  - {id: 1, lane: 0, gap_m: -10, speed_mps: 23.5}
  - {id: 2, lane: 0, gap_m: 0, speed_mps: 23.5}
  - {id: 3, lane: 0, gap_m: 10, speed_mps: 23.5}
expect:
  categories: [D]
  final_lane: 0
  no_collision: true
  limiting_rules: [lane_law]
