# SPDX-License-Identifier: Apache-2.0
"""One co-simulation episode: lcp-ecu (or SUMO's own driver) as the host in SUMO traffic.

Per tick (20 ms = one SUMO step):
  1. read the vehicles around the host (a libsumo context subscription, 250 m);
  2. lcp driver: encode the host state, the request with the lane end and the object
     list with the DBC (lcptools.frames, the same encoder as every other tool), send
     them with SIM_SYNC, wait for lcp-ecu's answer of that tick, move the host by
     TargetAccel/TargetSteer through the host model (lcptools.world.step_host) and
     place it in SUMO: setSpeed + changeSublane closed on SUMO's own position, so the
     host is a sublane vehicle that the vehicles of both lanes see while it straddles;
     SUMO driver: SUMO drives the host and gets a changeLane request at the same time;
  3. one SUMO step; the host's oriented box is checked against every vehicle's box
     (SUMO's collision list misses a straddling overlap, so ours is the judge; SUMO's
     list is kept too).
The model's state is the host's truth (what lcp is told, what is judged); the gap
between it and SUMO's placement of the host is reported as the placement error.
"""

from __future__ import annotations

import math
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

import can

from lcptools import faultinject, loop
from lcptools.inproc import InprocBus
from lcptools.dbc import object_slots, tick_s
from lcptools.frames import FrameSource, Host, Obj, Request
from lcptools.secoc import Signer
from lcptools.sumo import net
from lcptools.sumo.courtesy import Courtesy
from lcptools.sumo.geometry import Box, overlap
from lcptools.sumo.worldfile import SumoWorld
from lcptools.world import HostState, step_host

#: Vehicles farther than this from the host are not read from SUMO [m].
CONTEXT_RANGE_M = 250.0
#: Sensor range of the object list (front and back) [m] and its lateral reach.
SENSOR_RANGE_S_M = 200.0
SENSOR_RANGE_D_M = 12.0
#: Segment codes of LCP_STATUS (the planner's X-macro list, also in the DBC).
SEG_COMPLETE = 3
#: SUMO's VAR_SIGNALS blinker bits.
BLINK_RIGHT, BLINK_LEFT = 1, 2
#: SUMO lane-change mode for the reference driver on a discretionary change: no change
#: of its own; a TraCI request is carried out respecting the others' gaps (bits 8-9 = 2).
LCM_REQUEST_ONLY = 512


#: observer(tick, libsumo module, host truth, frames sent this tick, SUMO id -> bus id)
Observer = Callable[[int, Any, "HostState", list[tuple[int, bytes]], dict[str, int]], None]


class EpisodeError(RuntimeError):
    pass


@dataclass(slots=True)
class Veh:
    """One vehicle in the road frame (centre of its box)."""
    id: str
    s: float
    d: float
    v: float
    vs: float  # ds/dt
    vd: float  # dd/dt
    a: float
    psi: float  # heading relative to the road [rad]
    length: float
    width: float
    signals: int
    x: float
    y: float
    yaw: float  # heading in the plane [rad from +x]

    def box(self) -> Box:
        return Box(self.x, self.y, self.yaw, self.length, self.width)


@dataclass
class Episode:
    world: SumoWorld
    seed: int
    driver: str
    rows: list[dict[str, Any]] = field(default_factory=list)
    collisions: list[dict[str, Any]] = field(default_factory=list)
    sumo_collisions: list[dict[str, Any]] = field(default_factory=list)
    placement_err_m: list[float] = field(default_factory=list)
    end: str = "duration"
    wall_s: float = 0.0
    #: CPU time of this process's thread in the same loop (what other processes on a
    #: shared host take from the wall time is not in it).
    cpu_s: float = 0.0
    stats: dict[str, int] = field(default_factory=dict)
    transport: str = ""
    #: Wall time spent in SUMO's steps and on lcp-ecu's answers (the rest is the bridge).
    sumo_s: float = 0.0
    ecu_s: float = 0.0


def _sumo() -> Any:
    try:
        import libsumo  # type: ignore[import-untyped]
    except ImportError:
        raise net.SumoSetupError("libsumo is not installed in this venv (tools/requirements.txt pins it; "
                                 "run tools/lcp once to set the venv up)") from None
    return libsumo


