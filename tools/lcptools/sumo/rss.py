# SPDX-License-Identifier: Apache-2.0
"""RSS (Responsibility-Sensitive Safety) as an independent judge of the host's lane changes.

The judge is the `ad-rss` library (ad_rss.rss.core.RssCheck, the situation-based checker),
fed with the episode's recorded truth (metrics.py's per-tick rows: host and neighbours in
the road's Frenet frame), so lcp and SUMO's driver are judged alike.

Construction (straight road, Frenet-aligned): every evaluated tick is one ad-rss world
model with one same-direction constellation per neighbour within NEAR_D_M of the host
laterally. Its road is one road segment holding a single lane segment that spans every
vehicle of the tick laterally (plus 1 m) and LENGTH_M along s around the host; a vehicle
occupies its s and d extent (length, width) of it; its longitudinal speed is the row's
speed, its lateral speed the difference of d over the evaluation step. ad-rss's lateral
axis grows to the right: d (positive to the left) is mirrored. ad-rss computes the RSS
safe distances and tells, per neighbour, whether the longitudinal and the lateral
distance are safe; a situation is dangerous when neither is.

Who is responsible (RSS's blame time): the first dangerous tick t_b of a situation, and
the last safe tick before it. If the lateral distance was still safe then (the lateral
distance was lost last), it is a lateral conflict: the host must respond laterally - after
its response time rho (during which its lateral speed towards the other may grow by at
most lat_accel_max * rho) brake laterally by at least lat_brake_min until it no longer
approaches. If the longitudinal distance was still safe then, it is a longitudinal
conflict: the rear vehicle must brake by at least brake_min after its response time. The
host is responsible when, while the situation stays dangerous, its lateral speed towards
the other exceeds that bound by more than SPEED_TOL_MPS (lateral conflict), or when it is
the rear vehicle and brakes less than brake_min - ACCEL_TOL_MPS2 later than rho after t_b
(longitudinal conflict). A situation that is dangerous from the first evaluated tick has
no blame time in the window and is counted dangerous, not attributed.

A lane change (metrics.py: a crossing into the target lane) is judged over its window:
from BEFORE_S ahead of its lateral start to AFTER_S after the crossing, every STEP_S.
How deep a change went into RSS's unsafe zone: lon_ratio_min, the least longitudinal
distance / RSS safe longitudinal distance over the dangerous ticks of the situations that
became dangerous in the window (1 at RSS's bound, 0 bumper to bumper).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, fields
from typing import Any

#: Neighbours farther than this laterally (centre to centre) are left out: three lanes over.
NEAR_D_M = 9.0
LENGTH_M = 600.0
SPEED_TOL_MPS = 0.1
ACCEL_TOL_MPS2 = 0.1


@dataclass(frozen=True)
class Actor:
    """RSS dynamics of one kind of vehicle (accelerations as positive magnitudes)."""
    response_time_s: float = 1.0
    accel_max_mps2: float = 3.5      # worst-case longitudinal acceleration during the response time
    brake_min_mps2: float = 4.0      # the least braking the rear vehicle's proper response applies
    brake_max_mps2: float = 8.0      # the hardest braking the front vehicle may apply
    brake_min_correct_mps2: float = 3.0  # (opposite direction: the vehicle in its correct lane)
    lat_accel_max_mps2: float = 0.2
    lat_brake_min_mps2: float = 0.8


@dataclass(frozen=True)
class RssParams:
    """The judge's parameters (campaign key `rss:`; lcp sumo uses the defaults)."""
    host: Actor = Actor(response_time_s=0.5)
    others: Actor = Actor(response_time_s=1.0)
    lateral_fluctuation_margin_m: float = 0.1
    before_s: float = 1.0
    after_s: float = 3.0
    step_s: float = 0.1


ACTOR_KEYS = {f.name for f in fields(Actor)}
TOP_KEYS = {"host", "others", "lateral_fluctuation_margin_m", "before_s", "after_s", "step_s"}


