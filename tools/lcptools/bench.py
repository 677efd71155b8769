# SPDX-License-Identifier: Apache-2.0
"""`lcp bench`: the figures a planner ECU is judged by, each with how it was measured.

Prints one table and writes it as JSON (out/bench/bench.json). Wall times are
measurements on this (shared, noisy) host, not assertions; instruction counts
(callgrind), sizes and allocation counts are repeatable. --target m4 (or all, the
default) adds instructions per tick of the float and double builds on an emulated
Cortex-M4F (QEMU mps2-an386 with our counting plugin; tools/lcptools/m4.py), and the
float build on planner inputs recorded from dense SUMO episodes, replayed on the M4F and
on its host twin with every output bit compared (tools/lcptools/m4_recorded.py).
"""

from __future__ import annotations

import argparse
import json
import os
import re
import subprocess
import sys
import tempfile
import time
from dataclasses import replace
from pathlib import Path
from typing import Any

from lcptools import jsonio
from lcptools import bus, m4, vm
from lcptools.dbc import bus_load
from lcptools.paths import BUILD, ROOT, VENV_PYTHON

BUDGETS = {
    "tick_max_us_32": 100.0, "heap_allocs_after_start": 0, "stack_bytes": 8192, "state_bytes": 65536,
    "m4f_text_bytes": 96 * 1024, "bus_load": 0.40, "replay_x_realtime": 200.0,
}
SEQS = ["idle", "wait", "adjust", "motion", "abort"]


def _run(argv: list[str], **kw) -> subprocess.CompletedProcess[str]:
    return subprocess.run(argv, cwd=ROOT, capture_output=True, text=True, **kw)


def _build(target: str) -> None:
    presets = ["release", "cortex-m4f"] + (["float", "cortex-m4f-double"] if target in ("m4", "all") else [])
    for preset in presets:
        if _run(["cmake", "--preset", preset, "-Wno-dev"]).returncode or \
                _run(["cmake", "--build", "--preset", preset]).returncode:
            raise SystemExit(f"lcp bench: the {preset} build failed (cmake --build --preset {preset})")


def _bench_tick(*args: str) -> list[dict[str, Any]]:
    exe = BUILD / "release" / "test" / "bench_tick"
    r = _run([str(exe), *args])
    if r.returncode:
        raise SystemExit(f"lcp bench: bench_tick failed: {r.stderr}")
    return [json.loads(ln) for ln in r.stdout.splitlines() if ln.startswith("{")]


def tick_times(ticks: int) -> dict[str, Any]:
    rows = []
    for n in (0, 8, 16):
        rows += _bench_tick("--objects", str(n), "--ticks", str(ticks))
    rows += _bench_tick("--objects", "32", "--ticks", str(ticks), "--repeat", "3")
    base = _bench_tick("--objects", "32", "--ticks", str(ticks), "--baseline")
    stack = _bench_tick("--objects", "32", "--ticks", "1000", "--stack")
    return {"rows": rows, "baseline": base, "stack": stack}


def callgrind(seq: str, ticks: int = 1000) -> float | None:
    """Instructions per lcp_planner_tick call (callgrind, collection only inside the tick)."""
    exe = BUILD / "release" / "test" / "bench_tick"
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "cg.out"
        r = _run(["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}", "--toggle-collect=lcp_planner_tick",
                  str(exe), "--objects", "32", "--ticks", str(ticks), "--seq", seq])
        if r.returncode or not out.exists():
            return None
        total = None
        for line in out.read_text().splitlines():
            if line.startswith("totals:") or line.startswith("summary:"):
                total = int(line.split()[1])
        rows = [json.loads(ln) for ln in r.stdout.splitlines() if ln.startswith("{")]
        if total is None or not rows:
            return None
        return total / rows[0]["total_ticks"]


def _trace(path: Path, ticks: int, n_objects: int) -> None:
    """An open-loop input trace: host at 25 m/s, a right-change request, n objects."""
    from lcptools.frames import FrameSource, Host, Obj, Request

    src = FrameSource()
    lines = []
    objs = [Obj(i + 1, -80.0 + 160.0 * i / max(n_objects - 1, 1), -3.5 * ((i % 3) - 1), rel_vs=(i % 5) - 2.0)
            for i in range(n_objects)]
    for k in range(ticks):
        for fid, data in src.tick_frames(k, Host(), Request(direction=2 if k >= 10 else 0), objs):
            lines.append(f"({k // 50:010d}.{(k % 50) * 20000:06d}) vcan0 {fid:03X}#{data.hex().upper()}")
    path.write_text("\n".join(lines) + "\n")


