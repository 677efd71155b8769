# SPDX-License-Identifier: Apache-2.0
name: dense_target_26
description: >
  The Fig. 12b geometry with the target-lane cars at 26 m/s, just faster than the host
  (issue: lcp flipped between accelerate and wait, waited 25 s and cancelled though a
  ~20 m bumper-to-bumper gap was there). The choice is now stable: the host accelerates
  and changes ahead of the car that was beside it (start 5.4 s, complete 9.9 s, the
  nearest car 15 m behind at 26 m/s: 0.58 s); the 20 m gap itself is not taken
  (entering it would leave the 26 m/s follower ~8 m, 0.3 s, behind the host).
duration_s: 30
road: {lanes: 3, lane_width_m: 3.5}
host: {lane: 1, speed_mps: 25}
request: {direction: right, at_s: 0.0, release: complete}
planner: {v_set_mps: 25}
neighbours:
  - {id: 1, lane: 0, gap_m: 0, speed_mps: 26}
  - {id: 2, lane: 0, gap_m: -25, speed_mps: 26}
expect:
  final_lane: 0
  complete_before_s: 15
  no_collision: true
  max_switches_per_2s: 1
