# SPDX-License-Identifier: Apache-2.0
"""SecOC-style authentication of the input frames, the sender's side (docs/secoc.md).

Per input cycle one authenticator frame follows the cycle's frames: SECOC_AUTH_HOST after
HOST_MOTION and HOST_LANE, SECOC_AUTH_REQ after LC_REQUEST, SECOC_AUTH_OBJ after the
object list. It carries the low 16 bits of the freshness counter (the cycle number of
the trip) and the first 6 bytes of AES-128-CMAC over

    data id (2 bytes, big-endian)
    | per frame of the cycle, in order: frame id (2 bytes, big-endian) | its 8 bytes
    | freshness value (8 bytes, big-endian): trip << 24 | cycle counter (24 bits).

SECOC_SYNC (first, and every second) carries the trip and counter bits 8..23 with the
first 4 bytes of the CMAC over its data id and freshness trip << 24 | bits 8..23 << 8.
The CMAC is `cryptography`'s (OpenSSL); firmware_sim/secoc.c checks it with mbedTLS.
"""

from __future__ import annotations

import fcntl
import hashlib
import os
import stat
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from cryptography.hazmat.primitives.ciphers import algorithms
from cryptography.hazmat.primitives.cmac import CMAC

from lcptools.dbc import database, every_ticks

KEY_BYTES = 16
MAC_BYTES = 6
SYNC_MAC_BYTES = 4
COUNTER_BITS = 24
#: The receiver's acceptance window (cycles), as firmware_sim/secoc.h.
WINDOW = 512

#: Which authenticator covers which input frame (by name).
AUTH_HOST, AUTH_REQ, AUTH_OBJ, SYNC = "SECOC_AUTH_HOST", "SECOC_AUTH_REQ", "SECOC_AUTH_OBJ", "SECOC_SYNC"


class SecocError(ValueError):
    """A bad key file or an exhausted trip counter: a one-line message, never the key."""


def load_key(path: str | Path) -> bytes:
    """The 128-bit key of a key file: one line of 32 hex digits, a regular file that gives
    group and others no access (chmod 600), as lcp-ecu requires."""
    p = Path(path)
    try:
        fd = os.open(p, os.O_RDONLY | os.O_CLOEXEC)
    except OSError as e:
        raise SecocError(f"secoc key {p}: cannot open: {e.strerror}") from None
    try:
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode):
            raise SecocError(f"secoc key {p}: not a regular file")
        if st.st_mode & 0o077:
            raise SecocError(f"secoc key {p}: mode {stat.S_IMODE(st.st_mode):04o} gives group or others access; "
                             f"chmod 600 it")
        raw = os.read(fd, 40)
    finally:
        os.close(fd)
    text = raw[:-1] if raw.endswith(b"\n") else raw
    text = text[:-1] if text.endswith(b"\r") else text
    if len(text) != 2 * KEY_BYTES or any(c not in b"0123456789abcdefABCDEF" for c in text):
        raise SecocError(f"secoc key {p}: must hold one line of 32 hex digits (a 128-bit key)")
    return bytes.fromhex(text.decode("ascii"))


def write_key(path: str | Path, key: bytes | None = None) -> Path:
    """Create a key file (mode 600) with key or 16 random bytes; an existing file is kept
    (SecocError)."""
    p = Path(path)
    k = key if key is not None else os.urandom(KEY_BYTES)
    if len(k) != KEY_BYTES:
        raise SecocError("a SecOC key has 16 bytes")
    p.parent.mkdir(parents=True, exist_ok=True)
    try:
        fd = os.open(p, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600)
    except FileExistsError:
        raise SecocError(f"secoc key {p}: exists; not overwritten") from None
    with os.fdopen(fd, "w") as f:
        f.write(k.hex() + "\n")
    return p


def cmac(key: bytes, data: bytes) -> bytes:
    """AES-128-CMAC (RFC 4493), 16 bytes."""
    c = CMAC(algorithms.AES(key))
    c.update(data)
    return c.finalize()


def freshness(trip: int, counter: int) -> int:
    return (trip << COUNTER_BITS) | (counter & ((1 << COUNTER_BITS) - 1))


def mac_input(data_id: int, frames: list[tuple[int, bytes]], fv: int) -> bytes:
    out = bytearray(data_id.to_bytes(2, "big"))
    for fid, data in frames:
        out += fid.to_bytes(2, "big") + bytes(data)
    return bytes(out + fv.to_bytes(8, "big"))


