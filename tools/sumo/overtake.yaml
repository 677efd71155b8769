# SPDX-License-Identifier: Apache-2.0
name: overtake
description: >
  A slow vehicle (22 m/s) 80 m ahead of the host in the middle lane; the host asks to
  overtake on the left at 3 s; SUMO traffic at 1000 veh/h/lane.
family: overtake
duration_s: 40
road: {lanes: 3, length_m: 3000, lane_width_m: 3.5, speed_limit_mps: 36.1}
traffic: {flow_vph_per_lane: 1000, speed_factor_mean: 0.85, speed_factor_dev: 0.1, car_following: Krauss}
host: {lane: 1, start_m: 300, speed_mps: 28}
request: {direction: left, at_s: 3}
slow_vehicle: {gap_m: 80, speed_mps: 22}
planner: {v_set_mps: 33.33}
