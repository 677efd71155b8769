# SPDX-License-Identifier: Apache-2.0
"""Input frames of one tick, built from a scene with the DBC's layouts and E2E
(lcptools.fastcodec: cantools' layouts and conversions, precomputed once).

Schedule (DBC cycle times, tick = 20 ms): HOST_MOTION and HOST_LANE every tick,
LC_REQUEST and the object list (OBJ_HEADER, then OBJ_A_kk / OBJ_B_kk per slot) every
5th tick, and SIM_SYNC last, so the ECU ticks after it has all inputs of the tick.
With a SecOC signer, each group's authenticator follows the group (docs/secoc.md).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

from lcptools.dbc import Encoder, every_ticks, object_slots
from lcptools.fastcodec import Packer
from lcptools.secoc import Signer

SIDES = {"none": 0, "left": 1, "right": 2}


@dataclass
class Host:
    speed: float = 25.0
    accel: float = 0.0
    yaw_rate: float = 0.0
    steer: float = 0.0
    lat_offset: float = 0.0
    heading: float = 0.0
    curvature: float = 0.0
    lane_width: float = 3.5
    lane_index: int = 1
    lane_count: int = 3


@dataclass
class Request:
    direction: int = 0
    has_end: int = 0
    dist_to_end: float = 0.0
    time_to_end: float = 0.0
    traffic_side: int = 0
    mandatory: int = 0
    lane_ends: int = 0


@dataclass
class Obj:
    id: int
    rel_s: float
    rel_d: float
    rel_vs: float = 0.0
    rel_vd: float = 0.0
    accel: float = 0.0
    length: float = 4.5
    width: float = 1.8
    #: heading relative to the lane direction (rad, left +): the sensor's yaw of the box
    heading: float = 0.0
    behaviour: int = 0


@dataclass
class FrameSource:
    enc: Encoder = field(default_factory=Encoder)
    obj_cycle: int = 0
    slow_every: int = field(default_factory=lambda: every_ticks("OBJ_HEADER"))

    def __post_init__(self) -> None:
        # Precomputed layouts (lcptools.fastcodec): the same bytes as Encoder.encode,
        # sharing its counters and saturation counts.
        self._packers: list[Packer] = []

        def p(m: str, *names: str) -> Callable[..., tuple[int, bytes]]:
            self._packers.append(Packer(self.enc, m, names))
            return self._packers[-1].pack

        self._motion = p("HOST_MOTION", "Speed", "Accel", "YawRate", "SteerAngle")
        self._lane = p("HOST_LANE", "LatOffset", "HeadingErr", "Curvature", "LaneWidth", "LaneIndex", "LaneCount")
        self._request = p("LC_REQUEST", "Direction", "HasEnd", "TrafficSide", "DistToEnd", "TimeToEnd", "Mandatory",
                          "LaneEnds")
        self._header = p("OBJ_HEADER", "Cycle", "Count")
        self._obj_a = [p(f"OBJ_A_{k:02d}", "Id", "RelS", "RelD", "RelVs", "Behaviour") for k in range(object_slots())]
        self._obj_b = [p(f"OBJ_B_{k:02d}", "Id", "RelVd", "Accel", "Length", "Width", "Heading")
                       for k in range(object_slots())]
        self._sync = p("SIM_SYNC", "Tick")
        # tick_values' layout indices (into packers())
        n = object_slots()
        self._i_obj_a, self._i_obj_b = 4, 4 + n
        self._seqs: dict[int, tuple[int, ...]] = {-1: (0, 1, 4 + 2 * n)}

    def packers(self) -> list[Packer]:
        """The message packers, in the order of tick_values' layout indices."""
        return list(self._packers)

    def host_frames(self, h: Host) -> list[tuple[int, bytes]]:
        return [self._motion(h.speed, h.accel, h.yaw_rate, h.steer),
                self._lane(h.lat_offset, h.heading, h.curvature, h.lane_width, h.lane_index, h.lane_count)]

    def request_frame(self, r: Request) -> tuple[int, bytes]:
        return self._request(r.direction, r.has_end, r.traffic_side, r.dist_to_end, r.time_to_end, r.mandatory,
                             r.lane_ends)

    #: Object lists longer than the bus has slots: how often, and how many objects were cut
    #: (the nearest are kept: the world sorts them by distance). Reported by the run summary.
    overflows: int = 0
    objects_cut: int = 0
    #: With a signer (lcptools.secoc.Signer), every cycle gets its SecOC authenticators.
    signer: Signer | None = None

    def object_frames(self, objs: list[Obj]) -> list[tuple[int, bytes]]:
        if len(objs) > object_slots():
            self.overflows += 1
            self.objects_cut += len(objs) - object_slots()
            objs = objs[:object_slots()]
        out = [self._header(self.obj_cycle & 0xFF, len(objs))]
        self.obj_cycle += 1
        append = out.append
        for pack_a, pack_b, o in zip(self._obj_a, self._obj_b, objs):  # slot k: OBJ_A_kk, OBJ_B_kk
            oid = o.id & 0xFF
            append(pack_a(oid, o.rel_s, o.rel_d, o.rel_vs, o.behaviour))
            append(pack_b(oid, o.rel_vd, o.accel, o.length, o.width, o.heading))
        return out

    def sync_frame(self, tick: int) -> tuple[int, bytes]:
        return self._sync(tick)

    def tick_values(self, tick: int, host: Host, req: Request, objs: list[Obj]) -> tuple[tuple[int, ...], list[float]]:
        """tick_frames (without a signer) as the frames' layouts (indices into packers())
        and their signal values in order, for a bus that packs them itself
        (lcptools.inproc.InprocBus.send_values): the same frames, and the object cycle
        and overflow counts kept alike."""
        vals = [host.speed, host.accel, host.yaw_rate, host.steer,
                host.lat_offset, host.heading, host.curvature, host.lane_width, host.lane_index, host.lane_count]
        if tick % self.slow_every != 0:
            vals.append(tick)
            return self._seqs[-1], vals
        slots = object_slots()
        if len(objs) > slots:
            self.overflows += 1
            self.objects_cut += len(objs) - slots
            objs = objs[:slots]
        vals += [req.direction, req.has_end, req.traffic_side, req.dist_to_end, req.time_to_end, req.mandatory,
                 req.lane_ends, self.obj_cycle & 0xFF, len(objs)]
        self.obj_cycle += 1
        for o in objs:
            oid = o.id & 0xFF
            vals += [oid, o.rel_s, o.rel_d, o.rel_vs, o.behaviour, oid, o.rel_vd, o.accel, o.length, o.width, o.heading]
        vals.append(tick)
        seq = self._seqs.get(len(objs))
        if seq is None:
            a, b = self._i_obj_a, self._i_obj_b
            seq = self._seqs[len(objs)] = (0, 1, 2, 3) + tuple(i for k in range(len(objs)) for i in (a + k, b + k)) \
                + (self._seqs[-1][2],)
        return seq, vals

    def tick_frames(self, tick: int, host: Host, req: Request, objs: list[Obj], *,
                    send_objects: bool = True) -> list[tuple[int, bytes]]:
        """All frames due at `tick` (SIM_SYNC last)."""
        frames = self.host_frames(host)
        if tick % self.slow_every == 0:
            frames.append(self.request_frame(req))
            if send_objects:
                frames += self.object_frames(objs)
        frames.append(self.sync_frame(tick))
        return self.signer.sign(tick, frames) if self.signer is not None else frames