def _data_id(name: str) -> int:
    m = database().get_message_by_name(name)
    return int(m.dbc.attributes["LcpSecOCDataId"].value) if m.dbc else 0


def group_of(frame_id: int) -> str | None:
    """The authenticator that covers an input frame, or None (not an authenticated input)."""
    return _groups().get(frame_id)


def _groups() -> dict[int, str]:
    global _GROUPS
    if not _GROUPS:
        db = database()
        for m in db.messages:
            if m.name in ("HOST_MOTION", "HOST_LANE"):
                _GROUPS[m.frame_id] = AUTH_HOST
            elif m.name == "LC_REQUEST":
                _GROUPS[m.frame_id] = AUTH_REQ
            elif m.name == "OBJ_HEADER" or m.name.startswith(("OBJ_A_", "OBJ_B_")):
                _GROUPS[m.frame_id] = AUTH_OBJ
    return _GROUPS


_GROUPS: dict[int, str] = {}


def trip_file(key: bytes) -> Path:
    """Where this sender keeps the last trip it used with a key (named by a hash of it)."""
    base = Path(os.environ.get("LCP_SECOC_STATE_DIR") or Path.home() / ".local" / "state" / "lcp")
    return base / f"secoc-trip-{hashlib.sha256(b'lcp-secoc-trip' + key).hexdigest()[:16]}"


def next_trip(key: bytes) -> int:
    """A new trip number for key: one more than the last one used here (kept in
    trip_file(key), under a lock, so parallel senders get different trips)."""
    f = trip_file(key)
    f.parent.mkdir(parents=True, exist_ok=True)
    with open(f, "a+") as fh:
        try:
            fcntl.flock(fh, fcntl.LOCK_EX)
        except OSError:
            pass  # a file system without locks: still monotonic for one sender
        fh.seek(0)
        text = fh.read().strip()
        last = int(text) if text.isdigit() else 0
        trip = last + 1
        if trip > 0xFFFF:
            raise SecocError(f"the trip counter of this key is exhausted ({f}); provision a new key")
        fh.seek(0)
        fh.truncate()
        fh.write(f"{trip}\n")
        fh.flush()
        os.fsync(fh.fileno())
    return trip


def add_secoc_argument(p: Any) -> None:
    """--secoc-key FILE: the option of every command that sends input frames."""
    p.add_argument("--secoc-key", metavar="FILE", default=None,
                   help="authenticate the input frames with this key file (32 hex digits on one line, "
                   "mode 600); lcp-ecu gets it as secoc.key_file and then requires authentication "
                   "(docs/secoc.md)")


def key_ok(prog: str, path: str | None) -> bool:
    """Check a --secoc-key before anything runs: False after a one-line message."""
    if path is None:
        return True
    try:
        load_key(path)
    except SecocError as e:
        print(f"{prog}: {e}", file=sys.stderr)
        return False
    return True


@dataclass
class Signer:
    """Adds the authenticator frames (and SECOC_SYNC) to the frames of each cycle."""

    key: bytes
    trip: int
    sync_every: int = field(default_factory=lambda: every_ticks(SYNC))
    frames_signed: int = 0

    def __post_init__(self) -> None:
        if len(self.key) != KEY_BYTES:
            raise SecocError("a SecOC key has 16 bytes")
        if not 1 <= self.trip <= 0xFFFF:
            raise SecocError(f"trip {self.trip} is outside 1..65535")
        db = database()
        self._ids = {n: db.get_message_by_name(n).frame_id for n in (AUTH_HOST, AUTH_REQ, AUTH_OBJ, SYNC)}
        self._dids = {n: _data_id(n) for n in self._ids}

    @classmethod
    def from_file(cls, path: str | Path, trip: int | None = None) -> "Signer":
        key = load_key(path)
        return cls(key=key, trip=next_trip(key) if trip is None else trip)

    def auth_frame(self, name: str, frames: list[tuple[int, bytes]], counter: int) -> tuple[int, bytes]:
        if counter >= 1 << COUNTER_BITS:
            raise SecocError("the cycle counter of this trip is exhausted; start a new trip")
        fv = freshness(self.trip, counter)
        mac = cmac(self.key, mac_input(self._dids[name], frames, fv))[:MAC_BYTES]
        return self._ids[name], (counter & 0xFFFF).to_bytes(2, "little") + mac

    def sync_frame(self, counter: int) -> tuple[int, bytes]:
        hi = (counter >> 8) & 0xFFFF
        fv = (self.trip << COUNTER_BITS) | (hi << 8)
        mac = cmac(self.key, mac_input(self._dids[SYNC], [], fv))[:SYNC_MAC_BYTES]
        return self._ids[SYNC], self.trip.to_bytes(2, "little") + hi.to_bytes(2, "little") + mac

    def sign(self, counter: int, frames: list[tuple[int, bytes]]) -> list[tuple[int, bytes]]:
        """The frames of cycle `counter` with each group's authenticator right after the
        group's last frame (SIM_SYNC stays last), and SECOC_SYNC first every sync_every
        cycles."""
        groups: dict[str, list[tuple[int, bytes]]] = {}
        last: dict[str, int] = {}
        for i, (fid, data) in enumerate(frames):
            g = group_of(fid)
            if g is not None:
                groups.setdefault(g, []).append((fid, data))
                last[g] = i
        after: dict[int, list[str]] = {}
        for g, i in last.items():
            after.setdefault(i, []).append(g)
        out: list[tuple[int, bytes]] = [self.sync_frame(counter)] if counter % self.sync_every == 0 else []
        for i, f in enumerate(frames):
            out.append(f)
            for g in after.get(i, []):
                out.append(self.auth_frame(g, groups[g], counter))
        self.frames_signed += len(frames)
        return out


