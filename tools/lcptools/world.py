# SPDX-License-Identifier: Apache-2.0
"""The simulated world: a kinematic-bicycle host with actuator lag and scripted or
reacting neighbours, in the road's Frenet frame (s along lane 0's centre line, d to
the left from it). All state is plain floats, stepped with a fixed dt, so the same
scenario and the same commands give the same world bit for bit.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Protocol

from lcptools.dbc import tick_s
from lcptools.frames import Host, Obj, Request
from lcptools.idm import Idm
from lcptools.scenario import SIDES, Scenario


def _smoothstep5(u: float) -> float:
    u = min(max(u, 0.0), 1.0)
    return u * u * u * (10.0 - 15.0 * u + 6.0 * u * u)


@dataclass
class Neighbour:
    id: int
    s: float
    d: float
    v: float
    a: float
    length: float
    width: float
    behaviour: dict
    d_start: float = 0.0
    d_goal: float = 0.0
    lc_active: bool = False
    vd: float = 0.0


@dataclass
class HostState:
    s: float
    d: float
    psi: float
    v: float
    a: float = 0.0
    steer: float = 0.0
    kappa: float = 0.0


class HostParams(Protocol):
    @property
    def accel_lag_s(self) -> float: ...
    @property
    def steer_lag_s(self) -> float: ...
    @property
    def wheelbase_m(self) -> float: ...


def step_host(h: HostState, p: HostParams, road_curvature_1pm: float, accel_cmd: float, steer_cmd: float,
              dt: float) -> None:
    """One step of the host: first-order actuator lags, kinematic bicycle in the Frenet
    frame of a reference line of constant curvature (the C sim's model, test_host_model)."""
    h.a += (accel_cmd - h.a) * dt / p.accel_lag_s
    h.steer += (steer_cmd - h.steer) * dt / p.steer_lag_s
    h.kappa = math.tan(h.steer) / p.wheelbase_m
    h.v = max(0.0, h.v + h.a * dt)
    kr = road_curvature_1pm
    s_dot = h.v * math.cos(h.psi) / (1.0 - kr * h.d)
    h.s += s_dot * dt
    h.d += h.v * math.sin(h.psi) * dt
    h.psi += (h.v * h.kappa - kr * s_dot) * dt


@dataclass
class World:
    sc: Scenario
    dt: float = field(default_factory=tick_s)
    t: float = 0.0
    host: HostState = field(init=False)
    nbs: list[Neighbour] = field(init=False)
    request_dir: int = 0
    released: bool = False
    collisions: set[int] = field(default_factory=set)
    script: Any = field(init=False, default=None)

    def __post_init__(self) -> None:
        w = self.sc.road.lane_width_m
        self.host = HostState(s=0.0, d=self.sc.host.lane * w, psi=0.0, v=self.sc.host.speed_mps)
        self.nbs = [Neighbour(n.id, n.gap_m, n.lane * w, n.speed_mps, 0.0, n.length_m, n.width_m, n.behaviour)
                    for n in self.sc.neighbours]
        # Scripted actors (a storyboard, a recording): their own state, fresh per world.
        self.script = self.sc.script.start(self) if self.sc.script is not None else None

    @property
    def stopped(self) -> bool:
        """The script's stop trigger fired (the run ends at this tick)."""
        return self.script is not None and bool(self.script.stopped)

    # ---- what the car's sensors and bus report -------------------------------------

    def lane_of(self, d: float) -> int:
        return int(min(max(round(d / self.sc.road.lane_width_m), 0), self.sc.road.lanes - 1))

    def host_frame(self) -> Host:
        w = self.sc.road.lane_width_m
        lane = self.lane_of(self.host.d)
        return Host(speed=self.host.v, accel=self.host.a, yaw_rate=self.host.kappa * self.host.v,
                    steer=self.host.steer, lat_offset=self.host.d - lane * w, heading=self.host.psi,
                    curvature=self.sc.road.curvature_at(self.host.s), lane_width=w, lane_index=lane,
                    lane_count=self.sc.road.lanes)

    def request_frame(self) -> Request:
        end = self.sc.road.end_m
        has_end = end is not None
        dist = max(0.0, end - self.host.s) if end is not None else 0.0
        # An exit or a lane end makes the change mandatory; a lane end is the end of the
        # host's own lane while the host is still in the lane it started in.
        lane_end = has_end and self.sc.road.end_kind == "lane_end" and self.lane_of(self.host.d) == self.sc.host.lane
        return Request(direction=self.request_dir, has_end=int(has_end), dist_to_end=min(dist, 5000.0),
                       traffic_side=0 if self.sc.road.traffic_side == "right" else 1, mandatory=int(has_end),
                       lane_ends=int(lane_end))

    def objects(self) -> list[Obj]:
        out = []
        h = self.host
        for n in self.nbs:
            rel_s = n.s - h.s
            if abs(rel_s) > 200.0:
                continue  # beyond sensor range
            beh = 0
            if n.lc_active:
                beh = 1 if n.d_goal > n.d_start else 2
            out.append(Obj(id=n.id, rel_s=rel_s, rel_d=n.d - h.d, rel_vs=n.v - h.v,
                           rel_vd=n.vd - h.v * math.sin(h.psi), accel=n.a, length=n.length, width=n.width,
                           heading=math.atan2(n.vd, n.v) if n.v > 1.0 else 0.0, behaviour=beh))
        out.sort(key=lambda o: abs(o.rel_s))
        return out[:32]

    # ---- dynamics ------------------------------------------------------------------

    def _leader_gap(self, s: float, d: float, length: float, skip: int | None) -> tuple[float, float] | None:
        """Nearest body ahead in the same lane (incl. the host): (bumper gap, its speed)."""
        lane = self.lane_of(d)
        best = None
        cands = [(nb.s, nb.d, nb.v, nb.length, nb.id) for nb in self.nbs]
        cands.append((self.host.s, self.host.d, self.host.v, self.sc.host.length_m, -1))
        for cs, cd, cv, cl, cid in cands:
            if cid == skip or self.lane_of(cd) != lane or cs <= s:
                continue
            gap = cs - s - 0.5 * (cl + length)
            if best is None or gap < best[0]:
                best = (gap, cv)
        return best

    def _neighbour_accel(self, n: Neighbour) -> float:
        b = n.behaviour
        t = self.t
        if b["type"] == "profile":
            pts = b["points"]
            if t <= pts[0][0]:
                target = pts[0][1]
            elif t >= pts[-1][0]:
                target = pts[-1][1]
            else:
                target = pts[-1][1]
                for (t0, v0), (t1, v1) in zip(pts, pts[1:]):
                    if t0 <= t <= t1:
                        target = v0 + (v1 - v0) * (t - t0) / (t1 - t0)
                        break
            return max(-6.0, min(3.0, (target - n.v) / 0.5))
        if b["type"] == "lane_change" and b.get("speed_mps") is not None:
            return max(-3.0, min(2.0, (b["speed_mps"] - n.v) / 1.0))
        if b["type"] in ("idm", "no_overtaking_right"):
            # The shared IDM (lcptools/idm.py = lib's lcp_idm_accel), traffic parameters.
            idm = Idm(a_max_mps2=1.5, b_comf_mps2=2.0, time_gap_s=b["time_gap_s"], s0_m=2.0)
            lead = self._leader_gap(n.s, n.d, n.length, n.id)
            gap, vl = (max(lead[0], 0.0), lead[1]) if lead is not None else (None, n.v)
            a = max(-8.0, min(1.5, idm.accel(n.v, gap, vl, b["desired_speed_mps"])))
            if b["type"] == "no_overtaking_right" and self._host_ahead_on_the_left(n) \
                    and self.host.v > b["congested_mps"]:
                # No passing on the right above congested speed (StVO sec. 7, SUMO's LC2013 /
                # SL2015): it takes the host's speed, at most as fast as its own law allows.
                a = max(-8.0, min(a, (self.host.v - n.v) / 0.5))
            return a
        return 0.0

    def _host_ahead_on_the_left(self, n: Neighbour) -> bool:
        """The host is in the lane to n's left with its rear ahead of n's front."""
        h = self.host
        return (self.lane_of(h.d) == self.lane_of(n.d) + 1
                and h.s - 0.5 * self.sc.host.length_m > n.s + 0.5 * n.length)

    def step(self, accel_cmd: float, steer_cmd: float) -> None:
        dt = self.dt
        sc = self.sc
        if self.script is not None:
            self.script.before_step(self)  # its triggers see every body at time t
        step_host(self.host, sc.host, sc.road.curvature_at(self.host.s), accel_cmd, steer_cmd, dt)
        # Neighbours.
        for n in self.nbs:
            if self.script is not None and self.script.moves(n.id):
                self.script.move(self, n, dt)
                continue
            n.a = self._neighbour_accel(n)
            n.v = max(0.0, n.v + n.a * dt)
            n.s += n.v * dt
            b = n.behaviour
            if b["type"] == "lane_change":
                t0, T = b["at_s"], b["duration_s"]
                if not n.lc_active and t0 <= self.t < t0 + T:
                    n.lc_active = True
                    n.d_start = n.d
                    n.d_goal = b["to_lane"] * sc.road.lane_width_m
                if n.lc_active:
                    u = (self.t + dt - t0) / T
                    d_new = n.d_start + (n.d_goal - n.d_start) * _smoothstep5(u)
                    n.vd = (d_new - n.d) / dt
                    n.d = d_new
                    if u >= 1.0:
                        n.lc_active = False
                        n.vd = 0.0
        self.t += dt
        self._check_collisions()

    def _check_collisions(self) -> None:
        h = self.host
        for n in self.nbs:
            if (abs(n.s - h.s) < 0.5 * (n.length + self.sc.host.length_m)
                    and abs(n.d - h.d) < 0.5 * (n.width + self.sc.host.width_m)):
                self.collisions.add(n.id)

    def update_request(self, segment: int) -> None:
        """The driver: request at at_s, withdraw at withdraw_at_s, let go on completion."""
        rq = self.sc.request
        want = SIDES[rq.direction] if self.t >= rq.at_s else 0
        if rq.withdraw_at_s is not None and self.t >= rq.withdraw_at_s:
            want = 0
        if self.script is not None:
            scripted = self.script.request(self, segment)
            if scripted is not None:
                self.request_dir = scripted
                return
        if rq.release == "complete" and segment == 3:  # COMPLETE
            self.released = True
        self.request_dir = 0 if self.released else want
