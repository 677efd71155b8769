# SPDX-License-Identifier: Apache-2.0
"""The cars see lcp's indicator (lcptools.sumo.courtesy) - in SUMO itself: a car that keeps
pace just behind lcp's host in the lane to its right (SL2015's ban on overtaking on the
right caps it at the host's speed) opens a gap when the host indicates right, braking no
harder than the cooperation allows, and does nothing when the traffic does not cooperate,
when the host does not indicate, or once the indicator goes off."""

from __future__ import annotations

from pathlib import Path

import pytest

from lcptools.paths import ROOT, ecu_binary
from lcptools.streambus import StreamBus
from lcptools.sumo import bridge, courtesy, worldfile
from lcptools.sumo.episode import NET_CACHE

HIGHWAY = ROOT / "tools" / "sumo" / "highway.yaml"
HOST_MPS = 28.0
STEP_S = 0.02


def _drive(tmp_path: Path, cooperation: float, segments: list[int], side: int = courtesy.SIDE_RIGHT,
           alongside: bool = False, gap: int = 0) -> tuple[list[float], list[float], int]:
    """The host at 28 m/s in lane 1 of an empty highway, car1 5 m behind its rear in lane 0
    at the same speed and free to go faster (`alongside`: its front 2 m ahead of the host's,
    at most as fast as the host); per 20 ms step the Courtesy of `cooperation` is updated
    with that step's LCP_STATUS Segment and `gap` (LCP_STATUS Gap). Returns car1's bumper gap
    to the host [m] (negative while alongside) and its acceleration per step, and the cars
    asked."""
    world = worldfile.load(HIGHWAY, {"traffic.flow_vph_per_lane": 0, "host.lane": 1,
                                     "host.speed_mps": HOST_MPS})
    ls = bridge.start(world, 1, "lcp", tmp_path, NET_CACHE, 30.0)
    gaps, accels = [], []
    try:
        ls.simulationStep()
        ls.vehicle.setSpeedMode("host", 0)
        ls.vehicle.setLaneChangeMode("host", 0)
        host_s = ls.vehicle.getLanePosition("host")
        pos = host_s + 2.0 if alongside else host_s - world.host.length_m - 5.0
        ls.vehicle.add("car1", "main", typeID="car", depart="now", departLane="0",
                       departPos=f"{pos:.2f}", departSpeed=f"{HOST_MPS:g}")
        ls.vehicle.setSpeedFactor("car1", 31.0 / world.road.speed_limit_mps)
        if alongside:
            ls.vehicle.setMaxSpeed("car1", HOST_MPS)
        vs = bridge._subscribe(ls)
        ls.simulationStep()
        ls.vehicle.setLaneChangeMode("car1", 0)
        ls.vehicle.setSpeedMode("car1", 31)
        c = courtesy.Courtesy(cooperation, world.road.lane_of, world.host.length_m, 40.0)
        for seg in segments:
            vehs = bridge.read_vehicles(ls, world, vs)
            c.update(ls, vehs["host"].s, vehs["host"].d, vehs, seg, side, gap)
            ls.vehicle.setSpeed("host", HOST_MPS)
            ls.simulationStep()
            gaps.append(ls.vehicle.getLanePosition("host") - world.host.length_m - ls.vehicle.getLanePosition("car1"))
            accels.append(ls.vehicle.getAcceleration("car1"))
    finally:
        ls.close()
    return gaps, accels, c.requests


def _worst_1s_mps2(accels: list[float]) -> float:
    """The hardest braking averaged over 1 s (SUMO's Krauss cars dawdle step by step)."""
    n = round(1.0 / STEP_S)
    return min(sum(accels[i:i + n]) / n for i in range(len(accels) - n + 1))


def test_the_car_beside_opens_a_gap_for_the_indicating_host(tmp_path: Path) -> None:
    gaps, accels, asked = _drive(tmp_path, 1.0, [1] * 500)  # 10 s indicating right
    assert asked == 1
    assert gaps[0] < 6.0  # it starts where it kept pace
    # Within 10 s it falls back to about the courtesy headway (1.5 s at 28 m/s less SUMO's
    # minGap of 2.5 m), and not beyond twice that.
    assert 0.8 * courtesy.COURTESY_TIME_GAP_S * HOST_MPS < gaps[-1] < 2.0 * courtesy.COURTESY_TIME_GAP_S * HOST_MPS
    # It brakes for it (the gap controller's bound, plus its own dawdling), and comfortably:
    # within the 2 m/s^2 a follower is allowed by the planner's checks.
    assert -2.0 < _worst_1s_mps2(accels) < -0.8 * courtesy.COURTESY_DECEL_MPS2


