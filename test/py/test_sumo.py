# SPDX-License-Identifier: Apache-2.0
"""The SUMO co-simulation: world files, road frame, collisions, the bridge and the campaign engines.

Independent references: SUMO's own lane coordinates (lane index, lane position, lateral
lane position) for the road frame and the object list; netconvert's lane shapes for
the network; a point-sampling overlap test for the box check; SUMO's collision list for
what it does and does not see.
"""

from __future__ import annotations

import csv
import math
import random
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

from lcptools.dbc import database
from lcptools.paths import ROOT, ecu_binary
from lcptools.streambus import StreamBus
from lcptools.sumo import bridge, metrics, net, sweep, worldfile
from lcptools.sumo.episode import NET_CACHE
from lcptools.sumo.geometry import Box, overlap

HIGHWAY = ROOT / "tools" / "sumo" / "highway.yaml"
OVERTAKE = ROOT / "tools" / "sumo" / "overtake.yaml"


def _episode(path: Path, overrides: dict, seed: int = 1, driver: str = "lcp", observer=None) -> bridge.Episode:
    world = worldfile.load(path, overrides)
    return bridge.run_episode(world, seed, driver=driver, cache=NET_CACHE, observer=observer,
                              bus_factory=lambda cfg: StreamBus(ecu=ecu_binary(), config=cfg))


# ---- world files ----------------------------------------------------------------------


@pytest.mark.parametrize("data, where", [
    ({"family": "motorway"}, "family"),
    ({"family": "highway", "road": {"lanes": 9}}, "road.lanes"),
    ({"family": "highway", "roads": {}}, "roads"),
    ({"family": "lane_drop", "road": {"lanes": 3}}, "road.end_m"),
    ({"family": "highway", "road": {"end_m": 900}}, "road.end_m"),
    ({"family": "highway", "traffic": {"flow_vph_per_lane": [1000, 1000]}}, "traffic.flow_vph_per_lane"),
    ({"family": "highway", "traffic": {"car_following": "Wiedemann"}}, "traffic.car_following"),
    ({"family": "highway", "host": {"lane": 2}, "request": {"direction": "left"}}, "request.direction"),
    ({"family": "lane_drop", "road": {"end_m": 1000}, "request": {"direction": "right"}}, "request.direction"),
    ({"family": "highway", "slow_vehicle": {"gap_m": 50}}, "slow_vehicle"),
    ({"family": "onramp", "road": {"end_m": 900, "lanes": 2}, "host": {"lane": 1, "start_m": 700}}, "host.lane"),
    ({"family": "highway", "duration_s": "long"}, "duration_s"),
    ({"family": "highway", "traffic": {"cooperation": 1.5}}, "traffic.cooperation"),
])
def test_bad_world_file_names_the_field(tmp_path: Path, data: dict, where: str) -> None:
    import yaml

    f = tmp_path / "bad.yaml"
    f.write_text(yaml.safe_dump(data))
    with pytest.raises(worldfile.WorldError) as e:
        worldfile.load(f)
    msg = str(e.value)
    assert str(f) in msg and where in msg and "\n" not in msg


def test_bad_world_file_through_the_cli(tmp_path: Path) -> None:
    f = tmp_path / "bad.yaml"
    f.write_text("family: highway\nroad: {lane_width_m: 9}\n")
    r = subprocess.run([str(ROOT / "tools" / "lcp"), "sumo", str(f)], capture_output=True, text=True)
    assert r.returncode == 2
    assert "road.lane_width_m" in r.stderr and "Traceback" not in r.stderr
    r = subprocess.run([str(ROOT / "tools" / "lcp"), "sumo", str(HIGHWAY), "--set", "traffic.flow_vph_per_lane=lots"],
                       capture_output=True, text=True)
    assert r.returncode == 2 and "traffic.flow_vph_per_lane" in r.stderr


