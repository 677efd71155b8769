# SPDX-License-Identifier: Apache-2.0
"""`lcp sumo --transport socketcan`: the same SUMO episode over vcan0 and over the stream
transport gives identical rows (lcp-ecu on the bus clock, lockstep on SIM_SYNC)."""

from __future__ import annotations

from lcptools.paths import ROOT, ecu_binary
from lcptools.streambus import StreamBus
from lcptools.sumo import bridge, worldfile
from lcptools.sumo.episode import NET_CACHE, _SocketcanEcu


def test_sumo_episode_same_over_vcan_and_stream(vcan0: str) -> None:
    world = worldfile.load(ROOT / "tools" / "sumo" / "highway.yaml",
                           {"duration_s": 3, "traffic.flow_vph_per_lane": 600, "request.at_s": 0.5})
    a = bridge.run_episode(world, 2, cache=NET_CACHE, transport="stream",
                           bus_factory=lambda cfg: StreamBus(ecu=ecu_binary(), config=cfg))
    v = bridge.run_episode(world, 2, cache=NET_CACHE, transport="socketcan",
                           bus_factory=lambda cfg: _SocketcanEcu(vcan0, cfg, "dev"))
    assert len(a.rows) == len(v.rows) == 150
    for ra, rv in zip(a.rows, v.rows):
        assert ra == rv, f"tick {ra['tick']} differs"
    assert any(r["segment"] > 0 for r in v.rows)  # lcp answered with a plan, not only idle
    print(f"\n150 SUMO ticks identical over stream ({a.wall_s:.1f} s) and vcan0 ({v.wall_s:.1f} s)")