def test_less_cooperative_cars_brake_less(tmp_path: Path) -> None:
    (tmp_path / "full").mkdir()
    (tmp_path / "half").mkdir()
    full = _worst_1s_mps2(_drive(tmp_path / "full", 1.0, [1] * 250)[1])
    gaps, accels, _ = _drive(tmp_path / "half", 0.5, [1] * 250)
    assert full + 0.2 < _worst_1s_mps2(accels)
    assert gaps[-1] > gaps[0] + 5.0  # still opening the gap in 5 s


@pytest.mark.parametrize("cooperation, segments", [(0.0, [1] * 250), (1.0, [0] * 250)],
                         ids=["uncooperative traffic", "no indicator"])
def test_no_gap_without_cooperation_or_indicator(tmp_path: Path, cooperation: float, segments: list[int]) -> None:
    gaps, _, asked = _drive(tmp_path, cooperation, segments)
    assert asked == 0
    assert max(gaps) < 8.0  # it keeps pace beside the host (capped at its speed)


def test_the_car_is_released_when_the_indicator_goes_off(tmp_path: Path) -> None:
    gaps, accels, asked = _drive(tmp_path, 1.0, [1] * 100 + [0] * 400)
    assert asked == 1
    assert gaps[100] > gaps[0] + 2.0
    # Released, it stops falling back: it speeds up to the host's speed again (capped at it,
    # it cannot pass) and 8 s later is far short of the ~37 m it opens when asked throughout
    # (test_the_car_beside_opens_a_gap_for_the_indicating_host).
    assert max(accels[150:]) > 0.3
    assert gaps[-1] < 0.5 * courtesy.COURTESY_TIME_GAP_S * HOST_MPS


def test_indicating_left_asks_no_car_in_the_lane_to_the_right(tmp_path: Path) -> None:
    _, _, asked = _drive(tmp_path, 1.0, [1] * 50, side=courtesy.SIDE_LEFT)
    assert asked == 0


def test_a_car_alongside_falls_back_unless_the_host_aims_behind_it(tmp_path: Path) -> None:
    """A car alongside (its front ahead of the host's, its rear behind) that keeps the host's
    speed is asked to fall back while lcp aims for the gap beside or ahead (highway EIDM right
    1500 seed 9 and 2000 seed 2: such a car kept pace for the whole request); while lcp aims for
    the gap behind it - falling back itself - it is not asked, so the two do not brake together."""
    (tmp_path / "beside").mkdir()
    (tmp_path / "behind").mkdir()
    gaps, accels, asked = _drive(tmp_path / "beside", 1.0, [1] * 500, alongside=True, gap=2)
    assert asked == 1
    assert gaps[0] < -5.0  # alongside: the host's rear is ahead of car1's front by less than nothing
    assert gaps[-1] > 0.5 * courtesy.COURTESY_TIME_GAP_S * HOST_MPS  # fell back behind the host
    assert -2.0 < _worst_1s_mps2(accels) < -0.8 * courtesy.COURTESY_DECEL_MPS2
    gaps, _, asked = _drive(tmp_path / "behind", 1.0, [1] * 250, alongside=True, gap=courtesy.GAP_BEHIND)
    assert asked == 0
    assert max(gaps) < -5.0  # still alongside


@pytest.mark.parametrize("indicator", [True, False])
def test_the_bridge_lets_the_cars_see_lcps_indicator(indicator: bool) -> None:
    """In a co-simulated episode (highway seed 10, right, 1500 veh/h/lane: docs/sumo.md) a
    right-lane car keeps pace behind lcp's host; with traffic.indicator it makes room and lcp
    completes the change within 20 s, without it lcp is still looking for a gap at the end."""
    world = worldfile.load(HIGHWAY, {"traffic.flow_vph_per_lane": 1500, "request.direction": "right",
                                     "traffic.indicator": indicator, "duration_s": 20})
    ep = bridge.run_episode(world, 10, driver="lcp", cache=NET_CACHE,
                            bus_factory=lambda cfg: StreamBus(ecu=ecu_binary(), config=cfg))
    completed = any(r["segment"] == bridge.SEG_COMPLETE for r in ep.rows)
    assert completed == indicator
    assert (ep.rows[-1]["lane"] == world.target_lane) == indicator
