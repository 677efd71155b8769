# SPDX-License-Identifier: Apache-2.0
"""The co-simulation's three lockstep paths to lcp-ecu give the same episode: lcp-ecu as
a process on pipes with candump -l lines (the reference: python-can's writer and reader,
cantools' decoding), the same process with binary records (`--format binary`), and its
core in-process (liblcp_ecu_inproc.so). Every tick's row, every collision and the
metrics are compared for equality, not closeness; and lcp-ecu answers the same frames
in binary as in candump on a recorded input stream."""

from __future__ import annotations

import struct
import subprocess
from pathlib import Path
from typing import Any

import can
import pytest

from lcptools import inproc
from lcptools.paths import ROOT, ecu_binary
from lcptools.streambus import BIN_HEADER, BIN_RECORD, StreamBus
from lcptools.sumo import bridge, metrics, worldfile
from lcptools.sumo.episode import NET_CACHE

HIGHWAY = ROOT / "tools" / "sumo" / "highway.yaml"
FAULTS = ROOT / "tools" / "sumo" / "highway_faults.yaml"
#: Short, dense, and through the lane change (request at 5 s, lateral motion ~5.5..10 s).
OVER = {"traffic.flow_vph_per_lane": 2000, "duration_s": 11}
TIMING = ("wall_s", "cpu_s", "x_real_time", "sumo_share", "ecu_share")


def _factory(kind: str):
    def make(cfg: Path | None) -> Any:
        if kind == "inproc":
            return inproc.InprocBus(config=cfg)
        return StreamBus(ecu=ecu_binary(), config=cfg, binary=kind == "binary")
    return make


def _run(kind: str, seed: int, path: Path = HIGHWAY, key: str | None = None) -> tuple[bridge.Episode, dict[str, Any]]:
    world = worldfile.load(path, OVER)
    ep = bridge.run_episode(world, seed, driver="lcp", cache=NET_CACHE, bus_factory=_factory(kind), secoc_key=key)
    m = metrics.episode_metrics(ep)
    for k in TIMING:
        m.pop(k, None)
    return ep, m


def test_inproc_library_is_built() -> None:
    assert inproc.library().exists(), "liblcp_ecu_inproc.so is built beside lcp-ecu (firmware_sim/CMakeLists.txt)"


@pytest.mark.parametrize("seed, world, secoc", [(1, HIGHWAY, False), (2, HIGHWAY, False), (3, FAULTS, False),
                                               (4, HIGHWAY, True)])
def test_episode_identical_on_candump_binary_and_inproc(tmp_path: Path, seed: int, world: Path, secoc: bool) -> None:
    key = None
    if secoc:  # authenticated inputs: the key in lcp-ecu's config, SecOC frames on the bus
        kf = tmp_path / "secoc.key"
        kf.write_text("00112233445566778899aabbccddeeff\n")
        kf.chmod(0o600)
        key = str(kf)
    ref_ep, ref_m = _run("candump", seed, world, key)
    assert ref_m["lc_completed"] or ref_ep.rows[-1]["segment"] > 0, "the episode reaches the lane change"
    if world == FAULTS:
        assert any(k.startswith("faults") or "lost" in k or "ghost" in k for k in ref_ep.stats), ref_ep.stats
    for kind in ("binary", "inproc"):
        ep, m = _run(kind, seed, world, key)
        assert ep.stats == ref_ep.stats
        assert len(ep.rows) == len(ref_ep.rows)
        for a, b in zip(ref_ep.rows, ep.rows):
            assert a == b or _nan_equal(a, b), (kind, a["tick"])
        assert ep.collisions == ref_ep.collisions and ep.placement_err_m == ref_ep.placement_err_m
        assert m == ref_m or _nan_equal(m, ref_m), kind


def test_recorded_inproc_episode_keeps_its_frames() -> None:
    """An in-process episode behind a RecordingBus (lcp sumo --out: the frame log) sends
    its frames through the recorder, not packed past it: every tick's frames are kept, and
    the episode is the same as without the recorder."""
    from lcptools.record import RecordingBus

    world = worldfile.load(HIGHWAY, {**OVER, "duration_s": 2})
    rec: list[RecordingBus] = []

    def make(cfg: Path | None) -> Any:
        rec.append(RecordingBus(inproc.InprocBus(config=cfg)))
        return rec[-1]

    ep = bridge.run_episode(world, 1, driver="lcp", cache=NET_CACHE, bus_factory=make)
    plain = bridge.run_episode(world, 1, driver="lcp", cache=NET_CACHE, bus_factory=_factory("inproc"))
    syncs = [f for f in rec[0].frames if f.tx and f.frame_id == 0x100]
    assert len(syncs) == len(ep.rows) == 100
    assert sum(1 for f in rec[0].frames if not f.tx) >= 3 * len(ep.rows)
    assert all(a == b or _nan_equal(a, b) for a, b in zip(ep.rows, plain.rows)) and len(ep.rows) == len(plain.rows)


