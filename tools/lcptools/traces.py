# SPDX-License-Identifier: Apache-2.0
"""Traces: `lcp record`, `lcp replay`, `lcp decode` (python-can readers/writers, cantools).

Any format python-can knows works, chosen by file suffix (.log candump, .asc, .blf,
.csv, .trc, ...). A replay sends the trace's *input* frames (those the ECU receives
per the DBC) to lcp-ecu, records what it answers and compares that, decoded signal by
signal, with a golden trace of outputs.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import signal
import threading
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any, Iterable

import can

from lcptools import build
from lcptools.dbc import database, decode_signals
from lcptools.paths import ecu_binary
from lcptools.secoc import add_secoc_argument

SYNC_ID = 0x100
STATUS2_ID = 0x182


def input_ids() -> set[int]:
    return {m.frame_id for m in database().messages if "LCP_ECU" in m.receivers}


#: lcp-ecu's frames that are not outputs of a tick: the readiness heartbeat.
NOT_TICK_OUTPUTS = {"LCP_ALIVE"}
#: Outputs that exist only with authentication (docs/secoc.md): not compared with a golden trace.
SECOC_OUTPUTS = {"LCP_SECOC_DIAG"}
SECOC_INPUTS = {"SECOC_SYNC", "SECOC_AUTH_HOST", "SECOC_AUTH_REQ", "SECOC_AUTH_OBJ"}


def output_ids() -> set[int]:
    """Frame ids of lcp-ecu's per-tick outputs (LCP_ALIVE, the heartbeat, is not one)."""
    return {m.frame_id for m in database().messages if m.senders == ["LCP_ECU"] and m.name not in NOT_TICK_OUTPUTS}


def read(path: str | Path) -> list[can.Message]:
    """A trace's frames; `-` is candump -l lines on stdin (what `lcp-ecu --stream ... --out -` writes)."""
    try:
        if str(path) == "-":
            return [m for m in can.CanutilsLogReader(sys.stdin) if not m.is_error_frame]
        if not Path(path).is_file():
            raise SystemExit(f"lcp: cannot read trace {path}: no such file")
        return [m for m in can.LogReader(str(path)) if not m.is_error_frame]
    except (OSError, ValueError, EOFError) as e:
        raise SystemExit(f"lcp: cannot read trace {path}: {e}") from None


def decode_rows(msgs: Iterable[can.Message], only: set[str] | None = None) -> list[tuple[float, str, dict[str, Any]]]:
    db = database()
    out = []
    for m in msgs:
        try:
            msg = db.get_message_by_frame_id(m.arbitration_id)
        except KeyError:
            continue
        if only and msg.name not in only:
            continue
        try:
            sig = decode_signals(msg, bytes(m.data), choices=True, truncated=True)
        except Exception as e:  # noqa: BLE001 - a broken frame is shown, not fatal
            sig = {"<undecodable>": str(e)}
        out.append((m.timestamp, msg.name, sig))
    return out


def _plain(v: Any) -> Any:
    """A decoded value as JSON/CSV sees it: choices by name, non-finite floats as null."""
    if isinstance(v, float):
        return v if math.isfinite(v) else None
    if isinstance(v, (int, str)) or v is None:
        return v
    return str(v)  # a cantools NamedSignalValue: its choice name


def cmd_decode(args) -> int:
    only = set(args.only.split(",")) if args.only else None
    rows = decode_rows(read(args.trace), only)
    if args.format == "json":  # JSON Lines: one object per frame, strict JSON
        for t, name, sig in rows:
            print(json.dumps({"t_s": t, "message": name, "signals": {k: _plain(v) for k, v in sig.items()}},
                             allow_nan=False))
    elif args.format == "csv":  # long format: one row per signal
        w = csv.writer(sys.stdout, lineterminator="\n")
        w.writerow(["t_s", "message", "signal", "value"])
        for t, name, sig in rows:
            for k, v in sig.items():
                pv = _plain(v)
                w.writerow([f"{t:.6f}", name, k, "" if pv is None else pv])
    else:
        for t, name, sig in rows:
            vals = " ".join(f"{k}={v:.6g}" if isinstance(v, float) else f"{k}={v}" for k, v in sig.items())
            print(f"{t:14.6f} {name:<14} {vals}")
    return 0


