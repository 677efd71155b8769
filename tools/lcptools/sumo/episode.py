# SPDX-License-Identifier: Apache-2.0
"""One episode as a job: a picklable description, run in a process of its own.

libsumo holds one simulation per process, so every episode runs in a fresh worker
process (a spawned process pool with one task per child, or a Ray task with
max_calls=1); `run_job` is the function those workers call.
(concurrent.futures' max_tasks_per_child lost results in long campaigns on Python 3.11
here; multiprocessing.Pool's maxtasksperchild does not.)
"""

from __future__ import annotations

import json
import multiprocessing
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any, Iterator

import can

from lcptools import jsonio
from lcptools.paths import ROOT, ecu_binary

#: netconvert's output is cached here, shared by every worker and run.
NET_CACHE = ROOT / "build" / "sumo-cache"


@dataclass(frozen=True)
class Job:
    world: str  # world file
    seed: int
    driver: str = "lcp"  # lcp | sumo
    overrides: dict[str, Any] = field(default_factory=dict)
    transport: str = "stream"
    #: How the stream transport reaches lcp-ecu: "inproc" (its core in this process,
    #: lcptools.inproc), "binary" or "candump" (lcp-ecu as a process on pipes, its
    #: binary records or candump -l lines). The episode is the same on all three.
    lockstep: str = "inproc"
    iface: str = "vcan0"
    preset: str = "dev"
    out: str | None = None  # folder for JSON and plots, or None
    plots: bool = False
    keep_rows: bool = True
    secoc_key: str | None = None  # key file: authenticated inputs (docs/secoc.md)
    #: Write the episode's MCAP, candump log and per-tick CSV to out.
    artifacts: bool = True
    #: The RSS judge's parameters (lcptools.sumo.rss.RssParams; None: its defaults).
    rss: Any = None
    #: lcp-ecu records its planner inputs to this file (--record-inputs, docs/recorded-inputs.md).
    record_inputs: str | None = None

    @property
    def key(self) -> str:
        over = ",".join(f"{k}={v}" for k, v in sorted(self.overrides.items()))
        return f"{Path(self.world).stem}|{over}|{self.seed}|{self.driver}" + ("|secoc" if self.secoc_key else "")


class _SocketcanEcu:
    """lcp-ecu on a SocketCAN interface, behind the bus interface the bridge uses."""

    def __init__(self, iface: str, cfg: Path | None, preset: str, extra: list[str] | None = None) -> None:
        from lcptools.runcmd import ecu_on_iface

        self._cm = ecu_on_iface(iface, cfg, preset, extra=extra)
        self._cm.__enter__()
        try:
            self._bus = can.Bus(interface="socketcan", channel=iface, receive_own_messages=False)
        except BaseException:
            self._cm.__exit__(None, None, None)
            raise

    def send(self, msg: can.Message, timeout: float | None = None) -> None:
        self._bus.send(msg, timeout=timeout)

    def recv(self, timeout: float | None = None) -> can.Message | None:
        return self._bus.recv(timeout=timeout)

    def shutdown(self) -> None:
        try:
            self._bus.shutdown()
        finally:
            self._cm.__exit__(None, None, None)


def run_job(job: Job) -> dict[str, Any]:
    """Run one episode and return its metrics (plus the files written)."""
    from lcptools import inproc
    from lcptools.streambus import StreamBus
    from lcptools.sumo import bridge, metrics, worldfile

    from lcptools.record import RecordingBus

    world = worldfile.load(job.world, job.overrides)
    recorded: list[RecordingBus] = []

    extra = ["--record-inputs", job.record_inputs] if job.record_inputs else []

    def factory(cfg: Path | None) -> Any:
        inner: Any
        if job.transport == "socketcan":
            inner = _SocketcanEcu(job.iface, cfg, job.preset, extra)
        elif job.lockstep == "inproc" and not extra and inproc.library(job.preset).exists():
            # the in-process core takes no command line: a recording runs lcp-ecu itself
            inner = inproc.InprocBus(preset=job.preset, config=cfg)
        else:
            inner = StreamBus(ecu=ecu_binary(job.preset), config=cfg, ecu_args=extra,
                              binary=job.lockstep == "binary")
        if job.out is None or not job.artifacts:
            return inner  # nothing is written: no frame log to keep
        recorded.append(RecordingBus(inner))
        return recorded[-1]

    ep = bridge.run_episode(world, job.seed, driver=job.driver, bus_factory=factory, cache=NET_CACHE,
                            transport=job.transport, keep_rows=True, secoc_key=job.secoc_key)
    m = metrics.episode_metrics(ep, job.rss)
    m["key"] = job.key
    m["overrides"] = dict(job.overrides)
    if job.out is not None:
        out = Path(job.out)
        out.mkdir(parents=True, exist_ok=True)
        stem = f"{world.name}_s{job.seed}_{job.driver}"
        if job.plots:
            from lcptools.sumo.plots import plot_episode

            m["plots"] = [str(p) for p in plot_episode(ep, out, stem)]
        if job.artifacts:
            from lcptools.mcap_writer import sumo_geometry, write_artifacts

            hs = world.host
            m["artifacts"] = write_artifacts(out, stem, recorded[0].frames if recorded else [], ep.rows,
                                             sumo_geometry(world), (hs.length_m, hs.width_m))
        (out / f"{stem}.json").write_text(jsonio.dumps(m, indent=2))
    return m


def job_dict(job: Job) -> dict[str, Any]:
    return asdict(job)


def run_all(jobs: list[Job], workers: int) -> Iterator[dict[str, Any]]:
    """Run jobs in spawned worker processes, one episode per process (libsumo holds one
    simulation per process: multiprocessing.Pool with maxtasksperchild=1); results in
    completion order. A worker's exception is raised here."""
    if not jobs:
        return
    ctx = multiprocessing.get_context("spawn")
    with ctx.Pool(processes=max(1, min(workers, len(jobs))), maxtasksperchild=1) as p:
        yield from p.imap_unordered(run_job, jobs, chunksize=1)
