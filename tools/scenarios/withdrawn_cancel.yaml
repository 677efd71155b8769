# SPDX-License-Identifier: Apache-2.0
name: withdrawn_cancel
description: >
  The driver asks for a right change while fast traffic approaches in the right lane;
  the planner waits (segment 1), then the driver withdraws the request at 2 s: the
  planner cancels before any lateral motion and stays in its lane.
duration_s: 8
road: {lanes: 3, lane_width_m: 3.5}
host: {lane: 1, speed_mps: 25}
request: {direction: right, at_s: 0.0, withdraw_at_s: 2.0}
planner: {v_set_mps: 25}
neighbours:
  - {id: 1, lane: 0, gap_m: -10, speed_mps: 32}
  - {id: 2, lane: 0, gap_m: -40, speed_mps: 32}
expect:
  behaviours: [wait]
  cancelled: true
  aborted: false
  final_lane: 1
  no_collision: true
  limiting_rules: [segment_end]
