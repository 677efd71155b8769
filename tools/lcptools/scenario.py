# SPDX-License-Identifier: Apache-2.0
"""Scenario files (YAML): a highway situation, what the planner is asked, what must happen.

Schema (every key is checked; unknown keys are errors):

    name: fig12a_wait                 # identifier (defaults to the file stem)
    description: text                 # what the scenario shows
    duration_s: 30                    # simulated time, (0, 600]
    road:
      lanes: 3                        # lanes in the host direction, 1..8 (0 = rightmost)
      lane_width_m: 3.5               # 2.5..5.5
      curvature_1pm: 0.0              # constant road curvature, |k| <= 0.02, left +
      traffic_side: right             # right | left (which side is the slow lane; informs the request)
      end_m: null                     # s of an exit / lane end the change must beat, or null
      end_kind: exit                  # exit | lane_end
    host:
      lane: 1                         # initial lane
      speed_mps: 25                   # initial speed, 0..70
      length_m: 4.7, width_m: 1.85, wheelbase_m: 2.8
      accel_lag_s: 0.2                # first-order actuator lags
      steer_lag_s: 0.1
    request:
      direction: right                # left | right | none
      at_s: 0.0                       # when the request is made
      withdraw_at_s: null             # withdraw it then (cancel tests), or null
      release: complete               # complete: the driver lets go when the change completes; hold: never
    planner: {v_set_mps: 25}          # lcp-ecu config overrides (keys of lcp_config_t)
    neighbours:
      - id: 1                         # 0..255, unique
        lane: 0
        gap_m: -10                    # initial s relative to the host (front +)
        speed_mps: 32
        length_m: 4.5, width_m: 1.8   # optional
        behaviour: constant           # or a mapping:
        # {type: profile, points: [[t_s, speed_mps], ...]}       piecewise-linear speed
        # {type: lane_change, at_s: 1.0, to_lane: 1, duration_s: 3, speed_mps: 25}
        # {type: idm, desired_speed_mps: 30, time_gap_s: 1.2}     reacts to its leader (incl. host)
        # {type: no_overtaking_right, desired_speed_mps: 30, time_gap_s: 1.2, congested_mps: 16.7}
        #     the idm, and it does not pass the host on the right: behind the host while the host
        #     is in the lane to its left and faster than congested_mps, it takes the host's speed
    expect:
      behaviours: [wait]              # the first segment-1 behaviour must be one of these
      final_lane: 0                   # host lane at the end
      complete_before_s: 25           # the change completes before this time
      no_collision: true
      aborted: false                  # an abort happened (true) / must not (false)
      cancelled: false
      categories: [C]                 # categories that must be seen during segment 1
      max_abs_accel_mps2: 3.5         # comfort limits on the host
      max_abs_jerk_mps3: 10
      before_end: true                # in the target lane before road.end_m
      never_past_m: 390               # the host's front bumper never passes this s in its start lane
      max_switches_per_2s: 1          # segment-1 behaviour switches in any 2 s window
      no_return_after_crossing: true  # once its centre crossed the lane line, the host does not go back
      no_crossing_after_abort: true   # an abort decided before the centre crossed never carries it over a line
      limiting_rules: [flow_up]       # rules (docs/rules.md) that must each bind the command on some tick
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, NoReturn

import yaml

from lcptools.dbc import choice_names


class ScenarioError(ValueError):
    """A bad scenario file: names the file, the field and what was expected."""


SIDES = {"none": 0, "left": 1, "right": 2}
BEHAVIOURS = {"lane_change": 0, "wait": 1, "accelerate": 2, "decelerate": 3}
CATEGORIES = {"A": 1, "B": 2, "C": 3, "D": 4}


@dataclass
class Road:
    lanes: int = 3
    lane_width_m: float = 3.5
    curvature_1pm: float = 0.0
    traffic_side: str = "right"
    end_m: float | None = None
    end_kind: str = "exit"
    #: A road whose curvature varies (an OpenDRIVE spiral): (s_m, curvature_1pm) points of
    #: lane 0's centre line, s from the host's start, piecewise linear, constant beyond the
    #: ends. Empty: curvature_1pm everywhere (every YAML scenario).
    curvature_points: tuple[tuple[float, float], ...] = ()

    def curvature_at(self, s_m: float) -> float:
        """Curvature of lane 0's centre line at s_m [1/m]; O(number of points)."""
        pts = self.curvature_points
        if not pts:
            return self.curvature_1pm
        if s_m <= pts[0][0]:
            return pts[0][1]
        for (s0, k0), (s1, k1) in zip(pts, pts[1:]):
            if s_m <= s1:
                return k0 + (k1 - k0) * (s_m - s0) / (s1 - s0) if s1 > s0 else k1
        return pts[-1][1]


