# SPDX-License-Identifier: Apache-2.0
"""`lcp monitor`: a live view of lcp-ecu - the topics of a run's MCAP (lcptools.mcap_writer)
streamed by foxglove-sdk's WebSocket server (Foxglove: open a connection to
ws://localhost:8765), and a terminal view for a machine without a GUI.

Where the frames come from:
  --iface IFACE   a SocketCAN bus on which a tool and lcp-ecu talk (any of them, e.g.
                  `lcp run --transport socketcan --realtime`); on a kernel without CAN run
                  it inside `tools/lcp vm` next to the tool;
  --candump FILE  a candump -l stream (a file, or - for stdin: `candump -L vcan0 | ...`);
  --run SCENARIO  runs the scenario file in closed loop against lcp-ecu over the stream
                  transport and shows that stream (--realtime paces it at wall time).
The scene is the bus's own (host from HOST_MOTION/HOST_LANE, objects from the object
list); log time is the simulation time of SIM_SYNC's tick when there is one.
"""

from __future__ import annotations

import io
import math
import re
import socket
import sys
import threading
import time
from pathlib import Path
from typing import Any, TextIO

import can

from lcptools.dbc import database, decode_signals, tick_s
from lcptools.mcap_writer import BusScene, Publisher, SceneState
from lcptools.record import Frame


def fault_names() -> dict[int, str]:
    """Bit -> name of LCP_STATUS.Faults, from its DBC comment (`b0 host b1 lane ...`)."""
    sig = database().get_message_by_name("LCP_STATUS").get_signal_by_name("Faults")
    text = sig.comment if isinstance(sig.comment, str) else ""
    return {int(b): n.strip() for b, n in re.findall(r"b(\d+) ([a-z ]+?)(?=\s+b\d|$)", text.split(":", 1)[-1])}


