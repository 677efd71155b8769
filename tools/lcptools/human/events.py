# SPDX-License-Identifier: Apache-2.0
"""NGSIM lane-change events (the layout of data/ngsim-us101-lc/README.md), read at run time.

`load_events(dir)` reads events.csv, tracks.csv.gz and lanes.csv.gz into `Event`s: the
event's row (typed), one `Track` per vehicle (10 Hz samples, raw as recorded plus a
Savitzky-Golay cubic smoothing over 1.5 s, the dataset's own choice) and the lane geometry
(`Lanes`: centre and width per lane on a 5 m grid in s, linear in between). Nothing of the
dataset is copied into the repository; a missing file or column is a `HumanDataError` naming it.
"""

from __future__ import annotations

import csv
import gzip
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterator

import numpy as np

#: Savitzky-Golay smoothing of positions and speeds: cubic, 1.5 s (README: the 1.5 s filter).
SG_WINDOW_S = 1.5
SG_ORDER = 3


class HumanDataError(ValueError):
    """A bad or incomplete events directory (one line: file, row or column)."""


def sg_smooth(t: np.ndarray, x: np.ndarray, window_s: float = SG_WINDOW_S, order: int = SG_ORDER
              ) -> tuple[np.ndarray, np.ndarray]:
    """(value, first derivative) of x(t) from a local least-squares polynomial of `order`
    over +-window_s/2 around each sample (fewer samples at the ends; at least order + 1)."""
    d = sg_derivatives(t, x, window_s, order, 1)
    return d[0], d[1]


def sg_derivatives(t: np.ndarray, x: np.ndarray, window_s: float = SG_WINDOW_S, order: int = SG_ORDER,
                   nder: int = 1) -> list[np.ndarray]:
    """Value and derivatives 1..nder (nder <= order) of the local polynomial fit of sg_smooth."""
    out = _sg(t, x, window_s, order)
    return [out[k] * math.factorial(k) for k in range(nder + 1)]


def _sg(t: np.ndarray, x: np.ndarray, window_s: float, order: int) -> list[np.ndarray]:
    """Coefficients c_k (k = 0..order, x ~ sum c_k (t - t_i)^k) of the local fit at each sample."""
    n = len(t)
    coef = [np.zeros(n) for _ in range(order + 1)]
    coef[0] = np.array(x, dtype=float)
    if n < order + 1:
        if n >= 2:
            coef[1][:] = (x[-1] - x[0]) / (t[-1] - t[0])
        return coef
    half = 0.5 * window_s + 1e-9
    dts = np.diff(t)
    interior = range(0)
    if len(dts) and np.allclose(dts, dts[0], rtol=0.0, atol=1e-3):
        # Uniform samples (the data is 10 Hz): the same local fit as a convolution inside,
        # the loop below only at the ends.
        k = int(math.floor(half / dts[0] + 1e-6))
        if n >= 2 * k + 1 and 2 * k + 1 >= order + 1:
            tt = dts[0] * np.arange(-k, k + 1)
            pinv = np.linalg.pinv(np.vander(tt, order + 1))  # rows: coefficients, highest power first
            for p in range(order + 1):
                coef[p][k:n - k] = np.correlate(x, pinv[order - p], mode="valid")
            interior = range(k, n - k)
    for i in range(n):
        if i in interior:
            continue
        lo = int(np.searchsorted(t, t[i] - half))
        hi = int(np.searchsorted(t, t[i] + half, side="right"))
        while hi - lo < order + 1:
            lo = max(0, lo - 1)
            hi = min(n, hi + 1)
        c = np.polyfit(t[lo:hi] - t[i], x[lo:hi], order)
        for p in range(order + 1):
            coef[p][i] = c[order - p]
    return coef


