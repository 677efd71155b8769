# SPDX-License-Identifier: Apache-2.0
name: fig12a_wait
description: >
  Paper Fig. 12(a): two fast vehicles approach in the target (right) lane. The planner
  waits for them to pass (category C/B, behaviour wait), then changes in behind them.
duration_s: 30
road: {lanes: 3, lane_width_m: 3.5}
host: {lane: 1, speed_mps: 25}
request: {direction: right, at_s: 0.5}
planner: {v_set_mps: 25}
neighbours:
  - {id: 1, lane: 0, gap_m: -10, speed_mps: 32}
  - {id: 2, lane: 0, gap_m: -40, speed_mps: 32}
expect:
  behaviours: [wait]
  final_lane: 0
  complete_before_s: 28
  no_collision: true
  max_abs_accel_mps2: 3.5
  limiting_rules: [new_leader_cap]