class TerminalView:
    """Decoded status, command, faults, diagnostics and a small top-down view as text."""

    def __init__(self, out: TextIO, every_s: float = 0.25, cols: int = 72, range_m: float = 60.0) -> None:
        self.out = out
        self.tty = out.isatty()
        self.every_s = every_s if self.tty else 1.0
        self.cols = cols
        self.range_m = range_m
        self.faults = fault_names()
        self._last = 0.0

    def topdown(self, st: SceneState, lanes: int, w: float) -> list[str]:
        """One text row per lane (leftmost on top), the host H, others by the last digit of their id."""
        grid = [["." for _ in range(self.cols)] for _ in range(lanes)]

        def put(s: float, d: float, ch: str) -> None:
            x = int(round((s - st.host.s + self.range_m) / (2 * self.range_m) * (self.cols - 1)))
            lane = int(round(d / w))
            if 0 <= x < self.cols and 0 <= lane < lanes:
                grid[lanes - 1 - lane][x] = ch

        for v in st.others:
            put(v.s, v.d, v.id[-1:] or "o")
        put(st.host.s, st.host.d, "H")
        return ["|" + "".join(r) + "|" for r in grid] + [
            f" {-self.range_m:+.0f} m".ljust(self.cols // 2) + f"{self.range_m:+.0f} m".rjust(self.cols // 2 + 2)]

    def text(self, pub: Publisher, st: SceneState | None, lanes: int, w: float) -> str:
        s = pub._status
        cmd = pub.last.get("LCP_COMMAND", {})
        diag = pub.last.get("LCP_DIAG", {})
        faults = int(s.get("faults", 0) or 0)
        names = [self.faults.get(b, f"b{b}") for b in range(8) if faults >> b & 1]
        t = pub.last.get("SIM_SYNC", {}).get("t", 0.0)
        lines = [
            f"lcp monitor  t={t:7.2f} s  tick={s.get('tick', '-')}",
            f"status   segment={s.get('segment_name', '-'):<10} behaviour={s.get('behaviour_name', '-'):<12} "
            f"reason={s.get('reason_name', '-')}",
        ]
        extra = [f"{k[:-5]}={v}" for k, v in s.items() if k.endswith("_name")
                 and k[:-5] not in ("segment", "behaviour", "reason")]
        lines.append("         " + " ".join(extra))
        lines.append(f"command  accel={cmd.get('TargetAccel', math.nan):+6.2f} m/s2  "
                     f"curvature={cmd.get('TargetCurvature', math.nan):+8.5f} 1/m  "
                     f"steer={cmd.get('TargetSteer', math.nan):+7.4f} rad  active={cmd.get('Active', '-')}")
        lines.append(f"faults   {', '.join(names) if names else 'none'}   diag: tick {diag.get('TickTimeUs', '-')} us, "
                     f"worst {diag.get('WorstTickUs', '-')} us, deadline misses {diag.get('DeadlineMisses', '-')}")
        if st is not None:
            lines += self.topdown(st, lanes, w)
        return "\n".join(lines)

    def show(self, pub: Publisher, st: SceneState | None, lanes: int, w: float, force: bool = False) -> None:
        now = time.monotonic()
        if not force and now - self._last < self.every_s:
            return
        self._last = now
        text = self.text(pub, st, lanes, w)
        if self.tty:
            self.out.write("\x1b[H\x1b[2J" + text + "\n")
        else:
            self.out.write(text.splitlines()[0] + " | " + text.splitlines()[1].strip() + "\n")
        self.out.flush()


#: Live scenes at most this often (wall time) [s].
SCENE_EVERY_S = 0.05


class Live:
    """The publisher on a context served over WebSocket, the bus scene, the terminal view."""

    def __init__(self, *, host: str, port: int | None, view: TerminalView | None,
                 wait_client: bool = False, backlog: int = 16384) -> None:
        import foxglove

        self.ctx = foxglove.Context()
        self.pub = Publisher(self.ctx)
        self.scene = BusScene(self.pub)
        self.view = view
        self.subscribed = threading.Event()
        #: The (client, channel) subscriptions open now; `_subs_changed` is notified on each change.
        self._subs: set[tuple[int, int]] = set()
        self._subs_changed = threading.Condition()
        self.server = None
        self.last_state: SceneState | None = None
        self.sim_t: float | None = None
        self.t0 = time.monotonic()
        self._scene_wall = -math.inf
        self.frames = 0
        if port is not None:
            from foxglove.websocket import ServerListener

            live = self

            class Listener(ServerListener):  # the protocol's defaults for every other callback
                def on_subscribe(self, client: Any, channel: Any) -> None:
                    with live._subs_changed:
                        live._subs.add((client.id, channel.id))
                        live._subs_changed.notify_all()
                    live.subscribed.set()

                def on_unsubscribe(self, client: Any, channel: Any) -> None:  # also on a disconnect
                    with live._subs_changed:
                        live._subs.discard((client.id, channel.id))
                        live._subs_changed.notify_all()

            # The server drops a client's oldest message once `backlog` wait for it: a slow link
            # (a forwarded port into the VM) or a monitor catching up after a stall must not.
            self.server = foxglove.start_server(name="lcp monitor", host=host, port=port, context=self.ctx,
                                                server_listener=Listener(), message_backlog_size=backlog)
        self.wait_client = wait_client
        self.host = host

    @property
    def url(self) -> str:
        host = "127.0.0.1" if self.host in ("0.0.0.0", "", "::") else self.host
        return f"ws://{host}:{self.server.port if self.server is not None else '-'}"

    def until_clients_leave(self, max_s: float) -> None:
        """Serve until every subscription has ended (each client has read what it wanted and
        left), at most max_s seconds."""
        end = time.monotonic() + max_s
        with self._subs_changed:
            while self._subs and time.monotonic() < end:
                self._subs_changed.wait(timeout=end - time.monotonic())

    def frame(self, fr: Frame) -> None:
        self.frames += 1
        st = self.scene.frame(fr)
        if st is not None:
            # A live scene at most every SCENE_EVERY_S of wall time: a viewer needs no more,
            # and the bus topics keep every frame. None is built while nobody listens.
            now = time.monotonic()
            if now - self._scene_wall >= SCENE_EVERY_S and (self.pub.scene_ch.has_sinks()
                                                             or self.pub.tf_ch.has_sinks()):
                self.pub.scene(st, self.scene.geom)
                self._scene_wall = now
            self.last_state = st
        if self.view is not None:
            g = self.scene.geom
            self.view.show(self.pub, self.last_state, g.pieces[0][3] - g.pieces[0][2] + 1, g.lane_width_m)

    def message(self, m: can.Message) -> None:
        """A frame seen on a bus (not sent by us): timed by the last SIM_SYNC's tick."""
        sync = _SYNC_ID
        if m.arbitration_id == sync and len(m.data) >= 1:
            try:
                sig = decode_signals(database().get_message_by_frame_id(sync), bytes(m.data))
                self.sim_t = float(sig["Tick"]) * tick_s()
            except Exception:
                pass
        t = self.sim_t if self.sim_t is not None else time.monotonic() - self.t0
        try:
            tx = database().get_message_by_frame_id(m.arbitration_id).senders != ["LCP_ECU"]
        except KeyError:
            tx = True
        self.frame(Frame(t, tx, m.arbitration_id, bytes(m.data)))

    def stop(self) -> None:
        if self.server is not None:
            self.server.stop()


_SYNC_ID = 0x100
#: Receive queue of the monitor's CAN socket [bytes].
RCVBUF_BYTES = 16 << 20


#: Linux's SO_RCVBUFFORCE (asm-generic/socket.h); Python's socket module does not name it.
SO_RCVBUFFORCE = 33


def deepen_receive_queue(sock: socket.socket, want_bytes: int) -> int:
    """Ask for a receive queue of want_bytes: beyond net.core.rmem_max with CAP_NET_ADMIN
    (SO_RCVBUFFORCE), else up to rmem_max (SO_RCVBUF). Returns the queue the kernel
    granted [bytes] (it doubles the request for its bookkeeping)."""
    for opt in (getattr(socket, "SO_RCVBUFFORCE", SO_RCVBUFFORCE), socket.SO_RCVBUF):
        try:
            sock.setsockopt(socket.SOL_SOCKET, opt, want_bytes)
            break
        except OSError:  # not permitted: the capped option next
            continue
    return int(sock.getsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF))


def _ready(path: str | None) -> None:
    if path:
        Path(path).write_text("ready\n")


def _source_iface(live: Live, iface: str, until: float, ready_file: str | None = None,
                  idle_s: float | None = None) -> int:
    try:
        bus = can.Bus(interface="socketcan", channel=iface, receive_own_messages=False)
    except (OSError, can.CanError) as e:
        print(f"lcp monitor: cannot open {iface}: {e} (on a kernel without CAN run it inside `tools/lcp vm -- ...`, "
              f"or use --run / --candump)", file=sys.stderr)
        return 2
    # A deep receive queue: a view that falls behind for a while (a slow machine, the VM)
    # catches up instead of losing frames; the default (net.core.rmem_default) holds
    # well under a second of a busy bus.
    sock = getattr(bus, "socket", None)
    if sock is not None:
        got = deepen_receive_queue(sock, RCVBUF_BYTES)
        if got < RCVBUF_BYTES:
            print(f"lcp monitor: {iface}: receive queue {got >> 10} KiB, not {RCVBUF_BYTES >> 10} KiB (run as root, "
                  f"or raise net.core.rmem_max): a monitor that falls behind the bus loses frames", file=sys.stderr)
    _ready(ready_file)
    seen = False
    last = time.monotonic()
    with bus:
        while time.monotonic() < until:
            m = bus.recv(timeout=0.5)
            if m is not None:
                live.message(m)
                seen, last = True, time.monotonic()
            elif idle_s is not None and seen and time.monotonic() - last > idle_s:
                break  # the bus went quiet (the run ended): every frame queued is shown
    return 0


def _source_candump(live: Live, path: str, until: float) -> int:
    f: TextIO
    try:
        f = sys.stdin if path == "-" else open(path)
    except OSError as e:
        print(f"lcp monitor: {path}: {e.strerror}", file=sys.stderr)
        return 2
    with f:
        for line in f:
            if time.monotonic() > until:
                break
            if not line.strip():
                continue
            try:
                msgs = list(can.CanutilsLogReader(io.StringIO(line)))
            except Exception:
                print(f"lcp monitor: {path}: not a candump -l line: {line.strip()[:80]}", file=sys.stderr)
                return 2
            for m in msgs:
                live.message(m)
    return 0


def _source_run(live: Live, scenario_path: str, preset: str, realtime: bool) -> int:
    from lcptools import loop, scenario
    from lcptools.paths import ecu_binary
    from lcptools.record import RecordingBus
    from lcptools.runcmd import config_file
    from lcptools.streambus import StreamBus
    import tempfile

    try:
        sc = scenario.load(Path(scenario_path))
    except scenario.ScenarioError as e:
        print(f"lcp monitor: {e}", file=sys.stderr)
        return 2
    if not ecu_binary(preset).exists():
        print(f"lcp monitor: {ecu_binary(preset)} is not built (cmake --build --preset {preset})", file=sys.stderr)
        return 2
    with tempfile.TemporaryDirectory(prefix="lcp-monitor-") as tmp:
        cfg = config_file(sc, Path(tmp))
        bus = RecordingBus(StreamBus(ecu=ecu_binary(preset), config=cfg), on_frame=live.frame)
        try:
            r = loop.run(sc, bus, transport="stream", realtime=realtime)
        except loop.LoopError as e:
            print(f"lcp monitor: {e}", file=sys.stderr)
            return 1
        finally:
            bus.shutdown()
    print(f"lcp monitor: {sc.name}: {len(r.rows)} ticks streamed", file=sys.stderr)
    return 0


def main(args: Any) -> int:
    if args.backlog < 1:
        print(f"lcp monitor: --backlog must be at least 1, not {args.backlog}", file=sys.stderr)
        return 2
    view = None if args.no_tui else TerminalView(sys.stdout)
    try:
        live = Live(host=args.host, port=None if args.no_ws else args.port, view=view,
                    wait_client=args.wait_client, backlog=args.backlog)
    except Exception as e:  # the port is taken, or the address is not ours
        print(f"lcp monitor: cannot serve on {args.host}:{args.port}: {e}", file=sys.stderr)
        return 2
    if live.server is not None:
        print(f"lcp monitor: serving {live.url} (Foxglove: Open connection > Foxglove WebSocket)", flush=True,
              file=sys.stderr if view is not None and view.tty else sys.stdout)
    until = time.monotonic() + (args.duration if args.duration else math.inf)
    try:
        if args.wait_client and live.server is not None:
            while not live.subscribed.wait(timeout=0.5):
                if time.monotonic() > until:
                    return 0
        if args.run:
            _ready(args.ready_file)
            rc = _source_run(live, args.run, args.preset, args.realtime)
        elif args.candump:
            _ready(args.ready_file)
            rc = _source_candump(live, args.candump, until)
        else:
            rc = _source_iface(live, args.iface, until, args.ready_file, args.idle)
        if view is not None:
            g = live.scene.geom
            view.show(live.pub, live.last_state, g.pieces[0][3] - g.pieces[0][2] + 1, g.lane_width_m, force=True)
        c = live.pub.counts
        print(f"lcp monitor: published {c.get('/lcp/status', 0)} status, {c.get('/scene', 0)} scenes "
              f"({live.frames} frames read)", file=sys.stderr, flush=True)
        if args.linger and live.server is not None:
            live.until_clients_leave(args.linger)  # let the clients read the last messages
        return rc
    except KeyboardInterrupt:
        return 0
    finally:
        live.stop()


def add_parser(sub: Any) -> None:
    p = sub.add_parser(
        "monitor", help="live view of lcp-ecu: Foxglove WebSocket server (ws://localhost:8765) and a terminal view",
        description="Stream the topics of a run's MCAP (scene, one topic per DBC message, /lcp/status, raw frames) "
        "live over foxglove-sdk's WebSocket server, and print a terminal view (status, command, faults, a small "
        "top-down). Frames from a SocketCAN bus (--iface, default), a candump -l stream (--candump FILE or -), or "
        "a scenario run over the stream transport (--run). On a kernel without CAN, run it inside "
        "`tools/lcp vm -- ...` next to the tool. Exit 2 on a bad option or source.")
    src = p.add_mutually_exclusive_group()
    src.add_argument("--iface", default="vcan0", help="SocketCAN interface to listen on (default vcan0)")
    src.add_argument("--candump", metavar="FILE", help="read a candump -l stream (- for stdin)")
    src.add_argument("--run", metavar="SCENARIO", help="run this scenario file against lcp-ecu and show it")
    p.add_argument("--realtime", action="store_true", help="--run: pace the ticks at wall-clock time")
    p.add_argument("--preset", default="dev", help="--run: which build's lcp-ecu (default dev)")
    p.add_argument("--host", default="127.0.0.1", help="address to serve on (default 127.0.0.1; 0.0.0.0 for other machines)")
    p.add_argument("--port", type=int, default=8765, help="WebSocket port (default 8765; 0 = any free port)")
    p.add_argument("--no-ws", action="store_true", help="no WebSocket server, the terminal view only")
    p.add_argument("--no-tui", action="store_true", help="no terminal view")
    p.add_argument("--wait-client", action="store_true", help="start reading only once a client has subscribed")
    p.add_argument("--duration", type=float, default=None, help="stop after this many seconds")
    p.add_argument("--idle", type=float, default=None, metavar="S",
                   help="--iface: stop once the bus has been quiet for S seconds (after its first frame)")
    p.add_argument("--linger", type=float, default=0.0, metavar="S",
                   help="after the source ends, keep serving until every client has left, at most S seconds")
    p.add_argument("--backlog", type=int, default=16384, metavar="N",
                   help="messages queued per client before the oldest is dropped (default 16384)")
    p.add_argument("--ready-file", metavar="PATH", help="write PATH once the source is open (and, with "
                   "--wait-client, a client has subscribed): a script can start the run then")
    p.set_defaults(func=main)
