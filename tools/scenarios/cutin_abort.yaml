# SPDX-License-Identifier: Apache-2.0
name: cutin_abort
description: >
  A car two lanes over cuts into the target lane beside the host just after the host
  started moving over. The gap closes: the planner aborts along a collision-checked
  return to its own lane (the driver then lets go of the stalk).
duration_s: 12
road: {lanes: 3, lane_width_m: 3.5}
host: {lane: 2, speed_mps: 25}
request: {direction: right, at_s: 0.0, withdraw_at_s: 5.5}
planner: {v_set_mps: 25}
neighbours:
  - {id: 7, lane: 0, gap_m: 2, speed_mps: 25, behaviour: {type: lane_change, at_s: 1.0, to_lane: 1, duration_s: 2.5}}
expect:
  aborted: true
  final_lane: 2
  no_collision: true
  no_crossing_after_abort: true
  limiting_rules: [hold_brake]
