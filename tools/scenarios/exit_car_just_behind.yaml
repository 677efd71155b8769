# SPDX-License-Identifier: Apache-2.0
name: exit_car_just_behind
description: >
  An exit 600 m on, to the right. The car in the exit lane 10 m behind the host (centre
  to centre: 5.3 m bumper to bumper) keeps the host's 31 m/s; the next one there is
  128 m ahead; the own lane's leader is 95 m ahead at 33.3 m/s. The change needs that
  car further back (its 0.6 s at the crossing plus d_min), and the gap beside has room
  for it: accelerate aims for the gap beside, ahead of that car, and the host is in the
  exit lane long before the exit. Aiming past the car 128 m ahead instead (no plan
  reaches that gap), the host had waited beside the car at ~32 m/s and missed the exit
  (SUMO, fresh exit seed 34, 1000 veh/h/lane).
duration_s: 20
road: {lanes: 3, lane_width_m: 3.5, end_m: 600, end_kind: exit}
host: {lane: 1, speed_mps: 31}
request: {direction: right, at_s: 0.0}
planner: {v_set_mps: 33.33}
neighbours:
  - {id: 1, lane: 0, gap_m: -10, speed_mps: 31}
  - {id: 2, lane: 0, gap_m: 128, speed_mps: 31}
  - {id: 3, lane: 1, gap_m: 95, speed_mps: 33.3}
expect:
  behaviours: [accelerate]
  final_lane: 0
  complete_before_s: 14
  before_end: true
  no_collision: true
  max_abs_accel_mps2: 3.5
  limiting_rules: [own_leader]
