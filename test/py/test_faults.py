# SPDX-License-Identifier: Apache-2.0
"""The fault handling table, measured: each fault injected into lcp-ecu's inputs
(stream transport, bus clock, the same rx code as SocketCAN), ticks until the status
shows it, what the planner does meanwhile, ticks until it is gone after the fault ends.
Bounds from the validity table (firmware_sim/rx.h): timeouts 5 cycles (host, lane) and
3 cycles (request, object list); buckets recover within two good frames; a single bad
frame never invalidates a list or aborts a change (closed-loop checks below).

The table is written to build/fault_table.md (the README quotes it)."""

from __future__ import annotations

import subprocess
from dataclasses import dataclass, replace
from typing import Callable

from lcptools import loop, scenario
from lcptools.dbc import decode
from lcptools.frames import FrameSource, Host, Obj, Request
from lcptools.paths import BUILD, ROOT, ecu_binary
from lcptools.streambus import StreamBus

F_HOST, F_LANE, F_OBJECTS, F_REQUEST, F_SYNC, F_CRC, F_COUNTER, F_OBJLIST = (1 << i for i in range(8))
N_TICKS = 120
FAULT_AT = 40  # first faulty tick (a multiple of 5: object cycles start there)

Frames = list[tuple[int, bytes]]
Mutator = Callable[[int, Frames, FrameSource], Frames]


def _objects(n: int) -> list[Obj]:
    """n neighbours in the lanes left and right (and behind in the own lane), none ahead
    in the host's lane: with clean inputs the host speeds up toward its set speed."""
    out = []
    for i in range(n):
        lane = (i % 3) - 1
        s = -150.0 + 10.0 * i
        if lane == 0 and s > -10.0:
            s = -20.0 - 3.0 * i
        out.append(Obj(id=i + 1, rel_s=s, rel_d=3.5 * lane, rel_vs=0.5))
    return out


