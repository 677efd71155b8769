# SPDX-License-Identifier: Apache-2.0
name: crossing_then_unsafe
description: >
  The side-swipe case: the change right has crossed the lane line when the car ahead in
  the target lane brakes hard, and a fast car comes alongside in the origin lane. The
  host never moves back into the origin lane's space (it was not checked safe): it keeps
  to the lane its centre is in and brakes.
duration_s: 15
road: {lanes: 3, lane_width_m: 3.5}
host: {lane: 1, speed_mps: 25}
request: {direction: right, at_s: 0.0, release: complete}
planner: {v_set_mps: 25}
neighbours:
  - {id: 1, lane: 0, gap_m: 40, speed_mps: 25, behaviour: {type: profile, points: [[0, 25], [2.6, 25], [4.0, 12], [15, 12]]}}
  - {id: 2, lane: 1, gap_m: -45, speed_mps: 33}
expect:
  final_lane: 0
  no_collision: true
  no_return_after_crossing: true
