# SPDX-License-Identifier: Apache-2.0
"""lcp-ecu's core in this process: the lockstep stream transport over a function call.

`InprocBus` has StreamBus's interface (send_frames/recv_frame, send/recv, shutdown,
stderr_text) but instead of pipes to an `lcp-ecu --stream` process it loads
liblcp_ecu_inproc.so (firmware_sim/inproc.c, built beside lcp-ecu from the same
sources) with ctypes: a tick's frames go in as lcp-ecu's binary records (docs/bus.md)
in one call, which runs what lcp-ecu runs on them (the tick on SIM_SYNC, the same
answer to a repeated one) and returns the answer's records. No process hand-over per
tick, so a lockstep co-simulation runs at the speed of its two halves even on a
loaded host. One instance per process (the ECU state is static, as in lcp-ecu).
"""

from __future__ import annotations

import array
import collections
import ctypes
import time
from pathlib import Path
from typing import TYPE_CHECKING, Any, Callable, Sequence

import can

from lcptools.streambus import BIN_EFF, BIN_ERR, BIN_RECORD, BIN_RTR, SIM_SYNC_ID

if TYPE_CHECKING:
    from lcptools.fastcodec import Layout, Packer

#: Most frames lcp-ecu answers one SIM_SYNC with (firmware_sim/tx.h LCP_TX_MAX_FRAMES is below).
_OUT_PER_SYNC = 64
_ABI_VERSION = 3
#: Saturated values the C side names per packed call (a tick has fewer values than this).
_SAT_CAP = 1024


class InprocError(can.CanOperationError):
    pass


def library(preset: str = "dev") -> Path:
    from lcptools.paths import ecu_binary

    return ecu_binary(preset).parent / "liblcp_ecu_inproc.so"


_open_lib: Any = None


def _load(path: Path) -> Any:
    global _open_lib
    if _open_lib is not None:
        if Path(_open_lib._name) != path:
            raise InprocError(f"another in-process ECU ({_open_lib._name}) is loaded in this process")
        return _open_lib
    if not path.exists():
        raise InprocError(f"{path} is missing (cmake --build --preset <preset> builds it beside lcp-ecu)")
    lib = ctypes.CDLL(str(path))
    lib.lcp_inproc_version.restype = ctypes.c_int
    if lib.lcp_inproc_version() != _ABI_VERSION:
        raise InprocError(f"{path}: in-process ECU of another version (rebuild)")
    lib.lcp_inproc_open.argtypes = [ctypes.c_char_p, ctypes.c_char_p, ctypes.c_size_t]
    lib.lcp_inproc_open.restype = ctypes.c_int
    lib.lcp_inproc_feed.argtypes = [ctypes.c_char_p, ctypes.c_size_t, ctypes.c_void_p, ctypes.c_size_t]
    lib.lcp_inproc_feed.restype = ctypes.c_long
    lib.lcp_inproc_pack_crc.argtypes = [ctypes.c_char_p]
    lib.lcp_inproc_pack_crc.restype = None
    lib.lcp_inproc_pack_layout.argtypes = [ctypes.c_uint, ctypes.c_uint32, ctypes.c_int, ctypes.c_uint] + \
        [ctypes.c_char_p] * 3 + [ctypes.POINTER(ctypes.c_double)] * 4
    lib.lcp_inproc_pack_layout.restype = ctypes.c_int
    # buffers passed by address (ints), taken once: no ctypes object per buffer and call
    lib.lcp_inproc_pack_feed.argtypes = [ctypes.c_void_p, ctypes.c_size_t, ctypes.c_void_p, ctypes.c_size_t,
                                         ctypes.c_void_p, ctypes.c_void_p, ctypes.c_size_t, ctypes.c_void_p,
                                         ctypes.c_size_t, ctypes.c_void_p]
    lib.lcp_inproc_pack_feed.restype = ctypes.c_long
    lib.lcp_inproc_answer_layout.argtypes = [ctypes.c_uint, ctypes.c_uint32, ctypes.c_int, ctypes.c_uint] + \
        [ctypes.c_char_p] * 4 + [ctypes.POINTER(ctypes.c_double)] * 2
    lib.lcp_inproc_answer_layout.restype = ctypes.c_int
    lib.lcp_inproc_answer.argtypes = [ctypes.c_void_p, ctypes.c_size_t, ctypes.c_void_p]
    lib.lcp_inproc_answer.restype = ctypes.c_long
    lib.lcp_inproc_answer_reset.argtypes = []
    lib.lcp_inproc_answer_reset.restype = None
    lib.lcp_inproc_close.argtypes = [ctypes.c_char_p, ctypes.c_size_t]
    lib.lcp_inproc_close.restype = None
    _open_lib = lib
    return lib


