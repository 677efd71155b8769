# SPDX-License-Identifier: Apache-2.0
"""`lcp monitor` serves a Foxglove WebSocket client while a scenario runs: the client
(the `websockets` package; it offers foxglove.websocket.v1 and foxglove.sdk.v1, and
foxglove-sdk 0.30 speaks the latter, the same protocol renamed) sees the channels
advertised, subscribes to /lcp/status and /scene, and receives the run's status tick by
tick, in simulation time, the same sequence `lcp run` writes to its per-tick CSV."""

from __future__ import annotations

import csv
import json
import os
import re
import struct
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

from websockets.sync.client import connect

from lcptools.dbc import tick_s
from lcptools.paths import ROOT

SCENARIO = ROOT / "tools" / "scenarios" / "fig12a_wait.yaml"


def test_monitor_serves_the_status_while_a_scenario_runs(tmp_path: Path) -> None:
    env = dict(os.environ, PYTHONPATH=str(ROOT / "tools"))
    proc = subprocess.Popen([sys.executable, "-m", "lcptools", "monitor", "--run", str(SCENARIO), "--port", "0",
                             "--wait-client", "--no-tui", "--linger", "2"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env, cwd=ROOT)
    try:
        assert proc.stdout is not None
        line = proc.stdout.readline()  # the readiness signal: the server's address
        m = re.search(r"serving (ws://\S+)", line)
        assert m, line + (proc.stderr.read() if proc.stderr else "")
        status: list[tuple[int, dict[str, Any]]] = []
        scenes = 0
        with connect(m.group(1), subprotocols=["foxglove.websocket.v1", "foxglove.sdk.v1"], max_size=None,
                     open_timeout=30) as ws:
            assert ws.subprotocol == "foxglove.sdk.v1"
            channels: dict[str, dict[str, Any]] = {}
            deadline = time.monotonic() + 30
            while not {"/lcp/status", "/scene"} <= set(channels):
                msg = json.loads(ws.recv(timeout=max(0.1, deadline - time.monotonic())))
                if msg.get("op") == "advertise":
                    channels.update({c["topic"]: c for c in msg["channels"]})
            assert channels["/scene"]["schemaName"] == "foxglove.SceneUpdate"
            assert "segment" in json.loads(channels["/lcp/status"]["schema"])["properties"]
            subs = {1: "/lcp/status", 2: "/scene"}
            ws.send(json.dumps({"op": "subscribe", "subscriptions": [
                {"id": k, "channelId": channels[t]["id"]} for k, t in subs.items()]}))
            deadline = time.monotonic() + 120
            while len(status) < 1500 and time.monotonic() < deadline:
                try:
                    data = ws.recv(timeout=5)
                except TimeoutError:
                    break
                if isinstance(data, bytes) and data[0] == 0x01:
                    sub, t_ns = struct.unpack_from("<IQ", data, 1)
                    if subs[sub] == "/lcp/status":
                        status.append((t_ns, json.loads(data[13:])))
                    else:
                        scenes += 1
        assert proc.wait(timeout=60) == 0, proc.stderr.read() if proc.stderr else ""
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    # Every tick's status, timed by the tick, as `lcp run` records the same scenario.
    assert len(status) == 1500 and scenes >= 10  # live scenes come at most every 50 ms of wall time
    assert [t for t, _ in status] == [round(s["tick"] * tick_s() * 1e9) for _, s in status]
    assert [s["tick"] for _, s in status] == list(range(1500))
    out = tmp_path / "run"
    r = subprocess.run([sys.executable, "-m", "lcptools", "run", str(SCENARIO), "--out", str(out), "--no-plots"],
                       capture_output=True, text=True, env=env, cwd=ROOT, timeout=300)
    assert r.returncode == 0, r.stderr
    with (out / "fig12a_wait.csv").open() as f:
        rows = list(csv.DictReader(f))
    assert [s["segment"] for _, s in status] == [int(x["segment"]) for x in rows]
    assert [s["behaviour_name"] for _, s in status][-1] == "NONE" and "MOTION" in {s["segment_name"] for _, s in status}


def test_the_receive_queue_is_deepened_past_rmem_max() -> None:
    """The monitor's CAN socket gets a queue of seconds of bus (beyond net.core.rmem_max as
    root): the default holds well under a second, and a monitor in the emulated VM falls
    behind for longer than that. (A UDP socket here: the option is the socket layer's.)"""
    import socket

    from lcptools.monitor import RCVBUF_BYTES, deepen_receive_queue

    rmem_max = int(Path("/proc/sys/net/core/rmem_max").read_text())
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        got = deepen_receive_queue(s, RCVBUF_BYTES)
    # The kernel doubles what it grants; without CAP_NET_ADMIN it caps at rmem_max.
    assert got == 2 * (RCVBUF_BYTES if os.geteuid() == 0 else min(RCVBUF_BYTES, rmem_max))
