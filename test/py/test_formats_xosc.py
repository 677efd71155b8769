# SPDX-License-Identifier: Apache-2.0
"""OpenSCENARIO in and out: a third-party cut-in .xosc in closed loop (its triggers fire where
the file says), the library exported to .xosc (scenariogeneration parses it, the ASAM checker
finds nothing, it runs to the YAML's results, it converts back to the same scenario), and a
one-line error for every class of element lcp does not read."""

from __future__ import annotations

import logging
import os
import re
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import pytest

from lcptools import cli, loop, scenario
from lcptools.formats import convert, load, xodr, xosc_write
from lcptools.paths import ROOT
from lcptools.runcmd import _worker
from lcptools.streambus import StreamBus

FIX = ROOT / "test" / "py" / "fixtures" / "formats"
CUTIN = FIX / "cutin_3lane.xosc"
LIBRARY = sorted((ROOT / "tools" / "scenarios").glob("*.yaml"))


def _run(sc: scenario.Scenario) -> loop.Run:
    bus = StreamBus()
    try:
        return loop.run(sc, bus, transport="stream")
    finally:
        bus.shutdown()


def asam_issues(path: Path) -> list[str]:
    """Issues the ASAM OpenSCENARIO XML checker (asam-qc-openscenarioxml) reports; it also
    checks that every check ran (none skipped for a missing precondition)."""
    from qc_baselib import Configuration, Result, StatusType
    from qc_openscenario import constants
    from qc_openscenario.main import run_checks

    logging.disable(logging.CRITICAL)
    cwd = os.getcwd()
    try:
        cfg = Configuration()
        cfg.set_config_param("InputFile", str(path.resolve()))
        res = Result()
        res.register_checker_bundle(name=constants.BUNDLE_NAME, description="lcp", version=constants.BUNDLE_VERSION,
                                    summary="")
        res.set_result_version(version=constants.BUNDLE_VERSION)
        run_checks(cfg, res)
    finally:
        os.chdir(cwd)  # the checker changes into the file's folder
        logging.disable(logging.NOTSET)
    bundle = res.get_checker_bundle_result(constants.BUNDLE_NAME)
    out = [f"{c.checker_id}: {i.description}" for c in bundle.checkers for i in c.issues]
    out += [f"{c.checker_id}: {c.status}" for c in bundle.checkers if c.status != StatusType.COMPLETED]
    return out


# ---- the third-party cut-in --------------------------------------------------------

@pytest.fixture(scope="module")
def cutin_run() -> loop.Run:
    return _run(load(CUTIN))


def test_cutin_file_is_valid_openscenario() -> None:
    from scenariogeneration import xosc

    assert asam_issues(CUTIN) == []
    assert xosc.ParseOpenScenario(str(CUTIN)) is not None


def test_cutin_road_and_vehicles() -> None:
    sc = load(CUTIN)
    assert (sc.road.lanes, sc.road.lane_width_m, sc.road.traffic_side) == (3, 3.5, "right")
    # Line 300 m, spiral 100 m to k = 0.001, arc, back: on lane 0 (8.75 m right of the
    # reference line) the arc's curvature is k / (1 + k * 8.75).
    assert sc.road.curvature_at(0.0) == 0.0
    assert sc.road.curvature_at(400.0) == pytest.approx(0.001 / (1 + 0.001 * 8.75), rel=1e-9)
    assert 0.0 < sc.road.curvature_at(150.0) < 0.001  # on the spiral
    assert (sc.host.lane, sc.host.speed_mps, sc.host.length_m, sc.host.width_m) == (1, 25.0, 4.6, 1.9)
    cut, truck = sc.neighbours
    assert (cut.lane, cut.speed_mps, cut.gap_m) == (0, 34.0, -20.0)
    # Reference points 90 m apart; the truck's box centre is 5.0 m ahead of its reference
    # point, the hero's 1.4 m.
    assert (truck.lane, truck.length_m, truck.width_m) == (2, 12.0, 2.5)
    assert truck.gap_m == pytest.approx(90.0 + 5.0 - 1.4)


