# SPDX-License-Identifier: Apache-2.0
name: exit_car_holds_back
description: >
  An exit 700 m on, to the right; the only car in the exit lane is 25 m behind the host
  (centre to centre: 20.5 m bumper to bumper, 0.8 s) and does not pass on the right:
  above 60 km/h it takes the host's speed, whatever the host does. It is not close
  enough to block a start for good: as the exit nears, the start accepts the braking its
  response needs (follower_response_mandatory_mps2) and the host changes in ahead of it,
  complete at 14.8 s. Letting it pass instead (a decelerate that it mirrors down to
  60 km/h; the watch's room was the start room, 0.6 s + d_min = 21 m) completes at 27.6 s
  here and used up the distance to the exit in SUMO's dense exit traffic, so the pacing
  watch lets pass only a car inside lcp_blocking_room_m (18.8 m at 25 m/s).
duration_s: 40
road: {lanes: 3, lane_width_m: 3.5, end_m: 700, end_kind: exit}
host: {lane: 1, speed_mps: 25}
request: {direction: right, at_s: 0.0}
planner: {v_set_mps: 25}
neighbours:
  - {id: 1, lane: 0, gap_m: -25, speed_mps: 25,
     behaviour: {type: no_overtaking_right, desired_speed_mps: 33.33, time_gap_s: 1.2}}
expect:
  final_lane: 0
  before_end: true
  complete_before_s: 20
  no_collision: true
  max_abs_accel_mps2: 3.5
  no_return_after_crossing: true
  max_switches_per_2s: 1
