# SPDX-License-Identifier: Apache-2.0
name: fig12b_accelerate
description: >
  Paper Fig. 12(b): two slow vehicles in the target (right) lane, one beside the host.
  The planner accelerates past them (category C, behaviour accelerate), then changes.
duration_s: 25
road: {lanes: 3, lane_width_m: 3.5}
host: {lane: 1, speed_mps: 25}
request: {direction: right, at_s: 0.5}
planner: {v_set_mps: 25}
neighbours:
  - {id: 1, lane: 0, gap_m: 0, speed_mps: 20}
  - {id: 2, lane: 0, gap_m: -25, speed_mps: 20}
expect:
  behaviours: [accelerate]
  categories: [C]
  final_lane: 0
  complete_before_s: 20
  no_collision: true
  max_abs_accel_mps2: 3.5
  limiting_rules: [envelope]
