# SPDX-License-Identifier: Apache-2.0
"""The C CRC vectors in test/unit/test_ecu.c, recomputed with the Python reference."""

from __future__ import annotations

from crccheck.crc import Crc8SaeJ1850

from lcptools.dbc import frame_crc, protect, check


def test_vectors_match_reference() -> None:
    vectors = {b"": 0x00, b"\x00": 0x3B, b"123456789": 0x4B, bytes([0x10, 0x01, 0x02, 0, 0, 0, 0, 0, 0]): 0x87,
               bytes(range(9)): 0x21, b"\xff" * 9: 0xD7}
    for data, crc in vectors.items():
        assert Crc8SaeJ1850.calc(data) == crc
    assert Crc8SaeJ1850.calc(bytes([0x10, 0x01, 0x01, 0x02, 0, 0, 0, 0, 0])) == 0xEC
    assert frame_crc(0x110, bytes([0, 0x01, 0x02, 0, 0, 0, 0, 0])) == 0xEC


def test_protect_check_roundtrip() -> None:
    p = protect(0x180, 9, bytes(8))
    assert check(0x180, p) and p[1] & 0x0F == 9
    assert not check(0x181, p)


def test_table_crc_equals_crccheck() -> None:
    """The tools' table-driven CRC-8 (fast path of the encoder) against crccheck."""
    import random

    from lcptools.dbc import crc8_sae_j1850, frame_crc_reference

    rng = random.Random(7)
    for b in range(256):
        assert crc8_sae_j1850(bytes([b])) == Crc8SaeJ1850.calc(bytes([b]))
    for _ in range(2000):
        did = rng.randrange(0, 0x800)
        payload = bytes(rng.randrange(256) for _ in range(8))
        assert frame_crc(did, payload) == frame_crc_reference(did, payload)
