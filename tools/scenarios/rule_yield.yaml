# SPDX-License-Identifier: Apache-2.0
name: rule_yield
description: >
  Rule YIELD (docs/rules.md): no request; a car beside the host in the left lane (its
  centre 2 m ahead, 24 m/s) starts a slow change into the host's lane. Beside the host it
  is no leader (it cannot move in there yet); the host lets it in, slowing at 1 m/s^2
  while it is beside, then follows it.
duration_s: 8
road: {lanes: 3, lane_width_m: 3.5}
host: {lane: 1, speed_mps: 25}
request: {direction: none, at_s: 0.0, release: complete}
planner: {v_set_mps: 25}
neighbours:
  - {id: 1, lane: 2, gap_m: 2, speed_mps: 24, behaviour: {type: lane_change, at_s: 0.0, to_lane: 1, duration_s: 20, speed_mps: 24}}
expect:
  final_lane: 1
  no_collision: true
  max_abs_accel_mps2: 2.5
  limiting_rules: [yield]
