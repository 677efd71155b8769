# SPDX-License-Identifier: Apache-2.0
name: lht_right_overtake
description: >
  Left-hand traffic (as in Japan, where the paper's data was recorded): the slow lane is
  the leftmost one (index 1 of 2) and overtaking goes to the right. A right change with
  a free target lane, in category B.
duration_s: 15
road: {lanes: 2, lane_width_m: 3.5, traffic_side: left}
host: {lane: 1, speed_mps: 27}
request: {direction: right, at_s: 0.5}
planner: {v_set_mps: 27}
neighbours:
  - {id: 1, lane: 1, gap_m: 50, speed_mps: 21}
expect:
  categories: [B]
  final_lane: 0
  complete_before_s: 10
  no_collision: true