def test_bad_campaign_file(tmp_path: Path) -> None:
    f = tmp_path / "c.yaml"
    f.write_text(f"worlds: [{HIGHWAY}]\ngrid: {{traffic.flow_vph_per_lane: [1000, 9999]}}\n")
    with pytest.raises(worldfile.WorldError, match="flow_vph_per_lane"):
        sweep.load_campaign(f)
    f.write_text(f"worlds: [{HIGHWAY}]\ncriteria: {{collision: 0}}\n")
    with pytest.raises(worldfile.WorldError, match="criteria.collision"):
        sweep.load_campaign(f)


def test_shipped_campaigns_load_and_the_held_out_seeds_are_apart() -> None:
    """Every shipped campaign file loads (worlds, grid and criteria checked); each held-out,
    fresh and blind campaign is its shipped campaign on seeds none of the others shares."""
    shipped = {p.stem: sweep.load_campaign(p) for p in sorted((ROOT / "tools" / "campaigns").glob("*.yaml"))}
    assert {"smoke", "highway", "mandatory", "highway_heldout", "mandatory_heldout", "highway_fresh",
            "mandatory_fresh", "highway_blind", "mandatory_blind"} <= set(shipped)
    for name, n_held, n_fresh in (("highway", 240, 360), ("mandatory", 360, 540)):
        hw, ho, hf, hb = (shipped[name], shipped[f"{name}_heldout"], shipped[f"{name}_fresh"],
                          shipped[f"{name}_blind"])
        assert not set(hw.seeds) & set(ho.seeds)
        assert not (set(hw.seeds) | set(ho.seeds)) & set(hf.seeds)
        assert not (set(hw.seeds) | set(ho.seeds) | set(hf.seeds)) & set(hb.seeds)
        for other, n_jobs in ((ho, n_held), (hf, n_fresh), (hb, n_fresh)):
            assert (other.worlds, other.grid, other.drivers, other.criteria) == (hw.worlds, hw.grid, hw.drivers,
                                                                                 hw.criteria)
            assert len(other.jobs()) == n_jobs


# ---- road frame and network -----------------------------------------------------------


@pytest.mark.parametrize("kappa", [0.0, 0.0009, -0.0008])
def test_frenet_map_round_trip(kappa: float) -> None:
    world = worldfile.parse({"family": "highway", "road": {"curvature_1pm": kappa}})
    road = world.road
    rng = random.Random(3)
    for _ in range(200):
        s, d = rng.uniform(0, 3000), rng.uniform(-5, 12)
        x, y = road.xy(s, d)
        s2, d2 = road.sd(x, y)
        assert s2 == pytest.approx(s, abs=1e-6) and d2 == pytest.approx(d, abs=1e-6)
    # Arc length along lane 0's centre: a small step in s moves the point by that much.
    x0, y0 = road.xy(100.0, 0.0)
    x1, y1 = road.xy(100.001, 0.0)
    assert math.hypot(x1 - x0, y1 - y0) == pytest.approx(0.001, rel=1e-6)


@pytest.mark.parametrize("family, extra", [
    ("highway", {"road": {"curvature_1pm": 0.0009}}),
    ("lane_drop", {"road": {"end_m": 1000}}),
    ("onramp", {"road": {"end_m": 900, "lanes": 2}, "host": {"start_m": 700}}),
])
def test_netconvert_lanes_sit_on_the_global_lanes(family: str, extra: dict) -> None:
    """Every SUMO lane's centre line lies at d = global lane x width (netconvert's own
    shapes, read back with sumolib), which is the frame lcp is told about."""
    import sumolib  # type: ignore[import-untyped]

    world = worldfile.parse({"family": family, **extra})
    road = world.road
    netfile = net.build_net(road, NET_CACHE)
    n = sumolib.net.readNet(str(netfile))
    for p in road.pieces:
        e = n.getEdge(p.edge)
        assert e.getLaneNumber() == p.lanes
        for lane in e.getLanes():
            g = p.lo + lane.getIndex()
            for x, y in lane.getShape():
                s, d = road.sd(x, y)
                assert d == pytest.approx(g * road.lane_width_m, abs=0.02), (p.edge, lane.getIndex(), s)
    if family == "lane_drop":  # the ending lane has no successor
        assert n.getEdge("e0").getLanes()[0].getOutgoing() == []


