# SPDX-License-Identifier: Apache-2.0
"""Closed loop: the world sends its frames, the ECU answers, the world moves.

One tick: HOST_MOTION/HOST_LANE (+ LC_REQUEST and the object list every 5th tick, as
their DBC cycle times say), each with E2E counter and CRC, then SIM_SYNC; then wait for
the ECU's frames of that tick (LCP_STATUS2 carries the tick; on slow ticks the last
frame is the last LCP_PATTERN group); decode them with the DBC, apply the command, step.
The same code runs over SocketCAN on vcan0 and over StreamBus (lcp-ecu on pipes).
"""

from __future__ import annotations

import time
from functools import lru_cache
from dataclasses import dataclass, field
from typing import Any, Callable

import can

from lcptools.dbc import check, data_id, database, decode_signals, every_ticks, pattern_layout
from lcptools.fastcodec import checked_unpacker
from lcptools.frames import FrameSource
from lcptools.scenario import Scenario
from lcptools.secoc import Signer
from lcptools.world import World

#: Slow output frames (diag, preview, scores, pattern) come every this many ticks (DBC).
SLOW_EVERY = every_ticks("LCP_PATTERN")
PATTERN_ROWS, PATTERN_GROUPS, PATTERN_PER_FRAME = pattern_layout()


class LoopError(RuntimeError):
    pass


@dataclass
class Run:
    scenario: Scenario
    rows: list[dict[str, Any]] = field(default_factory=list)
    wall_s: float = 0.0
    transport: str = ""
    stats: dict[str, int] = field(default_factory=dict)
    frames: list[Any] = field(default_factory=list)  # record.Frame, when the bus was recorded


#: Without an answer for this long, the tick's frames are sent again, byte for byte: a
#: frame lost on the bus is delivered, and lcp-ecu answers a repeated SIM_SYNC with the
#: same frames without ticking again (lockstep recovery).
RESEND_AFTER_S = 2.0


def _await(recv: Callable[[float], Any], take: Callable[[Any], bool], got: dict[str, Any], tick: int,
           timeout_s: float, resend: Callable[[], None] | None, stats: dict[str, int] | None) -> dict[str, Any]:
    """The tick's answer from recv (a frame or None after its timeout) until take() says it
    is complete: frames are sent again after RESEND_AFTER_S of quiet, and no answer within
    timeout_s is a LoopError. Shared by wait_outputs and wait_frames."""
    deadline = time.monotonic() + timeout_s
    quiet_since = time.monotonic()
    while True:
        left = deadline - time.monotonic()
        if left <= 0:
            raise LoopError(f"tick {tick}: no answer from lcp-ecu within {timeout_s:.0f} s "
                            f"(got {sorted(k for k in got if k not in ('preview', 'pattern'))})")
        item = recv(min(left, 0.5))
        if item is None:
            if resend is not None and time.monotonic() - quiet_since >= RESEND_AFTER_S:
                resend()
                quiet_since = time.monotonic()
                if stats is not None:
                    stats["resends"] = stats.get("resends", 0) + 1
            continue
        quiet_since = time.monotonic()
        if take(item):
            return got


def wait_outputs(bus: can.BusABC, tick: int, timeout_s: float, resend: Callable[[], None] | None = None,
                  stats: dict[str, int] | None = None) -> dict[str, Any]:
    got: dict[str, Any] = {"preview": {}, "pattern": {}}
    slow = tick % SLOW_EVERY == 0

    def take(m: can.Message) -> bool:
        lay = _rx_layout(m.arbitration_id)
        if lay is None:
            return False  # not in the DBC, our own frames looped back, or another sender
        msg, did = lay
        payload = bytes(m.data)
        if did is not None and not check(did, payload):
            raise LoopError(f"tick {tick}: bad CRC from lcp-ecu on {msg.name}")
        sig = decode_signals(msg, payload)
        if msg.name == "LCP_PREVIEW":
            got["preview"][int(sig["Point"])] = sig
        elif msg.name == "LCP_PATTERN":
            got["pattern"][int(sig["Group"])] = sig
        else:
            got[msg.name] = sig
        if msg.name == "LCP_STATUS2" and sig["Tick"] != tick:
            raise LoopError(f"tick {tick}: lcp-ecu answered for tick {sig['Tick']}")
        done_fast = all(k in got for k in ("LCP_COMMAND", "LCP_STATUS", "LCP_STATUS2"))
        return done_fast and (not slow or PATTERN_GROUPS - 1 in got["pattern"])

    return _await(lambda t: bus.recv(timeout=t), take, got, tick, timeout_s, resend, stats)


