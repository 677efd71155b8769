# SPDX-License-Identifier: Apache-2.0
"""Campaign figures of cut-ins (lcp sweep): the new follower's braking per change over a
campaign, crossings after an abort decision, and the RSS judge (ad-rss) of the host's lane
changes, on hand-built rows and situations whose expected values are computed here."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from lcptools.sumo import metrics, rss, sweep
from lcptools.sumo.worldfile import WorldError

ROOT = Path(__file__).resolve().parents[2]
DT = 0.02


# ---- the new follower's braking over a campaign ----------------------------------------


def test_p95_is_the_nearest_rank() -> None:
    assert metrics.p95([1.0, 5.0, 2.0]) == 5.0  # ceil(2.85) = 3rd of 3
    assert metrics.p95([0.1 * k for k in range(1, 21)]) == pytest.approx(1.9)  # ceil(19) = 19th of 20
    assert metrics.p95([0.1 * k for k in range(1, 22)]) == pytest.approx(2.0)  # ceil(19.95) = 20th of 21
    assert metrics.p95([]) is None


def _row(**kw: str) -> dict[str, str]:
    row = {k: "" for k in sweep.CSV_COLUMNS} | {k: "0" for k in ("collisions", "collisions_by_host", "starts",
                                                                 "aborts", "aborts_after_crossing", "cancels")}
    return row | {"success": "True", "overrun": "False", "off_road": "False", "stopped_before_end": "False"} | kw


def test_follower_braking_and_crossings_after_abort_summarised() -> None:
    # A discretionary episode with 15 changes and a mandatory one with 5.
    disc = [0.5] * 10 + [2.0] * 5
    mand = [2.5, 3.0, 3.6, 4.0, 6.0]
    rows = [_row(discretionary="True", follower_brakes_mps2=json.dumps(disc), crossings_after_abort="2",
                 rss_changes="15", rss_dangerous="4", rss_host_responsible="3"),
            _row(discretionary="False", follower_brakes_mps2=json.dumps(mand), crossings_after_abort="0",
                 rss_changes="5", rss_dangerous="5", rss_host_responsible="2")]
    st = sweep._stats(rows)
    # 20 values sorted: 0.5 x10, 2.0 x5, 2.5, 3.0, 3.6, 4.0, 6.0; p95 = the 19th = 4.0.
    assert st["follower_brake_changes"] == 20
    assert st["follower_brake_mps2_max"] == 6.0
    assert st["follower_brake_mps2_p95"] == 4.0
    assert st["follower_brake_le_2_share"] == 0.75       # 15 of 20
    assert st["follower_brake_gt_3p5_share"] == 0.15     # 3.6, 4.0, 6.0
    assert st["follower_brake_gt_3p5_share_discretionary"] == 0.0
    assert st["crossings_after_abort"] == 2
    assert st["rss_host_responsible_share"] == 0.25      # 5 of 20 changes
    crit = {"max_follower_brake_mps2": 3.5, "p95_follower_brake_mps2": 4.0, "max_crossings_after_abort": 0}
    res = {n: ok for n, ok, _ in sweep.check_criteria(crit, {"total": {"lcp": st}})}
    assert res == {"max_follower_brake_mps2": False, "p95_follower_brake_mps2": True,
                   "max_crossings_after_abort": False}
    res = {n: ok for n, ok, _ in sweep.check_criteria({"p95_follower_brake_mps2": 3.9}, {"total": {"lcp": st}})}
    assert res == {"p95_follower_brake_mps2": False}


def _seg_rows(spec: list[tuple[int, int, int]]) -> list[dict[str, int]]:
    """(segment, lane, ticks) runs -> per-tick rows."""
    return [{"segment": seg, "lane": lane} for seg, lane, n in spec for _ in range(n)]


def test_crossings_after_an_abort_decided_on_the_origin_side() -> None:
    B, M, C, A = 1, metrics.SEG_MOTION, metrics.SEG_COMPLETE, metrics.SEG_ABORTING
    # Abort decided in lane 0 (origin side); the host still crosses to 1 and back: 2 crossings.
    # Then a new change (MOTION again) crosses legitimately: not counted.
    rows = _seg_rows([(B, 0, 3), (M, 0, 3), (A, 0, 2), (A, 1, 2), (A, 0, 2), (B, 0, 2), (M, 0, 2), (M, 1, 2),
                      (C, 1, 2)])
    assert metrics.crossings_after_abort(rows) == 2
    # An abort after the crossing (a return): not a crossing after an abort before the line.
    rows = _seg_rows([(B, 0, 3), (M, 0, 3), (M, 1, 2), (A, 1, 2), (A, 0, 3)])
    assert metrics.crossings_after_abort(rows) == 0
    # A crossing on the decision's own tick: the host was across when lcp decided.
    rows = _seg_rows([(M, 0, 3), (A, 1, 2), (A, 0, 3)])
    assert metrics.crossings_after_abort(rows) == 0
    # Abort on the origin side and the host stays there: none.
    rows = _seg_rows([(M, 0, 3), (A, 0, 5), (B, 0, 3)])
    assert metrics.crossings_after_abort(rows) == 0
    # SUMO's driver: no segment.
    assert metrics.crossings_after_abort(_seg_rows([(-1, 0, 3), (-1, 1, 3)])) == 0


# ---- the RSS judge ---------------------------------------------------------------------


def rss_safe_distance(v_rear: float, v_front: float, rear: rss.Actor, front: rss.Actor) -> float:
    """RSS's safe longitudinal distance (Shalev-Shwartz et al. 2017, Definition 1)."""
    rho, a = rear.response_time_s, rear.accel_max_mps2
    return max(0.0, v_rear * rho + 0.5 * a * rho ** 2 + (v_rear + rho * a) ** 2 / (2 * rear.brake_min_mps2)
               - v_front ** 2 / (2 * front.brake_max_mps2))