def start(world: SumoWorld, seed: int, driver: str, work: Path, cache: Path, v_set_mps: float) -> Any:
    """Start SUMO in this process (libsumo holds one simulation per process)."""
    ls = _sumo()
    netfile = net.build_net(world.road, cache)
    rou = work / "episode.rou.xml"
    rou.write_text(net.route_xml(world, seed, driver, v_set_mps))
    ls.start([str(net.sumo_home() / "bin" / "sumo"), "-n", str(netfile), "-r", str(rou),
              "--step-length", f"{tick_s():g}", "--lateral-resolution", f"{net.LATERAL_RESOLUTION_M:g}",
              "--seed", str(seed), "--collision.action", "warn", "--collision.check-junctions", "true",
              "--no-step-log", "true", "--no-warnings", "true", "--error-log", str(work / "sumo.log"),
              "--time-to-teleport", "-1", "--eager-insert", "true", "--default.action-step-length", f"{tick_s():g}"])
    return ls


def _subscribe(ls: Any) -> list[int]:
    tc = ls.constants
    vs = [tc.VAR_POSITION, tc.VAR_ANGLE, tc.VAR_SPEED, tc.VAR_ACCELERATION, tc.VAR_SPEED_LAT, tc.VAR_SIGNALS,
          tc.VAR_LENGTH, tc.VAR_WIDTH]
    ls.vehicle.subscribeContext("host", tc.CMD_GET_VEHICLE_VARIABLE, CONTEXT_RANGE_M, vs)
    return vs


def read_vehicles(ls: Any, world: SumoWorld, vs: list[int]) -> dict[str, Veh]:
    """The vehicles in the host's context, in the road frame (centre of the box); the
    host is among them while it is in SUMO (an empty dict once it left)."""
    road = world.road
    tc = ls.constants
    pos, ang, spd, acc, sig, lng, wid = (tc.VAR_POSITION, tc.VAR_ANGLE, tc.VAR_SPEED, tc.VAR_ACCELERATION,
                                         tc.VAR_SIGNALS, tc.VAR_LENGTH, tc.VAR_WIDTH)
    sd, k = road.sd, road.curvature_1pm  # road.heading(s) is s * k
    cos, sin, radians, remainder, tau = math.cos, math.sin, math.radians, math.remainder, math.tau
    out: dict[str, Veh] = {}
    for vid, r in ls.vehicle.getContextSubscriptionResults("host").items():
        fx, fy = r[pos]
        yaw = radians(90.0 - r[ang])
        length, width = r[lng], r[wid]
        cy, sy = cos(yaw), sin(yaw)
        x, y = fx - 0.5 * length * cy, fy - 0.5 * length * sy
        s, d = sd(x, y)
        psi = remainder(yaw - s * k, tau)
        v = r[spd]
        cp, sp = cos(psi), sin(psi)
        out[vid] = Veh(vid, s, d, v, v * cp / (1.0 - k * d), v * sp, r[acc], psi, length, width,
                       int(r[sig]), x, y, yaw)
    return out


#: The exit is judged this far before its nose, ahead of the junction's curved internal
#: lanes (SUMO's driver turns off there; that is not lateral motion on the road).
EXIT_JUDGED_BEFORE_M = 10.0

#: How often vehicles outside the traffic window are removed [ticks].
CULL_EVERY = 10


def cull(ls: Any, world: SumoWorld, host_s: float) -> int:
    """Remove the vehicles outside [host_s - WINDOW_BACK_M, host_s + WINDOW_FRONT_M]."""
    n = 0
    for vid in ls.vehicle.getIDList():
        if vid == "host":
            continue
        x, y = ls.vehicle.getPosition(vid)
        s, _ = world.road.sd(x, y)
        if not -net.WINDOW_BACK_M <= s - host_s <= net.WINDOW_FRONT_M:
            ls.vehicle.remove(vid)
            n += 1
    return n