def wait_frames(bus: Any, tick: int, timeout_s: float, resend: Callable[[], None] | None = None,
                stats: dict[str, int] | None = None, only: frozenset[str] | None = None) -> dict[str, Any]:
    """wait_outputs for a bus with recv_frame (StreamBus, RecordingBus): the same answer,
    the same checks and recovery, with frames as (id, payload) and decoded with the
    precomputed layouts (lcptools.fastcodec, cantools' values to the last bit). With
    `only` (message names), the answer holds those messages, the ones that end it
    (LCP_COMMAND, LCP_STATUS, LCP_STATUS2, LCP_PATTERN) and the E2E-protected ones
    (checked as always); the other frames are passed over, not decoded."""
    got: dict[str, Any] = {"preview": {}, "pattern": {}}
    return _wait_frames(bus, tick, timeout_s, resend, stats, got, _take if only is None else _taker(only))


def decode_answers(bus: Any, only: frozenset[str]) -> None:
    """Let an in-process ECU (lcptools.inproc.InprocBus) decode its answers itself, for
    answer_of: the messages of `only` and the ones that end an answer are decoded there,
    every E2E-protected message of lcp-ecu is CRC-checked there."""
    from lcptools.fastcodec import layout

    read = sorted(set(only) | _ENDS)
    msgs = [m for m in database().messages if m.senders == ["LCP_ECU"]]
    bus.answer_layouts([layout(n) for n in read],
                       check_only=[layout(m.name) for m in msgs if m.name not in read and data_id(m) is not None])


def answer_of(bus: Any, tick: int) -> dict[str, Any]:
    """wait_frames(only=...) for a bus set up by decode_answers: the whole answer is there
    when the tick's frames went in (nothing to wait for), read decoded, with the same
    checks: a frame that fails its CRC, a STATUS2 of another tick, a message missing."""
    got: dict[str, Any] = {"preview": {}, "pattern": {}}
    dec, bad = bus.answer()
    if bad:
        raise LoopError(f"tick {tick}: bad CRC from lcp-ecu on {bad[0]}")
    got.update(dec)
    pat = got.pop("LCP_PATTERN", None)
    if pat is not None:
        got["pattern"][int(pat["Group"])] = pat  # the last group sent (they go out in order)
    if "LCP_STATUS2" in got and got["LCP_STATUS2"]["Tick"] != tick:
        raise LoopError(f"tick {tick}: lcp-ecu answered for tick {got['LCP_STATUS2']['Tick']}")
    slow = tick % SLOW_EVERY == 0
    if not all(k in got for k in ("LCP_COMMAND", "LCP_STATUS", "LCP_STATUS2")) \
            or (slow and PATTERN_GROUPS - 1 not in got["pattern"]):
        raise LoopError(f"tick {tick}: no answer from lcp-ecu "
                        f"(got {sorted(k for k in got if k not in ('preview', 'pattern'))})")
    return got


#: The messages _take needs to tell that a tick's answer is complete.
_ENDS = frozenset({"LCP_COMMAND", "LCP_STATUS", "LCP_STATUS2", "LCP_PATTERN"})