def test_cutin_triggers_fire_as_the_file_says(cutin_run: loop.Run) -> None:
    rows = cutin_run.rows
    sc = cutin_run.scenario
    # The driver asks for the left lane once the simulation time passed 2 s.
    asked = next(r for r in rows if r["request"] != 0)
    assert asked["request"] == 1 and 2.0 < asked["t"] <= 2.1
    # The cut-in starts when its rear is 8 m ahead of the hero's front (free space).
    prev = None
    for r in rows:
        nb = {n[0]: n for n in r["neighbours"]}
        if nb[1][2] > 1e-6:
            break
        prev = r
    assert prev is not None
    _, s, _, _, _ = {n[0]: n for n in prev["neighbours"]}[1]
    free = s - prev["host_s"] - 0.5 * (4.6 + 4.6)
    assert 8.0 < free < 8.0 + 0.02 * 40  # within one tick of closing speed
    t_cut = prev["t"]
    # It takes 3 s (sinusoidal) into lane 1, then slows to 26 m/s over 4 s (the event that
    # waits for the cut-in's end).
    at = {round(r["t"], 2): {n[0]: n for n in r["neighbours"]} for r in rows}
    assert at[round(t_cut + 1.5, 2)][1][2] == pytest.approx(1.75, abs=0.15)
    done = at[round(t_cut + 3.04, 2)][1]
    assert done[2] == pytest.approx(3.5, abs=1e-9)
    assert at[round(t_cut + 3.04 + 4.2, 2)][1][3] == pytest.approx(26.0, abs=1e-9)
    assert at[round(t_cut + 3.04 + 1.0, 2)][1][3] > 26.5
    # The truck brakes to 18 m/s over 80 m once the hero is within 2.5 s behind it.
    brake = next(r for r in rows if {n[0]: n for n in r["neighbours"]}[2][3] < 22.0)
    tr = {n[0]: n for n in brake["neighbours"]}[2]
    gap = tr[1] - brake["host_s"] - 0.5 * (12.0 + 4.6)
    assert gap / brake["host_v"] < 2.5 + 0.05
    assert min(n[3] for r in rows for n in r["neighbours"] if n[0] == 2) == pytest.approx(18.0, abs=1e-9)
    assert rows[-1]["t"] == pytest.approx(25.0, abs=0.03)  # the stop trigger
    assert sc.script is not None


@pytest.mark.parametrize("minor", [0, 1, 3])
def test_other_openscenario_versions(minor: int, tmp_path: Path) -> None:
    """The same cut-in written as OpenSCENARIO 1.0, 1.1 and 1.3 reads to the same scenario
    and storyboard as the 1.2 file."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("make_cutin_xosc", FIX / "make_cutin_xosc.py")
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    (tmp_path / "cutin_3lane.xodr").write_text((FIX / "cutin_3lane.xodr").read_text())
    f = tmp_path / f"cutin_1_{minor}.xosc"
    mod.scenario(minor).write_xml(str(f))
    assert f'revMinor="{minor}"' in f.read_text()
    a, b = load(CUTIN), load(f)
    b.path = a.path
    b.name = a.name
    assert b == a


def test_speed_over_a_distance(cutin_run: loop.Run) -> None:
    """The truck's SpeedAction goes linearly from 22 to 18 m/s over 80 m: 4 s."""
    v = [(r["t"], {n[0]: n for n in r["neighbours"]}[2]) for r in cutin_run.rows]
    t0 = next(t for t, n in v if n[3] < 22.0)
    t1 = next(t for t, n in v if n[3] <= 18.0 + 1e-9)
    assert t1 - t0 == pytest.approx(4.0, abs=0.03)
    s0 = next(n[1] for t, n in v if t == t0)
    s1 = next(n[1] for t, n in v if t == t1)
    assert s1 - s0 == pytest.approx(80.0, abs=22.0 * 0.03)


def test_world_position_is_the_lane_position(tmp_path: Path) -> None:
    """The cut-in car placed by WorldPosition (x, y, h of its lane 2 at s = 180 m on the
    curved road's map) starts where its LanePosition put it."""
    road = xodr.read(FIX / "cutin_3lane.xodr")
    x, y, h = road.pose(180.0, road.t0_m)
    f = _variant(tmp_path, [('<LanePosition roadId="1" laneId="-3" s="180.0" offset="0.0"/>',
                             f'<WorldPosition x="{x!r}" y="{y!r}" h="{h!r}"/>')])
    a, b = load(CUTIN), load(f)
    assert b.neighbours[0].lane == a.neighbours[0].lane == 0
    assert b.neighbours[0].gap_m == pytest.approx(a.neighbours[0].gap_m, abs=1e-6)
    g = _variant(tmp_path, [('<LanePosition roadId="1" laneId="-3" s="180.0" offset="0.0"/>',
                             f'<WorldPosition x="{x!r}" y="{y!r}" h="{h + 3.0!r}"/>')])
    with pytest.raises(scenario.ScenarioError, match="WorldPosition@h: not supported by lcp: a vehicle not along"):
        load(g)