class IdMap:
    """Bus object ids (1..255) for SUMO's vehicle ids: unique among the vehicles in the
    object list, the lowest free id first; an id is free again after its vehicle has
    been out of the list for RELEASE_AFTER object cycles, so lcp's tracks never see one
    id jump from one vehicle to another within that time."""

    RELEASE_AFTER = 10  # object cycles (1 s at 100 ms)

    def __init__(self) -> None:
        self.ids: dict[str, int] = {}
        self._last_seen: dict[str, int] = {}
        self._cycle = 0

    def assign(self, vids: list[str]) -> dict[str, int]:
        self._cycle += 1
        for vid in vids:
            self._last_seen[vid] = self._cycle
        for vid in [v for v, c in self._last_seen.items() if self._cycle - c > self.RELEASE_AFTER]:
            del self._last_seen[vid]
            self.ids.pop(vid, None)
        used = set(self.ids.values())
        free = (i for i in range(1, 256) if i not in used)
        for vid in vids:
            if vid not in self.ids:
                self.ids[vid] = next(free)  # <= 32 listed + a few recent: never runs out
        return self.ids


def objects(host: HostState, vehs: dict[str, Veh], idmap: IdMap, slots: int) -> list[Obj]:
    """The object list as the host's sensors report it: within range, the nearest
    `slots` (the bus's object slots), nearest first, with ids from idmap."""
    near = []
    for v in vehs.values():
        if v.id == "host":
            continue
        rel_s, rel_d = v.s - host.s, v.d - host.d
        if abs(rel_s) > SENSOR_RANGE_S_M or abs(rel_d) > SENSOR_RANGE_D_M:
            continue
        near.append((abs(rel_s), v.id, v, rel_s, rel_d))
    near.sort(key=lambda e: (e[0], e[1]))
    near = near[:slots]
    ids = idmap.assign([e[1] for e in near])
    host_vs, host_vd = host.v * math.cos(host.psi), host.v * math.sin(host.psi)
    out = []
    for _, vid, v, rel_s, rel_d in near:
        beh = 1 if v.signals & BLINK_LEFT else (2 if v.signals & BLINK_RIGHT else 0)
        # Obj's fields in order: id, rel_s, rel_d, rel_vs, rel_vd, accel, length, width, heading, behaviour
        out.append(Obj(ids[vid], rel_s, rel_d, v.vs - host_vs, v.vd - host_vd, v.a, v.length, v.width, v.psi, beh))
    return out


def host_frame(world: SumoWorld, h: HostState) -> Host:
    road = world.road
    w = road.lane_width_m
    g = road.lane_of(h.d)
    p = road.piece_at(h.s)
    g = min(max(g, p.lo), p.hi)
    return Host(speed=h.v, accel=h.a, yaw_rate=h.kappa * h.v, steer=h.steer, lat_offset=h.d - g * w,
                heading=h.psi, curvature=road.lane_curvature(g * w), lane_width=w, lane_index=g - p.lo,
                lane_count=p.lanes)


def request_frame(world: SumoWorld, h: HostState, direction: int) -> Request:
    road = world.road
    has_end = lane_ends = 0
    dist = 0.0
    if road.end_m is not None and h.s < road.end_m:
        lane = road.lane_of(h.d)
        if road.end_kind == "lane_end" and lane == road.end_lane:
            has_end, lane_ends, dist = 1, 1, min(road.end_m - h.s, 5000.0)
        elif road.end_kind == "exit" and lane != 0:
            has_end, dist = 1, min(road.end_m - h.s, 5000.0)
    return Request(direction=direction, has_end=has_end, dist_to_end=dist, traffic_side=0, mandatory=has_end,
                   lane_ends=lane_ends)


#: lcp-ecu's messages a tick's row reads.
_READ = frozenset({"LCP_COMMAND", "LCP_STATUS", "LCP_STATUS2"})

#: The request of a tick without LC_REQUEST (FrameSource.tick_frames reads it only on its cycle).
_NO_REQUEST = Request()


def _collider(host: Box, host_vd: float, other: Veh, host_v: float) -> str:
    """Who ran into whom: the contact normal is the axis of least penetration in the
    host's frame; along it, the body whose own motion closes the contact is the collider."""
    c, s_ = math.cos(host.yaw), math.sin(host.yaw)
    dx, dy = other.x - host.x, other.y - host.y
    lon, lat = dx * c + dy * s_, -dx * s_ + dy * c
    pen_lon = 0.5 * (host.length + other.length) - abs(lon)
    pen_lat = 0.5 * (host.width + other.width) - abs(lat)
    if pen_lon < pen_lat:  # front/back contact
        return "host" if lon > 0 else "other"
    toward_host = -math.copysign(1.0, lat) * other.vd  # other's lateral speed towards the host
    toward_other = math.copysign(1.0, lat) * host_vd
    return "host" if toward_other >= toward_host else "other"


