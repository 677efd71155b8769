# SPDX-License-Identifier: Apache-2.0
"""The M4F bench on recorded SUMO inputs (`lcp bench --target m4`, bench.json `m4.recorded`).

Dense SUMO episodes (2000 veh/h/lane) of three families - a discretionary change left
and one right on the three-lane highway (tools/sumo/highway.yaml) and the mandatory
merge of the lane drop (tools/sumo/lane_drop.yaml) - are driven by the float lcp-ecu,
which records its planner inputs (--record-inputs, docs/recorded-inputs.md). Each
recording is replayed on the emulated Cortex-M4F (instructions per tick by the counting
plugin) and on its host twin (natively); the two must give the same bits of every
output on every tick. Recordings are kept in build/m4-recordings with a manifest of what
they were made from (the float lcp-ecu, the world files, the episode list) and made
again only when that changes: `lcp bench --target m4 --m4-rerecord` regenerates them.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

from lcptools import m4
from lcptools.evaluate import BEH_NAMES, REASONS, SEG_NAMES
from lcptools.paths import BUILD, ROOT, ecu_binary

DENSE_VPH = 2000
WORLDS = ROOT / "tools" / "sumo"
#: family -> (world file, overrides besides the flow)
FAMILIES: dict[str, tuple[str, dict[str, Any]]] = {
    "left": ("highway.yaml", {"request.direction": "left"}),
    "right": ("highway.yaml", {"request.direction": "right"}),
    "lane_drop": ("lane_drop.yaml", {}),
}
#: Default episodes per family: 10 x 3 = 30 episodes, 65,000 ticks (recorded in ~1.5 min on
#: two cores the first time, replayed on the M4F and the host twin in ~1 min).
DEFAULT_EPISODES = 10
RECORDINGS = BUILD / "m4-recordings"
PRESET = "float"  # the recordings' lcp-ecu: the real type of the M4F image
WORST_TICKS = 5


@dataclass(frozen=True)
class Episode:
    family: str
    seed: int

    @property
    def name(self) -> str:
        return f"{self.family}_s{self.seed}"


def episodes(per_family: int) -> list[Episode]:
    return [Episode(f, s) for f in FAMILIES for s in range(1, per_family + 1)]


def _fingerprint(eps: list[Episode], duration_s: float | None) -> str:
    h = hashlib.sha256()
    for p in [ecu_binary(PRESET), *sorted({WORLDS / w for w, _ in FAMILIES.values()})]:
        h.update(p.name.encode() + b"\0" + p.read_bytes())
    h.update(json.dumps([duration_s] + [[e.family, e.seed] for e in eps], default=str, allow_nan=False).encode())
    h.update(json.dumps({f: [w, o] for f, (w, o) in FAMILIES.items()}, sort_keys=True, allow_nan=False).encode() + str(DENSE_VPH).encode())
    return h.hexdigest()


def record(per_family: int = DEFAULT_EPISODES, folder: Path = RECORDINGS, workers: int = 2, force: bool = False,
           progress: Callable[[int, int], None] | None = None, duration_s: float | None = None,
           artifacts: Path | None = None) -> dict[Episode, Path]:
    """Recordings of the dense episodes (made when missing or made from other inputs):
    seeds 1..per_family of each family, the world files' durations unless duration_s;
    with artifacts, each episode's per-tick CSV etc. go there (and it is always re-run)."""
    from lcptools.sumo.episode import Job, run_all

    eps = episodes(per_family)
    if not ecu_binary(PRESET).exists():
        raise m4.M4Error(f"{ecu_binary(PRESET)} is not built (cmake --build --preset {PRESET})")
    folder.mkdir(parents=True, exist_ok=True)
    fp = _fingerprint(eps, duration_s)
    manifest = folder / "manifest.json"
    paths = {e: folder / f"{e.name}.lcpin" for e in eps}
    if not force and artifacts is None and manifest.exists() and json.loads(manifest.read_text()).get("fingerprint") == fp \
            and all(p.exists() for p in paths.values()):
        return paths
    manifest.unlink(missing_ok=True)
    jobs = []
    for e in eps:
        world, over = FAMILIES[e.family]
        over = {"traffic.flow_vph_per_lane": DENSE_VPH, **over}
        if duration_s is not None:
            over["duration_s"] = duration_s
        jobs.append(Job(world=str(WORLDS / world), seed=e.seed, driver="lcp", preset=PRESET,
                        out=str(artifacts / e.name) if artifacts else None, plots=False, artifacts=artifacts is not None,
                        overrides=over, record_inputs=str(paths[e])))
    done = 0
    for _ in run_all(jobs, workers):
        done += 1
        if progress is not None:
            progress(done, len(jobs))
    manifest.write_text(json.dumps({"fingerprint": fp, "episodes": [e.name for e in eps],
                                    "flow_vph_per_lane": DENSE_VPH}, indent=2, allow_nan=False) + "\n")
    return paths