def heap_after_start() -> dict[str, Any]:
    """Allocations of lcp-ecu for a 400-tick and a 1600-tick stream: the difference is what
    it allocates after start-up (valgrind memcheck's heap summary)."""
    exe = BUILD / "release" / "firmware_sim" / "lcp-ecu"
    counts: dict[int, int | None] = {}
    with tempfile.TemporaryDirectory() as tmp:
        for ticks in (400, 1600):
            f = Path(tmp) / f"in{ticks}.log"
            _trace(f, ticks, 8)
            r = _run(["valgrind", "--tool=memcheck", str(exe), "--stream", str(f), "--out", os.devnull])
            m = re.search(r"total heap usage: ([\d,]+) allocs", r.stderr)
            counts[ticks] = int(m.group(1).replace(",", "")) if m else None
    nm = _run(["nm", "-u", str(BUILD / "release" / "lib" / "liblcp.a")]).stdout
    alloc_syms = sorted({s for s in re.findall(r"\bU (\S+)", nm)
                         if s.split("@")[0] in {"malloc", "calloc", "realloc", "free", "_Znwm", "_Znam", "_ZdlPv"}})
    delta = None if None in counts.values() else counts[1600] - counts[400]  # type: ignore[operator]
    return {"allocs_400_ticks": counts[400], "allocs_1600_ticks": counts[1600], "after_start": delta,
            "lib_allocator_symbols": alloc_syms}


def replay_native() -> dict[str, Any]:
    """Simulated seconds per wall second over the stream transport, 60 s: a trace with 32
    objects replayed by lcp-ecu alone, and the closed-loop simulator driving lcp-ecu."""
    from lcptools import loop, scenario
    from lcptools.streambus import StreamBus

    exe = BUILD / "release" / "firmware_sim" / "lcp-ecu"
    with tempfile.TemporaryDirectory() as tmp:
        f = Path(tmp) / "in.log"
        _trace(f, 3000, 32)
        t0 = time.monotonic()
        r = _run([str(exe), "--stream", str(f), "--out", os.devnull])
        wall = time.monotonic() - t0
    trace_x = 60.0 / wall if r.returncode == 0 else None
    sc = scenario.load(ROOT / "tools" / "scenarios" / "fig12a_wait.yaml")
    sc = replace(sc, duration_s=60.0)
    b = StreamBus(ecu=exe)
    try:
        run = loop.run(sc, b, transport="stream")
    finally:
        b.shutdown()
    return {"trace_replay_x": trace_x, "trace_wall_s": wall, "closed_loop_x": 60.0 / run.wall_s,
            "closed_loop_wall_s": run.wall_s}


def vcan_figures(timeout_s: float) -> dict[str, Any]:
    out = BUILD / "bench-vcan.json"
    out.unlink(missing_ok=True)
    cmd = [str(VENV_PYTHON), "-m", "lcptools.bench_vcan", "--out", str(out)]
    emulated = not bus.kernel_has_can()
    try:
        if emulated:
            rc = vm.run(cmd, timeout_s=timeout_s, cwd=ROOT)
        else:
            ok, msg = bus.bus_up("vcan0")
            if not ok:
                return {"error": msg}
            rc = subprocess.run(cmd, cwd=ROOT).returncode
    except vm.VmError as e:
        return {"error": str(e)}
    if rc != 0 or not out.exists():
        return {"error": f"bench_vcan exited {rc}"}
    d = json.loads(out.read_text())
    d["emulated"] = emulated
    return d


