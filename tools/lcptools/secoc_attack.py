# SPDX-License-Identifier: Apache-2.0
"""A forging node for the SecOC attack tests (docs/secoc.md, "What it stops").

The forger sees every frame on the bus but has no key. It sends well-formed frames: the
right E2E CRC and the counter the receiver expects next, an LC_REQUEST asking for a lane
change (and, if asked, a HOST_MOTION with another speed), each either with no authenticator or with
one that carries a truncated freshness the receiver would take and a random MAC. Used as a loop.run
injector (stream transport) or as a second node on vcan0.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from typing import Any

from lcptools.dbc import data_id, database, decode_signals, protect
from lcptools.frames import FrameSource
from lcptools.secoc import AUTH_HOST, AUTH_REQ


def _msg(name: str):
    return database().get_message_by_name(name)


def forge(name: str, genuine: bytes, changes: dict[str, float]) -> tuple[int, bytes]:
    """A copy of a genuine frame with signals changed, the alive counter of the next
    frame and a correct CRC: what E2E alone accepts."""
    m = _msg(name)
    sig = decode_signals(m, genuine)
    sig.update(changes)
    payload = bytearray(m.encode(sig, strict=False))
    did = data_id(m)
    assert did is not None
    return m.frame_id, protect(did, (genuine[1] + 1) & 0x0F, bytes(payload))


@dataclass
class Forger:
    """loop.run injector. mac: "none" (forged frames alone) or "wrong" (each followed by an
    authenticator with the next freshness and a random MAC). direction: the lane change
    the forged LC_REQUEST asks for (1 left, 2 right)."""

    mac: str = "none"
    direction: int = 1
    #: also forge HOST_MOTION with this speed (None: only the request)
    speed_mps: float | None = None
    forged: int = field(default=0)

    def __call__(self, tick: int, frames: list[tuple[int, bytes]], src: FrameSource) -> list[tuple[int, bytes]]:
        by_id = {fid: data for fid, data in frames}
        ids = {n: _msg(n).frame_id for n in ("LC_REQUEST", "HOST_MOTION", AUTH_REQ, AUTH_HOST, "SIM_SYNC")}
        extra: list[tuple[int, bytes]] = []
        if ids["LC_REQUEST"] in by_id:
            extra.append(forge("LC_REQUEST", by_id[ids["LC_REQUEST"]], {"Direction": self.direction}))
            extra += self._auth(ids[AUTH_REQ], by_id.get(ids[AUTH_REQ]))
        if self.speed_mps is not None and ids["HOST_MOTION"] in by_id:
            extra.append(forge("HOST_MOTION", by_id[ids["HOST_MOTION"]], {"Speed": self.speed_mps}))
            extra += self._auth(ids[AUTH_HOST], by_id.get(ids[AUTH_HOST]))
        self.forged += sum(1 for fid, _ in extra if fid in (ids["LC_REQUEST"], ids["HOST_MOTION"]))
        # Interleaved before the tick's SIM_SYNC (the last frame), after the genuine frames.
        return frames[:-1] + extra + frames[-1:]

    def _auth(self, auth_id: int, genuine: bytes | None) -> list[tuple[int, bytes]]:
        if self.mac == "none":
            return []
        # The freshness the receiver takes next (one past the genuine cycle's): only the MAC is wrong.
        fresh = (int.from_bytes(genuine[:2], "little") + 1) & 0xFFFF if genuine is not None else 0
        return [(auth_id, fresh.to_bytes(2, "little") + os.urandom(6))]


class ForgingNode:
    """A second node on a SocketCAN bus (its own socket, its own thread): for every genuine
    LC_REQUEST it sees it sends a forged one asking for `direction`, and with mac="wrong"
    an SECOC_AUTH_REQ with the next freshness and a random MAC. `sent` counts the forged
    input frames. Use as a context manager around the run."""

    def __init__(self, iface: str, mac: str = "none", direction: int = 1) -> None:
        import can

        self._bus = can.Bus(interface="socketcan", channel=iface, receive_own_messages=False)
        self._forger = Forger(mac=mac, direction=direction)
        self._stop = False
        self.sent = 0
        self._thread: Any = None

    def __enter__(self) -> "ForgingNode":
        import threading

        self._thread = threading.Thread(target=self._run, name="forging-node", daemon=True)
        self._thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self._stop = True
        if self._thread is not None:
            self._thread.join(timeout=10)
        self._bus.shutdown()

    def _run(self) -> None:
        import can

        req = _msg("LC_REQUEST").frame_id
        auth = _msg(AUTH_REQ).frame_id
        last_auth: bytes | None = None
        while not self._stop:
            m = self._bus.recv(timeout=0.1)
            if m is None:
                continue
            if m.arbitration_id == auth:
                last_auth = bytes(m.data)
                continue
            if m.arbitration_id != req:
                continue
            out = [forge("LC_REQUEST", bytes(m.data), {"Direction": self._forger.direction})]
            if self._forger.mac == "wrong":
                out += self._forger._auth(auth, last_auth)
            for fid, data in out:
                try:
                    self._bus.send(can.Message(arbitration_id=fid, data=data, is_extended_id=False))
                except can.CanError:
                    continue
                if fid == req:
                    self.sent += 1