@dataclass
class _Driver:
    direction: int
    released: bool = False

    def want(self, world: SumoWorld, t: float, segment: int) -> int:
        if segment == SEG_COMPLETE:
            self.released = True
        if self.released or t < world.request_at_s:
            return 0
        return self.direction


def run_episode(world: SumoWorld, seed: int, *, driver: str = "lcp", bus_factory: Callable[[Path | None], Any]
                | None = None, cache: Path, transport: str = "stream", progress: Callable[[int, int], None] | None = None,
                timeout_s: float = 30.0, keep_rows: bool = True, observer: Observer | None = None,
                secoc_key: str | None = None) -> Episode:
    """Run one episode. bus_factory(config_file) opens the bus to lcp-ecu (driver lcp).
    With secoc_key (a key file) the input frames are authenticated (docs/secoc.md).
    observer(tick, libsumo, host truth, frames sent) is called every tick before the
    SUMO step (tests use it to compare what lcp was told with SUMO's own view)."""
    dt = tick_s()
    ep = Episode(world=world, seed=seed, driver=driver, transport=transport if driver == "lcp" else "")
    v_set = world.planner.get("v_set_mps", 30.0)
    road = world.road
    n_ticks = int(round(world.duration_s / dt))
    with tempfile.TemporaryDirectory(prefix="lcp-sumo-") as tmp:
        work = Path(tmp)
        ls = start(world, seed, driver, work, cache, v_set)
        bus = None
        try:
            ls.simulationStep()  # inserts the vehicles that depart at 0, the host among them
            if "host" not in ls.vehicle.getIDList():
                raise EpisodeError(f"{world.name}: SUMO did not insert the host at s={world.host.start_m:g} "
                                   f"lane {world.host.lane} (blocked?)")
            if world.slow_vehicle is not None and "slow" in ls.vehicle.getIDList():
                ls.vehicle.setLaneChangeMode("slow", 0)  # the slow car keeps the host's lane
            vs = _subscribe(ls)
            ls.simulationStep()
            vehs = read_vehicles(ls, world, vs)
            hv = vehs["host"]
            host = HostState(s=hv.s, d=hv.d, psi=hv.psi, v=hv.v)
            if driver == "lcp":
                ls.vehicle.setSpeedMode("host", 0)
                ls.vehicle.setLaneChangeMode("host", 0)
                cfg = None
                if world.planner or secoc_key:
                    cfg = work / "planner.cfg"
                    lines = [f"{k} = {v!r}\n" for k, v in world.planner.items()]
                    if secoc_key:
                        lines.append(f"secoc.key_file = {Path(secoc_key).resolve()}\n")
                    cfg.write_text("".join(lines))
                assert bus_factory is not None
                bus = bus_factory(cfg)
            elif not world.mandatory:
                ls.vehicle.setLaneChangeMode("host", LCM_REQUEST_ONLY)
            ep.rows = []
            signer = Signer.from_file(secoc_key) if driver == "lcp" and secoc_key else None
            src = FrameSource(signer=signer)  # set-up (its layouts compiled), as the bus: before the clock
            # The in-process core packs the frames itself from their values (InprocBus.send_values:
            # the same bytes); the frames as bytes are needed only to change, watch or record
            # them (a RecordingBus around it is not an InprocBus).
            packed = isinstance(bus, InprocBus) and world.faults.empty and observer is None and signer is None
            if packed and isinstance(bus, InprocBus):
                bus.pack_layouts(src.packers())
                loop.decode_answers(bus, _READ)
            t0, c0 = time.monotonic(), time.thread_time()
            _loop(ls, ep, world, vs, vehs, host, bus, n_ticks, timeout_s, progress, keep_rows, observer, src, packed)
            ep.wall_s, ep.cpu_s = time.monotonic() - t0, time.thread_time() - c0
        finally:
            if bus is not None:
                bus.shutdown()
                ep.stats["ecu_stderr_lines"] = len(getattr(bus, "stderr_text", "").splitlines())
            ls.close()
    return ep


