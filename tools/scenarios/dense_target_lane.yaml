# SPDX-License-Identifier: Apache-2.0
name: dense_target_lane
description: >
  Dense target lane: cars every 24 m at 24 m/s on the right, one beside the host.
  Category D/C at first (side occupied); the planner waits or adjusts and takes the
  first gap that is long enough, without forcing anyone to brake hard.
duration_s: 35
road: {lanes: 3, lane_width_m: 3.5}
host: {lane: 1, speed_mps: 25}
request: {direction: right, at_s: 0.0}
planner: {v_set_mps: 25}
neighbours:
  - {id: 1, lane: 0, gap_m: -48, speed_mps: 24}
  - {id: 2, lane: 0, gap_m: -24, speed_mps: 24}
  - {id: 3, lane: 0, gap_m: 0, speed_mps: 24}
  - {id: 4, lane: 0, gap_m: 24, speed_mps: 24}
  - {id: 5, lane: 0, gap_m: 48, speed_mps: 24}
expect:
  final_lane: 0
  no_collision: true
  max_abs_accel_mps2: 3.5