LEN, WID = 4.5, 1.8


def cut_in(gap_m: float, v_follower: float, v_host: float = 25.0, lat_mps: float = 1.0,
           follower_lat_mps: float = 0.0) -> tuple[rss.Judge, list[rss.Verdict]]:
    """The host in lane 1 (d = 3.5) moves right towards lane 0 at lat_mps from t = 1 s to
    t = 4.5 s; the follower in lane 0 (d = 0), gap_m bumper to bumper behind at t = 0."""
    p = rss.RssParams()
    j = rss.Judge(p)
    d_host, d_fol, s_fol = 3.5, 0.0, 100.0 - LEN - gap_m
    verdicts = []
    for k in range(60):
        t = 0.1 * k
        vd = -lat_mps if 1.0 <= t < 4.5 else 0.0
        vdf = follower_lat_mps if 1.0 <= t < 4.5 else 0.0
        host = rss.Vehicle(0, 100.0 + v_host * t, d_host, LEN, WID, v_host, vd)
        fol = rss.Vehicle(1, s_fol + v_follower * t, d_fol, LEN, WID, v_follower, vdf)
        if k == 0:
            verdicts.append(j.states(host, [fol])[1])
            j.time_index = 0
            j.check = j.ad.rss.core.RssCheck()
        j.step(t, host, [fol])
        d_host += vd * 0.1
        d_fol += vdf * 0.1
    return j, verdicts


def test_rss_safe_distance_is_the_formula() -> None:
    p = rss.RssParams()
    for gap, v_f in ((10.0, 32.0), (150.0, 25.0), (40.0, 20.0)):
        _, (v,) = cut_in(gap, v_f)
        assert v.lon_evaluator.endswith("EgoFront")  # the host ahead of the follower
        assert v.lon_distance_m == pytest.approx(gap, abs=1e-6)
        assert v.lon_safe_distance_m == pytest.approx(rss_safe_distance(v_f, 25.0, p.others, p.host), rel=1e-6)
        assert v.lon_safe is (gap > rss_safe_distance(v_f, 25.0, p.others, p.host))