def cosim_speed() -> dict[str, Any]:
    """Co-simulation speed: lcp-ecu in SUMO traffic, 3 lanes at 2000 veh/h/lane, 40 s.
    One episode alone (its worker process and lcp-ecu's), then six in parallel on the two
    cores (one episode per core at a time, seeds 2-7): x real time of each episode (its
    simulated time over the wall time of its loop; median and worst reported, this shared
    host's speed varies), and simulated seconds per wall second per core over the whole
    batch (process start, SUMO start and network included)."""
    from lcptools.sumo.episode import Job, run_all

    world = str(ROOT / "tools" / "sumo" / "highway.yaml")
    over = {"traffic.flow_vph_per_lane": 2000, "duration_s": 40}
    out: dict[str, Any] = {}
    m = next(run_all([Job(world=world, seed=1, driver="lcp", overrides=over, preset="release")], 1))
    out["lcp_alone_x"] = m["x_real_time"]
    out["lcp_sumo_share"] = m["sumo_share"]
    out["lcp_ecu_share"] = m["ecu_share"]
    out["sumo_driver_alone_x"] = next(run_all([Job(world=world, seed=1, driver="sumo", overrides=over)], 1))["x_real_time"]
    t0 = time.monotonic()
    ms = list(run_all([Job(world=world, seed=s, driver="lcp", overrides=over, preset="release")
                       for s in range(2, 8)], 2))
    wall = time.monotonic() - t0
    each = sorted(m["x_real_time"] for m in ms)
    out["lcp_parallel_x_each"] = each
    out["lcp_per_episode_x_median"] = each[len(each) // 2]
    out["lcp_per_episode_x_min"] = each[0]
    out["lcp_parallel_per_core_x"] = sum(m["sim_s"] for m in ms) / wall / 2.0
    return out


#: lcp's episodes must reach this share of the speed of SUMO's own driver on the same traffic.
COSIM_RATIO_MIN = 0.8


def cosim_vs_sumo(seeds: tuple[int, ...] = (1, 2, 3, 4, 5, 6)) -> dict[str, Any]:
    """lcp against SUMO's own driver on the same traffic (3 lanes at 2000 veh/h/lane, 40 s,
    the same seeds): one episode at a time in its own worker process, lcp and SUMO's driver
    interleaved (lcp first on even rounds, SUMO first on odd ones, so a change of this
    shared host's load hits both alike). Real-time factor = simulated seconds / wall
    seconds of the episodes' loops, summed per driver; the same over the loops' CPU time
    (the thread's own time: what other processes on a shared host take is not in it,
    what the episode's own work costs is); lcp runs with the default lockstep (lcp-ecu's
    core in-process), release build."""
    from lcptools.sumo.episode import Job, run_all

    world = str(ROOT / "tools" / "sumo" / "highway.yaml")
    over = {"traffic.flow_vph_per_lane": 2000, "duration_s": 40}
    sim = {"lcp": 0.0, "sumo": 0.0}
    wall = {"lcp": 0.0, "sumo": 0.0}
    cpu = {"lcp": 0.0, "sumo": 0.0}
    each: dict[str, list[float]] = {"lcp": [], "sumo": []}
    for i, seed in enumerate(seeds):
        for drv in (("lcp", "sumo") if i % 2 == 0 else ("sumo", "lcp")):
            job = Job(world=world, seed=seed, driver=drv, overrides=over, preset="release", out=None, artifacts=False)
            m = next(run_all([job], 1))
            sim[drv] += m["sim_s"]
            wall[drv] += m["wall_s"]
            cpu[drv] += m["cpu_s"]
            each[drv].append(m["x_real_time"])
    lcp_x, sumo_x = sim["lcp"] / wall["lcp"], sim["sumo"] / wall["sumo"]
    lcp_c, sumo_c = sim["lcp"] / cpu["lcp"], sim["sumo"] / cpu["sumo"]
    return {"lcp_x_rt": round(lcp_x, 2), "sumo_x_rt": round(sumo_x, 2), "lcp_over_sumo": round(lcp_x / sumo_x, 3),
            "lcp_x_rt_cpu": round(lcp_c, 2), "sumo_x_rt_cpu": round(sumo_c, 2),
            "lcp_over_sumo_cpu": round(lcp_c / sumo_c, 3),
            "x_rt_each": each, "seeds": list(seeds), "lockstep": "inproc"}


def fmt(x: Any, nd: int = 1) -> str:
    if x is None:
        return "-"
    return f"{x:.{nd}f}" if isinstance(x, float) else str(x)


def m4_figures(ticks: int, double_ticks: int, episodes: int = 0, rerecord: bool = False) -> dict[str, Any]:
    """Instructions per tick on the emulated Cortex-M4F, float and double, with the
    counting method's check against callgrind and the library's size per real type;
    with episodes > 0, the float build on the inputs recorded from that many dense SUMO
    episodes per family (m4_recorded.py)."""
    from tqdm import tqdm

    res: dict[str, Any] = {"ticks": {"float": ticks, "double": double_ticks}, "cpi": m4.CPI,
                           "clock_mhz": m4.CLOCK_MHZ, "rows": {}}
    for real in ("float", "double"):
        with tqdm(total=len(m4.SEQS), desc=f"M4F {real}", unit="sequence", file=sys.stderr) as bar:
            res["rows"][real] = m4.measure(real, ticks=res["ticks"][real], progress=lambda k, n: bar.update(1))
        res[f"summary_{real}"] = m4.summary(res["rows"][real])
        res[f"size_{real}"] = m4.lib_size(real)
        res[f"footprint_{real}"] = m4.footprint(real)
    res["counting_check"] = m4.counting_check()
    if episodes > 0:
        from lcptools import m4_recorded

        n = len(m4_recorded.episodes(episodes))
        with tqdm(total=n, desc="recording dense SUMO episodes", unit="episode", file=sys.stderr) as bar:
            paths = m4_recorded.record(episodes, force=rerecord, progress=lambda k, n: bar.update(k - bar.n))
        with tqdm(total=n, desc="M4F float on recorded inputs", unit="episode", file=sys.stderr) as bar:
            rec = m4_recorded.measure(paths, progress=lambda k, n: bar.update(1))
        res["recorded"] = rec.pop("rows")
        res["recorded_summary"] = rec
    return res


def main(args) -> int:
    t_start = time.monotonic()
    target = args.target
    print("lcp bench: building " + ("release, float, cortex-m4f, cortex-m4f-double" if target != "host"
                                    else "release and cortex-m4f"), file=sys.stderr)
    _build(target)
    res: dict[str, Any] = {"host": os.uname().nodename, "date": time.strftime("%Y-%m-%d %H:%M:%S")}
    if target in ("m4", "all"):
        print("lcp bench: instructions per tick on the emulated Cortex-M4F (QEMU mps2-an386 + counting plugin)",
              file=sys.stderr)
        try:
            res["m4"] = m4_figures(args.m4_ticks, args.m4_double_ticks, args.m4_episodes, args.m4_rerecord)
        except m4.M4Error as e:
            res["m4"] = {"error": str(e)}
        if target == "m4":
            return _finish(args, res, t_start)
    print("lcp bench: tick times (bench_tick)", file=sys.stderr)
    res["tick"] = tick_times(args.ticks)
    print("lcp bench: instructions per tick (callgrind)", file=sys.stderr)
    res["instructions_per_tick"] = {s: callgrind(s) for s in ("idle", "adjust", "motion")}
    print("lcp bench: heap (valgrind memcheck), size, bus load, replay speed", file=sys.stderr)
    res["heap"] = heap_after_start()
    res["m4f_size"] = m4.lib_size("float")
    res["bus_load"] = {"nominal": bus_load(False), "worst_case_stuffing": bus_load(True)}
    res["replay"] = replay_native()
    if not args.no_sumo:
        print("lcp bench: co-simulation speed in SUMO traffic (3 lanes, 2000 veh/h/lane)", file=sys.stderr)
        res["cosim"] = cosim_speed()
        print("lcp bench: co-simulation against SUMO's own driver on the same traffic, interleaved", file=sys.stderr)
        res["cosim"].update(cosim_vs_sumo())
    if not args.no_vcan:
        print("lcp bench: latency and closed loop over vcan0", file=sys.stderr)
        res["vcan"] = vcan_figures(args.vm_timeout)
    return _finish(args, res, t_start)


def _finish(args, res: dict[str, Any], t_start: float) -> int:
    res["wall_s"] = time.monotonic() - t_start
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "bench.json").write_text(jsonio.dumps(res, indent=2))
    print(report(res))
    print(f"\n(written to {out / 'bench.json'}; {res['wall_s']:.0f} s)")
    return 0


