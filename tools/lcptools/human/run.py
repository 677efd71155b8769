# SPDX-License-Identifier: Apache-2.0
"""`lcp human` for a list of events: both replay passes, the figures, the summary."""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

import numpy as np

from lcptools import jsonio

from lcptools.human import analyse, replay
from lcptools.human.convert import lateral_from_origin
from lcptools.human.events import Event
from lcptools.human.label import human_side
from lcptools.human.replay import MOTION_LEAD_S


@dataclass
class EventResult:
    figures: analyse.EventFigures
    human_path: tuple[np.ndarray, np.ndarray]
    lcp_path: tuple[np.ndarray, np.ndarray] | None
    pattern_at_request: list[float] | None
    scene: replay.Pass


def run_event(ev: Event, ecu: str | Path, config: Path) -> EventResult:
    hs = human_side(ev)
    scene = replay.run_pass(ev, hs.t_req, with_objects=True, ecu=ecu, config=config)
    motion = None
    if hs.t_lat_start is not None:
        t_req = max(hs.t_first, hs.t_lat_start - MOTION_LEAD_S)
        motion = replay.run_pass(ev, t_req, with_objects=False, ecu=ecu, config=config,
                                 t_stop=t_req + 3.0)
    figs = analyse.figures(ev, hs, scene, motion)
    ts = np.arange(hs.t_first, hs.t_last + 1e-9, 0.1)
    human_path = (ts, np.array([lateral_from_origin(ev, t)[0] for t in ts]))
    lcp_path = None
    if motion is not None and hs.t_lat_start is not None:
        fm, fp = motion.first_motion(), motion.first_motion_preview()
        if fm is not None and fp is not None:
            tau, dd = analyse.preview_path(fp["preview"], ev.sign)
            lat0 = lateral_from_origin(ev, hs.t_lat_start)[0]
            lcp_path = (hs.t_lat_start + tau, lat0 + dd)
    # The pattern lcp reported at the decision moment (fit.py's features): the first slow
    # frame at or after the request plus the confirmation second.
    pat = None
    for r in scene.rows:
        if r["t"] >= hs.t_req - 1e-9 and r["pattern"] is not None:
            pat = r["pattern"]
            break
    return EventResult(figures=figs, human_path=human_path, lcp_path=lcp_path, pattern_at_request=pat, scene=scene)


def run_events(events: list[Event], ecu: str | Path, config: str | Path | None, work: Path,
               progress: Callable[[int], None] | None = None) -> list[EventResult]:
    work.mkdir(parents=True, exist_ok=True)
    cfg = replay.observe_config(config, work)
    out = []
    from lcptools.mcap_writer import write_frames
    from lcptools.record import write_candump

    for ev in events:
        out.append(run_event(ev, ecu, cfg))
        # The scene pass as the bus carried it (MCAP for Foxglove, candump log).
        write_frames(work / f"{ev.event_id}.mcap", out[-1].scene.frames)
        write_candump(out[-1].scene.frames, work / f"{ev.event_id}.candump.log")
        if progress is not None:
            progress(1)
    return out


def summary(results: list[EventResult], data_dir: str, config: str | None, pattern_future: int | None
            ) -> dict[str, Any]:
    figs = [r.figures for r in results]
    return {"data": data_dir, "config": config or "(lcp defaults)", "pattern_future": pattern_future,
            "rules": {"lateral_speed_threshold_mps": 0.1, "request_after_window_start_s": 1.0, "direct_change_s": 1.0,
                      "accel_threshold_mps2": 0.3},
            "totals": analyse.totals(figs), "events": [f.as_dict() for f in figs]}


def write_json(path: Path, data: dict[str, Any]) -> None:
    path.write_text(jsonio.dumps(data, indent=1, sort_keys=False) + "\n")
