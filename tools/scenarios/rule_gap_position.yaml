# SPDX-License-Identifier: Apache-2.0
name: rule_gap_position
description: >
  Rule GAP_POSITION (docs/rules.md): a right change beside a gap that moves at the host's
  speed (everyone at 25 m/s), the follower 10 m behind (centre to centre, too close for
  the start), the leader 40 m ahead. Nothing brings the gap to the host; the wait moves
  it forward to its place in the gap (follower : leader time gaps) and the change starts
  there. The follower reacts to the host once the host is ahead of it in its lane.
duration_s: 20
road: {lanes: 3, lane_width_m: 3.5}
host: {lane: 1, speed_mps: 25}
request: {direction: right, at_s: 0.0, release: complete}
planner: {v_set_mps: 25}
neighbours:
  - {id: 1, lane: 0, gap_m: -10, speed_mps: 25, behaviour: {type: idm, desired_speed_mps: 25, time_gap_s: 1.0}}
  - {id: 2, lane: 0, gap_m: 40, speed_mps: 25}
expect:
  behaviours: [wait]
  final_lane: 0
  complete_before_s: 15
  no_collision: true
  aborted: false
  max_abs_accel_mps2: 2.0
  no_return_after_crossing: true
  limiting_rules: [gap_position]