@dataclass
class HostSpec:
    lane: int = 1
    speed_mps: float = 25.0
    length_m: float = 4.7
    width_m: float = 1.85
    wheelbase_m: float = 2.8
    accel_lag_s: float = 0.2
    steer_lag_s: float = 0.1


@dataclass
class RequestSpec:
    direction: str = "none"
    at_s: float = 0.0
    withdraw_at_s: float | None = None
    release: str = "complete"


@dataclass
class NeighbourSpec:
    id: int
    lane: int
    gap_m: float
    speed_mps: float
    length_m: float = 4.5
    width_m: float = 1.8
    behaviour: dict[str, Any] = field(default_factory=lambda: {"type": "constant"})


@dataclass
class Expect:
    behaviours: list[str] | None = None
    final_lane: int | None = None
    complete_before_s: float | None = None
    no_collision: bool = True
    aborted: bool | None = None
    cancelled: bool | None = None
    categories: list[str] | None = None
    max_abs_accel_mps2: float | None = None
    max_abs_jerk_mps3: float | None = None
    before_end: bool | None = None
    never_past_m: float | None = None
    max_switches_per_2s: int | None = None
    no_return_after_crossing: bool | None = None
    no_crossing_after_abort: bool | None = None
    limiting_rules: list[str] | None = None


@dataclass
class Scenario:
    name: str
    description: str
    duration_s: float
    road: Road
    host: HostSpec
    request: RequestSpec
    planner: dict[str, float]
    neighbours: list[NeighbourSpec]
    expect: Expect
    path: Path | None = None
    #: Actors evaluated every tick (OpenSCENARIO storyboards, CommonRoad recordings): an
    #: object with start(world) -> a run with before_step, moves, move, request and stopped
    #: (lcptools.formats.script). None for YAML scenarios.
    script: Any = None


class _Ctx:
    def __init__(self, path: str) -> None:
        self.path = path

    def fail(self, where: str, expected: str, got: Any) -> NoReturn:
        raise ScenarioError(f"{self.path}: {where}: expected {expected}, got {got!r}")

    def mapping(self, d: Any, where: str, allowed: set[str]) -> dict[str, Any]:
        if d is None:
            return {}
        if not isinstance(d, dict):
            self.fail(where, "a mapping", d)
        for k in d:
            if k not in allowed:
                raise ScenarioError(f"{self.path}: {where}.{k}: unknown key (allowed: {', '.join(sorted(allowed))})")
        return d

    def opt_num(self, d: dict[str, Any], key: str, where: str, default: float | None, lo: float,
                hi: float) -> float | None:
        v = d.get(key, default)
        if v is None:
            return None
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not (lo <= float(v) <= hi):
            self.fail(f"{where}.{key}", f"a number in [{lo}, {hi}]", v)
        return float(v)

    def num(self, d: dict[str, Any], key: str, where: str, default: float | None, lo: float, hi: float) -> float:
        v = self.opt_num(d, key, where, default, lo, hi)
        if v is None:
            self.fail(f"{where}.{key}", f"a number in [{lo}, {hi}]", v)
        assert v is not None
        return v

    def opt_integer(self, d: dict[str, Any], key: str, where: str, default: int | None, lo: int,
                    hi: int) -> int | None:
        v = d.get(key, default)
        if v is None:
            return None
        if isinstance(v, bool) or not isinstance(v, int) or not (lo <= v <= hi):
            self.fail(f"{where}.{key}", f"a whole number in [{lo}, {hi}]", v)
        return int(v)

    def integer(self, d: dict[str, Any], key: str, where: str, default: int | None, lo: int, hi: int) -> int:
        v = self.opt_integer(d, key, where, default, lo, hi)
        if v is None:
            self.fail(f"{where}.{key}", f"a whole number in [{lo}, {hi}]", v)
        assert v is not None
        return v

    def choice(self, d: dict[str, Any], key: str, where: str, default: str, options: list[str]) -> str:
        v = d.get(key, default)
        if v not in options:
            self.fail(f"{where}.{key}", "one of " + ", ".join(options), v)
        return str(v)

    def flag(self, d: dict[str, Any], key: str, where: str, default: bool | None) -> bool | None:
        v = d.get(key, default)
        if v is not None and not isinstance(v, bool):
            self.fail(f"{where}.{key}", "true or false", v)
        return v


