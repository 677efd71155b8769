# SPDX-License-Identifier: Apache-2.0
"""CommonRoad scenarios (.xml, 2020a and later, read with commonroad-io): the host at the
planning problem's initial state (or in place of a recorded vehicle), every other obstacle
moving as recorded, and CommonRoad's answers: goal_reached, the time to the goal, a solution.

lcp's world frame: the centre line of the host's starting lanelet and its successors and
predecessors (the route along its lane, extended straight beyond the map, its curvature
smoothed over 30 m as Road.curvature_points); the lanes are the
lanelets beside it in the same direction (adjacent_left / adjacent_right), their mean width at
the host the lane width. Every obstacle state is projected into that frame (s along it, d to
the left of the rightmost lane's centre) and played back by linear interpolation between the
recorded time steps; an obstacle exists only between its first and last recorded step. The
driver's request is towards the goal region's lanelet (or --request). Collisions use the
world's own box test.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from lcptools import scenario as scn
from lcptools.scenario import ScenarioError

PARK_S = -1.0e5  # where an obstacle waits outside its recorded time (out of range, never hit)


class CommonRoadError(ScenarioError):
    pass


@dataclass(frozen=True, eq=False)
class Polyline:
    """A centre line: vertices, cumulative arc length; straight beyond both ends."""
    xy: np.ndarray
    s: np.ndarray

    @staticmethod
    def of(xy: np.ndarray) -> "Polyline":
        keep = np.concatenate([[True], np.linalg.norm(np.diff(xy, axis=0), axis=1) > 1e-6])
        xy = xy[keep]
        s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(xy, axis=0), axis=1))])
        return Polyline(xy, s)

    def pose(self, s: float, t: float = 0.0) -> tuple[float, float, float]:
        i = int(np.clip(np.searchsorted(self.s, s) - 1, 0, len(self.s) - 2))
        a, b = self.xy[i], self.xy[i + 1]
        h = math.atan2(b[1] - a[1], b[0] - a[0])
        u = s - self.s[i]
        return (a[0] + u * math.cos(h) - t * math.sin(h), a[1] + u * math.sin(h) + t * math.cos(h), h)

    def curvature_points(self, s_from: float, step_m: float = 5.0, window_m: float = 30.0) -> tuple[tuple[float, float], ...]:
        """(s - s_from, curvature) every step_m: the heading's slope over window_m (a least-squares
        line through the headings, which smooths the vertices of a digitised map)."""
        if self.s[-1] < window_m:
            return ()
        ss = np.arange(0.0, self.s[-1] + 1e-9, step_m)
        h = np.unwrap([self.pose(float(x))[2] for x in ss])
        half = int(round(0.5 * window_m / step_m))
        out = []
        for i, x in enumerate(ss):
            lo, hi = max(0, i - half), min(len(ss), i + half + 1)
            k = float(np.polyfit(ss[lo:hi], h[lo:hi], 1)[0]) if hi - lo >= 3 else 0.0
            out.append((float(x) - s_from, k))
        return tuple(out)

    def project(self, pts: np.ndarray) -> np.ndarray:
        """(s, t, heading) of points (N x 2), t to the left; beyond the ends along the end segments."""
        a = self.xy[:-1][None, :, :]
        d = np.diff(self.xy, axis=0)[None, :, :]
        ln = np.linalg.norm(d, axis=2)
        p = pts[:, None, :]
        u = np.sum((p - a) * d, axis=2) / ln
        n = len(ln[0])
        lo = np.zeros_like(u)
        hi = np.broadcast_to(ln, u.shape).copy()
        lo[:, 0] = -np.inf
        hi[:, n - 1] = np.inf
        uc = np.clip(u, lo, hi)
        foot = a + d / ln[:, :, None] * uc[:, :, None]
        dist = np.linalg.norm(p - foot, axis=2)
        k = np.argmin(dist, axis=1)
        rows = np.arange(len(pts))
        dk = d[0, k] / ln[0, k][:, None]
        rel = pts - foot[rows, k]
        t = dk[:, 0] * rel[:, 1] - dk[:, 1] * rel[:, 0]
        return np.stack([self.s[k] + uc[rows, k], t, np.arctan2(dk[:, 1], dk[:, 0])], axis=1)


@dataclass(frozen=True, eq=False)
class Track:
    """A recorded obstacle in lcp's frame: times and (s, d, v) samples."""
    lcp_id: int
    cr_id: int
    t: np.ndarray
    s: np.ndarray
    d: np.ndarray
    v: np.ndarray


