# SPDX-License-Identifier: Apache-2.0
name: lane_drop
description: >
  Three lanes, the rightmost ends at 1000 m (mandatory merge). The host drives in the
  ending lane at 30 m/s and asks to merge left from the start; SUMO traffic on every lane.
family: lane_drop
duration_s: 50
road: {lanes: 3, length_m: 3000, lane_width_m: 3.5, speed_limit_mps: 36.1, end_m: 1000}
traffic: {flow_vph_per_lane: 1500, speed_factor_mean: 0.85, speed_factor_dev: 0.1, car_following: Krauss}
host: {lane: 0, start_m: 300, speed_mps: 30}
request: {direction: left, at_s: 0}
planner: {v_set_mps: 33.33}
