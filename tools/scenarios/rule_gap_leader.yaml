# SPDX-License-Identifier: Apache-2.0
name: rule_gap_leader
description: >
  Rule GAP_LEADER (docs/rules.md): a mandatory change to the right toward an exit 645 m
  ahead; the host at 31.8 m/s has just passed a right-lane car (6 m behind, 28.6 m/s),
  the right lane ahead runs at 25 m/s. The accelerate toward the gap ahead of that car
  follows the gap's slower leader as from the target lane (braking at most 1 m/s^2)
  instead of holding the host's speed past every gap of the slower lane.
duration_s: 20
road: {lanes: 3, lane_width_m: 3.5, end_m: 645, end_kind: exit}
host: {lane: 1, speed_mps: 31.8}
request: {direction: right, at_s: 0.0, release: complete}
planner: {v_set_mps: 33.33}
neighbours:
  - {id: 1, lane: 0, gap_m: -6, speed_mps: 28.6}
  - {id: 2, lane: 0, gap_m: 47, speed_mps: 25}
  - {id: 3, lane: 0, gap_m: 107, speed_mps: 25}
expect:
  behaviours: [accelerate]
  final_lane: 0
  no_collision: true
  before_end: true
  max_abs_accel_mps2: 3.5
  limiting_rules: [gap_leader]
