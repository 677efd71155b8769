# SPDX-License-Identifier: Apache-2.0
"""lcp human / lcp fit on a two-event NGSIM fixture (test/py/fixtures/ngsim) and on
synthetic data with known answers."""

from __future__ import annotations

import csv
import gzip
import json
import math
import subprocess
import sys
from pathlib import Path

import cantools
import numpy as np
import pytest

from lcptools.paths import DBC as DBC_PATH
from lcptools.frames import FrameSource
from lcptools.human import analyse, fit
from lcptools.human.convert import tick_inputs, request
from lcptools.human.events import Event, Lanes, Track, load_events, sg_smooth, HumanDataError
from lcptools.human.label import human_side
from lcptools.paths import ROOT, ecu_binary

FIX = Path(__file__).parent / "fixtures" / "ngsim"


@pytest.fixture(scope="module")
def events() -> list[Event]:
    return load_events(FIX)


def _raw_rows(event_id: str) -> list[dict[str, str]]:
    with gzip.open(FIX / "tracks.csv.gz", "rt") as f:
        return [r for r in csv.DictReader(f) if r["event_id"] == event_id]


def test_event_frames_round_trip_through_the_dbc(events: list[Event]) -> None:
    """At a recorded sample, the frames lcp-ecu gets decode (cantools, the reference
    decoder) to the recorded values within the DBC resolution: lane index and count, and
    every neighbour's centre-to-centre distance along s (raw CSV values, read here
    independently); lateral distances within the smoothing of the track (<= 0.3 m)."""
    db = cantools.database.load_file(str(DBC_PATH))
    for ev in events:
        rows = _raw_rows(ev.event_id)
        t = sorted({float(r["t_s"]) for r in rows if r["is_ego"] == "1"})[10]
        at = [r for r in rows if abs(float(r["t_s"]) - t) < 1e-6]
        ego = next(r for r in at if r["is_ego"] == "1")
        ti = tick_inputs(ev, t)
        frames = FrameSource().tick_frames(0, ti.host, request(ev, True), ti.objects)
        dec = {}
        objs = []
        for fid, data in frames:
            m = db.get_message_by_frame_id(fid)
            sig = m.decode(data, decode_choices=False)
            if m.name.startswith("OBJ_A_"):
                objs.append(sig)
            dec[m.name] = sig
        assert dec["HOST_LANE"]["LaneIndex"] == int(ego["lane"])
        assert dec["HOST_LANE"]["LaneCount"] == int(ev.meta["n_lanes"])
        assert dec["LC_REQUEST"]["Direction"] == (1 if ev.direction == "left" else 2)
        assert abs(dec["HOST_MOTION"]["Speed"] - float(ego["v_mps"])) < 0.5  # smoothed speed
        others = {int(r["vehicle_id"]) & 0xFF: r for r in at if r["is_ego"] == "0"
                  and abs(float(r["s_m"]) - float(ego["s_m"])) <= 200.0}
        assert objs and len(objs) == min(len(others), 32)
        for o in objs:
            r = others[int(o["Id"])]
            assert abs(o["RelS"] - (float(r["s_m"]) - float(ego["s_m"]))) <= 0.02 + 1e-9
            # lateral: raw d difference, corrected by the origin lane's centre line
            c = ev.lanes
            want_d = (float(r["d_m"]) - c.centre_at(ev.from_lane, float(r["s_m"]))) - \
                     (float(ego["d_m"]) - c.centre_at(ev.from_lane, float(ego["s_m"])))
            assert abs(o["RelD"] - want_d) < 0.3, (o, want_d)


def test_lateral_motion_matches_the_dataset(events: list[Event]) -> None:
    """Our own start/end of the lateral motion (label.py) against events.csv's (same rule,
    computed by the dataset's export script): within 0.1 s."""
    for ev in events:
        hs = human_side(ev)
        assert hs.t_lat_start is not None and hs.t_lat_end is not None
        assert abs(hs.t_lat_start + ev.meta["t_start_to_cross_s"]) < 0.1
        assert abs(hs.t_lat_end - ev.meta["t_cross_to_end_s"]) < 0.1


