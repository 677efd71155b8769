# SPDX-License-Identifier: Apache-2.0
"""OpenSCENARIO 1.0-1.3 (.xosc): read into an lcp Scenario with a storyboard script, write
an lcp Scenario as .xosc + .xodr.

Reading (the standard library's XML parser) takes the subset lcp's world can play: the road
of the RoadNetwork's LogicFile (lcptools.formats.xodr), vehicles with bounding boxes, Init
TeleportAction (LanePosition or WorldPosition) and AbsoluteTargetSpeed, story SpeedActions and
LaneChangeActions under SimulationTime, StoryboardElementState, RelativeDistance and
TimeHeadway conditions, and the stop trigger. Any other element is a one-line error with its
path. The host is the entity named Ego or hero (or --host NAME); its LaneChangeActions are
the driver's requests (left or right from the target lane), not motions; the planner drives it.

Writing (scenariogeneration's classes) renders an lcp YAML scenario in standard actions that
other tools play (request as the host's lane change, neighbour lane changes and speed
profiles as events at simulation times) and keeps what OpenSCENARIO cannot say exactly (the
expectations, planner settings, IDM neighbours, the quintic lane change of lcp's world) as
`lcp.*` properties of the vehicles. Reading a file with those properties gives the lcp
scenario back as written: a neighbour with `lcp.behaviour` follows that behaviour, a host
with `lcp.scenario` the request in it; their story events are the rendering for other tools.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from lcptools import scenario as scn
from lcptools.formats import script as sp
from lcptools.formats import xodr
from lcptools.scenario import ScenarioError

HOST_NAMES = ("ego", "hero")
S_HOST_M = 250.0  # where an exported host starts on the exported road
DEFAULT_DURATION_S = 120.0  # a storyboard whose stop trigger is not a simulation time


class XoscError(ScenarioError):
    """An OpenSCENARIO file lcp cannot play: names the file and the element's path."""


@dataclass
class _Entity:
    name: str
    eid: int
    length: float
    width: float
    center_x: float
    props: dict[str, str]
    s: float | None = None
    d: float | None = None
    lane: int | None = None
    speed: float = 0.0


def _kids(el: ET.Element) -> list[ET.Element]:
    return [k for k in el if isinstance(k.tag, str)]


