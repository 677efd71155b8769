# SPDX-License-Identifier: Apache-2.0
"""Sensor faults injected into the frames a bridge sends to lcp-ecu (SUMO world files'
`faults:` block, docs/faults.md).

    faults:
      objects_lost: {rate_per_s: 0.05, duration_s: 0.3}   # object-list frames dropped
      lane_lost: {rate_per_s: 0.05, duration_s: 0.3}      # HOST_LANE frames dropped (lane-signal loss)
      motion_lost: {rate_per_s: 0.0, duration_s: 0.2}     # HOST_MOTION frames dropped
      ghosts: {rate_per_s: 0.05, cycles: 3}               # a ghost car in a lane beside the host
      objects_delay_s: 0.1                                # the object list arrives this late (0..0.3)

Events start at random ticks (a Poisson process per kind, rate_per_s, seeded by the
episode's seed), so a sweep's episodes are reproducible. Every key is optional; unknown
keys are errors.
"""

from __future__ import annotations

import random
from dataclasses import dataclass
from typing import Any, Mapping, cast

from lcptools.dbc import data_id, database, protect
from lcptools.frames import FrameSource

Frames = list[tuple[int, bytes]]
TICK_S = 0.02
KINDS = {"objects_lost": ("OBJ_",), "lane_lost": ("HOST_LANE",), "motion_lost": ("HOST_MOTION",)}
KEYS = set(KINDS) | {"ghosts", "objects_delay_s"}


class FaultSpecError(ValueError):
    """A bad `faults:` block: names the field."""


@dataclass(frozen=True)
class FaultSpec:
    lost: tuple[tuple[str, float, float], ...] = ()  # (kind, rate_per_s, duration_s)
    ghost_rate_per_s: float = 0.0
    ghost_cycles: int = 3
    objects_delay_s: float = 0.0

    @property
    def empty(self) -> bool:
        return not any(r > 0 for _, r, _ in self.lost) and self.ghost_rate_per_s <= 0 and self.objects_delay_s <= 0


def _num(d: dict, key: str, where: str, default: float, lo: float, hi: float) -> float:
    v = d.get(key, default)
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not lo <= float(v) <= hi:
        raise FaultSpecError(f"{where}.{key}: expected a number in [{lo:g}, {hi:g}], got {v!r}")
    return float(v)


def parse(data: Any, where: str = "faults") -> FaultSpec:
    if data is None:
        return FaultSpec()
    if not isinstance(data, dict):
        raise FaultSpecError(f"{where}: expected a mapping, got {data!r}")
    unknown = set(data) - KEYS
    if unknown:
        raise FaultSpecError(f"{where}: unknown key {sorted(unknown)[0]!r} (known: {', '.join(sorted(KEYS))})")
    lost = []
    for kind in KINDS:
        if kind in data:
            d = data[kind]
            if not isinstance(d, dict) or set(d) - {"rate_per_s", "duration_s"}:
                raise FaultSpecError(f"{where}.{kind}: expected {{rate_per_s, duration_s}}, got {d!r}")
            lost.append((kind, _num(d, "rate_per_s", f"{where}.{kind}", 0.0, 0.0, 5.0),
                         _num(d, "duration_s", f"{where}.{kind}", 0.2, 0.02, 5.0)))
    g = data.get("ghosts", {})
    if not isinstance(g, dict) or set(g) - {"rate_per_s", "cycles"}:
        raise FaultSpecError(f"{where}.ghosts: expected {{rate_per_s, cycles}}, got {g!r}")
    cycles = _num(g, "cycles", f"{where}.ghosts", 3, 1, 5)
    return FaultSpec(lost=tuple(lost), ghost_rate_per_s=_num(g, "rate_per_s", f"{where}.ghosts", 0.0, 0.0, 5.0),
                     ghost_cycles=int(cycles), objects_delay_s=_num(data, "objects_delay_s", where, 0.0, 0.0, 0.3))


def _ids(prefixes: tuple[str, ...]) -> set[int]:
    return {m.frame_id for m in database().messages if m.name.startswith(prefixes)}


class Injector:
    """Applies a FaultSpec to each tick's frames (call it as inject(k, frames, src));
    counts what it did in .counts."""

    def __init__(self, spec: FaultSpec, seed: int, counts: dict[str, Any] | None = None) -> None:
        self.spec = spec
        self.rng = random.Random(seed * 7919 + 17)
        self.until: dict[str, int] = {}
        self.ids = {kind: _ids(p) for kind, p in KINDS.items()}
        self.obj_ids = _ids(("OBJ_",))
        self.header = database().get_message_by_name("OBJ_HEADER")
        self.queue: list[tuple[int, Frames]] = []
        self.ghost_left = 0
        self.counts: dict[str, Any] = counts if counts is not None else {}

    def _count(self, key: str) -> None:
        key = f"injected {key}"
        self.counts[key] = self.counts.get(key, 0) + 1

    def _ghost(self, fr: Frames, src: FrameSource) -> Frames:
        out: Frames = []
        for i, d in fr:
            if i == self.header.frame_id:
                sig: dict[str, Any] = dict(cast(Mapping[str, Any], self.header.decode(d, decode_choices=False)))
                n = int(sig["Count"])
                if n >= 32:
                    return fr
                sig["Count"] = n + 1
                out.append((i, protect(data_id(self.header) or 0, d[1] & 0x0F,
                                       bytes(self.header.encode(sig)).ljust(8, b"\0"))))
                rel_d = self.rng.choice((3.5, -3.5))
                rel_s = self.rng.uniform(-20.0, 20.0)
                out.append(src.enc.encode(f"OBJ_A_{n:02d}", {"Id": 250, "RelS": rel_s, "RelD": rel_d,
                                                            "RelVs": 0.0, "Behaviour": 0}))
                out.append(src.enc.encode(f"OBJ_B_{n:02d}", {"Id": 250, "RelVd": 0.0, "Accel": 0.0, "Length": 4.5,
                                                            "Width": 1.8, "Heading": 0.0}))
            else:
                out.append((i, d))
        return out

    def __call__(self, k: int, fr: Frames, src: FrameSource) -> Frames:
        sp = self.spec
        for kind, rate, dur in sp.lost:
            if rate > 0 and self.until.get(kind, -1) < k and self.rng.random() < rate * TICK_S:
                self.until[kind] = k + max(1, int(round(dur / TICK_S))) - 1
                self._count(f"{kind} events")
            if self.until.get(kind, -1) >= k:
                fr = [f for f in fr if f[0] not in self.ids[kind]]
        has_list = any(i == self.header.frame_id for i, _ in fr)
        if sp.ghost_rate_per_s > 0 and self.ghost_left == 0 and self.rng.random() < sp.ghost_rate_per_s * TICK_S:
            self.ghost_left = sp.ghost_cycles
            self._count("ghost events")
        if self.ghost_left > 0 and has_list:
            fr = self._ghost(fr, src)
            self.ghost_left -= 1
        if sp.objects_delay_s > 0:
            ticks = int(round(sp.objects_delay_s / TICK_S))
            self.queue.append((k + ticks, [x for x in fr if x[0] in self.obj_ids]))
            due = [x for t, xs in self.queue if t <= k for x in xs]
            self.queue[:] = [(t, xs) for t, xs in self.queue if t > k]
            rest = [x for x in fr if x[0] not in self.obj_ids]
            fr = rest[:-1] + due + rest[-1:]  # SIM_SYNC stays last
        return fr
