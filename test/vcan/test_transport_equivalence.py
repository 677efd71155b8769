# SPDX-License-Identifier: Apache-2.0
"""The simulator gives bit-identical results over vcan0 and over the stream transport."""

from __future__ import annotations

from dataclasses import replace

import can

from lcptools import loop, scenario
from lcptools.paths import ROOT
from lcptools.runcmd import ecu_on_iface
from lcptools.streambus import StreamBus


def test_vcan_and_stream_identical(vcan0: str, tmp_path) -> None:
    sc = scenario.load(ROOT / "tools" / "scenarios" / "fig12b_accelerate.yaml")
    sc = replace(sc, duration_s=8.0, planner={})  # short: the VM emulates the CPU
    bus = StreamBus()
    try:
        a = loop.run(sc, bus, transport="stream")
    finally:
        bus.shutdown()
    with ecu_on_iface(vcan0, None, "dev"):
        with can.Bus(interface="socketcan", channel=vcan0) as b:
            v = loop.run(sc, b, transport="socketcan", timeout_s=30.0)
    assert len(a.rows) == len(v.rows) == 400
    for ra, rv in zip(a.rows, v.rows):
        assert ra == rv, f"tick {ra['tick']} differs"
    print(f"\n400 ticks identical over stream ({a.wall_s:.1f} s) and vcan0 ({v.wall_s:.1f} s)")


def test_realtime_paced_run_matches_lockstep(vcan0: str) -> None:
    """Realtime mode over vcan0 paces the ticks at 20 ms of wall time; with the ECU on the
    bus clock the result is the same as an unpaced lockstep run."""
    sc = scenario.load(ROOT / "tools" / "scenarios" / "fig12b_accelerate.yaml")
    sc = replace(sc, duration_s=3.0, planner={})
    runs = []
    for realtime in (False, True):
        with ecu_on_iface(vcan0, None, "dev"):
            with can.Bus(interface="socketcan", channel=vcan0) as b:
                runs.append(loop.run(sc, b, transport="socketcan", realtime=realtime, timeout_s=30.0))
    assert runs[1].wall_s >= 3.0
    assert runs[0].rows == runs[1].rows
    print(f"\nlockstep {runs[0].wall_s:.1f} s, realtime {runs[1].wall_s:.1f} s for 3.0 s simulated")
