# SPDX-License-Identifier: Apache-2.0
"""`lcp fit`: the motion cost weight and the classifier W from human lane changes.

**Motion** (the firm part: complete, not staged events). lcp's lateral duration T comes
from eq. (7); on a free road its jerk and time terms dominate (~720 w_jerk D^2/T^5 +
w_time T), so the ratio w_time / w_jerk sets T, and w_jerk stays 1 (the scale of the
cost). The fit runs lcp-ecu itself (the motion pass of replay.py) for each event at each
w_time of a grid and takes the w_time minimising
(log median_i dur_lcp/dur_human)^2 + (log median_i peak_acc_lcp/peak_acc_human)^2, both
measured the same way (analyse.profile): one parameter cannot follow the spread between
drivers (humans are both quicker and gentler than one minimum-jerk profile), so it is set
so the typical event's ratios are 1; the per-event RMS log error is reported next to it.
k-fold cross-validated.

**Classifier** (as far as 16-odd labelled events allow). Parameterisation: W keeps the
factored form W[b][r][c] = rows[r][b] * cols[c] with the default column kernel; only the
rows FIT_ROWS are fitted (4 behaviours x len(FIT_ROWS) = 48 numbers), by multinomial
logistic regression of the human label on the pattern column lcp reported at the decision
moment, with an L2 penalty pulling towards lcp's default rows (lambda chosen by
leave-one-out cross-validation from LAMBDAS). Features: the pattern column now, scaled by
the kernel's total weight (the history columns of the data's short windows repeat the
first column, and the future columns are taken equal to the present: an approximation the
report states). The host's own acceleration and lateral rows are left out: the label is
defined on the host's recorded acceleration, so they would leak it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

import numpy as np

from lcptools.human import analyse, replay
from lcptools.human.events import Event
from lcptools.human.label import BEHAVIOURS, human_side
from lcptools.human.replay import MOTION_LEAD_S

W_TIME_GRID = (0.5, 0.75, 1.0, 1.5, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0, 14.0, 20.0)
#: pattern rows whose classifier weights are fitted (names of lcp_pattern_row_name())
FIT_ROWS = ("bias", "own_front.dist", "own_front.speed", "tgt_front.occ", "tgt_front.dist", "tgt_front.speed",
            "tgt_side.occ", "tgt_side.speed", "tgt_side.lat", "tgt_back.occ", "tgt_back.dist", "tgt_back.speed")
ROW_NAMES = ("bias",
             "own_front.occ", "own_front.dist", "own_front.speed", "own_back.occ", "own_back.dist", "own_back.speed",
             "tgt_front.occ", "tgt_front.dist", "tgt_front.speed", "tgt_side.occ", "tgt_side.dist", "tgt_side.speed",
             "tgt_back.occ", "tgt_back.dist", "tgt_back.speed", "curvature", "host_speed", "host_accel",
             "host_lat_speed", "host_lat_accel", "urgency_dist", "urgency_time",
             "own_front.lat", "own_back.lat", "tgt_front.lat", "tgt_side.lat", "tgt_back.lat")
LAMBDAS = (0.01, 0.03, 0.1, 0.3, 1.0, 3.0, 10.0)


# ----------------------------------------------------------------------------- motion

@dataclass
class MotionSample:
    event_id: str
    dur_h: float
    acc_h: float
    #: w_time -> (lcp duration, lcp peak accel, lcp T)
    lcp: dict[float, tuple[float, float, float]]


def motion_samples(events: list[Event], ecu: str | Path, base_config: str | None, work: Path,
                   grid: tuple[float, ...] = W_TIME_GRID, progress: Callable[[int], None] | None = None
                   ) -> list[MotionSample]:
    base = Path(base_config).read_text() if base_config else ""
    cfgs = {}
    for w in grid:
        p = work / f"w_time_{w:g}.cfg"
        p.write_text(base + f"\nw_time = {w!r}\npreview_dt_s = {replay.PREVIEW_DT_S}\n")
        cfgs[w] = p
    out = []
    for ev in events:
        hs = human_side(ev)
        if not ev.meta["complete"] or ev.meta["staged"] or hs.t_lat_start is None or hs.t_lat_end is None:
            if progress:
                progress(len(grid))
            continue
        ts = np.arange(hs.t_first, hs.t_last + 1e-9, analyse.PROFILE_DT_S)
        from lcptools.human.convert import raw_lateral
        dur_h, acc_h, _ = analyse.profile(ts, np.array([raw_lateral(ev, t) for t in ts]), 0.0)
        if dur_h is None:
            continue
        lcp: dict[float, tuple[float, float, float]] = {}
        t_req = max(hs.t_first, hs.t_lat_start - MOTION_LEAD_S)
        for w, cfg in cfgs.items():
            ps = replay.run_pass(ev, t_req, with_objects=False, ecu=ecu, config=cfg, t_stop=t_req + 3.0)
            fm = ps.first_motion()
            if fm is not None and fm["t_lateral"] > 0:
                D = float(ev.meta["lane_spacing_m"]) - fm["lat_m"]
                d, a, _j = analyse.profile(*analyse.quintic_path(D, fm["t_lateral"]))
                if d is not None:
                    lcp[w] = (d, a, fm["t_lateral"])
            if progress:
                progress(1)
        out.append(MotionSample(ev.event_id, dur_h, acc_h, lcp))
    return out


def motion_loss(samples: list[MotionSample], w: float) -> float:
    """(log median duration ratio)^2 + (log median peak-accel ratio)^2 (inf when lcp did
    not start in some event)."""
    if not samples or any(w not in s.lcp for s in samples):
        return math.inf
    rd = float(np.median([s.lcp[w][0] / s.dur_h for s in samples]))
    ra = float(np.median([s.lcp[w][1] / s.acc_h for s in samples]))
    return math.log(rd) ** 2 + math.log(ra) ** 2


def motion_rms_log_error(samples: list[MotionSample], w: float) -> float:
    """Per event: (log dur ratio)^2 + (log accel ratio)^2, RMS over events."""
    errs = []
    for s in samples:
        if w not in s.lcp:
            errs.append(10.0)  # lcp did not start: as bad as it gets
            continue
        d, a, _ = s.lcp[w]
        errs.append(math.log(d / s.dur_h) ** 2 + math.log(a / s.acc_h) ** 2)
    return float(math.sqrt(np.mean(errs))) if errs else math.inf


def best_w(samples: list[MotionSample], grid: tuple[float, ...]) -> float:
    return min(grid, key=lambda w: motion_loss(samples, w))


def folds(n: int, k: int) -> list[list[int]]:
    """k folds of 0..n-1, interleaved (deterministic)."""
    return [list(range(i, n, k)) for i in range(k) if i < n]


def motion_cv(samples: list[MotionSample], grid: tuple[float, ...], k: int = 5) -> dict[str, Any]:
    """k-fold CV: w fitted on the other folds, duration / accel ratios lcp/human on the held-out fold."""
    ratios_d, ratios_a, chosen = [], [], []
    for f in folds(len(samples), min(k, len(samples))):
        train = [s for i, s in enumerate(samples) if i not in f]
        w = best_w(train, grid)
        chosen.append(w)
        for i in f:
            s = samples[i]
            if w in s.lcp:
                ratios_d.append(s.lcp[w][0] / s.dur_h)
                ratios_a.append(s.lcp[w][1] / s.acc_h)
    return {"k": min(k, len(samples)), "w_time_per_fold": chosen,
            "median_duration_ratio": float(np.median(ratios_d)) if ratios_d else None,
            "median_accel_ratio": float(np.median(ratios_a)) if ratios_a else None,
            "loss": math.log(float(np.median(ratios_d))) ** 2 + math.log(float(np.median(ratios_a))) ** 2
            if ratios_d else None}


# ------------------------------------------------------------------------- classifier

def softmax(Y: np.ndarray) -> np.ndarray:
    Z = Y - Y.max(axis=1, keepdims=True)
    E = np.exp(Z)
    return E / E.sum(axis=1, keepdims=True)


def fit_logistic(X: np.ndarray, y: np.ndarray, theta0: np.ndarray, lam: float, iters: int = 3000) -> np.ndarray:
    """argmin_theta  mean_i -log softmax(X_i theta)[y_i] + lam |theta - theta0|^2, theta
    (features x classes), by gradient descent with a fixed step (convex: converges)."""
    n, p = X.shape
    k = theta0.shape[1]
    Yh = np.eye(k)[y]
    theta = theta0.copy()
    L = 0.5 * float(np.max(np.sum(X * X, axis=1))) + 2.0 * lam  # Lipschitz bound of the gradient
    step = 1.0 / max(L, 1e-9)
    for _ in range(iters):
        P = softmax(X @ theta)
        g = X.T @ (P - Yh) / n + 2.0 * lam * (theta - theta0)
        theta -= step * g
        if float(np.max(np.abs(g))) < 1e-7:
            break
    return theta


def predict(X: np.ndarray, theta: np.ndarray) -> np.ndarray:
    return np.argmax(X @ theta, axis=1)


def loo_accuracy(X: np.ndarray, y: np.ndarray, theta0: np.ndarray, lam: float) -> float:
    ok = 0
    for i in range(len(y)):
        m = np.arange(len(y)) != i
        th = fit_logistic(X[m], y[m], theta0, lam)
        ok += int(predict(X[i:i + 1], th)[0] == y[i])
    return ok / len(y)


def features(pattern: list[float], kernel_sum: float) -> np.ndarray:
    idx = [ROW_NAMES.index(r) for r in FIT_ROWS]
    return kernel_sum * np.array([pattern[i] for i in idx])


def default_rows(ecu: str | Path) -> tuple[np.ndarray, np.ndarray]:
    """lcp-ecu's W in factored form (rows x behaviours, columns), recovered from
    --print-config: the default W is rank one per row."""
    import subprocess

    r = subprocess.run([str(ecu), "--print-config"], capture_output=True, text=True, timeout=30, check=True)
    W: dict[tuple[str, str], list[float]] = {}
    for ln in r.stdout.splitlines():
        if ln.startswith("weights."):
            k, v = ln.split("=")
            name = k.strip()[len("weights."):]
            row, beh = name.rsplit(".", 1)
            W[(row, beh)] = [float(x) for x in v.split()]
    cols = np.array(W[("bias", "lc")])
    cols = cols / cols.sum() if cols.sum() != 0 else cols
    ksum = 1.0
    rows = np.zeros((len(ROW_NAMES), 4))
    for i, row in enumerate(ROW_NAMES):
        for b, beh in enumerate(("lc", "wait", "acc", "dec")):
            rows[i, b] = float(np.sum(W[(row, beh)])) / ksum
    return rows, cols


def write_config(path: Path, header: list[str], w_time: float | None, rows: dict[str, list[float]]) -> None:
    lines = [f"# {h}" for h in header]
    if w_time is not None:
        lines.append(f"w_time = {w_time!r}")
    for name, vals in rows.items():
        lines.append(f"weights.{name} = " + " ".join(f"{v:.6g}" for v in vals))
    path.write_text("\n".join(lines) + "\n")


BEH_INDEX = {b: i for i, b in enumerate(BEHAVIOURS)}
