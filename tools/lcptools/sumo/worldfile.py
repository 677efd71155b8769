# SPDX-License-Identifier: Apache-2.0
"""SUMO world files (YAML): a road family, its traffic, the host and its request.

Schema (every key is checked; unknown keys are errors; a bad file is one line naming
the file and the field):

    name: highway                    # identifier (defaults to the file stem)
    description: text
    family: highway                  # highway | lane_drop | onramp | exit | overtake
    duration_s: 40                   # simulated time, (0, 600]
    road:
      lanes: 3                       # main lanes, 1..6 (an on-ramp adds its acceleration lane)
      length_m: 3000                 # 500..20000
      lane_width_m: 3.5              # 2.5..5.5
      speed_limit_mps: 36.1          # 5..70
      curvature_1pm: 0.0             # constant curvature of the whole road, left +; |k| <= 0.005
                                     # and |k| x length_m <= 3 (less than a half circle)
      end_m: 1000                    # lane_drop: where the rightmost lane ends; onramp: end of
                                     # the acceleration lane; exit: the exit point (others: none)
      ramp_length_m: 250             # onramp: length of the acceleration lane
      opendrive: road.xodr           # a user's OpenDRIVE road instead (families highway and
                                     # overtake; path relative to this file): its lanes, width,
                                     # length and curvature, so none of those keys (sumo/opendrive.py)
    traffic:
      flow_vph_per_lane: 1500        # vehicles per hour and lane, 0..2600 (or a list, rightmost first)
      speed_factor_mean: 1.0         # desired speed = speed limit x factor
      speed_factor_dev: 0.1
      car_following: Krauss          # Krauss | EIDM | IDM (SUMO's models; lane changes: SL2015)
      exit_share: 0.1                # exit: share of the traffic that takes the exit
      action_step_s: 0.1             # how often SUMO's drivers decide (SUMO's actionStepLength;
                                     # they move every 20 ms step)
      cooperation: 1.0               # 0..1, SUMO's lcCooperative and lcCooperativeSpeed of the
                                     # cars: how far they change lanes and adapt their speed to
                                     # make room for a blocked changer whose own lane-change model
                                     # wants in (SUMO's driver). 1 = SUMO's default; 0 = none,
                                     # traffic that does not make room
      indicator: true                # the cars see lcp's indicator: while lcp works on a change,
                                     # the would-be follower opens a gap as far as `cooperation`
                                     # lets it (sumo/courtesy.py); false = lcp asks no car
    host:
      lane: 1                        # global lane (0 = the rightmost lane anywhere on the road)
      start_m: 300                   # initial s (centre of the host)
      speed_mps: 30
      length_m: 5.0, width_m: 2.0, wheelbase_m: 3.0, accel_lag_s: 0.2, steer_lag_s: 0.1
    request:
      direction: left                # left | right | none (mandatory families: the way out)
      at_s: 5.0                      # when the driver asks
    slow_vehicle: {gap_m: 80, speed_mps: 22}   # overtake: a slow car ahead in the host's lane
    planner: {v_set_mps: 33.33}      # lcp-ecu config overrides (keys of lcp_config_t)
    faults:                          # sensor faults injected into the frames (lcptools.faultinject):
      objects_lost: {rate_per_s: 0.05, duration_s: 0.3}   # object-list dropouts
      lane_lost: {rate_per_s: 0.05, duration_s: 0.3}      # lane-signal loss (HOST_LANE dropped)
      motion_lost: {rate_per_s: 0.02, duration_s: 0.2}    # HOST_MOTION dropped
      ghosts: {rate_per_s: 0.05, cycles: 3}               # a ghost car beside the host, 1..5 cycles
      objects_delay_s: 0.1                                # the object list arrives late, 0..0.3 s

Campaigns override keys by dotted path (`traffic.flow_vph_per_lane: 2000`) before the
file is checked, so an override is checked exactly like the file.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from lcptools import faultinject
from lcptools.scenario import ScenarioError, _Ctx
from lcptools.sumo.road import Piece, Road

FAMILIES = ["highway", "lane_drop", "onramp", "exit", "overtake"]
CAR_FOLLOWING = ["Krauss", "EIDM", "IDM"]


class WorldError(ScenarioError):
    """A bad world file or override: names the file and the field."""


@dataclass(frozen=True)
class Traffic:
    flow_vph: tuple[float, ...]  # per main lane, rightmost first
    speed_factor_mean: float
    speed_factor_dev: float
    car_following: str
    exit_share: float
    action_step_s: float
    cooperation: float = 1.0  # SUMO's lcCooperative / lcCooperativeSpeed of the cars
    indicator: bool = True  # the cars see lcp's indicator (sumo/courtesy.py)


@dataclass(frozen=True)
class HostSpec:
    lane: int
    start_m: float
    speed_mps: float
    length_m: float
    width_m: float
    wheelbase_m: float
    accel_lag_s: float
    steer_lag_s: float


@dataclass(frozen=True)
class SumoWorld:
    name: str
    description: str
    family: str
    duration_s: float
    road: Road
    main_lanes: tuple[int, ...]  # global lanes that carry the flows
    traffic: Traffic
    host: HostSpec
    direction: str
    request_at_s: float
    slow_vehicle: tuple[float, float] | None  # (gap_m, speed_mps)
    planner: dict[str, float]
    path: str
    faults: faultinject.FaultSpec = faultinject.FaultSpec()

    @property
    def mandatory(self) -> bool:
        return self.family in ("lane_drop", "onramp", "exit")

    @property
    def target_lane(self) -> int | None:
        """The lane the request leads to (one change), or None without a request."""
        if self.direction == "none":
            return None
        return self.host.lane + (1 if self.direction == "left" else -1)


def _pieces(c: _Ctx, family: str, lanes: int, length: float, end: float | None, ramp: float) -> tuple[list[Piece], int | None]:
    if family in ("highway", "overtake"):
        if end is not None:
            c.fail("road.end_m", f"none for family {family}", end)
        return [Piece("e0", 0.0, length, 0, lanes - 1)], None
    if end is None:
        c.fail("road.end_m", f"a number in [200, road.length_m - 200] for family {family}", end)
    assert end is not None
    if not 200.0 <= end <= length - 200.0:
        c.fail("road.end_m", f"a number in [200, {length - 200:g}] (road.length_m - 200)", end)
    if family == "lane_drop":
        if lanes < 2:
            c.fail("road.lanes", "at least 2 for a lane drop", lanes)
        return [Piece("e0", 0.0, end, 0, lanes - 1), Piece("e1", end, length, 1, lanes - 1)], 0
    if family == "onramp":
        s0 = end - ramp
        if s0 < 100.0:
            c.fail("road.ramp_length_m", f"at most road.end_m - 100 = {end - 100:g}", ramp)
        return [Piece("e0", 0.0, s0, 1, lanes), Piece("e1", s0, end, 0, lanes),
                Piece("e2", end, length, 1, lanes)], 0
    # exit: the road goes on; the exit edge leaves the rightmost lane at end_m.
    return [Piece("e0", 0.0, end, 0, lanes - 1), Piece("e1", end, length, 0, lanes - 1)], 0


def _opendrive_road(c: _Ctx, rd: dict[str, Any], family: str, limit: float, path: str) -> tuple[Road, None]:
    from lcptools.sumo import opendrive

    for k in ("lanes", "length_m", "lane_width_m", "curvature_1pm", "end_m", "ramp_length_m"):
        if k in rd:
            c.fail(f"road.{k}", "absent with road.opendrive (the OpenDRIVE road gives it)", rd[k])
    if family not in ("highway", "overtake"):
        c.fail("family", "highway or overtake with road.opendrive", family)
    f = rd["opendrive"]
    if not isinstance(f, str) or not f:
        c.fail("road.opendrive", "the path of an OpenDRIVE file", f)
    p = Path(f)
    if not p.is_absolute():
        p = Path(path).parent / p
    return opendrive.read(p, limit, f"{path}: road.opendrive"), None


def parse(data: Any, path: str = "<world>") -> SumoWorld:
    c = _Ctx(path)
    try:
        return _parse(c, data, path)
    except WorldError:
        raise
    except ScenarioError as e:
        raise WorldError(str(e)) from None


def _parse(c: _Ctx, data: Any, path: str) -> SumoWorld:
    top = c.mapping(data, "(top)", {"name", "description", "family", "duration_s", "road", "traffic", "host",
                                    "request", "slow_vehicle", "planner", "faults"})
    if not top:
        c.fail("(top)", "a mapping with family, road, traffic, host", data)
    family = c.choice(top, "family", "(top)", "highway", FAMILIES)
    rd = c.mapping(top.get("road"), "road", {"lanes", "length_m", "lane_width_m", "speed_limit_mps",
                                             "curvature_1pm", "end_m", "ramp_length_m", "opendrive"})
    limit = c.num(rd, "speed_limit_mps", "road", 36.1, 5.0, 70.0)
    if "opendrive" in rd:
        road, end_lane = _opendrive_road(c, rd, family, limit, path)
        lanes, length = road.n_max, road.length_m
    else:
        lanes = c.integer(rd, "lanes", "road", 3, 1, 6)
        length = c.num(rd, "length_m", "road", 3000.0, 500.0, 20000.0)
        width = c.num(rd, "lane_width_m", "road", 3.5, 2.5, 5.5)
        kappa = c.num(rd, "curvature_1pm", "road", 0.0, -0.005, 0.005)
        if abs(kappa) * length > 3.0:  # the arc must stay short of a half circle (the frame's atan2 branch)
            c.fail("road.curvature_1pm", f"|k| <= 3 / road.length_m = {3.0 / length:.6f} (the arc turns < 172 deg)",
                   kappa)
        end = c.opt_num(rd, "end_m", "road", None, 0.0, 20000.0)
        ramp = c.num(rd, "ramp_length_m", "road", 250.0, 50.0, 2000.0)
        pieces, end_lane = _pieces(c, family, lanes, length, end, ramp)
        end_kind = {"lane_drop": "lane_end", "onramp": "lane_end", "exit": "exit"}.get(family)
        road = Road(pieces=tuple(pieces), lane_width_m=width, curvature_1pm=kappa, speed_limit_mps=limit,
                    end_m=end, end_lane=end_lane, end_kind=end_kind)
    main = tuple(range(1, lanes + 1)) if family == "onramp" else tuple(range(lanes))

    tr = c.mapping(top.get("traffic"), "traffic", {"flow_vph_per_lane", "speed_factor_mean", "speed_factor_dev",
                                                   "car_following", "exit_share", "action_step_s", "cooperation",
                                                   "indicator"})
    flow_raw = tr.get("flow_vph_per_lane", 1500)
    flows: list[float] = []
    if isinstance(flow_raw, list):
        if len(flow_raw) != len(main):
            c.fail("traffic.flow_vph_per_lane", f"one number per main lane ({len(main)})", flow_raw)
        for i, f in enumerate(flow_raw):
            flows.append(c.num({"f": f}, "f", f"traffic.flow_vph_per_lane[{i}]", None, 0.0, 2600.0))
    else:
        flows = [c.num(tr, "flow_vph_per_lane", "traffic", 1500.0, 0.0, 2600.0)] * len(main)
    traffic = Traffic(flow_vph=tuple(flows),
                      speed_factor_mean=c.num(tr, "speed_factor_mean", "traffic", 1.0, 0.5, 1.5),
                      speed_factor_dev=c.num(tr, "speed_factor_dev", "traffic", 0.1, 0.0, 0.5),
                      car_following=c.choice(tr, "car_following", "traffic", "Krauss", CAR_FOLLOWING),
                      exit_share=c.num(tr, "exit_share", "traffic", 0.1, 0.0, 1.0),
                      action_step_s=c.num(tr, "action_step_s", "traffic", 0.1, 0.02, 1.0),
                      cooperation=c.num(tr, "cooperation", "traffic", 1.0, 0.0, 1.0),
                      indicator=bool(c.flag(tr, "indicator", "traffic", True)))

    hs = c.mapping(top.get("host"), "host", {"lane", "start_m", "speed_mps", "length_m", "width_m", "wheelbase_m",
                                             "accel_lag_s", "steer_lag_s"})
    default_lane = 0 if family in ("lane_drop", "onramp") else min(1, lanes - 1)
    n_max = road.n_max
    host = HostSpec(lane=c.integer(hs, "lane", "host", default_lane, 0, n_max - 1),
                    start_m=c.num(hs, "start_m", "host", 300.0, 50.0, length - 100.0),
                    speed_mps=c.num(hs, "speed_mps", "host", 30.0, 0.0, 70.0),
                    length_m=c.num(hs, "length_m", "host", 5.0, 2.0, 20.0),
                    width_m=c.num(hs, "width_m", "host", 2.0, 1.0, 3.0),
                    wheelbase_m=c.num(hs, "wheelbase_m", "host", 3.0, 1.5, 8.0),
                    accel_lag_s=c.num(hs, "accel_lag_s", "host", 0.2, 0.02, 2.0),
                    steer_lag_s=c.num(hs, "steer_lag_s", "host", 0.1, 0.02, 2.0))
    p = road.piece_at(host.start_m)
    if not p.lo <= host.lane <= p.hi:
        c.fail("host.lane", f"a lane that exists at host.start_m={host.start_m:g} ({p.lo}..{p.hi})", host.lane)
    if family in ("lane_drop", "onramp") and host.lane != end_lane:
        c.fail("host.lane", f"{end_lane}, the lane that ends (family {family})", host.lane)
    if road.end_m is not None and host.start_m >= road.end_m - 50.0:
        c.fail("host.start_m", f"at least 50 m before road.end_m={road.end_m:g}", host.start_m)

    rq = c.mapping(top.get("request"), "request", {"direction", "at_s"})
    default_dir = {"lane_drop": "left", "onramp": "left", "exit": "right"}.get(family, "left")
    direction = c.choice(rq, "direction", "request", default_dir, ["left", "right", "none"])
    at_s = c.num(rq, "at_s", "request", 0.0, 0.0, 600.0)
    if direction != "none":
        tgt = host.lane + (1 if direction == "left" else -1)
        if not 0 <= tgt < n_max:
            c.fail("request.direction", f"a side with a lane next to host.lane={host.lane}", direction)
    if family in ("lane_drop", "onramp") and direction != "left":
        c.fail("request.direction", "left (the host's lane ends; the way out is to the left)", direction)
    if family == "exit" and (direction != "right" or host.lane != 1):
        c.fail("request.direction" if direction != "right" else "host.lane",
               "right from lane 1 (the exit leaves lane 0: one change)", direction if direction != "right" else host.lane)

    slow = None
    if "slow_vehicle" in top:
        if family != "overtake":
            c.fail("slow_vehicle", "absent unless family is overtake", top["slow_vehicle"])
    if family == "overtake":
        sv = c.mapping(top.get("slow_vehicle"), "slow_vehicle", {"gap_m", "speed_mps"})
        slow = (c.num(sv, "gap_m", "slow_vehicle", 80.0, 10.0, 190.0),
                c.num(sv, "speed_mps", "slow_vehicle", 22.0, 1.0, 60.0))

    planner = top.get("planner") or {}
    if not isinstance(planner, dict) or not all(isinstance(v, (int, float)) and not isinstance(v, bool)
                                                for v in planner.values()):
        c.fail("planner", "a mapping of lcp-ecu config keys to numbers", planner)
    try:
        faults = faultinject.parse(top.get("faults"))
    except faultinject.FaultSpecError as e:
        raise WorldError(f"{path}: {e}") from None
    name = top.get("name", Path(path).stem)
    if not isinstance(name, str) or not name:
        c.fail("name", "a non-empty string", name)
    return SumoWorld(name=name, description=str(top.get("description", "")), family=family,
                     duration_s=c.num(top, "duration_s", "(top)", 40.0, 0.1, 600.0), road=road, main_lanes=main,
                     traffic=traffic, host=host, direction=direction, request_at_s=at_s, slow_vehicle=slow,
                     planner={k: float(v) for k, v in planner.items()}, path=path, faults=faults)


def override(data: Any, overrides: dict[str, Any], path: str = "<world>") -> Any:
    """A copy of raw world data with dotted-path overrides applied (`traffic.flow_vph_per_lane`)."""
    out = copy.deepcopy(data) if isinstance(data, dict) else {}
    for key, value in overrides.items():
        parts = key.split(".")
        node = out
        for part in parts[:-1]:
            nxt = node.get(part)
            if nxt is None:
                nxt = node[part] = {}
            if not isinstance(nxt, dict):
                raise WorldError(f"{path}: override {key}: {part} is not a mapping")
            node = nxt
        node[parts[-1]] = value
    return out


def read(path: str | Path) -> Any:
    p = Path(path)
    try:
        text = p.read_text()
    except OSError as e:
        raise WorldError(f"{p}: cannot read: {e.strerror}") from None
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError as e:
        raise WorldError(f"{p}: not valid YAML: {str(e).splitlines()[0]}") from None


def load(path: str | Path, overrides: dict[str, Any] | None = None) -> SumoWorld:
    data = read(path)
    if overrides:
        data = override(data, overrides, str(path))
    return parse(data, str(path))