# ---- collisions -----------------------------------------------------------------------


def _sampled_overlap(a: Box, b: Box, n: int = 60) -> bool:
    """Reference: does a grid of points inside a fall inside b?"""
    ca, sa = math.cos(a.yaw), math.sin(a.yaw)
    cb, sb = math.cos(b.yaw), math.sin(b.yaw)
    for i in range(n):
        for j in range(n):
            u = (i + 0.5) / n - 0.5
            v = (j + 0.5) / n - 0.5
            x = a.x + ca * u * a.length - sa * v * a.width
            y = a.y + sa * u * a.length + ca * v * a.width
            dx, dy = x - b.x, y - b.y
            if abs(dx * cb + dy * sb) < 0.5 * b.length and abs(-dx * sb + dy * cb) < 0.5 * b.width:
                return True
    return False


def test_box_overlap_against_sampling() -> None:
    rng = random.Random(11)
    agree = 0
    for _ in range(400):
        a = Box(0.0, 0.0, rng.uniform(-0.3, 0.3), 5.0, 2.0)
        b = Box(rng.uniform(-6, 6), rng.uniform(-3, 3), rng.uniform(-math.pi, math.pi), 4.5, 1.8)
        ours, ref = overlap(a, b), _sampled_overlap(a, b)
        if ref:
            assert ours, (a, b)  # sampling found a shared point: they overlap
        agree += ours == ref
    assert agree >= 390  # the rest are grazing contacts finer than the sampling grid
    assert not overlap(Box(0, 0, 0, 4, 2), Box(4, 0, 0, 4, 2))  # touching end to end
    assert overlap(Box(0, 0, 0, 4, 2), Box(3.9, 0, 0, 4, 2))
    assert not overlap(Box(0, 0, 0, 4, 2), Box(0, 2.0, 0, 4, 2))  # side by side, touching


def test_box_check_sees_a_straddling_overlap_that_sumo_misses(tmp_path: Path) -> None:
    """A host placed by moveToXY with its centre in lane 0 and its side over the lane
    line, a car in lane 1 beside it: the boxes overlap by 0.1 m; SUMO's collision list
    stays empty (the host is registered on lane 0 only), the bridge's check reports it."""
    world = worldfile.load(HIGHWAY, {"traffic.flow_vph_per_lane": 0, "host.lane": 0, "request.direction": "left"})
    ls = bridge.start(world, 1, "lcp", tmp_path, NET_CACHE, 30.0)
    try:
        ls.simulationStep()
        vs = bridge._subscribe(ls)
        ls.vehicle.setSpeedMode("host", 0)
        ls.vehicle.setLaneChangeMode("host", 0)
        ls.vehicle.add("car1", "main", typeID="car", depart="now", departLane="1", departPos="303.5",
                       departSpeed="28")
        ls.simulationStep()
        ls.vehicle.setSpeedMode("car1", 0)
        ls.vehicle.setLaneChangeMode("car1", 0)
        sumo_saw = []
        ours = []
        for _ in range(40):
            ls.vehicle.setSpeed("car1", 28.0)
            hx, _ = ls.vehicle.getPosition("host")
            ls.vehicle.moveToXY("host", "", -1, hx + 28.0 * 0.02, 1.7, angle=90.0, keepRoute=2)
            ls.simulationStep()
            sumo_saw += [(c.collider, c.victim) for c in ls.simulation.getCollisions()]
            vehs = bridge.read_vehicles(ls, world, vs)
            h, c = vehs["host"], vehs["car1"]
            assert h.d == pytest.approx(1.7, abs=1e-6) and ls.vehicle.getLaneIndex("host") == 0
            ours.append(overlap(h.box(), c.box()))
    finally:
        ls.close()
    assert sumo_saw == []
    assert all(ours[5:])