def cmd_record(args) -> int:
    from lcptools.secoc import Verifier, key_ok, load_key

    if not key_ok("lcp record", args.secoc_key):
        return 2
    verifier = Verifier(load_key(args.secoc_key)) if args.secoc_key else None
    try:
        bus = can.Bus(interface="socketcan", channel=args.iface)
    except OSError as e:
        print(f"lcp record: cannot open {args.iface}: {e}", file=sys.stderr)
        return 2
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    logger = can.Logger(args.out)
    stop = threading.Event()
    signal.signal(signal.SIGINT, lambda *_: stop.set())
    signal.signal(signal.SIGTERM, lambda *_: stop.set())
    # Readiness: the socket is open; frames sent from now on are kept.
    print(f"lcp record: recording on {args.iface}", flush=True)
    t_end = time.monotonic() + args.duration if args.duration else None
    n = 0
    try:
        while not stop.is_set() and (t_end is None or time.monotonic() < t_end):
            m = bus.recv(timeout=0.1)
            if m is not None:
                logger.on_message_received(m)
                n += 1
                if verifier is not None and not m.is_extended_id and not m.is_error_frame:
                    verifier.frame(m.arbitration_id, bytes(m.data))
        # Frames already queued on the socket when the stop came are written too.
        while (m := bus.recv(timeout=0)) is not None:
            logger.on_message_received(m)
            n += 1
            if verifier is not None and not m.is_extended_id and not m.is_error_frame:
                verifier.frame(m.arbitration_id, bytes(m.data))
    finally:
        logger.stop()
        bus.shutdown()
    print(f"lcp record: wrote {n} frames to {args.out}")
    if verifier is not None:
        print(f"lcp record: {verifier.summary()}")
    return 0


def _ticks(msgs: list[can.Message]) -> dict[tuple[int, str], dict[str, Any]]:
    """ECU outputs keyed by (tick, message name[#point/group]) for comparison."""
    db = database()
    out: dict[tuple[int, str], dict[str, Any]] = {}
    tick = -1
    for m in msgs:
        if m.arbitration_id not in output_ids():
            continue
        msg = db.get_message_by_frame_id(m.arbitration_id)
        if msg.name in SECOC_OUTPUTS:
            continue
        sig = decode_signals(msg, bytes(m.data))
        if msg.name == "LCP_COMMAND":
            tick += 1  # the first output frame of every tick
        key = msg.name
        if msg.name == "LCP_PREVIEW":
            key += f"#{int(sig['Point'])}"
        elif msg.name == "LCP_PATTERN":
            key += f"#{int(sig['Group'])}"
        out[(tick, key)] = sig
    return out


#: Wall-clock figures: real on a socket, zero on the stream transport; never compared.
WALL_CLOCK = {("LCP_DIAG", "TickTimeUs"), ("LCP_DIAG", "WorstTickUs"), ("LCP_DIAG", "DeadlineMisses")}


def diff(golden: list[can.Message], got: list[can.Message], limit: int = 20) -> list[str]:
    """Readable differences of decoded signals (at most `limit` lines; wall-clock
    diagnostics excluded)."""
    g, o = _ticks(golden), _ticks(got)
    lines = []
    for key in sorted(set(g) | set(o)):
        if key not in o:
            lines.append(f"tick {key[0]} {key[1]}: missing in the replay")
        elif key not in g:
            lines.append(f"tick {key[0]} {key[1]}: not in the golden trace")
        else:
            for s, v in g[key].items():
                if (key[1], s) in WALL_CLOCK:
                    continue
                if o[key].get(s) != v:
                    lines.append(f"tick {key[0]} {key[1]}.{s}: golden {v}, replay {o[key].get(s)}")
        if len(lines) >= limit:
            lines.append("... (more differences not shown)")
            break
    return lines


def replay_stream(inputs: list[can.Message], config: str | None = None, preset: str = "dev") -> list[can.Message]:
    with tempfile.TemporaryDirectory(prefix="lcp-replay-") as tmp:
        src = Path(tmp) / "in.log"
        with can.CanutilsLogWriter(str(src), channel="vcan0") as w:
            for m in inputs:
                w.on_message_received(m)
        argv = [str(ecu_binary(preset)), "--stream", str(src), "--out", str(Path(tmp) / "out.log")]
        if config:
            argv += ["--config", config]
        r = subprocess.run(argv, capture_output=True, text=True)
        if r.returncode != 0:
            raise SystemExit(f"lcp replay: lcp-ecu failed: {r.stderr.strip()}")
        for ln in r.stderr.splitlines():
            if "lcp-ecu: secoc:" in ln:  # what authentication took and rejected
                print(f"lcp replay: {ln.removeprefix('lcp-ecu: ')}")
        return list(can.LogReader(str(Path(tmp) / "out.log")))


