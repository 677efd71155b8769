# SPDX-License-Identifier: Apache-2.0
name: abort_stays_on_the_origin_side
description: >
  A car two lanes over (lane 0, 2 m ahead, the host's 25 m/s) moves into the target lane
  1.6 s after the host started its change right from lane 2: the continuation check turns
  the change back while the host's centre is still in lane 2. The return is planned to
  stay there (its candidates may not carry the centre over the line it was turned back
  from) and the host never enters lane 1 beside the car. Before returns were held to the
  origin side, the return crossed into lane 1 and met the car.
duration_s: 12
road: {lanes: 3, lane_width_m: 3.5}
host: {lane: 2, speed_mps: 25}
request: {direction: right, at_s: 0.0, withdraw_at_s: 6.0}
planner: {v_set_mps: 25}
neighbours:
  - {id: 7, lane: 0, gap_m: 2, speed_mps: 25, behaviour: {type: lane_change, at_s: 1.6, to_lane: 1, duration_s: 2.5}}
expect:
  aborted: true
  final_lane: 2
  no_collision: true
  no_crossing_after_abort: true
