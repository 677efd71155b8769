# SPDX-License-Identifier: Apache-2.0
name: far_lane_moves_over
description: >
  The host (middle lane, 28.3 m/s) changes left into a free lane while a slower car in
  the right lane, 13 m ahead, moves over into the lane the host is leaving. That car
  leads the lane left only once it is in it: the host, with nobody ahead in either of
  its lanes, does not brake for it in front of its new follower (held-out SUMO seed 15:
  2 m/s^2, 0.498 s follower gap at the crossing, before the fix).
duration_s: 10
road: {lanes: 3, lane_width_m: 3.5}
host: {lane: 1, speed_mps: 28.3}
request: {direction: left, at_s: 0.0}
planner: {v_set_mps: 28.3}
neighbours:
  - {id: 3, lane: 0, gap_m: 13, speed_mps: 26, behaviour: {type: lane_change, at_s: 0.5, to_lane: 1, duration_s: 10.0}}
expect:
  final_lane: 2
  complete_before_s: 8
  no_collision: true
  no_return_after_crossing: true
  max_abs_accel_mps2: 0.8