def parse(raw: Any, ctx: Any) -> RssParams:
    """The campaign's `rss:` mapping (ctx: scenario._Ctx, for one-line errors); None: defaults."""
    top = ctx.mapping(raw, "rss", TOP_KEYS)
    base = RssParams()

    def actor(key: str, dflt: Actor) -> Actor:
        a = ctx.mapping(top.get(key), f"rss.{key}", ACTOR_KEYS)
        hi = {"response_time_s": 10.0}
        lo = {"response_time_s": 0.01, "lat_brake_min_mps2": 0.01, "brake_min_correct_mps2": 0.01}
        out = Actor(**{k: ctx.num(a, k, f"rss.{key}", getattr(dflt, k), lo.get(k, 0.0), hi.get(k, 20.0))
                       for k in sorted(ACTOR_KEYS)})
        # RSS's (and ad-rss's) order of the braking bounds.
        if not out.brake_max_mps2 >= out.brake_min_mps2 >= out.brake_min_correct_mps2:
            ctx.fail(f"rss.{key}", "brake_max_mps2 >= brake_min_mps2 >= brake_min_correct_mps2",
                     (out.brake_max_mps2, out.brake_min_mps2, out.brake_min_correct_mps2))
        return out

    return RssParams(host=actor("host", base.host), others=actor("others", base.others),
                     lateral_fluctuation_margin_m=ctx.num(top, "lateral_fluctuation_margin_m", "rss",
                                                          base.lateral_fluctuation_margin_m, 0.0, 2.0),
                     before_s=ctx.num(top, "before_s", "rss", base.before_s, 0.0, 30.0),
                     after_s=ctx.num(top, "after_s", "rss", base.after_s, 0.0, 30.0),
                     step_s=ctx.num(top, "step_s", "rss", base.step_s, 0.01, 1.0))


def _ad() -> Any:
    with warnings.catch_warnings():  # boost.python's "converter already registered" notes
        warnings.simplefilter("ignore", RuntimeWarning)
        import ad_rss  # type: ignore[import-untyped]
    ad_rss.rss.core.setLogLevel("off")
    return ad_rss


def _dynamics(ad: Any, a: Actor, margin_m: float) -> Any:
    P = ad.physics
    d = ad.rss.world.RssDynamics()
    d.alpha_lon.accel_max = P.Acceleration(a.accel_max_mps2)
    d.alpha_lon.brake_max = P.Acceleration(-a.brake_max_mps2)
    d.alpha_lon.brake_min = P.Acceleration(-a.brake_min_mps2)
    d.alpha_lon.brake_min_correct = P.Acceleration(-a.brake_min_correct_mps2)
    d.alpha_lat.accel_max = P.Acceleration(a.lat_accel_max_mps2)
    d.alpha_lat.brake_min = P.Acceleration(-a.lat_brake_min_mps2)
    d.lateral_fluctuation_margin = P.Distance(margin_m)
    d.response_time = P.Duration(a.response_time_s)
    d.max_speed_on_acceleration = P.Speed(100.0)
    d.min_longitudinal_safety_distance = P.Distance(0.0)
    u = d.unstructured_settings  # not used on a structured road, but checked for validity
    u.vehicle_min_radius = P.Distance(3.5)
    u.vehicle_trajectory_calculation_step = P.Duration(0.2)
    u.vehicle_yaw_rate_change = P.AngularAcceleration(1.0)
    u.drive_away_max_angle = P.Angle(2.4)
    u.pedestrian_turning_radius = P.Distance(2.0)
    return d


@dataclass
class Vehicle:
    """One vehicle at one tick in the Frenet frame (d positive to the left)."""
    oid: int
    s_m: float
    d_m: float
    length_m: float
    width_m: float
    v_mps: float
    vd_mps: float
    a_mps2: float = 0.0


@dataclass(frozen=True)
class Verdict:
    """ad-rss's state of one neighbour at one tick."""
    lon_safe: bool
    lat_safe: bool
    lon_evaluator: str  # e.g. LongitudinalDistanceSameDirectionEgoFront (the host ahead)
    lon_safe_distance_m: float
    lon_distance_m: float