def test_inproc_packs_frame_source_frames_bit_for_bit() -> None:
    """The in-process ECU packing a tick's frames from their values (InprocBus.send_values,
    the co-simulation's path) gives FrameSource.tick_frames' bytes, E2E counter and CRC
    included: random ticks with values out of range (saturated and counted alike), on
    the half of a raw step (round half to even) and whole numbers as ints; the ECU's
    answers equal those to the same frames fed as records; a value that is not finite is
    the packers' EncodeError."""
    import math
    import random

    from lcptools.dbc import EncodeError
    from lcptools.frames import FrameSource, Host, Obj, Request

    rng = random.Random(38)

    def val(lo: float, hi: float, step: float) -> float:
        r = rng.random()
        if r < 0.1:
            return hi + rng.uniform(0, hi - lo)  # saturated
        if r < 0.2:
            return lo - rng.uniform(0, hi - lo)
        if r < 0.3:
            return (rng.randint(int(lo / step), int(hi / step) - 1) + 0.5) * step  # a half step
        return rng.uniform(lo, hi)

    ticks = []
    for k in range(120):
        h = Host(speed=val(0, 70, 0.01), accel=val(-15, 15, 0.01), yaw_rate=val(-2, 2, 0.004),
                 steer=val(-1, 1, 0.002), lat_offset=val(-4, 4, 0.002), heading=val(-0.5, 0.5, 0.00025),
                 curvature=val(-0.02, 0.02, 1e-5), lane_width=val(2.5, 5.5, 0.05),
                 lane_index=rng.choice([0, 1, 2, 2.5, 3.5, 9]), lane_count=rng.choice([1, 3, 4, 0, 12]))
        r = Request(direction=rng.randint(0, 2), has_end=rng.randint(0, 1), dist_to_end=val(0, 5000, 0.1),
                    time_to_end=val(0, 600, 0.2), mandatory=rng.randint(0, 1), lane_ends=rng.randint(0, 1))
        objs = [Obj(id=rng.randint(1, 300), rel_s=val(-250, 250, 0.04), rel_d=val(-20, 20, 0.04),
                    rel_vs=val(-70, 70, 0.04), rel_vd=val(-10, 10, 0.04), accel=val(-15, 15, 0.04),
                    length=val(0.5, 30, 0.1), width=val(0.3, 4, 0.1), heading=val(-2, 2, 0.004),
                    behaviour=rng.randint(0, 2)) for _ in range(rng.choice([0, 1, 5, 32, 40]))]
        ticks.append((h, r, objs))
    ref, want_answers = FrameSource(), []
    want_frames = [ref.tick_frames(k, h, r, o) for k, (h, r, o) in enumerate(ticks)]
    bus = inproc.InprocBus()
    try:
        for k, frames in enumerate(want_frames):
            bus.send_frames(frames, k * 0.02)
            want_answers.append(_drain(bus))
    finally:
        bus.shutdown()
    src = FrameSource()
    bus = inproc.InprocBus()
    try:
        bus.pack_layouts(src.packers())
        for k, (h, r, o) in enumerate(ticks):
            seq, vals = src.tick_values(k, h, r, o)
            bus.send_values(seq, vals)
            assert bus.last_packed_frames() == want_frames[k], k
            assert _drain(bus) == want_answers[k], k
        assert src.enc.saturated == ref.enc.saturated and sum(src.enc.saturated.values()) > 100
        assert (src.obj_cycle, src.overflows, src.objects_cut) == (ref.obj_cycle, ref.overflows, ref.objects_cut)
        seq, vals = src.tick_values(1, Host(accel=math.nan), Request(), [])
        with pytest.raises(EncodeError, match="HOST_MOTION.Accel = nan: not a finite number"):
            bus.send_values(seq, vals)
    finally:
        bus.shutdown()