class InprocBus(can.BusABC):
    #: The bridge's fast path: frames as (id, payload), a tick's frames at once.
    binary = True
    #: The whole answer of a tick is there when send_frames returns (loop.wait_frames).
    answers_at_once = True

    def __init__(self, channel: Any = "lcp0", preset: str = "dev", config: str | Path | None = None,
                 lib: str | Path | None = None, **kwargs: Any) -> None:
        path = Path(lib) if lib is not None else library(preset)
        self._lib = _load(path)
        msg = ctypes.create_string_buffer(512)
        if self._lib.lcp_inproc_open(None if config is None else str(config).encode(), msg, len(msg)) != 0:
            raise InprocError(f"lcp-ecu (in-process): {msg.value.decode(errors='replace')}")
        self._in = bytearray()
        self._out = ctypes.create_string_buffer(BIN_RECORD.size * _OUT_PER_SYNC * 4)
        self._frames: collections.deque[tuple[int, bytes]] = collections.deque()
        self._closed = False
        self._packers: list[Packer] = []
        self._seq_arrays: dict[tuple[int, ...], tuple[array.array, int, int]] = {}
        self._last_seq: tuple[int, ...] = ()
        self._answer: list[tuple[str, Callable[[Any], dict[str, Any]] | None]] = []
        self.channel_info = f"lcp-ecu in-process ({path})"
        self.stderr_text = ""
        super().__init__(channel=channel, **kwargs)

    def _feed(self, syncs: int, data: bytes | None = None) -> None:
        """Run the ECU on the records collected (or on data, when given: a tick's records)."""
        if self._closed:
            raise InprocError("the in-process ECU is closed")
        need = BIN_RECORD.size * _OUT_PER_SYNC * max(1, syncs)
        if len(self._out) < need:
            self._out = ctypes.create_string_buffer(need)
        if data is None:
            data = bytes(self._in)
            del self._in[:]
        n = self._lib.lcp_inproc_feed(data, len(data) // BIN_RECORD.size, self._out, len(self._out) // BIN_RECORD.size)
        if n < 0:
            raise InprocError("the in-process ECU is not open")
        self._frames.extend([(fid, payload[:dlc]) for _t, fid, dlc, _f, _r, payload
                             in BIN_RECORD.iter_unpack(ctypes.string_at(self._out, n * BIN_RECORD.size))])

    def send_frames(self, frames: list[tuple[int, bytes]], t_s: float) -> None:
        """A tick's frames (id, payload) stamped t_s; the ECU runs on them at SIM_SYNC."""
        t_us = round(t_s * 1e6)
        pack = BIN_RECORD.pack
        data = b"".join([pack(t_us, fid, len(d), 0, 0, d) for fid, d in frames])
        syncs = [fid for fid, _ in frames].count(SIM_SYNC_ID)
        if self._in or not syncs:
            self._in += data  # after frames sent one by one, or before the tick's SIM_SYNC
            if syncs:
                self._feed(syncs)
        else:
            self._feed(syncs, data)

    def pack_layouts(self, packers: Sequence[Packer]) -> None:
        """Let the ECU's side pack frames (send_values): layout i = packers[i]'s message and
        signal order, with its E2E counter continuing in C from here (so a message is sent
        either through these layouts or through its Packer for a whole run, not both)."""
        from lcptools.dbc import _CRC8
        from lcptools.fastcodec import _LINEAR

        if len(packers) > 128:
            raise InprocError(f"{len(packers)} layouts: the in-process ECU packs at most 128")
        self._lib.lcp_inproc_pack_crc(bytes(_CRC8))
        for i, pk in enumerate(packers):
            sigs = pk.signals
            n = len(sigs)
            dbl = lambda xs: (ctypes.c_double * max(1, n))(*[float(x) for x in xs])  # noqa: E731
            if self._lib.lcp_inproc_pack_layout(
                    i, pk.frame_id, -1 if pk.data_id is None else pk.data_id, n,
                    bytes(s.start for s in sigs), bytes(s.mask.bit_length() for s in sigs),
                    bytes(int(s.kind == _LINEAR) for s in sigs), dbl(s.scale for s in sigs),
                    dbl(s.offset for s in sigs), dbl(s.lo for s in sigs), dbl(s.hi for s in sigs)) != 0:
                raise InprocError(f"{pk.message}: no packed layout for it in the in-process ECU")
        self._packers = list(packers)
        self._payloads = ctypes.create_string_buffer(8 * 256)
        self._sat = (ctypes.c_uint32 * _SAT_CAP)()
        self._n_sat = ctypes.c_size_t(0)
        self._addr = (ctypes.addressof(self._payloads), ctypes.addressof(self._sat), ctypes.addressof(self._n_sat))

    def send_values(self, seq: tuple[int, ...], values: list[float]) -> None:
        """A tick's frames as layouts (pack_layouts' indices, SIM_SYNC among them) and their
        signal values in order: packed as the Packers pack them (saturation counted in
        their Encoder, a value that is not finite an EncodeError) and fed at once."""
        if self._closed:
            raise InprocError("the in-process ECU is closed")
        if self._in:
            self._feed(0)  # frames sent one by one before: first, in order
        sa = self._seq_arrays.get(seq)
        if sa is None:
            if len(seq) > 256 or any(not 0 <= i < len(self._packers) for i in seq):
                raise InprocError(f"layouts {seq}: not all defined (pack_layouts)")
            arr = array.array("H", seq)
            syncs = sum(1 for i in seq if self._packers[i].frame_id == SIM_SYNC_ID)
            sa = self._seq_arrays[seq] = (arr, arr.buffer_info()[0], BIN_RECORD.size * _OUT_PER_SYNC * max(1, syncs))
        vals = array.array("d", values)
        if len(self._out) < sa[2]:
            self._out = ctypes.create_string_buffer(sa[2])
        pay, sat, n_sat = self._addr
        n = self._lib.lcp_inproc_pack_feed(sa[1], len(seq), vals.buffer_info()[0], len(vals), pay,
                                           ctypes.addressof(self._out), len(self._out) // BIN_RECORD.size,
                                           sat, _SAT_CAP, n_sat)
        if n < 0:
            self._packed_error(n, seq, values)
        self._last_seq = seq
        if self._n_sat.value:
            for v in self._sat[:min(self._n_sat.value, _SAT_CAP)]:
                pk, i = self._value_owner(seq, v)
                pk.saturated(i)
        if self._answer:
            return  # the answer is read decoded (answer()), not as frames
        self._frames.extend([(fid, payload[:dlc]) for _t, fid, dlc, _f, _r, payload
                             in BIN_RECORD.iter_unpack(ctypes.string_at(self._out, n * BIN_RECORD.size))])

    def answer_layouts(self, layouts: Sequence[Layout], check_only: Sequence[Layout] = ()) -> None:
        """Let the ECU's side decode its answer (answer()): from now on every frame it sends
        of a message of `layouts` is decoded into that message's values, as
        fastcodec.checked_unpacker decodes it (the same keys, values and types), and the E2E
        CRC of those and of the protected messages of `check_only` is checked; the frames
        of send_values are then not kept as records (recv_frame gets none of them)."""
        from lcptools.fastcodec import _LINEAR

        all_ = [(lay, True) for lay in layouts] + [(lay, False) for lay in check_only if lay.data_id is not None]
        if len(all_) > 16:
            raise InprocError(f"{len(all_)} answer layouts: the in-process ECU decodes at most 16")
        answer: list[tuple[str, Callable[[Any], dict[str, Any]] | None]] = []
        at = 0
        self._lib.lcp_inproc_answer_reset()  # these layouts replace any defined before
        self._answer = []
        for i, (lay, read) in enumerate(all_):
            sigs = lay.signals if read else ()
            n = len(sigs)
            dbl = lambda xs: (ctypes.c_double * max(1, n))(*[float(x) for x in xs])  # noqa: E731
            if self._lib.lcp_inproc_answer_layout(
                    i, lay.frame_id, -1 if lay.data_id is None else lay.data_id, n,
                    bytes(s.start for s in sigs), bytes(s.mask.bit_length() for s in sigs),
                    bytes(int(s.sign_bit != 0) for s in sigs), bytes(int(s.kind == _LINEAR) for s in sigs),
                    dbl(s.scale for s in sigs), dbl(s.offset for s in sigs)) != 0:
                raise InprocError(f"{lay.name}: no answer layout for it in the in-process ECU")
            if not read:
                answer.append((lay.name, None))
                continue
            # value k as the unpacker gives it: an int where raw * scale + offset is one
            # (identity, or integer scale and offset), else the float
            items = []
            for k, s in enumerate(sigs):
                is_int = s.kind != _LINEAR or (isinstance(s.scale, int) and isinstance(s.offset, int))
                items.append(f"{s.name!r}: " + (f"int(a[{at + k}])" if is_int else f"a[{at + k}]"))
            env: dict[str, Any] = {}
            exec(f"def build(a): return {{{', '.join(items)}}}", env)  # noqa: S102 - our own layout constants
            answer.append((lay.name, env["build"]))
            at += n
        self._ans = (ctypes.c_double * max(1, at))()
        self._ans_view = memoryview(self._ans).cast("B").cast("d")
        self._ans_bad = ctypes.c_uint32(0)
        self._ans_addr = (ctypes.addressof(self._ans), at, ctypes.addressof(self._ans_bad))
        self._answer = answer

    def answer(self) -> tuple[dict[str, dict[str, Any]], list[str]]:
        """What the ECU sent since the last call, decoded (answer_layouts): {message: its
        values} of the messages read (a message sent twice: its last frame), and the
        messages of which a frame failed its CRC check (not decoded then)."""
        if self._closed:
            raise InprocError("the in-process ECU is closed")
        seen = self._lib.lcp_inproc_answer(*self._ans_addr)
        bad = self._ans_bad.value
        got: dict[str, dict[str, Any]] = {}
        failed: list[str] = []
        a = self._ans_view
        for i, (name, build) in enumerate(self._answer):
            if bad >> i & 1:
                failed.append(name)
            elif build is not None and seen >> i & 1:
                got[name] = build(a)
        return got, failed

    def last_packed_frames(self) -> list[tuple[int, bytes]]:
        """The frames of the last send_values, (id, payload) byte for byte (a resend)."""
        seq, pay = self._last_seq, self._payloads.raw if self._last_seq else b""
        return [(self._packers[i].frame_id, pay[8 * k:8 * k + 8]) for k, i in enumerate(seq)]

    def _value_owner(self, seq: tuple[int, ...], v: int) -> tuple[Packer, int]:
        """(packer, signal index) of value v of a send_values call."""
        for i in seq:
            n = len(self._packers[i].signals)
            if v < n:
                return self._packers[i], v
            v -= n
        raise IndexError(v)

    def _packed_error(self, n: int, seq: tuple[int, ...], values: list[float]) -> None:
        if n == -1:
            raise InprocError("the in-process ECU is not open")
        if n == -2:
            raise InprocError(f"layouts {seq} with {len(values)} values: not their signals' count")
        pk, i = self._value_owner(seq, -3 - n)
        raise pk.not_finite(i, values[-3 - n])

    def send(self, msg: can.Message, timeout: float | None = None) -> None:
        flags = (BIN_EFF if msg.is_extended_id else 0) | (BIN_RTR if msg.is_remote_frame else 0) | \
            (BIN_ERR if msg.is_error_frame else 0)
        data = bytes(msg.data)[:8]
        self._in += BIN_RECORD.pack(round(float(msg.timestamp) * 1e6), msg.arbitration_id, len(data), flags, 0, data)
        if msg.arbitration_id == SIM_SYNC_ID:
            self._feed(1)

    def recv_frame(self, timeout: float | None = None) -> tuple[int, bytes] | None:
        """The next frame the ECU sent, or None: it answers within the call that fed it,
        so nothing comes later (waits out timeout, as a quiet bus does)."""
        if self._frames:
            return self._frames.popleft()
        if timeout:  # 0: a poll
            time.sleep(timeout)
        return None

    def _recv_internal(self, timeout: float | None) -> tuple[can.Message | None, bool]:
        fr = self.recv_frame(timeout)
        if fr is None:
            return None, False
        return can.Message(arbitration_id=fr[0], data=fr[1], is_extended_id=False), False

    def shutdown(self) -> None:
        if not self._closed:
            if self._in:
                self._feed(0)  # frames after the last SIM_SYNC, as lcp-ecu reads them before its end
            buf = ctypes.create_string_buffer(4096)
            self._lib.lcp_inproc_close(buf, len(buf))
            self.stderr_text = buf.value.decode(errors="replace")
            self._closed = True
        super().shutdown()
