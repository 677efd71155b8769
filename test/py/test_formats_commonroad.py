# SPDX-License-Identifier: Apache-2.0
"""CommonRoad in closed loop: two NGSIM US-101 scenarios (written with commonroad-io from the
repository's NGSIM data) with recorded traffic, the goal and collision results checked against
commonroad-io's own geometry, and the solution file checked with commonroad-drivability-checker."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from lcptools import cli
from lcptools.formats import load
from lcptools.paths import ROOT
from lcptools.runcmd import _worker

FIX = ROOT / "test" / "py" / "fixtures" / "formats"
WAITS = FIX / "USA_US101-22_675_T-1.xml"  # left change into dense traffic: lcp waits, a recorded car runs into it
GOES = FIX / "USA_US101-22_699_T-1.xml"  # right change into the auxiliary lane: lcp changes


def _cr(path: Path):  # type: ignore[no-untyped-def]
    from commonroad.common.file_reader import CommonRoadFileReader

    return CommonRoadFileReader(str(path)).open()


def test_scenario_mapping() -> None:
    sc = load(GOES)
    cr, pps = _cr(GOES)
    pp = pps.planning_problem_dict[1]
    assert sc.road.lanes == 6 and sc.host.lane == 1 and sc.request.direction == "right"
    assert sc.host.speed_mps == pytest.approx(pp.initial_state.velocity)
    assert len(sc.neighbours) == len(cr.dynamic_obstacles) == 14
    assert sc.duration_s == pytest.approx(13.9)
    assert 3.3 < sc.road.lane_width_m < 3.9
    assert load(WAITS).request.direction == "left"
    assert load(GOES, request="left").request.direction == "left"


@pytest.fixture(scope="module")
def goes(tmp_path_factory: pytest.TempPathFactory) -> tuple[dict, Path]:
    sol = tmp_path_factory.mktemp("cr") / "solution.xml"
    m = _worker((str(GOES), "stream", "vcan0", "dev", None, False, {}, str(sol)))
    return m, sol


def test_goal_reached_and_time(goes: tuple[dict, Path]) -> None:
    from commonroad.common.solution import CommonRoadSolutionReader

    m, sol = goes
    assert m["goal_reached"] is True and m["collision"] is False and m["final_lane"] == 0
    # Independent: the first solution state whose centre lies in the goal lanelet (100).
    cr, pps = _cr(GOES)
    goal = cr.lanelet_network.find_lanelet_by_id(100).polygon
    states = CommonRoadSolutionReader.open(str(sol)).planning_problem_solutions[0].trajectory.state_list
    first = next(s for s in states if goal.contains_point(s.position))
    assert m["time_to_goal_s"] == pytest.approx(first.time_step * 0.1)
    assert 0.5 < m["time_to_goal_s"] < 8.0
    assert len(states) == 139 and states[0].time_step == 0  # every 0.1 s of the 13.9 s


def test_solution_accepted_by_drivability_checker(goes: tuple[dict, Path]) -> None:
    """valid_solution's checks: all problems solved, goal reached, starts at the initial
    state, no obstacle or ego collision, kinematically feasible (the checker reconstructs the
    KS inputs); the road boundary with the checker's OBB-rectangle boundary (its triangulated
    one needs the non-free `triangle` package)."""
    from commonroad.common.solution import CommonRoadSolutionReader
    from commonroad_dc.boundary.boundary import create_road_boundary_obstacle
    from commonroad_dc.feasibility import solution_checker as chk

    _, sol = goes
    cr, pps = _cr(GOES)
    s = CommonRoadSolutionReader.open(str(sol))
    assert str(s.scenario_id) == str(cr.scenario_id)
    assert chk.solved_all_problems(pps, s)
    assert chk.goal_reached(cr, pps, s)
    assert chk.starts_at_correct_state(s, pps)
    assert not chk.obstacle_collision(cr, pps, s)
    assert not chk.ego_collision(cr, pps, s)
    feasible = chk.solution_feasible(s, cr.dt, pps)
    assert all(r[0] for r in feasible.values())
    _, road = create_road_boundary_obstacle(cr, method="obb_rectangles")
    ego = chk._create_pp_solution_collision_object(pps, s.planning_problem_solutions[0], cr.dt)
    assert not road.collide(ego)


def test_collision_with_recorded_traffic(tmp_path: Path) -> None:
    """lcp waits for a gap that the human took; the recorded follower does not react and runs
    into it. The box overlap is confirmed with commonroad-io's occupancy of that obstacle."""
    from commonroad.geometry.shape import Rectangle

    assert cli.main(["run", str(WAITS), "--out", str(tmp_path), "--no-plots"]) == 1
    m = json.loads((tmp_path / f"{WAITS.stem}.json").read_text())
    assert m["collision"] is True and m["goal_reached"] is False and m["time_to_goal_s"] is None
    cr_id = m["obstacles"][str(m["collided_with"][0])]
    # Replay: the host's pose at a CommonRoad step during the contact.
    from lcptools.runcmd import run_one

    r = run_one(WAITS, "stream", "vcan0", "dev")
    rec = r.scenario.script
    t_hit = next(row["t"] for row in r.rows if row["collisions"])
    k = int(math.ceil(t_hit / 0.1 - 1e-9)) + 1
    row = next(row for row in r.rows if abs(row["t"] - k * 0.1) < 1e-6)
    x, y, h = rec.ref.pose(rec.s_host + row["host_s"], row["host_d"] - rec.host_lane * rec.lane_width_m)
    host = Rectangle(r.scenario.host.length_m, r.scenario.host.width_m, np.array([x, y]), h + row["host_psi"])
    cr, _ = _cr(WAITS)
    occ = cr.obstacle_by_id(cr_id).occupancy_at_time(k).shape
    assert host.shapely_object.intersects(occ.shapely_object)


