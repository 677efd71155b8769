# SPDX-License-Identifier: Apache-2.0
"""One human event as lcp inputs, tick by tick (what `lcp human` sends lcp-ecu).

Frames of the road (README of the data): s along a fixed straight reference line, d to
its left; lane centres are not at constant d. lcp's inputs are lane-relative, so:

- host: speed and acceleration from the ego's smoothed speed; lane = its lane label at
  that sample (0 = rightmost, as lcp's LaneIndex); lateral offset = smoothed d minus that
  lane's centre at the ego's s; heading error = atan(lateral speed relative to the origin
  lane's centre line / speed); yaw rate = its rate of change plus speed x road curvature;
  road curvature = the origin lane centre's second derivative (clamped to the DBC range);
  lane width of the host's lane at its s.
- objects: every other vehicle recorded at that time, centre to centre: rel_s = s - s_ego,
  rel_d = (d - c(s)) - (d_ego - c(s_ego)) with c the origin lane's centre line (so two
  vehicles in one lane are at rel_d ~ 0 whatever the reference line does), speeds and
  lateral speeds relative to the ego's, their box; nearest first, within the bus ranges.
- request: the event's direction, no lane end (the data has no route: has_end 0).

Ticks are 20 ms; 10 Hz samples are interpolated linearly. Vehicles appear and disappear
where the recording does (README: windows are clipped).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from lcptools.frames import Host, Obj, Request, SIDES
from lcptools.human.events import Event

#: DBC ranges of the inputs (dbc/lcp.dbc): objects beyond them are not on the bus.
REL_S_MAX_M = 200.0
REL_D_MAX_M = 19.9
CURVATURE_MAX_1PM = 0.0199
HEADING_MAX_RAD = 0.49


@dataclass
class TickInputs:
    t: float
    host: Host
    objects: list[Obj]
    host_lane: int
    #: ego lateral position towards the target, from the origin lane centre [m]
    lat_m: float


def lateral_from_origin(ev: Event, t: float) -> tuple[float, float]:
    """(ego lateral offset from the origin lane centre towards the target [m], its rate [m/s]),
    from the smoothed track (the path `lcp human` compares with lcp's plan)."""
    e = ev.ego
    s = e.at(t, e.s)
    d = e.at(t, e.d_sm)
    vd = e.at(t, e.vd_sm)
    v = e.at(t, e.v_sm)
    c = ev.lanes.centre_at(ev.from_lane, s)
    slope = ev.lanes.slope_at(ev.from_lane, s)
    return ev.sign * (d - c), ev.sign * (vd - slope * v)


def raw_lateral(ev: Event, t: float) -> float:
    """The ego's raw (unsmoothed) lateral offset from the origin lane centre towards the target [m]."""
    e = ev.ego
    s = e.at(t, e.s)
    return ev.sign * (e.at(t, e.d) - ev.lanes.centre_at(ev.from_lane, s))


def _host(ev: Event, t: float, dt: float) -> tuple[Host, int]:
    e = ev.ego
    s = e.at(t, e.s)
    lane = e.lane_at(t)
    if lane < 0 or not ev.lanes.has(lane):
        lane = ev.from_lane if t < 0.0 else ev.to_lane
    v = max(0.0, e.at(t, e.v_sm))
    a = e.at(t, e.a_sm)

    def heading(tt: float) -> float:
        ss = e.at(tt, e.s)
        vv = max(0.5, e.at(tt, e.v_sm))
        vd_rel = e.at(tt, e.vd_sm) - ev.lanes.slope_at(lane, ss) * e.at(tt, e.v_sm)
        return math.atan2(vd_rel, vv)

    psi = heading(t)
    kappa_road = max(-CURVATURE_MAX_1PM, min(CURVATURE_MAX_1PM, ev.lanes.curvature_at(lane, s)))
    yaw = (heading(t + dt) - heading(t - dt)) / (2.0 * dt) + v * kappa_road
    lat = e.at(t, e.d_sm) - ev.lanes.centre_at(lane, s)
    host = Host(speed=v, accel=a, yaw_rate=yaw, steer=0.0, lat_offset=lat,
                heading=max(-HEADING_MAX_RAD, min(HEADING_MAX_RAD, psi)), curvature=kappa_road,
                lane_width=ev.lanes.width_at(lane, s), lane_index=lane, lane_count=int(ev.meta["n_lanes"]))
    return host, lane


def tick_inputs(ev: Event, t: float, dt: float = 0.02, with_objects: bool = True) -> TickInputs:
    host, lane = _host(ev, t, dt)
    e = ev.ego
    s0 = e.at(t, e.s)
    c = ev.lanes
    ref = ev.from_lane
    q0 = e.at(t, e.d_sm) - c.centre_at(ref, s0)
    v0 = e.at(t, e.v_sm)
    qd0 = e.at(t, e.vd_sm) - c.slope_at(ref, s0) * v0
    objs: list[Obj] = []
    if with_objects:
        for tr in ev.tracks.values():
            if tr.is_ego or not tr.present(t):
                continue
            s = tr.at(t, tr.s)
            v = tr.at(t, tr.v_sm)
            q = tr.at(t, tr.d_sm) - c.centre_at(ref, s)
            qd = tr.at(t, tr.vd_sm) - c.slope_at(ref, s) * v
            rel_s, rel_d = s - s0, q - q0
            if abs(rel_s) > REL_S_MAX_M or abs(rel_d) > REL_D_MAX_M:
                continue
            objs.append(Obj(id=tr.vehicle_id & 0xFF, rel_s=rel_s, rel_d=rel_d, rel_vs=v - v0,
                            rel_vd=max(-9.9, min(9.9, qd - qd0)), accel=max(-14.9, min(14.9, tr.at(t, tr.a_sm))),
                            length=min(30.0, max(0.5, tr.length_m)), width=min(4.0, max(0.3, tr.width_m)),
                            heading=math.atan2(qd, v) if v > 1.0 else 0.0))
        objs.sort(key=lambda o: abs(o.rel_s))
    lat, _ = lateral_from_origin(ev, t)
    return TickInputs(t=t, host=host, objects=objs, host_lane=lane, lat_m=lat)


def request(ev: Event, active: bool) -> Request:
    return Request(direction=SIDES[ev.direction] if active else 0, has_end=0)


def window(ev: Event) -> tuple[float, float]:
    """First and last time [s] every tick can be built (the ego's recorded span)."""
    e = ev.ego
    return float(e.t[0]), float(e.t[-1])


def ticks(ev: Event, dt: float = 0.02) -> np.ndarray:
    t0, t1 = window(ev)
    n = int(math.floor((t1 - t0) / dt + 1e-9)) + 1
    return t0 + dt * np.arange(n)
