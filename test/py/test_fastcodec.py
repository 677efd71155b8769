# SPDX-License-Identifier: Apache-2.0
"""The precomputed layouts (lcptools.fastcodec) against cantools, every message of the
DBC, bit for bit: packed bytes equal cantools' encoding of the same values (with the E2E
bytes from crccheck, an independent CRC), decoded values equal cantools' decoding of the
same payload (float ==, not approximately), saturation and errors as lcptools.dbc.Encoder."""

from __future__ import annotations

import math
import random

import pytest

from lcptools.dbc import E2E_SIGNALS, EncodeError, Encoder, database, frame_crc_reference
from lcptools.fastcodec import Packer, layout, unpacker
from lcptools.frames import FrameSource, Host, Obj, Request

ROUNDS = 300


def _random_value(rng: random.Random, sig, out_of_range: bool) -> float | int:
    lo = sig.minimum if sig.minimum is not None else -(2 ** (sig.length - 1)) * sig.scale
    hi = sig.maximum if sig.maximum is not None else (2 ** sig.length - 1) * sig.scale
    if out_of_range and rng.random() < 0.3:
        return (hi + abs(hi - lo) * rng.random() + 1) if rng.random() < 0.5 else (lo - abs(hi - lo) * rng.random() - 1)
    if sig.conversion.scale == 1 and sig.conversion.offset == 0 and rng.random() < 0.5:
        return rng.randint(int(math.ceil(lo)), int(math.floor(hi)))
    return lo + (hi - lo) * rng.random()


def _messages():
    return [m for m in database().messages]


@pytest.mark.parametrize("name", [m.name for m in _messages()])
def test_pack_equals_cantools_and_the_encoder_bit_for_bit(name: str) -> None:
    msg = database().get_message_by_name(name)
    lay = layout(name)
    names = [s.name for s in lay.payload_signals]
    rng = random.Random(name)
    fast_enc, ref_enc = Encoder(), Encoder()
    pack = Packer(fast_enc, name, names)
    for k in range(ROUNDS):
        vals = {n: _random_value(rng, msg.get_signal_by_name(n), out_of_range=True) for n in names}
        if msg.is_multiplexed():
            # cantools encodes the multiplexed signals of the multiplexor's value only: every
            # one is present in each (fastcodec.layout requires that), so any value does.
            pass
        fid, payload = pack(*(vals[n] for n in names))
        assert fid == msg.frame_id
        # The Encoder (which saturates, then hands cantools' conversions the values).
        assert (fid, payload) == ref_enc.encode(name, vals), (name, k, vals)
        # cantools itself, on the saturated values, with the E2E bytes from crccheck.
        sat = {n: min(max(v, msg.get_signal_by_name(n).minimum), msg.get_signal_by_name(n).maximum)
               for n, v in vals.items()}
        e2e = lay.data_id is not None
        ref = bytearray(msg.encode(({s: 0 for s in E2E_SIGNALS} if e2e else {}) | sat, strict=False, scaling=True,
                                   padding=False)).ljust(8, b"\x00")
        if e2e:
            ref[1] = (ref[1] & 0xF0) | (k & 0x0F)
            ref[0] = frame_crc_reference(lay.data_id or 0, bytes(ref))
        assert payload == bytes(ref), (name, k, vals)
    assert fast_enc.saturated == ref_enc.saturated and fast_enc.saturated


@pytest.mark.parametrize("name", [m.name for m in _messages()])
def test_unpack_equals_cantools_decoding(name: str) -> None:
    msg = database().get_message_by_name(name)
    unpack = unpacker(msg.frame_id)
    assert unpack is not None
    rng = random.Random("rx" + name)
    for _ in range(ROUNDS):
        payload = bytes(rng.getrandbits(8) for _ in range(msg.length))
        mine = unpack(payload)
        ref = msg.decode(payload, decode_choices=False, scaling=True, allow_truncated=False)
        assert set(mine) >= set(ref), name
        for k, v in ref.items():
            assert mine[k] == v and type(mine[k]) is type(v), (name, k, mine[k], v)


def test_errors_and_saturation_as_the_encoder() -> None:
    enc = Encoder()
    with pytest.raises(EncodeError, match="HOST_LANE: no signal HeadingError"):
        Packer(enc, "HOST_LANE", ["HeadingError"])
    with pytest.raises(EncodeError, match="OBJ_B_00: signal Length not given"):
        Packer(enc, "OBJ_B_00", ["Id", "RelVd", "Accel", "Width", "Heading"])
    p = Packer(enc, "HOST_MOTION", ["Speed", "Accel", "YawRate", "SteerAngle"])
    for bad in (math.nan, math.inf, -math.inf):
        with pytest.raises(EncodeError, match="HOST_MOTION.Speed"):
            p(bad, 0.0, 0.0, 0.0)
    _, payload = p(99.0, -20.0, 0.0, 0.0)
    sig = database().get_message_by_name("HOST_MOTION").decode(payload)
    assert sig["Speed"] == 70.0 and sig["Accel"] == -15.0
    assert enc.saturated == {"HOST_MOTION.Speed": 1, "HOST_MOTION.Accel": 1}


