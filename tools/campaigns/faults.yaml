# SPDX-License-Identifier: Apache-2.0
name: faults
description: >
  Sensor-fault campaign: the highway world with object-list dropouts, lane-signal loss,
  host-motion dropouts, ghost cars and a 100 ms late object list (tools/sumo/highway_faults.yaml),
  in light and dense traffic, changes left and right. The host must cause no collision
  and overrun nothing.
worlds: [../sumo/highway_faults.yaml]
seeds: [1, 2, 3, 4, 5]
drivers: [lcp]
grid:
  traffic.flow_vph_per_lane: [800, 1500]
  request.direction: [left, right]
criteria:
  collisions_by_host: 0
  overruns: 0
