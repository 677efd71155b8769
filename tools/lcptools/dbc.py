# SPDX-License-Identifier: Apache-2.0
"""The bus as the tools see it: dbc/lcp.dbc through cantools, plus the E2E layer.

E2E (see dbc/lcp.dbc and firmware_sim/e2e.h): byte 0 is CRC-8 SAE J1850 over the
message's data id (low byte, high byte) and bytes 1..7; byte 1 bits 0..3 is an alive
counter. The CRC reference is crccheck's Crc8SaeJ1850 (poly 0x1D, init/xorout 0xFF).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any, cast

import cantools
from crccheck.crc import Crc8SaeJ1850

from lcptools.paths import DBC


@lru_cache(maxsize=1)
def database() -> cantools.database.can.Database:
    return cast(cantools.database.can.Database, cantools.database.load_file(str(DBC), strict=True))


def decode_signals(msg: cantools.database.can.Message, payload: bytes, *, choices: bool = False,
                   truncated: bool = False) -> dict[str, Any]:
    """Decoded physical signal values of one payload (scaled, cantools' conversions; a
    full-length frame of integer-coded little-endian signals is unpacked here with a
    shift and a mask, anything else by cantools - test_encoder checks both agree)."""
    unpack = _unpacker(msg.frame_id) if not choices and len(payload) == msg.length else None
    if unpack is None:
        return cast(dict[str, Any], msg.decode(payload, decode_choices=choices, scaling=True,
                                               allow_truncated=truncated))
    word = int.from_bytes(payload, "little")
    out: dict[str, Any] = {}
    for name, start, mask, sign_bit, conv in unpack:
        raw = (word >> start) & mask
        if raw & sign_bit:
            raw -= mask + 1
        out[name] = conv.raw_to_scaled(raw, False)
    return out


def flat(msg: cantools.database.can.Message) -> bool:
    """True when every signal is in every frame of the message: not multiplexed, or
    multiplexed (LCP_PREVIEW by Point, LCP_PATTERN by Group) with every multiplexed signal
    present for each value of its multiplexor - one fixed layout, packed and unpacked here."""
    if not msg.is_multiplexed():
        return True
    for s in msg.signals:
        if s.multiplexer_ids is None or s.multiplexer_signal is None:
            continue
        mux = msg.get_signal_by_name(s.multiplexer_signal)
        lo, hi = int(mux.minimum or 0), int(mux.maximum if mux.maximum is not None else (1 << mux.length) - 1)
        if set(range(lo, hi + 1)) - set(s.multiplexer_ids):
            return False
    return True


@lru_cache(maxsize=None)
def _unpacker(frame_id: int) -> tuple[tuple[str, int, int, int, Any], ...] | None:
    msg = database().get_message_by_frame_id(frame_id)
    if not flat(msg) or not all(s.byte_order == "little_endian" and not s.conversion.is_float
                                for s in msg.signals):
        return None
    return tuple((s.name, s.start, (1 << s.length) - 1, (1 << (s.length - 1)) if s.is_signed else 0, s.conversion)
                 for s in msg.signals)


def choice_names(message: str, signal: str) -> dict[int, str]:
    """The VAL_ table of a signal as {value: lower-case name} (the planner's enum names)."""
    sig = database().get_message_by_name(message).get_signal_by_name(signal)
    return {int(v): str(n).lower() for v, n in (sig.choices or {}).items()}


def cycle_ms(message: str) -> int:
    """GenMsgCycleTime of a message (ms)."""
    return int(database().get_message_by_name(message).cycle_time or 0)


def tick_s() -> float:
    """The planner tick: the cycle time of SIM_SYNC (one tick per sync)."""
    return cycle_ms("SIM_SYNC") / 1000.0


def every_ticks(message: str) -> int:
    """How many ticks pass between two frames of `message` (its cycle over the tick's)."""
    return cycle_ms(message) // cycle_ms("SIM_SYNC")


@lru_cache(maxsize=1)
def object_slots() -> int:
    """Object slots on the bus (OBJ_A_nn / OBJ_B_nn pairs)."""
    return sum(1 for m in database().messages if m.name.startswith("OBJ_A_"))


@lru_cache(maxsize=1)
def pattern_layout() -> tuple[int, int, int]:
    """(pattern rows, LCP_PATTERN frames per cycle, rows per frame), from the DBC."""
    m = database().get_message_by_name("LCP_PATTERN")
    rows = int(m.dbc.attributes["LcpPatternRows"].value) if m.dbc else 0
    groups = int(m.get_signal_by_name("Group").maximum or 0) + 1
    per_frame = sum(1 for s in m.signals if s.name.startswith("Row"))
    return rows, groups, per_frame


E2E_SIGNALS = ("Crc", "Counter")


class EncodeError(ValueError):
    """A frame that would say something else than asked: it is not sent."""


def is_e2e(msg: cantools.database.can.Message) -> bool:
    """E2E protected: the message's first signals are Crc and Counter (the DBC layout)."""
    return tuple(s.name for s in msg.signals[:2]) == E2E_SIGNALS


def data_id(msg: cantools.database.Message) -> int | None:
    """The E2E data id of a protected message (its LcpE2EDataId, which may be 0: the
    attribute is read, not its truthiness); None for an unprotected message. A protected
    message without the attribute is a DBC error."""
    if not is_e2e(msg):
        return None
    attr = msg.dbc.attributes.get("LcpE2EDataId") if msg.dbc else None
    if attr is None:
        raise EncodeError(f"{msg.name} has Crc/Counter but no LcpE2EDataId in the DBC")
    return int(attr.value)


def _crc8_table() -> tuple[int, ...]:
    t = []
    for b in range(256):
        c = b
        for _ in range(8):
            c = ((c << 1) ^ 0x1D) & 0xFF if c & 0x80 else (c << 1) & 0xFF
        t.append(c)
    return tuple(t)


#: CRC-8 SAE J1850 (poly 0x1D), byte-wise table; test_e2e checks it equals crccheck's.
_CRC8 = _crc8_table()


def crc8_sae_j1850(data: bytes) -> int:
    c = 0xFF
    for b in data:
        c = _CRC8[c ^ b]
    return c ^ 0xFF


def frame_crc(did: int, payload: bytes) -> int:
    c = _CRC8[0xFF ^ (did & 0xFF)]
    c = _CRC8[c ^ (did >> 8)]
    for b in payload[1:8]:
        c = _CRC8[c ^ b]
    return c ^ 0xFF


def frame_crc_reference(did: int, payload: bytes) -> int:
    """The same CRC computed by crccheck (the independent reference of the tests)."""
    return int(Crc8SaeJ1850.calc(bytes([did & 0xFF, did >> 8]) + bytes(payload[1:8])))


def protect(did: int, counter: int, payload: bytes) -> bytes:
    b = bytearray(payload)
    b[1] = (b[1] & 0xF0) | (counter & 0x0F)
    b[0] = frame_crc(did, bytes(b))
    return bytes(b)


def check(did: int, payload: bytes) -> bool:
    return frame_crc(did, payload) == payload[0]


@dataclass(frozen=True)
class _Field:
    """One signal as cantools lays it out in the frame: its conversion (cantools' own
    object, so raw values are cantools' to the last bit) and little-endian bit place."""
    name: str
    lo: float | None
    hi: float | None
    conversion: Any
    start: int
    mask: int
    signed: bool


@lru_cache(maxsize=None)
def _layout(name: str) -> tuple[Any, frozenset[str], bool, tuple[_Field, ...], int | None, bool]:
    """Per message, once: (message, its signal names, E2E?, the signals to give, E2E data
    id, packable here: every signal little-endian integer-coded, so packing is a shift and
    a mask; test_encoder checks the result against cantools' own encoder)."""
    msg = database().get_message_by_name(name)
    protected = is_e2e(msg)
    fields = tuple(_Field(s.name, s.minimum, s.maximum, s.conversion, s.start, (1 << s.length) - 1, s.is_signed)
                   for s in msg.signals if not (protected and s.name in E2E_SIGNALS))
    packable = all(s.byte_order == "little_endian" and not s.conversion.is_float for s in msg.signals) and flat(msg)
    return msg, frozenset(s.name for s in msg.signals), protected, fields, data_id(msg), packable


@dataclass
class Encoder:
    """Encodes messages by name, strictly: every signal but Crc/Counter must be given and
    finite, an unknown signal name is an error (EncodeError naming message and signal),
    values outside the DBC range are saturated to it and counted per signal in
    `saturated` (the run summaries report them), and every E2E message is protected with
    its own counter."""

    counters: dict[int, int] = field(default_factory=dict)
    saturated: dict[str, int] = field(default_factory=dict)

    def encode(self, name: str, signals: dict[str, Any], *, corrupt_crc: bool = False,
               skip_counter: bool = False) -> tuple[int, bytes]:
        msg, known, protected, fields, did, packable = _layout(name)
        if len(signals) != len(fields) or not known.issuperset(signals):
            unknown = sorted(set(signals) - known)
            if unknown:
                raise EncodeError(f"{name}: no signal {', '.join(unknown)} in the DBC (signals: {', '.join(sorted(known))})")
            missing = [f.name for f in fields if f.name not in signals]
            if missing:
                raise EncodeError(f"{name}: signal {', '.join(missing)} not given")
            # Only Crc/Counter given on top: the E2E layer sets them below.
        sig: dict[str, Any] = {s: 0 for s in E2E_SIGNALS} if protected else {}
        word = 0
        for f in fields:
            v = signals[f.name]
            if isinstance(v, str):
                packable = False  # a choice name: cantools maps it
                sig[f.name] = v
                continue
            if not math.isfinite(float(v)):
                raise EncodeError(f"{name}.{f.name} = {v}: not a finite number")
            lo, hi = f.lo, f.hi
            if (lo is not None and v < lo) or (hi is not None and v > hi):
                key = f"{name}.{f.name}"
                self.saturated[key] = self.saturated.get(key, 0) + 1
                v = min(max(v, lo if lo is not None else v), hi if hi is not None else v)
            sig[f.name] = v
            word |= (int(f.conversion.numeric_scaled_to_raw(v)) & f.mask) << f.start
        # Every value is in its range now (checked above), so cantools' own check is not repeated.
        if packable:
            payload = word.to_bytes(msg.length, "little").ljust(8, b"\x00")
        else:
            payload = bytes(msg.encode(sig, strict=False, scaling=True, padding=False)).ljust(8, b"\x00")
        if did is not None:
            c = self.counters.get(msg.frame_id, -1)
            c = (c + (2 if skip_counter else 1)) & 0x0F
            self.counters[msg.frame_id] = c
            payload = protect(did, c, payload)
            if corrupt_crc:
                payload = bytes([payload[0] ^ 0x5A]) + payload[1:]
        return msg.frame_id, payload


def decode(frame_id: int, payload: bytes) -> tuple[str, dict[str, Any]]:
    msg = database().get_message_by_frame_id(frame_id)
    return msg.name, decode_signals(msg, payload)


BITRATE_BPS = 500_000
#: Frames per cycle beyond one: LCP_PREVIEW carries 8 points, LCP_PATTERN 4 row groups.
FRAMES_PER_CYCLE = {"LCP_PREVIEW": 8, "LCP_PATTERN": 4}


def frame_bits(n_bytes: int, worst_case_stuffing: bool) -> int:
    """Bits on the wire of a classic CAN frame with an 11-bit id, incl. 3-bit IFS:
    47 + 8n nominal; worst-case stuffing adds floor((34 + 8n - 1) / 4) (Davis et al. 2007)."""
    bits = 47 + 8 * n_bytes
    return bits + ((34 + 8 * n_bytes - 1) // 4 if worst_case_stuffing else 0)


def bus_load(worst_case_stuffing: bool, bitrate_bps: int = BITRATE_BPS) -> float:
    """Share of the bus used by the whole message set at nominal cycle times (32 objects)."""
    total = 0.0
    for m in database().messages:
        k = FRAMES_PER_CYCLE.get(m.name, 1)
        total += k * frame_bits(m.length, worst_case_stuffing) * 1000.0 / float(m.cycle_time or 0)
    return total / bitrate_bps
