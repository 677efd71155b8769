# SPDX-License-Identifier: Apache-2.0
name: cut_in_ahead_is_followed_early
description: >
  A car in the next lane, 30 m ahead and 5 m/s slower, moves into the host's lane while
  the host cruises (no request). Its predicted lateral motion ends in the host's lane, so
  it becomes the host's leader as soon as the motion shows (well before it crosses the
  line), and the host slows behind it within a comfortable deceleration, without coming
  closer than the minimum gap. A host that waited for the car to cross the line would
  have 1.5 s less and brake harder.
duration_s: 14
road: {lanes: 2, lane_width_m: 3.5}
host: {lane: 1, speed_mps: 25}
request: {direction: none, at_s: 0.0}
planner: {v_set_mps: 25}
neighbours:
  - {id: 1, lane: 0, gap_m: 30, speed_mps: 20, behaviour: {type: lane_change, at_s: 1.0, to_lane: 1, duration_s: 3, speed_mps: 20}}
expect:
  final_lane: 1
  no_collision: true
  max_abs_accel_mps2: 2.6
  limiting_rules: [lane_law]
