# SPDX-License-Identifier: Apache-2.0
"""`lcp sumo`: lcp-ecu as the host in SUMO traffic, side by side with SUMO's own driver."""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any

import yaml
from tqdm import tqdm

from lcptools import build, jsonio
from lcptools.paths import ROOT
from lcptools.secoc import add_secoc_argument, key_ok


def parse_sets(items: list[str]) -> dict[str, Any]:
    """`--set key.path=value` overrides (values read as YAML: numbers, words, lists)."""
    out: dict[str, Any] = {}
    for it in items:
        if "=" not in it:
            raise ValueError(f"--set {it}: expected KEY=VALUE (e.g. traffic.flow_vph_per_lane=2000)")
        k, v = it.split("=", 1)
        out[k.strip()] = yaml.safe_load(v)
    return out


def main(args: Any) -> int:
    from lcptools.sumo import episode, metrics, worldfile

    try:
        overrides = parse_sets(args.set or [])
        world = worldfile.load(args.world, overrides)
    except (ValueError, worldfile.WorldError) as e:
        print(f"lcp sumo: {e}", file=sys.stderr)
        return 2
    drivers = ["lcp", "sumo"] if args.driver == "both" else [args.driver]
    if not key_ok("lcp sumo", args.secoc_key):
        return 2
    if "lcp" in drivers:
        try:
            args.preset = build.resolve(args.preset, "lcp sumo")
        except build.BuildError as e:
            print(e, file=sys.stderr)
            return 1
    out = Path(args.out)
    if args.record_inputs:
        Path(args.record_inputs).resolve().parent.mkdir(parents=True, exist_ok=True)
    jobs = [episode.Job(world=str(args.world), seed=args.seed, driver=d, overrides=overrides,
                        transport=args.transport, lockstep=args.lockstep, iface=args.iface, preset=args.preset,
                        out=str(out),
                        plots=not args.no_plots, secoc_key=args.secoc_key,
                        record_inputs=str(Path(args.record_inputs).resolve()) if args.record_inputs and d == "lcp"
                        else None) for d in drivers]
    results: list[dict[str, Any]] = []
    bar = tqdm(total=len(jobs), desc=f"{world.name} seed {args.seed}", unit="episode", file=sys.stderr)
    try:
        # SocketCAN: one lcp-ecu on the interface at a time.
        for m in episode.run_all(jobs, 1 if args.transport == "socketcan" else 2):
            results.append(m)
            bar.update(1)
    except Exception as e:  # a worker's error, with its message
        print(f"lcp sumo: {type(e).__name__}: {e}", file=sys.stderr)
        return 1
    finally:
        bar.close()
    results.sort(key=lambda m: drivers.index(m["driver"]))
    summary = out / f"{world.name}_s{args.seed}.json"
    summary.write_text(jsonio.dumps(results, indent=2))
    print(metrics.table(results))
    for m in results:
        extra = []
        if m["collision_list"]:
            extra.append("collisions: " + "; ".join(
                f"t={c['t']} with {c['other']} ({c['collider']} the collider, {c['segment']}/{c['behaviour']}/"
                f"{c['reason']})" for c in m["collision_list"]))
        if m["abort_reasons"]:
            extra.append("aborts: " + ", ".join(f"{k} x{v}" for k, v in m["abort_reasons"].items()))
        if m["cancel_reasons"]:
            extra.append("cancels: " + ", ".join(f"{k} x{v}" for k, v in m["cancel_reasons"].items()))
        if m["placement_err_max_m"] is not None:
            extra.append(f"placement error max {m['placement_err_max_m']} m, rms {m['placement_err_rms_m']} m")
        if extra:
            print(f"  {m['driver']}: " + " | ".join(extra))
    print(f"results in {out} ({summary.name}; plots: {'no' if args.no_plots else 'yes'})")
    lcp = [m for m in results if m["driver"] == "lcp"]
    return 1 if any(m["collisions_by_host"] or m["overrun"] for m in lcp) else 0


def add_parser(sub: Any) -> None:
    p = sub.add_parser(
        "sumo", help="run lcp-ecu as the host in SUMO traffic (and SUMO's own driver as the baseline)",
        description="Co-simulate one seeded episode of a SUMO world file (tools/sumo/*.yaml): lcp-ecu drives "
        "the host over the DBC (stream transport in lockstep, or SocketCAN), one 20 ms tick per SUMO step; "
        "SUMO's own driver drives the same seeded traffic as the baseline. Prints the metrics table, writes "
        "JSON and PNGs to --out. Exit 0 when it ran, 1 when lcp collided (as the collider) or overran a lane "
        "end / missed the exit, or on a runtime error, 2 on a bad world file or option.",
        epilog=__import__("lcptools.sumo.metrics", fromlist=["LEGEND"]).LEGEND)
    p.add_argument("world", help="world file (YAML), e.g. tools/sumo/highway.yaml")
    p.add_argument("--seed", type=int, default=1, help="traffic seed (demand and SUMO's RNG; default 1)")
    p.add_argument("--driver", choices=["lcp", "sumo", "both"], default="both",
                   help="who drives the host (default both: lcp and SUMO's driver on the same traffic)")
    p.add_argument("--transport", choices=["stream", "socketcan"], default="stream",
                   help="stream: lcp-ecu in lockstep, one tick per SUMO step (default; --lockstep says how); "
                   "socketcan: lcp-ecu on --iface")
    p.add_argument("--lockstep", choices=["inproc", "binary", "candump"], default="inproc",
                   help="how the stream transport reaches lcp-ecu: inproc = its core in the episode's process "
                   "(liblcp_ecu_inproc.so beside lcp-ecu; the pipes when that is not built), binary or candump = "
                   "lcp-ecu as a process on pipes with binary records or candump -l lines (default inproc; the "
                   "episode is the same on all three)")
    p.add_argument("--iface", default="vcan0", help="SocketCAN interface (default vcan0)")
    build.add_preset_argument(p)
    p.add_argument("--set", action="append", metavar="KEY=VALUE",
                   help="override a world-file key, e.g. --set traffic.flow_vph_per_lane=2000 (repeatable)")
    p.add_argument("--out", default=str(ROOT / "out" / "sumo"), help="results folder (default out/sumo)")
    p.add_argument("--no-plots", action="store_true", help="skip the PNG plots")
    p.add_argument("--record-inputs", metavar="FILE", default=None,
                   help="lcp-ecu records its planner inputs of the lcp episode to FILE (docs/recorded-inputs.md)")
    add_secoc_argument(p)
    p.set_defaults(func=main)