def test_a_cut_in_close_ahead_of_a_fast_follower_is_dangerous_and_the_hosts() -> None:
    j, _ = cut_in(10.0, 32.0)
    assert j.dangerous and j.responsible and not j.unattributed
    assert j.events and j.events[0]["conflict"] == "lateral"


def test_a_comfortable_gap_is_not_dangerous() -> None:
    j, _ = cut_in(150.0, 25.0)
    assert not j.dangerous and not j.responsible


@pytest.mark.parametrize("margin, dangerous", [(-1.0, True), (1.0, False)])
def test_the_verdict_turns_at_the_rss_distance(margin: float, dangerous: bool) -> None:
    p = rss.RssParams()
    d_safe = rss_safe_distance(25.0, 25.0, p.others, p.host)  # equal speeds: the gap stays
    j, _ = cut_in(d_safe + margin, 25.0)
    assert j.dangerous is dangerous and j.responsible is dangerous


def test_a_follower_that_moves_in_is_not_the_hosts_fault() -> None:
    """The host keeps its lane; the close, fast car behind moves into it: dangerous, but
    the lateral distance was lost by the other, not by the host."""
    j, _ = cut_in(10.0, 32.0, lat_mps=0.0, follower_lat_mps=1.0)
    assert j.dangerous and not j.responsible


def test_an_aborted_cut_in_is_a_proper_response() -> None:
    """Danger starts, the host turns back laterally within its response time: RSS's proper
    lateral response, so not the host's."""
    p = rss.RssParams()
    j = rss.Judge(p)
    d, t = 3.5, 0.0
    for k in range(50):
        t = 0.1 * k
        vd = -1.0 if 1.0 <= t < 1.5 else (0.5 if 1.5 <= t < 2.5 else 0.0)
        j.step(t, rss.Vehicle(0, 100.0 + 25 * t, d, LEN, WID, 25.0, vd),
               [rss.Vehicle(1, 100.0 - LEN - 10.0 + 32.0 * t, 0.0, LEN, WID, 32.0, 0.0)])
        d += vd * 0.1
    assert j.dangerous and not j.responsible


def test_judge_changes_on_episode_rows() -> None:
    """The per-tick rows of metrics.py: a change left into a lane with a car 8 m behind
    closing at 5 m/s is the host's; the same change with the car 200 m behind is safe."""
    def rows(gap: float) -> tuple[list[dict], int, int]:
        out, d = [], 0.0
        i_start = i_cross = -1
        for k in range(int(8.0 / DT)):
            t = k * DT
            vd = 3.5 / 3.0 if 2.0 <= t < 5.0 else 0.0
            if vd and i_start < 0:
                i_start = k
            lane = 1 if d >= 1.75 else 0
            if lane == 1 and i_cross < 0:
                i_cross = k
            out.append({"t": t, "host_s": 200.0 + 25.0 * t, "host_d": d, "host_v": 25.0, "host_a": 0.0, "lane": lane,
                        "neighbours": [("f", 200.0 - LEN - gap + 30.0 * t, 3.5, 30.0, 0.0, LEN, WID)]})
            d += vd * DT
        return out, i_start, i_cross

    for gap, expect in ((8.0, True), (200.0, False)):
        rs, i0, ic = rows(gap)
        (v,) = rss.judge_changes(rs, LEN, WID, DT, [(i0, ic)], rss.RssParams())
        assert v["dangerous"] is expect and v["host_responsible"] is expect
        if expect:
            assert v["events"][0]["object"] == "f"