def report_m4(m: dict[str, Any]) -> str:
    if "error" in m:
        return f"Emulated Cortex-M4F: not measured: {m['error']}"
    L = [f"Instructions per planner tick on the emulated Cortex-M4F (QEMU mps2-an386, -Os, our TCG plugin counting "
         f"every guest instruction between markers around lcp_planner_tick; the first {m['ticks']['float']} (float) / "
         f"{m['ticks']['double']} (double) ticks of each sequence's segment; ms = max instructions x {m['cpi']} cycles/instruction (assumed) / {m['clock_mhz']:.0f} MHz)"]
    L.append(m4.table(m["rows"]))
    cc = m["counting_check"]
    L.append(f"counting check: plugin under qemu-x86_64 vs callgrind on the host twin ({cc['seq']}, {cc['objects']} objects, "
             f"{cc['ticks']} ticks): {cc['plugin']} vs {cc['callgrind']} instructions ({cc['rel_diff']:+.4%})")
    sf, sd = m["summary_float"], m["summary_double"]
    zf, zd = m["size_float"], m["size_double"]

    def ok(good: bool) -> str:
        return "met" if good else "MISSED"

    L.append(f"{'figure (32 objects)':<40} {'float':>12} {'double':>12} {'budget (float)':>15}")
    L.append(f"{'worst tick [instructions]':<40} {sf['worst_insns']:>12} {sd['worst_insns']:>12} "
             f"{'<= 1.34 M':>15}  {ok(sf['worst_insns'] <= m4.BUDGET_WORST_INSNS)} ({sf['worst_seq']})")
    L.append(f"{'idle median [instructions]':<40} {sf['idle_median_insns']:>12} {sd['idle_median_insns']:>12} "
             f"{'<= 0.27 M':>15}  {ok(sf['idle_median_insns'] <= m4.BUDGET_IDLE_MEDIAN_INSNS)}")
    L.append(f"{'stack per tick, all counts [B]':<40} {sf['stack_bytes']:>12} {sd['stack_bytes']:>12} "
             f"{'<= 8192':>15}  {ok(sf['stack_bytes'] <= m4.BUDGET_STACK_BYTES)}")
    L.append(f"{'lib/ .text [B]':<40} {zf['text']:>12} {zd['text']:>12} {'<= 98304':>15}  "
             f"{ok(zf['text'] <= m4.BUDGET_TEXT_BYTES)}")
    ff, fd = m.get("footprint_float"), m.get("footprint_double")
    if ff and fd:
        L.append(f"{'planner linked, .text [B]':<40} {ff['text']:>12} {fd['text']:>12} {'<= 98304':>15}  "
                 f"{ok(ff['text'] <= m4.BUDGET_TEXT_BYTES)} (public API only, --gc-sections; float: "
                 + ", ".join(f"{k} {v}" for k, v in ff["by_archive"].items()) + ")")
        L.append(f"{'soft-float double routines linked':<40} {len(ff['soft_double']):>12} {len(fd['soft_double']):>12} "
                 f"{'0 (float)':>15}  {ok(not ff['soft_double'])}")
    L.append(f"{'lib/ .data + .bss [B]':<40} {zf['data'] + zf['bss']:>12} {zd['data'] + zd['bss']:>12} {'0':>15}  "
             f"{ok(zf['data'] + zf['bss'] == 0)}")
    if "recorded" in m:
        from lcptools import m4_recorded

        L.append(f"\nFloat build on planner inputs recorded from dense SUMO episodes ({m['recorded_summary']['flow_vph_per_lane']} "
                 f"veh/h/lane; lcp-ecu --record-inputs), replayed on the emulated M4F and on its host twin:")
        L.append(m4_recorded.table({"rows": m["recorded"], **m["recorded_summary"]}))
    return "\n".join(L)


