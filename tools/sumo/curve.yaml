# SPDX-License-Identifier: Apache-2.0
name: curve
description: >
  A three-lane highway on a constant left curve (radius 1000 m), 1200 veh/h/lane; the
  host in the middle lane asks to change right at 4 s.
family: highway
duration_s: 30
road: {lanes: 3, length_m: 3000, lane_width_m: 3.5, speed_limit_mps: 33.3, curvature_1pm: 0.001}
traffic: {flow_vph_per_lane: 1200, speed_factor_mean: 0.85, speed_factor_dev: 0.1, car_following: EIDM}
host: {lane: 1, start_m: 300, speed_mps: 27}
request: {direction: right, at_s: 4}
planner: {v_set_mps: 30}
