# SPDX-License-Identifier: Apache-2.0
"""What a run leaves beside its metrics: every frame on the bus (in simulation time) and
the per-tick series.

`RecordingBus` wraps the bus a tool talks to lcp-ecu over (SocketCAN, StreamBus, or the
SUMO bridge's SocketCAN wrapper) and keeps each frame sent and received. A frame's time
is the simulation time of its tick: a sent frame carries it as its timestamp (the tools
stamp every frame with k * dt), a received one gets the time of the last frame sent
(lcp-ecu answers within the tick). So the log is the same on every transport and every
machine, and it lines up with the per-tick rows.
"""

from __future__ import annotations

import csv
import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Iterable, TextIO, cast

import can

from lcptools import jsonio


@dataclass(frozen=True)
class Frame:
    t_s: float  # simulation time of the tick
    tx: bool  # sent by the tool (True) or by lcp-ecu (False)
    frame_id: int
    data: bytes


class RecordingBus(can.BusABC):
    """A bus that forwards to `inner` and keeps every frame (see the module doc), and
    hands each to `on_frame` if given (a live view). Any other attribute (stderr_text,
    channel_info) is the inner bus's."""

    def __init__(self, inner: Any, on_frame: Callable[[Frame], None] | None = None) -> None:
        self.inner = inner
        self.frames: list[Frame] = []
        self.on_frame = on_frame
        self._t_s = 0.0
        super().__init__(channel=getattr(inner, "channel", "lcp"))

    def _keep(self, fr: Frame) -> None:
        self.frames.append(fr)
        if self.on_frame is not None:
            self.on_frame(fr)

    def send(self, msg: can.Message, timeout: float | None = None) -> None:
        self._t_s = float(msg.timestamp)
        self._keep(Frame(self._t_s, True, msg.arbitration_id, bytes(msg.data)))
        self.inner.send(msg, timeout=timeout)

    def send_frames(self, frames: list[tuple[int, bytes]], t_s: float) -> None:
        """A tick's frames (id, payload) stamped t_s, through the inner bus's send_frames
        when it has one (StreamBus), else one can.Message each."""
        self._t_s = t_s
        for fid, data in frames:
            self._keep(Frame(t_s, True, fid, data))
        if hasattr(self.inner, "send_frames"):
            self.inner.send_frames(frames, t_s)
        else:
            for fid, data in frames:
                self.inner.send(can.Message(arbitration_id=fid, data=data, is_extended_id=False, timestamp=t_s))

    def recv_frame(self, timeout: float | None = None) -> tuple[int, bytes] | None:
        """The next received frame as (id, payload) (the inner bus's recv_frame if it has one)."""
        if hasattr(self.inner, "recv_frame"):
            fr = self.inner.recv_frame(timeout)
        else:
            m = self.inner.recv(timeout=timeout)
            fr = None if m is None else (m.arbitration_id, bytes(m.data))
        if fr is not None:
            self._keep(Frame(self._t_s, False, fr[0], fr[1]))
        return fr

    def recv(self, timeout: float | None = None) -> can.Message | None:
        m = self.inner.recv(timeout=timeout)
        if m is not None:
            self._keep(Frame(self._t_s, False, m.arbitration_id, bytes(m.data)))
        return m

    def _recv_internal(self, timeout: float | None) -> tuple[can.Message | None, bool]:
        return self.recv(timeout), True

    def shutdown(self) -> None:
        if not getattr(self.inner, "_is_shutdown", False):
            self.inner.shutdown()
        super().shutdown()

    def __getattr__(self, name: str) -> Any:
        if name == "inner":
            raise AttributeError(name)
        return getattr(self.inner, name)


def write_candump(frames: Iterable[Frame], path: Path, channel: str = "vcan0") -> Path:
    """The frames as a candump -l log (python-can's writer; T = sent by the tool, R = by lcp-ecu)."""
    with path.open("w") as f:
        w = can.CanutilsLogWriter(cast(TextIO, f), channel=channel)
        for fr in frames:
            w.on_message_received(can.Message(arbitration_id=fr.frame_id, data=fr.data, is_extended_id=False,
                                              timestamp=fr.t_s, is_rx=not fr.tx))
    return path


def _cell(v: Any) -> Any:
    if isinstance(v, float):
        return "" if math.isnan(v) else repr(v)
    if isinstance(v, (list, tuple, dict)):
        return jsonio.dumps(v)
    return v


def write_csv(rows: list[dict[str, Any]], path: Path) -> Path:
    """One line per tick; list columns (neighbours, pattern, scores) as JSON."""
    cols: list[str] = []
    for r in rows[:1]:
        cols = list(r)
    with path.open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=cols, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: _cell(r.get(k)) for k in cols})
    return path
