# SPDX-License-Identifier: Apache-2.0
"""`lcp run`: run scenarios in closed loop against lcp-ecu, evaluate, plot, summarise."""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterator

import can
from tqdm import tqdm

from lcptools import jsonio
from lcptools import build, evaluate, formats, loop, scenario
from lcptools.dbc import check, data_id, database, tick_s
from lcptools.proc import StderrDrain, stop
from lcptools.secoc import SecocError, Signer, add_secoc_argument, key_ok
from lcptools.paths import ROOT, ecu_binary
from lcptools.record import RecordingBus
from lcptools.streambus import StreamBus


def expand(paths: list[str]) -> list[Path]:
    out: list[Path] = []
    for p in paths:
        q = Path(p)
        if q.is_dir():
            out += sorted(q.glob("*.yaml"))
        else:
            out.append(q)
    return out


def config_file(sc: scenario.Scenario, folder: Path, secoc_key: str | Path | None = None) -> Path | None:
    """lcp-ecu's config for a scenario: its planner keys, and secoc.key_file when the
    inputs are authenticated. None when there is nothing to set."""
    if not sc.planner and secoc_key is None:
        return None
    f = folder / f"{sc.name}.cfg"
    lines = [f"{k} = {v!r}\n" for k, v in sc.planner.items()]
    if secoc_key is not None:
        lines.append(f"secoc.key_file = {Path(secoc_key).resolve()}\n")
    f.write_text("".join(lines))
    return f


@dataclass
class EcuProcess:
    """A running lcp-ecu and its drained stderr (its summary line is there after exit)."""
    proc: subprocess.Popen
    stderr: StderrDrain
    returncode: int | None = None


@contextmanager
def ecu_on_iface(iface: str, cfg: Path | str | None, preset: str, clock: str = "bus",
                 extra: list[str] | None = None, ready_timeout_s: float = 120.0) -> Iterator[EcuProcess]:
    """lcp-ecu on a SocketCAN interface, yielded once it is ready: its LCP_ALIVE frame was
    seen on the bus (its socket is bound and filtered). Its stderr is drained all along;
    on exit it is stopped with SIGTERM and its exit code is kept."""
    argv = [str(ecu_binary(preset)), "--iface", iface, "--clock", clock, *(extra or [])]
    if cfg is not None:
        argv += ["--config", str(cfg)]
    alive = database().get_message_by_name("LCP_ALIVE")
    # Listen before starting it, so its first frame cannot be missed.
    try:
        listen_bus = can.Bus(interface="socketcan", channel=iface, receive_own_messages=False,
                             can_filters=[{"can_id": alive.frame_id, "can_mask": 0x7FF, "extended": False}])
    except (OSError, can.CanError) as e:
        raise loop.LoopError(f"cannot open {iface}: {e} (on a kernel without CAN run it inside `tools/lcp vm`)")
    with listen_bus as listen:
        proc = subprocess.Popen(argv, stderr=subprocess.PIPE, text=True)
        drain = StderrDrain(proc.stderr)
        deadline = time.monotonic() + ready_timeout_s
        while True:
            m = listen.recv(timeout=0.5)
            if m is not None and m.arbitration_id == alive.frame_id and check(data_id(alive) or 0, bytes(m.data)):
                break
            if proc.poll() is not None:
                drain.join()
                raise loop.LoopError(f"lcp-ecu exited with {proc.returncode} before it was ready on {iface}: "
                                     f"{drain.text().strip()}")
            if time.monotonic() > deadline:
                stop(proc)
                raise loop.LoopError(f"lcp-ecu sent no LCP_ALIVE on {iface} within {ready_timeout_s:.0f} s: "
                                     f"{drain.text().strip()}")
    ecu = EcuProcess(proc, drain)
    try:
        yield ecu
    finally:
        ecu.returncode = stop(proc)
        drain.join()


def run_one(path: Path, transport: str, iface: str, preset: str, realtime: bool = False,
            progress: bool = False, load: dict[str, Any] | None = None,
            secoc_key: str | None = None) -> loop.Run:
    sc = formats.load(path, **(load or {}))
    signer = Signer.from_file(secoc_key) if secoc_key is not None else None
    with tempfile.TemporaryDirectory(prefix="lcp-run-") as tmp:
        cfg = config_file(sc, Path(tmp), secoc_key)
        bar = tqdm(total=int(round(sc.duration_s / tick_s())), desc=sc.name, unit="tick", leave=False,
                   disable=not progress, file=sys.stderr)

        def tick(k: int, n: int) -> None:
            bar.update(1)

        try:
            if transport == "stream":
                bus = RecordingBus(StreamBus(ecu=ecu_binary(preset), config=cfg))
                try:
                    r = loop.run(sc, bus, transport="stream", progress=tick, signer=signer)
                finally:
                    bus.shutdown()
                r.frames = bus.frames
                return r
            with ecu_on_iface(iface, cfg, preset):
                with can.Bus(interface="socketcan", channel=iface, receive_own_messages=False) as inner:
                    bus = RecordingBus(inner)
                    try:
                        r = loop.run(sc, bus, transport=f"socketcan:{iface}", realtime=realtime, progress=tick,
                                     timeout_s=30.0, signer=signer)
                    finally:
                        bus.shutdown()
                    r.frames = bus.frames
                    return r
        finally:
            bar.close()