def _host_and_car_behind(tmp_path: Path, car_lane: int, gap_m: float, car_mps: float,
                         car_free_mps: float) -> tuple[Any, worldfile.SumoWorld]:
    """An empty highway with lcp's host placed by SUMO in lane 1 at 28 m/s (speed and
    lane-change mode 0) and a car gap_m behind its rear in car_lane at car_mps, free to
    reach car_free_mps; SUMO has made one step. The caller closes the returned libsumo."""
    world = worldfile.load(HIGHWAY, {"traffic.flow_vph_per_lane": 0, "host.lane": 1, "host.speed_mps": 28.0})
    ls = bridge.start(world, 1, "lcp", tmp_path, NET_CACHE, 30.0)
    try:
        ls.simulationStep()
        ls.vehicle.setSpeedMode("host", 0)
        ls.vehicle.setLaneChangeMode("host", 0)
        host_s = ls.vehicle.getLanePosition("host")
        ls.vehicle.add("car1", "main", typeID="car", depart="now", departLane=str(car_lane),
                       departPos=f"{host_s - world.host.length_m - gap_m:.2f}", departSpeed=f"{car_mps:g}")
        ls.vehicle.setSpeedFactor("car1", car_free_mps / world.road.speed_limit_mps)
    except BaseException:
        ls.close()
        raise
    return ls, world


def test_cars_behind_the_host_judge_it_by_a_cars_braking(tmp_path: Path) -> None:
    """Krauss keeps the gap that stops a follower behind a leader braking at the leader's
    apparentDecel. lcp's host has wide SUMO limits (SUMO only places it), but the cars
    behind it must judge it as a car: following it at 28 m/s they settle at Krauss' own
    equilibrium gap for equal decelerations, tau * v + minGap = 30.5 m (bumper to bumper),
    not at the 78 m that the host's decel of 10 m/s^2 made them keep (and brake for)."""
    # 100 m behind at the host's speed, free to reach 30.7 m/s (speed factor on 36.1 m/s)
    ls, world = _host_and_car_behind(tmp_path, 1, 100.0, 28.0, 30.7)
    try:
        gaps = []
        for _ in range(3500):  # 70 s
            ls.vehicle.setSpeed("host", 28.0)
            ls.simulationStep()
            if "car1" in ls.vehicle.getIDList():
                ls.vehicle.setLaneChangeMode("car1", 0)
                gaps.append(ls.vehicle.getLanePosition("host") - world.host.length_m
                            - ls.vehicle.getLanePosition("car1"))
        assert ls.vehicle.getApparentDecel("host") == pytest.approx(ls.vehicle.getDecel("car1"))
        tau, min_gap = ls.vehicle.getTau("car1"), ls.vehicle.getMinGap("car1")
    finally:
        ls.close()
    assert len(gaps) > 3000
    settled = gaps[-500:]  # the last 10 s
    expect = tau * 28.0 + min_gap
    assert min(settled) > expect - 1.0  # it never closes in beyond Krauss' safe gap
    assert sum(settled) / len(settled) < expect + 8.0  # and it does follow (dawdling lags it)