def _run(mutate: Mutator, n_objects: int = 32) -> list[dict]:
    """Outputs per tick (LCP_STATUS fields) of an open-loop run with `mutate` applied."""
    src = FrameSource()
    host, req, objs = Host(speed=25.0), Request(), _objects(n_objects)
    lines = []
    for k in range(N_TICKS):
        for fid, data in mutate(k, src.tick_frames(k, host, req, objs), src):
            lines.append(f"({0.02 * k:.6f}) lcp0 {fid:03X}#{data.hex().upper()}\n")
    r = subprocess.run([str(ecu_binary()), "--stream", "-", "--out", "-"], input="".join(lines), capture_output=True,
                       text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    rows: list[dict] = []
    accel = 0.0
    for ln in r.stdout.splitlines():
        _, _, frame = ln.split()
        fid, data = frame.split("#")
        name, sig = decode(int(fid, 16), bytes.fromhex(data))
        if name == "LCP_COMMAND":  # each tick: COMMAND, then STATUS, STATUS2, ...
            accel = float(sig["TargetAccel"])
        elif name == "LCP_STATUS":
            rows.append(dict(sig) | {"accel": accel})
        elif name == "LCP_STATUS2" and rows:
            rows[-1]["tick"] = int(sig["Tick"])
    return rows


def _between(k0: int, k1: int, fn: Callable[[int, Frames, FrameSource], Frames]) -> Mutator:
    return lambda k, fr, src: fn(k, fr, src) if k0 <= k < k1 else fr


def _drop(name_prefix: str) -> Callable[[int, Frames, FrameSource], Frames]:
    from lcptools.dbc import database
    ids = {m.frame_id for m in database().messages if m.name.startswith(name_prefix)}
    return lambda k, fr, src: [f for f in fr if f[0] not in ids]


def _corrupt(name: str) -> Callable[[int, Frames, FrameSource], Frames]:
    from lcptools.dbc import database
    fid = database().get_message_by_name(name).frame_id
    return lambda k, fr, src: [(i, bytes([d[0] ^ 0x5A]) + d[1:]) if i == fid else (i, d) for i, d in fr]


def _freeze(name: str) -> Callable[[int, Frames, FrameSource], Frames]:
    """Resend the last good frame of `name` (a frozen alive counter)."""
    from lcptools.dbc import database
    fid = database().get_message_by_name(name).frame_id
    last: dict[int, bytes] = {}

    def f(k: int, fr: Frames, src: FrameSource) -> Frames:
        out = []
        for i, d in fr:
            if i == fid:
                d = last.setdefault(i, d)
            out.append((i, d))
        return out
    return f


def _duplicate(k: int, fr: Frames, src: FrameSource) -> Frames:
    out = []
    for i, d in fr:
        out.append((i, d))
        if i != 0x100:  # every input twice (the sync once: it is the clock)
            out.append((i, d))
    return out


@dataclass
class Row:
    fault: str
    bit: int
    detect: int | None
    recover: int | None
    behaviour: str


_CLEAN: list[dict] = []


def _measure(fault: str, bit: int, mutate: Mutator, duration: int, n_objects: int = 32) -> Row:
    if not _CLEAN:
        _CLEAN.extend(_run(lambda k, fr, src: fr, n_objects))
    rows = _run(mutate, n_objects)
    assert len(rows) == N_TICKS
    on = [k for k in range(FAULT_AT, N_TICKS) if int(rows[k]["Faults"]) & bit]
    detect = on[0] - FAULT_AT if on else None
    end = FAULT_AT + duration
    recover = None
    if on:
        clear = [k for k in range(end, N_TICKS) if not int(rows[k]["Faults"]) & bit]
        recover = clear[0] - end if clear else None
    window = range(FAULT_AT, min(N_TICKS, end + 10))
    drop = max(_CLEAN[k]["accel"] - rows[k]["accel"] for k in window)
    beh = (f"slows: command {drop:.2f} m/s^2 below the clean run (toward -1.5, jerk-limited)" if drop > 0.05
           else "unchanged (same commands as the clean run)" if drop == 0.0 else f"nearly unchanged ({drop:.3f})")
    return Row(fault, bit, detect, recover, beh)


TABLE: list[Row] = []


def test_fault_table() -> None:
    cases = [
        ("HOST_MOTION lost 200 ms", F_HOST, _between(FAULT_AT, FAULT_AT + 10, _drop("HOST_MOTION")), 10),
        ("HOST_LANE lost 200 ms", F_LANE, _between(FAULT_AT, FAULT_AT + 10, _drop("HOST_LANE")), 10),
        ("object list lost 100 ms (32 objects)", F_OBJECTS, _between(FAULT_AT, FAULT_AT + 5, _drop("OBJ_")), 5),
        ("object list lost 400 ms (32 objects)", F_OBJECTS, _between(FAULT_AT, FAULT_AT + 20, _drop("OBJ_")), 20),
        ("HOST_MOTION counter frozen 500 ms", F_HOST, _between(FAULT_AT, FAULT_AT + 25, _freeze("HOST_MOTION")), 25),
        ("every input frame twice 500 ms", F_HOST, _between(FAULT_AT, FAULT_AT + 25, _duplicate), 25),
        ("one bad-CRC OBJ_HEADER", F_OBJECTS, _between(FAULT_AT, FAULT_AT + 1, _corrupt("OBJ_HEADER")), 1),
        ("one bad-CRC object slot frame", F_OBJECTS, _between(FAULT_AT, FAULT_AT + 1, _corrupt("OBJ_A_05")), 1),
        ("3 bad-CRC HOST_MOTION", F_HOST, _between(FAULT_AT, FAULT_AT + 3, _corrupt("HOST_MOTION")), 3),
    ]
    for name, bit, mut, dur in cases:
        TABLE.append(_measure(name, bit, mut, dur))
    by = {r.fault: r for r in TABLE}
    # Timeouts: 5 cycles of 20 ms for host messages, detected at the 6th missing tick at most.
    assert by["HOST_MOTION lost 200 ms"].detect is not None and by["HOST_MOTION lost 200 ms"].detect <= 6
    assert by["HOST_LANE lost 200 ms"].detect is not None and by["HOST_LANE lost 200 ms"].detect <= 6
    # The object list: one lost cycle is tolerated (3-cycle timeout), four are not.
    assert by["object list lost 100 ms (32 objects)"].detect is None
    lost4 = by["object list lost 400 ms (32 objects)"]
    assert lost4.detect is not None and lost4.detect <= 16
    # Recovery within two cycles of the message after a clean sequence (F3): 2 ticks for
    # the host frames, 2 cycles (10 ticks) for the object list.
    for name in ("HOST_MOTION lost 200 ms", "HOST_LANE lost 200 ms", "HOST_MOTION counter frozen 500 ms",
                 "every input frame twice 500 ms"):
        r = by[name]
        assert r.detect is not None, name
        assert r.recover is not None and r.recover <= 2, (name, r.recover)
    assert lost4.recover is not None and lost4.recover <= 10
    # Single bad frames never invalidate (F2).
    for name in ("one bad-CRC OBJ_HEADER", "one bad-CRC object slot frame", "3 bad-CRC HOST_MOTION"):
        assert by[name].detect is None, name
    # Input loss decelerates (F8) where it is flagged; single bad frames leave the command alone.
    for r in TABLE:
        assert r.behaviour.startswith("slows" if r.detect is not None else "unchanged"), r
    lines = ["| fault | status bit | ticks to detect | behaviour meanwhile | ticks to recover after it ends |",
             "|---|---|---|---|---|"]
    for r in TABLE:
        lines.append(f"| {r.fault} | 0x{r.bit:02x} | {'not flagged' if r.detect is None else r.detect} | "
                     f"{r.behaviour} | {'-' if r.recover is None else r.recover} |")
    text = "\n".join(lines) + "\n"
    BUILD.mkdir(exist_ok=True)
    (BUILD / "fault_table.md").write_text(text)
    print("\n" + text)


def _closed_loop(inject: loop.Injector | None) -> loop.Run:
    sc = scenario.load(ROOT / "tools" / "scenarios" / "category_a_gap_beside.yaml")
    bus = StreamBus(config=None)
    try:
        return loop.run(replace(sc, planner={}), bus, transport="stream", inject=inject)
    finally:
        bus.shutdown()


ABORTS = {"abort_gap_closed", "abort_input", "no_safe_option", "cancel_input", "cancel_no_gap"}


def test_single_bad_object_frames_do_not_abort_or_cancel() -> None:
    """F2: during the lateral motion and during segment 1, one bad-CRC OBJ_HEADER or slot
    frame changes nothing the planner does."""
    from lcptools.evaluate import REASONS

    clean = _closed_loop(None)
    seg = [r["segment"] for r in clean.rows]
    t_motion = seg.index(2) + 10
    t_behaviour = seg.index(1) + 2
    assert seg[t_motion] == 2 and seg[t_behaviour] == 1
    for k0 in (t_behaviour, t_motion):
        for name in ("OBJ_HEADER", "OBJ_A_00", "OBJ_B_01"):
            k_obj = k0 - k0 % 5 + 5  # the next tick that carries the object list
            run = _closed_loop(_between(k_obj, k_obj + 1, _corrupt(name)))
            reasons = {REASONS.get(r["reason"], "?") for r in run.rows}
            assert not reasons & ABORTS, (name, k_obj, reasons & ABORTS)
            assert [r["segment"] for r in run.rows] == seg, (name, k_obj)


def _reencode(name: str, change: dict, k_from: int, k_to: int) -> Mutator:
    """Change signals of `name` on ticks [k_from, k_to), keeping its counter, valid CRC."""
    from lcptools.dbc import data_id, database, protect
    msg = database().get_message_by_name(name)

    def f(k: int, fr: Frames, src: FrameSource) -> Frames:
        if not k_from <= k < k_to:
            return fr
        out = []
        for i, d in fr:
            if i == msg.frame_id:
                sig = msg.decode(d, decode_choices=False) | change
                # strict=False: a faulty sender may put values outside the DBC range
                d = protect(data_id(msg) or 0, d[1] & 0x0F, bytes(msg.encode(sig, strict=False)).ljust(8, b"\0"))
            out.append((i, d))
        return out
    return f


def test_object_list_consistency_faults() -> None:
    """rx.c's object-list faults, each through lcp-ecu: a slot whose A and B ids differ for
    one cycle keeps its last object (no fault); for three cycles (beyond the hold) the list
    is inconsistent; a header announcing more slots than the bus has is a fault; a slot
    with bad frames three cycles running is a fault, one cycle is not."""
    n = 8
    one = _run(_reencode("OBJ_B_03", {"Id": 99}, FAULT_AT, FAULT_AT + 1), n)
    assert all(not int(r["Faults"]) & (F_OBJLIST | F_OBJECTS) for r in one[FAULT_AT:])
    three = _run(_reencode("OBJ_B_03", {"Id": 99}, FAULT_AT, FAULT_AT + 15), n)
    flagged = [k for k in range(FAULT_AT, N_TICKS) if int(three[k]["Faults"]) & F_OBJLIST]
    assert flagged and flagged[0] <= FAULT_AT + 15 and flagged[-1] < FAULT_AT + 25  # and it recovers
    over = _run(_reencode("OBJ_HEADER", {"Count": 40}, FAULT_AT, FAULT_AT + 1), n)
    assert any(int(r["Faults"]) & F_OBJLIST for r in over[FAULT_AT:FAULT_AT + 5])
    bad3 = _run(_between(FAULT_AT, FAULT_AT + 15, _corrupt("OBJ_A_02")), n)
    assert any(int(r["Faults"]) & F_OBJLIST for r in bad3[FAULT_AT:FAULT_AT + 20])
    bad1 = _run(_between(FAULT_AT, FAULT_AT + 5, _corrupt("OBJ_A_02")), n)
    assert not any(int(r["Faults"]) & (F_OBJLIST | F_OBJECTS) for r in bad1[FAULT_AT:])
