# SPDX-License-Identifier: Apache-2.0
"""A user's OpenDRIVE road in a SUMO world (road.opendrive): netconvert's lanes sit where lcp's
frame puts them, a short episode runs on it, and roads a SUMO world cannot take are one-line
errors."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from lcptools import cli
from lcptools.paths import ecu_binary
from lcptools.streambus import StreamBus
from lcptools.sumo import bridge, metrics, net, worldfile
from lcptools.sumo.episode import NET_CACHE


def _xodr(folder: Path, geometry: list, name: str = "user.xodr") -> Path:
    """A road as a user would write it with scenariogeneration: reference line on the left
    edge of three right lanes, two lanes the other way, placed anywhere on the map."""
    from scenariogeneration import xodr

    r = xodr.create_road(geometry, id=7, left_lanes=2, right_lanes=3, lane_width=3.6)
    r.planview.set_start_point(120.0, -40.0, 0.4)
    odr = xodr.OpenDrive("user_road")
    odr.add_road(r)
    odr.adjust_roads_and_lanes()
    f = folder / name
    odr.write_xml(str(f))
    return f


def _world(folder: Path, road: dict, **extra: object) -> Path:
    data = {"name": "user_road", "family": "highway", "duration_s": 20,
            "road": {"opendrive": "user.xodr", "speed_limit_mps": 33.3, **road},
            "traffic": {"flow_vph_per_lane": 300, "speed_factor_mean": 0.85},
            "host": {"lane": 1, "start_m": 300, "speed_mps": 27}, "request": {"direction": "left", "at_s": 2},
            **extra}
    f = folder / "world.yaml"
    f.write_text(yaml.safe_dump(data))
    return f


@pytest.mark.parametrize("curvature", [0.0, 0.001])
def test_netconvert_lanes_of_an_opendrive_road_sit_on_the_global_lanes(tmp_path: Path, curvature: float) -> None:
    import sumolib  # type: ignore[import-untyped]
    from scenariogeneration import xodr

    _xodr(tmp_path, [xodr.Arc(curvature, 2500)] if curvature else [xodr.Line(2500)])
    world = worldfile.load(_world(tmp_path, {}))
    road = world.road
    assert (road.n_max, road.lane_width_m) == (3, 3.6)
    # Lane 0's centre is 9 m right of the reference line: its curvature is k / (1 + 9 k).
    assert road.curvature_1pm == pytest.approx(curvature / (1 + 9.0 * curvature))
    assert road.length_m == pytest.approx(2500 * (1 + 9.0 * curvature))
    n = sumolib.net.readNet(str(net.build_net(road, NET_CACHE)))
    e = n.getEdge("-7")
    assert e.getLaneNumber() == 3
    for lane in e.getLanes():
        for x, y in lane.getShape():
            s, d = road.sd(x, y)
            assert d == pytest.approx(lane.getIndex() * 3.6, abs=0.05), (lane.getIndex(), s)
        assert lane.getSpeed() == pytest.approx(33.3)


def test_episode_on_an_opendrive_road(tmp_path: Path) -> None:
    from scenariogeneration import xodr

    _xodr(tmp_path, [xodr.Line(3000)])
    world = worldfile.load(_world(tmp_path, {}))
    ep = bridge.run_episode(world, 1, driver="lcp", cache=NET_CACHE,
                            bus_factory=lambda cfg: StreamBus(ecu=ecu_binary(), config=cfg))
    m = metrics.episode_metrics(ep)
    assert m["collisions"] == 0 and m["lc_completed"] == 1 and ep.rows[-1]["lane"] == 2
    assert m["placement_err_max_m"] < 0.05  # SUMO's host sits where lcp's model says


def test_opendrive_roads_a_sumo_world_cannot_take(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from scenariogeneration import xodr

    _xodr(tmp_path, [xodr.Line(1000), xodr.Spiral(0.0, 0.001, 100), xodr.Line(1000)])
    w = _world(tmp_path, {})
    assert cli.main(["sumo", str(w), "--no-plots", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "road[@id=7]/planView/geometry[1]: a change of curvature" in err, err
    _xodr(tmp_path, [xodr.Line(3000)])
    for road, msg in (({"lanes": 3}, "road.lanes: expected absent with road.opendrive"),
                      ({"opendrive": "missing.xodr"}, "missing.xodr: cannot read")):
        assert cli.main(["sumo", str(_world(tmp_path, road)), "--no-plots", "--out", str(tmp_path)]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and msg in err, err
    assert cli.main(["sumo", str(_world(tmp_path, {}, family="exit")), "--no-plots", "--out", str(tmp_path)]) == 2
    assert "family: expected highway or overtake with road.opendrive" in capsys.readouterr().err