def test_cars_in_the_lane_beside_judge_the_host_by_a_cars_braking(tmp_path: Path) -> None:
    """SL2015 keeps a car from overtaking a slower car in the lane to its left: it follows
    that car as a leader, assuming the leader's own decel (not its apparentDecel). lcp's
    host declares a car's decel, so a faster car 60 m behind it in the right lane passes it
    as it passes any car: it keeps its free speed (SUMO's own host gets the same). With the
    host's former decel of 10 m/s^2 that car braked to the host's speed at once (-4.5 m/s^2
    bursts of Krauss' action steps) - and counted as the new follower's braking when the
    host later changed in ahead of it."""
    ls, _ = _host_and_car_behind(tmp_path, 0, 60.0, 31.5, 31.5)
    try:
        speeds, accels = [], []
        for _ in range(150):  # 3 s
            ls.vehicle.setSpeed("host", 28.0)
            ls.simulationStep()
            if "car1" in ls.vehicle.getIDList():
                ls.vehicle.setLaneChangeMode("car1", 0)
                speeds.append(ls.vehicle.getSpeed("car1"))
                accels.append(ls.vehicle.getAcceleration("car1"))
        decels = ls.vehicle.getDecel("host"), ls.vehicle.getDecel("car1")
    finally:
        ls.close()
    assert len(speeds) > 140
    assert min(speeds) > 30.5  # dawdling only (sigma 0.5 of 2.6 m/s^2), no braking to 28 m/s
    assert min(accels) > -2.0
    assert decels[0] == pytest.approx(decels[1])


@pytest.mark.parametrize("cooperation, attr", [(0.0, "0.00"), (0.3, "0.30"), (None, "1.00")])
def test_traffic_cooperation_reaches_the_cars_lane_change_model(tmp_path: Path, cooperation: float | None,
                                                                attr: str) -> None:
    """traffic.cooperation sets SL2015's lcCooperative and lcCooperativeSpeed of the cars,
    read back from SUMO itself (a car's laneChangeModel parameters); left out it is SUMO's
    default 1 and the cars' type carries neither attribute (the default world's route
    file is what it was)."""
    over: dict = {"traffic.flow_vph_per_lane": 0}
    if cooperation is not None:
        over["traffic.cooperation"] = cooperation
    world = worldfile.load(HIGHWAY, over)
    car_type = [line for line in net.route_xml(world, 1, "lcp", 33.33).splitlines() if 'id="car"' in line]
    assert len(car_type) == 1 and ("lcCooperative" in car_type[0]) == (cooperation is not None)
    ls = bridge.start(world, 1, "lcp", tmp_path, NET_CACHE, 30.0)
    try:
        ls.simulationStep()
        ls.vehicle.add("car1", "main", typeID="car", depart="now", departLane="0", departPos="10", departSpeed="28")
        ls.simulationStep()
        assert ls.vehicle.getParameter("car1", "laneChangeModel.lcCooperative") == attr
        assert ls.vehicle.getParameter("car1", "laneChangeModel.lcCooperativeSpeed") == attr
    finally:
        ls.close()


# ---- the bridge (lcp-ecu over the DBC in SUMO traffic) --------------------------------


def test_no_request_keeps_lane_and_follows_its_leader() -> None:
    ep = _episode(OVERTAKE, {"request.direction": "none", "traffic.flow_vph_per_lane": 300, "duration_s": 30,
                             "slow_vehicle": {"gap_m": 60, "speed_mps": 22}})
    m = metrics.episode_metrics(ep)
    assert m["crossings"] == 0 and m["collisions"] == 0
    assert max(abs(r["host_d"] - 3.5) for r in ep.rows) < 0.2
    last = ep.rows[-1]
    slow = [n for n in last["neighbours"] if n[0] == "slow"][0]
    assert abs(last["host_v"] - slow[3]) < 1.0  # it has settled behind the slow car
    gap = slow[1] - last["host_s"] - 0.5 * (slow[5] + ep.world.host.length_m)
    assert 10.0 < gap < 60.0


def test_one_request_in_light_traffic_gives_one_lane_change() -> None:
    ep = _episode(HIGHWAY, {"traffic.flow_vph_per_lane": 300, "duration_s": 25, "request.at_s": 2})
    m = metrics.episode_metrics(ep)
    assert m["crossings"] == 1 and m["lc_completed"] == 1 and m["collisions"] == 0
    assert ep.rows[-1]["lane"] == 2
    assert m["placement_err_max_m"] < 0.05  # SUMO's host sits where the model says


