# SPDX-License-Identifier: Apache-2.0
name: closing_follower_response
description: >
  The host (lane 1, 25 m/s) is asked to change right; a car in the target lane 30 m
  behind (centre to centre) comes up at 26.5 m/s and follows by IDM. The gap passes the
  older checks (the car's time gap at the crossing, its braking under the host's own cool
  following law), but the car's response - a second of reaction, then its time-gap law -
  would need more than MOBIL's b_safe: check FOLLOWER_RESPONSE alone vetoes the start
  while the host accelerates, and the host changes in front of the car once the response
  fits (the car then brakes about 1 m/s^2).
duration_s: 20
road: {lanes: 3, lane_width_m: 3.5}
host: {lane: 1, speed_mps: 25}
request: {direction: right, at_s: 0.0}
planner: {v_set_mps: 25}
neighbours:
  - {id: 3, lane: 0, gap_m: -30, speed_mps: 26.5, behaviour: {type: idm, desired_speed_mps: 26.5, time_gap_s: 1.0}}
expect:
  final_lane: 0
  no_collision: true
  max_abs_accel_mps2: 2.0
