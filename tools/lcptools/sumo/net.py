# SPDX-License-Identifier: Apache-2.0
"""SUMO inputs of a world: the network (netconvert from plain XML) and the demand.

The network depends only on the road, so it is built once per road into a cache
folder (named by a hash of the plain XML) and shared by every episode and worker.
The demand is generated here, not by SUMO's flows, so that it depends only on the
seed: a spatial Poisson fill of the road at t = 0 and Poisson departures at the
entrance of every main lane, desired speeds from the world's speed-factor spread.
The host and SUMO's reference driver therefore meet exactly the same vehicles.
"""

from __future__ import annotations

import hashlib
import os
import subprocess
import tempfile
from dataclasses import dataclass
from pathlib import Path
from xml.sax.saxutils import quoteattr

import numpy as np

from lcptools.sumo.road import Road
from lcptools.sumo.worldfile import SumoWorld

#: Ordinary traffic: a passenger car; SL2015 is SUMO's sublane lane-change model.
CAR_LENGTH_M = 4.5
CAR_WIDTH_M = 1.8
#: The deceleration the cars behind lcp's host assume it can brake with [m/s^2]: SUMO's
#: default decel of a passenger car, the one every other car and SUMO's own host declare.
HOST_APPARENT_DECEL_MPS2 = 4.5
#: Lateral resolution of the sublane model [m] (SUMO's --lateral-resolution).
LATERAL_RESOLUTION_M = 0.8


#: The initial fill leaves the host's lane free this far behind / ahead of it [m]; the
#: host is then inserted without SUMO's checks (a slow leader 40 m ahead is lcp's job).
HOST_CLEAR_BACK_M = 60.0
HOST_CLEAR_FRONT_M = 40.0
#: Vehicles placed on the road at t = 0 are checked against their leader only: a follower
#: placed at a 1 s gap adapts (SUMO's default checks would refuse a third of the fill).
FILL_CHECKS = "leaderGap speedLimit"


#: SUMO simulates the traffic in this window around the host [m]; vehicles that leave
#: it are removed (the bridge culls every CULL_EVERY ticks), and the initial fill covers
#: it only. The sublane model costs ~20 us per vehicle and step, so this window is what
#: makes the co-simulation fast; a vehicle behind it would need to close 300 m to reach
#: the object list's range.
WINDOW_BACK_M = 500.0
WINDOW_FRONT_M = 800.0


class SumoSetupError(RuntimeError):
    pass


def sumo_home() -> Path:
    """SUMO_HOME of the eclipse-sumo wheel (its bin/ holds sumo and netconvert)."""
    try:
        import sumo  # type: ignore[import-untyped]
    except ImportError:
        raise SumoSetupError("SUMO is not installed in this venv (tools/requirements.txt pins eclipse-sumo; "
                             "run tools/lcp once to set the venv up)") from None
    return Path(sumo.__file__).parent


def _shape(pts: list[tuple[float, float]]) -> str:
    return " ".join(f"{x:.3f},{y:.3f}" for x, y in pts)