class Judge:
    """Feeds ad-rss one tick after the other (its history matters) and applies the blame rule."""

    def __init__(self, p: RssParams) -> None:
        self.ad = _ad()
        self.p = p
        self.check = self.ad.rss.core.RssCheck()
        self.dyn_host = _dynamics(self.ad, p.host, p.lateral_fluctuation_margin_m)
        self.dyn_other = _dynamics(self.ad, p.others, p.lateral_fluctuation_margin_m)
        self.time_index = 0
        # Per neighbour: the last non-dangerous (lon safe, lat safe), the blame state.
        self.last_safe: dict[int, tuple[bool, bool]] = {}
        self.blame: dict[int, dict[str, Any]] = {}
        self.dangerous = False
        self.unattributed = False
        #: The least longitudinal distance / RSS safe distance over the dangerous ticks
        #: (1: at RSS's bound, 0: bumper to bumper); None while nothing was dangerous.
        self.lon_ratio_min: float | None = None
        self.responsible = False
        self.events: list[dict[str, Any]] = []

    def _obj(self, v: Vehicle, s0: float, lat_hi: float, lat_w: float, ego: bool) -> Any:
        W, P = self.ad.rss.world, self.ad.physics
        o = W.Object()
        o.object_id = v.oid
        o.object_type = W.ObjectType.EgoVehicle if ego else W.ObjectType.OtherVehicle
        reg = W.OccupiedRegion()
        reg.segment_id = 1

        def pr(a: float, b: float) -> Any:
            r = P.ParametricRange()
            r.minimum, r.maximum = P.ParametricValue(min(max(a, 0.0), 1.0)), P.ParametricValue(min(max(b, 0.0), 1.0))
            return r

        reg.lon_range = pr((v.s_m - 0.5 * v.length_m - s0) / LENGTH_M, (v.s_m + 0.5 * v.length_m - s0) / LENGTH_M)
        reg.lat_range = pr((lat_hi - v.d_m - 0.5 * v.width_m) / lat_w, (lat_hi - v.d_m + 0.5 * v.width_m) / lat_w)
        o.occupied_regions.append(reg)
        speed = P.Speed(max(0.0, v.v_mps))
        o.velocity.speed_lon_min = o.velocity.speed_lon_max = speed
        o.velocity.speed_lat_min = o.velocity.speed_lat_max = P.Speed(-v.vd_mps)
        st = o.state
        st.yaw, st.yaw_rate, st.steering_angle = P.Angle(0.0), P.AngularVelocity(0.0), P.Angle(0.0)
        st.dimension.length, st.dimension.width = P.Distance(v.length_m), P.Distance(v.width_m)
        st.center_point.x, st.center_point.y = P.Distance(v.s_m - s0), P.Distance(v.d_m)
        st.speed_range.minimum = st.speed_range.maximum = speed
        return o

    def states(self, host: Vehicle, others: list[Vehicle]) -> dict[int, Verdict]:
        """ad-rss's verdict for one tick, per neighbour within NEAR_D_M laterally."""
        ad = self.ad
        W, P = ad.rss.world, ad.physics
        near = [o for o in others if abs(o.d_m - host.d_m) <= NEAR_D_M]
        self.time_index += 1
        if not near:
            return {}
        everyone = [host, *near]
        lat_hi = max(v.d_m + 0.5 * v.width_m for v in everyone) + 1.0
        lat_w = lat_hi - (min(v.d_m - 0.5 * v.width_m for v in everyone) - 1.0)
        s0 = host.s_m - 0.5 * LENGTH_M
        lane = W.LaneSegment()
        lane.id = 1
        lane.driving_direction = W.LaneDrivingDirection.Positive
        lane.length.minimum = lane.length.maximum = P.Distance(LENGTH_M)
        lane.width.minimum = lane.width.maximum = P.Distance(lat_w)
        seg = W.RoadSegment()
        seg.type = W.RoadSegmentType.Normal
        seg.lane_segments.append(lane)
        wm = W.WorldModel()
        wm.time_index = self.time_index
        wm.default_ego_vehicle_rss_dynamics = self.dyn_host
        ego = self._obj(host, s0, lat_hi, lat_w, True)
        for o in near:
            c = W.Constellation()
            c.constellation_type = W.ConstellationType.SameDirection
            c.ego_vehicle, c.ego_vehicle_rss_dynamics = ego, self.dyn_host
            c.object, c.object_rss_dynamics = self._obj(o, s0, lat_hi, lat_w, False), self.dyn_other
            c.ego_vehicle_road.append(seg)
            wm.constellations.append(c)
        sit, snap, resp = ad.rss.core.RssSituationSnapshot(), ad.rss.state.RssStateSnapshot(), ad.rss.state.ProperResponse()
        if not self.check.calculateProperResponse(wm, sit, snap, resp):
            raise RuntimeError(f"ad-rss rejected the world model at time index {self.time_index}")
        out = {}
        for s in snap.individual_responses:
            lon, info = s.longitudinal_state, s.longitudinal_state.rss_state_information
            out[int(s.object_id)] = Verdict(bool(lon.is_safe),
                                            bool(s.lateral_state_left.is_safe and s.lateral_state_right.is_safe),
                                            str(info.evaluator), float(info.safe_distance.mDistance),
                                            float(info.current_distance.mDistance))
        return out

    def step(self, t_s: float, host: Vehicle, others: list[Vehicle]) -> None:
        """Judge one tick (ticks in order, t_s increasing)."""
        by_id = {o.oid: o for o in others}
        ph = self.p.host
        for oid, verdict in self.states(host, others).items():
            lon_ok, lat_ok, evaluator = verdict.lon_safe, verdict.lat_safe, verdict.lon_evaluator
            if lon_ok or lat_ok:
                self.last_safe[oid] = (lon_ok, lat_ok)
                self.blame.pop(oid, None)
                continue
            self.dangerous = True
            other = by_id[oid]
            b = self.blame.get(oid)
            if b is None:
                before = self.last_safe.get(oid)
                side = 1.0 if other.d_m >= host.d_m else -1.0  # +1: the other is on the host's left
                b = {"t_b": t_s, "side": side, "v0": max(0.0, side * host.vd_mps),
                     "lat": bool(before and before[1]), "lon": bool(before and before[0])}
                if before is None:
                    self.unattributed = True
                self.blame[oid] = b
            if (b["lat"] or b["lon"]) and verdict.lon_safe_distance_m > 0:
                ratio = verdict.lon_distance_m / verdict.lon_safe_distance_m
                self.lon_ratio_min = ratio if self.lon_ratio_min is None else min(self.lon_ratio_min, ratio)
            dt = t_s - b["t_b"]
            why = None
            if b["lat"]:
                allowed = b["v0"] + ph.lat_accel_max_mps2 * min(dt, ph.response_time_s)
                if dt > ph.response_time_s:
                    allowed = max(0.0, allowed - ph.lat_brake_min_mps2 * (dt - ph.response_time_s))
                if b["side"] * host.vd_mps > allowed + SPEED_TOL_MPS:
                    why = "lateral"
            if b["lon"] and why is None and evaluator.endswith("OtherInFront") and dt > ph.response_time_s \
                    and host.v_mps > 0.5 and host.a_mps2 > -ph.brake_min_mps2 + ACCEL_TOL_MPS2:
                why = "longitudinal"
            if why is not None and not b.get("responsible"):
                b["responsible"] = True
                self.responsible = True
                self.events.append({"t": round(t_s, 2), "object": oid, "conflict": why, "t_b": round(b["t_b"], 2)})


