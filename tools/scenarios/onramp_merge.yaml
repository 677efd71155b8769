# SPDX-License-Identifier: Apache-2.0
name: onramp_merge
description: >
  On-ramp: the host is in the acceleration lane (lane 0), which ends 300 m ahead.
  Traffic in the main lane at 27 m/s (drivers who react: IDM) with a car beside the
  host. The planner finds a gap and merges left before the lane ends, without making
  the new follower brake hard.
duration_s: 20
road: {lanes: 2, lane_width_m: 3.5, end_m: 300, end_kind: lane_end}
host: {lane: 0, speed_mps: 24}
request: {direction: left, at_s: 0.0, release: complete}
planner: {v_set_mps: 27}
neighbours:
  - {id: 1, lane: 1, gap_m: 2, speed_mps: 27, behaviour: {type: idm, desired_speed_mps: 27}}
  - {id: 2, lane: 1, gap_m: 45, speed_mps: 27, behaviour: {type: idm, desired_speed_mps: 27}}
  - {id: 3, lane: 1, gap_m: -40, speed_mps: 27, behaviour: {type: idm, desired_speed_mps: 27}}
expect:
  final_lane: 1
  before_end: true
  no_collision: true
  max_abs_accel_mps2: 3.5
  limiting_rules: [behaviour_plan]