def test_object_list_matches_sumo_within_the_dbc_resolution() -> None:
    """Decode every object frame lcp-ecu was sent (cantools) and compare it with SUMO's
    own lane coordinates of each vehicle (straight single-edge road: s = lane position
    - half the length, d = lane x width + lateral lane position)."""
    db = database()
    res = {n: db.get_message_by_name("OBJ_A_00").get_signal_by_name(n).scale for n in ("RelS", "RelD", "RelVs")}
    checked = [0]

    def observe(k: int, ls, host, frames, ids: dict[str, int]) -> None:
        objs: dict[int, dict] = {}
        for fid, data in frames:
            msg = db.get_message_by_frame_id(fid)
            if msg.name.startswith("OBJ_A_"):
                sig = msg.decode(data)
                objs[int(sig["Id"])] = sig
        if not objs:
            return
        w = 3.5
        want = {}
        for vid in ls.vehicle.getIDList():
            if vid == "host":
                continue
            s = ls.vehicle.getLanePosition(vid) - 0.5 * ls.vehicle.getLength(vid)
            d = ls.vehicle.getLaneIndex(vid) * w + ls.vehicle.getLateralLanePosition(vid)
            if abs(s - host.s) <= bridge.SENSOR_RANGE_S_M and abs(d - host.d) <= bridge.SENSOR_RANGE_D_M:
                want[ids[vid]] = (s - host.s, d - host.d, ls.vehicle.getSpeed(vid) - host.v)
        assert len(ids) == len(set(ids.values()))  # one bus id per vehicle
        assert set(objs) == set(want)
        for oid, (rs, rd, rv) in want.items():
            o = objs[oid]
            assert abs(o["RelS"] - rs) <= 0.5 * res["RelS"] + 1e-3
            assert abs(o["RelD"] - rd) <= 0.5 * res["RelD"] + 1e-3
            assert abs(o["RelVs"] - rv) <= 0.5 * res["RelVs"] + 0.02  # + heading of a changing car
        checked[0] += len(want)

    _episode(HIGHWAY, {"traffic.flow_vph_per_lane": 1200, "duration_s": 6}, observer=observe)
    assert checked[0] > 200


def test_sumo_driver_runs_the_same_traffic() -> None:
    """Both drivers meet the same seeded demand: the same vehicles are on the road at t = 0."""
    a = _episode(HIGHWAY, {"traffic.flow_vph_per_lane": 800, "duration_s": 2}, driver="lcp")
    b = _episode(HIGHWAY, {"traffic.flow_vph_per_lane": 800, "duration_s": 2}, driver="sumo")
    ids_a = sorted(n[0] for n in a.rows[0]["neighbours"])
    ids_b = sorted(n[0] for n in b.rows[0]["neighbours"])
    assert ids_a == ids_b and len(ids_a) > 5


# ---- campaign engines ------------------------------------------------------------------


def test_ray_and_local_pool_give_the_same_rows(tmp_path: Path) -> None:
    camp = tmp_path / "tiny.yaml"
    camp.write_text(f"name: tiny\nworlds: [{HIGHWAY}]\nseeds: [4]\ndrivers: [lcp, sumo]\n"
                    "grid: {duration_s: [8], traffic.flow_vph_per_lane: [900], request.at_s: [1]}\n"
                    "criteria: {collisions: 0}\n")
    rows = {}
    for engine in ("local", "ray"):
        out = tmp_path / engine
        r = subprocess.run([sys.executable, "-m", "lcptools", "sweep", str(camp), "--engine", engine, "--out", str(out),
                            "--no-plots", "-j", "2"], capture_output=True, text=True, timeout=900)
        assert r.returncode == 0, r.stderr[-2000:]
        with (out / "episodes.csv").open() as f:
            rows[engine] = sorted(({k: v for k, v in row.items() if k not in sweep.TIMING} for row in csv.DictReader(f)),
                                  key=lambda x: x["key"])
    assert len(rows["local"]) == 2
    assert rows["local"] == rows["ray"]