@lru_cache(maxsize=None)
def _taker(only: frozenset[str]) -> Callable[[dict[str, Any], int, int, bytes, bool], bool]:
    """_take for wait_frames(only=...): lcp-ecu's unprotected 8-byte frames outside `only`
    and _ENDS (the messages that end an answer) are passed over, not decoded."""
    skip: set[int] = set()
    for m in database().messages:
        lay = _rx_fast(m.frame_id)
        if lay is not None and m.name not in only and m.name not in _ENDS and lay[1] is None and lay[2] is not None:
            skip.add(m.frame_id)

    def take_only(got: dict[str, Any], tick: int, fid: int, payload: bytes, slow: bool) -> bool:
        if fid in skip and len(payload) == 8:
            return False  # the answer is complete only on a frame of _ENDS
        return _take(got, tick, fid, payload, slow)

    return take_only


def _wait_frames(bus: Any, tick: int, timeout_s: float, resend: Callable[[], None] | None,
                 stats: dict[str, int] | None, got: dict[str, Any],
                 _take: Callable[[dict[str, Any], int, int, bytes, bool], bool]) -> dict[str, Any]:
    slow = tick % SLOW_EVERY == 0
    recv = bus.recv_frame
    if getattr(bus, "answers_at_once", False):
        # The frames the bus has now, without a clock read per frame (InprocBus: the
        # whole answer is there once the tick's frames went in); what is left after a
        # complete answer stays for the next call, as on a stream.
        fr = recv(0)
        while fr is not None:
            if _take(got, tick, fr[0], fr[1], slow):
                return got
            fr = recv(0)
    return _await(recv, lambda fr: _take(got, tick, fr[0], fr[1], slow), got, tick, timeout_s, resend, stats)


def _take(got: dict[str, Any], tick: int, fid: int, payload: bytes, slow: bool) -> bool:
    """One received frame into got (wait_outputs' checks); True when the tick's answer is complete."""
    lay = _RX_FAST.get(fid) or _rx_fast(fid)
    if lay is None:
        return False  # not in the DBC, our own frames looped back, or another sender
    name, did, unpack = lay
    if unpack is not None and len(payload) == 8:
        sig = unpack(payload)  # None: bad CRC (checked inside)
    elif did is None or check(did, payload):
        sig = decode_signals(database().get_message_by_frame_id(fid), payload)
    else:
        sig = None
    if sig is None:
        raise LoopError(f"tick {tick}: bad CRC from lcp-ecu on {name}")
    if name == "LCP_PREVIEW":
        got["preview"][int(sig["Point"])] = sig
    elif name == "LCP_PATTERN":
        got["pattern"][int(sig["Group"])] = sig
    else:
        got[name] = sig
    if name == "LCP_STATUS2" and sig["Tick"] != tick:
        raise LoopError(f"tick {tick}: lcp-ecu answered for tick {sig['Tick']}")
    return "LCP_STATUS2" in got and "LCP_STATUS" in got and "LCP_COMMAND" in got \
        and (not slow or PATTERN_GROUPS - 1 in got["pattern"])


#: _rx_fast's answers for lcp-ecu's frames, looked up without a call per frame.
_RX_FAST: dict[int, tuple[str, int | None, Callable[[bytes], dict[str, Any] | None] | None]] = {}


@lru_cache(maxsize=None)
def _rx_fast(frame_id: int) -> tuple[str, int | None, Callable[[bytes], dict[str, Any] | None] | None] | None:
    lay = _rx_layout(frame_id)
    if lay is None:
        return None
    msg, did = lay
    _RX_FAST[frame_id] = (msg.name, did, checked_unpacker(frame_id) if msg.length == 8 else None)
    return _RX_FAST[frame_id]


@lru_cache(maxsize=None)
def _rx_layout(frame_id: int) -> tuple[Any, int | None] | None:
    """(message, E2E data id) of a frame lcp-ecu sends; None for any other frame."""
    try:
        msg = database().get_message_by_frame_id(frame_id)
    except KeyError:
        return None
    if msg.senders != ["LCP_ECU"]:
        return None
    return msg, data_id(msg)


#: A fault injector: (tick, the tick's frames, the encoder) -> the frames to send.
Injector = Callable[[int, list[tuple[int, bytes]], FrameSource], list[tuple[int, bytes]]]