def _behaviour(c: _Ctx, b: Any, where: str, lanes: int) -> dict[str, Any]:
    if b is None or b == "constant":
        return {"type": "constant"}
    if not isinstance(b, dict) or "type" not in b:
        c.fail(where, "constant or a mapping with a type (profile, lane_change, idm, no_overtaking_right)", b)
    t = b["type"]
    if t == "constant":
        c.mapping(b, where, {"type"})
        return {"type": "constant"}
    if t == "profile":
        c.mapping(b, where, {"type", "points"})
        pts = b.get("points")
        if not isinstance(pts, list) or not pts:
            c.fail(f"{where}.points", "a list of [t_s, speed_mps] pairs", pts)
        out = []
        last = -1.0
        for i, p in enumerate(pts):
            if (not isinstance(p, list) or len(p) != 2 or not all(isinstance(x, (int, float)) for x in p)
                    or p[0] <= last or not 0 <= p[1] <= 70):
                c.fail(f"{where}.points[{i}]", "[t_s, speed_mps] with increasing t and speed in [0, 70]", p)
            last = float(p[0])
            out.append((float(p[0]), float(p[1])))
        return {"type": "profile", "points": out}
    if t == "lane_change":
        c.mapping(b, where, {"type", "at_s", "to_lane", "duration_s", "speed_mps"})
        return {"type": "lane_change", "at_s": c.num(b, "at_s", where, None, 0, 600),
                "to_lane": c.integer(b, "to_lane", where, None, 0, lanes - 1),
                "duration_s": c.num(b, "duration_s", where, 3.0, 0.5, 20),
                "speed_mps": c.opt_num(b, "speed_mps", where, None, 0, 70)}
    if t == "idm":
        c.mapping(b, where, {"type", "desired_speed_mps", "time_gap_s"})
        return {"type": "idm", "desired_speed_mps": c.num(b, "desired_speed_mps", where, None, 0, 70),
                "time_gap_s": c.num(b, "time_gap_s", where, 1.2, 0.3, 4)}
    if t == "no_overtaking_right":
        c.mapping(b, where, {"type", "desired_speed_mps", "time_gap_s", "congested_mps"})
        return {"type": "no_overtaking_right", "desired_speed_mps": c.num(b, "desired_speed_mps", where, None, 0, 70),
                "time_gap_s": c.num(b, "time_gap_s", where, 1.2, 0.3, 4),
                "congested_mps": c.num(b, "congested_mps", where, 16.7, 0, 70)}
    c.fail(f"{where}.type", "constant, profile, lane_change, idm or no_overtaking_right", t)
    raise AssertionError


