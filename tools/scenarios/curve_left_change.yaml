# SPDX-License-Identifier: Apache-2.0
name: curve_left_change
description: >
  A left change on a left-hand curve of radius 500 m at 25 m/s (1.25 m/s² of the
  2 m/s² lateral budget used by the road): the slip bound (eq. 8) keeps the change
  gentle.
duration_s: 15
road: {lanes: 2, lane_width_m: 3.5, curvature_1pm: 0.002}
host: {lane: 0, speed_mps: 25}
request: {direction: left, at_s: 0.5}
planner: {v_set_mps: 25}
neighbours: []
expect:
  final_lane: 1
  complete_before_s: 12
  no_collision: true
