# SPDX-License-Identifier: Apache-2.0
name: exit
description: >
  Exit: three lanes, the host in the middle lane must reach the rightmost lane before
  the exit at 1000 m (asked from 2 s on); SUMO traffic, 10 % of which takes the exit.
family: exit
duration_s: 40
road: {lanes: 3, length_m: 3000, lane_width_m: 3.5, speed_limit_mps: 36.1, end_m: 1000}
traffic: {flow_vph_per_lane: 1500, speed_factor_mean: 0.85, speed_factor_dev: 0.1, car_following: Krauss, exit_share: 0.1}
host: {lane: 1, start_m: 300, speed_mps: 28}
request: {direction: right, at_s: 2}
planner: {v_set_mps: 33.33}
