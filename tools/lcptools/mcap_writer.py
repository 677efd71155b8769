# SPDX-License-Identifier: Apache-2.0
"""A run as Foxglove sees it: the scene, every DBC message decoded, lcp's status, the raw
frames - written to an MCAP file or streamed live (lcp monitor), the same topics both ways.

Topics (log time = simulation time):
  /scene          foxglove.SceneUpdate in frame "road" (x = s along lane 0's centre line,
                  y = d to the left of it): lane lines, the host and every neighbour as
                  boxes with their ids, the planned path (LCP_PREVIEW), the 8 grid cells
                  around the host coloured by occupancy (LCP_STATUS.Grid8), a lane end.
  /tf             foxglove.FrameTransform road -> host (follow the host in the 3D panel).
  /can/<MESSAGE>  one per DBC message seen on the bus, its decoded signals (JSON; the
                  schema is generated from the DBC, so a new signal appears by itself).
  /lcp/status     LCP_STATUS and LCP_STATUS2 in one message, enum values with their names
                  (segment, behaviour, reason, and any other signal with a value table).
  /can/raw        every frame: id, direction (tx = the tool, rx = lcp-ecu), data bytes.

The scene comes from the world's truth when the tool has it (`SceneState` from a run's
rows) or from the bus alone (`BusScene`: host from HOST_MOTION/HOST_LANE, objects from the
object list), which is what a live monitor or a replayed trace has.
"""

from __future__ import annotations

import json
import math
import re
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import Any, Iterable

import foxglove
from foxglove.channels import FrameTransformChannel, SceneUpdateChannel
from foxglove.messages import (Color, CubePrimitive, FrameTransform, LinePrimitive, LinePrimitiveLineType, Point3,
                               Pose, Quaternion, SceneEntity, SceneEntityDeletion, SceneEntityDeletionType,
                               SceneUpdate, TextPrimitive, Timestamp, Vector3)

from lcptools import jsonio
from lcptools.dbc import database, decode_signals, tick_s
from lcptools.record import Frame, write_candump, write_csv

ROAD_FRAME = "road"
HOST_FRAME = "host"
#: The messages that /lcp/status merges.
STATUS_MESSAGES = ("LCP_STATUS", "LCP_STATUS2")
#: Signals of the E2E layer, not of the application: left out of /lcp/status.
E2E_SIGNALS = {"Crc", "Counter"}
#: Grid8 cell bits (DBC comment of LCP_STATUS.Grid8): (bit, lane offset, column -1/0/+1).
GRID_CELLS = ((0, +1, +1, "LF"), (1, 0, +1, "F"), (2, -1, +1, "RF"), (3, +1, 0, "L"), (4, -1, 0, "R"),
              (5, +1, -1, "LB"), (6, 0, -1, "B"), (7, -1, -1, "RB"))
#: Drawn extent of the front/back cells beyond the side cell [m] (a picture of the grid,
#: not the planner's own cell bounds).
GRID_CELL_LENGTH_M = 30.0


def snake(name: str) -> str:
    return re.sub(r"(?<=[a-z0-9])(?=[A-Z])|(?<=[A-Z])(?=[A-Z][a-z])", "_", name).lower()


def ns(t_s: float) -> int:
    return int(round(t_s * 1e9))


