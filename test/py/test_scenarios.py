# SPDX-License-Identifier: Apache-2.0
"""The scenario library in closed loop over the stream transport, determinism, plots,
and clear errors for bad scenario files."""

from __future__ import annotations

from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import pytest

from lcptools import evaluate, loop, plots, scenario
from lcptools.paths import ROOT
from lcptools.runcmd import _worker, expand
from lcptools.streambus import StreamBus

LIBRARY = sorted((ROOT / "tools" / "scenarios").glob("*.yaml"))
REQUIRED = {"fig12a_wait", "fig12b_accelerate", "exit_decelerate", "onramp_merge", "dense_target_lane",
            "left_overtake", "lht_right_overtake", "cutin_abort", "withdrawn_cancel", "category_a_gap_beside",
            "category_d_wait"}


@pytest.fixture(scope="module")
def results() -> dict[str, dict]:
    jobs = [(str(p), "stream", "vcan0", "dev", None) for p in LIBRARY]
    with ProcessPoolExecutor(max_workers=2) as ex:
        return {m["scenario"]: m for m in ex.map(_worker, jobs)}


def test_library_is_complete() -> None:
    names = {p.stem for p in LIBRARY}
    assert REQUIRED <= names
    sides = {scenario.load(p).request.direction for p in LIBRARY}
    traffic = {scenario.load(p).road.traffic_side for p in LIBRARY}
    assert {"left", "right"} <= sides and {"left", "right"} <= traffic


@pytest.mark.parametrize("path", LIBRARY, ids=lambda p: p.stem)
def test_scenario_meets_its_criteria(path: Path, results: dict[str, dict]) -> None:
    m = results[path.stem]
    bad = [c for c in m["criteria"] if not c["ok"]]
    assert not bad, bad
    assert m["criteria"], "a scenario must state what must happen"


def test_categories_a_to_d_covered(results: dict[str, dict]) -> None:
    seen = set()
    for m in results.values():
        seen.update(m["categories"])
    assert {"A", "B", "C", "D"} <= seen


def test_paper_fig12_choices(results: dict[str, dict]) -> None:
    assert results["fig12a_wait"]["first_behaviour"] == "wait"
    assert results["fig12b_accelerate"]["first_behaviour"] == "accelerate"
    assert results["exit_decelerate"]["first_behaviour"] == "decelerate"
    assert results["exit_decelerate"]["end_constraint_met"]
    assert results["cutin_abort"]["aborted"] and results["withdrawn_cancel"]["cancelled"]


def test_same_scenario_twice_identical(tmp_path: Path) -> None:
    sc = scenario.load(ROOT / "tools" / "scenarios" / "cutin_abort.yaml")
    runs = []
    for _ in range(2):
        bus = StreamBus()
        try:
            runs.append(loop.run(sc, bus, transport="stream"))
        finally:
            bus.shutdown()
    assert runs[0].rows == runs[1].rows
    files = plots.plot_run(runs[0], tmp_path)
    assert len(files) == 4  # top-down, moments, series, pattern
    for f in files:
        assert f.stat().st_size > 20_000, f  # a real picture, not an empty canvas
    m = evaluate.evaluate(runs[0])
    assert m["timeline"][0]["t"] == 0.0
    assert "aborting" in [e["segment"] for e in m["timeline"]]


BAD = [
    ("duration_s: -3\n", "(top).duration_s: expected a number in [0.1, 600]"),
    ("road: {lanes: 9}\n", "road.lanes: expected a whole number in [1, 8]"),
    ("road: {lanez: 2}\n", "road.lanez: unknown key"),
    ("host: {lane: 4}\n", "host.lane: expected a whole number in [0, 2]"),
    ("request: {direction: up}\n", "request.direction: expected one of none, left, right"),
    ("neighbours: [{id: 1, lane: 0, gap_m: 5}]\n", "neighbours[0].speed_mps: expected a number"),
    ("neighbours: [{id: 1, lane: 0, gap_m: 5, speed_mps: 20, behaviour: {type: warp}}]\n",
     "neighbours[0].behaviour.type: expected constant, profile, lane_change, idm or no_overtaking_right"),
    ("neighbours: [{id: 1, lane: 0, gap_m: 5, speed_mps: 20, behaviour: {type: no_overtaking_right,"
     " desired_speed_mps: 30, congested_mps: 99}}]\n",
     "neighbours[0].behaviour.congested_mps: expected a number in [0, 70]"),
    ("neighbours: [{id: 1, lane: 0, gap_m: 5, speed_mps: 20}, {id: 1, lane: 1, gap_m: 9, speed_mps: 20}]\n",
     "neighbours[1].id: expected an id not used before"),
    ("expect: {behaviours: [fly]}\n", "expect.behaviours: expected a list of lane_change, wait, accelerate, decelerate"),
    ("road: [1, 2\n", "not valid YAML"),
]


@pytest.mark.parametrize("text,message", BAD)
def test_bad_files_name_file_field_and_expectation(tmp_path: Path, text: str, message: str) -> None:
    f = tmp_path / "bad.yaml"
    f.write_text(text)
    with pytest.raises(scenario.ScenarioError) as e:
        scenario.load(f)
    assert str(f) in str(e.value) and message in str(e.value), str(e.value)


def test_lcp_run_reports_bad_file(tmp_path: Path) -> None:
    import subprocess
    import sys

    f = tmp_path / "bad.yaml"
    f.write_text("road: {lanes: 0}\n")
    r = subprocess.run([sys.executable, "-m", "lcptools", "run", str(f)], capture_output=True, text=True)
    assert r.returncode == 2
    assert "road.lanes" in r.stderr
    assert expand([str(tmp_path)]) == [f]


def test_no_overtaking_right_takes_the_host_speed_above_congested(tmp_path: Path) -> None:
    """The scenario sim's no_overtaking_right car behind-right of the host follows the host's
    speed down while the host is faster than congested_mps, then keeps its own law (its
    speed no longer drops) and passes."""
    from lcptools.world import World
    f = tmp_path / "nor.yaml"
    f.write_text("duration_s: 20\nroad: {lanes: 3}\nhost: {lane: 1, speed_mps: 25}\n"
                 "neighbours: [{id: 1, lane: 0, gap_m: -8, speed_mps: 25,"
                 " behaviour: {type: no_overtaking_right, desired_speed_mps: 30}}]\n")
    w = World(scenario.load(f))
    car = w.nbs[0]
    gaps = []
    while w.host.v > 12.0:
        w.step(-2.0, 0.0)  # the host brakes; the car must not pass it above 16.7 m/s
        if w.host.v > 17.5:
            assert abs(car.v - w.host.v) < 1.1, (w.t, car.v, w.host.v)  # its 0.5 s speed law lags 2 m/s^2 by 1 m/s
            gaps.append(w.host.s - car.s)
    assert min(gaps) > 0.5 * (w.sc.host.length_m + car.length)  # it stayed behind (the lag closes ~3 m)
    assert car.v > 16.0  # below 60 km/h it no longer followed the host down
    for _ in range(int(10.0 / w.dt)):
        w.step(0.0, 0.0)
    assert car.s > w.host.s  # and it passed