def parse(data: Any, path: str = "<scenario>") -> Scenario:
    c = _Ctx(path)
    top = c.mapping(data, "(top)", {"name", "description", "duration_s", "road", "host", "request", "planner",
                                    "neighbours", "expect"})
    r = c.mapping(top.get("road"), "road", {"lanes", "lane_width_m", "curvature_1pm", "traffic_side", "end_m",
                                            "end_kind"})
    road = Road(lanes=c.integer(r, "lanes", "road", 3, 1, 8), lane_width_m=c.num(r, "lane_width_m", "road", 3.5, 2.5, 5.5),
                curvature_1pm=c.num(r, "curvature_1pm", "road", 0.0, -0.02, 0.02),
                traffic_side=c.choice(r, "traffic_side", "road", "right", ["right", "left"]),
                end_m=c.opt_num(r, "end_m", "road", None, 1.0, 5000.0),
                end_kind=c.choice(r, "end_kind", "road", "exit", ["exit", "lane_end"]))
    h = c.mapping(top.get("host"), "host", {"lane", "speed_mps", "length_m", "width_m", "wheelbase_m",
                                            "accel_lag_s", "steer_lag_s"})
    host = HostSpec(lane=c.integer(h, "lane", "host", 1, 0, road.lanes - 1),
                    speed_mps=c.num(h, "speed_mps", "host", 25.0, 0, 70),
                    length_m=c.num(h, "length_m", "host", 4.7, 2, 20), width_m=c.num(h, "width_m", "host", 1.85, 1, 3),
                    wheelbase_m=c.num(h, "wheelbase_m", "host", 2.8, 1.5, 8),
                    accel_lag_s=c.num(h, "accel_lag_s", "host", 0.2, 0.01, 2),
                    steer_lag_s=c.num(h, "steer_lag_s", "host", 0.1, 0.01, 2))
    q = c.mapping(top.get("request"), "request", {"direction", "at_s", "withdraw_at_s", "release"})
    req = RequestSpec(direction=c.choice(q, "direction", "request", "none", list(SIDES)),
                      at_s=c.num(q, "at_s", "request", 0.0, 0, 600),
                      withdraw_at_s=c.opt_num(q, "withdraw_at_s", "request", None, 0, 600),
                      release=c.choice(q, "release", "request", "complete", ["complete", "hold"]))
    planner = top.get("planner") or {}
    if not isinstance(planner, dict) or not all(isinstance(v, (int, float)) and not isinstance(v, bool)
                                                for v in planner.values()):
        c.fail("planner", "a mapping of lcp_config_t keys to numbers", planner)
    nlist = top.get("neighbours") or []
    if not isinstance(nlist, list):
        c.fail("neighbours", "a list", nlist)
    neighbours = []
    ids = set()
    for i, n in enumerate(nlist):
        w = f"neighbours[{i}]"
        n = c.mapping(n, w, {"id", "lane", "gap_m", "speed_mps", "length_m", "width_m", "behaviour"})
        nid = c.integer(n, "id", w, None, 0, 255)
        if nid in ids:
            c.fail(f"{w}.id", "an id not used before", nid)
        ids.add(nid)
        neighbours.append(NeighbourSpec(
            id=nid, lane=c.integer(n, "lane", w, None, 0, road.lanes - 1), gap_m=c.num(n, "gap_m", w, None, -200, 200),
            speed_mps=c.num(n, "speed_mps", w, None, 0, 70), length_m=c.num(n, "length_m", w, 4.5, 0.5, 30),
            width_m=c.num(n, "width_m", w, 1.8, 0.3, 4),
            behaviour=_behaviour(c, n.get("behaviour"), f"{w}.behaviour", road.lanes)))
    e = c.mapping(top.get("expect"), "expect", {"behaviours", "final_lane", "complete_before_s", "no_collision",
                                                "aborted", "cancelled", "categories", "max_abs_accel_mps2",
                                                "max_abs_jerk_mps3", "before_end", "never_past_m",
                                                "max_switches_per_2s", "no_return_after_crossing", "no_crossing_after_abort",
                                                "limiting_rules"})
    beh = e.get("behaviours")
    if beh is not None and (not isinstance(beh, list) or not all(b in BEHAVIOURS for b in beh)):
        c.fail("expect.behaviours", "a list of " + ", ".join(BEHAVIOURS), beh)
    cats = e.get("categories")
    if cats is not None and (not isinstance(cats, list) or not all(x in CATEGORIES for x in cats)):
        c.fail("expect.categories", "a list of A, B, C, D", cats)
    rules = e.get("limiting_rules")
    known = sorted(choice_names("LCP_STATUS", "LimitingRule").values())
    if rules is not None and (not isinstance(rules, list) or not all(r in known for r in rules)):
        c.fail("expect.limiting_rules", "a list of " + ", ".join(known), rules)
    expect = Expect(behaviours=beh, limiting_rules=rules, final_lane=c.opt_integer(e, "final_lane", "expect", None, 0, road.lanes - 1),
                    complete_before_s=c.opt_num(e, "complete_before_s", "expect", None, 0, 600),
                    no_collision=bool(c.flag(e, "no_collision", "expect", True)),
                    aborted=c.flag(e, "aborted", "expect", None), cancelled=c.flag(e, "cancelled", "expect", None),
                    categories=cats,
                    max_abs_accel_mps2=c.opt_num(e, "max_abs_accel_mps2", "expect", None, 0, 20),
                    max_abs_jerk_mps3=c.opt_num(e, "max_abs_jerk_mps3", "expect", None, 0, 1000),
                    before_end=c.flag(e, "before_end", "expect", None),
                    never_past_m=c.opt_num(e, "never_past_m", "expect", None, 0, 5000),
                    max_switches_per_2s=c.opt_integer(e, "max_switches_per_2s", "expect", None, 0, 100),
                    no_return_after_crossing=c.flag(e, "no_return_after_crossing", "expect", None),
                    no_crossing_after_abort=c.flag(e, "no_crossing_after_abort", "expect", None))
    name = top.get("name") or Path(path).stem
    if not isinstance(name, str):
        c.fail("name", "a string", name)
    return Scenario(name=name, description=str(top.get("description", "")),
                    duration_s=c.num(top, "duration_s", "(top)", 30.0, 0.1, 600),
                    road=road, host=host, request=req, planner={k: float(v) for k, v in planner.items()},
                    neighbours=neighbours, expect=expect, path=Path(path))


def load(path: str | Path) -> Scenario:
    p = Path(path)
    try:
        text = p.read_text()
    except OSError as e:
        raise ScenarioError(f"{p}: cannot read: {e.strerror}") from None
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as e:
        raise ScenarioError(f"{p}: not valid YAML: {e}") from None
    return parse(data, str(p))