def test_host_replaces_a_recorded_vehicle() -> None:
    cr, _ = _cr(GOES)
    ob = cr.dynamic_obstacles[0]
    sc = load(GOES, host=str(ob.obstacle_id))
    assert sc.host.speed_mps == pytest.approx(ob.initial_state.velocity)
    assert sc.host.length_m == pytest.approx(ob.obstacle_shape.length)
    assert len(sc.neighbours) == 13
    assert ob.obstacle_id not in [t.cr_id for t in sc.script.tracks]


def test_bad_commonroad_files(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    text = GOES.read_text()
    a = text.index("<rectangle>", text.index("<dynamicObstacle"))
    b = text.index("</rectangle>", a) + len("</rectangle>")
    cases = [
        (text[:a] + "<circle><radius>1.0</radius></circle>" + text[b:], "obstacle 652: shape Circle not supported"),
        ("<commonRoad", "not a CommonRoad scenario commonroad-io can read"),
    ]
    for i, (body, msg) in enumerate(cases):
        f = tmp_path / f"bad{i}.xml"
        f.write_text(body)
        assert cli.main(["run", str(f), "--no-plots", "--out", str(tmp_path)]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and msg in err, err
    assert cli.main(["run", str(GOES), "--host", "99999", "--no-plots", "--out", str(tmp_path)]) == 2
    assert "--host 99999: no obstacle with that id" in capsys.readouterr().err


def test_frame_follows_the_route_curvature() -> None:
    """The frame's curvature from a lanelet centre line: an arc of radius 500 m digitised
    every 5 m gives 1/500 along it; projection and pose are inverse on it."""
    from lcptools.formats.commonroad import Polyline

    th = np.arange(0.0, 0.6, 5.0 / 500.0)
    ref = Polyline.of(np.stack([500.0 * np.sin(th), 500.0 - 500.0 * np.cos(th)], axis=1))
    ks = [k for s, k in ref.curvature_points(0.0) if 20.0 < s < ref.s[-1] - 20.0]
    assert ks and all(abs(k - 0.002) < 2e-5 for k in ks)
    x, y, _ = ref.pose(102.5, 2.0)  # mid-segment (at a vertex the inner offset projects onto the neighbour)
    s, t, _ = ref.project(np.array([[x, y]]))[0]
    assert (s, t) == (pytest.approx(102.5, abs=1e-6), pytest.approx(2.0, abs=1e-6))
    sc = load(GOES)
    assert sc.road.curvature_points and max(abs(k) for _, k in sc.road.curvature_points) < 0.003