def test_sweep_resumes_and_checks_criteria(tmp_path: Path) -> None:
    camp = tmp_path / "c.yaml"
    camp.write_text(f"name: c\nworlds: [{HIGHWAY}]\nseeds: [5]\ndrivers: [lcp]\n"
                    "grid: {duration_s: [4], traffic.flow_vph_per_lane: [500]}\ncriteria: {success_min: 1.0}\n")
    out = tmp_path / "out"
    argv = [sys.executable, "-m", "lcptools", "sweep", str(camp), "--out", str(out), "--no-plots", "-j", "1"]
    r1 = subprocess.run(argv, capture_output=True, text=True, timeout=600)
    r2 = subprocess.run(argv, capture_output=True, text=True, timeout=600)
    assert "1 to run" in r1.stderr and "1 already in" in r2.stderr and "0 to run" in r2.stderr
    # The request comes at 5 s, after the 4 s episode: no change, success 0, the criterion is missed: exit 1.
    assert r1.returncode == 1 and "MISS success_min" in r1.stdout
    with (out / "episodes.csv").open() as f:
        assert len(list(csv.DictReader(f))) == 1
    # Results of another build (fingerprint differs) are set aside, not resumed.
    (out / "fingerprint.txt").write_text("another build\n")
    r3 = subprocess.run(argv, capture_output=True, text=True, timeout=600)
    assert "episodes.csv.stale" in r3.stderr and "1 to run" in r3.stderr, r3.stderr
    assert (out / "episodes.csv.stale").exists()


def test_off_road_is_a_criterion_of_its_own() -> None:
    """An episode that ends with the host off the road is counted and can be bounded
    (an abort that overshot across the road edge was once neither a collision nor an overrun)."""
    from lcptools.sumo.sweep import CSV_COLUMNS, _stats, check_criteria

    row = {k: "" for k in CSV_COLUMNS} | {k: "0" for k in ("collisions", "collisions_by_host", "starts", "aborts",
                                                          "aborts_after_crossing", "cancels")}
    rows = [dict(row, success="False", overrun="False", off_road="True", stopped_before_end="False"),
            dict(row, success="True", overrun="False", off_road="False", stopped_before_end="False")]
    st = _stats(rows)
    assert st["off_road"] == 1 and st["overruns"] == 0
    res = check_criteria({"off_road": 0, "overruns": 0}, {"total": {"lcp": st}})
    assert [(n, ok) for n, ok, _ in res] == [("overruns", True), ("off_road", False)]


def test_switch_window_on_the_tick_grid() -> None:
    """Switches exactly one dwell (2 s) apart are one per half-open 2 s window, also when
    the instants are tick counts times 0.02 s in floating point."""
    from lcptools.evaluate import max_in_window

    t1, t2 = 109 * 0.02, 209 * 0.02  # 2.18 and 4.18: 4.18 - 2.18 = 1.9999999999999996
    assert t2 - t1 < 2.0
    assert max_in_window([t1, t2], 2.0) == 1
    assert max_in_window([t1, t2 - 0.02], 2.0) == 2
    assert max_in_window([0.0, 0.5, 1.0, 2.4, 2.6], 2.0) == 3


def test_bus_ids_are_unique_and_reused_only_after_release() -> None:
    m = bridge.IdMap()
    a = dict(m.assign([f"v{i}" for i in range(32)]))
    assert sorted(a.values()) == list(range(1, 33))
    b = m.assign(["v0", "new"])  # v1..v31 left the list: their ids stay reserved for now
    assert b["v0"] == 1 and b["new"] == 33
    for _ in range(bridge.IdMap.RELEASE_AFTER):
        m.assign(["v0", "new"])
    c = m.assign(["v0", "new", "later"])
    assert c["later"] == 2  # v1's id, free again after RELEASE_AFTER cycles