@dataclass
class Track:
    vehicle_id: int
    is_ego: bool
    t: np.ndarray
    s: np.ndarray
    d: np.ndarray
    v: np.ndarray
    lane: np.ndarray
    length_m: float
    width_m: float
    #: smoothed (SG cubic 1.5 s): d, lateral speed dd/dt, v, dv/dt
    d_sm: np.ndarray = field(default_factory=lambda: np.zeros(0))
    vd_sm: np.ndarray = field(default_factory=lambda: np.zeros(0))
    v_sm: np.ndarray = field(default_factory=lambda: np.zeros(0))
    a_sm: np.ndarray = field(default_factory=lambda: np.zeros(0))

    def smooth(self) -> None:
        self.d_sm, self.vd_sm = sg_smooth(self.t, self.d)
        self.v_sm, self.a_sm = sg_smooth(self.t, self.v)

    def present(self, t: float) -> bool:
        return bool(self.t[0] - 1e-6 <= t <= self.t[-1] + 1e-6)

    def at(self, t: float, arr: np.ndarray) -> float:
        return float(np.interp(t, self.t, arr))

    def lane_at(self, t: float) -> int:
        """Lane label of the sample at or before t (-1 off the map)."""
        i = int(np.searchsorted(self.t, t + 1e-6, side="right")) - 1
        return int(self.lane[max(0, min(i, len(self.lane) - 1))])


@dataclass
class Lanes:
    """Lane centres and widths along s (README: interpolate linearly in s)."""
    s: dict[int, np.ndarray]
    centre: dict[int, np.ndarray]
    width: dict[int, np.ndarray]

    def has(self, lane: int) -> bool:
        return lane in self.s

    def centre_at(self, lane: int, s: float) -> float:
        """Centre of `lane` at s (held at its ends beyond the lane's range)."""
        return float(np.interp(s, self.s[lane], self.centre[lane]))

    def width_at(self, lane: int, s: float) -> float:
        return float(np.interp(s, self.s[lane], self.width[lane]))

    def slope_at(self, lane: int, s: float) -> float:
        """d(centre)/ds of `lane` at s (central difference over 10 m)."""
        return (self.centre_at(lane, s + 5.0) - self.centre_at(lane, s - 5.0)) / 10.0

    def curvature_at(self, lane: int, s: float) -> float:
        """Second derivative of the centre over +-20 m: the road curvature seen by the host."""
        h = 20.0
        return (self.centre_at(lane, s + h) - 2.0 * self.centre_at(lane, s) + self.centre_at(lane, s - h)) / (h * h)


def _bool(v: str) -> bool:
    return v.strip() == "True"


def _float(v: str) -> float:
    return float(v) if v.strip() != "" else math.nan


@dataclass
class Event:
    event_id: str
    meta: dict[str, Any]
    tracks: dict[int, Track]
    lanes: Lanes

    @property
    def ego(self) -> Track:
        return next(tr for tr in self.tracks.values() if tr.is_ego)

    @property
    def direction(self) -> str:
        return str(self.meta["direction"])

    @property
    def sign(self) -> float:
        """+1 for a left change (d increasing), -1 for a right change."""
        return 1.0 if self.direction == "left" else -1.0

    @property
    def from_lane(self) -> int:
        return int(self.meta["from_lane"])

    @property
    def to_lane(self) -> int:
        return int(self.meta["to_lane"])


#: events.csv columns read (and their types); the rest is kept as text.
EVENT_COLUMNS: dict[str, Any] = {
    "event_id": str, "direction": str, "from_lane": int, "to_lane": int, "n_lanes": int, "complete": _bool,
    "trunc_start": _bool, "trunc_end": _bool, "staged": _bool, "lat_duration_s": _float,
    "t_start_to_cross_s": _float, "t_cross_to_end_s": _float, "lat_disp_m": _float, "peak_vlat_mps": _float,
    "peak_alat_sg25_mps2": _float, "peak_jlat_sg25_mps3": _float, "quintic_T_s": _float, "quintic_A_m": _float,
    "quintic_ok": _bool, "gap_lead_m": _float, "gap_foll_m": _float, "v_cross_mps": _float,
    "lane_spacing_m": _float, "window_t_first_s": _float, "window_t_last_s": _float, "room_ahead_m": _float,
    "room_behind_m": _float,
}
TRACK_COLUMNS = ("event_id", "t_s", "vehicle_id", "is_ego", "s_m", "d_m", "v_mps", "length_m", "width_m", "lane")
LANE_COLUMNS = ("event_id", "lane", "s_m", "d_centre_m", "width_m")