def run(sc: Scenario, bus: can.BusABC, *, transport: str = "", realtime: bool = False,
        timeout_s: float = 10.0, progress=None, inject: Injector | None = None,
        signer: Signer | None = None) -> Run:
    """One scenario in closed loop. With a signer, every input cycle is authenticated
    (docs/secoc.md; lcp-ecu needs the same key in its secoc.key_file), and the ECU's last
    LCP_SECOC_DIAG counters land in the run's stats."""
    world = World(sc)
    src = FrameSource(signer=signer)
    result = Run(scenario=sc, transport=transport)
    n_ticks = int(round(sc.duration_s / world.dt))
    t0 = time.monotonic()
    last_pattern: list[float] = [0.0] * PATTERN_ROWS
    last_scores = {}
    segment = 0
    secoc_diag: dict[str, Any] = {}
    for k in range(n_ticks):
        world.update_request(segment)
        frames = src.tick_frames(k, world.host_frame(), world.request_frame(), world.objects())
        if inject is not None:
            frames = inject(k, frames, src)

        def send_tick(frames: list[tuple[int, bytes]] = frames, k: int = k) -> None:
            for fid, data in frames:
                bus.send(can.Message(arbitration_id=fid, data=data, is_extended_id=False,
                                     timestamp=k * world.dt, channel=transport or None))

        send_tick()
        out = wait_outputs(bus, k, timeout_s, resend=send_tick, stats=result.stats)
        cmd, st, st2 = out["LCP_COMMAND"], out["LCP_STATUS"], out["LCP_STATUS2"]
        if "LCP_SECOC_DIAG" in out:
            secoc_diag = out["LCP_SECOC_DIAG"]
        segment = int(st["Segment"])
        if out["pattern"]:
            last_pattern = [out["pattern"][g][f"Row{i}"] for g in range(PATTERN_GROUPS)
                            for i in range(PATTERN_PER_FRAME)][:PATTERN_ROWS]
        if "LCP_SCORES" in out:
            last_scores = out["LCP_SCORES"]
        h = world.host
        result.rows.append({
            "t": world.t, "tick": k, "host_s": h.s, "host_d": h.d, "host_v": h.v, "host_a": h.a,
            "host_psi": h.psi, "host_kappa": h.kappa, "host_steer": h.steer, "lane": world.lane_of(h.d),
            "request": world.request_dir,
            "cmd_accel": cmd["TargetAccel"], "cmd_curvature": cmd["TargetCurvature"], "cmd_steer": cmd["TargetSteer"],
            "active": cmd["Active"], "behaviour": int(st["Behaviour"]), "segment": segment, "side": int(st["Side"]),
            "grid8": int(st["Grid8"]), "state5": int(st["State5"]), "category": int(st["Category"]),
            "gap": int(st["Gap"]), "reason": int(st["Reason"]), "faults": int(st["Faults"]),
            "limiting_rule": int(st["LimitingRule"]), "check_rule": int(st["CheckRule"]),
            "input_error": int(st["InputError"]),
            "t_lateral": st2["TLateral"], "t_behaviour": st2["TBehaviour"], "follower_brake": st2["FollowerBrake"],
            "scores": [last_scores.get(n, 0.0) for n in ("ScoreLC", "ScoreWait", "ScoreAcc", "ScoreDec")],
            "pattern": list(last_pattern),
            "neighbours": [(n.id, n.s, n.d, n.v, n.a) for n in world.nbs],
            "collisions": sorted(world.collisions),
        })
        world.step(cmd["TargetAccel"], cmd["TargetSteer"])
        if world.stopped:
            break  # the scenario's stop trigger
        if realtime:
            sleep = t0 + (k + 1) * world.dt - time.monotonic()
            if sleep > 0:
                time.sleep(sleep)
        if progress is not None:
            progress(k + 1, n_ticks)
    result.wall_s = time.monotonic() - t0
    for key, n in secoc_diag.items():
        if n:
            result.stats[f"secoc {key}"] = int(n)
    for key, n in src.enc.saturated.items():
        result.stats[f"saturated {key}"] = n
    if src.objects_cut:
        result.stats["object lists over the slots"] = src.overflows
        result.stats["objects cut"] = src.objects_cut
    return result
