# SPDX-License-Identifier: Apache-2.0
"""Differential test: the generated C codec against cantools (Python), every message.

Decode: >= 10,000 random payloads per message through the C probe and through
cantools; every signal must agree within one LSB (its scale). Encode: random physical
values (in range) packed by the C probe decode in cantools to the same values within
one LSB.
"""

from __future__ import annotations

import random
import subprocess

import pytest

from lcptools.dbc import database
from lcptools.paths import BUILD

PROBE = BUILD / "dev" / "lcp-codec-probe"
N_DECODE = 10_000
N_ENCODE = 500


def _run_probe(lines: list[str]) -> list[str]:
    assert PROBE.exists(), f"{PROBE} not built (cmake --build --preset dev)"
    r = subprocess.run([str(PROBE)], input="\n".join(lines) + "\n", capture_output=True, text=True, check=True)
    return r.stdout.splitlines()


def test_decode_matches_cantools() -> None:
    db = database()
    rng = random.Random(1234)
    lines, expect = [], []
    for msg in db.messages:
        for _ in range(N_DECODE):
            payload = rng.randbytes(8)
            lines.append(f"D {msg.frame_id:x} {payload.hex()}")
            expect.append((msg, payload))
    out = _run_probe(lines)
    assert len(out) == len(expect)
    checked = 0
    for line, (msg, payload) in zip(out, expect):
        parts = line.split()
        assert int(parts[0], 16) == msg.frame_id, line
        ref = msg.decode(payload, decode_choices=False, scaling=True)
        for s, text in zip(msg.signals, parts[1:]):
            c_val = float(text)
            assert abs(c_val - float(ref[s.name])) <= abs(s.scale) * 1.0000001, (msg.name, s.name, payload.hex())
            checked += 1
    print(f"\n{len(db.messages)} messages x {N_DECODE} payloads, {checked} signal values agree within 1 LSB")


def test_encode_matches_cantools() -> None:
    db = database()
    rng = random.Random(99)
    lines, expect = [], []
    for msg in db.messages:
        for _ in range(N_ENCODE):
            vals = [rng.uniform(float(s.minimum), float(s.maximum)) for s in msg.signals]
            lines.append(f"E {msg.frame_id:x} " + " ".join(repr(v) for v in vals))
            expect.append((msg, vals))
    out = _run_probe(lines)
    for hexdata, (msg, vals) in zip(out, expect):
        assert hexdata != "error", msg.name
        dec = msg.decode(bytes.fromhex(hexdata), decode_choices=False, scaling=True)
        for s, v in zip(msg.signals, vals):
            assert abs(float(dec[s.name]) - v) <= abs(s.scale) * 1.0000001, (msg.name, s.name, v, dec[s.name])


@pytest.mark.parametrize("value", [1e9, -1e9, float("nan")])
def test_encode_clamps_out_of_range(value: float) -> None:
    """Clamp-before-encode: out-of-range or NaN physical values land on the range ends."""
    msg = database().get_message_by_name("LCP_COMMAND")
    vals = [value if s.name == "TargetAccel" else 0.0 for s in msg.signals]
    out = _run_probe([f"E {msg.frame_id:x} " + " ".join(repr(v) for v in vals)])
    dec = msg.decode(bytes.fromhex(out[0]), decode_choices=False, scaling=True)
    sig = msg.get_signal_by_name("TargetAccel")
    expected = sig.maximum if value == 1e9 else sig.minimum
    assert abs(dec["TargetAccel"] - expected) <= sig.scale
