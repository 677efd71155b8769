# SPDX-License-Identifier: Apache-2.0
name: exit_car_keeps_pace
description: >
  An exit 900 m on, to the right; the own lane's leader 50 m ahead slows from 27 to
  24 m/s in the first 4 s, and the host with it. The only car in the exit lane is 8 m
  behind the host (centre to centre: 3.4 m bumper to bumper, short of d_min) and does
  not pass on the right: above 60 km/h it takes the host's speed, whatever the host does
  (SUMO's right-lane drivers, the German StVO sec. 7). Waiting, accelerating ahead of it
  and the gentle
  decelerate never open the gap, and the host drove past its exit (10 of 13 missed exits
  on SUMO exit seeds 1-90). After 3 s of it keeping pace while the host's speed changed,
  the host lets it pass (reason paced_follower, a decelerate for the gap behind it): it
  holds 2.5 m/s below the car, which slows with it, until below 60 km/h the car keeps
  its speed and passes; the host changes in behind it at 10.5 s and completes at 15.0 s
  (326 m, long before the exit). Without the rule it stays beside the car past the exit.
duration_s: 40
road: {lanes: 3, lane_width_m: 3.5, end_m: 900, end_kind: exit}
host: {lane: 1, speed_mps: 27}
request: {direction: right, at_s: 0.0}
planner: {v_set_mps: 33.33}
neighbours:
  - {id: 1, lane: 0, gap_m: -8, speed_mps: 27,
     behaviour: {type: no_overtaking_right, desired_speed_mps: 33.33, time_gap_s: 1.2}}
  - {id: 2, lane: 1, gap_m: 50, speed_mps: 27, behaviour: {type: profile, points: [[0, 27], [4, 24], [40, 24]]}}
expect:
  final_lane: 0
  complete_before_s: 30
  before_end: true
  no_collision: true
  max_abs_accel_mps2: 3.5
  no_return_after_crossing: true
  max_switches_per_2s: 1
  limiting_rules: [paced_pass]
