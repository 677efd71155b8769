# SPDX-License-Identifier: Apache-2.0
"""A python-can bus over an `lcp-ecu --stream - --out -` subprocess.

The same simulator code runs over SocketCAN (`can.Bus(interface="socketcan")`) and
over this adapter: frames sent are written to the ECU's stdin as candump -l lines
(python-can's CanutilsLogWriter), frames received are read from its stdout
(CanutilsLogReader, in the caller's thread). Writes are flushed after each SIM_SYNC,
which is when the ECU ticks, so lockstep works over plain pipes and runs as fast as
both sides allow.

With binary=True the pipes carry lcp-ecu's binary records instead (`--format binary`,
docs/bus.md): a header, then 24 bytes per frame, packed and unpacked with one struct
call, and a tick's frames go out in one write. `send_frames`/`recv_frame` move
(id, payload) pairs without a can.Message per frame; send/recv work on both formats.
"""

from __future__ import annotations

import collections
import io
import os
import select
import struct
import subprocess
import time
from pathlib import Path
from typing import Any, TextIO, cast

import can

from lcptools.proc import StderrDrain

SIM_SYNC_ID = 0x100

#: lcp-ecu's binary stream (firmware_sim/transport.h): header and one frame record.
BIN_HEADER = b"LCPB" + struct.pack("<HH", 1, 24)
BIN_RECORD = struct.Struct("<QIBBH8s")
#: Flag bits of a record (transport.h LCP_FRAME_EFF, LCP_FRAME_RTR, LCP_FRAME_ERR).
BIN_EFF, BIN_RTR, BIN_ERR = 0x1, 0x2, 0x4