def replay_socketcan(inputs: list[can.Message], iface: str, timing: str, config: str | None = None,
                     preset: str = "dev") -> list[can.Message]:
    from lcptools.loop import LoopError
    from lcptools.runcmd import ecu_on_iface

    got: list[can.Message] = []
    try:
        with ecu_on_iface(iface, config, preset), can.Bus(interface="socketcan", channel=iface) as bus:
            if timing == "realtime":
                # MessageSync reproduces the trace's own timing; the ECU still ticks per SIM_SYNC.
                for m in can.MessageSync(inputs, timestamps=True):
                    bus.send(m)
                    while (r := bus.recv(timeout=0)) is not None:
                        if r.arbitration_id in output_ids():
                            got.append(r)
                t_end = time.monotonic() + 1.0
                while time.monotonic() < t_end:
                    r = bus.recv(timeout=0.1)
                    if r is not None and r.arbitration_id in output_ids():
                        got.append(r)
            else:
                for m in inputs:
                    bus.send(m)
                    if m.arbitration_id == SYNC_ID:  # lockstep: wait for this tick's outputs
                        deadline = time.monotonic() + 10.0
                        while time.monotonic() < deadline:
                            r = bus.recv(timeout=1.0)
                            if r is None:
                                continue
                            if r.arbitration_id in output_ids():
                                got.append(r)
                            if r.arbitration_id == STATUS2_ID:
                                break
                        # slow-tick frames follow STATUS2 immediately: collect them
                        while (r := bus.recv(timeout=0.05)) is not None:
                            if r.arbitration_id in output_ids():
                                got.append(r)
    except LoopError as e:
        raise SystemExit(f"lcp replay: {e}")
    return got


def sign_inputs(inputs: list[can.Message], signer: Any) -> list[can.Message]:
    """The trace's input frames authenticated afresh: its SecOC frames dropped, each tick
    (the frames up to and with its SIM_SYNC) signed as one cycle of a new trip."""
    secoc = {database().get_message_by_name(n).frame_id for n in SECOC_INPUTS}
    out: list[can.Message] = []
    tick: list[can.Message] = []
    k = 0
    for m in inputs:
        if m.arbitration_id in secoc:
            continue
        tick.append(m)
        if m.arbitration_id == SYNC_ID:
            t = m.timestamp
            for fid, data in signer.sign(k, [(x.arbitration_id, bytes(x.data)) for x in tick]):
                out.append(can.Message(arbitration_id=fid, data=data, is_extended_id=False, timestamp=t))
            tick = []
            k += 1
    return out


def _secoc_config(config: str | None, key: str, folder: Path) -> str:
    """A config: the given one's lines and secoc.key_file."""
    text = Path(config).read_text() if config else ""
    f = folder / "replay.cfg"
    f.write_text(text + ("" if text.endswith("\n") or not text else "\n") + f"secoc.key_file = {Path(key).resolve()}\n")
    return str(f)