def plain_xml(road: Road) -> dict[str, str]:
    """nodes / edges / connections of the road in netconvert's plain XML."""
    w = road.lane_width_m
    nodes, edges, cons = [], [], []
    pcs = road.pieces
    for i, p in enumerate(pcs):
        x, y = road.boundary(p.s0_m, p.s0_m)[0]
        nodes.append(f'  <node id="n{i}" x="{x:.3f}" y="{y:.3f}" type="priority"/>')
    x, y = road.boundary(pcs[-1].s1_m, pcs[-1].s1_m)[0]
    nodes.append(f'  <node id="n{len(pcs)}" x="{x:.3f}" y="{y:.3f}" type="priority"/>')
    for i, p in enumerate(pcs):
        edges.append(f'  <edge id="{p.edge}" from="n{i}" to="n{i + 1}" numLanes="{p.lanes}" '
                     f'speed="{road.speed_limit_mps:.3f}" width="{w:.3f}" spreadType="right" '
                     f'shape="{_shape(road.boundary(p.s0_m, p.s1_m))}"/>')
    for a, b in zip(pcs, pcs[1:]):
        for g in range(max(a.lo, b.lo), min(a.hi, b.hi) + 1):
            cons.append(f'  <connection from="{a.edge}" to="{b.edge}" fromLane="{g - a.lo}" toLane="{g - b.lo}"/>')
    if road.end_kind == "exit":
        assert road.end_m is not None
        e = road.end_m
        # The exit lane leaves the rightmost lane at end_m and diverges to the right.
        start = road.xy(e, -0.5 * w)
        pts = [road.xy(e + 250.0 * u, -0.5 * w - 40.0 * u * u) for u in (0.0, 0.25, 0.5, 0.75, 1.0)]
        nodes.append(f'  <node id="nx" x="{pts[-1][0]:.3f}" y="{pts[-1][1]:.3f}" type="priority"/>')
        del start
        k = [i for i, p in enumerate(pcs) if p.s1_m == e][0]
        edges.append(f'  <edge id="ex" from="n{k + 1}" to="nx" numLanes="1" speed="{min(road.speed_limit_mps, 25.0):.3f}" '
                     f'width="{w:.3f}" spreadType="right" shape="{_shape(pts)}"/>')
        cons.append(f'  <connection from="{pcs[k].edge}" to="ex" fromLane="0" toLane="0"/>')
    return {
        "nod": "<nodes>\n" + "\n".join(nodes) + "\n</nodes>\n",
        "edg": "<edges>\n" + "\n".join(edges) + "\n</edges>\n",
        "con": "<connections>\n" + "\n".join(cons) + "\n</connections>\n",
    }


def build_net(road: Road, cache: Path) -> Path:
    """The road's .net.xml (built by netconvert once, then taken from the cache)."""
    if road.opendrive is not None:
        return _build_opendrive_net(road, cache)
    xml = plain_xml(road)
    key = hashlib.sha256("".join(xml[k] for k in ("nod", "edg", "con")).encode()).hexdigest()[:16]
    net = cache / f"{key}.net.xml"
    if net.exists():
        return net
    cache.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="lcp-net-", dir=cache) as tmp:
        t = Path(tmp)
        for ext, text in xml.items():
            (t / f"road.{ext}.xml").write_text(text)
        out = t / "road.net.xml"
        exe = sumo_home() / "bin" / "netconvert"
        r = subprocess.run([str(exe), "-n", str(t / "road.nod.xml"), "-e", str(t / "road.edg.xml"),
                            "-x", str(t / "road.con.xml"), "-o", str(out), "--offset.disable-normalization", "true",
                            "--no-turnarounds", "true", "--junctions.corner-detail", "0", "--no-warnings", "true",
                            "--lefthand", "false"], capture_output=True, text=True)
        if r.returncode != 0:
            raise SumoSetupError(f"netconvert failed ({r.returncode}): {r.stderr.strip()[:500]}")
        os.replace(out, net)  # atomic: parallel workers may build the same net
    return net


def _build_opendrive_net(road: Road, cache: Path) -> Path:
    """netconvert --opendrive-files of a world's own road (already in the world's frame)."""
    assert road.opendrive is not None
    net = cache / f"xodr-{hashlib.sha256(road.opendrive.encode()).hexdigest()[:16]}.net.xml"
    if net.exists():
        return net
    cache.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="lcp-net-", dir=cache) as tmp:
        src = Path(tmp) / "road.xodr"
        src.write_text(road.opendrive)
        out = Path(tmp) / "road.net.xml"
        exe = sumo_home() / "bin" / "netconvert"
        r = subprocess.run([str(exe), "--opendrive-files", str(src), "-o", str(out),
                            "--offset.disable-normalization", "true", "--no-turnarounds", "true",
                            "--no-warnings", "true"], capture_output=True, text=True)
        if r.returncode != 0:
            raise SumoSetupError(f"netconvert --opendrive-files failed ({r.returncode}): {r.stderr.strip()[:500]}")
        os.replace(out, net)
    return net


@dataclass(frozen=True)
class Departure:
    id: str
    depart_s: float
    route: str
    lane: int  # lane index on the route's first edge
    pos_m: float | None  # front position on that lane, None = the lane's start ("base")
    speed_factor: float


