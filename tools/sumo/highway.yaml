# SPDX-License-Identifier: Apache-2.0
name: highway
description: >
  Straight three-lane highway, SUMO traffic at 1500 veh/h/lane (Krauss, SL2015),
  the host in the middle lane asks for a discretionary change to the left at 5 s.
family: highway
duration_s: 40
road: {lanes: 3, length_m: 3000, lane_width_m: 3.5, speed_limit_mps: 36.1}
traffic: {flow_vph_per_lane: 1500, speed_factor_mean: 0.85, speed_factor_dev: 0.1, car_following: Krauss}
host: {lane: 1, start_m: 300, speed_mps: 28}
request: {direction: left, at_s: 5}
planner: {v_set_mps: 33.33}
