# SPDX-License-Identifier: Apache-2.0
name: highway_faults
description: >
  The highway world (three lanes, 1500 veh/h/lane, a change to the left at 5 s) with
  sensor faults injected into what lcp-ecu receives: object-list dropouts, lane-signal
  loss, host-motion dropouts, ghost cars beside the host and a late object list.
family: highway
duration_s: 40
road: {lanes: 3, length_m: 3000, lane_width_m: 3.5, speed_limit_mps: 36.1}
traffic: {flow_vph_per_lane: 1500, speed_factor_mean: 0.85, speed_factor_dev: 0.1, car_following: Krauss}
host: {lane: 1, start_m: 300, speed_mps: 28}
request: {direction: left, at_s: 5}
planner: {v_set_mps: 33.33}
faults:
  objects_lost: {rate_per_s: 0.1, duration_s: 0.4}
  lane_lost: {rate_per_s: 0.1, duration_s: 0.3}
  motion_lost: {rate_per_s: 0.05, duration_s: 0.2}
  ghosts: {rate_per_s: 0.1, cycles: 3}
  objects_delay_s: 0.1