def test_frame_source_ticks_equal_the_encoder() -> None:
    """A whole episode's worth of ticks: FrameSource (packers) and the same schedule
    encoded message by message with Encoder.encode give the same frames."""
    rng = random.Random(7)
    src, enc = FrameSource(), Encoder()
    for k in range(200):
        h = Host(speed=rng.uniform(0, 80), accel=rng.uniform(-16, 6), yaw_rate=rng.uniform(-1, 1),
                 steer=rng.uniform(-0.5, 0.5), lat_offset=rng.uniform(-2, 2), heading=rng.uniform(-0.3, 0.3),
                 curvature=rng.uniform(-0.01, 0.01), lane_width=3.5, lane_index=rng.randint(0, 3), lane_count=4)
        r = Request(direction=rng.randint(0, 2), has_end=1, dist_to_end=rng.uniform(0, 6000), mandatory=1)
        objs = [Obj(id=rng.randint(1, 255), rel_s=rng.uniform(-220, 220), rel_d=rng.uniform(-12, 12),
                    rel_vs=rng.uniform(-20, 20), rel_vd=rng.uniform(-2, 2), accel=rng.uniform(-8, 4),
                    heading=rng.uniform(-0.2, 0.2), behaviour=rng.randint(0, 2)) for _ in range(rng.randint(0, 32))]
        got = src.tick_frames(k, h, r, objs)
        want = [enc.encode("HOST_MOTION", {"Speed": h.speed, "Accel": h.accel, "YawRate": h.yaw_rate,
                                           "SteerAngle": h.steer}),
                enc.encode("HOST_LANE", {"LatOffset": h.lat_offset, "HeadingErr": h.heading, "Curvature": h.curvature,
                                         "LaneWidth": h.lane_width, "LaneIndex": h.lane_index,
                                         "LaneCount": h.lane_count})]
        if k % src.slow_every == 0:
            want.append(enc.encode("LC_REQUEST", {"Direction": r.direction, "HasEnd": r.has_end, "TrafficSide": 0,
                                                  "DistToEnd": r.dist_to_end, "TimeToEnd": 0.0,
                                                  "Mandatory": r.mandatory, "LaneEnds": 0}))
            want.append(enc.encode("OBJ_HEADER", {"Cycle": (k // src.slow_every) & 0xFF, "Count": len(objs)}))
            for i, o in enumerate(objs):
                want.append(enc.encode(f"OBJ_A_{i:02d}", {"Id": o.id, "RelS": o.rel_s, "RelD": o.rel_d,
                                                          "RelVs": o.rel_vs, "Behaviour": o.behaviour}))
                want.append(enc.encode(f"OBJ_B_{i:02d}", {"Id": o.id, "RelVd": o.rel_vd, "Accel": o.accel,
                                                          "Length": o.length, "Width": o.width, "Heading": o.heading}))
        want.append(enc.encode("SIM_SYNC", {"Tick": k}))
        assert got == want, k
    assert src.enc.saturated == enc.saturated


@pytest.mark.parametrize("name", ["LCP_COMMAND", "LCP_STATUS", "LCP_STATUS2", "LCP_ALIVE", "LCP_PATTERN"])
def test_checked_unpack_rejects_a_bad_crc(name: str) -> None:
    from lcptools.dbc import check
    from lcptools.fastcodec import checked_unpacker

    msg = database().get_message_by_name(name)
    unpack, checked = unpacker(msg.frame_id), checked_unpacker(msg.frame_id)
    assert unpack is not None and checked is not None
    lay = layout(name)
    rng = random.Random(name)
    seen_bad = seen_good = 0
    for _ in range(400):
        payload = bytearray(rng.getrandbits(8) for _ in range(8))
        if lay.data_id is not None and rng.random() < 0.5:
            payload[0] = frame_crc_reference(lay.data_id, bytes(payload))
        good = lay.data_id is None or check(lay.data_id, bytes(payload))
        got = checked(bytes(payload))
        assert got == (unpack(bytes(payload)) if good else None)
        seen_good += good
        seen_bad += not good
    assert seen_good and (seen_bad or lay.data_id is None)
