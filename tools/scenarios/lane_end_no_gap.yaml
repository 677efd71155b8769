# SPDX-License-Identifier: Apache-2.0
name: lane_end_no_gap
description: >
  The host's own lane ends at 180 m and the lane beside it is a standing queue with no
  gap, reaching past the end (issue: lcp drove past the end of an ending lane at full speed). The change is
  mandatory: the host stops before the end, lane_end_margin_m (10 m) plus the jam
  distance short of it, and keeps the request armed.
duration_s: 40
road: {lanes: 2, lane_width_m: 3.5, end_m: 180, end_kind: lane_end}
host: {lane: 0, speed_mps: 25}
request: {direction: left, at_s: 0.0, release: complete}
planner: {v_set_mps: 25}
neighbours:
  - {id: 1, lane: 1, gap_m: 40, speed_mps: 0}
  - {id: 2, lane: 1, gap_m: 47, speed_mps: 0}
  - {id: 3, lane: 1, gap_m: 54, speed_mps: 0}
  - {id: 4, lane: 1, gap_m: 61, speed_mps: 0}
  - {id: 5, lane: 1, gap_m: 68, speed_mps: 0}
  - {id: 6, lane: 1, gap_m: 75, speed_mps: 0}
  - {id: 7, lane: 1, gap_m: 82, speed_mps: 0}
  - {id: 8, lane: 1, gap_m: 89, speed_mps: 0}
  - {id: 9, lane: 1, gap_m: 96, speed_mps: 0}
  - {id: 10, lane: 1, gap_m: 103, speed_mps: 0}
  - {id: 11, lane: 1, gap_m: 110, speed_mps: 0}
  - {id: 12, lane: 1, gap_m: 117, speed_mps: 0}
  - {id: 13, lane: 1, gap_m: 124, speed_mps: 0}
  - {id: 14, lane: 1, gap_m: 131, speed_mps: 0}
  - {id: 15, lane: 1, gap_m: 138, speed_mps: 0}
  - {id: 16, lane: 1, gap_m: 145, speed_mps: 0}
  - {id: 17, lane: 1, gap_m: 152, speed_mps: 0}
  - {id: 18, lane: 1, gap_m: 159, speed_mps: 0}
  - {id: 19, lane: 1, gap_m: 166, speed_mps: 0}
  - {id: 20, lane: 1, gap_m: 173, speed_mps: 0}
  - {id: 21, lane: 1, gap_m: 180, speed_mps: 0}
  - {id: 22, lane: 1, gap_m: 187, speed_mps: 0}
  - {id: 23, lane: 1, gap_m: 194, speed_mps: 0}
expect:
  final_lane: 0
  no_collision: true
  never_past_m: 170.5
  cancelled: false
  max_abs_accel_mps2: 3.5
  limiting_rules: [flow_match, lane_end]
