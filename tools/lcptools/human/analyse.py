# SPDX-License-Identifier: Apache-2.0
"""Figures of one event, human vs lcp, and the totals over events (what `lcp human` reports).

Both sides are measured the same way (`profile`): a lateral path sampled at 10 Hz, its
lateral duration = the time its speed (Savitzky-Golay cubic, 1.5 s) stays above 0.1 m/s
around the crossing, its peak lateral acceleration and jerk from the 2.5 s filter (the
README's recommendation; the 1.5 s one is noise-dominated). The human path is the
recorded ego's lateral offset from the origin lane centre; lcp's is its plan in the
motion pass (replay.py): the rest-to-rest quintic of its chosen T (LCP_STATUS2.TLateral)
over the displacement to the target lane centre, sampled like the human's. (Unfiltered,
such a quintic peaks at 10 sqrt(3)/3 D/T^2 and 60 D/T^3; the path RMSE uses lcp's own
8-point preview.)
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from lcptools.human.convert import lateral_from_origin, raw_lateral
from lcptools.human.events import Event
from lcptools.human.label import BEHAVIOURS, LAT_SPEED_MPS, DIRECT_S, HumanSide
from lcptools.human.replay import SEG, Pass

BEH = {0: "lane_change", 1: "wait", 2: "accelerate", 3: "decelerate"}


def quintic_shape(u: np.ndarray) -> np.ndarray:
    u = np.clip(u, 0.0, 1.0)
    return u ** 3 * (10.0 - 15.0 * u + 6.0 * u * u)


PROFILE_DT_S = 0.1
DURATION_FILTER_S = 1.5
PEAK_FILTER_S = 2.5


def profile(t: np.ndarray, y: np.ndarray, t_centre: float | None = None) -> tuple[float | None, float, float]:
    """(lateral duration [s] or None when the motion is not inside the samples, peak |lateral
    accel| [m/s^2], peak |jerk| [m/s^3]) of a lateral path y(t) towards the target, by the
    rule above around t_centre (default: the peak lateral speed; the human's: the crossing,
    t = 0), the peaks taken inside the lateral motion (the whole path when its start or
    end is not inside the samples). t: uniform samples."""
    from lcptools.human.events import sg_derivatives, sg_smooth

    _, vy = sg_smooth(t, y, DURATION_FILTER_S)
    i0 = int(np.argmax(vy)) if t_centre is None else int(np.argmin(np.abs(t - t_centre)))
    slow = vy <= LAT_SPEED_MPS
    before = np.nonzero(slow[:i0])[0]
    after = np.nonzero(slow[i0:])[0]
    dur = None
    if len(before) and len(after):
        # threshold crossings interpolated between the samples
        b, a = int(before[-1]), i0 + int(after[0])
        tb = t[b] + (LAT_SPEED_MPS - vy[b]) / (vy[b + 1] - vy[b]) * (t[b + 1] - t[b])
        ta = t[a - 1] + (vy[a - 1] - LAT_SPEED_MPS) / (vy[a - 1] - vy[a]) * (t[a] - t[a - 1])
        dur = float(ta - tb)
    lo = int(before[-1]) if len(before) else 0
    hi = i0 + int(after[0]) + 1 if len(after) else len(t)
    _, _, a2, j2 = sg_derivatives(t, y, PEAK_FILTER_S, 3, 3)
    return dur, float(np.max(np.abs(a2[lo:hi]))), float(np.max(np.abs(j2[lo:hi])))


def quintic_path(D: float, T: float, pad_s: float = 3.0) -> tuple[np.ndarray, np.ndarray]:
    """A rest-to-rest quintic of D over T, sampled at PROFILE_DT_S with pad_s of rest each side."""
    t = np.arange(-pad_s, T + pad_s + 1e-9, PROFILE_DT_S)
    return t, D * quintic_shape(t / T)


def fit_quintic(t: np.ndarray, y: np.ndarray) -> tuple[float, float, float, float]:
    """Least-squares minimum-jerk step y = y0 + A q((t - t0)/T) over a grid of (T, t0), y0
    and A linear: (T, t0, A, rmse)."""
    best = (math.nan, math.nan, math.nan, math.inf)
    n = len(t)
    sy, syy = float(y.sum()), float((y * y).sum())
    for T in np.arange(1.0, 12.0 + 1e-9, 0.05):
        t0s = np.arange(t[0] - T, t[-1], 0.05)
        Q = quintic_shape((t[None, :] - t0s[:, None]) / T)  # one row per t0
        sq, sqq, sqy = Q.sum(1), (Q * Q).sum(1), Q @ y
        det = n * sqq - sq * sq
        ok = det > 1e-9
        A = np.where(ok, (n * sqy - sq * sy) / np.where(ok, det, 1.0), 0.0)
        y0 = (sy - A * sq) / n
        sse = syy + n * y0 * y0 + A * A * sqq - 2 * y0 * sy - 2 * A * sqy + 2 * y0 * A * sq
        sse = np.where(ok, sse, np.inf)
        i = int(np.argmin(sse))
        r = math.sqrt(max(0.0, float(sse[i])) / n)
        if r < best[3]:
            best = (float(T), float(t0s[i]), float(A[i]), r)
    return best


@dataclass
class EventFigures:
    event_id: str
    direction: str
    complete: bool
    decided_before_window: bool
    human_label: str | None
    lcp_choice: str | None
    human_t_lat_start_s: float | None
    human_lat_duration_s: float | None
    human_quintic_T_s: float | None
    human_peak_alat_mps2: float | None
    human_peak_jlat_mps3: float | None
    human_lat_disp_m: float | None
    lcp_T_s: float | None
    lcp_lat_duration_s: float | None
    lcp_peak_alat_mps2: float | None
    lcp_peak_jlat_mps3: float | None
    lcp_path_rmse_m: float | None
    lcp_started_in_scene: bool
    lcp_start_minus_human_s: float | None
    human_gap_lead_m: float | None
    human_gap_foll_m: float | None
    lcp_gap_lead_m: float | None
    lcp_gap_foll_m: float | None
    speed_mps: float

    def as_dict(self) -> dict[str, Any]:
        return asdict(self)


def preview_path(preview: list[tuple[float, float, float, float]], sign: float) -> tuple[np.ndarray, np.ndarray]:
    """(t from the preview's tick, lateral displacement towards the target from its first
    point) of lcp's 8-point preview (LCP_PREVIEW: T, S, D from the host's lane centre, V)."""
    tau = np.array([p[0] for p in preview])
    d = np.array([sign * p[2] for p in preview])
    return tau, d - d[0]


def target_gaps(row: dict[str, Any], sign: float, lane_w: float, ego_len: float) -> tuple[float | None, float | None]:
    """Bumper-to-bumper gaps to the nearest vehicle ahead / behind in the target lane in a
    replay row (objects with their centre 0.5..1.5 lane widths towards the target)."""
    lead: float | None = None
    foll: float | None = None
    for rel_s, rel_d, _vs, length in row["objects"]:
        if not 0.5 * lane_w <= sign * rel_d <= 1.5 * lane_w:
            continue
        g = abs(rel_s) - 0.5 * (length + ego_len)
        if rel_s >= 0:
            lead = g if lead is None else min(lead, g)
        else:
            foll = g if foll is None else min(foll, g)
    return lead, foll


def _row_at(p: Pass, t: float) -> dict[str, Any] | None:
    return min(p.rows, key=lambda r: abs(r["t"] - t)) if p.rows else None


def lcp_choice(scene: Pass, t_req: float) -> str | None:
    """lcp's choice by the human's rule: lane_change when its lateral motion starts within
    DIRECT_S of the request, else its segment-1 behaviour DIRECT_S after it (None: idle)."""
    for r in scene.rows:
        if t_req - 1e-9 <= r["t"] <= t_req + DIRECT_S and r["segment"] == SEG["motion"]:
            return "lane_change"
    at = _row_at(scene, t_req + DIRECT_S)
    if at is None or at["segment"] != SEG["behaviour"]:
        return None
    return BEH.get(at["behaviour"])


def figures(ev: Event, hs: HumanSide, scene: Pass, motion: Pass | None) -> EventFigures:
    m = ev.meta
    e = ev.ego
    complete = bool(m["complete"]) and hs.t_lat_start is not None and hs.t_lat_end is not None
    h_dur = None
    # Human quintic T: own fit over the window (complete events only).
    h_T = None
    if complete:
        ts = np.arange(hs.t_first, hs.t_last + 1e-9, 0.1)
        ys = np.array([lateral_from_origin(ev, t)[0] for t in ts])
        T, _t0, A, rmse = fit_quintic(ts, ys)
        if rmse < 0.25 and A > 0.6 * float(m["lane_spacing_m"]):
            h_T = T
    peak_a = peak_j = None
    if complete:
        ts = np.arange(hs.t_first, hs.t_last + 1e-9, PROFILE_DT_S)
        yr = np.array([raw_lateral(ev, t) for t in ts])
        h_dur, peak_a, peak_j = profile(ts, yr, 0.0)
    lane_w = float(m["lane_spacing_m"])
    # lcp's motion (motion pass).
    l_T = l_dur = l_a = l_j = rmse_path = None
    if motion is not None and hs.t_lat_start is not None:
        fm = motion.first_motion()
        fp = motion.first_motion_preview()
        if fm is not None and fm["t_lateral"] > 0:
            l_T = fm["t_lateral"]
            D = lane_w - fm["lat_m"]
            l_dur, l_a, l_j = profile(*quintic_path(D, l_T))
        if fm is not None and fp is not None and hs.t_lat_end is not None:
            # Plan from the human's start state: the preview (t from its tick, d from the
            # host's lane centre) shifted so it starts where and when the human started.
            tau, dd = preview_path(fp["preview"], ev.sign)
            lat0 = lateral_from_origin(ev, hs.t_lat_start)[0]
            t_h = np.arange(hs.t_lat_start, min(hs.t_lat_end, hs.t_last) + 1e-9, 0.1)
            y_h = np.array([lateral_from_origin(ev, t)[0] for t in t_h])
            y_l = lat0 + np.interp(t_h - hs.t_lat_start, tau, dd)
            rmse_path = float(np.sqrt(np.mean((y_h - y_l) ** 2)))
    # Decisions (scene pass).
    first = scene.first_motion()
    started = first is not None
    dt_start = (first["t"] - hs.t_lat_start) if started and first is not None and hs.t_lat_start is not None else None
    h_lead = h_foll = l_lead = l_foll = None
    if hs.t_lat_start is not None:
        r = _row_at(scene, hs.t_lat_start)
        if r is not None:
            h_lead, h_foll = target_gaps(r, ev.sign, lane_w, e.length_m)
    if first is not None:
        l_lead, l_foll = target_gaps(first, ev.sign, lane_w, e.length_m)
    return EventFigures(
        event_id=ev.event_id, direction=ev.direction, complete=complete, decided_before_window=hs.decided_before_window,
        human_label=hs.label, lcp_choice=lcp_choice(scene, hs.t_req) if hs.label is not None else None,
        human_t_lat_start_s=hs.t_lat_start, human_lat_duration_s=h_dur, human_quintic_T_s=h_T,
        human_peak_alat_mps2=peak_a, human_peak_jlat_mps3=peak_j,
        human_lat_disp_m=hs.lat_disp_m if complete else None,
        lcp_T_s=l_T if complete else None, lcp_lat_duration_s=l_dur if complete else None,
        lcp_peak_alat_mps2=l_a if complete else None, lcp_peak_jlat_mps3=l_j if complete else None,
        lcp_path_rmse_m=rmse_path if complete else None, lcp_started_in_scene=started,
        lcp_start_minus_human_s=dt_start, human_gap_lead_m=h_lead, human_gap_foll_m=h_foll,
        lcp_gap_lead_m=l_lead, lcp_gap_foll_m=l_foll, speed_mps=float(m["v_cross_mps"]))


#: figure -> (human key, lcp key) for the totals
PAIRS = {
    "lateral_duration_s": ("human_lat_duration_s", "lcp_lat_duration_s"),
    "quintic_T_s": ("human_quintic_T_s", "lcp_T_s"),
    "peak_lat_accel_mps2": ("human_peak_alat_mps2", "lcp_peak_alat_mps2"),
    "peak_lat_jerk_mps3": ("human_peak_jlat_mps3", "lcp_peak_jlat_mps3"),
    "gap_lead_m": ("human_gap_lead_m", "lcp_gap_lead_m"),
    "gap_foll_m": ("human_gap_foll_m", "lcp_gap_foll_m"),
}


def stats(vals: list[float | None]) -> dict[str, float | int | None]:
    v = np.array([x for x in vals if x is not None and not math.isnan(x)], dtype=float)
    if len(v) == 0:
        return {"n": 0, "median": None, "p10": None, "p90": None}
    return {"n": int(len(v)), "median": float(np.median(v)), "p10": float(np.percentile(v, 10)),
            "p90": float(np.percentile(v, 90))}


def wilson(k: int, n: int, z: float = 1.96) -> tuple[float, float]:
    """95 % Wilson score interval of a proportion k/n."""
    if n == 0:
        return (0.0, 1.0)
    p = k / n
    den = 1.0 + z * z / n
    c = (p + z * z / (2 * n)) / den
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / den
    return (max(0.0, c - h), min(1.0, c + h))


def totals(figs: list[EventFigures]) -> dict[str, Any]:
    out: dict[str, Any] = {"events": len(figs), "complete": sum(f.complete for f in figs),
                           "decided_before_window": sum(f.decided_before_window for f in figs),
                           "human": {}, "lcp": {}}
    for name, (hk, lk) in PAIRS.items():
        out["human"][name] = stats([getattr(f, hk) for f in figs])
        out["lcp"][name] = stats([getattr(f, lk) for f in figs])
    out["lcp"]["path_rmse_m"] = stats([f.lcp_path_rmse_m for f in figs])
    labelled = [f for f in figs if f.human_label is not None]
    conf = {h: {c: 0 for c in (*BEHAVIOURS, "none")} for h in BEHAVIOURS}
    agree = 0
    for f in labelled:
        conf[str(f.human_label)][f.lcp_choice or "none"] += 1
        agree += int(f.human_label == f.lcp_choice)
    lo, hi = wilson(agree, len(labelled))
    out["behaviour"] = {"labelled": len(labelled), "agree": agree,
                        "agreement": agree / len(labelled) if labelled else None,
                        "agreement_95ci": [lo, hi], "confusion": conf}
    out["lcp_started_in_scene"] = sum(f.lcp_started_in_scene for f in figs)
    return out