def test_profile_reproduces_the_datasets_figures(events: list[Event]) -> None:
    """Our measurement of a lateral path (analyse.profile on the raw offset) against the
    figures the dataset's export script published in events.csv for the same events:
    duration within 0.05 s, peak lateral acceleration (2.5 s filter) within 5 %."""
    from lcptools.human.convert import raw_lateral

    for ev in events:
        hs = human_side(ev)
        ts = np.arange(hs.t_first, hs.t_last + 1e-9, 0.1)
        dur, acc, _ = analyse.profile(ts, np.array([raw_lateral(ev, t) for t in ts]), 0.0)
        assert dur is not None and abs(dur - ev.meta["lat_duration_s"]) < 0.05
        assert abs(acc / ev.meta["peak_alat_sg25_mps2"] - 1.0) < 0.05


def _synthetic_event(v_of_t, t0: float, T: float = 4.0, t1: float = 6.0) -> Event:
    """A left change crossing the lane line at t = 0 (a quintic over T, so it starts moving
    at -T/2), recorded from t0."""
    t = np.round(np.arange(t0, t1 + 1e-9, 0.1), 3)
    v = np.array([v_of_t(x) for x in t])
    s = np.concatenate([[0.0], np.cumsum(0.5 * (v[1:] + v[:-1]) * 0.1)])
    d = 3.6 * analyse.quintic_shape((t + 0.5 * T) / T)
    lane = np.where(d < 1.8, 1, 2)
    ego = Track(1, True, t, s, d, v, lane, 4.5, 1.8)
    ego.smooth()
    grid = np.arange(-500.0, 800.0, 5.0)
    lanes = Lanes({1: grid, 2: grid}, {1: np.zeros_like(grid), 2: np.full_like(grid, 3.6)},
                  {1: np.full_like(grid, 3.6), 2: np.full_like(grid, 3.6)})
    meta = {"direction": "left", "from_lane": 1, "to_lane": 2, "n_lanes": 3, "complete": True, "staged": False,
            "lane_spacing_m": 3.6, "v_cross_mps": float(v_of_t(0.0))}
    return Event("synthetic", meta, {1: ego}, lanes)


#: a quintic over 4 s passes 0.1 m/s lateral speed 0.24 s after its geometric start (-2 s)
LAT_START = -2.0 + 0.24


@pytest.mark.parametrize("v_of_t, t0, want", [
    (lambda t: 20.0, -8.0, "wait"),                     # steady speed, 5 s between request and motion
    (lambda t: 20.0 + 0.6 * (t + 7.0), -8.0, "accelerate"),
    (lambda t: 25.0 - 0.6 * (t + 7.0), -8.0, "decelerate"),
    (lambda t: 20.0 + 0.2 * (t + 7.0), -8.0, "wait"),   # 0.2 m/s^2 < the 0.3 threshold
    (lambda t: 20.0, LAT_START - 1.5, "lane_change"),   # motion 0.5 s after the request
])
def test_labelling_rule(v_of_t, t0: float, want: str) -> None:
    ev = _synthetic_event(v_of_t, t0)
    hs = human_side(ev)
    assert hs.t_req == pytest.approx(t0 + 1.0)
    assert hs.t_lat_start is not None and abs(hs.t_lat_start - LAT_START) < 0.1
    assert not hs.decided_before_window
    assert hs.label == want


def test_decision_before_the_window_is_not_labelled() -> None:
    ev = _synthetic_event(lambda t: 20.0, LAT_START - 0.5)  # motion starts 0.5 s into the window
    hs = human_side(ev)
    assert hs.decided_before_window and hs.label is None and hs.t_req == pytest.approx(LAT_START - 0.5)