@dataclass(frozen=True, eq=False)
class Recording:
    """The script of a CommonRoad run: plays the tracks, reports the CommonRoad results."""
    path: str
    tracks: tuple[Track, ...]
    ref: Polyline
    s_host: float  # host's start on the reference line
    host_lane: int
    lane_width_m: float
    host_d0: float
    host_psi0: float
    dt_cr: float
    host_cr_id: int | None  # the recorded vehicle the host replaces (--host)
    cr: Any = field(compare=False)  # (commonroad Scenario, PlanningProblemSet, PlanningProblem | None)

    def start(self, world: Any) -> "RecordingRun":
        return RecordingRun(self, world)

    # ---- results ---------------------------------------------------------------------

    def host_states(self, rows: list[dict[str, Any]]) -> list[Any]:
        """The host every CommonRoad time step, as KS states in the scenario's coordinates."""
        from commonroad.scenario.state import KSState

        dt = rows[1]["t"] - rows[0]["t"] if len(rows) > 1 else 0.02
        every = max(1, int(round(self.dt_cr / dt)))
        out = []
        for r in rows[::every]:
            x, y, h = self.ref.pose(self.s_host + r["host_s"], r["host_d"] - self.host_lane * self.lane_width_m)
            out.append(KSState(position=np.array([x, y]), steering_angle=float(r["host_steer"]), velocity=float(r["host_v"]),
                               orientation=h + float(r["host_psi"]), time_step=int(round(r["t"] / self.dt_cr))))
        return out

    def report(self, run: Any, solution: str | None) -> dict[str, Any]:
        _, _, pp = self.cr
        states = self.host_states(run.rows)
        res: dict[str, Any] = {"format": "commonroad", "source": self.path,
                               "obstacles": {str(tr.lcp_id): tr.cr_id for tr in self.tracks}}
        if pp is None:
            res.update(goal_reached=None, time_to_goal_s=None)
        else:
            t_goal = next((round(st.time_step * self.dt_cr, 6) for st in states if pp.goal.is_reached(st)), None)
            res.update(goal_reached=t_goal is not None, time_to_goal_s=t_goal, planning_problem=pp.planning_problem_id)
        if solution is not None:
            if pp is None:
                raise CommonRoadError(f"{self.path}: --solution needs the planning problem's host (no --host)")
            write_solution(self, states, Path(solution))
            res["solution"] = solution
        return res


def write_solution(rec: Recording, states: list[Any], path: Path) -> None:
    """The host trajectory as a CommonRoad solution (kinematic single-track model, commonroad-io's writer)."""
    from commonroad.common.solution import (CommonRoadSolutionWriter, CostFunction, PlanningProblemSolution,
                                            Solution, VehicleModel, VehicleType)
    from commonroad.scenario.trajectory import Trajectory

    sc, _, pp = rec.cr
    traj = Trajectory(states[0].time_step, states)
    sol = Solution(sc.scenario_id, [PlanningProblemSolution(pp.planning_problem_id, VehicleModel.KS,
                                                            VehicleType.BMW_320i, CostFunction.WX1, traj)])
    path.parent.mkdir(parents=True, exist_ok=True)
    CommonRoadSolutionWriter(sol).write_to_file(output_path=str(path.parent), filename=path.name, overwrite=True)


