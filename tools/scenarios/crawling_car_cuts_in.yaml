# SPDX-License-Identifier: Apache-2.0
name: crawling_car_cuts_in
description: >
  A car crawling at 3 m/s at the end of the lane beside the host squeezes into the
  host's lane (SUMO, held-out lane-drop seed 23, 1000 veh/h/lane: it moved in 36 m
  ahead of the host passing at 27 m/s, and the host rear-ended it at the envelope's
  -3.5 m/s^2). No request; the host cruises at 28 m/s in lane 1. The car is 150 m ahead
  in lane 0 and starts its change at 4.5 s, when a host keeping its speed would be 38 m
  behind it. The host passes a car beside its lane at most adjacent_dv_max_mps (10 m/s)
  faster: it brakes from the first sight of the car, is about 50 m behind it at 20 m/s
  when the car moves over, and stops behind it within the envelope.
duration_s: 16
road: {lanes: 2, lane_width_m: 3.5}
host: {lane: 1, speed_mps: 28}
request: {direction: none, at_s: 0.0}
planner: {v_set_mps: 28}
neighbours:
  - {id: 1, lane: 0, gap_m: 150, speed_mps: 3, behaviour: {type: lane_change, at_s: 4.5, to_lane: 1, duration_s: 3, speed_mps: 3}}
expect:
  final_lane: 1
  no_collision: true
  max_abs_accel_mps2: 3.5
  limiting_rules: [adjacent]