class _Reader:
    def __init__(self, path: Path, host: str | None) -> None:
        self.path = path
        self.host_arg = host
        self.params: dict[str, str] = {}
        self.names: set[str] = set()
        self.kinds: dict[str, str] = {}
        self.aliases: dict[str, str] = {}  # action name -> its event's
        self.event = ""

    def fail(self, where: str, msg: str) -> XoscError:
        return XoscError(f"{self.path}: {where}: {msg}")

    def unsupported(self, where: str, what: str = "") -> XoscError:
        return self.fail(where, f"not supported by lcp{': ' + what if what else ''} (see docs/scenario-formats.md)")

    def attr(self, el: ET.Element, key: str, where: str, default: str | None = None) -> str:
        v = el.get(key)
        if v is None:
            if default is not None:
                return default
            raise self.fail(where, f"attribute {key} missing")
        if v.startswith("$"):
            if v.startswith("${"):
                raise self.unsupported(f"{where}@{key}", f"the expression {v}")
            if v[1:] not in self.params:
                raise self.fail(f"{where}@{key}", f"parameter {v} is not declared")
            return self.params[v[1:]]
        return v

    def num(self, el: ET.Element, key: str, where: str, default: float | None = None) -> float:
        v = self.attr(el, key, where, None if default is None else repr(default))
        try:
            return float(v)
        except ValueError:
            raise self.fail(f"{where}@{key}", f"{v!r} is not a number") from None

    def whole(self, el: ET.Element, key: str, where: str) -> int:
        v = self.attr(el, key, where)
        try:
            return int(v)
        except ValueError:
            raise self.fail(f"{where}@{key}", f"{v!r} is not a whole number") from None

    def flag(self, el: ET.Element, key: str, where: str, default: bool) -> bool:
        v = self.attr(el, key, where, "true" if default else "false")
        if v not in ("true", "false", "1", "0"):
            raise self.fail(f"{where}@{key}", f"{v!r} is not true or false")
        return v in ("true", "1")

    def only(self, el: ET.Element, where: str, allowed: set[str]) -> list[ET.Element]:
        kids = _kids(el)
        for k in kids:
            if k.tag not in allowed:
                raise self.unsupported(f"{where}/{k.tag}")
        return kids

    def one(self, el: ET.Element, where: str, allowed: set[str]) -> ET.Element:
        kids = self.only(el, where, allowed)
        if len(kids) != 1:
            raise self.fail(where, f"expected one of {', '.join(sorted(allowed))}")
        return kids[0]

    # ---- top -----------------------------------------------------------------------

    def read(self) -> scn.Scenario:
        try:
            root = ET.parse(self.path).getroot()
        except OSError as e:
            raise XoscError(f"{self.path}: cannot read: {e.strerror}") from None
        except ET.ParseError as e:
            raise XoscError(f"{self.path}: not valid XML: {e}") from None
        if root.tag != "OpenSCENARIO":
            raise self.fail(f"/{root.tag}", "not an OpenSCENARIO file")
        top = "/OpenSCENARIO"
        kids = {k.tag: k for k in self.only(root, top, {"FileHeader", "ParameterDeclarations", "CatalogLocations",
                                                         "RoadNetwork", "Entities", "Storyboard",
                                                         "ParameterValueDistribution"})}
        if "ParameterValueDistribution" in kids:
            raise self.unsupported(f"{top}/ParameterValueDistribution", "a parameter variation, not a scenario")
        fh = kids.get("FileHeader")
        if fh is None:
            raise self.fail(top, "FileHeader missing")
        major, minor = fh.get("revMajor"), fh.get("revMinor")
        if major != "1" or minor not in ("0", "1", "2", "3"):
            raise self.unsupported(f"{top}/FileHeader", f"OpenSCENARIO {major}.{minor} (lcp reads 1.0-1.3)")
        pd = kids.get("ParameterDeclarations")
        if pd is not None:
            for i, p in enumerate(self.only(pd, f"{top}/ParameterDeclarations", {"ParameterDeclaration"})):
                w = f"{top}/ParameterDeclarations/ParameterDeclaration[{i}]"
                if _kids(p):
                    raise self.unsupported(f"{w}/{_kids(p)[0].tag}")
                self.params[self.attr(p, "name", w)] = self.attr(p, "value", w)
        cl = kids.get("CatalogLocations")
        if cl is not None and _kids(cl):
            raise self.unsupported(f"{top}/CatalogLocations/{_kids(cl)[0].tag}", "catalogs")
        rn = kids.get("RoadNetwork")
        if rn is None:
            raise self.fail(top, "RoadNetwork missing")
        self.road = self._road(rn, f"{top}/RoadNetwork")
        ents = kids.get("Entities")
        if ents is None:
            raise self.fail(top, "Entities missing")
        self.entities = self._entities(ents, f"{top}/Entities")
        sb = kids.get("Storyboard")
        if sb is None:
            raise self.fail(top, "Storyboard missing")
        return self._storyboard(sb, f"{top}/Storyboard")

    def _road(self, rn: ET.Element, where: str) -> xodr.XodrRoad:
        kids = {k.tag: k for k in self.only(rn, where, {"LogicFile", "SceneGraphFile", "TrafficSignals"})}
        if "TrafficSignals" in kids and _kids(kids["TrafficSignals"]):
            raise self.unsupported(f"{where}/TrafficSignals")
        lf = kids.get("LogicFile")
        if lf is None:
            raise self.fail(where, "LogicFile missing (lcp needs the OpenDRIVE road)")
        fp = Path(self.attr(lf, "filepath", f"{where}/LogicFile"))
        if not fp.is_absolute():
            fp = self.path.parent / fp
        return xodr.read(fp)

    def _entities(self, ents: ET.Element, where: str) -> dict[str, _Entity]:
        out: dict[str, _Entity] = {}
        nid = 0
        objs = self.only(ents, where, {"ScenarioObject", "EntitySelection"})
        names = [self.attr(o, "name", f"{where}/{o.tag}") for o in objs]
        host = self._host_name(names, where)
        for o, name in zip(objs, names):
            w = f"{where}/{o.tag}[@name={name}]"
            if o.tag == "EntitySelection":
                raise self.unsupported(w)
            kids = self.only(o, w, {"Vehicle", "ObjectController", "CatalogReference", "Pedestrian", "MiscObject",
                                    "ExternalObjectReference"})
            obj = [k for k in kids if k.tag != "ObjectController"]
            if len(obj) != 1:
                raise self.fail(w, "expected one Vehicle")
            if obj[0].tag != "Vehicle":
                raise self.unsupported(f"{w}/{obj[0].tag}", "lcp plays vehicles")
            for k in kids:
                if k.tag == "ObjectController" and name != host and _kids(k):
                    raise self.unsupported(f"{w}/ObjectController", "controllers of other vehicles")
            v = obj[0]
            vw = f"{w}/Vehicle"
            bb = v.find("BoundingBox")
            if bb is None or bb.find("Dimensions") is None or bb.find("Center") is None:
                raise self.fail(vw, "BoundingBox with Center and Dimensions missing")
            dims, cen = bb.find("Dimensions"), bb.find("Center")
            assert dims is not None and cen is not None
            props: dict[str, str] = {}
            pe = v.find("Properties")
            if pe is not None:
                for i, p in enumerate(pe.findall("Property")):
                    props[self.attr(p, "name", f"{vw}/Properties/Property[{i}]")] = self.attr(
                        p, "value", f"{vw}/Properties/Property[{i}]")
            if name == host:
                eid = sp.HOST
            else:
                nid += 1
                try:
                    eid = int(props.get("lcp.id", nid))
                except ValueError:
                    raise self.fail(f"{vw}/Properties", f"lcp.id {props['lcp.id']!r} is not a whole number") from None
            out[name] = _Entity(name, eid, self.num(dims, "length", f"{vw}/BoundingBox/Dimensions"),
                                self.num(dims, "width", f"{vw}/BoundingBox/Dimensions"),
                                self.num(cen, "x", f"{vw}/BoundingBox/Center"), props)
        if len({e.eid for e in out.values()}) != len(out):
            raise self.fail(where, "two vehicles with the same lcp.id")
        return out

    def _host_name(self, names: list[str], where: str) -> str:
        if self.host_arg is not None:
            if self.host_arg not in names:
                raise self.fail(where, f"no entity named {self.host_arg!r} (--host); entities: {', '.join(names)}")
            return self.host_arg
        cands = [n for n in names if n.lower() in HOST_NAMES]
        if len(cands) != 1:
            raise self.fail(where, f"no host: name one entity Ego or hero, or give --host NAME (entities: "
                            f"{', '.join(names)})")
        return cands[0]

    def _entity(self, ref: str, where: str) -> _Entity:
        if ref not in self.entities:
            raise self.fail(where, f"entity {ref!r} is not declared in Entities")
        return self.entities[ref]

    # ---- positions and init --------------------------------------------------------

    def _position(self, pos: ET.Element, where: str, e: _Entity) -> tuple[float, float]:
        """(s of lane 0's centre frame from the road start, d) of an entity's centre."""
        p = self.one(pos, where, {"LanePosition", "WorldPosition", "RoadPosition", "RelativeLanePosition",
                                  "RelativeWorldPosition", "RelativeObjectPosition", "RelativeRoadPosition",
                                  "RoutePosition", "GeoPosition", "TrajectoryPosition"})
        w = f"{where}/{p.tag}"
        r = self.road
        if p.tag == "LanePosition":
            if self.attr(p, "roadId", w) != r.road_id:
                raise self.fail(w, f"road {p.get('roadId')} is not the road {r.road_id} of the LogicFile")
            o = p.find("Orientation")
            if o is not None and any(abs(self.num(o, k, f"{w}/Orientation", 0.0)) > 1e-9 for k in ("h", "p", "r")):
                raise self.unsupported(f"{w}/Orientation", "a vehicle not along its lane")
            lane = r.lane_index(self.whole(p, "laneId", w), w)
            s = self.num(p, "s", w)
            t = r.t0_m + lane * r.lane_width_m + self.num(p, "offset", w, 0.0)
            h = 0.0
        elif p.tag == "WorldPosition":
            s, t, h_road = r.project(self.num(p, "x", w), self.num(p, "y", w), w)
            h = self.num(p, "h", w, h_road) - h_road
            if abs(math.remainder(h, 2 * math.pi)) > 0.1:
                raise self.unsupported(f"{w}@h", "a vehicle not along the road (heading differs by "
                                       f"{math.degrees(h):.0f} deg)")
        else:
            raise self.unsupported(w, "lcp reads LanePosition and WorldPosition")
        # The position is the vehicle's reference point; lcp's world moves its box centre.
        return r.s0(s) + e.center_x, t - r.t0_m

    def _init(self, init: ET.Element, where: str) -> None:
        acts = init.find("Actions")
        if acts is None:
            return
        for i, a in enumerate(self.only(acts, f"{where}/Actions", {"Private", "GlobalAction", "UserDefinedAction"})):
            w = f"{where}/Actions/{a.tag}[{i}]"
            if a.tag != "Private":
                raise self.unsupported(w)
            e = self._entity(self.attr(a, "entityRef", w), w)
            w = f"{where}/Actions/Private[@entityRef={e.name}]"
            for j, pa in enumerate(self.only(a, w, {"PrivateAction"})):
                pw = f"{w}/PrivateAction[{j}]"
                k = self.one(pa, pw, {"TeleportAction", "LongitudinalAction", "ControllerAction", "LateralAction",
                                      "VisibilityAction", "SynchronizeAction", "ActivateControllerAction",
                                      "RoutingAction", "AppearanceAction", "TrailerAction"})
                if k.tag == "TeleportAction":
                    pos = k.find("Position")
                    if pos is None:
                        raise self.fail(f"{pw}/TeleportAction", "Position missing")
                    e.s, e.d = self._position(pos, f"{pw}/TeleportAction/Position", e)
                elif k.tag == "LongitudinalAction":
                    sa = self.one(k, f"{pw}/LongitudinalAction", {"SpeedAction", "LongitudinalDistanceAction",
                                                                  "SpeedProfileAction"})
                    sw = f"{pw}/LongitudinalAction/{sa.tag}"
                    if sa.tag != "SpeedAction":
                        raise self.unsupported(sw)
                    tgt = sa.find("SpeedActionTarget")
                    a_t = tgt.find("AbsoluteTargetSpeed") if tgt is not None else None
                    if a_t is None:
                        raise self.unsupported(f"{sw}/SpeedActionTarget", "Init speeds are AbsoluteTargetSpeed")
                    e.speed = self.num(a_t, "value", f"{sw}/SpeedActionTarget/AbsoluteTargetSpeed")
                elif k.tag in ("ControllerAction", "ActivateControllerAction") and e.eid == sp.HOST:
                    continue  # lcp-ecu is the host's controller
                else:
                    raise self.unsupported(f"{pw}/{k.tag}")

    # ---- triggers ------------------------------------------------------------------

    def _trigger(self, tr: ET.Element | None, where: str) -> sp.Trigger | None:
        if tr is None:
            return None
        groups = []
        for i, g in enumerate(self.only(tr, where, {"ConditionGroup"})):
            gw = f"{where}/ConditionGroup[{i}]"
            groups.append(tuple(self._condition(c, f"{gw}/Condition[{j}]")
                                for j, c in enumerate(self.only(g, gw, {"Condition"}))))
        if not groups:
            return None
        return sp.Trigger(tuple(groups))

    def _rule(self, el: ET.Element, where: str) -> str:
        r = self.attr(el, "rule", where)
        if r not in sp.RULES:
            raise self.fail(f"{where}@rule", f"{r!r} is not one of {', '.join(sp.RULES)}")
        return r

    def _condition(self, c: ET.Element, where: str) -> sp.Condition:
        name = self.attr(c, "name", where, "")
        where = f"{where[:where.rfind('/')]}/Condition[@name={name}]" if name else where
        edge = self.attr(c, "conditionEdge", where)
        if edge not in ("rising", "falling", "risingOrFalling", "none"):
            raise self.fail(f"{where}@conditionEdge", f"{edge!r} is not rising, falling, risingOrFalling or none")
        delay = self.num(c, "delay", where, 0.0)
        k = self.one(c, where, {"ByValueCondition", "ByEntityCondition"})
        kw = f"{where}/{k.tag}"
        if k.tag == "ByValueCondition":
            v = self.one(k, kw, {"SimulationTimeCondition", "StoryboardElementStateCondition", "ParameterCondition",
                                 "TimeOfDayCondition", "UserDefinedValueCondition", "TrafficSignalCondition",
                                 "TrafficSignalControllerCondition", "VariableCondition"})
            vw = f"{kw}/{v.tag}"
            if v.tag == "SimulationTimeCondition":
                return sp.Condition(name, "time", edge, delay, self._rule(v, vw), self.num(v, "value", vw))
            if v.tag == "StoryboardElementStateCondition":
                ref = self.attr(v, "storyboardElementRef", vw)
                st = self.attr(v, "state", vw)
                states = ("startTransition", "endTransition", "stopTransition", "skipTransition", "completeState",
                          "runningState", "standbyState")
                if st not in states:
                    raise self.fail(f"{vw}@state", f"{st!r} is not one of {', '.join(states)}")
                self.refs.append((ref, vw))
                return sp.Condition(name, "state", edge, delay, ref=ref, state=st)  # action refs: see aliases
            raise self.unsupported(vw)
        te = k.find("TriggeringEntities")
        ec = k.find("EntityCondition")
        if te is None or ec is None:
            raise self.fail(kw, "TriggeringEntities and EntityCondition expected")
        rule_all = self.attr(te, "triggeringEntitiesRule", f"{kw}/TriggeringEntities") == "all"
        trig = tuple(self._entity(self.attr(r, "entityRef", f"{kw}/TriggeringEntities/EntityRef"),
                                  f"{kw}/TriggeringEntities").eid
                     for r in self.only(te, f"{kw}/TriggeringEntities", {"EntityRef"}))
        x = self.one(ec, f"{kw}/EntityCondition",
                     {"RelativeDistanceCondition", "TimeHeadwayCondition", "EndOfRoadCondition", "CollisionCondition",
                      "OffroadCondition", "TimeToCollisionCondition", "AccelerationCondition",
                      "StandStillCondition", "SpeedCondition", "RelativeSpeedCondition", "TraveledDistanceCondition",
                      "ReachPositionCondition", "DistanceCondition", "RelativeClearanceCondition", "AngleCondition",
                      "RelativeAngleCondition"})
        xw = f"{kw}/EntityCondition/{x.tag}"
        if x.tag not in ("RelativeDistanceCondition", "TimeHeadwayCondition"):
            raise self.unsupported(xw)
        ref_id = self._entity(self.attr(x, "entityRef", xw), xw).eid
        if x.get("coordinateSystem") not in (None, "entity", "road", "lane"):
            raise self.unsupported(f"{xw}@coordinateSystem", f"{x.get('coordinateSystem')}")
        if x.tag == "RelativeDistanceCondition":
            dt = self.attr(x, "relativeDistanceType", xw)
            if dt not in ("longitudinal", "lateral", "cartesianDistance", "euclidianDistance"):
                raise self.unsupported(f"{xw}@relativeDistanceType", dt)
            return sp.Condition(name, "distance", edge, delay, self._rule(x, xw), self.num(x, "value", xw),
                                triggering=trig, all_entities=rule_all, entity=ref_id,
                                dist_type="cartesianDistance" if dt == "euclidianDistance" else dt,
                                freespace=self.flag(x, "freespace", xw, False))
        if x.get("relativeDistanceType") not in (None, "longitudinal"):
            raise self.unsupported(f"{xw}@relativeDistanceType", f"{x.get('relativeDistanceType')} headway")
        return sp.Condition(name, "headway", edge, delay, self._rule(x, xw), self.num(x, "value", xw),
                            triggering=trig, all_entities=rule_all, entity=ref_id,
                            freespace=self.flag(x, "freespace", xw, False))

    # ---- story ---------------------------------------------------------------------

    def _named(self, el: ET.Element, where: str, kind: str) -> tuple[str, str]:
        name = self.attr(el, "name", where)
        w = f"{where}[@name={name}]"
        if kind == "action":
            self.aliases.setdefault(name, self.event)  # an action's state is its event's
            return name, w
        if name in self.kinds:
            raise self.fail(w, "a second storyboard element of this name (lcp needs unique names)")
        self.kinds[name] = kind
        self.names.add(name)
        if kind == "event":
            self.event = name
        return name, w

    def _dynamics(self, d: ET.Element | None, where: str) -> tuple[str, str, float]:
        if d is None:
            raise self.fail(where, "dynamics missing")
        shape = self.attr(d, "dynamicsShape", where)
        dim = self.attr(d, "dynamicsDimension", where)
        if shape not in ("step", "linear", "cubic", "sinusoidal"):
            raise self.unsupported(f"{where}@dynamicsShape", shape)
        if dim not in ("time", "distance", "rate"):
            raise self.unsupported(f"{where}@dynamicsDimension", dim)
        val = self.num(d, "value", where)
        if val < 0 or (shape != "step" and val <= 0):
            raise self.fail(f"{where}@value", f"{val:g} is not a positive duration, distance or rate")
        return shape, dim, val

    def _action(self, a: ET.Element, where: str, actors: list[_Entity]) -> list[sp.Action]:
        name, w = self._named(a, where, "action")
        pa = self.one(a, w, {"PrivateAction", "GlobalAction", "UserDefinedAction"})
        pw = f"{w}/{pa.tag}"
        if pa.tag != "PrivateAction":
            raise self.unsupported(pw)
        k = self.one(pa, pw, {"LongitudinalAction", "LateralAction", "TeleportAction", "ControllerAction",
                              "VisibilityAction", "SynchronizeAction", "ActivateControllerAction", "RoutingAction",
                              "AppearanceAction", "TrailerAction"})
        kw = f"{pw}/{k.tag}"
        out = []
        if k.tag == "LongitudinalAction":
            sa = self.one(k, kw, {"SpeedAction", "LongitudinalDistanceAction", "SpeedProfileAction"})
            sw = f"{kw}/{sa.tag}"
            if sa.tag != "SpeedAction":
                raise self.unsupported(sw)
            shape, dim, val = self._dynamics(sa.find("SpeedActionDynamics"), f"{sw}/SpeedActionDynamics")
            tgt = sa.find("SpeedActionTarget")
            if tgt is None:
                raise self.fail(sw, "SpeedActionTarget missing")
            t = self.one(tgt, f"{sw}/SpeedActionTarget", {"AbsoluteTargetSpeed", "RelativeTargetSpeed"})
            tw = f"{sw}/SpeedActionTarget/{t.tag}"
            for e in actors:
                if e.eid == sp.HOST:
                    raise self.unsupported(sw, f"a SpeedAction on the host {e.name} (lcp-ecu drives it)")
                if t.tag == "AbsoluteTargetSpeed":
                    out.append(sp.Action(name, e.eid, "speed", shape, dim, val, speed_mps=self.num(t, "value", tw)))
                else:
                    vt = self.attr(t, "speedTargetValueType", tw)
                    if vt not in ("delta", "factor"):
                        raise self.fail(f"{tw}@speedTargetValueType", f"{vt!r} is not delta or factor")
                    out.append(sp.Action(name, e.eid, "speed", shape, dim, val,
                                         rel_entity=self._entity(self.attr(t, "entityRef", tw), tw).eid,
                                         rel_value=self.num(t, "value", tw), rel_factor=vt == "factor",
                                         continuous=self.flag(t, "continuous", tw, False)))
            return out
        if k.tag == "LateralAction":
            la = self.one(k, kw, {"LaneChangeAction", "LaneOffsetAction", "LateralDistanceAction"})
            lw = f"{kw}/{la.tag}"
            if la.tag != "LaneChangeAction":
                raise self.unsupported(lw)
            shape, dim, val = self._dynamics(la.find("LaneChangeActionDynamics"), f"{lw}/LaneChangeActionDynamics")
            tgt = la.find("LaneChangeTarget")
            if tgt is None:
                raise self.fail(lw, "LaneChangeTarget missing")
            t = self.one(tgt, f"{lw}/LaneChangeTarget", {"AbsoluteTargetLane", "RelativeTargetLane"})
            tw = f"{lw}/LaneChangeTarget/{t.tag}"
            off = self.num(la, "targetLaneOffset", lw, 0.0)
            for e in actors:
                if t.tag == "AbsoluteTargetLane":
                    lane = self.road.lane_index(self.whole(t, "value", tw), tw)
                    out.append(sp.Action(name, e.eid, "lane", shape, dim, val, lane=lane, lane_offset_m=off))
                else:
                    out.append(sp.Action(name, e.eid, "lane", shape, dim, val,
                                         rel_entity=self._entity(self.attr(t, "entityRef", tw), tw).eid,
                                         rel_value=float(int(self.num(t, "value", tw))), lane_offset_m=off))
            return out
        raise self.unsupported(kw)

    def _storyboard(self, sb: ET.Element, where: str) -> scn.Scenario:
        self.refs: list[tuple[str, str]] = []
        kids = self.only(sb, where, {"Init", "Story", "StopTrigger"})
        init = sb.find("Init")
        if init is not None:
            self._init(init, f"{where}/Init")
        for e in self.entities.values():
            if e.s is None or e.d is None:
                raise self.fail(f"{where}/Init", f"no TeleportAction for {e.name}")
        acts: list[sp.Act] = []
        for st in [k for k in kids if k.tag == "Story"]:
            _, sw = self._named(st, f"{where}/Story", "story")
            for i, act in enumerate(self.only(st, sw, {"Act", "ParameterDeclarations"})):
                if act.tag == "ParameterDeclarations":
                    if _kids(act):
                        raise self.unsupported(f"{sw}/ParameterDeclarations", "story parameters")
                    continue
                acts.append(self._act(act, f"{sw}/Act"))
        for ref, w in self.refs:
            kind = self.kinds.get(ref, "action" if ref in self.aliases else None)
            if kind is None:
                raise self.fail(w, f"storyboardElementRef {ref!r} names no story element")
            if kind in ("story", "maneuverGroup"):
                raise self.unsupported(w, f"the state of a {kind} (lcp follows acts, maneuvers, events, actions)")
        stop = self._trigger(sb.find("StopTrigger"), f"{where}/StopTrigger")
        return self._scenario(acts, stop)

    def _act(self, act: ET.Element, where: str) -> sp.Act:
        name, w = self._named(act, where, "act")
        mans: list[tuple[str, tuple[sp.Event, ...]]] = []
        for mg in self.only(act, w, {"ManeuverGroup", "StartTrigger", "StopTrigger"}):
            if mg.tag != "ManeuverGroup":
                continue
            _, mw = self._named(mg, f"{w}/ManeuverGroup", "maneuverGroup")
            if self.num(mg, "maximumExecutionCount", mw, 1) != 1:
                raise self.unsupported(f"{mw}@maximumExecutionCount", "maneuver groups that run more than once")
            actors: list[_Entity] = []
            for k in self.only(mg, mw, {"Actors", "Maneuver", "CatalogReference"}):
                if k.tag == "CatalogReference":
                    raise self.unsupported(f"{mw}/CatalogReference", "catalogs")
                if k.tag == "Actors":
                    for r in self.only(k, f"{mw}/Actors", {"EntityRef"}):
                        actors.append(self._entity(self.attr(r, "entityRef", f"{mw}/Actors/EntityRef"),
                                                   f"{mw}/Actors"))
            for man in mg.findall("Maneuver"):
                mname, manw = self._named(man, f"{mw}/Maneuver", "maneuver")
                events = []
                for ev in self.only(man, manw, {"Event", "ParameterDeclarations"}):
                    if ev.tag == "ParameterDeclarations":
                        if _kids(ev):
                            raise self.unsupported(f"{manw}/ParameterDeclarations", "maneuver parameters")
                        continue
                    ename, ew = self._named(ev, f"{manw}/Event", "event")
                    prio = self.attr(ev, "priority", ew)
                    if prio not in ("overwrite", "override", "skip", "parallel"):
                        raise self.fail(f"{ew}@priority", f"{prio!r} is not override, skip or parallel")
                    actions: list[sp.Action] = []
                    for a in self.only(ev, ew, {"Action", "StartTrigger"}):
                        if a.tag == "Action":
                            actions += self._action(a, f"{ew}/Action", actors)
                    events.append(sp.Event(ename, mname, "override" if prio == "overwrite" else prio,
                                           int(self.num(ev, "maximumExecutionCount", ew, 1)),
                                           self._trigger(ev.find("StartTrigger"), f"{ew}/StartTrigger"),
                                           tuple(actions)))
                mans.append((mname, tuple(events)))
        return sp.Act(name, self._trigger(act.find("StartTrigger"), f"{w}/StartTrigger"),
                      self._trigger(act.find("StopTrigger"), f"{w}/StopTrigger"), tuple(mans))

    # ---- the lcp scenario ----------------------------------------------------------

    def _scenario(self, acts: list[sp.Act], stop: sp.Trigger | None) -> scn.Scenario:
        r = self.road
        host = next(e for e in self.entities.values() if e.eid == sp.HOST)
        assert host.s is not None and host.d is not None
        if abs(host.d - round(host.d / r.lane_width_m) * r.lane_width_m) > 0.05:
            raise self.fail("/OpenSCENARIO/Storyboard/Init", f"the host {host.name} starts {host.d % r.lane_width_m:.2f} "
                            "m off its lane centre (lcp's host starts on a lane centre)")
        lane = int(round(host.d / r.lane_width_m))
        k_host, pts = r.curvature_profile(self._ref_s(host.s))
        lcp = _props_yaml(host.props.get("lcp.scenario"), f"{self.path}: {host.name} property lcp.scenario")
        for k in ("road", "host", "request", "planner", "expect"):
            if k in lcp and not isinstance(lcp[k], dict):
                raise XoscError(f"{self.path}: {host.name} property lcp.scenario: {k}: expected a mapping")
        duration = DEFAULT_DURATION_S
        if stop is not None and len(stop.groups) == 1 and len(stop.groups[0]) == 1:
            c = stop.groups[0][0]
            if c.kind == "time" and c.rule in ("greaterThan", "greaterOrEqual", "equalTo") and c.delay_s == 0:
                duration = min(600.0, max(0.1, c.value))
        duration = float(lcp.get("duration_s", duration))
        data: dict[str, Any] = {
            "name": lcp.get("name", self.path.stem), "description": lcp.get("description", ""),
            "duration_s": duration,
            "road": {"lanes": r.lanes, "lane_width_m": r.lane_width_m, "curvature_1pm": 0.0 if pts else _r(k_host),
                     "traffic_side": r.traffic_side, **lcp.get("road", {})},
            "host": {"lane": lane, "speed_mps": host.speed, "length_m": host.length, "width_m": host.width,
                     **lcp.get("host", {})},
            "request": lcp.get("request", {"direction": "none"}),
            "planner": lcp.get("planner", {"v_set_mps": host.speed} if host.speed > 0 else {}),
            "expect": lcp.get("expect", {"no_collision": True}),
            "neighbours": [],
        }
        native: set[int] = set()
        initial = []
        for e in self.entities.values():
            if e.eid == sp.HOST:
                continue
            assert e.s is not None and e.d is not None
            beh = _props_yaml(e.props.get("lcp.behaviour"), f"{self.path}: {e.name} property lcp.behaviour") \
                if "lcp.behaviour" in e.props else None
            nl = int(min(max(round(e.d / r.lane_width_m), 0), r.lanes - 1))
            data["neighbours"].append({"id": e.eid, "lane": nl, "gap_m": _r(e.s - host.s), "speed_mps": e.speed,
                                       "length_m": e.length, "width_m": e.width, **({"behaviour": beh} if beh else {})})
            if beh is not None:
                native.add(e.eid)
            initial.append((e.eid, _r(e.s - host.s), _r(e.d)))
        # Range checks of the YAML schema (gaps, speeds, sizes) with the file's name.
        try:
            sc = scn.parse(data, str(self.path))
        except ScenarioError as ex:
            raise XoscError(str(ex).replace("neighbours[", "vehicle [")) from None
        if pts:
            sc.road.curvature_points = pts
        # The storyboard, less what the lcp.* properties already say.
        keep_host = "lcp.scenario" not in host.props
        acts2 = tuple(sp.Act(a.name, a.start, a.stop, tuple(
            (m, tuple(sp.Event(e.name, e.maneuver, e.priority, e.max_count, e.start, tuple(
                x for x in e.actions if x.entity not in native and (keep_host or x.entity != sp.HOST)))
                for e in evs)) for m, evs in a.maneuvers)) for a in acts)
        board = sp.Storyboard(acts2, stop, tuple(sorted(self.aliases.items())), tuple((e.eid, e.name) for e in self.entities.values()),
                              tuple((e.eid, e.length, e.width) for e in self.entities.values()),
                              r.lane_width_m, r.lanes, tuple(x for x in initial if x[0] not in native))
        has_actions = any(x for a in acts2 for _, evs in a.maneuvers for e in evs for x in e.actions)
        lanes = {n.id: n.lane for n in sc.neighbours}
        off_centre = any(abs(d - lanes[i] * r.lane_width_m) > 1e-9 for i, _, d in initial if i not in native)
        stop_is_duration = stop is None or (duration != DEFAULT_DURATION_S and len(stop.groups) == 1
                                            and len(stop.groups[0]) == 1 and stop.groups[0][0].kind == "time")
        if has_actions or off_centre or not stop_is_duration:
            sc.script = board
        return sc

    def _ref_s(self, s0: float) -> float:
        """Reference-line s of a lane-0 arc length (inverse of XodrRoad.s0, by bisection)."""
        lo, hi = 0.0, self.road.length_m * 2 + 1.0
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            if self.road.s0(mid) < s0:
                lo = mid
            else:
                hi = mid
        return lo


def _r(x: float) -> float:
    """Numbers as an lcp file would write them (drops the float noise of the road frame)."""
    return float(round(x, 9)) + 0.0


def _props_yaml(text: str | None, where: str) -> dict[str, Any]:
    if text is None:
        return {}
    try:
        v = yaml.safe_load(text)
    except yaml.YAMLError:
        raise XoscError(f"{where}: not valid YAML") from None
    if not isinstance(v, dict):
        raise XoscError(f"{where}: expected a mapping")
    return v


def load(path: str | Path, host: str | None = None) -> scn.Scenario:
    return _Reader(Path(path), host).read()