def test_wait_frames_only_decodes_the_messages_asked_for() -> None:
    """wait_frames(only=...) on the in-process ECU's answers: the messages asked for equal
    the full answer's, nothing else is decoded, a slow tick still ends on its last pattern
    group, and a bad CRC is still a LoopError."""
    from lcptools import loop
    from lcptools.frames import FrameSource, Host, Request

    only = frozenset({"LCP_COMMAND", "LCP_STATUS"})
    answers = []
    src = FrameSource()
    bus = inproc.InprocBus()
    try:
        bus.pack_layouts(src.packers())
        for k in range(12):
            seq, vals = src.tick_values(k, Host(speed=20.0 + k), Request(direction=1), [])
            bus.send_values(seq, vals)
            answers.append(_drain(bus))
    finally:
        bus.shutdown()

    class Frames:  # the recorded answers as a bus that has them at once
        answers_at_once = True

        def __init__(self, frames: list[tuple[int, bytes]]) -> None:
            self.frames = list(frames)

        def recv_frame(self, timeout: float | None = None) -> tuple[int, bytes] | None:
            return self.frames.pop(0) if self.frames else None

    for k, frames in enumerate(answers):
        full = loop.wait_frames(Frames(frames), k, 1.0)
        b = Frames(frames + [(0x7FF, bytes(8))])
        part = loop.wait_frames(b, k, 1.0, only=only)
        assert b.frames == [(0x7FF, bytes(8))], k  # the answer ended where the full one does
        kept = only | {"LCP_STATUS2", "pattern"}  # LCP_STATUS2 and the pattern end an answer
        assert {n: part[n] for n in kept} == {n: full[n] for n in kept}
        assert set(part) == kept | {"preview"} and not part["preview"]
        if k % loop.SLOW_EVERY == 0:
            assert len(full["preview"]) > 0 and "LCP_DIAG" in full and loop.PATTERN_GROUPS - 1 in part["pattern"]
    status2 = database_id("LCP_STATUS2")
    bad = [(fid, bytes([d[0] ^ 1]) + d[1:]) if fid == status2 else (fid, d) for fid, d in answers[0]]
    with pytest.raises(loop.LoopError, match="bad CRC from lcp-ecu on LCP_STATUS2"):
        loop.wait_frames(Frames(bad), 0, 1.0, only=only)


def test_the_answer_decoded_in_process_equals_its_frames_decoded() -> None:
    """loop.decode_answers / answer_of (the answer decoded inside the in-process ECU, as
    the co-simulation reads it) against wait_frames(only=...) on the frames of the same
    ticks in a second run: the same messages with the same keys, values and types (ints
    as ints, floats to the last bit) on 150 ticks with traffic around the host, slow
    ticks included; a frame failing its CRC check is a LoopError naming its message."""
    import dataclasses
    import random

    from lcptools import loop
    from lcptools.fastcodec import layout
    from lcptools.frames import FrameSource, Host, Obj, Request

    only = frozenset({"LCP_COMMAND", "LCP_STATUS", "LCP_STATUS2"})
    rng = random.Random(7)
    ticks = []
    for k in range(150):
        objs = [Obj(id=i + 1, rel_s=rng.uniform(-60, 60), rel_d=rng.choice([-3.5, 0.0, 3.5]) + rng.uniform(-0.3, 0.3),
                    rel_vs=rng.uniform(-4, 4), rel_vd=rng.uniform(-0.3, 0.3), accel=rng.uniform(-1, 1),
                    length=4.5, width=1.8, heading=0.0, behaviour=rng.randint(0, 2)) for i in range(rng.randint(0, 12))]
        ticks.append((Host(speed=25.0 + 0.02 * k, lane_width=3.5, lane_index=1, lane_count=3),
                      Request(direction=1 if k > 20 else 0), objs))

    def run(decoded: bool) -> list[dict[str, Any]]:
        src, out = FrameSource(), []
        bus = inproc.InprocBus()
        try:
            bus.pack_layouts(src.packers())
            if decoded:
                loop.decode_answers(bus, only)
            for k, (h, r, o) in enumerate(ticks):
                bus.send_values(*src.tick_values(k, h, r, o if k % src.slow_every == 0 else []))
                out.append(loop.answer_of(bus, k) if decoded else loop.wait_frames(bus, k, 1.0, only=only))
        finally:
            bus.shutdown()
        return out

    frames, decoded = run(False), run(True)
    slow = 0
    for k, (a, b) in enumerate(zip(frames, decoded)):
        for n in only:
            assert repr(b[n]) == repr(a[n]), (k, n)  # repr: types and every float digit
        if k % loop.SLOW_EVERY == 0:
            slow += 1
            assert loop.PATTERN_GROUPS - 1 in b["pattern"] and loop.PATTERN_GROUPS - 1 in a["pattern"]
    assert slow >= 10 and len({a["LCP_COMMAND"]["TargetAccel"] for a in frames}) > 20

    # The check itself: a layout whose data id is not the message's fails every frame.
    src = FrameSource()
    bus = inproc.InprocBus()
    try:
        bus.pack_layouts(src.packers())
        lay = layout("LCP_STATUS2")
        assert lay.data_id is not None
        bus.answer_layouts([layout("LCP_COMMAND"), layout("LCP_STATUS"), dataclasses.replace(lay, data_id=lay.data_id ^ 1)])
        bus.send_values(*src.tick_values(0, Host(speed=20.0), Request(), []))
        with pytest.raises(loop.LoopError, match="tick 0: bad CRC from lcp-ecu on LCP_STATUS2"):
            loop.answer_of(bus, 0)
        bus.answer_layouts([layout("LCP_COMMAND"), layout("LCP_STATUS")])  # replaces the three
        bus.send_values(*src.tick_values(1, Host(speed=20.0), Request(), []))
        with pytest.raises(loop.LoopError, match=r"tick 1: no answer from lcp-ecu \(got \['LCP_COMMAND', 'LCP_STATUS'\]\)"):
            loop.answer_of(bus, 1)
    finally:
        bus.shutdown()