def _stamp(t_s: float) -> Timestamp:
    n = ns(t_s)
    return Timestamp(n // 1_000_000_000, n % 1_000_000_000)


def _color(r: float, g: float, b: float, a: float = 1.0) -> Color:
    return Color(r=r, g=g, b=b, a=a)


def _yaw(psi: float) -> Quaternion:
    return Quaternion(x=0.0, y=0.0, z=math.sin(psi / 2), w=math.cos(psi / 2))


# ---- JSON schemas from the DBC --------------------------------------------------------

def _signal_schema(sig: Any) -> dict[str, Any]:
    integer = sig.scale == 1 and float(sig.offset).is_integer() and not sig.is_float
    desc = []
    comment = sig.comment if isinstance(sig.comment, str) else None
    if comment:
        desc.append(comment)
    if sig.unit:
        desc.append(f"[{sig.unit}]")
    if sig.choices:
        desc.append("; ".join(f"{int(v)} = {n}" for v, n in sig.choices.items()))
    return {"type": "integer" if integer else "number", "description": " ".join(desc)}


@lru_cache(maxsize=None)
def message_schema(name: str) -> dict[str, Any]:
    """JSON schema of one DBC message's decoded signals (plus the tick time)."""
    msg = database().get_message_by_name(name)
    props: dict[str, Any] = {"t": {"type": "number", "description": "simulation time [s]"}}
    for s in msg.signals:
        props[s.name] = _signal_schema(s)
    return {"type": "object", "title": f"lcp.dbc.{name}",
            "description": msg.comment if isinstance(msg.comment, str) else name, "properties": props}


@lru_cache(maxsize=1)
def status_schema() -> dict[str, Any]:
    props: dict[str, Any] = {"t": {"type": "number", "description": "simulation time [s]"}}
    for mname in STATUS_MESSAGES:
        for s in database().get_message_by_name(mname).signals:
            if s.name in E2E_SIGNALS:
                continue
            props[snake(s.name)] = _signal_schema(s)
            if s.choices:
                props[snake(s.name) + "_name"] = {"type": "string", "description": f"{mname}.{s.name} by name"}
    return {"type": "object", "title": "lcp.Status", "properties": props}


RAW_SCHEMA: dict[str, Any] = {
    "type": "object", "title": "lcp.RawFrame",
    "properties": {"t": {"type": "number"}, "id": {"type": "integer", "description": "11-bit CAN id"},
                   "name": {"type": "string", "description": "DBC message name, empty if not in the DBC"},
                   "dir": {"type": "string", "description": "tx: sent by the tool, rx: sent by lcp-ecu"},
                   "dlc": {"type": "integer"}, "data": {"type": "array", "items": {"type": "integer"}},
                   "hex": {"type": "string"}}}


def _schema(d: dict[str, Any]) -> foxglove.Schema:
    return foxglove.Schema(name=d["title"], encoding="jsonschema", data=jsonio.dumps(d).encode())


@lru_cache(maxsize=None)
def _message_of(frame_id: int) -> Any:
    try:
        return database().get_message_by_frame_id(frame_id)
    except KeyError:
        return None


@lru_cache(maxsize=None)
def _choices(mname: str) -> dict[str, dict[int, str]]:
    msg = database().get_message_by_name(mname)
    return {s.name: {int(v): str(n) for v, n in s.choices.items()} for s in msg.signals if s.choices}


# ---- the scene ------------------------------------------------------------------------

@dataclass
class Vehicle:
    id: str
    s: float
    d: float
    length_m: float
    width_m: float
    psi: float = 0.0


@dataclass
class Geometry:
    """The road as drawn: pieces (s0, s1, lowest lane, highest lane), lane width, a lane end."""
    lane_width_m: float
    pieces: list[tuple[float, float, int, int]]
    end_m: float | None = None
    end_kind: str | None = None


@dataclass
class SceneState:
    t_s: float
    host: Vehicle
    others: list[Vehicle]
    preview: list[tuple[float, float]] = field(default_factory=list)  # (s, d) on the road
    grid8: int | None = None


def _lane_lines(g: Geometry, s_lo: float, s_hi: float) -> list[LinePrimitive]:
    w = g.lane_width_m
    out = []
    for s0, s1, lo, hi in g.pieces:
        a, b = max(s0, s_lo), min(s1, s_hi)
        if a >= b:
            continue
        for k in range(lo, hi + 2):
            edge = k in (lo, hi + 1)
            d = (k - 0.5) * w
            out.append(LinePrimitive(type=LinePrimitiveLineType.LineStrip, thickness=0.15 if edge else 0.1,
                                     points=[Point3(x=a, y=d, z=0.0), Point3(x=b, y=d, z=0.0)],
                                     color=_color(0.9, 0.9, 0.9) if edge else _color(0.7, 0.7, 0.7, 0.8),
                                     pose=Pose(position=Vector3(), orientation=_yaw(0.0))))
    if g.end_m is not None and s_lo <= g.end_m <= s_hi:
        lo = min(p[2] for p in g.pieces)
        hi = max(p[3] for p in g.pieces)
        out.append(LinePrimitive(type=LinePrimitiveLineType.LineStrip, thickness=0.4,
                                 points=[Point3(x=g.end_m, y=(lo - 0.5) * w, z=0.05),
                                         Point3(x=g.end_m, y=(hi + 0.5) * w, z=0.05)],
                                 color=_color(1.0, 0.1, 0.1), pose=Pose(position=Vector3(), orientation=_yaw(0.0))))
    return out


def _box(v: Vehicle, color: Color, height_m: float = 1.5) -> CubePrimitive:
    return CubePrimitive(pose=Pose(position=Vector3(x=v.s, y=v.d, z=height_m / 2), orientation=_yaw(v.psi)),
                         size=Vector3(x=v.length_m, y=v.width_m, z=height_m), color=color)


def _label(v: Vehicle, text: str) -> TextPrimitive:
    return TextPrimitive(pose=Pose(position=Vector3(x=v.s, y=v.d, z=2.2), orientation=_yaw(0.0)), billboard=True,
                         font_size=14.0, scale_invariant=True, color=_color(1, 1, 1), text=text)


def scene_update(st: SceneState, g: Geometry, view_m: float = 250.0) -> SceneUpdate:
    stamp = _stamp(st.t_s)
    h = st.host
    ents = [SceneEntity(timestamp=stamp, frame_id=ROAD_FRAME, id="lanes",
                        lines=_lane_lines(g, h.s - view_m, h.s + view_m)),
            SceneEntity(timestamp=stamp, frame_id=ROAD_FRAME, id="host",
                        cubes=[_box(h, _color(0.9, 0.2, 0.2))], texts=[_label(h, "host")])]
    for v in st.others:
        ents.append(SceneEntity(timestamp=stamp, frame_id=ROAD_FRAME, id=f"veh/{v.id}",
                                cubes=[_box(v, _color(0.25, 0.5, 0.95))], texts=[_label(v, f"#{v.id}")]))
    if len(st.preview) >= 2:
        ents.append(SceneEntity(timestamp=stamp, frame_id=ROAD_FRAME, id="path", lines=[LinePrimitive(
            type=LinePrimitiveLineType.LineStrip, thickness=0.3, color=_color(0.1, 0.9, 0.3),
            points=[Point3(x=s, y=d, z=0.1) for s, d in st.preview],
            pose=Pose(position=Vector3(), orientation=_yaw(0.0)))]))
    if st.grid8 is not None:
        w = g.lane_width_m
        lane_d = round(h.d / w) * w
        side_half = 0.5 * h.length_m + 2.0
        cubes = []
        for bit, dl, col, _name in GRID_CELLS:
            occ = bool((st.grid8 >> bit) & 1)
            if col == 0:
                c_s, length = h.s, 2 * side_half
            else:
                c_s, length = h.s + col * (side_half + GRID_CELL_LENGTH_M / 2), GRID_CELL_LENGTH_M
            cubes.append(CubePrimitive(
                pose=Pose(position=Vector3(x=c_s, y=lane_d + dl * w, z=0.02), orientation=_yaw(0.0)),
                size=Vector3(x=length, y=0.95 * w, z=0.04),
                color=_color(0.95, 0.2, 0.2, 0.35) if occ else _color(0.2, 0.9, 0.3, 0.12)))
        ents.append(SceneEntity(timestamp=stamp, frame_id=ROAD_FRAME, id="grid", cubes=cubes))
    return SceneUpdate(deletions=[SceneEntityDeletion(timestamp=stamp, type=SceneEntityDeletionType.All)],
                       entities=ents)


# ---- the publisher: channels bound to a context (an MCAP file, a WebSocket server) -----

class Publisher:
    """The topics of the module doc on one foxglove Context. `frame()` logs a frame on
    /can/raw and its decoded signals on /can/<MESSAGE> (and /lcp/status with the
    status messages); `scene()` logs /scene and /tf. Counts per topic in `counts`."""

    def __init__(self, context: foxglove.Context) -> None:
        self.ctx = context
        self.scene_ch = SceneUpdateChannel("/scene", context=context)
        self.tf_ch = FrameTransformChannel("/tf", context=context)
        self.raw_ch = foxglove.Channel("/can/raw", schema=_schema(RAW_SCHEMA), message_encoding="json",
                                       context=context)
        self.status_ch = foxglove.Channel("/lcp/status", schema=_schema(status_schema()), message_encoding="json",
                                          context=context)
        self.msg_ch: dict[str, foxglove.Channel] = {}
        self.counts: dict[str, int] = {}
        #: The latest decoded signals of each message (the terminal view reads them).
        self.last: dict[str, dict[str, Any]] = {}
        self._status: dict[str, Any] = {}
        self.preview: dict[int, dict[str, Any]] = {}

    def _log(self, ch: Any, topic: str, msg: Any, t_s: float) -> None:
        # Only where a sink takes it (a file always does; a live server once a client subscribed).
        if ch.has_sinks():
            ch.log(msg, log_time=ns(t_s))
            self.counts[topic] = self.counts.get(topic, 0) + 1

    def frame(self, fr: Frame) -> dict[str, Any] | None:
        msg = _message_of(fr.frame_id)
        if self.raw_ch.has_sinks():  # the frame's JSON is built only for a listener
            self._log(self.raw_ch, "/can/raw", {
                "t": fr.t_s, "id": fr.frame_id, "name": msg.name if msg is not None else "",
                "dir": "tx" if fr.tx else "rx", "dlc": len(fr.data), "data": list(fr.data), "hex": fr.data.hex()},
                fr.t_s)
        if msg is None:
            return None
        try:
            sig = decode_signals(msg, fr.data, truncated=True)
        except Exception:  # a frame that does not decode stays on /can/raw only
            return None
        topic = f"/can/{msg.name}"
        ch = self.msg_ch.get(msg.name)
        if ch is None:
            ch = self.msg_ch[msg.name] = foxglove.Channel(topic, schema=_schema(message_schema(msg.name)),
                                                          message_encoding="json", context=self.ctx)
        body = {"t": fr.t_s, **{k: (v if isinstance(v, (int, float)) else float(v)) for k, v in sig.items()}}
        self._log(ch, topic, body, fr.t_s)
        self.last[msg.name] = body
        if msg.name == "LCP_PREVIEW":
            self.preview[int(sig["Point"])] = sig
        if msg.name in STATUS_MESSAGES:
            names = _choices(msg.name)
            for k, v in sig.items():
                if k in E2E_SIGNALS:
                    continue
                self._status[snake(k)] = v
                if k in names:
                    self._status[snake(k) + "_name"] = names[k].get(int(v), str(int(v)))
            # One status message per tick, once both halves of it are in.
            if msg.name == STATUS_MESSAGES[-1]:
                self._log(self.status_ch, "/lcp/status", {"t": fr.t_s, **self._status}, fr.t_s)
        return body

    def preview_points(self, host_s: float, host_lane_d: float) -> list[tuple[float, float]]:
        """The planned path in the road frame: LCP_PREVIEW's S is along the lane from the
        host now, D from the host lane's centre."""
        return [(host_s + p["S"], host_lane_d + p["D"]) for _, p in sorted(self.preview.items())]

    def scene(self, st: SceneState, g: Geometry) -> None:
        self._log(self.scene_ch, "/scene", scene_update(st, g), st.t_s)
        self._log(self.tf_ch, "/tf", FrameTransform(
            timestamp=_stamp(st.t_s), parent_frame_id=ROAD_FRAME, child_frame_id=HOST_FRAME,
            translation=Vector3(x=st.host.s, y=st.host.d, z=0.0), rotation=_yaw(st.host.psi)), st.t_s)


# ---- a run's rows -> SceneState -------------------------------------------------------

def row_state(row: dict[str, Any], host_size: tuple[float, float], sizes: dict[str, tuple[float, float]],
              pub: Publisher, lane_width_m: float) -> SceneState:
    """The scene of one tick from a run's row (loop.Run or the SUMO bridge): neighbours
    are (id, s, d, v, a[, length, width]); sizes gives a length/width by id otherwise."""
    host = Vehicle("host", row["host_s"], row["host_d"], host_size[0], host_size[1], row.get("host_psi", 0.0))
    others = []
    for n in row["neighbours"]:
        nid = str(n[0])
        ln, wd = (n[5], n[6]) if len(n) >= 7 else sizes.get(nid, (4.5, 1.8))
        others.append(Vehicle(nid, n[1], n[2], ln, wd))
    lane_d = round(row["host_d"] / lane_width_m) * lane_width_m
    status = pub.last.get("LCP_STATUS")
    grid = None if status is None else int(row.get("grid8", status["Grid8"]))
    return SceneState(row["t"], host, others, pub.preview_points(row["host_s"], lane_d), grid)


def write_run(path: Path, frames: list[Frame], rows: list[dict[str, Any]], geom: Geometry,
              host_size: tuple[float, float], sizes: dict[str, tuple[float, float]] | None = None) -> dict[str, int]:
    """Write a run's MCAP: per tick, that tick's frames, then its scene. Returns the
    message count per topic."""
    dt = tick_s()
    by_tick: dict[int, list[Frame]] = {}
    for fr in frames:
        by_tick.setdefault(int(round(fr.t_s / dt)), []).append(fr)
    ctx = foxglove.Context()
    path.parent.mkdir(parents=True, exist_ok=True)
    with foxglove.open_mcap(path, allow_overwrite=True, context=ctx):
        pub = Publisher(ctx)
        for row in rows:
            for fr in by_tick.pop(int(row["tick"]), []):
                pub.frame(fr)
            pub.scene(row_state(row, host_size, sizes or {}, pub, geom.lane_width_m), geom)
        for k in sorted(by_tick):  # frames after the last row (none in a finished run)
            for fr in by_tick[k]:
                pub.frame(fr)
    return dict(pub.counts)


# ---- the scene from the bus alone -----------------------------------------------------

class BusScene:
    """The scene as the bus tells it (a monitor, a replayed trace): the host at the
    distance its HOST_MOTION speed integrates to and at LaneIndex * LaneWidth + LatOffset,
    the objects of the last object list around it. `frame()` returns a SceneState at
    every SIM_SYNC (one per tick)."""

    def __init__(self, pub: Publisher, host_size: tuple[float, float] = (4.7, 1.85)) -> None:
        self.pub = pub
        self.host_size = host_size
        self.s = 0.0
        self.last_t: float | None = None
        self.objs_a: dict[int, dict[str, Any]] = {}
        self.objs_b: dict[int, dict[str, Any]] = {}
        self.count = 0
        self.geom = Geometry(3.5, [(-1e6, 1e6, 0, 2)])

    def frame(self, fr: Frame) -> SceneState | None:
        sig = self.pub.frame(fr)
        msg = _message_of(fr.frame_id)
        if sig is None or msg is None:
            return None
        name = msg.name
        if name.startswith("OBJ_A_"):
            self.objs_a[int(name[6:])] = sig
        elif name.startswith("OBJ_B_"):
            self.objs_b[int(name[6:])] = sig
        elif name == "OBJ_HEADER":
            self.count = int(sig["Count"])
        elif name == "HOST_LANE":
            lanes = max(1, int(sig["LaneCount"]))
            self.geom = Geometry(float(sig["LaneWidth"]) or 3.5, [(-1e6, 1e6, 0, lanes - 1)])
        elif name == "SIM_SYNC":
            return self._state(fr.t_s)
        return None

    def _state(self, t_s: float) -> SceneState:
        mot = self.pub.last.get("HOST_MOTION", {})
        lane = self.pub.last.get("HOST_LANE", {})
        if self.last_t is not None:
            self.s += float(mot.get("Speed", 0.0)) * max(0.0, t_s - self.last_t)
        self.last_t = t_s
        w = self.geom.lane_width_m
        lane_d = int(lane.get("LaneIndex", 0)) * w
        d = lane_d + float(lane.get("LatOffset", 0.0))
        host = Vehicle("host", self.s, d, *self.host_size, psi=float(lane.get("HeadingErr", 0.0)))
        others = []
        for slot in range(self.count):
            a = self.objs_a.get(slot)
            if a is None:
                continue
            b = self.objs_b.get(slot, {})
            others.append(Vehicle(str(int(a["Id"])), self.s + float(a["RelS"]), d + float(a["RelD"]),
                                  float(b.get("Length", 4.5)) or 4.5, float(b.get("Width", 1.8)) or 1.8,
                                  float(b.get("Heading", 0.0))))
        st = self.pub.last.get("LCP_STATUS")
        return SceneState(t_s, host, others, self.pub.preview_points(self.s, lane_d),
                          int(st["Grid8"]) if st is not None else None)


def trace_frames(inputs: list[Any], outputs: list[Any]) -> list[Frame]:
    """Inputs and outputs of a replayed trace (can.Message lists) in one sequence, timed
    by tick: input frames up to and including SIM_SYNC k belong to tick k, and lcp-ecu's
    answer to tick k starts with its LCP_COMMAND."""
    dt = tick_s()
    sync = database().get_message_by_name("SIM_SYNC").frame_id
    cmd = database().get_message_by_name("LCP_COMMAND").frame_id
    ins: dict[int, list[Frame]] = {}
    k = 0
    for m in inputs:
        ins.setdefault(k, []).append(Frame(k * dt, True, m.arbitration_id, bytes(m.data)))
        if m.arbitration_id == sync:
            k += 1
    outs: dict[int, list[Frame]] = {}
    k = -1
    for m in outputs:
        if m.arbitration_id == cmd:
            k += 1
        kk = max(k, 0)
        outs.setdefault(kk, []).append(Frame(kk * dt, False, m.arbitration_id, bytes(m.data)))
    out: list[Frame] = []
    for k in sorted(set(ins) | set(outs)):
        out += ins.get(k, []) + outs.get(k, [])
    return out


def write_frames(path: Path, frames: Iterable[Frame]) -> dict[str, int]:
    """Write an MCAP from frames alone (a replayed trace): the scene from the bus."""
    ctx = foxglove.Context()
    path.parent.mkdir(parents=True, exist_ok=True)
    with foxglove.open_mcap(path, allow_overwrite=True, context=ctx):
        pub = Publisher(ctx)
        bs = BusScene(pub)
        for fr in frames:
            st = bs.frame(fr)
            if st is not None:
                pub.scene(st, bs.geom)
    return dict(pub.counts)


def write_artifacts(out_dir: Path, stem: str, frames: list[Frame], rows: list[dict[str, Any]], geom: Geometry,
                    host_size: tuple[float, float], sizes: dict[str, tuple[float, float]] | None = None
                    ) -> dict[str, str]:
    """A run's MCAP, candump log and per-tick CSV in out_dir: {kind: path}."""
    out_dir.mkdir(parents=True, exist_ok=True)
    files = {"csv": str(write_csv(rows, out_dir / f"{stem}.csv"))}
    if frames:
        files["candump"] = str(write_candump(frames, out_dir / f"{stem}.candump.log"))
    if rows:
        write_run(out_dir / f"{stem}.mcap", frames, rows, geom, host_size, sizes)
        files["mcap"] = str(out_dir / f"{stem}.mcap")
    return files


def scenario_geometry(sc: Any, rows: list[dict[str, Any]]) -> Geometry:
    """The road of a scenario file (lcptools.scenario): straight lanes 0..lanes-1."""
    s_max = max([r["host_s"] for r in rows] + [n[1] for r in rows for n in r["neighbours"]], default=0.0)
    return Geometry(sc.road.lane_width_m, [(-100.0, s_max + 300.0, 0, sc.road.lanes - 1)],
                    sc.road.end_m, sc.road.end_kind if sc.road.end_m is not None else None)


def sumo_geometry(world: Any) -> Geometry:
    """The road of a SUMO world (lcptools.sumo.road): its pieces with their lanes."""
    road = world.road
    return Geometry(road.lane_width_m, [(p.s0_m, p.s1_m, p.lo, p.hi) for p in road.pieces], road.end_m,
                    road.end_kind)


def run_artifacts(run: Any, out_dir: Path) -> dict[str, str]:
    """write_artifacts for a loop.Run (lcp run)."""
    sc = run.scenario
    sizes = {str(n.id): (n.length_m, n.width_m) for n in sc.neighbours}
    return write_artifacts(out_dir, sc.name, run.frames, run.rows, scenario_geometry(sc, run.rows),
                           (sc.host.length_m, sc.host.width_m), sizes)
