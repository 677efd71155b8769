# SPDX-License-Identifier: Apache-2.0
"""A python-can bus over an `lcp-ecu --stream - --out -` subprocess.

The same simulator code runs over SocketCAN (`can.Bus(interface="socketcan")`) and
over this adapter: frames sent are written to the ECU's stdin as candump -l lines
(python-can's CanutilsLogWriter), frames received are read from its stdout
(CanutilsLogReader, in the caller's thread). Writes are flushed after each SIM_SYNC,
which is when the ECU ticks, so lockstep works over plain pipes and runs as fast as
both sides allow.
"""

from __future__ import annotations

import collections
import io
import os
import select
import subprocess
import time
from pathlib import Path
from typing import Any, TextIO, cast

import can

from lcptools.proc import StderrDrain

SIM_SYNC_ID = 0x100


class StreamBus(can.BusABC):
    def __init__(self, channel: Any = "lcp0", ecu: str | Path | None = None, config: str | Path | None = None,
                 ecu_args: list[str] | None = None, **kwargs: Any) -> None:
        from lcptools.paths import ecu_binary

        exe = str(ecu or ecu_binary())
        argv = [exe, "--stream", "-", "--out", "-", "--clock", "bus"]
        if config is not None:
            argv += ["--config", str(config)]
        argv += ecu_args or []  # e.g. --record-inputs FILE
        # Block-buffered pipes: the frames of a tick go out in one write at SIM_SYNC (a
        # line-buffered pipe costs lcp-ecu one wake-up per frame).
        self._proc = subprocess.Popen(argv, stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                      text=True, bufsize=-1)
        assert self._proc.stdin is not None and self._proc.stdout is not None
        self._writer = can.CanutilsLogWriter(cast(TextIO, self._proc.stdin), channel=str(channel))
        # Received frames are read in the caller's thread: select() on the pipe, complete
        # lines parsed by python-can's CanutilsLogReader (no reader thread, so no thread
        # hand-over per frame; lockstep waits on the answer of each tick).
        self._fd = self._proc.stdout.fileno()
        self._buf = b""
        self._pending: collections.deque[can.Message] = collections.deque()
        self._eof = False
        self._stderr = StderrDrain(self._proc.stderr)  # drained all along: a flood never blocks lcp-ecu
        self.channel_info = f"lcp-ecu stream ({exe})"
        self.stderr_text = ""
        super().__init__(channel=channel, **kwargs)

    def _parse(self, lines: bytes) -> None:
        for msg in can.CanutilsLogReader(io.StringIO(lines.decode("ascii", "replace") + "\n")):
            self._pending.append(msg)

    def send(self, msg: can.Message, timeout: float | None = None) -> None:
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

    def _recv_internal(self, timeout: float | None) -> tuple[can.Message | None, bool]:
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