def database_id(name: str) -> int:
    from lcptools.dbc import database

    return int(database().get_message_by_name(name).frame_id)


def _drain(bus: inproc.InprocBus) -> list[tuple[int, bytes]]:
    out = []
    fr = bus.recv_frame(0)
    while fr is not None:
        out.append(fr)
        fr = bus.recv_frame(0)
    return out


def _nan_equal(a: Any, b: Any) -> bool:
    """Equality where nan equals nan (rows carry nan for signals not sent)."""
    if isinstance(a, float) and isinstance(b, float):
        return a == b or (a != a and b != b)
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(_nan_equal(a[k], b[k]) for k in a)
    if isinstance(a, (list, tuple)) and isinstance(b, (list, tuple)):
        return len(a) == len(b) and all(_nan_equal(x, y) for x, y in zip(a, b))
    return bool(a == b)


def _candump_lines(path: Path) -> list[can.Message]:
    return [m for m in can.CanutilsLogReader(str(path))]


def test_lcp_ecu_binary_format_answers_as_candump(tmp_path: Path) -> None:
    """A recorded input stream (the stream golden's) through lcp-ecu in both formats: the
    same output frames, id, payload and time, in the same order."""
    msgs = _candump_lines(ROOT / "test" / "golden" / "fig12b_input.log")
    assert len(msgs) > 100
    binp = tmp_path / "in.bin"
    binp.write_bytes(BIN_HEADER + b"".join(
        BIN_RECORD.pack(round(m.timestamp * 1e6), m.arbitration_id, m.dlc, int(m.is_extended_id), 0,
                        bytes(m.data).ljust(8, b"\0")) for m in msgs))
    txt_out, bin_out = tmp_path / "out.log", tmp_path / "out.bin"
    txt_in = tmp_path / "in.log"
    with txt_in.open("w") as f:
        w = can.CanutilsLogWriter(f, channel="vcan0")
        for m in msgs:
            w.on_message_received(m)
    exe = str(ecu_binary())
    r1 = subprocess.run([exe, "--stream", str(txt_in), "--out", str(txt_out)], capture_output=True, text=True)
    r2 = subprocess.run([exe, "--stream", str(binp), "--out", str(bin_out), "--format", "binary"], capture_output=True,
                        text=True)
    assert r1.returncode == 0 and r2.returncode == 0, (r1.stderr, r2.stderr)
    assert r1.stderr == r2.stderr  # the same summary line: ticks, frames in and out, faults
    want = [(round(m.timestamp * 1e6), m.arbitration_id, bytes(m.data)) for m in _candump_lines(txt_out)]
    raw = bin_out.read_bytes()
    assert raw[:len(BIN_HEADER)] == BIN_HEADER
    got = [(t, fid, data[:dlc]) for t, fid, dlc, _fl, _r, data in BIN_RECORD.iter_unpack(raw[len(BIN_HEADER):])]
    assert len(want) > 100 and got == want


def test_lcp_ecu_binary_rejects_a_bad_stream(tmp_path: Path) -> None:
    exe = str(ecu_binary())
    bad = tmp_path / "bad.bin"
    bad.write_bytes(b"(0.000000) vcan0 100#00\n")
    r = subprocess.run([exe, "--stream", str(bad), "--out", "-", "--format", "binary"], capture_output=True, text=True)
    assert r.returncode == 3 and "not a binary stream of version 1" in r.stderr.splitlines()[0]
    # A record with dlc 9 is skipped and counted; a partial record at the end is reported.
    rec = bytearray(BIN_RECORD.pack(0, 0x100, 8, 0, 0, bytes(8)))
    rec[12] = 9
    bad.write_bytes(BIN_HEADER + bytes(rec) + b"\x01\x02")
    r = subprocess.run([exe, "--stream", str(bad), "--out", "-", "--format", "binary"], capture_output=True)
    err = r.stderr.decode()
    assert r.returncode == 0, err
    assert "record 1: malformed" in err and "record 2: 2 of 24 bytes" in err and "rx errors 2" in err
    r = subprocess.run([exe, "--iface", "vcan0", "--format", "binary"], capture_output=True, text=True)
    assert r.returncode == 64 and "--format is for --stream only" in r.stderr
    assert struct.calcsize("<QIBBH8s") == 24