def test_stop_trigger_that_is_not_a_time(tmp_path: Path) -> None:
    """The run ends when the storyboard's stop trigger fires: here when the truck's braking
    event has ended (its start plus 4 s)."""
    text = CUTIN.read_text()
    a = text.index("<StopTrigger>", text.index("</Story>"))
    b = text.index("</StopTrigger>", a) + len("</StopTrigger>")
    stop = ('<StopTrigger><ConditionGroup><Condition name="braked" delay="0" conditionEdge="none"><ByValueCondition>'
            '<StoryboardElementStateCondition storyboardElementType="event" storyboardElementRef="truck_brakes" '
            'state="completeState"/></ByValueCondition></Condition></ConditionGroup></StopTrigger>')
    f = _variant(tmp_path, [(text[a:b], stop)])
    sc = load(f)
    assert sc.duration_s == 120.0
    r = _run(sc)
    t_brake = next(row["t"] for row in r.rows if {n[0]: n for n in row["neighbours"]}[2][3] < 22.0)
    assert r.rows[-1]["t"] == pytest.approx(t_brake + 4.0, abs=0.1)


def test_cutin_closed_loop_result() -> None:
    m = _worker((str(CUTIN), "stream", "vcan0", "dev", None, False, {}, None))
    assert m["collision"] is False and m["passed"]
    assert m["final_lane"] == 2  # the hero changed left, as asked
    assert m["complete_s"] is not None and m["complete_s"] < 15