def routes(world: SumoWorld) -> dict[str, list[str]]:
    """Route ids -> edge lists: 'main' through, 'exit' off the road, 'from_<edge>' starts."""
    edges = [p.edge for p in world.road.pieces]
    out = {"main": edges}
    for i in range(1, len(edges)):
        out[f"from_{edges[i]}"] = edges[i:]
    if world.road.end_kind == "exit":
        k = [i for i, p in enumerate(world.road.pieces) if p.s1_m == world.road.end_m][0]
        out["exit"] = edges[:k + 1] + ["ex"]
    return out


def demand(world: SumoWorld, seed: int) -> list[Departure]:
    """The other vehicles of one episode: a function of the world and the seed only."""
    rng = np.random.default_rng(seed)
    tr = world.traffic
    road = world.road
    limit = road.speed_limit_mps
    out: list[Departure] = []

    def factor() -> float:
        return float(np.clip(rng.normal(tr.speed_factor_mean, tr.speed_factor_dev), 0.6, 1.4))

    def exit_route() -> bool:
        return road.end_kind == "exit" and float(rng.random()) < tr.exit_share

    # 1. The road is full at t = 0: spatial Poisson process per main lane at the flow's
    #    density (flow / speed), with a minimum spacing of a 1 s gap plus a car length.
    n = 0
    for g, flow in zip(world.main_lanes, tr.flow_vph):
        if flow <= 0:
            continue
        v = limit * tr.speed_factor_mean
        mean_spacing = 3600.0 * v / flow
        min_spacing = v * 1.0 + CAR_LENGTH_M + 2.5
        lo = max(5.0, world.host.start_m - WINDOW_BACK_M)
        hi = min(road.length_m - 50.0, world.host.start_m + WINDOW_FRONT_M)
        s = lo + float(rng.exponential(max(mean_spacing - min_spacing, 1.0)))
        while s < hi:
            p = road.piece_at(s)
            clear = not (g == world.host.lane and -HOST_CLEAR_BACK_M < s - world.host.start_m < HOST_CLEAR_FRONT_M)
            if p.lo <= g <= p.hi and clear and (road.end_m is None or g != road.end_lane
                                                or s < road.end_m - 60.0 or road.end_kind == "exit"):
                route = "main" if p.edge == road.pieces[0].edge else f"from_{p.edge}"
                if exit_route() and p.s1_m <= (road.end_m or 0.0):
                    route = "exit"
                pos = (s - p.s0_m) * (1.0 - road.curvature_1pm * g * road.lane_width_m)
                out.append(Departure(f"i{n}", 0.0, route, g - p.lo, pos, factor()))
                n += 1
            s += min_spacing + float(rng.exponential(max(mean_spacing - min_spacing, 1.0)))
    # 2. Departures at the entrance, Poisson in time per main lane.
    first = road.pieces[0]
    for g, flow in zip(world.main_lanes, tr.flow_vph):
        if flow <= 0:
            continue
        rate = flow / 3600.0
        t = float(rng.exponential(1.0 / rate))
        k = 0
        while t < world.duration_s:
            out.append(Departure(f"f{g}_{k}", t, "exit" if exit_route() else "main", g - first.lo, None, factor()))
            k += 1
            t += float(rng.exponential(1.0 / rate))
    if world.slow_vehicle is not None:
        gap, v = world.slow_vehicle
        s = world.host.start_m + gap
        p = road.piece_at(s)
        out = [d for d in out if not (d.depart_s == 0.0 and d.lane == world.host.lane - p.lo and d.pos_m is not None
                                      and abs(d.pos_m - (s - p.s0_m)) < 40.0)]
        out.append(Departure("slow", 0.0, "main" if p is first else f"from_{p.edge}", world.host.lane - p.lo,
                             s - p.s0_m + 0.5 * CAR_LENGTH_M, v / limit))
    out.sort(key=lambda d: (d.depart_s, d.id))
    return out


