# SPDX-License-Identifier: Apache-2.0
"""The human side of an event: lateral motion, the request moment and the behaviour label.

Rules (documented in the README, "lcp human"):

- **Lateral motion**: lateral speed towards the target lane (smoothed d, SG cubic 1.5 s,
  relative to the origin lane's centre line) above LAT_SPEED_MPS; start / end = the last
  sample at or below it before the crossing (t = 0) / the first after it. Not found inside
  the window: the start (end) is not observed.
- **Request moment** t_req: the window's first sample + REQUEST_AFTER_S (lcp needs that much
  track history to predict its neighbours), or the first sample when the lateral motion
  starts before that. An event whose lateral motion starts before t_req + DIRECT_S has its
  decision before or at the start of the window: if its motion starts before t_req it is
  `decided_before_window` and gets no behaviour label (the 5 s pattern before a decision
  is not in the data); otherwise it is a direct change.
- **Behaviour before the lateral motion** (between t_req and the lateral start, duration
  tau): lane_change ("direct change") when tau <= DIRECT_S; else the least-squares slope of
  the recorded speed over it: accelerate when >= ACCEL_MPS2, decelerate when <= -ACCEL_MPS2,
  wait otherwise.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lcptools.human.convert import lateral_from_origin, window
from lcptools.human.events import Event

LAT_SPEED_MPS = 0.1
REQUEST_AFTER_S = 1.0
DIRECT_S = 1.0
ACCEL_MPS2 = 0.3

BEHAVIOURS = ("lane_change", "wait", "accelerate", "decelerate")


@dataclass
class HumanSide:
    t_first: float
    t_last: float
    t_req: float
    t_lat_start: float | None  # None: not observed (under way at the window start)
    t_lat_end: float | None
    decided_before_window: bool
    label: str | None  # one of BEHAVIOURS, None when decided before the window
    accel_before_mps2: float | None
    lat_disp_m: float | None  # lateral displacement start -> end (towards the target)


def lateral_motion(ev: Event, dt: float = 0.02) -> tuple[float | None, float | None]:
    """(start, end) of the lateral motion by the rule above, None when not observed."""
    t0, t1 = window(ev)
    ts = np.arange(t0, t1 + 1e-9, dt)
    vlat = np.array([lateral_from_origin(ev, t)[1] for t in ts])
    slow = vlat <= LAT_SPEED_MPS
    i0 = int(np.searchsorted(ts, 0.0))
    before = np.nonzero(slow[:i0])[0]
    after = np.nonzero(slow[i0:])[0]
    start = float(ts[before[-1]]) if len(before) else None
    end = float(ts[i0 + after[0]]) if len(after) else None
    return start, end


def human_side(ev: Event) -> HumanSide:
    t0, t1 = window(ev)
    start, end = lateral_motion(ev)
    t_req = t0 + REQUEST_AFTER_S
    before = start is None or start < t_req
    if before:
        t_req = t0
    label = None
    acc = None
    if start is not None and not before:
        tau = start - t_req
        e = ev.ego
        m = (e.t >= t_req - 1e-6) & (e.t <= start + 1e-6)
        if m.sum() >= 2:
            acc = float(np.polyfit(e.t[m], e.v[m], 1)[0])
        if tau <= DIRECT_S:
            label = "lane_change"
        elif acc is not None and acc >= ACCEL_MPS2:
            label = "accelerate"
        elif acc is not None and acc <= -ACCEL_MPS2:
            label = "decelerate"
        else:
            label = "wait"
    disp = None
    if start is not None and end is not None:
        disp = lateral_from_origin(ev, end)[0] - lateral_from_origin(ev, start)[0]
    return HumanSide(t_first=t0, t_last=t1, t_req=t_req, t_lat_start=start, t_lat_end=end,
                     decided_before_window=before, label=label, accel_before_mps2=acc, lat_disp_m=disp)
