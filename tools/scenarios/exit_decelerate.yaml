# SPDX-License-Identifier: Apache-2.0
name: exit_decelerate
description: >
  An exit 300 m ahead on the right, a platoon in the exit lane beside and ahead of the
  host at the same speed. Passing it is too late; the planner decelerates, drops in
  behind it and is in the exit lane before the exit.
duration_s: 25
road: {lanes: 3, lane_width_m: 3.5, end_m: 300, end_kind: exit}
host: {lane: 1, speed_mps: 25}
request: {direction: right, at_s: 0.0}
planner: {v_set_mps: 25}
neighbours:
  - {id: 1, lane: 0, gap_m: 0, speed_mps: 25}
  - {id: 2, lane: 0, gap_m: 20, speed_mps: 25}
expect:
  behaviours: [decelerate]
  final_lane: 0
  before_end: true
  no_collision: true
  max_abs_accel_mps2: 3.5
