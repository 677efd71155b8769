# SPDX-License-Identifier: Apache-2.0
"""Precomputed frame layouts: the DBC's messages packed and unpacked without a cantools
call per frame.

Every signal of dbc/lcp.dbc is little-endian and integer-coded, so a frame is one 64-bit
word: a signal is `(raw & mask) << start`. The layouts are read once from cantools'
database (start bit, length, sign, scale, offset, range), and the raw values are computed
with cantools' own formulas (`round((v - offset) / scale)`, `raw * scale + offset`), so
the bytes and the decoded floats are cantools' to the last bit (test_fastcodec checks
every message against cantools). Semantics of the encoder are those of
`lcptools.dbc.Encoder`: values outside the DBC range are saturated and counted, a value
that is not finite is an EncodeError, and E2E messages get their alive counter and CRC.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import Any, Callable, Sequence, cast

from lcptools.dbc import _CRC8, E2E_SIGNALS, EncodeError, Encoder, data_id, database, flat, is_e2e

#: Conversion kinds: the raw value itself, or raw * scale + offset.
_IDENTITY, _LINEAR = 0, 1


def _kind(conv: Any) -> tuple[int, float, float]:
    """(kind, scale, offset) of a cantools conversion; a choice table wraps one of them."""
    inner = getattr(conv, "_conversion", conv)
    if conv.is_float:
        raise ValueError("float-coded signal")
    name = type(inner).__name__
    if name == "IdentityConversion":
        return _IDENTITY, 1, 0
    if name == "LinearConversion":
        return _LINEAR, inner.scale, inner.offset
    raise ValueError(f"conversion {name}")  # LinearIntegerConversion: not in our DBC


@dataclass(frozen=True)
class _Sig:
    name: str
    start: int
    mask: int
    sign_bit: int  # 0 for unsigned
    kind: int
    scale: float
    offset: float
    lo: float
    hi: float


@dataclass(frozen=True)
class Layout:
    """One message as a 64-bit little-endian word."""
    name: str
    frame_id: int
    length: int
    signals: tuple[_Sig, ...]
    data_id: int | None  # E2E data id, None if unprotected

    @property
    def payload_signals(self) -> tuple[_Sig, ...]:
        """The signals a sender gives (all but Crc/Counter of an E2E message)."""
        if self.data_id is None:
            return self.signals
        return tuple(s for s in self.signals if s.name not in E2E_SIGNALS)


@lru_cache(maxsize=None)
def layout(name: str) -> Layout:
    """The precomputed layout of a message (ValueError if it is not one 64-bit word of
    little-endian integer signals with every signal in every frame)."""
    msg = database().get_message_by_name(name)
    if not flat(msg) or msg.length > 8 or any(s.byte_order != "little_endian" for s in msg.signals):
        raise ValueError(f"{name}: no fixed little-endian layout")
    sigs = []
    for s in msg.signals:
        kind, scale, offset = _kind(s.conversion)
        sigs.append(_Sig(s.name, s.start, (1 << s.length) - 1, (1 << (s.length - 1)) if s.is_signed else 0, kind,
                         scale, offset, -math.inf if s.minimum is None else s.minimum,
                         math.inf if s.maximum is None else s.maximum))
    return Layout(name, msg.frame_id, msg.length, tuple(sigs), data_id(msg) if is_e2e(msg) else None)


@lru_cache(maxsize=None)
def layout_by_id(frame_id: int) -> Layout | None:
    try:
        name = database().get_message_by_frame_id(frame_id).name
    except KeyError:
        return None
    try:
        return layout(name)
    except ValueError:
        return None


def _crc_start(did: int) -> int:
    """The CRC state after the data id's two bytes (dbc.frame_crc's first two steps)."""
    return _CRC8[_CRC8[0xFF ^ (did & 0xFF)] ^ (did >> 8)]


class Packer:
    """Encodes one message from positional values in the order of `names` (given once:
    an unknown or missing signal is an EncodeError here, not per frame). Shares counters
    and saturation counts with an lcptools.dbc.Encoder, so packed and Encoder-encoded
    frames of a message continue one alive counter."""

    def __init__(self, enc: Encoder, message: str, names: Sequence[str]) -> None:
        lay = layout(message)
        by_name = {s.name: s for s in lay.payload_signals}
        unknown = [n for n in names if n not in by_name]
        if unknown:
            raise EncodeError(f"{message}: no signal {', '.join(unknown)} in the DBC "
                              f"(signals: {', '.join(sorted(by_name))})")
        missing = [n for n in by_name if n not in names]
        if missing:
            raise EncodeError(f"{message}: signal {', '.join(missing)} not given")
        self.message = message
        self.frame_id = lay.frame_id
        self._enc = enc
        sigs = [by_name[n] for n in names]
        #: The signals in the order of `names` (what pack takes), and the E2E data id.
        self.signals = tuple(sigs)
        self.data_id = lay.data_id
        self._keys = tuple(f"{message}.{s.name}" for s in sigs)
        self._bounds = tuple((s.lo, s.hi) for s in sigs)
        self._did = lay.data_id
        self._crc0 = _crc_start(lay.data_id) if lay.data_id is not None else 0
        self._frame = self._compile(sigs)
        self.pack = self._frame  # the same, without the __call__ hop

    def _compile(self, sigs: list[_Sig]) -> Callable[..., tuple[int, bytes]]:
        """The frame as one generated function: the layout's constants (exact float
        reprs) inlined, one expression per signal, the E2E counter and the CRC unrolled
        over the word's bytes, so a frame costs no loop and no lookups. A value outside
        its range (or not finite: no comparison holds for nan) takes _slow, which
        saturates and counts, or raises."""
        args = ", ".join(f"v{i}" for i in range(len(sigs)))
        lines = [f"def frame({args}):"]
        terms = []
        for i, s in enumerate(sigs):
            lo, hi = repr(float(s.lo)), repr(float(s.hi))
            lines.append(f"    if not ({lo} <= v{i} <= {hi}): v{i} = _slow({i}, v{i})")
            # v - 0.0 is v for every float (-0.0, inf and nan included): left out
            shifted = f"(v{i} - {float(s.offset)!r})" if float(s.offset) != 0.0 else f"v{i}"
            raw = f"round({shifted} / {float(s.scale)!r})" if s.kind == _LINEAR else f"round(v{i})"
            terms.append(f"(({raw} & {s.mask}) << {s.start})")
        lines.append("    w = " + (" | ".join(terms) if terms else "0"))
        if self._did is not None:
            # dbc.protect: the alive counter in byte 1 bits 0..3, then CRC-8 over the data
            # id and bytes 1..7 into byte 0 (both fields are 0 in w).
            lines += ["    counters = _enc.counters",
                      f"    c = (counters.get({self.frame_id}, -1) + 1) & 15",
                      f"    counters[{self.frame_id}] = c",
                      "    w |= c << 8",
                      f"    x = _T[{self._crc0} ^ ((w >> 8) & 255)]"]
            lines += [f"    x = _T[x ^ ((w >> {8 * k}) & 255)]" for k in range(2, 8)]
            lines.append("    w |= x ^ 255")
        lines.append(f"    return {self.frame_id}, w.to_bytes(8, 'little')")
        env: dict[str, Any] = {"_slow": self._slow, "_enc": self._enc, "_T": _CRC8, "inf": math.inf, "round": round}
        exec("\n".join(lines), env)  # noqa: S102 - our own layout constants only
        return cast(Callable[..., tuple[int, bytes]], env["frame"])

    def saturated(self, i: int) -> None:
        """Count a saturation of value i, as pack counts one (for frames packed elsewhere)."""
        sat = self._enc.saturated
        sat[self._keys[i]] = sat.get(self._keys[i], 0) + 1

    def not_finite(self, i: int, v: float) -> EncodeError:
        """The error pack raises for a value i that is not finite."""
        return EncodeError(f"{self._keys[i]} = {v}: not a finite number")

    def _slow(self, i: int, v: float) -> float:
        key = self._keys[i]
        if v - v != 0:  # inf - inf and nan - nan are nan
            raise EncodeError(f"{key} = {v}: not a finite number")
        lo, hi = self._bounds[i]
        sat = self._enc.saturated
        sat[key] = sat.get(key, 0) + 1
        return min(max(v, lo), hi)

    def __call__(self, *values: float) -> tuple[int, bytes]:
        return self._frame(*values)


@lru_cache(maxsize=None)
def unpacker(frame_id: int) -> Callable[[bytes], dict[str, Any]] | None:
    """A function that decodes a full-length payload of the message into its physical
    values (as cantools decodes with scaling and no choice names), or None when the
    message has no precomputed layout."""
    lay = layout_by_id(frame_id)
    return None if lay is None else _compile_unpack(lay, check_e2e=False)


@lru_cache(maxsize=None)
def checked_unpacker(frame_id: int) -> Callable[[bytes], dict[str, Any] | None] | None:
    """As unpacker, but for an E2E message the function first checks the frame's CRC
    (lcptools.dbc.check) and returns None when it is wrong."""
    lay = layout_by_id(frame_id)
    return None if lay is None else _compile_unpack(lay, check_e2e=lay.data_id is not None)


def _compile_unpack(lay: Layout, check_e2e: bool) -> Callable[[bytes], Any]:
    """One generated function per layout: each signal one shift-and-mask expression,
    sign-extended by (raw ^ sign_bit) - sign_bit, scaled with cantools' own scale and
    offset objects (raw * scale + offset, their types kept), so the values are cantools'."""
    lines = ["def unpack(p):"]
    if check_e2e:
        assert lay.data_id is not None
        lines.append(f"    x = {_crc_start(lay.data_id)}")
        lines += [f"    x = _T[x ^ p[{k}]]" for k in range(1, 8)]
        lines.append("    if x ^ 255 != p[0]: return None")
    lines.append("    w = _from(p, 'little')")
    items = []
    for s in lay.signals:
        raw = f"((w >> {s.start}) & {s.mask})"
        if s.sign_bit:
            raw = f"(({raw} ^ {s.sign_bit}) - {s.sign_bit})"
        items.append(f"{s.name!r}: " + (f"{raw} * {s.scale!r} + {s.offset!r}" if s.kind == _LINEAR else raw))
    lines.append("    return {" + ", ".join(items) + "}")
    env: dict[str, Any] = {"_T": _CRC8, "_from": int.from_bytes}
    exec("\n".join(lines), env)  # noqa: S102 - our own layout constants only
    return cast(Callable[[bytes], Any], env["unpack"])