def _rows(path: Path, cols: Any) -> Iterator[tuple[int, dict[str, str]]]:
    """(line number, row) of a CSV file (gzip by suffix) that must have the columns cols."""
    if not path.exists():
        raise HumanDataError(f"{path}: missing (see data/ngsim-us101-lc/README.md)")
    with (gzip.open(path, "rt", newline="") if path.suffix == ".gz" else open(path, newline="")) as f:
        rd = csv.DictReader(f)
        missing = [c for c in cols if c not in (rd.fieldnames or [])]
        if missing:
            raise HumanDataError(f"{path}: missing column(s) {', '.join(missing)}")
        yield from enumerate(rd, start=2)


def load_events(root: str | Path, only: set[str] | None = None) -> list[Event]:
    """Every event of the directory (or those in `only`), in events.csv order."""
    root = Path(root)
    if not root.is_dir():
        raise HumanDataError(f"{root}: not a directory")
    metas: dict[str, dict[str, Any]] = {}
    path = root / "events.csv"
    for i, row in _rows(path, EVENT_COLUMNS):
        if only is not None and row["event_id"] not in only:
            continue
        try:
            metas[row["event_id"]] = {k: conv(row[k]) for k, conv in EVENT_COLUMNS.items()}
        except ValueError as e:
            raise HumanDataError(f"{path}:{i}: {e}") from None
        if metas[row["event_id"]]["direction"] not in ("left", "right"):
            raise HumanDataError(f"{path}:{i}: direction must be left or right")
    raw: dict[str, dict[int, dict[str, list[float]]]] = {k: {} for k in metas}
    path = root / "tracks.csv.gz"
    for i, row in _rows(path, TRACK_COLUMNS):
        ev = raw.get(row["event_id"])
        if ev is None:
            continue
        try:
            vid = int(row["vehicle_id"])
            rec = ev.setdefault(vid, {k: [] for k in TRACK_COLUMNS[1:]})
            for k in TRACK_COLUMNS[1:]:
                rec[k].append(float(row[k]))
        except ValueError as e:
            raise HumanDataError(f"{path}:{i}: {e}") from None
    lanes_raw: dict[str, dict[int, list[tuple[float, float, float]]]] = {k: {} for k in metas}
    path = root / "lanes.csv.gz"
    for i, row in _rows(path, LANE_COLUMNS):
        ev2 = lanes_raw.get(row["event_id"])
        if ev2 is None:
            continue
        try:
            ev2.setdefault(int(row["lane"]), []).append(
                (float(row["s_m"]), float(row["d_centre_m"]), float(row["width_m"])))
        except ValueError as e:
            raise HumanDataError(f"{path}:{i}: {e}") from None
    out = []
    for eid, meta in metas.items():
        tracks: dict[int, Track] = {}
        for vid, rec in raw[eid].items():
            order = np.argsort(rec["t_s"])
            a = {k: np.asarray(v, dtype=float)[order] for k, v in rec.items()}
            tr = Track(vehicle_id=vid, is_ego=bool(a["is_ego"][0] > 0.5), t=a["t_s"], s=a["s_m"], d=a["d_m"],
                       v=a["v_mps"], lane=a["lane"].astype(int), length_m=float(a["length_m"][0]),
                       width_m=float(a["width_m"][0]))
            tr.smooth()
            tracks[vid] = tr
        if sum(1 for tr in tracks.values() if tr.is_ego) != 1:
            raise HumanDataError(f"{root / 'tracks.csv.gz'}: event {eid} has no single ego vehicle")
        ls: dict[int, np.ndarray] = {}
        lc: dict[int, np.ndarray] = {}
        lw: dict[int, np.ndarray] = {}
        for lane, pts in lanes_raw[eid].items():
            pts.sort()
            arr = np.asarray(pts)
            ls[lane], lc[lane], lw[lane] = arr[:, 0], arr[:, 1], arr[:, 2]
        ev_ = Event(event_id=eid, meta=meta, tracks=tracks, lanes=Lanes(ls, lc, lw))
        for lane in (ev_.from_lane, ev_.to_lane):
            if not ev_.lanes.has(lane):
                raise HumanDataError(f"{root / 'lanes.csv.gz'}: event {eid} has no geometry for lane {lane}")
        out.append(ev_)
    if only is not None and len(out) != len(only):
        missing = sorted(only - {e.event_id for e in out})
        raise HumanDataError(f"{root / 'events.csv'}: no event(s) {', '.join(missing)}")
    return out