def route_xml(world: SumoWorld, seed: int, driver: str, v_set_mps: float) -> str:
    """The .rou.xml of one episode: types, routes, the host and the traffic."""
    h = world.host
    tr = world.traffic
    lines = ["<routes>"]
    cf = tr.car_following
    # Cooperation only when asked for less than SUMO's default: the default world's .rou.xml
    # (and its cache key) stays what it was.
    coop = "" if tr.cooperation >= 1.0 else (f'lcCooperative="{tr.cooperation:g}" '
                                              f'lcCooperativeSpeed="{tr.cooperation:g}" ')
    lines.append(f'  <vType id="car" length="{CAR_LENGTH_M}" width="{CAR_WIDTH_M}" carFollowModel="{cf}" '
                 f'laneChangeModel="SL2015" {coop}speedDev="0" maxSpeedLat="1.0" latAlignment="center" '
                 f'actionStepLength="{tr.action_step_s:g}"/>')
    # lcp's host: SUMO only places it (speed mode 0, lane-change mode 0, changeSublane), so
    # its acceleration and lateral limits are wide and do not bound it. Its decel and
    # apparentDecel are a car's (HOST_APPARENT_DECEL_MPS2): the other cars judge a leader
    # by them - Krauss followers keep the gap that stops them behind a leader braking at
    # its apparentDecel, and SL2015 follows a slower car in the lane to the left (no
    # overtaking on the right) assuming its decel - so a wider decel made every car behind
    # the host, in its lane or the lane beside, keep far back and brake for it.
    lines.append(f'  <vType id="host_lcp" length="{h.length_m}" width="{h.width_m}" accel="10" decel="{HOST_APPARENT_DECEL_MPS2:g}" '
                 f'apparentDecel="{HOST_APPARENT_DECEL_MPS2:g}" '
                 f'emergencyDecel="20" maxSpeed="70" carFollowModel="Krauss" sigma="0" laneChangeModel="SL2015" '
                 f'maxSpeedLat="10" lcAccelLat="50" latAlignment="center" speedDev="0" color="1,0,0"/>')
    # SUMO's own driver as the reference: SUMO's defaults, desired speed = lcp's v_set.
    lines.append(f'  <vType id="host_sumo" length="{h.length_m}" width="{h.width_m}" maxSpeed="{v_set_mps:.3f}" '
                 f'carFollowModel="{cf}" laneChangeModel="SL2015" speedDev="0" latAlignment="center" color="1,0,0"/>')
    rts = routes(world)
    for rid, edges in rts.items():
        lines.append(f'  <route id="{rid}" edges="{" ".join(edges)}"/>')
    p = world.road.piece_at(h.start_m)
    host_route = "main" if p is world.road.pieces[0] else f"from_{p.edge}"
    if driver == "sumo" and "exit" in rts:
        host_route = "exit"
    pos = (h.start_m - p.s0_m) * (1.0 - world.road.curvature_1pm * h.lane * world.road.lane_width_m) + 0.5 * h.length_m
    host = (f'  <vehicle id="host" type="host_{driver}" route={quoteattr(host_route)} depart="0" '
            f'departLane="{h.lane - p.lo}" departPos="{pos:.2f}" departSpeed="{h.speed_mps:.3f}" '
            f'departPosLat="center" insertionChecks="none" speedFactor="{2.0 if driver == "lcp" else v_set_mps / world.road.speed_limit_mps:.4f}"/>')
    host_done = False
    for d in demand(world, seed):
        if not host_done and d.depart_s > 0.0:
            lines.append(host)
            host_done = True
        pos_attr = "base" if d.pos_m is None else f"{d.pos_m:.2f}"
        checks = "" if d.pos_m is None else f' insertionChecks="{FILL_CHECKS}"'
        lines.append(f'  <vehicle id="{d.id}" type="car" route="{d.route}" depart="{d.depart_s:.2f}" '
                     f'departLane="{d.lane}" departPos="{pos_attr}" departSpeed="max"{checks} '
                     f'speedFactor="{d.speed_factor:.4f}"/>')
    if not host_done:
        lines.append(host)
    lines.append("</routes>")
    return "\n".join(lines) + "\n"
