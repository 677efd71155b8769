# SPDX-License-Identifier: Apache-2.0
"""vcan0 figures for `lcp bench` (runs where vcan0 is: host or VM).

Sync-to-command latency: lcp-ecu --clock bus on vcan0; per tick the input frames and
SIM_SYNC are sent with python-can and the time from sending SIM_SYNC to receiving that
tick's LCP_COMMAND is taken (time.perf_counter). Closed loop: fig12a for 20 s in
lockstep over vcan0, simulated seconds per wall second.
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from dataclasses import replace
from pathlib import Path

import can

from lcptools import jsonio
from lcptools import loop, scenario
from lcptools.frames import FrameSource, Host, Obj, Request
from lcptools.paths import ROOT
from lcptools.runcmd import ecu_on_iface


def latency(iface: str, ticks: int) -> list[float]:
    src = FrameSource()
    objs = [Obj(i + 1, -60.0 + 15.0 * i, -3.5 * ((i % 3) - 1)) for i in range(8)]
    out = []
    with ecu_on_iface(iface, None, "release"):
        with can.Bus(interface="socketcan", channel=iface) as bus:
            for k in range(ticks):
                frames = src.tick_frames(k, Host(), Request(), objs)
                for fid, data in frames[:-1]:
                    bus.send(can.Message(arbitration_id=fid, data=data, is_extended_id=False))
                fid, data = frames[-1]
                t0 = time.perf_counter()
                bus.send(can.Message(arbitration_id=fid, data=data, is_extended_id=False))
                while True:
                    m = bus.recv(timeout=5.0)
                    if m is None:
                        raise SystemExit(f"no LCP_COMMAND for tick {k}")
                    if m.arbitration_id == 0x180:
                        out.append((time.perf_counter() - t0) * 1e6)
                        break
                while bus.recv(timeout=0.002) is not None:  # drain the tick's other outputs
                    pass
    return out[10:]  # warm-up ticks excluded


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", required=True)
    ap.add_argument("--iface", default="vcan0")
    ap.add_argument("--ticks", type=int, default=510)
    a = ap.parse_args()
    lat = sorted(latency(a.iface, a.ticks))
    sc = replace(scenario.load(ROOT / "tools" / "scenarios" / "fig12a_wait.yaml"), duration_s=20.0, planner={})
    with ecu_on_iface(a.iface, None, "release"):
        with can.Bus(interface="socketcan", channel=a.iface) as bus:
            run = loop.run(sc, bus, transport="socketcan", timeout_s=30.0)
    res = {"latency_p50_us": statistics.median(lat), "latency_p99_us": lat[int(0.99 * (len(lat) - 1))],
           "latency_samples": len(lat), "closed_loop_x": 20.0 / run.wall_s, "closed_loop_wall_s": run.wall_s}
    Path(a.out).write_text(jsonio.dumps(res, indent=2))
    print(jsonio.dumps(res))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