def test_profile_of_a_quintic_and_the_quintic_fit() -> None:
    """analyse.profile on a sampled quintic: the duration above 0.1 m/s within 0.3 s of the
    closed form T (1 - 2u), 30 u^2 (1-u)^2 D/T = 0.1; the filtered peak accel below the
    unfiltered 10 sqrt(3)/3 D/T^2 and close to it for long T; fit_quintic recovers T and D."""
    for T in (3.5, 5.0, 6.5):
        dur, acc, _ = analyse.profile(*analyse.quintic_path(3.6, T))
        k = 0.1 * T / 3.6 / 30.0
        u = 0.5 - math.sqrt(0.25 - math.sqrt(k))
        # the 1.5 s speed filter widens the profile a little: within 0.3 s
        assert dur is not None and abs(dur - T * (1 - 2 * u)) <= 0.3
        peak = 10 * math.sqrt(3) / 3 * 3.6 / T ** 2
        # the 2.5 s filter attenuates short profiles more: 30 % at T 3.5 s, 16 % at 5 s, < 12 % at 6.5 s
        assert (0.65 if T < 4 else 0.8 if T < 6 else 0.88) * peak < acc <= peak
        t, y = analyse.quintic_path(3.6, T)
        Tf, t0, A, rmse = analyse.fit_quintic(t, y)
        assert abs(Tf - T) < 0.051 and abs(A - 3.6) < 0.01 and rmse < 0.01


def test_sg_smooth_is_the_local_cubic_fit() -> None:
    """The convolution path (uniform samples) equals the per-sample least-squares fit."""
    t = np.arange(0.0, 6.0, 0.1)
    x = np.sin(t) + 0.05 * np.cos(9 * t)
    v, d = sg_smooth(t, x)
    for i in (3, 20, 40, 57):
        m = np.abs(t - t[i]) <= 0.75 + 1e-9
        if m.sum() < 15:
            continue
        c = np.polyfit(t[m] - t[i], x[m], 3)
        assert abs(v[i] - c[-1]) < 1e-9 and abs(d[i] - c[-2]) < 1e-9


def test_fit_recovers_known_classifier_weights() -> None:
    """Labels drawn from softmax(X theta_true): the fit (lambda small, prior 0) recovers
    theta_true up to the softmax's per-feature shift (compare with the class mean removed)."""
    rng = np.random.default_rng(7)
    n, p, k = 4000, 5, 4
    X = np.column_stack([np.ones(n), rng.uniform(-1, 1, (n, p - 1))])
    theta = rng.normal(0, 1.5, (p, k))
    P = fit.softmax(X @ theta)
    y = np.array([rng.choice(k, p=pi) for pi in P])
    got = fit.fit_logistic(X, y, np.zeros((p, k)), 1e-5, iters=20000)
    a = theta - theta.mean(axis=1, keepdims=True)
    b = got - got.mean(axis=1, keepdims=True)
    assert np.max(np.abs(a - b)) < 0.35, (a, b)
    assert np.corrcoef(a.ravel(), b.ravel())[0, 1] > 0.98


def test_motion_fit_recovers_a_known_w_time() -> None:
    """Humans that behave exactly like lcp at w_time 4 get w_time 4 back (and the CV picks it
    in every fold)."""
    grid = (1.0, 2.0, 4.0, 8.0)
    samples = []
    for i, T_of_w in enumerate(({1.0: 6.5, 2.0: 5.5, 4.0: 4.5, 8.0: 4.0}, {1.0: 6.0, 2.0: 5.5, 4.0: 5.0, 8.0: 4.0},
                                {1.0: 7.0, 2.0: 6.0, 4.0: 5.0, 8.0: 4.5})):
        lcp = {}
        for w, T in T_of_w.items():
            d, a, _ = analyse.profile(*analyse.quintic_path(3.6, T))
            lcp[w] = (d, a, T)
        samples.append(fit.MotionSample(f"e{i}", lcp[4.0][0], lcp[4.0][1], lcp))
    assert fit.best_w(samples, grid) == 4.0
    assert fit.motion_loss(samples, 4.0) == 0.0
    cv = fit.motion_cv(samples, grid, k=3)
    assert cv["w_time_per_fold"] == [4.0, 4.0, 4.0]


