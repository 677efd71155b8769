# SPDX-License-Identifier: Apache-2.0
"""An lcp scenario as OpenSCENARIO 1.2 + OpenDRIVE, written with scenariogeneration.

The road is one line or arc whose reference line is lane 0's centre (lcptools.formats.xodr),
the host is `Ego`, neighbour N is `carN`; Init teleports them onto their lanes at the exported
host start and gives their speeds. The story renders the behaviours in standard actions for
other tools: the request as the host's RelativeLaneChangeAction at its time (a withdrawal as
one of 0 lanes), a neighbour lane change as an AbsoluteLaneChangeAction at its time (cubic,
its duration) with its speed as an AbsoluteSpeedAction, a speed profile as linear
SpeedActions between its points; IDM neighbours keep their speed there. The stop trigger is
the duration. What only lcp's world plays exactly rides along as properties: `lcp.scenario`
on Ego (name, description, duration, planner, expect, request, road end, host lags) and
`lcp.id` / `lcp.behaviour` on each neighbour; lcptools.formats.xosc reads them back.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any

import yaml

from lcptools.formats import xodr
from lcptools.formats.xosc import S_HOST_M
from lcptools.scenario import Scenario


def _plain(x: Any) -> Any:
    if isinstance(x, dict):
        return {k: _plain(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_plain(v) for v in x]
    return x


def _flow(x: Any) -> str:
    return yaml.safe_dump(_plain(x), default_flow_style=True, sort_keys=False, width=10_000).strip()


def lcp_properties(sc: Scenario) -> dict[str, Any]:
    """What the standard elements do not carry, as lcp YAML keys."""
    r = sc.road
    road: dict[str, Any] = {}
    if r.end_m is not None:
        road = {"end_m": r.end_m, "end_kind": r.end_kind}
    h = sc.host
    return {"name": sc.name, "description": sc.description, "duration_s": sc.duration_s,
            "road": road,
            "host": {"wheelbase_m": h.wheelbase_m, "accel_lag_s": h.accel_lag_s, "steer_lag_s": h.steer_lag_s},
            "request": dataclasses.asdict(sc.request), "planner": dict(sc.planner),
            "expect": {k: v for k, v in dataclasses.asdict(sc.expect).items() if v is not None}}


def road_length_m(sc: Scenario) -> float:
    v = max([40.0, sc.host.speed_mps] + [n.speed_mps for n in sc.neighbours]
            + [float(n.behaviour.get("desired_speed_mps") or 0.0) for n in sc.neighbours]
            + [p[1] for n in sc.neighbours for p in n.behaviour.get("points", [])])
    gap = max([0.0] + [n.gap_m for n in sc.neighbours])
    return float(round(S_HOST_M + gap + 300.0 + v * sc.duration_s))


def write(sc: Scenario, out: str | Path) -> tuple[Path, Path]:
    """Write OUT.xosc and OUT.xodr beside it; returns both paths."""
    from scenariogeneration import xosc  # noqa: local import keeps --help fast

    if sc.road.curvature_points:
        raise ValueError(f"{sc.name}: a road of varying curvature cannot be exported (lcp writes lines and arcs)")
    out = Path(out)
    road_file = out.with_suffix(".xodr")
    r = sc.road
    xodr.write(road_file, lanes=r.lanes, lane_width_m=r.lane_width_m, curvature_1pm=r.curvature_1pm,
               length_m=road_length_m(sc), traffic_side=r.traffic_side, name=sc.name)

    def lane_id(i: int) -> int:
        return -(r.lanes - i) if r.traffic_side == "right" else i + 1

    def vehicle(name: str, length: float, width: float, wheelbase: float, props: dict[str, str]) -> Any:
        # Center x = 0: the position of a vehicle is its box centre, as in lcp's world.
        bb = xosc.BoundingBox(width, length, 1.5, 0.0, 0.0, 0.75)
        front = xosc.Axle(0.0, 0.6, width - 0.2, 0.5 * wheelbase, 0.3)
        rear = xosc.Axle(0.0, 0.6, width - 0.2, -0.5 * wheelbase, 0.3)
        v = xosc.Vehicle(name, xosc.VehicleCategory.car, bb, front, rear, 70, 10, 10)
        for k, val in props.items():
            v.add_property(k, val)
        return v

    ent = xosc.Entities()
    ent.add_scenario_object("Ego", vehicle("Ego", sc.host.length_m, sc.host.width_m, sc.host.wheelbase_m,
                                           {"lcp.scenario": _flow(lcp_properties(sc))}))
    for n in sc.neighbours:
        ent.add_scenario_object(f"car{n.id}", vehicle(f"car{n.id}", n.length_m, n.width_m, 2.8,
                                                      {"lcp.id": str(n.id), "lcp.behaviour": _flow(n.behaviour)}))
    init = xosc.Init()
    step = xosc.TransitionDynamics(xosc.DynamicsShapes.step, xosc.DynamicsDimension.time, 0)
    init.add_init_action("Ego", xosc.TeleportAction(xosc.LanePosition(S_HOST_M, 0, lane_id(sc.host.lane), 1)))
    init.add_init_action("Ego", xosc.AbsoluteSpeedAction(sc.host.speed_mps, step))
    for n in sc.neighbours:
        init.add_init_action(f"car{n.id}", xosc.TeleportAction(xosc.LanePosition(S_HOST_M + n.gap_m, 0,
                                                                                  lane_id(n.lane), 1)))
        init.add_init_action(f"car{n.id}", xosc.AbsoluteSpeedAction(n.speed_mps, step))

    def at(t: float, name: str) -> Any:
        return xosc.ValueTrigger(name, 0, xosc.ConditionEdge.none,
                                 xosc.SimulationTimeCondition(t, xosc.Rule.greaterOrEqual))

    def event(name: str, t: float, action_name: str, action: Any) -> Any:
        e = xosc.Event(name, xosc.Priority.parallel)
        e.add_action(action_name, action)
        e.add_trigger(at(t, f"{name}_at"))
        return e

    groups = []
    rq = sc.request
    man = xosc.Maneuver("driver")
    if rq.direction != "none":
        dyn = xosc.TransitionDynamics(xosc.DynamicsShapes.sinusoidal, xosc.DynamicsDimension.time, 4)
        man.add_event(event("request", rq.at_s, "request_lane_change",
                            xosc.RelativeLaneChangeAction(1 if rq.direction == "left" else -1, "Ego", dyn)))
        if rq.withdraw_at_s is not None:
            man.add_event(event("withdraw", rq.withdraw_at_s, "withdraw_request",
                                xosc.RelativeLaneChangeAction(0, "Ego", dyn)))
        groups.append(("Ego", man))
    for n in sc.neighbours:
        b = n.behaviour
        name = f"car{n.id}"
        m = xosc.Maneuver(f"{name}_behaviour")
        if b["type"] == "lane_change":
            m.add_event(event(f"{name}_lane_change", b["at_s"], f"{name}_lane_change_action", xosc.AbsoluteLaneChangeAction(
                lane_id(b["to_lane"]), xosc.TransitionDynamics(xosc.DynamicsShapes.cubic, xosc.DynamicsDimension.time,
                                                               b["duration_s"]))))
            if b.get("speed_mps") is not None:
                m.add_event(event(f"{name}_speed", 0.0, f"{name}_speed_action", xosc.AbsoluteSpeedAction(
                    b["speed_mps"], xosc.TransitionDynamics(xosc.DynamicsShapes.linear, xosc.DynamicsDimension.rate,
                                                            2.0))))
        elif b["type"] == "profile":
            pts = b["points"]
            m.add_event(event(f"{name}_speed_0", 0.0, f"{name}_speed_0_action", xosc.AbsoluteSpeedAction(
                pts[0][1], xosc.TransitionDynamics(xosc.DynamicsShapes.linear, xosc.DynamicsDimension.rate, 3.0))))
            for i, ((t0, _), (t1, v1)) in enumerate(zip(pts, pts[1:]), 1):
                m.add_event(event(f"{name}_speed_{i}", t0, f"{name}_speed_{i}_action", xosc.AbsoluteSpeedAction(
                    v1, xosc.TransitionDynamics(xosc.DynamicsShapes.linear, xosc.DynamicsDimension.time, t1 - t0))))
        else:
            continue
        groups.append((name, m))
    stop = xosc.ValueTrigger("duration", 0, xosc.ConditionEdge.none,
                             xosc.SimulationTimeCondition(sc.duration_s, xosc.Rule.greaterThan), "stop")
    sb = xosc.StoryBoard(init, stop)
    if groups:
        act = xosc.Act("lcp_act", at(0.0, "lcp_act_start"))
        for actor, m in groups:
            mg = xosc.ManeuverGroup(f"{actor}_group")
            mg.add_actor(actor)
            mg.add_maneuver(m)
            act.add_maneuver_group(mg)
        story = xosc.Story("lcp_story")
        story.add_act(act)
        sb.add_story(story)
    doc = xosc.Scenario(sc.name, "lcp convert", xosc.ParameterDeclarations(), ent, sb,
                        xosc.RoadNetwork(roadfile=road_file.name), xosc.Catalog(), osc_minor_version=2)
    doc.write_xml(str(out))
    return out, road_file
