# SPDX-License-Identifier: Apache-2.0
"""The tools cannot send a wrong frame without a word: strict encoding against the DBC,
compared with an independent encoder (cantools with explicit values, the E2E bytes
written by hand)."""

from __future__ import annotations

import math

import pytest

from lcptools.dbc import Encoder, EncodeError, check, data_id, database, is_e2e
from lcptools.frames import FrameSource, Host, Obj, Request

LANE = {"LatOffset": 0.1, "HeadingErr": 0.01, "Curvature": 0.0, "LaneWidth": 3.5, "LaneIndex": 1, "LaneCount": 3}


def test_unknown_signal_is_an_error_naming_it() -> None:
    with pytest.raises(EncodeError, match="HOST_LANE: no signal HeadingError"):
        Encoder().encode("HOST_LANE", LANE | {"HeadingError": 0.1})


def test_missing_signal_is_an_error_naming_it() -> None:
    with pytest.raises(EncodeError, match="OBJ_B_00: signal Length not given"):
        Encoder().encode("OBJ_B_00", {"Id": 1, "RelVd": 0.0, "Accel": 0.0, "Width": 1.8, "Heading": 0.0})


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_non_finite_is_an_error_naming_the_signal(bad: float) -> None:
    with pytest.raises(EncodeError, match="HOST_MOTION.Speed"):
        Encoder().encode("HOST_MOTION", {"Speed": bad, "Accel": 0.0, "YawRate": 0.0, "SteerAngle": 0.0})


def test_saturation_is_counted_per_signal() -> None:
    enc = Encoder()
    fid, payload = enc.encode("HOST_MOTION", {"Speed": 99.0, "Accel": -20.0, "YawRate": 0.0, "SteerAngle": 0.0})
    sig = database().get_message_by_name("HOST_MOTION").decode(payload)
    assert sig["Speed"] == 70.0 and sig["Accel"] == -15.0
    assert enc.saturated == {"HOST_MOTION.Speed": 1, "HOST_MOTION.Accel": 1}


def test_every_e2e_message_is_protected_and_matches_an_independent_encoding() -> None:
    db = database()
    for m in db.messages:
        assert is_e2e(m) == (data_id(m) is not None), m.name
    # A data id of 0 would still protect the message (the old 'truthy' read did not).
    hm = db.get_message_by_name("HOST_MOTION")
    vals = {"Speed": 25.0, "Accel": 0.5, "YawRate": 0.01, "SteerAngle": -0.02}
    fid, payload = Encoder().encode("HOST_MOTION", vals)
    ref = bytearray(hm.encode({"Crc": 0, "Counter": 0} | vals, strict=True))
    ref[1] = (ref[1] & 0xF0) | 0  # first counter value
    assert payload[1:] == bytes(ref[1:])
    assert check(data_id(hm) or 0, payload)


def test_object_overflow_is_reported() -> None:
    src = FrameSource()
    objs = [Obj(id=i + 1, rel_s=float(i), rel_d=0.0) for i in range(40)]
    frames = src.tick_frames(0, Host(), Request(), objs)
    assert sum(1 for fid, _ in frames if 0x200 <= fid < 0x240) == 64  # 32 slots x A/B
    assert src.overflows == 1 and src.objects_cut == 8


def test_a_flood_of_warnings_never_blocks_lcp_ecu() -> None:
    """Child stderr is drained as it comes: 20,000 malformed lines (~1.5 MB of warnings,
    far over a pipe buffer) and then a valid tick, read back over stdout."""
    import subprocess
    import threading

    from lcptools.paths import ecu_binary
    from lcptools.proc import StderrDrain

    src = FrameSource()
    good = "".join(f"(0.000000) lcp0 {fid:03X}#{d.hex().upper()}\n" for fid, d in src.tick_frames(0, Host(), Request(), []))
    p = subprocess.Popen([str(ecu_binary()), "--stream", "-", "--out", "-"], stdin=subprocess.PIPE,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert p.stdin is not None and p.stdout is not None
    drain = StderrDrain(p.stderr, head=5, tail=5)

    def feed() -> None:
        assert p.stdin is not None
        p.stdin.write("(0.0) junk\n" * 20000 + good)
        p.stdin.close()

    t = threading.Thread(target=feed)
    t.start()
    out = p.stdout.read()
    assert p.wait(timeout=60) == 0
    t.join()
    drain.join()
    assert " 182#" in out  # the tick after the flood was answered
    assert drain.lines >= 20000 and "lines not kept" in drain.text()


def test_packed_frames_equal_cantools_encoding() -> None:
    """The Encoder packs integer-coded little-endian signals itself (speed); every message
    of the DBC, with random in-range values (and values on the range limits), gives the
    bytes cantools' own encoder gives for the same values (E2E bytes applied to both)."""
    import random

    from lcptools.dbc import protect

    rng = random.Random(5)
    db = database()
    for msg in db.messages:
        e2e = is_e2e(msg)
        sigs = [s for s in msg.signals if not (e2e and s.name in ("Crc", "Counter"))]
        for trial in range(60):
            vals = {}
            for s in sigs:
                lo, hi = float(s.minimum), float(s.maximum)
                v = lo if trial == 0 else hi if trial == 1 else rng.uniform(lo, hi)
                if s.scale == 1 and s.offset == 0:
                    v = float(round(v))
                vals[s.name] = v
            enc = Encoder()
            _, got = enc.encode(msg.name, vals)
            ref_sig = dict(vals, **({"Crc": 0, "Counter": 0} if e2e else {}))
            ref = bytes(msg.encode(ref_sig, strict=False, scaling=True, padding=False)).ljust(8, b"\x00")
            if e2e:
                ref = protect(data_id(msg), 0, ref)
            assert got == ref, (msg.name, vals, got.hex(), ref.hex())


def test_unpacked_frames_equal_cantools_decoding() -> None:
    """decode_signals' own unpacking against cantools' decoder on random payloads of every
    message (any bit pattern: raw values beyond the DBC range included)."""
    import random

    from lcptools.dbc import decode_signals

    rng = random.Random(9)
    for msg in database().messages:
        for _ in range(200):
            payload = bytes(rng.getrandbits(8) for _ in range(msg.length))
            got = decode_signals(msg, payload)
            ref = msg.decode(payload, decode_choices=False, scaling=True)
            assert got == ref, (msg.name, payload.hex())
            assert [type(v) for v in got.values()] == [type(v) for v in ref.values()]