def _pct(c: list[int], q: float) -> int:
    """The q-quantile of sorted counts (nearest rank below, as m4.Series.figures)."""
    return c[min(len(c) - 1, int(len(c) * q))]


def _situation(t: dict[str, Any]) -> dict[str, Any]:
    return {"episode": t["episode"], "tick": t["tick"], "insns": t["insns"],
            "segment": SEG_NAMES.get(t["segment"], str(t["segment"])),
            "behaviour": BEH_NAMES.get(t["behaviour"], str(t["behaviour"])),
            "reason": REASONS.get(t["reason"], str(t["reason"])), "objects": t["objects"],
            "candidates": t["candidates"], "feasible": t["feasible"]}


def measure(paths: dict[Episode, Path], progress: Callable[[int, int], None] | None = None) -> dict[str, Any]:
    """Replay every recording on the emulated M4F (counted) and on the host twin; the
    per-family figures, the worst ticks' situations and the cross-target comparison."""
    ticks: dict[str, list[dict[str, Any]]] = {f: [] for f in FAMILIES}
    differ: list[dict[str, Any]] = []
    state_differ = 0
    stack = 0
    for k, (e, path) in enumerate(paths.items()):
        target, series = m4.replay(path, "float", emulated=True, count=True)
        host, _ = m4.replay(path, "float", emulated=False, count=False, host_preset=PRESET)
        stack = max(stack, int(series.info.get("stack_bytes", -1)))
        if len(host) != len(target):
            raise m4.M4Error(f"{path}: {len(target)} ticks on the M4F, {len(host)} on the host twin")
        for t, h, n in zip(target, host, series.counts):
            ticks[e.family].append({**t, "insns": n, "episode": e.name})
            if t != h:
                state_differ += (t["segment"], t["behaviour"], t["reason"]) != (h["segment"], h["behaviour"], h["reason"])
                if len(differ) < 20:
                    differ.append({"episode": e.name, "tick": t["tick"], "m4f": t, "host": h})
                else:
                    differ.append({"episode": e.name, "tick": t["tick"]})
        if progress is not None:
            progress(k + 1, len(paths))
    rows = []
    for fam, ts in ticks.items():
        if not ts:
            continue
        c = sorted(t["insns"] for t in ts)
        worst = sorted(ts, key=lambda t: -t["insns"])[:WORST_TICKS]
        rows.append({"family": fam, "episodes": len({t["episode"] for t in ts}), "ticks": len(c),
                     "median_insns": c[len(c) // 2], "p99_insns": _pct(c, 0.99), "p999_insns": _pct(c, 0.999),
                     "max_insns": c[-1], "max_ms_168mhz": c[-1] * m4.CPI / (m4.CLOCK_MHZ * 1e3),
                     "worst": [_situation(t) for t in worst]})
    total = sum(r["ticks"] for r in rows)
    return {"rows": rows, "ticks": total, "flow_vph_per_lane": DENSE_VPH, "stack_bytes": stack,
            "bit_identical": not differ, "ticks_differing": len(differ), "ticks_differing_in_state": state_differ,
            "first_differences": differ[:20]}


def table(res: dict[str, Any]) -> str:
    L = [f"{'family':<10} {'episodes':>8} {'ticks':>7} {'median':>9} {'p99':>9} {'p99.9':>9} {'max':>9} {'ms@168':>7}"]
    for r in res["rows"]:
        L.append(f"{r['family']:<10} {r['episodes']:>8} {r['ticks']:>7} {r['median_insns'] / 1e6:>8.3f}M "
                 f"{r['p99_insns'] / 1e6:>8.3f}M {r['p999_insns'] / 1e6:>8.3f}M {r['max_insns'] / 1e6:>8.3f}M "
                 f"{r['max_ms_168mhz']:>7.2f}")
    L.append("worst ticks (episode tick: instructions, segment / behaviour / reason, objects, candidates evaluated / "
             "feasible):")
    for r in res["rows"]:
        for w in r["worst"]:
            L.append(f"  {r['family']:<10} {w['episode']} {w['tick']}: {w['insns'] / 1e6:.3f}M, {w['segment']} / "
                     f"{w['behaviour']} / {w['reason']}, {w['objects']} objects, {w['candidates']} / {w['feasible']}")
    L.append(f"M4F vs host twin (float): {'bit-identical on every output field of all' if res['bit_identical'] else 'DIFFERENT on'} "
             f"{res['ticks'] if res['bit_identical'] else res['ticks_differing']} ticks"
             + ("" if res["bit_identical"] else f" ({res['ticks_differing_in_state']} in segment/behaviour/reason)"))
    return "\n".join(L)