def report(res: dict[str, Any]) -> str:
    L = []
    if "m4" in res:
        L.append(report_m4(res["m4"]))
        L.append("")
    if "tick" not in res:
        return "\n".join(L)
    t = res["tick"]
    L.append("Tick time of lcp_planner_tick (release, this host, CLOCK_MONOTONIC around each call;")
    L.append(f"sequences: closed-loop episodes repeated until the given segment has its ticks)")
    L.append(f"{'sequence':<9} {'obj':>3} {'ticks':>6} {'median us':>9} {'p99 us':>8} {'max us':>8} {'cand/tick':>9}"
             f" {'filtered max':>12}")
    for r in t["rows"]:
        fm = f"{r['filtered_max_us']:>12.2f}" if r.get("repeat", 1) > 1 else f"{'':>12}"
        L.append(f"{r['seq']:<9} {r['objects']:>3} {r['ticks']:>6} {r['median_us']:>9.2f} {r['p99_us']:>8.2f} "
                 f"{r['max_us']:>8.2f} {r['candidates_per_tick']:>9.1f} {fm}")
    L.append("baseline (32 objects, full_enumeration: no category gating, no cost-ordered early stop):")
    rows32 = {r["seq"]: r for r in t["rows"] if r["objects"] == 32}
    for b in t["baseline"]:
        d = rows32.get(b["seq"])
        ratio = b["median_us"] / d["median_us"] if d and d["median_us"] > 0 else None
        L.append(f"{b['seq']:<9} {b['objects']:>3} {b['ticks']:>6} {b['median_us']:>9.2f} {b['p99_us']:>8.2f} "
                 f"{b['max_us']:>8.2f} {b['candidates_per_tick']:>9.1f}   median x{fmt(ratio)} vs gated")
    ipt = res["instructions_per_tick"]
    L.append("Instructions per tick (valgrind callgrind, --toggle-collect=lcp_planner_tick, 32 objects): " +
             ", ".join(f"{k} {fmt(v, 0)}" for k, v in ipt.items()))
    stack = max(r["stack_bytes"] for r in t["stack"])
    state = t["stack"][0]["sizeof_planner"]
    h = res["heap"]
    sz = res["m4f_size"]
    bl = res["bus_load"]
    rp = res["replay"]
    max32 = max(r["max_us"] for r in t["rows"] if r["objects"] == 32)
    max32_filtered = max(r["filtered_max_us"] for r in t["rows"] if r["objects"] == 32)
    L.append("")
    L.append(f"{'figure':<46} {'value':>14} {'budget':>10}  how")
    rows = [
        ("tick max, 32 objects [us]", fmt(max32, 1), "<= 100", "max over all sequences above (wall time)"),
        ("tick max, 32 objects, noise filtered [us]", fmt(max32_filtered, 1), "<= 100",
         "3 identical runs: max over ticks of each tick's fastest run (bench_tick --repeat 3)"),
        ("heap allocations after start-up", fmt(h["after_start"]), "0",
         f"valgrind memcheck, lcp-ecu --stream 1600 vs 400 ticks ({h['allocs_1600_ticks']} vs {h['allocs_400_ticks']})"),
        ("lib/ allocator symbols", ",".join(h["lib_allocator_symbols"]) or "none", "none", "nm -u liblcp.a"),
        ("stack per tick [B]", str(stack), "<= 8192", "painted thread stack, depth below the caller"),
        ("sizeof(lcp_planner_t) [B]", str(state), "<= 65536", "sizeof"),
        ("lib/ text, Cortex-M4F [B]", str(sz["text"]), "<= 98304", f"arm-none-eabi-size (data {sz['data']}, bss {sz['bss']})"),
        ("bus load, 500 kbit/s, 32 objects", f"{bl['nominal']:.1%} / {bl['worst_case_stuffing']:.1%}", "<= 40%",
         "DBC cycle times; nominal / worst-case stuffing"),
        ("trace replay, stream [x real time]", fmt(rp["trace_replay_x"], 0), ">= 200", "lcp-ecu --stream, 60 s, 32 objects"),
        ("closed loop, stream [x real time]", fmt(rp["closed_loop_x"], 0), "-", "simulator + lcp-ecu on pipes, 60 s"),
    ]
    cs = res.get("cosim")
    if cs:
        rows.append(("co-simulation in SUMO, per episode per core [x real time]",
                     f"{cs['lcp_per_episode_x_median']:.1f} (worst {cs['lcp_per_episode_x_min']:.1f})", ">= 10",
                     "3 lanes x 2000 veh/h, 40 s; 6 episodes, one per core at a time: median (worst)"))
        rows.append(("co-simulation, one episode alone [x real time]", fmt(cs["lcp_alone_x"], 1), "-",
                     f"SUMO {cs['lcp_sumo_share']:.0%} / lcp-ecu answers {cs['lcp_ecu_share']:.0%} of the wall time"))
        rows.append(("co-simulation, batch throughput [x real time per core]", fmt(cs["lcp_parallel_per_core_x"], 1),
                     "-", "the 6 episodes: simulated s / wall s / 2, process and SUMO start included"))
        rows.append(("SUMO's driver alone [x real time]", fmt(cs["sumo_driver_alone_x"], 1), "-", "same traffic, no lcp-ecu"))
        if "lcp_x_rt" in cs:
            ok = "met" if cs["lcp_over_sumo"] >= COSIM_RATIO_MIN else "MISSED"
            rows.append(("co-simulation lcp / SUMO's driver [x real time]",
                         f"{cs['lcp_x_rt']:.1f} / {cs['sumo_x_rt']:.1f} = {cs['lcp_over_sumo']:.2f}",
                         f">= {COSIM_RATIO_MIN}", f"{ok}; same traffic, seeds {cs['seeds']}, interleaved, "
                         "one episode at a time"))
            if "lcp_x_rt_cpu" in cs:
                ok = "met" if cs["lcp_over_sumo_cpu"] >= COSIM_RATIO_MIN else "MISSED"
                rows.append(("the same over the loops' CPU time [x real time]",
                             f"{cs['lcp_x_rt_cpu']:.1f} / {cs['sumo_x_rt_cpu']:.1f} = {cs['lcp_over_sumo_cpu']:.2f}",
                             f">= {COSIM_RATIO_MIN}", f"{ok}; the thread's own time (other processes' load left out)"))
    v = res.get("vcan")
    if v and "error" not in v:
        mark = " (emulated VM)" if v.get("emulated") else ""
        rows.append(("sync-to-command latency vcan0 p50/p99 [us]", f"{v['latency_p50_us']:.0f} / {v['latency_p99_us']:.0f}",
                     "-", f"python-can, {v['latency_samples']} ticks{mark}"))
        rows.append(("closed loop over vcan0 [x real time]", fmt(v["closed_loop_x"], 1), "-", f"20 s scenario{mark}"))
    elif v:
        rows.append(("vcan0 figures", "-", "-", v["error"]))
    for r in rows:
        L.append(f"{r[0]:<46} {r[1]:>14} {r[2]:>10}  {r[3]}")
    return "\n".join(L)