class StreamBus(can.BusABC):
    def __init__(self, channel: Any = "lcp0", ecu: str | Path | None = None, config: str | Path | None = None,
                 ecu_args: list[str] | None = None, binary: bool = False, **kwargs: Any) -> None:
        from lcptools.paths import ecu_binary

        exe = str(ecu or ecu_binary())
        argv = [exe, "--stream", "-", "--out", "-", "--clock", "bus"]
        if binary:
            argv += ["--format", "binary"]
        if config is not None:
            argv += ["--config", str(config)]
        argv += ecu_args or []  # e.g. --record-inputs FILE
        self.binary = binary
        # Block-buffered pipes: the frames of a tick go out in one write at SIM_SYNC (a
        # line-buffered pipe costs lcp-ecu one wake-up per frame). Binary: unbuffered
        # pipes, the tick's records are collected here and written at once.
        self._proc = subprocess.Popen(argv, stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                      text=not binary, bufsize=0 if binary else -1)
        assert self._proc.stdin is not None and self._proc.stdout is not None
        self._writer = None if binary else can.CanutilsLogWriter(cast(TextIO, self._proc.stdin), channel=str(channel))
        self._in_fd = self._proc.stdin.fileno()
        self._out = bytearray(BIN_HEADER) if binary else bytearray()
        self._header_seen = not binary
        self._frames: collections.deque[tuple[int, bytes]] = collections.deque()
        # Received frames are read in the caller's thread: select() on the pipe, complete
        # lines parsed by python-can's CanutilsLogReader (no reader thread, so no thread
        # hand-over per frame; lockstep waits on the answer of each tick).
        self._fd = self._proc.stdout.fileno()
        self._buf = b""
        self._pending: collections.deque[can.Message] = collections.deque()
        self._eof = False
        err = cast(Any, io.TextIOWrapper(self._proc.stderr, errors="replace")) if binary else self._proc.stderr
        self._stderr = StderrDrain(err)  # drained all along: a flood never blocks lcp-ecu
        self.channel_info = f"lcp-ecu stream ({exe})"
        self.stderr_text = ""
        super().__init__(channel=channel, **kwargs)

    def _parse(self, lines: bytes) -> None:
        for msg in can.CanutilsLogReader(io.StringIO(lines.decode("ascii", "replace") + "\n")):
            self._pending.append(msg)

    def _failed(self) -> can.CanOperationError:
        self._proc.wait()
        return can.CanOperationError(f"lcp-ecu exited with {self._proc.returncode}")

    def _write(self) -> None:
        """Binary: write the records collected so far (in one write when the pipe takes them)."""
        view = memoryview(self._out)
        try:
            while view:
                n = os.write(self._in_fd, view)
                view = view[n:]
        except (BrokenPipeError, OSError):
            raise self._failed() from None
        finally:
            view.release()
        del self._out[:]

    def send_frames(self, frames: list[tuple[int, bytes]], t_s: float) -> None:
        """Send a tick's frames (id, payload), all stamped t_s; written at once after a
        SIM_SYNC among them (binary), or one by one through send (candump)."""
        if not self.binary:
            for fid, data in frames:
                self.send(can.Message(arbitration_id=fid, data=data, is_extended_id=False, timestamp=t_s))
            return
        t_us = round(t_s * 1e6)
        pack, out = BIN_RECORD.pack, self._out
        sync = False
        for fid, data in frames:
            out += pack(t_us, fid, len(data), 0, 0, data)
            sync = sync or fid == SIM_SYNC_ID
        if sync:
            self._write()
            if self._proc.poll() is not None:
                raise can.CanOperationError(f"lcp-ecu exited with {self._proc.returncode}")

    def send(self, msg: can.Message, timeout: float | None = None) -> None:
        if self.binary:
            flags = (BIN_EFF if msg.is_extended_id else 0) | (BIN_RTR if msg.is_remote_frame else 0) | \
                (BIN_ERR if msg.is_error_frame else 0)
            data = bytes(msg.data)[:8]
            self._out += BIN_RECORD.pack(round(float(msg.timestamp) * 1e6), msg.arbitration_id, len(data), flags, 0,
                                         data)
            if msg.arbitration_id == SIM_SYNC_ID:
                self._write()
                if self._proc.poll() is not None:
                    raise can.CanOperationError(f"lcp-ecu exited with {self._proc.returncode}")
            return
        assert self._writer is not None
        try:
            self._writer.on_message_received(msg)
            if msg.arbitration_id == SIM_SYNC_ID:
                assert self._proc.stdin is not None
                self._proc.stdin.flush()
        except (BrokenPipeError, ValueError):  # ValueError: stdin closed after an earlier failure
            self._proc.wait()
            raise can.CanOperationError(f"lcp-ecu exited with {self._proc.returncode}") from None
        if msg.arbitration_id == SIM_SYNC_ID and self._proc.poll() is not None:
            raise can.CanOperationError(f"lcp-ecu exited with {self._proc.returncode}")

    def _parse_records(self) -> None:
        buf = self._buf
        if not self._header_seen:
            if len(buf) < len(BIN_HEADER):
                return
            if buf[:len(BIN_HEADER)] != BIN_HEADER:
                raise can.CanOperationError(f"lcp-ecu's output is not a binary stream of version 1: {buf[:8]!r}")
            buf = buf[len(BIN_HEADER):]
            self._header_seen = True
        n = len(buf) // BIN_RECORD.size * BIN_RECORD.size
        for _t, fid, dlc, _flags, _res, data in BIN_RECORD.iter_unpack(buf[:n]):
            self._frames.append((fid, data[:dlc]))
        self._buf = buf[n:]

    def recv_frame(self, timeout: float | None = None) -> tuple[int, bytes] | None:
        """The next frame lcp-ecu sent as (id, payload), or None after timeout or at its
        end of stream (binary; candump: through recv)."""
        if not self.binary:
            m = self.recv(timeout)
            return None if m is None else (m.arbitration_id, bytes(m.data))
        frames = self._frames
        if frames:
            return frames.popleft()
        deadline = None if timeout is None else time.monotonic() + timeout
        while not frames:
            if self._eof:
                return None
            left = None if deadline is None else max(0.0, deadline - time.monotonic())
            ready, _, _ = select.select([self._fd], [], [], left)
            if not ready:
                return None
            chunk = os.read(self._fd, 1 << 16)
            if not chunk:
                self._eof = True
                continue
            self._buf += chunk
            self._parse_records()
        return frames.popleft()

    def _recv_internal(self, timeout: float | None) -> tuple[can.Message | None, bool]:
        if self.binary:
            fr = self.recv_frame(timeout)
            if fr is None:
                return None, False
            return can.Message(arbitration_id=fr[0], data=fr[1], is_extended_id=False), False
        deadline = None if timeout is None else time.monotonic() + timeout
        while not self._pending:
            if self._eof:
                return None, False
            left = None if deadline is None else max(0.0, deadline - time.monotonic())
            ready, _, _ = select.select([self._fd], [], [], left)
            if not ready:
                return None, False
            chunk = os.read(self._fd, 1 << 16)
            if not chunk:
                self._eof = True  # lcp-ecu closed its output: stay at end of stream
                if self._buf.strip():
                    self._parse(self._buf)
                self._buf = b""
                continue
            self._buf += chunk
            head, sep, self._buf = self._buf.rpartition(b"\n")
            if sep:
                self._parse(head)
        return self._pending.popleft(), False

    def shutdown(self) -> None:
        if self.binary and self._out and self._proc.poll() is None:
            try:
                self._write()  # frames after the last SIM_SYNC
            except can.CanOperationError:
                pass
        if self._proc.stdin and not self._proc.stdin.closed:
            try:
                self._proc.stdin.close()
            except BrokenPipeError:
                pass
        try:
            self._proc.wait(timeout=30)
        except subprocess.TimeoutExpired:
            self._proc.kill()
            self._proc.wait()
        self._stderr.join()
        self.stderr_text = self._stderr.text()
        self._proc.stdout.close() if self._proc.stdout else None
        super().shutdown()
