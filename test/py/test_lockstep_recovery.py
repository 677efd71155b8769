# SPDX-License-Identifier: Apache-2.0
"""Lockstep recovery on the bus clock (lcp-ecu --stream, the same rx code as SocketCAN):
a SIM_SYNC repeated byte for byte is answered again with the same frames and no extra
tick (a peer that lost our answer asks again), and a lost SIM_SYNC costs only its own
tick (the next sync, with a skipped counter, still ticks)."""

from __future__ import annotations

import subprocess

import can

from lcptools.dbc import decode
from lcptools.frames import FrameSource, Host, Obj, Request
from lcptools.paths import ecu_binary


def _lines(frames: list[tuple[int, bytes]], t: float) -> str:
    return "".join(f"({t:.6f}) lcp0 {fid:03X}#{data.hex().upper()}\n" for fid, data in frames)


def _run(text: str) -> tuple[list[can.Message], str]:
    r = subprocess.run([str(ecu_binary()), "--stream", "-", "--out", "-"], input=text, capture_output=True,
                       text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    msgs = []
    for ln in r.stdout.splitlines():
        ts, _, frame = ln.split()
        fid, data = frame.split("#")
        msgs.append(can.Message(timestamp=float(ts[1:-1]), arbitration_id=int(fid, 16), data=bytes.fromhex(data)))
    return msgs, r.stderr


def _status2_ticks(msgs: list[can.Message]) -> list[int]:
    return [int(decode(m.arbitration_id, bytes(m.data))[1]["Tick"]) for m in msgs
            if decode(m.arbitration_id, bytes(m.data))[0] == "LCP_STATUS2"]


def test_repeated_sync_is_answered_again_without_a_tick() -> None:
    src = FrameSource()
    host, objs = Host(speed=25.0), [Obj(id=1, rel_s=30.0, rel_d=0.0)]
    text = ""
    for k in range(4):
        frames = src.tick_frames(k, host, Request(), objs)
        text += _lines(frames, 0.02 * k)
        if k == 2:
            text += _lines(frames[-1:], 0.02 * k)  # the same SIM_SYNC bytes again
    msgs, err = _run(text)
    assert _status2_ticks(msgs) == [0, 1, 2, 2, 3]
    # the second answer of tick 2 is the first one, byte for byte
    per_tick: dict[int, list[bytes]] = {}
    block: list[bytes] = []
    for m in msgs:
        block.append(bytes(m.data) + m.arbitration_id.to_bytes(2, "big"))
        if decode(m.arbitration_id, bytes(m.data))[0] == "LCP_STATUS2":
            tick = int(decode(m.arbitration_id, bytes(m.data))[1]["Tick"])
            per_tick.setdefault(tick, []).append(b"".join(block))
            block = []
    assert per_tick[2][0] == per_tick[2][1]
    assert "4 ticks" in err and "repeated 1" in err


def test_lost_sync_costs_one_tick() -> None:
    src = FrameSource()
    host = Host(speed=25.0)
    text = ""
    for k in range(5):
        frames = src.tick_frames(k, host, Request(), [])
        if k == 2:
            frames = frames[:-1]  # SIM_SYNC of tick 2 lost on the bus
        text += _lines(frames, 0.02 * k)
    msgs, err = _run(text)
    assert _status2_ticks(msgs) == [0, 1, 3, 4]
    assert "syncs lost 1" in err