def add_parser(sub) -> None:
    p = sub.add_parser("bench", help="benchmarks: tick time, instructions, heap, stack, size, bus load, replay speed",
                       description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--target", choices=("host", "m4", "all"), default="all",
                   help="host figures, the emulated Cortex-M4F (QEMU mps2-an386), or both (default)")
    p.add_argument("--ticks", type=int, default=10000, help="measured ticks per sequence on the host (default 10000)")
    p.add_argument("--m4-ticks", type=int, default=1000,
                   help="measured ticks per sequence and object count on the emulated M4F, float (default 1000)")
    p.add_argument("--m4-double-ticks", type=int, default=250,
                   help="the same for the double build, ~16x the instructions (default 250)")
    p.add_argument("--m4-episodes", type=int, default=10,
                   help="dense SUMO episodes per family (left, right, lane drop; 2000 veh/h/lane) whose recorded "
                   "inputs the float build replays on the emulated M4F (bench.json m4.recorded; default 10: 30 "
                   "episodes, 65,000 ticks; 0 skips)")
    p.add_argument("--m4-rerecord", action="store_true",
                   help="record the episodes again (default: reuse build/m4-recordings when made from the same "
                   "lcp-ecu, world files and episode list)")
    p.add_argument("--out", default=str(ROOT / "out" / "bench"))
    p.add_argument("--no-vcan", action="store_true", help="skip the vcan0 figures (no VM boot)")
    p.add_argument("--no-sumo", action="store_true", help="skip the SUMO co-simulation speed")
    p.add_argument("--vm-timeout", type=float, default=900.0)
    p.set_defaults(func=main)
