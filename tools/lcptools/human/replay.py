# SPDX-License-Identifier: Apache-2.0
"""Replay one human event through lcp-ecu in observe mode.

lcp-ecu runs on the stream transport in lockstep (one SIM_SYNC per 20 ms tick), with the
same DBC frames every tool sends (lcptools.frames); the recorded host moves as recorded,
lcp's commands are read and not applied. Two passes per event:

- **scene**: every recorded neighbour, the request raised at the human side's t_req
  (label.py): what lcp decides in the human's traffic (behaviour, when it would start,
  the gap it takes);
- **motion**: no neighbours, the request raised MOTION_LEAD_S before the human's lateral
  start (or at the window's first sample): lcp's lateral plan from the human's start
  state on the human's road and speed, free of gap acceptance (T, the planned path from
  the preview, read at the first slow frame of its lateral motion).

lcp-ecu gets `preview_dt_s = 1` on top of the user's config, so its 8 preview points span
the whole lateral plan (8 s).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import can

from lcptools.dbc import choice_names
from lcptools.frames import FrameSource
from lcptools.human.convert import tick_inputs, ticks, request
from lcptools.human.events import Event
from lcptools.loop import LoopError, PATTERN_GROUPS, PATTERN_PER_FRAME, PATTERN_ROWS, wait_outputs
from lcptools.record import RecordingBus
from lcptools.streambus import StreamBus

SEG = {v: k for k, v in choice_names("LCP_STATUS", "Segment").items()}
MOTION_LEAD_S = 1.0
PREVIEW_DT_S = 1.0


@dataclass
class Pass:
    rows: list[dict[str, Any]] = field(default_factory=list)
    frames: list[Any] = field(default_factory=list)  # record.Frame: every frame of the pass

    def first_motion(self) -> dict[str, Any] | None:
        return next((r for r in self.rows if r["segment"] == SEG["motion"]), None)

    def first_motion_preview(self) -> dict[str, Any] | None:
        return next((r for r in self.rows if r["segment"] == SEG["motion"] and r["preview"]), None)


def observe_config(user_config: str | Path | None, out_dir: Path) -> Path:
    """The user's config (if any) plus the preview spacing `lcp human` reads."""
    text = Path(user_config).read_text() if user_config is not None else ""
    path = out_dir / "observe.cfg"
    path.write_text(text + f"\n# lcp human: 8 preview points over 8 s\npreview_dt_s = {PREVIEW_DT_S}\n")
    return path


def run_pass(ev: Event, t_request: float, *, with_objects: bool, ecu: str | Path, config: Path,
             t_stop: float | None = None, timeout_s: float = 10.0) -> Pass:
    """Frames of the event from its first sample (to t_stop), the request from t_request on."""
    out = Pass()
    src = FrameSource()
    bus = RecordingBus(StreamBus(ecu=ecu, config=config))
    out.frames = bus.frames
    try:
        for k, t in enumerate(ticks(ev)):
            t = float(t)
            if t_stop is not None and t > t_stop:
                break
            ti = tick_inputs(ev, t, with_objects=with_objects)
            req = request(ev, active=t >= t_request - 1e-9)
            frames = src.tick_frames(k, ti.host, req, ti.objects)

            def send(frames: list[tuple[int, bytes]] = frames, k: int = k) -> None:
                for fid, data in frames:
                    bus.send(can.Message(arbitration_id=fid, data=data, is_extended_id=False, timestamp=k * 0.02))

            send()
            got = wait_outputs(bus, k, timeout_s, resend=send)
            st, st2 = got["LCP_STATUS"], got["LCP_STATUS2"]
            pattern = None
            if got["pattern"]:
                pattern = [got["pattern"][g][f"Row{i}"] for g in range(PATTERN_GROUPS)
                           for i in range(PATTERN_PER_FRAME)][:PATTERN_ROWS]
            preview = None
            if got["preview"]:
                preview = [(float(p["T"]), float(p["S"]), float(p["D"]), float(p["V"]))
                           for _, p in sorted(got["preview"].items())]
            out.rows.append({
                "t": t, "tick": k, "segment": int(st["Segment"]), "behaviour": int(st["Behaviour"]),
                "reason": int(st["Reason"]), "side": int(st["Side"]), "category": int(st["Category"]),
                "t_lateral": float(st2["TLateral"]), "cmd_accel": float(got["LCP_COMMAND"]["TargetAccel"]),
                "pattern": pattern, "preview": preview, "lat_m": ti.lat_m, "host_lane": ti.host_lane,
                "scores": [float(got["LCP_SCORES"][n]) for n in ("ScoreLC", "ScoreWait", "ScoreAcc", "ScoreDec")]
                if "LCP_SCORES" in got else None,
                "objects": [(o.rel_s, o.rel_d, o.rel_vs, o.length) for o in ti.objects] if with_objects else [],
                "host_v": ti.host.speed,
            })
    except LoopError as e:
        raise LoopError(f"{ev.event_id}: {e} (lcp-ecu: {bus.stderr_text.strip()[:300]})") from None
    finally:
        bus.shutdown()
    return out