def test_fitted_config_round_trips_through_lcp_ecu(tmp_path: Path) -> None:
    """fit.write_config's file is read by lcp-ecu: w_time and each fitted row x the default
    column kernel come back from --print-config."""
    cfg = tmp_path / "fitted.cfg"
    fit.write_config(cfg, ["test"], 7.5, {"tgt_side.speed": [0.25, -1.5, 2.0, 0.125], "bias": [1, 2, 3, 4]})
    r = subprocess.run([str(ecu_binary()), "--print-config", "--config", str(cfg)], capture_output=True, text=True,
                       timeout=30)
    assert r.returncode == 0, r.stderr
    got = {ln.split("=")[0].strip(): ln.split("=")[1] for ln in r.stdout.splitlines()}
    assert float(got["w_time"]) == 7.5
    ramp = [0.5 * (c + 1) / 66.0 for c in range(11)] + [1.0 / 6.0] * 3
    for beh, v in zip(("lc", "wait", "acc", "dec"), (0.25, -1.5, 2.0, 0.125)):
        assert [float(x) for x in got[f"weights.tgt_side.speed.{beh}"].split()] == [v * c for c in ramp]
    bad = tmp_path / "bad.cfg"
    bad.write_text("weights.bias = 1 2 3\n")
    r = subprocess.run([str(ecu_binary()), "--print-config", "--config", str(bad)], capture_output=True, text=True,
                       timeout=30)
    assert r.returncode == 1 and "weights.bias" in r.stderr and "expected 4 numbers" in r.stderr


def test_lcp_human_on_the_fixture(tmp_path: Path) -> None:
    """The CLI end to end on two events: tables printed, JSON keyed as documented, lcp's T
    is one of its sampled durations, the plots written."""
    r = subprocess.run([sys.executable, "-m", "lcptools", "human", str(FIX), "--preset", "dev", "--out",
                        str(tmp_path)], cwd=ROOT / "tools", capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr[-3000:]
    assert "behaviour before the lateral motion" in r.stdout and "lateral_duration_s" in r.stdout
    js = json.loads((tmp_path / "human.json").read_text())
    assert js["totals"]["events"] == 2 and js["totals"]["complete"] == 2
    for side in ("human", "lcp"):
        for fig in ("lateral_duration_s", "peak_lat_accel_mps2", "quintic_T_s"):
            assert set(js["totals"][side][fig]) == {"n", "median", "p10", "p90"}
    for e in js["events"]:
        assert e["lcp_T_s"] is not None and 3.0 <= e["lcp_T_s"] <= 7.0
        assert abs(e["lcp_T_s"] * 2 - round(e["lcp_T_s"] * 2)) < 1e-6  # lat_t_step_s 0.5
    assert (tmp_path / "overlay.png").stat().st_size > 10000 and (tmp_path / "histograms.png").exists()


def test_bad_events_dir(tmp_path: Path) -> None:
    with pytest.raises(HumanDataError, match="events.csv: missing"):
        load_events(tmp_path)
    (tmp_path / "events.csv").write_text("event_id,direction\nx,left\n")
    with pytest.raises(HumanDataError, match="missing column"):
        load_events(tmp_path)
    r = subprocess.run([sys.executable, "-m", "lcptools", "human", str(tmp_path / "nope")], cwd=ROOT / "tools",
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and "not a directory" in r.stderr


def test_training_split_is_in_the_clone_unchanged() -> None:
    """data/ngsim-us101-lc is the default of `lcp human` / `lcp fit`, byte for byte as data/README.md records."""
    import hashlib
    import re as _re

    from lcptools.human import cli as human_cli

    data = ROOT / "data" / "ngsim-us101-lc"
    assert human_cli.DEFAULT_DATA == data
    recorded = dict((n, h) for h, n in _re.findall(r"^([0-9a-f]{64})  (\S+)$", (ROOT / "data" / "README.md").read_text(), _re.M))
    assert sorted(recorded) == ["README.md", "events.csv", "lanes.csv.gz", "tracks.csv.gz"]
    for name, h in recorded.items():
        assert hashlib.sha256((data / name).read_bytes()).hexdigest() == h, name
