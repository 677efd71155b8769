# SPDX-License-Identifier: Apache-2.0
name: rule_flow_up
description: >
  Rule FLOW_UP (docs/rules.md): a discretionary change left into a faster lane whose
  only car is 60 m behind at 31 m/s (the host at 24 m/s): far enough back for the
  start, but closing so fast that the new follower's braking bound (2 m/s^2 here)
  rejects a start at 24 m/s. The accelerate has no plan (a speed grid of +-0.1 m/s), so
  the wait runs: it matches that car's speed (at most 1 m/s^2) until the checks pass
  (the car's response to the cut-in, FOLLOWER_RESPONSE, last), and the host changes in
  front of it.
duration_s: 24
road: {lanes: 3, lane_width_m: 3.5}
host: {lane: 1, speed_mps: 24}
request: {direction: left, at_s: 0.0, release: complete}
planner: {v_set_mps: 30, follower_brake_max_mps2: 2.0, lon_dv_count: 1, lon_dv_step_mps: 0.1, wait_patience_s: 0}
neighbours:
  - {id: 1, lane: 1, gap_m: 80, speed_mps: 24}
  - {id: 2, lane: 2, gap_m: -60, speed_mps: 30}
expect:
  behaviours: [wait]
  final_lane: 2
  complete_before_s: 21
  no_collision: true
  aborted: false
  max_abs_accel_mps2: 2.5
  limiting_rules: [flow_up]