def _loop(ls: Any, ep: Episode, world: SumoWorld, vs: list[int], vehs: dict[str, Veh], host: HostState,
          bus: Any, n_ticks: int, timeout_s: float, progress: Callable[[int, int], None] | None,
          keep_rows: bool, observer: Observer | None, src: FrameSource, packed: bool = False) -> None:
    dt = tick_s()
    road = world.road
    idmap = IdMap()
    slots = object_slots()
    drv = _Driver({"none": 0, "left": 1, "right": 2}[world.direction])
    segment = 0
    touching: set[str] = set()
    requested_sumo = False
    hs = world.host
    inject = None if world.faults.empty else faultinject.Injector(world.faults, ep.seed, ep.stats)
    # lcp-ecu on binary pipes (StreamBus(binary=True)): a tick's frames in one write and
    # (id, payload) pairs both ways; any other bus gets one can.Message per frame.
    batched = bus is not None and getattr(bus, "binary", False)
    # packed: the bus packs the frames from their values (run_episode set its layouts up)
    assert not packed or (batched and inject is None and observer is None and src.signer is None)
    host_radius = 0.5 * math.hypot(hs.length_m, hs.width_m)
    # The cars see lcp's indicator (SUMO's own driver informs them through its lane-change model).
    courtesy = Courtesy(world.traffic.cooperation if world.traffic.indicator else 0.0, road.lane_of, hs.length_m,
                        world.duration_s) if bus is not None else None
    for k in range(n_ticks):
        t = k * dt
        cmd: dict[str, Any] = {}
        st: dict[str, Any] = {}
        st2: dict[str, Any] = {}
        direction = drv.want(world, t, segment)
        frames: list[tuple[int, bytes]] = []
        if bus is not None:
            # The object list and the request go out every src.slow_every ticks (their DBC
            # cycle): built only then.
            if k % src.slow_every == 0:
                objs, req = objects(host, vehs, idmap, slots), request_frame(world, host, direction)
            else:
                objs, req = [], _NO_REQUEST
            if packed:
                seq, vals = src.tick_values(k, host_frame(world, host), req, objs)
                t_ecu = time.perf_counter()
                bus.send_values(seq, vals)
            else:
                frames = src.tick_frames(k, host_frame(world, host), req, objs)
                if inject is not None:
                    frames = inject(k, frames, src)
                if batched:
                    def send_tick(frames: list[tuple[int, bytes]] = frames, k: int = k) -> None:
                        bus.send_frames(frames, k * dt)
                else:
                    def send_tick(frames: list[tuple[int, bytes]] = frames, k: int = k) -> None:
                        for fid, data in frames:
                            bus.send(can.Message(arbitration_id=fid, data=data, is_extended_id=False,
                                                 timestamp=k * dt))

                t_ecu = time.perf_counter()
                send_tick()
            if observer is not None:
                observer(k, ls, host, frames, idmap.ids)
            if packed:  # decoded where it is sent; nothing to wait for
                out = loop.answer_of(bus, k)
            elif batched:  # the messages the bridge reads; the others are only checked
                out = loop.wait_frames(bus, k, timeout_s, resend=send_tick, stats=ep.stats, only=_READ)
            else:
                out = loop.wait_outputs(bus, k, timeout_s, resend=send_tick, stats=ep.stats)
            ep.ecu_s += time.perf_counter() - t_ecu
            cmd, st, st2 = out["LCP_COMMAND"], out["LCP_STATUS"], out["LCP_STATUS2"]
            segment = int(st["Segment"])
            if courtesy is not None:
                courtesy.update(ls, host.s, host.d, vehs, segment, int(st["Side"]), int(st["Gap"]))
        elif direction and not requested_sumo:
            tgt = world.target_lane
            assert tgt is not None
            p = road.piece_at(host.s)
            ls.vehicle.changeLane("host", min(max(tgt - p.lo, 0), p.lanes - 1), world.duration_s)
            requested_sumo = True
        lane = road.lane_of(host.d)
        if keep_rows:
            ep.rows.append({
                "t": t, "tick": k, "host_s": host.s, "host_d": host.d, "host_v": host.v, "host_a": host.a,
                "host_psi": host.psi, "host_kappa": host.kappa, "host_steer": host.steer, "lane": lane,
                "request": direction,
                "cmd_accel": cmd.get("TargetAccel", math.nan), "cmd_steer": cmd.get("TargetSteer", math.nan),
                "cmd_curvature": cmd.get("TargetCurvature", math.nan),
                "segment": segment if bus is not None else -1,
                "behaviour": int(st.get("Behaviour", -1)), "reason": int(st.get("Reason", -1)),
                "limiting_rule": int(st.get("LimitingRule", -1)), "check_rule": int(st.get("CheckRule", -1)),
                "side": int(st.get("Side", 0)), "state5": int(st.get("State5", -1)),
                "category": int(st.get("Category", -1)), "gap": int(st.get("Gap", -1)),
                "follower_brake": st2.get("FollowerBrake", math.nan), "t_lateral": st2.get("TLateral", math.nan),
                "neighbours": [(v.id, v.s, v.d, v.v, v.a, v.length, v.width) for v in vehs.values()
                               if v.id != "host" and abs(v.s - host.s) <= SENSOR_RANGE_S_M],
            })
        # Move the host.
        sumo_h = vehs.get("host")
        if bus is not None:
            step_host(host, hs, road.lane_curvature(host.d), cmd["TargetAccel"], cmd["TargetSteer"], dt)
            if sumo_h is not None:
                k_d = 1.0 - road.curvature_1pm * sumo_h.d
                ls.vehicle.setSpeed("host", max(0.0, (host.s - sumo_h.s) / dt * k_d))
                ls.vehicle.changeSublane("host", host.d - sumo_h.d)
        t_sumo = time.perf_counter()
        ls.simulationStep()
        ep.sumo_s += time.perf_counter() - t_sumo
        vehs = read_vehicles(ls, world, vs)
        sh = vehs.get("host")
        if sh is None:
            ep.end = "host left SUMO"
            break
        if bus is None:  # SUMO drives: its host is the truth
            host.s, host.d, host.psi, host.v, host.a = sh.s, sh.d, sh.psi, sh.v, sh.a
        else:
            ep.placement_err_m.append(math.hypot(sh.s - host.s, sh.d - host.d))
        # Collisions: the host's box (its truth) against every vehicle's box.
        hx, hy = road.xy(host.s, host.d)
        hbox = Box(hx, hy, road.heading(host.s) + host.psi, hs.length_m, hs.width_m)
        now: set[str] = set()
        for v in vehs.values():
            if v.id == "host" or abs(v.s - host.s) > 30.0:
                continue
            # Boxes that overlap have intersecting circumcircles: the others are skipped
            # before the separating-axis test (the margin is far above rounding).
            reach = host_radius + 0.5 * math.hypot(v.length, v.width) + 1e-6
            if (v.x - hx) ** 2 + (v.y - hy) ** 2 > reach * reach:
                continue
            if overlap(hbox, v.box()):
                now.add(v.id)
                if v.id not in touching:
                    ep.collisions.append({
                        "t": round(t + dt, 2), "other": v.id, "collider": _collider(hbox, host.v * math.sin(host.psi), v, host.v),
                        "lane": road.lane_of(host.d), "other_lane": road.lane_of(v.d),
                        "segment": segment if bus is not None else -1,
                        "behaviour": int(st.get("Behaviour", -1)), "reason": int(st.get("Reason", -1)),
                        "host_accel_cmd": cmd.get("TargetAccel"),
                    })
        touching = now
        for c in ls.simulation.getCollisions():
            if "host" in (c.collider, c.victim):
                ep.sumo_collisions.append({"t": round(t + dt, 2), "collider": c.collider, "victim": c.victim})
        if k % CULL_EVERY == 0:
            ep.stats["culled"] = ep.stats.get("culled", 0) + cull(ls, world, host.s)
        if progress is not None:
            progress(k + 1, n_ticks)
        # End of the episode: off the road, past a lane end, past the exit, end of the road.
        if road.end_m is not None and road.end_kind == "lane_end" and road.lane_of(host.d) == road.end_lane \
                and host.s + 0.5 * hs.length_m > road.end_m:
            ep.end = "lane_end_overrun"
            break
        if road.end_m is not None and road.end_kind == "exit" and host.s > road.end_m - EXIT_JUDGED_BEFORE_M:
            ep.end = "exit_reached" if road.lane_of(host.d) == 0 else "exit_missed"
            break
        if not road.on_road(host.s, host.d):
            ep.end = "off_road"
            break
        if host.s > road.length_m - 60.0:
            ep.end = "end_of_road"
            break
