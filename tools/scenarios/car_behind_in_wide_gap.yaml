# SPDX-License-Identifier: Apache-2.0
name: car_behind_in_wide_gap
description: >
  A right change beside a wide gap with a car just behind the host's rear (issue: in
  SUMO's right lanes 5 of the 6 failed right changes sat 0-7 m ahead of such a car with
  40-110 m free ahead of it, waiting until the request timed out: the wait placed the
  host only in gaps of at most 80 m with a leader, and its own leader's 1.5 s cruise gap
  held it back). Everyone at 25 m/s: the target-lane car 8 m behind (centre to centre,
  3.5 m bumper to bumper), nobody ahead of it in range; the own-lane leader 62 m ahead.
  The wait moves the host forward to the follower's room (where the car's response to
  the cut-in fits MOBIL's b_safe: s0 + 1 s at equal speeds), closing on its own leader to
  no less than leader_time_gap_s, and the host changes in front of the car.
duration_s: 24
road: {lanes: 3, lane_width_m: 3.5}
host: {lane: 1, speed_mps: 25}
request: {direction: right, at_s: 0.0, release: complete}
planner: {v_set_mps: 25}
neighbours:
  - {id: 1, lane: 0, gap_m: -8, speed_mps: 25}
  - {id: 2, lane: 1, gap_m: 62, speed_mps: 25}
expect:
  final_lane: 0
  complete_before_s: 20
  max_abs_accel_mps2: 2.0
  no_collision: true
  aborted: false
  max_switches_per_2s: 1
  no_return_after_crossing: true
  limiting_rules: [own_leader]
