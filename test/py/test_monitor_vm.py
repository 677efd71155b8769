# SPDX-License-Identifier: Apache-2.0
"""`lcp monitor` where the bus is, served to the host: `lcp vm --forward PORT` boots the VM
with a real vcan0, the monitor listens there (--iface vcan0, on the guest's 0.0.0.0) while
`lcp run --transport socketcan --realtime` drives lcp-ecu over vcan0 next to it, and a
Foxglove WebSocket client on the host (the `websockets` package) connects to
ws://127.0.0.1:PORT, subscribes to /lcp/status and /scene and receives every tick's status.

The test lives in test/py, not test/vcan: the client must be on the host side of the
forward, and test/vcan runs inside the VM. It boots its own VM (one boot) on every kernel,
with or without CAN, because what it checks is the forward.

Readiness is by signal only: the client connects once the guest printed the monitor's
`serving` line, the run starts once the monitor wrote its ready file (it has a subscriber
then, --wait-client), the client leaves once it has the last tick, and the monitor then
ends (--linger waits for the clients to leave)."""

from __future__ import annotations

import csv
import json
import os
import queue
import re
import shlex
import socket
import struct
import subprocess
import sys
import threading
import time
from pathlib import Path
from typing import Any

from websockets.exceptions import ConnectionClosed
from websockets.sync.client import connect

from lcptools.dbc import tick_s
from lcptools.paths import ROOT

SCENARIO = "tools/scenarios/fig12a_wait.yaml"
TICKS = 1500  # fig12a_wait: 30 s of 20 ms ticks
#: Upper bounds only (the VM emulates its CPU; a loaded machine boots it in minutes).
BOOT_S = 900.0
RUN_S = 600.0


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def test_monitor_in_the_vm_serves_a_host_client(tmp_path: Path) -> None:
    port = _free_port()
    out = tmp_path / "run"  # the host's folder, seen by the guest over 9p
    py = ".venv/bin/python -m lcptools"
    ready = "$TMPDIR/monitor.ready"
    guest = (
        f"{py} monitor --iface vcan0 --host 0.0.0.0 --port {port} --wait-client --no-tui --idle 5 "
        f"--linger 60 --ready-file {ready} & m=$!; "
        f"while [ ! -e {ready} ]; do kill -0 $m 2>/dev/null || exit 3; sleep 0.1; done; "
        f"{py} run {SCENARIO} --transport socketcan --realtime --no-plots --out {shlex.quote(str(out))}; r=$?; "
        "wait $m || exit 4; exit $r")
    env = dict(os.environ, PYTHONPATH=str(ROOT / "tools"))
    proc = subprocess.Popen([sys.executable, "-m", "lcptools", "vm", "--timeout", str(BOOT_S + RUN_S),
                             "--forward", str(port), "--", "sh", "-c", guest],
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env, cwd=ROOT)
    lines: queue.Queue[str | None] = queue.Queue()
    console: list[str] = []

    def pump() -> None:
        assert proc.stdout is not None
        for ln in proc.stdout:
            console.append(ln)
            lines.put(ln)
        lines.put(None)

    threading.Thread(target=pump, daemon=True).start()
    status: list[tuple[int, dict[str, Any]]] = []
    scenes = 0
    try:
        deadline = time.monotonic() + BOOT_S
        while True:  # the readiness signal: the monitor in the guest serves
            ln = lines.get(timeout=max(0.1, deadline - time.monotonic()))
            assert ln is not None, "the VM ended before the monitor served:\n" + "".join(console[-30:])
            if "lcp monitor: serving" in ln:
                break
        with connect(f"ws://127.0.0.1:{port}", subprotocols=["foxglove.sdk.v1"], max_size=None, max_queue=None,
                     open_timeout=60) as ws:
            channels: dict[str, dict[str, Any]] = {}
            deadline = time.monotonic() + 60
            while not {"/lcp/status", "/scene"} <= set(channels):
                msg = json.loads(ws.recv(timeout=max(0.1, deadline - time.monotonic())))
                if msg.get("op") == "advertise":
                    channels.update({c["topic"]: c for c in msg["channels"]})
            subs = {1: "/lcp/status", 2: "/scene"}
            ws.send(json.dumps({"op": "subscribe", "subscriptions": [
                {"id": k, "channelId": channels[t]["id"]} for k, t in subs.items()]}))
            deadline = time.monotonic() + RUN_S
            while time.monotonic() < deadline and not (status and status[-1][1]["tick"] == TICKS - 1):
                try:
                    data = ws.recv(timeout=max(0.1, deadline - time.monotonic()))
                except (TimeoutError, ConnectionClosed):
                    break  # the asserts below tell what was missing
                if isinstance(data, bytes) and data[0] == 0x01:
                    sub, t_ns = struct.unpack_from("<IQ", data, 1)
                    if subs[sub] == "/lcp/status":
                        status.append((t_ns, json.loads(data[13:])))
                    else:
                        scenes += 1
        rc = proc.wait(timeout=120)
        text = "".join(console)
        assert rc == 0, f"exit {rc}, {len(status)} status received:\n" + text[-3000:]
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    got = [s["tick"] for _, s in status]
    missing = sorted(set(range(TICKS)) - set(got))
    print(f"{len(got)} of {TICKS} status received on the host ({100 * len(missing) / TICKS:.1f} % lost; "
          f"first missing {missing[:5]}), {scenes} scenes\n" + text[-3000:])
    # The monitor published every tick's status (none lost on vcan0) ...
    m = re.search(r"lcp monitor: published (\d+) status", text)
    assert m and int(m.group(1)) == TICKS, text[-2000:]
    # ... and the client on the host received every one of them, in order, timed by its tick.
    ticks = [s["tick"] for _, s in status]
    assert ticks == list(range(TICKS)), f"{len(ticks)} of {TICKS} received:\n" + text[-3000:]
    assert [t for t, _ in status] == [round(k * tick_s() * 1e9) for k in ticks]
    assert scenes >= 10  # live scenes come at most every 50 ms of wall time
    # The decisions are the run's: lcp run recorded the same ticks from its own side of vcan0.
    with (out / "fig12a_wait.csv").open() as f:
        rows = list(csv.DictReader(f))
    assert [s["segment"] for _, s in status] == [int(r["segment"]) for r in rows]
    assert [s["behaviour"] for _, s in status] == [int(r["behaviour"]) for r in rows]
    names = {s["segment_name"] for _, s in status}
    assert {"MOTION"} <= names and status[-1][1]["behaviour_name"] == "NONE"