def cmd_replay(args) -> int:
    from lcptools.secoc import SecocError, Signer, key_ok

    msgs = read(args.trace)
    ins = input_ids()
    inputs = [m for m in msgs if m.arbitration_id in ins and not m.is_extended_id]
    if not any(m.arbitration_id == SYNC_ID for m in inputs):
        print("lcp replay: the trace has no SIM_SYNC frames (lcp-ecu ticks on them); record it with the simulator",
              file=sys.stderr)
        return 2
    if args.config is not None and not Path(args.config).is_file():
        print(f"lcp replay: {args.config}: no such config file", file=sys.stderr)
        return 2
    if args.as_recorded and not args.secoc_key:
        print("lcp replay: --as-recorded needs --secoc-key", file=sys.stderr)
        return 2
    if not key_ok("lcp replay", args.secoc_key):
        return 2
    try:
        preset = build.resolve(args.preset, "lcp replay")
    except build.BuildError as e:
        print(e, file=sys.stderr)
        return 1
    with tempfile.TemporaryDirectory(prefix="lcp-replay-cfg-") as tmp:
        config = args.config
        if args.secoc_key:
            config = _secoc_config(args.config, args.secoc_key, Path(tmp))
            if not args.as_recorded:
                try:
                    inputs = sign_inputs(inputs, Signer.from_file(args.secoc_key))
                except SecocError as e:
                    print(f"lcp replay: {e}", file=sys.stderr)
                    return 2
        if args.stream:
            got = replay_stream(inputs, config, preset)
        else:
            got = replay_socketcan(inputs, args.iface, args.timing, config, preset)
    print(f"lcp replay: {len(inputs)} input frames in, {len(got)} output frames out")
    if args.out:
        Path(args.out).parent.mkdir(parents=True, exist_ok=True)
        with can.Logger(args.out) as log:
            for m in got:
                log.on_message_received(m)
        print(f"lcp replay: outputs written to {args.out}")
    if args.mcap:
        from lcptools.mcap_writer import trace_frames, write_frames

        counts = write_frames(Path(args.mcap), trace_frames(inputs, got))
        print(f"lcp replay: {args.mcap}: {counts.get('/scene', 0)} scenes, {counts.get('/can/raw', 0)} frames")
    if args.golden:
        lines = diff(read(args.golden), got)
        if lines:
            print("lcp replay: outputs differ from the golden trace:")
            print("\n".join("  " + ln for ln in lines))
            return 1
        print("lcp replay: outputs match the golden trace")
    return 0


def add_parsers(sub) -> None:
    p = sub.add_parser("decode", help="print any trace decoded with the DBC",
                       description="Decode every frame of TRACE with dbc/lcp.dbc. text: one line per frame "
                       "(time s, message, signal=value); json: JSON Lines, one object per frame "
                       "{t_s, message, signals}; csv: one row per signal (t_s, message, signal, value).")
    p.add_argument("trace", help="trace file (.log, .asc, .blf, ...; format by suffix) or - for candump -l "
                   "lines on stdin")
    p.add_argument("--only", help="comma-separated message names to show")
    p.add_argument("--format", choices=["text", "json", "csv"], default="text", help="output format (default text)")
    p.set_defaults(func=cmd_decode)

    p = sub.add_parser("record", help="record a SocketCAN bus to a trace file (format by suffix)")
    p.add_argument("out", help="output file: .log (candump), .asc, .blf, .csv, ...")
    p.add_argument("--iface", default="vcan0")
    p.add_argument("--duration", type=float, default=None, help="seconds (default: until Ctrl-C)")
    p.add_argument("--secoc-key", metavar="FILE", default=None,
                   help="also check the input frames' authenticators with this key file as lcp-ecu does, and "
                   "print how many cycles verified and failed (docs/secoc.md)")
    p.set_defaults(func=cmd_record)

    p = sub.add_parser("replay", help="replay a trace's inputs into lcp-ecu, record and compare its outputs",
                       description="Replay the input frames of TRACE into lcp-ecu (on --iface, or --stream without "
                       "a socket), record the ECU's outputs, and compare them with --golden (decoded signal diff).")
    p.add_argument("trace")
    p.add_argument("--stream", action="store_true", help="run lcp-ecu on the stream transport (no socket)")
    p.add_argument("--iface", default="vcan0")
    p.add_argument("--timing", choices=["lockstep", "realtime"], default="lockstep",
                   help="lockstep: as fast as the ECU answers; realtime: the trace's timing (MessageSync)")
    p.add_argument("--golden", help="trace of expected outputs")
    p.add_argument("--out", help="write the recorded outputs here (format by suffix)")
    p.add_argument("--config", help="lcp-ecu config file")
    add_secoc_argument(p)
    p.add_argument("--as-recorded", action="store_true",
                   help="with --secoc-key: send the trace's frames as recorded (its own authenticators: a replay "
                   "attack, rejected by lcp-ecu) instead of signing them afresh as a new trip")
    build.add_preset_argument(p)
    p.add_argument("--mcap", help="write inputs and outputs as an MCAP for Foxglove (scene from the bus; "
                   "docs/visualisation.md)")
    p.set_defaults(func=cmd_replay)
