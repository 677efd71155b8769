# SPDX-License-Identifier: Apache-2.0
name: onramp
description: >
  On-ramp: two main lanes, the host enters on a 300 m acceleration lane at 22 m/s and
  must merge left before it ends at 900 m; SUMO traffic on the main lanes.
family: onramp
duration_s: 40
road: {lanes: 2, length_m: 3000, lane_width_m: 3.5, speed_limit_mps: 33.3, end_m: 900, ramp_length_m: 300}
traffic: {flow_vph_per_lane: 1500, speed_factor_mean: 0.85, speed_factor_dev: 0.1, car_following: Krauss}
host: {lane: 0, start_m: 620, speed_mps: 22}
request: {direction: left, at_s: 0}
planner: {v_set_mps: 30}