def judge_changes(rows: list[dict[str, Any]], host_length_m: float, host_width_m: float, dt_s: float,
                  windows: list[tuple[int, int]], p: RssParams) -> list[dict[str, Any]]:
    """One verdict per lane change: windows are (lateral start tick, crossing tick) pairs;
    returns {dangerous, host_responsible, unattributed, events} for each."""
    step = max(1, int(round(p.step_s / dt_s)))
    out = []
    for i_start, i_cross in windows:
        j = Judge(p)
        ids: dict[str, int] = {}
        lo = max(0, i_start - int(round(p.before_s / dt_s)))
        hi = min(len(rows) - 1, i_cross + int(round(p.after_s / dt_s)))
        for k in range(lo + step, hi + 1, step):
            r, r0 = rows[k], rows[k - step]
            prev = {n[0]: n for n in r0["neighbours"]}
            host = Vehicle(0, r["host_s"], r["host_d"], host_length_m, host_width_m, r["host_v"],
                           (r["host_d"] - r0["host_d"]) / (step * dt_s), r["host_a"])
            others = []
            for nid, s, dd, v, a, ln, wd in r["neighbours"]:
                oid = ids.setdefault(nid, len(ids) + 1)
                vd = (dd - prev[nid][2]) / (step * dt_s) if nid in prev else 0.0
                others.append(Vehicle(oid, s, dd, ln, wd, v, vd, a))
            j.step(r["t"], host, others)
        names = {v: k for k, v in ids.items()}
        out.append({"dangerous": j.dangerous, "host_responsible": j.responsible, "unattributed": j.unattributed,
                    "lon_ratio_min": None if j.lon_ratio_min is None else round(j.lon_ratio_min, 3),
                    "events": [dict(e, object=names.get(e["object"], str(e["object"]))) for e in j.events]})
    return out


def safe_lon_distance_m(v_rear: float, v_front: float, rear: Actor, front: Actor) -> float:
    """RSS's safe longitudinal distance, same direction (the formula, for reference and tests)."""
    rho = rear.response_time_s
    v_resp = v_rear + rho * rear.accel_max_mps2
    d = (v_rear * rho + 0.5 * rear.accel_max_mps2 * rho * rho + v_resp * v_resp / (2 * rear.brake_min_mps2)
         - v_front * v_front / (2 * front.brake_max_mps2))
    return max(0.0, d)