class RecordingRun:
    stopped = False

    def __init__(self, rec: Recording, world: Any) -> None:
        self.rec = rec
        self.by_id = {tr.lcp_id: tr for tr in rec.tracks}
        world.host.d = rec.host_d0
        world.host.psi = rec.host_psi0
        for n in world.nbs:
            n.s = PARK_S  # not moving yet: the first placement has no speed across the lanes
            self._place(n, 0.0, world.dt)

    def _place(self, n: Any, t: float, dt: float) -> None:
        tr = self.by_id[n.id]
        if t < tr.t[0] - 1e-9 or t > tr.t[-1] + 1e-9:
            # Off the road and out of sensor range; it keeps its first / last recorded speed.
            n.s, n.d, n.a, n.vd = PARK_S, -1000.0, 0.0, 0.0
            n.v = float(tr.v[0] if t < tr.t[0] else tr.v[-1])
            return
        s = float(np.interp(t, tr.t, tr.s))
        d = float(np.interp(t, tr.t, tr.d))
        v = float(np.interp(t, tr.t, tr.v))
        if n.s > PARK_S / 2:
            n.a = (v - n.v) / dt
            n.vd = (d - n.d) / dt
        n.s, n.d, n.v = s, d, v

    def before_step(self, world: Any) -> None:
        pass

    def moves(self, nid: int) -> bool:
        return True

    def move(self, world: Any, n: Any, dt: float) -> None:
        self._place(n, world.t + dt, dt)

    def request(self, world: Any, segment: int) -> int | None:
        return None  # the scenario's request


def _chain(net: Any, lid: int) -> list[int]:
    """Lanelets of one lane: predecessors first, then lid and its successors (first of each)."""
    back: list[int] = []
    cur = net.find_lanelet_by_id(lid)
    seen = {lid}
    while cur.predecessor and cur.predecessor[0] not in seen:
        seen.add(cur.predecessor[0])
        back.insert(0, cur.predecessor[0])
        cur = net.find_lanelet_by_id(cur.predecessor[0])
    fwd = [lid]
    cur = net.find_lanelet_by_id(lid)
    while cur.successor and cur.successor[0] not in seen:
        seen.add(cur.successor[0])
        fwd.append(cur.successor[0])
        cur = net.find_lanelet_by_id(cur.successor[0])
    return back + fwd


def _lanelet_at(net: Any, pos: np.ndarray, where: str) -> Any:
    ids = net.find_lanelet_by_position([pos])[0]
    if not ids:
        raise CommonRoadError(f"{where}: the position ({pos[0]:.1f}, {pos[1]:.1f}) is on no lanelet")
    best = None
    for lid in ids:
        ll = net.find_lanelet_by_id(lid)
        dist = float(np.min(np.linalg.norm(ll.center_vertices - pos, axis=1)))
        if best is None or dist < best[0]:
            best = (dist, ll)
    assert best is not None
    return best[1]