def test_host_option_picks_another_entity(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    f = _variant(tmp_path, [('"Ego"', '"Lead"')] * 6)
    assert "Ego" not in f.read_text()
    sc = load(f, host="Lead")
    assert sc.host.lane == 1 and sc.host.speed_mps == 25.0 and sc.script is not None
    assert cli.main(["run", str(f), "--host", "Nobody", "--no-plots"]) == 2
    assert "no entity named 'Nobody' (--host)" in capsys.readouterr().err
    # The cut-in car as the host: its story speed action cannot drive lcp's host.
    with pytest.raises(scenario.ScenarioError, match=r"Event\[@name=settle\].*a SpeedAction on the host CutIn"):
        load(CUTIN, host="CutIn")


# ---- export: the library -----------------------------------------------------------

def test_fig12a_exports_parses_checks_and_waits(tmp_path: Path) -> None:
    from scenariogeneration import xosc

    out = tmp_path / "out.xosc"
    assert cli.main(["convert", str(ROOT / "tools" / "scenarios" / "fig12a_wait.yaml"), str(out)]) == 0
    assert (tmp_path / "out.xodr").exists()
    assert xosc.ParseOpenScenario(str(out)) is not None
    assert asam_issues(out) == []
    m = _worker((str(out), "stream", "vcan0", "dev", None))
    assert m["first_behaviour"] == "wait" and m["passed"]


def test_standard_rendering_alone_plays_the_scenario(tmp_path: Path) -> None:
    """Without lcp's properties (as another tool reads it), the exported story still asks
    for the change at its time and the planner still waits for the two fast cars."""
    out = tmp_path / "fig12a.xosc"
    xosc_write.write(scenario.load(ROOT / "tools" / "scenarios" / "fig12a_wait.yaml"), out)
    text = re.sub(r'\s*<Property name="lcp\.[a-z]+" value="[^"]*"/>', "", out.read_text())
    assert "lcp." not in text
    out.write_text(text)
    sc = load(out)
    assert sc.script is not None and sc.request.direction == "none"
    m = _worker((str(out), "stream", "vcan0", "dev", None))
    assert m["first_behaviour"] == "wait" and m["final_lane"] == 0 and not m["collision"]


@pytest.mark.parametrize("name", ["fig12a_wait", "withdrawn_cancel"])
def test_standard_rendering_converts_back(name: str, tmp_path: Path) -> None:
    """A file with only host lane changes at simulation times (and no lcp properties)
    converts to the YAML request it renders, withdrawal included."""
    a = scenario.load(ROOT / "tools" / "scenarios" / f"{name}.yaml")
    out = tmp_path / f"{name}.xosc"
    xosc_write.write(a, out)
    out.write_text(re.sub(r'\s*<Property name="lcp\.[a-z]+" value="[^"]*"/>', "", out.read_text()))
    back = tmp_path / f"{name}.yaml"
    convert.convert(out, back)
    b = scenario.load(back)
    assert b.request == a.request and b.road == a.road and b.duration_s == a.duration_s
    assert [(n.lane, n.gap_m, n.speed_mps, n.length_m, n.width_m) for n in b.neighbours] == \
        [(n.lane, n.gap_m, n.speed_mps, n.length_m, n.width_m) for n in a.neighbours]
    assert (b.host.lane, b.host.speed_mps, b.host.length_m, b.host.width_m) == \
        (a.host.lane, a.host.speed_mps, a.host.length_m, a.host.width_m)


def test_cutin_file_converts_only_what_yaml_can_say(tmp_path: Path) -> None:
    with pytest.raises(convert.ConvertError, match="spiral"):
        convert.convert(CUTIN, tmp_path / "x.yaml")
    straight = tmp_path / "straight.xodr"
    xodr.write(straight, lanes=3, lane_width_m=3.5, curvature_1pm=0.0, length_m=3000)
    f = tmp_path / "c.xosc"
    f.write_text(CUTIN.read_text().replace("cutin_3lane.xodr", str(straight)))
    with pytest.raises(convert.ConvertError, match="event cut_in: an action on CutIn"):
        convert.convert(f, tmp_path / "x.yaml")


def _export_all(folder: Path) -> list[Path]:
    out = []
    for p in LIBRARY:
        f = folder / f"{p.stem}.xosc"
        xosc_write.write(scenario.load(p), f)
        out.append(f)
    return out


def test_library_round_trip_yaml_xosc_yaml(tmp_path: Path) -> None:
    for p, f in zip(LIBRARY, _export_all(tmp_path)):
        a = scenario.load(p)
        b = load(f)
        back = tmp_path / f"{p.stem}.yaml"
        assert cli.main(["convert", str(f), str(back)]) == 0
        c = scenario.load(back)
        for x in (b, c):
            x.path = a.path
        assert b == a, p.stem
        assert c == a, p.stem
        assert asam_issues(f) == [], p.stem


def test_library_exported_runs_to_the_same_results(tmp_path: Path) -> None:
    files = _export_all(tmp_path)
    jobs = [(str(p), "stream", "vcan0", "dev", None) for p in LIBRARY + files]
    with ProcessPoolExecutor(max_workers=2) as ex:
        res = list(ex.map(_worker, jobs))
    n = len(LIBRARY)
    skip = {"transport", "sim_s_per_wall_s"}
    for a, b in zip(res[:n], res[n:]):
        assert {k: v for k, v in a.items() if k not in skip} == {k: v for k, v in b.items() if k not in skip}, \
            a["scenario"]
        assert a["passed"], a["scenario"]


# ---- unsupported elements: one line each, exit 2 -----------------------------------

def _variant(tmp_path: Path, xosc_sub: list[tuple[str, str]] | None = None,
             xodr_sub: tuple[str, str] | None = None) -> Path:
    road = (FIX / "cutin_3lane.xodr").read_text()
    if xodr_sub is not None:
        assert xodr_sub[0] in road
        road = road.replace(xodr_sub[0], xodr_sub[1], 1)
    (tmp_path / "cutin_3lane.xodr").write_text(road)
    text = CUTIN.read_text()
    for a, b in xosc_sub or []:
        assert a in text
        text = text.replace(a, b, 1)
    f = tmp_path / "bad.xosc"
    f.write_text(text)
    return f


BAD_XODR = [
    ("paramPoly3", ('<arc curvature="0.001"/>', '<paramPoly3 aU="0" bU="1" cU="0" dU="0" aV="0" bV="0" cV="0" dV="0"/>'),
     r"planView/geometry\[2\]/paramPoly3: geometry not supported"),
    ("two_roads", ("</OpenDRIVE>", '<road id="2" length="10"/></OpenDRIVE>'), r"/OpenDRIVE/road: 2 roads"),
    ("junction", ("</OpenDRIVE>", '<junction id="9"/></OpenDRIVE>'), r"/OpenDRIVE/junction: junctions not supported"),
    ("width_changes", ('<width a="3.5" b="0.0"', '<width a="3.5" b="0.01"'),
     r"lane\[@id=-1\]/width\[0\]: lane width changes along the road"),
    ("lane_type", ('type="driving"', 'type="entry"'), r"lane\[@id=-1\]: lane type 'entry' not supported"),
    ("slope", ("<elevationProfile/>", '<elevationProfile><elevation s="0" a="0" b="0.02" c="0" d="0"/></elevationProfile>'),
     r"elevationProfile/elevation\[0\]: a slope"),
]

BAD_XOSC = [
    ("version", [('revMajor="1" revMinor="2"', 'revMajor="1" revMinor="4"')], r"FileHeader: not supported by lcp: OpenSCENARIO 1.4"),
    ("pedestrian", [("</Entities>", '<ScenarioObject name="Walker"><Pedestrian name="p" mass="80" '
                    'pedestrianCategory="pedestrian"/></ScenarioObject></Entities>')],
     r"ScenarioObject\[@name=Walker\]/Pedestrian: not supported by lcp: lcp plays vehicles"),
    ("catalog", [('<CatalogLocations/>', '<CatalogLocations><VehicleCatalog><Directory path="x"/></VehicleCatalog></CatalogLocations>')],
     r"CatalogLocations/VehicleCatalog: not supported by lcp: catalogs"),
    ("global_action", [("<Actions>", '<Actions><GlobalAction><EnvironmentAction/></GlobalAction>')],
     r"Init/Actions/GlobalAction\[0\]: not supported"),
    ("position", [('<LanePosition roadId="1" laneId="-2" s="200.0" offset="0.0"/>', '<RoadPosition roadId="1" s="200" t="0"/>')],
     r"TeleportAction/Position/RoadPosition: not supported by lcp: lcp reads LanePosition and WorldPosition"),
    ("lateral_action", [("<LaneChangeAction>", "<LaneOffsetAction>"), ("</LaneChangeAction>", "</LaneOffsetAction>")], r"LateralAction/LaneOffsetAction: not supported"),
    ("condition", [("<RelativeDistanceCondition", "<SpeedCondition")], r"EntityCondition/SpeedCondition: not supported"),
    ("value_condition", [("<StoryboardElementStateCondition", "<ParameterCondition")],
     r"ByValueCondition/ParameterCondition: not supported"),
    ("host_speed", [], None),
    ("expression", [('value="34.0"', 'value="${$a + 1}"')], r"@value: not supported by lcp: the expression"),
    ("dynamics", [('dynamicsShape="sinusoidal"', 'dynamicsShape="wobbly"')], r"@dynamicsShape: not supported by lcp: wobbly"),
    ("no_host", [('name="Ego"', 'name="Car0"')], r"no host: name one entity Ego or hero"),
    ("lane_id", [('laneId="-2" s="200.0"', 'laneId="two" s="200.0"')], r"LanePosition@laneId: 'two' is not a whole number"),
    ("lane_outside", [('laneId="-2" s="200.0"', 'laneId="-5" s="200.0"')],
     r"LanePosition: lane -5 is not a driving lane of road 1 \(driving lanes \[-3, -2, -1\]\)"),
]


@pytest.mark.parametrize("name,sub,msg", BAD_XODR, ids=[b[0] for b in BAD_XODR])
def test_unsupported_road_element(name: str, sub: tuple[str, str], msg: str, tmp_path: Path,
                                  capsys: pytest.CaptureFixture[str]) -> None:
    f = _variant(tmp_path, xodr_sub=sub)
    assert cli.main(["run", str(f), "--no-plots", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("lcp run: "), err
    assert re.search(msg, err), err


@pytest.mark.parametrize("name,sub,msg", BAD_XOSC, ids=[b[0] for b in BAD_XOSC])
def test_unsupported_scenario_element(name: str, sub: list[tuple[str, str]], msg: str | None, tmp_path: Path,
                                      capsys: pytest.CaptureFixture[str]) -> None:
    if name == "host_speed":
        # A SpeedAction on the host: the planner drives it.
        text = CUTIN.read_text()
        a = text.index("<LateralAction>")
        b = text.index("</LateralAction>") + len("</LateralAction>")
        sub = [(text[a:b], '<LongitudinalAction><SpeedAction><SpeedActionDynamics dynamicsShape="step" value="0" '
               'dynamicsDimension="time"/><SpeedActionTarget><AbsoluteTargetSpeed value="10"/></SpeedActionTarget>'
               '</SpeedAction></LongitudinalAction>')]
        msg = r"Event\[@name=ask_left\]/Action\[@name=ask_left_lane\]/PrivateAction/LongitudinalAction/SpeedAction: " \
              r"not supported by lcp: a SpeedAction on the host Ego"
    f = _variant(tmp_path, xosc_sub=sub)
    assert cli.main(["run", str(f), "--no-plots", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("lcp run: "), err
    assert msg is not None and re.search(msg, err), err
