# SPDX-License-Identifier: Apache-2.0
name: queue_braking_leader
description: >
  Lane keeping behind a leader that brakes at 3 m/s^2 into a standing queue (issue: in the
  SUMO lane-drop and exit queues lcp ran into its leader 9 times, braking at the comfort
  limit too late; its following law assumed the leader kept its speed). The host at
  21 m/s, the leader 52 m ahead (centre to centre) at 14 m/s, stopping in 4.7 s: the room
  is there only if the host brakes from the start, within the 3.5 m/s^2 envelope (with
  the leader's acceleration taken as 0 in the law, the host runs into it here).
duration_s: 15
road: {lanes: 2, lane_width_m: 3.5}
host: {lane: 0, speed_mps: 21}
request: {direction: none}
planner: {v_set_mps: 30}
neighbours:
  - {id: 1, lane: 0, gap_m: 52, speed_mps: 14, behaviour: {type: profile, points: [[0, 14], [4.667, 0], [15, 0]]}}
expect:
  final_lane: 0
  no_collision: true
  max_abs_accel_mps2: 3.5