def _worker(args: tuple) -> dict[str, Any]:
    path, transport, iface, preset, plots = args[:5]
    realtime = bool(args[5]) if len(args) > 5 else False
    load = args[6] if len(args) > 6 else {}  # formats.load options: host, request
    solution = args[7] if len(args) > 7 else None
    secoc_key = args[8] if len(args) > 8 else None
    artifacts = args[9] if len(args) > 9 else None
    r = run_one(Path(path), transport, iface, preset, realtime=realtime, load=load, secoc_key=secoc_key)
    m = evaluate.evaluate(r)
    report = getattr(r.scenario.script, "report", None)
    if report is not None:  # the format's own results (CommonRoad: goal_reached, solution)
        m.update(report(r, solution))
    if artifacts:
        from lcptools.mcap_writer import run_artifacts

        m["artifacts"] = run_artifacts(r, Path(artifacts))
    if plots:
        m["plots"] = [str(p) for p in __import__("lcptools.plots", fromlist=["plot_run"]).plot_run(r, Path(plots))]
    return m


def main(args) -> int:
    try:
        paths = expand(args.paths)
        load = {k: v for k, v in (("host", args.host), ("request", args.request)) if v is not None}
        for p in paths:
            formats.load(p, **load)  # fail early with the file's own message
    except scenario.ScenarioError as e:
        print(f"lcp run: {e}", file=sys.stderr)
        return 2
    if not paths:
        print("lcp run: no scenario files given", file=sys.stderr)
        return 2
    try:
        args.preset = build.resolve(args.preset, "lcp run")
    except build.BuildError as e:
        print(e, file=sys.stderr)
        return 1
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    plots = None if args.no_plots else str(out)
    if args.realtime and args.transport != "socketcan":
        print("lcp run: --realtime needs --transport socketcan", file=sys.stderr)
        return 2
    if args.solution and len(paths) != 1:
        print("lcp run: --solution needs exactly one CommonRoad file", file=sys.stderr)
        return 2
    if not key_ok("lcp run", args.secoc_key):
        return 2
    jobs = [(str(p), args.transport, args.iface, args.preset, plots, args.realtime, load, args.solution,
             args.secoc_key, str(out)) for p in paths]
    results: list[dict[str, Any]] = []
    parallel = args.transport == "stream" and args.jobs > 1 and len(jobs) > 1
    bar = tqdm(total=len(jobs), desc="scenarios", unit="run", file=sys.stderr, disable=len(jobs) < 2)
    try:
        if parallel:
            with ProcessPoolExecutor(max_workers=args.jobs) as ex:
                futs = {ex.submit(_worker, j): j for j in jobs}
                for f in as_completed(futs):
                    results.append(f.result())
                    bar.update(1)
        else:
            for j in jobs:
                results.append(_worker(j))
                bar.update(1)
    except (loop.LoopError, SecocError) as e:
        print(f"lcp run: {e}", file=sys.stderr)
        return 1
    finally:
        bar.close()
    results.sort(key=lambda m: m["scenario"])
    for m in results:
        (out / f"{m['scenario']}.json").write_text(jsonio.dumps(m, indent=2))
    print(evaluate.table(results))
    for m in results:
        if m.get("bus"):
            print(f"  {m['scenario']}: bus: " + ", ".join(f"{k} x{v}" for k, v in sorted(m["bus"].items())))
    failed = [m for m in results if not m["passed"]]
    for m in failed:
        bad = [c for c in m["criteria"] if not c["ok"]]
        print(f"  {m['scenario']}: " + "; ".join(f"{c['criterion']}: {c['detail']}" for c in bad))
    print(f"{len(results) - len(failed)} passed, {len(failed)} failed  (results in {out})")
    return 1 if failed else 0


def add_parser(sub) -> None:
    p = sub.add_parser("run", help="run scenario files in closed loop against lcp-ecu and evaluate them",
                       description="Run scenarios (lcp YAML files or folders of them, OpenSCENARIO .xosc, CommonRoad .xml; "
                       "see docs/scenario-formats.md) in closed loop against lcp-ecu, "
                       "over the stream transport (lcp-ecu on pipes, parallel) or SocketCAN (one ECU on IFACE). "
                       "Writes <scenario>.json metrics, PNG plots, and the run itself (<scenario>.mcap for Foxglove, "
                       "<scenario>.candump.log, <scenario>.csv per tick; docs/visualisation.md) to --out; "
                       "exit 1 if any fails its criteria.",
                       epilog=evaluate.LEGEND)
    p.add_argument("paths", nargs="+", help="scenario files (lcp .yaml, OpenSCENARIO .xosc, CommonRoad .xml) "
                   "or folders of .yaml files")
    p.add_argument("--host", default=None, help="OpenSCENARIO: the host entity (default the one named Ego or hero); "
                   "CommonRoad: the recorded obstacle id that the host replaces (default the planning problem)")
    p.add_argument("--request", choices=["left", "right"], default=None,
                   help="CommonRoad: the driver's request (default from the goal lanelet beside the start)")
    p.add_argument("--solution", default=None, metavar="FILE",
                   help="CommonRoad: write the host trajectory as a CommonRoad solution file")
    p.add_argument("--transport", choices=["stream", "socketcan"], default="stream")
    p.add_argument("--iface", default="vcan0", help="SocketCAN interface (default vcan0)")
    p.add_argument("-j", "--jobs", type=int, default=os.cpu_count() or 1,
                   help=f"parallel runs over the stream transport (default: the core count, {os.cpu_count() or 1})")
    p.add_argument("--out", default=str(ROOT / "out" / "runs"), help="results folder (default out/runs)")
    p.add_argument("--no-plots", action="store_true", help="skip the PNG plots")
    build.add_preset_argument(p)
    p.add_argument("--realtime", action="store_true", help="pace the ticks at wall-clock time (socketcan only)")
    add_secoc_argument(p)
    p.set_defaults(func=main)
