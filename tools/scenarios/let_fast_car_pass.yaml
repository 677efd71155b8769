# SPDX-License-Identifier: Apache-2.0
name: let_fast_car_pass
description: >
  The paper's Fig. 7 case B (and Fig. 1): a faster car closes in from behind in the
  target lane. Decelerate-then-change is allowed although the target back cell is
  occupied (its vehicle will pass); the host lets it pass and enters behind it.
duration_s: 20
road: {lanes: 3, lane_width_m: 3.5}
host: {lane: 1, speed_mps: 25}
request: {direction: right, at_s: 0.0, release: complete}
planner: {v_set_mps: 25}
neighbours:
  - {id: 1, lane: 0, gap_m: -12, speed_mps: 31}
expect:
  final_lane: 0
  complete_before_s: 15
  no_collision: true
  categories: [B]
  max_switches_per_2s: 1