def load(path: str | Path, host: str | None = None, request: str | None = None) -> scn.Scenario:
    p = Path(path)
    try:
        from commonroad.common.file_reader import CommonRoadFileReader

        cr, pps = CommonRoadFileReader(str(p)).open()
    except FileNotFoundError:
        raise CommonRoadError(f"{p}: cannot read: no such file") from None
    except Exception as e:  # the reader raises bare exceptions for bad files
        raise CommonRoadError(f"{p}: not a CommonRoad scenario commonroad-io can read: "
                              f"{type(e).__name__}: {str(e).splitlines()[0] if str(e) else ''}") from None
    net = cr.lanelet_network
    where = str(p)
    if cr.environment_obstacle:
        raise CommonRoadError(f"{p}: environmentObstacle {cr.environment_obstacle[0].obstacle_id}: not supported "
                              "(lcp's world has vehicles only)")
    pp = None
    host_cr: int | None = None
    if host is None:
        probs = list(pps.planning_problem_dict.values())
        if len(probs) != 1:
            raise CommonRoadError(f"{p}: {len(probs)} planning problems; lcp plays one host (--host ID picks a "
                                  "recorded vehicle instead)")
        pp = probs[0]
        st = pp.initial_state
        for a in ("position", "velocity", "orientation"):
            if getattr(st, a, None) is None:
                raise CommonRoadError(f"{p}: planningProblem {pp.planning_problem_id}: initialState has no {a}")
        x0, v0, h0, ln0, wd0 = np.asarray(st.position, dtype=float), float(st.velocity), float(st.orientation), 4.5, 1.8
        where = f"{p}: planningProblem {pp.planning_problem_id}"
        if st.time_step != 0:
            raise CommonRoadError(f"{where}: initial state at time step {st.time_step}; lcp starts at 0")
    else:
        try:
            host_cr = int(host)
            ob = cr.obstacle_by_id(host_cr)
        except (ValueError, KeyError):
            ob = None
        if ob is None:
            raise CommonRoadError(f"{p}: --host {host}: no obstacle with that id")
        st = ob.initial_state
        if type(ob.obstacle_shape).__name__ != "Rectangle" or getattr(st, "velocity", None) is None:
            raise CommonRoadError(f"{p}: --host {host}: obstacle {host_cr} needs a rectangle and a velocity")
        x0, v0, h0 = np.asarray(st.position, dtype=float), float(st.velocity), float(st.orientation)
        ln0, wd0 = float(ob.obstacle_shape.length), float(ob.obstacle_shape.width)
        where = f"{p}: obstacle {host_cr}"
        if st.time_step != 0:
            raise CommonRoadError(f"{where}: first recorded at time step {st.time_step}; the host starts at 0")
    start = _lanelet_at(net, x0, where)
    # Lanes beside the start lanelet in the same direction.
    right = start
    while right.adj_right is not None and right.adj_right_same_direction:
        right = net.find_lanelet_by_id(right.adj_right)
    lanes = [right]
    while lanes[-1].adj_left is not None and lanes[-1].adj_left_same_direction:
        lanes.append(net.find_lanelet_by_id(lanes[-1].adj_left))
    host_lane = next(i for i, ll in enumerate(lanes) if ll.lanelet_id == start.lanelet_id)
    if not 1 <= len(lanes) <= 8:
        raise CommonRoadError(f"{where}: {len(lanes)} lanes beside lanelet {start.lanelet_id}; lcp has 1..8")
    ref = Polyline.of(np.concatenate([net.find_lanelet_by_id(i).center_vertices for i in _chain(net, start.lanelet_id)]))
    widths = []
    for ll in lanes:
        k = int(np.argmin(np.linalg.norm(ll.center_vertices - x0, axis=1)))
        widths.append(float(np.linalg.norm(ll.left_vertices[k] - ll.right_vertices[k])))
    w = float(np.mean(widths))
    if not 2.5 <= w <= 5.5:
        raise CommonRoadError(f"{where}: lanes {w:.2f} m wide; lcp's world has 2.5..5.5 m")
    s_h, t_h, hd_h = ref.project(x0[None, :])[0]
    d0 = t_h + host_lane * w
    dt_cr = float(cr.dt)
    tracks = []
    lcp_id = 0
    t_end = 0.0
    for ob in list(cr.dynamic_obstacles) + list(cr.static_obstacles):
        if ob.obstacle_id == host_cr:
            continue
        shape = ob.obstacle_shape
        if type(shape).__name__ != "Rectangle":
            raise CommonRoadError(f"{p}: obstacle {ob.obstacle_id}: shape {type(shape).__name__} not supported "
                                  "(lcp's world has boxes)")
        states = [ob.initial_state]
        if not hasattr(ob.initial_state.position, "__len__"):
            raise CommonRoadError(f"{p}: obstacle {ob.obstacle_id}: a position that is not a point")
        pred = getattr(ob, "prediction", None)
        if pred is not None:
            if type(pred).__name__ != "TrajectoryPrediction":
                raise CommonRoadError(f"{p}: obstacle {ob.obstacle_id}: {type(pred).__name__} not supported (lcp "
                                      "plays recorded trajectories)")
            states += list(pred.trajectory.state_list)
        ts = np.array([s.time_step * dt_cr for s in states], dtype=float)
        xy = np.array([np.asarray(s.position, dtype=float) for s in states])
        v = np.array([float(getattr(s, "velocity", 0.0) or 0.0) for s in states])
        sdh = ref.project(xy)
        lcp_id += 1
        if lcp_id > 255:
            raise CommonRoadError(f"{p}: more than 255 obstacles; lcp's object ids are 0..255")
        t_end = max(t_end, float(ts[-1]))
        tracks.append((Track(lcp_id, int(ob.obstacle_id), ts, sdh[:, 0] - s_h, sdh[:, 1] + host_lane * w, v),
                       float(shape.length), float(shape.width)))
    if pp is not None:
        for g in pp.goal.state_list:
            ts_g = getattr(g, "time_step", None)
            if ts_g is not None and hasattr(ts_g, "end"):
                t_end = max(t_end, float(ts_g.end) * dt_cr)
    direction = request
    if direction is None:
        direction = "none"
        if pp is not None:
            goal_lane = _goal_lane(net, pp, ref, s_h, host_lane, w, len(lanes))
            if goal_lane is not None and goal_lane != host_lane:
                direction = "left" if goal_lane > host_lane else "right"
    neighbours = []
    for tr, ln, wd in tracks:
        s0 = float(np.interp(0.0, tr.t, tr.s))
        lane0 = int(min(max(round(float(np.interp(0.0, tr.t, tr.d)) / w), 0), len(lanes) - 1))
        neighbours.append({"id": tr.lcp_id, "lane": lane0, "gap_m": float(min(max(s0, -200.0), 200.0)),
                           "speed_mps": float(min(max(tr.v[0], 0.0), 70.0)), "length_m": float(min(max(ln, 0.5), 30.0)),
                           "width_m": float(min(max(wd, 0.3), 4.0))})
    data = {"name": p.stem, "description": f"CommonRoad {cr.scenario_id}", "duration_s": min(600.0, max(0.1, t_end)),
            "road": {"lanes": len(lanes), "lane_width_m": w, "curvature_1pm": 0.0},
            "host": {"lane": host_lane, "speed_mps": v0, "length_m": ln0, "width_m": wd0},
            "request": {"direction": direction, "at_s": 0.0},
            "planner": {"v_set_mps": max(v0, 1.0)}, "neighbours": neighbours, "expect": {"no_collision": True}}
    sc = scn.parse(data, str(p))
    # The frame's curvature along the route: the host steers to follow it, as on the map.
    sc.road.curvature_points = ref.curvature_points(float(s_h))
    sc.script = Recording(str(p), tuple(t for t, _, _ in tracks), ref, float(s_h), host_lane, w, float(d0),
                          float(math.remainder(h0 - hd_h, 2 * math.pi)), dt_cr, host_cr, (cr, pps, pp))
    return sc


def _goal_lane(net: Any, pp: Any, ref: Polyline, s_h: float, host_lane: int, w: float, n: int) -> int | None:
    """Lane of the goal region: its lanelet (lanelets_of_goal_position) or its shape's centre, projected."""
    pts = []
    lanelets = getattr(pp.goal, "lanelets_of_goal_position", None) or {}
    for ids in lanelets.values():
        for lid in ids:
            cv = net.find_lanelet_by_id(lid).center_vertices
            pts.append(cv[len(cv) // 2])
    if not pts:
        for g in pp.goal.state_list:
            pos = getattr(g, "position", None)
            if pos is not None and hasattr(pos, "center"):
                pts.append(np.asarray(pos.center, dtype=float))
    if not pts:
        return None
    t = ref.project(np.array(pts))[:, 1]
    return int(min(max(round(float(np.mean(t)) / w) + host_lane, 0), n - 1))