@dataclass
class Verifier:
    """The receiver's rules (firmware_sim/secoc.c) for a bus monitor: feed every frame in
    bus order; counts cycles that verified and that failed (missing, wrong or stale
    authenticator), and syncs. Used by `lcp record --secoc-key`."""

    key: bytes
    cycles_ok: int = 0
    cycles_failed: int = 0
    auth_rejected: int = 0
    syncs: int = 0
    trip: int = 0

    def __post_init__(self) -> None:
        db = database()
        self._auth = {db.get_message_by_name(n).frame_id: n for n in (AUTH_HOST, AUTH_REQ, AUTH_OBJ)}
        self._sync_id = db.get_message_by_name(SYNC).frame_id
        self._sim_sync = db.get_message_by_name("SIM_SYNC").frame_id
        self._header = db.get_message_by_name("OBJ_HEADER").frame_id
        self._held: dict[str, list[tuple[int, bytes]]] = {n: [] for n in self._auth.values()}
        self._last: dict[str, int | None] = {n: None for n in self._auth.values()}

    def _fail(self, g: str) -> None:
        if self._held[g]:
            self.cycles_failed += 1
        self._held[g] = []

    def frame(self, fid: int, data: bytes) -> None:
        if fid == self._sync_id and len(data) == 8:
            trip, hi = int.from_bytes(data[0:2], "little"), int.from_bytes(data[2:4], "little")
            fv = (trip << COUNTER_BITS) | (hi << 8)
            if trip == 0 or trip < self.trip or cmac(self.key, mac_input(_data_id(SYNC), [], fv))[:4] != data[4:8]:
                self.auth_rejected += 1
                return
            self.syncs += 1
            self.trip = trip
            for g, last in self._last.items():
                if last is None or last < fv - 1:
                    self._last[g] = fv - 1
            return
        if fid in self._auth and len(data) == 8:
            g = self._auth[fid]
            last = self._last[g]
            if not self._held[g] or last is None:
                self.auth_rejected += 1
                return
            low = int.from_bytes(data[0:2], "little")
            fv = (last & ~0xFFFF) | low
            fv = fv + 0x10000 if fv <= last else fv
            if fv - last > WINDOW or cmac(self.key, mac_input(_data_id(g), self._held[g], fv))[:MAC_BYTES] != data[2:8]:
                self.auth_rejected += 1
                return
            self._last[g] = fv
            self.cycles_ok += 1
            self._held[g] = []
            return
        grp = group_of(fid)
        if grp is not None and len(data) == 8:
            if any(f == fid for f, _ in self._held[grp]) or (fid == self._header and self._held[grp]):
                self._fail(grp)
            self._held[grp].append((fid, bytes(data)))
        elif fid == self._sim_sync:
            for name in self._held:
                self._fail(name)

    def summary(self) -> str:
        return (f"secoc: {self.cycles_ok} cycles authenticated, {self.cycles_failed} failed, "
                f"{self.auth_rejected} authenticators rejected, {self.syncs} syncs (trip {self.trip})")