def test_campaign_rss_key(tmp_path: Path) -> None:
    f = tmp_path / "c.yaml"
    base = f"worlds: [{ROOT / 'tools' / 'sumo' / 'highway.yaml'}]\nseeds: [1]\n"
    f.write_text(base + "rss: {others: {response_time_s: 2.0, brake_min_mps2: 3.0}, step_s: 0.2}\n")
    c = sweep.load_campaign(f)
    assert c.rss.others.response_time_s == 2.0 and c.rss.others.brake_min_mps2 == 3.0 and c.rss.step_s == 0.2
    assert c.rss.host == rss.RssParams().host
    assert all(j.rss == c.rss for j in c.jobs())
    f.write_text(base + "rss: {others: {reaction_s: 2.0}}\n")
    with pytest.raises(WorldError, match="rss.others.reaction_s: unknown key"):
        sweep.load_campaign(f)
    f.write_text(base + "rss: {host: {response_time_s: -1}}\n")
    with pytest.raises(WorldError, match=r"rss.host.response_time_s: expected a number"):
        sweep.load_campaign(f)
    f.write_text(base + "rss: {others: {brake_max_mps2: 3.0}}\n")  # below brake_min (4): ad-rss would reject it
    with pytest.raises(WorldError, match=r"rss.others: expected brake_max_mps2 >= brake_min_mps2"):
        sweep.load_campaign(f)


def test_traffic_family_campaigns() -> None:
    """The IDM / EIDM variants are the shipped campaigns' grids with cars of another law."""
    camps = {p.stem: sweep.load_campaign(p) for p in (ROOT / "tools" / "campaigns").glob("*.yaml")}
    for base in ("highway", "mandatory"):
        for cf in ("IDM", "EIDM"):
            c = camps[f"{base}_{cf.lower()}"]
            assert dict(c.grid)["traffic.car_following"] == (cf,)
            assert {k: v for k, v in c.grid if k != "traffic.car_following"} == dict(camps[base].grid)
            assert c.worlds == camps[base].worlds and c.seeds == camps[base].seeds
            assert set(camps[base].criteria) < set(c.criteria)
            assert c.criteria["max_crossings_after_abort"] == 0


def test_a_crossing_after_an_abort_flags_the_episode() -> None:
    assert sweep.flag_of({"success": True, "crossings_after_abort": 2}) == "flagged: crossings_after_abort"
    assert sweep.flag_of({"success": True, "crossings_after_abort": 0}) == ""


def test_how_deep_into_the_rss_zone() -> None:
    """lon_ratio_min: gap / RSS safe distance over the dangerous ticks; at equal speeds the
    gap stays, so it is the starting gap over the formula's distance."""
    p = rss.RssParams()
    d_safe = rss_safe_distance(25.0, 25.0, p.others, p.host)
    j, _ = cut_in(0.5 * d_safe, 25.0)
    assert j.lon_ratio_min == pytest.approx(0.5, abs=1e-6)
    j, _ = cut_in(150.0, 25.0)
    assert j.lon_ratio_min is None


@pytest.mark.parametrize("a_response, responsible", [(0.0, True), (-3.0, True), (-5.0, False)])
def test_a_braking_leader_is_a_longitudinal_conflict(a_response: float, responsible: bool) -> None:
    """The host follows its leader in its lane at a safe distance; the leader brakes at
    brake_max: the longitudinal distance is lost last, the host is the rear vehicle and
    must brake by at least brake_min (4 m/s^2) after its response time (0.5 s): braking
    3 m/s^2 is not enough, 5 m/s^2 is RSS's proper response."""
    p = rss.RssParams()
    gap0 = 95.0
    assert gap0 > rss_safe_distance(30.0, 30.0, p.host, p.others)  # safe before the leader brakes
    j = rss.Judge(p)
    s_h, v_h, a_h, s_l, v_l = 0.0, 30.0, 0.0, gap0 + LEN, 30.0
    for k in range(80):
        t = 0.1 * k
        a_l = -p.others.brake_max_mps2 if t >= 1.0 else 0.0
        j.step(t, rss.Vehicle(0, s_h, 0.0, LEN, WID, v_h, 0.0, a_h), [rss.Vehicle(1, s_l, 0.0, LEN, WID, v_l, 0.0, a_l)])
        if j.dangerous:
            a_h = a_response
        v_h, v_l = max(0.0, v_h + a_h * 0.1), max(0.0, v_l + a_l * 0.1)
        s_h, s_l = s_h + v_h * 0.1, s_l + v_l * 0.1
    assert j.dangerous and j.responsible is responsible
    if responsible:
        assert j.events[0]["conflict"] == "longitudinal"
