# SPDX-License-Identifier: Apache-2.0
name: pacing_car_behind
description: >
  A right change beside a gap that moves with the host (issue: in SUMO's right lanes a
  car 1-6 m behind the host's rear kept its speed, and the paper's wait - keep speed
  until a gap comes by - waited until the request timed out). Everyone at 25 m/s: the
  target-lane car 14 m behind (centre to centre), the next one 20 m ahead; the room
  between them (24.6 m bumper to bumper) is less than the 0.6 s + 0.7 s both time gaps
  need, so neither a change nor a place in the gap. Once the wait has lasted
  wait_patience_s (3 s) without a start it gives way to a feasible move (a decelerate
  here, at most 2 m/s^2: a discretionary move brakes no harder than a_max); the host
  starts at 10.6 s and completes at 15.6 s, behind the car. With wait_patience_s = 0
  it waits the whole 24 s.
duration_s: 24
road: {lanes: 3, lane_width_m: 3.5}
host: {lane: 1, speed_mps: 25}
request: {direction: right, at_s: 0.0, release: complete}
planner: {v_set_mps: 25}
neighbours:
  - {id: 1, lane: 0, gap_m: -14, speed_mps: 25}
  - {id: 2, lane: 0, gap_m: 20, speed_mps: 25}
  - {id: 3, lane: 1, gap_m: 80, speed_mps: 25}
expect:
  final_lane: 0
  complete_before_s: 20
  max_abs_accel_mps2: 2.0
  no_collision: true
  max_switches_per_2s: 1
  no_return_after_crossing: true
