# SPDX-License-Identifier: Apache-2.0
name: simultaneous_change_into_the_target_lane
description: >
  The host (lane 0, 25 m/s) is asked to change left 1 s after a car two lanes over (lane
  2, 4 m ahead, 25 m/s) began its own change right into the same lane 1. The car's
  predicted lateral motion ends in the target lane, so it counts there: the start check
  vetoes the place beside it (as the new leader it would need the host to brake hard,
  LEADER_BRAKE), the host stays in its lane until the car has settled in lane 1 and then
  changes; no crossing after an abort, no return across the line.
duration_s: 14
road: {lanes: 3, lane_width_m: 3.5}
host: {lane: 0, speed_mps: 25}
request: {direction: left, at_s: 1.0}
planner: {v_set_mps: 25}
neighbours:
  - {id: 4, lane: 2, gap_m: 4, speed_mps: 25, behaviour: {type: lane_change, at_s: 0.0, to_lane: 1, duration_s: 4.0}}
expect:
  final_lane: 1
  no_collision: true
  no_crossing_after_abort: true
  no_return_after_crossing: true
