# SPDX-License-Identifier: Apache-2.0
name: lane_end_standstill_start
description: >
  The scene of lane_end_no_gap until the host has stopped before the end of its lane;
  then the standing queue beside it drives off (from 14 s, to 12 m/s in 6 s) and the
  lane behind the host empties. The change starts from a standstill and must finish:
  in the lateral motion the lane-end stop law lets the host creep on towards the end
  itself (where before it held the host at its segment-1 stop point, so a change
  started standing never moved: SUMO, on-ramp seed 10 at 2000 veh/h/lane). The host's
  front never passes the end less the jam distance (d_min / 2) in its own lane.
duration_s: 50
road: {lanes: 2, lane_width_m: 3.5, end_m: 180, end_kind: lane_end}
host: {lane: 0, speed_mps: 25}
request: {direction: left, at_s: 0.0, release: complete}
planner: {v_set_mps: 25}
neighbours:
  - {id: 1, lane: 1, gap_m: 40, speed_mps: 0, behaviour: {type: profile, points: [[0, 0], [14, 0], [20, 12]]}}
  - {id: 2, lane: 1, gap_m: 47, speed_mps: 0, behaviour: {type: profile, points: [[0, 0], [14, 0], [20, 12]]}}
  - {id: 3, lane: 1, gap_m: 54, speed_mps: 0, behaviour: {type: profile, points: [[0, 0], [14, 0], [20, 12]]}}
  - {id: 4, lane: 1, gap_m: 61, speed_mps: 0, behaviour: {type: profile, points: [[0, 0], [14, 0], [20, 12]]}}
  - {id: 5, lane: 1, gap_m: 68, speed_mps: 0, behaviour: {type: profile, points: [[0, 0], [14, 0], [20, 12]]}}
  - {id: 6, lane: 1, gap_m: 75, speed_mps: 0, behaviour: {type: profile, points: [[0, 0], [14, 0], [20, 12]]}}
  - {id: 7, lane: 1, gap_m: 82, speed_mps: 0, behaviour: {type: profile, points: [[0, 0], [14, 0], [20, 12]]}}
  - {id: 8, lane: 1, gap_m: 89, speed_mps: 0, behaviour: {type: profile, points: [[0, 0], [14, 0], [20, 12]]}}
  - {id: 9, lane: 1, gap_m: 96, speed_mps: 0, behaviour: {type: profile, points: [[0, 0], [14, 0], [20, 12]]}}
  - {id: 10, lane: 1, gap_m: 103, speed_mps: 0, behaviour: {type: profile, points: [[0, 0], [14, 0], [20, 12]]}}
  - {id: 11, lane: 1, gap_m: 110, speed_mps: 0, behaviour: {type: profile, points: [[0, 0], [14, 0], [20, 12]]}}
  - {id: 12, lane: 1, gap_m: 117, speed_mps: 0, behaviour: {type: profile, points: [[0, 0], [14, 0], [20, 12]]}}
  - {id: 13, lane: 1, gap_m: 124, speed_mps: 0, behaviour: {type: profile, points: [[0, 0], [14, 0], [20, 12]]}}
  - {id: 14, lane: 1, gap_m: 131, speed_mps: 0, behaviour: {type: profile, points: [[0, 0], [14, 0], [20, 12]]}}
  - {id: 15, lane: 1, gap_m: 138, speed_mps: 0, behaviour: {type: profile, points: [[0, 0], [14, 0], [20, 12]]}}
  - {id: 16, lane: 1, gap_m: 145, speed_mps: 0, behaviour: {type: profile, points: [[0, 0], [14, 0], [20, 12]]}}
  - {id: 17, lane: 1, gap_m: 152, speed_mps: 0, behaviour: {type: profile, points: [[0, 0], [14, 0], [20, 12]]}}
  - {id: 18, lane: 1, gap_m: 159, speed_mps: 0, behaviour: {type: profile, points: [[0, 0], [14, 0], [20, 12]]}}
  - {id: 19, lane: 1, gap_m: 166, speed_mps: 0, behaviour: {type: profile, points: [[0, 0], [14, 0], [20, 12]]}}
  - {id: 20, lane: 1, gap_m: 173, speed_mps: 0, behaviour: {type: profile, points: [[0, 0], [14, 0], [20, 12]]}}
  - {id: 21, lane: 1, gap_m: 180, speed_mps: 0, behaviour: {type: profile, points: [[0, 0], [14, 0], [20, 12]]}}
  - {id: 22, lane: 1, gap_m: 187, speed_mps: 0, behaviour: {type: profile, points: [[0, 0], [14, 0], [20, 12]]}}
  - {id: 23, lane: 1, gap_m: 194, speed_mps: 0, behaviour: {type: profile, points: [[0, 0], [14, 0], [20, 12]]}}
expect:
  final_lane: 1
  no_collision: true
  never_past_m: 177.5
  aborted: false
  max_abs_accel_mps2: 3.5
