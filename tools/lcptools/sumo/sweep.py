# SPDX-License-Identifier: Apache-2.0
"""`lcp sweep`: a campaign of co-simulation episodes over a grid, local or on Ray.

Campaign file (YAML, every key checked):

    name: highway
    description: text
    worlds: [../sumo/highway.yaml]       # world files, relative to the campaign file
    seeds: [1, 2, 3]                     # or {first: 1, count: 10}
    drivers: [lcp, sumo]                 # lcp and/or SUMO's driver on the same traffic
    grid:                                # world-file keys (dotted) -> values; every combination
      traffic.flow_vph_per_lane: [1000, 1500, 2000]
      request.direction: [left, right]
    criteria:                            # checked on the lcp episodes; exit 1 when one is missed
      collisions: 0                      # at most this many collisions in total
      collisions_by_host: 0              # ... with the host as the collider
      overruns: 0                        # lane-end overruns / missed exits
      off_road: 0                        # episodes that ended with the host off the road
      success_min: 0.95                  # share of successful episodes
      success_vs_sumo: true              # lcp's success share >= SUMO driver's
      min_follower_time_gap_s: 0.5       # new follower's time gap at every crossing
      max_switches_per_2s: 1             # behaviour switches in any 2 s window
      max_abort_share: 0.01              # aborts / lateral starts
      max_aborts_after_crossing: 0
      max_crossings_after_abort: 0       # lane-line crossings after an abort decided before the line
      max_follower_brake_mps2: 3.5       # the new follower's braking (metrics.py), worst change
      p95_follower_brake_mps2: 2.0       # ... its 95th percentile over the campaign's changes
    rss:                                 # the RSS judge (lcptools/sumo/rss.py); every key optional
      host: {response_time_s: 0.5}       # the host's RSS dynamics (rss.py: keys and defaults)
      others: {response_time_s: 1.0}     # every other vehicle's
      lateral_fluctuation_margin_m: 0.1

The new follower's braking is one value per lane change with a new follower (metrics.py);
the summary gives its max and p95 per group and driver and in total, the share of changes
at most 2 m/s^2 and above 3.5 m/s^2 (and above 3.5 among discretionary changes),
crossings after an abort decision, and rss_host_responsible_share: the share of lane
changes with an RSS-dangerous situation for which the host is responsible (rss.py), for
lcp and SUMO's driver alike, and rss_lon_ratio_median: how deep those changes went into
RSS's unsafe zone (the median of each episode's least gap / RSS safe gap).

Results: one CSV row per episode in OUT/episodes.csv (appended as episodes finish, so a
campaign that stops resumes where it stopped: episodes already there are skipped; only
results of the same campaign, co-simulation code and lcp-ecu build are resumed, see
fingerprint()),
OUT/summary.json, OUT/summary.md (the table in Markdown, with the criteria) and the
summary table (median / worst per group and driver), and plots. The grid is run by a process pool of spawned workers (one episode per worker
process: libsumo holds one simulation per process) or, with --engine ray, by Ray
tasks (max_calls=1 for the same reason) on a local Ray or the cluster at --address.
Rows are the same for both engines, except the timing columns (wall_s, x_real_time).
"""

from __future__ import annotations

import csv
import itertools
import json
import os
import statistics
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Iterator

import yaml
from tqdm import tqdm

from lcptools import jsonio
from lcptools import build
from lcptools.paths import ROOT
from lcptools.scenario import ScenarioError, _Ctx
from lcptools.secoc import add_secoc_argument, key_ok
from lcptools.sumo import metrics, rss
from lcptools.sumo.rss import RssParams
from lcptools.sumo.episode import Job, run_job
from lcptools.sumo.worldfile import WorldError, load

CRITERIA = {"collisions", "collisions_by_host", "overruns", "off_road", "success_min", "success_vs_sumo",
            "min_follower_time_gap_s", "max_switches_per_2s", "max_abort_share", "max_aborts_after_crossing",
            "max_follower_brake_mps2", "p95_follower_brake_mps2", "max_crossings_after_abort"}
#: Columns that depend on the machine, not on the episode: left out when rows are compared.
TIMING = ("wall_s", "x_real_time")
#: The scalar columns of episodes.csv (in this order); dicts/lists go in as JSON.
CSV_COLUMNS = ["key", "world", "family", "overrides", "seed", "driver", "direction", "flow_vph_per_lane",
               "car_following", "transport", "success", "end", "collisions", "collisions_by_host", "sumo_collisions",
               "lc_requested", "lc_completed", "crossings", "returns_after_crossing", "request_to_lateral_s",
               "lateral_duration_s", "new_leader_time_gap_s", "new_follower_time_gap_s", "new_follower_brake_mps2",
               "discretionary", "follower_brakes_mps2", "crossings_after_abort", "rss_changes", "rss_dangerous",
               "rss_host_responsible", "rss_lon_ratio_min",
               "min_ttc_s", "peak_lat_accel_mps2", "peak_lon_accel_mps2", "peak_lat_jerk_mps3", "peak_lon_jerk_mps3",
               "overrun", "off_road", "stopped_before_end", "starts", "cancels", "cancel_reasons", "aborts",
               "abort_reasons", "aborts_after_crossing", "behaviour_switches", "max_switches_per_2s",
               "limiting_rule_most", "limiting_rule_at_crossing",
               "placement_err_max_m", "placement_err_rms_m", "collision_list", "flag", "kept", "command", "sim_s",
               "wall_s", "x_real_time"]
#: --keep: which episodes keep their MCAP, candump log, CSV and plots in OUT/episodes/.
KEEP = ("none", "failures", "all")


@dataclass(frozen=True)
class Campaign:
    name: str
    description: str
    worlds: tuple[str, ...]
    seeds: tuple[int, ...]
    drivers: tuple[str, ...]
    grid: tuple[tuple[str, tuple[Any, ...]], ...]
    criteria: dict[str, Any]
    path: str
    rss: RssParams = RssParams()

    def jobs(self, **kw: Any) -> list[Job]:
        keys = [k for k, _ in self.grid]
        combos = list(itertools.product(*[v for _, v in self.grid])) if self.grid else [()]
        out = []
        for w in self.worlds:
            for combo in combos:
                over = dict(zip(keys, combo))
                for seed in self.seeds:
                    for d in self.drivers:
                        out.append(Job(world=w, seed=seed, driver=d, overrides=over, rss=self.rss, **kw))
        return out


def parse(data: Any, path: str) -> Campaign:
    try:
        return _parse(data, path)
    except WorldError:
        raise
    except ScenarioError as e:
        raise WorldError(str(e)) from None


def _parse(data: Any, path: str) -> Campaign:
    c = _Ctx(path)
    top = c.mapping(data, "(top)", {"name", "description", "worlds", "seeds", "drivers", "grid", "criteria",
                                        "rss"})
    base = Path(path).parent
    worlds = top.get("worlds")
    if not isinstance(worlds, list) or not worlds or not all(isinstance(w, str) for w in worlds):
        c.fail("worlds", "a non-empty list of world files", worlds)
    resolved = []
    for i, w in enumerate(worlds):
        p = (base / w) if not Path(w).is_absolute() else Path(w)
        if not p.exists():
            c.fail(f"worlds[{i}]", f"an existing file (relative to {base})", w)
        resolved.append(str(p.resolve()))
    seeds_raw = top.get("seeds", [1])
    if isinstance(seeds_raw, dict):
        s = c.mapping(seeds_raw, "seeds", {"first", "count"})
        first = c.integer(s, "first", "seeds", 1, 0, 2**31 - 1)
        seeds = list(range(first, first + c.integer(s, "count", "seeds", None, 1, 100000)))
    elif isinstance(seeds_raw, list) and seeds_raw and all(isinstance(x, int) and not isinstance(x, bool) for x in seeds_raw):
        seeds = list(seeds_raw)
    else:
        c.fail("seeds", "a list of whole numbers or {first, count}", seeds_raw)
    drivers = top.get("drivers", ["lcp", "sumo"])
    if not isinstance(drivers, list) or not drivers or any(d not in ("lcp", "sumo") for d in drivers):
        c.fail("drivers", "a list of lcp and/or sumo", drivers)
    grid_raw = c.mapping(top.get("grid"), "grid", set(top.get("grid") or {}))
    grid = []
    for k, v in grid_raw.items():
        if not isinstance(v, list) or not v:
            c.fail(f"grid.{k}", "a non-empty list of values", v)
        grid.append((str(k), tuple(v)))
    crit = c.mapping(top.get("criteria"), "criteria", CRITERIA)
    camp = Campaign(name=str(top.get("name", Path(path).stem)), description=str(top.get("description", "")),
                    worlds=tuple(resolved), seeds=tuple(seeds), drivers=tuple(drivers), grid=tuple(grid),
                    criteria=dict(crit), path=path, rss=rss.parse(top.get("rss"), c))
    # Every world with every grid point must be a valid world: checked now, not mid-campaign.
    for w in camp.worlds:
        keys = [k for k, _ in camp.grid]
        for combo in (itertools.product(*[v for _, v in camp.grid]) if camp.grid else [()]):
            try:
                load(w, dict(zip(keys, combo)))
            except WorldError as e:
                raise WorldError(f"{path}: grid {dict(zip(keys, combo))}: {e}") from None
    return camp


def load_campaign(path: str | Path) -> Campaign:
    p = Path(path)
    try:
        data = yaml.safe_load(p.read_text())
    except OSError as e:
        raise WorldError(f"{p}: cannot read: {e.strerror}") from None
    except yaml.YAMLError as e:
        raise WorldError(f"{p}: not valid YAML: {str(e).splitlines()[0]}") from None
    return parse(data, str(p))


# ---- results ---------------------------------------------------------------------------


def flag_of(m: dict[str, Any]) -> str:
    """Why an episode is worth a look: `failed` (not a success), `flagged: ...` (a success
    with a collision, an abort after the crossing, a return, a crossing after an abort
    decided before the line, a stop before the end), or ''."""
    if not m.get("success"):
        return "failed: " + str(m.get("end", ""))
    why = [k for k in ("collisions", "aborts_after_crossing", "returns_after_crossing", "crossings_after_abort")
           if m.get(k)]
    if m.get("stopped_before_end"):
        why.append("stopped_before_end")
    return "flagged: " + ", ".join(why) if why else ""


def _yaml_arg(v: Any) -> str:
    """A --set value that `lcp sumo` reads back as the same value (YAML)."""
    if isinstance(v, str) and yaml.safe_load(v) == v:
        return v
    return jsonio.dumps(v)


def command_of(job: Job) -> str:
    """The `lcp sumo` command line that runs this episode alone (same world, seed, driver, overrides)."""
    import shlex

    w = Path(job.world)
    try:
        w = w.relative_to(ROOT)
    except ValueError:
        pass
    argv = ["tools/lcp", "sumo", str(w), "--seed", str(job.seed), "--driver", job.driver]
    for k, v in sorted(job.overrides.items()):
        argv += ["--set", f"{k}={_yaml_arg(v)}"]
    if job.transport != "stream":
        argv += ["--transport", job.transport, "--iface", job.iface]
    elif job.lockstep != "inproc":
        argv += ["--lockstep", job.lockstep]
    if job.preset != "dev":
        argv += ["--preset", job.preset]
    return " ".join(shlex.quote(a) for a in argv)


def episode_dir(job: Job) -> str:
    """The folder (relative to OUT) of a kept episode: its world, seed, driver, and a hash of its key."""
    import hashlib

    return f"episodes/{Path(job.world).stem}_s{job.seed}_{job.driver}_{hashlib.sha1(job.key.encode()).hexdigest()[:8]}"


def to_row(m: dict[str, Any]) -> dict[str, str]:
    row = {}
    for k in CSV_COLUMNS:
        v = m.get(k)
        row[k] = jsonio.dumps(v, sort_keys=True) if isinstance(v, (dict, list)) else ("" if v is None else str(v))
    return row


def read_rows(path: Path) -> list[dict[str, str]]:
    if not path.exists():
        return []
    with path.open(newline="") as f:
        return list(csv.DictReader(f))


def _num(v: str) -> float | None:
    if v in ("", "None"):
        return None
    try:
        return float(v)
    except ValueError:
        return None


def _bool(v: str) -> bool:
    return v == "True"


def _stats(rows: list[dict[str, str]]) -> dict[str, Any]:
    def col(k: str) -> list[float]:
        return [x for x in (_num(r[k]) for r in rows) if x is not None]

    def med(k: str) -> float | None:
        xs = col(k)
        return round(statistics.median(xs), 3) if xs else None

    def worst(k: str, fn: Callable[[list[float]], float]) -> float | None:
        xs = col(k)
        return round(fn(xs), 3) if xs else None

    def total(k: str) -> int:
        return sum(int(_num(r.get(k, "")) or 0) for r in rows)

    # One new-follower braking per lane change (metrics.py), over every episode of the group.
    brakes: list[float] = []
    brakes_disc: list[float] = []
    for r in rows:
        xs = [float(x) for x in json.loads(r.get("follower_brakes_mps2") or "[]")]
        brakes += xs
        if _bool(r.get("discretionary", "")):
            brakes_disc += xs

    def share(xs: list[float], ok: Callable[[float], bool]) -> float | None:
        return round(sum(1 for x in xs if ok(x)) / len(xs), 3) if xs else None

    p95 = metrics.p95(brakes)
    rss_changes = total("rss_changes")
    n = len(rows)
    starts = sum(int(_num(r["starts"]) or 0) for r in rows)
    aborts = sum(int(_num(r["aborts"]) or 0) for r in rows)
    return {
        "episodes": n,
        "success": round(sum(_bool(r["success"]) for r in rows) / n, 3) if n else None,
        "collisions": sum(int(_num(r["collisions"]) or 0) for r in rows),
        "collisions_by_host": sum(int(_num(r["collisions_by_host"]) or 0) for r in rows),
        "overruns": sum(_bool(r["overrun"]) for r in rows),
        "off_road": sum(_bool(r["off_road"]) for r in rows),
        "stopped_before_end": sum(_bool(r["stopped_before_end"]) for r in rows),
        "aborts": aborts, "starts": starts, "abort_share": round(aborts / starts, 3) if starts else 0.0,
        "aborts_after_crossing": sum(int(_num(r["aborts_after_crossing"]) or 0) for r in rows),
        "cancels": sum(int(_num(r["cancels"]) or 0) for r in rows),
        "request_to_lateral_s": med("request_to_lateral_s"),
        "lateral_duration_s": med("lateral_duration_s"),
        "follower_time_gap_s_min": worst("new_follower_time_gap_s", min),
        "follower_brake_mps2_max": round(max(brakes), 3) if brakes else None,
        "follower_brake_mps2_p95": round(p95, 3) if p95 is not None else None,
        "follower_brake_changes": len(brakes),
        "follower_brake_le_2_share": share(brakes, lambda x: x <= metrics.FOLLOWER_BRAKE_OK_MPS2),
        "follower_brake_gt_3p5_share": share(brakes, lambda x: x > metrics.FOLLOWER_BRAKE_HARD_MPS2),
        "follower_brake_gt_3p5_share_discretionary": share(brakes_disc,
                                                           lambda x: x > metrics.FOLLOWER_BRAKE_HARD_MPS2),
        "crossings_after_abort": total("crossings_after_abort"),
        "rss_changes": rss_changes, "rss_dangerous": total("rss_dangerous"),
        "rss_host_responsible": total("rss_host_responsible"),
        "rss_host_responsible_share": round(total("rss_host_responsible") / rss_changes, 3) if rss_changes else None,
        "rss_lon_ratio_median": med("rss_lon_ratio_min"),
        "min_ttc_s": worst("min_ttc_s", min),
        "peak_lat_accel_mps2_max": worst("peak_lat_accel_mps2", max),
        "max_switches_per_2s": worst("max_switches_per_2s", max),
        "x_real_time_median": med("x_real_time"),
    }


#: The criteria keys and the `rss:` key (`lcp sweep --help`; the module docstring explains each).
CRITERIA_LEGEND = ("campaign criteria keys (checked on lcp's episodes; the module docstring of lcptools/sumo/sweep.py "
                   "explains each): " + ", ".join(sorted(CRITERIA)) + "; max_follower_brake_mps2 / "
                   "p95_follower_brake_mps2 bound the new follower's braking per lane change (max / 95th percentile, "
                   "nearest rank), max_crossings_after_abort the lane-line crossings after an abort decided on the "
                   "origin side. Campaign key rss: {host: {...}, others: {...}, lateral_fluctuation_margin_m, "
                   "before_s, after_s, step_s}: the RSS judge's parameters (response_time_s, accel_max_mps2, "
                   "brake_min_mps2, brake_max_mps2, brake_min_correct_mps2, lat_accel_max_mps2, lat_brake_min_mps2; "
                   "defaults in lcptools/sumo/rss.py); rssH = the share of lane changes with an RSS-dangerous "
                   "situation the host is responsible for; rssGap = the median over episodes of the least "
                   "longitudinal gap / RSS safe gap in the situations a change made dangerous.")


#: Short names of common grid keys in group labels.
SHORT = {"flow_vph_per_lane": "flow", "direction": "dir", "car_following": "cf", "duration_s": "T"}


def group_of(r: dict[str, str]) -> str:
    """A row's group: its world and grid point, e.g. `highway flow_vph_per_lane=1000 direction=left`."""
    over = json.loads(r["overrides"]) if r["overrides"] else {}
    return " ".join([r["world"]] + [f"{SHORT.get(k.split('.')[-1], k.split('.')[-1])}={v}" for k, v in over.items()])


def summarise(rows: list[dict[str, str]]) -> dict[str, Any]:
    """Per group (world + grid point) and driver, and per driver over everything."""
    groups: dict[str, dict[str, list[dict[str, str]]]] = {}
    for r in rows:
        g = group_of(r)
        groups.setdefault(g, {}).setdefault(r["driver"], []).append(r)
    out: dict[str, Any] = {"groups": {}, "total": {}}
    for g, by in sorted(groups.items()):
        out["groups"][g] = {d: _stats(rs) for d, rs in sorted(by.items())}
    for d in sorted({r["driver"] for r in rows}):
        out["total"][d] = _stats([r for r in rows if r["driver"] == d])
    return out


SUMMARY_COLUMNS = [("episodes", "n", 3), ("success", "succ", 5), ("collisions", "coll", 4),
                   ("collisions_by_host", "host", 4), ("overruns", "ovr", 3), ("off_road", "off", 3),
                   ("abort_share", "abrt", 5),
                   ("aborts_after_crossing", "aXc", 3), ("request_to_lateral_s", "t_req", 5),
                   ("lateral_duration_s", "t_lat", 5), ("follower_time_gap_s_min", "tgFmin", 6),
                   ("follower_brake_mps2_max", "brkMax", 6), ("follower_brake_mps2_p95", "brkP95", 6),
                   ("follower_brake_le_2_share", "brk<=2", 6), ("follower_brake_gt_3p5_share", "brk>3.5", 7),
                   ("crossings_after_abort", "xAb", 3), ("rss_host_responsible_share", "rssH", 5),
                   ("rss_lon_ratio_median", "rssGap", 6), ("min_ttc_s", "ttcMin", 6),
                   ("peak_lat_accel_mps2_max", "aLatMx", 6), ("max_switches_per_2s", "sw2s", 4),
                   ("x_real_time_median", "xRT", 5)]

#: What the columns of summary_table() mean (`lcp sweep --help`): the summary.json key of each.
SUMMARY_LEGEND = ("summary columns (summary.json key per group and driver; - = none): drv = driver, "
                  + ", ".join(f"{h} = {k}" for k, h, _ in SUMMARY_COLUMNS))


def summary_table(summary: dict[str, Any]) -> str:
    head = f"{'group':<52} {'drv':<4} " + " ".join(f"{h:<{w}}" for _, h, w in SUMMARY_COLUMNS)
    lines = [head]

    def line(name: str, d: str, st: dict[str, Any]) -> str:
        cells = []
        for k, _, w in SUMMARY_COLUMNS:
            v = st.get(k)
            s = "-" if v is None else (f"{v:.2f}" if isinstance(v, float) else str(v))
            cells.append(f"{s[:w]:<{w}}")
        return f"{name[:52]:<52} {d:<4} " + " ".join(cells)

    for g, by in summary["groups"].items():
        for d, st in by.items():
            lines.append(line(g, d, st))
    for d, st in summary["total"].items():
        lines.append(line("TOTAL", d, st))
    return "\n".join(lines)


MD_COLUMNS = [("episodes", "n"), ("success", "success"), ("collisions", "collisions"),
              ("collisions_by_host", "by host"), ("overruns", "overruns"), ("off_road", "off road"),
              ("stopped_before_end", "stopped"),
              ("abort_share", "aborts/starts"), ("aborts_after_crossing", "aborts after crossing"),
              ("lateral_duration_s", "lateral s (median)"), ("follower_time_gap_s_min", "follower gap s (min)"),
              ("follower_brake_mps2_max", "follower brake (max)"), ("follower_brake_mps2_p95", "follower brake (p95)"),
              ("follower_brake_le_2_share", "follower brake <= 2"), ("follower_brake_gt_3p5_share", "follower brake > 3.5"),
              ("crossings_after_abort", "crossings after abort"),
              ("rss_host_responsible_share", "RSS: host responsible"), ("rss_lon_ratio_median", "RSS: gap / safe gap"),
              ("max_switches_per_2s", "switches/2 s (max)")]


def markdown(summary: dict[str, Any], name: str) -> str:
    """The summary as a Markdown table: per group, lcp and SUMO's driver on rows."""
    lines = [f"Campaign `{name}`:", "", "| group | driver | " + " | ".join(h for _, h in MD_COLUMNS) + " |",
             "|---|---|" + "---|" * len(MD_COLUMNS)]
    for g, by in list(summary["groups"].items()) + [("**total**", summary["total"])]:
        for d, st in by.items():
            cells = []
            for k, _ in MD_COLUMNS:
                v = st.get(k)
                cells.append("-" if v is None else (f"{v:.2f}" if isinstance(v, float) else str(v)))
            lines.append(f"| {g} | {d} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def check_criteria(crit: dict[str, Any], summary: dict[str, Any]) -> list[tuple[str, bool, str]]:
    lcp = summary["total"].get("lcp")
    sumo = summary["total"].get("sumo")
    out: list[tuple[str, bool, str]] = []
    if lcp is None:
        return [("lcp episodes", False, "the campaign ran no lcp episode")] if crit else []

    def add(name: str, ok: bool, detail: str) -> None:
        out.append((name, ok, detail))

    for key in ("collisions", "collisions_by_host", "overruns", "off_road"):
        if key in crit:
            add(key, lcp[key] <= crit[key], f"{lcp[key]} (limit {crit[key]})")
    if "max_aborts_after_crossing" in crit:
        add("max_aborts_after_crossing", lcp["aborts_after_crossing"] <= crit["max_aborts_after_crossing"],
            f"{lcp['aborts_after_crossing']} (limit {crit['max_aborts_after_crossing']})")
    if "max_crossings_after_abort" in crit:
        add("max_crossings_after_abort", lcp["crossings_after_abort"] <= crit["max_crossings_after_abort"],
            f"{lcp['crossings_after_abort']} (limit {crit['max_crossings_after_abort']})")
    for key, st_key in (("max_follower_brake_mps2", "follower_brake_mps2_max"),
                        ("p95_follower_brake_mps2", "follower_brake_mps2_p95")):
        if key in crit:
            v = lcp.get(st_key)
            add(key, v is None or v <= crit[key],
                f"{v} over {lcp.get('follower_brake_changes', 0)} changes with a new follower (max {crit[key]})")
    if "success_min" in crit:
        add("success_min", (lcp["success"] or 0.0) >= crit["success_min"], f"{lcp['success']} (min {crit['success_min']})")
    if crit.get("success_vs_sumo"):
        if sumo is None:
            add("success_vs_sumo", False, "no SUMO-driver episodes in the campaign")
        else:
            add("success_vs_sumo", (lcp["success"] or 0) >= (sumo["success"] or 0),
                f"lcp {lcp['success']} vs SUMO's driver {sumo['success']}")
    if "min_follower_time_gap_s" in crit:
        v = lcp["follower_time_gap_s_min"]
        add("min_follower_time_gap_s", v is None or v >= crit["min_follower_time_gap_s"],
            f"{v} (min {crit['min_follower_time_gap_s']})")
    if "max_switches_per_2s" in crit:
        v = lcp["max_switches_per_2s"] or 0
        add("max_switches_per_2s", v <= crit["max_switches_per_2s"], f"{v} (max {crit['max_switches_per_2s']})")
    if "max_abort_share" in crit:
        add("max_abort_share", lcp["abort_share"] <= crit["max_abort_share"],
            f"{lcp['abort_share']} of {lcp['starts']} starts (max {crit['max_abort_share']})")
    return out


# ---- engines ---------------------------------------------------------------------------


def run_local(jobs: list[Job], workers: int) -> Iterator[dict[str, Any]]:
    from lcptools.sumo.episode import run_all

    yield from run_all(jobs, workers)


def run_ray(jobs: list[Job], address: str | None, workers: int) -> Iterator[dict[str, Any]]:
    import ray  # type: ignore[import-untyped]

    if address:
        ray.init(address=address, include_dashboard=False, log_to_driver=False)
    else:
        ray.init(num_cpus=workers, include_dashboard=False, log_to_driver=False)
    try:
        # max_calls=1: a fresh worker process per episode (libsumo: one simulation per process).
        remote = ray.remote(max_calls=1, num_cpus=1)(run_job)
        pending = [remote.remote(j) for j in jobs]
        while pending:
            done, pending = ray.wait(pending, num_returns=1)
            for ref in done:
                yield ray.get(ref)
    finally:
        ray.shutdown()


def plot_summary(rows: list[dict[str, str]], out: Path, name: str) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    files = []
    groups = sorted({group_of(r) for r in rows})
    drivers = sorted({r["driver"] for r in rows})
    fig, axs = plt.subplots(1, 3, figsize=(15, max(3.0, 0.45 * len(groups) + 1.5)))
    for j, d in enumerate(drivers):
        succ, tlat, tg = [], [], []
        for g in groups:
            rs = [r for r in rows if group_of(r) == g and r["driver"] == d]
            succ.append(sum(_bool(r["success"]) for r in rs) / len(rs) if rs else 0.0)
            xs = [x for x in (_num(r["lateral_duration_s"]) for r in rs) if x is not None]
            tlat.append(statistics.median(xs) if xs else 0.0)
            ys = [x for x in (_num(r["new_follower_time_gap_s"]) for r in rs) if x is not None]
            tg.append(min(ys) if ys else 0.0)
        y = [i + 0.38 * j for i in range(len(groups))]
        axs[0].barh(y, succ, height=0.38, label=d)
        axs[1].barh(y, tlat, height=0.38, label=d)
        axs[2].barh(y, tg, height=0.38, label=d)
    for ax, title in zip(axs, ("success share", "median lateral duration [s]", "min new-follower time gap [s]")):
        ax.set_yticks([i + 0.19 for i in range(len(groups))])
        ax.set_yticklabels([g[:40] for g in groups] if ax is axs[0] else [], fontsize=7)
        ax.set_title(title, fontsize=9)
        ax.legend(fontsize=7)
    fig.suptitle(f"campaign {name}: lcp vs SUMO's driver")
    fig.tight_layout()
    files.append(out / f"{name}_summary.png")
    fig.savefig(files[-1], dpi=100)
    plt.close(fig)
    from lcptools.report import distributions

    files.append(distributions(rows, out / f"{name}_distributions.png", f"campaign {name}"))
    return files


def fingerprint(camp: Campaign, ecu: Path | None) -> str:
    """What the results of a campaign folder depend on: the campaign and world files, the
    co-simulation code (tools/lcptools/sumo) and the lcp-ecu binary (None: not driven)."""
    import hashlib

    h = hashlib.sha256()
    files = [Path(camp.path), *[Path(w) for w in camp.worlds], *sorted(Path(__file__).parent.glob("*.py"))]
    if ecu is not None:
        files.append(ecu)
    for p in files:
        h.update(p.name.encode() + b"\0" + p.read_bytes())
    return h.hexdigest()


def main(args: Any) -> int:
    from lcptools.paths import ecu_binary

    try:
        camp = load_campaign(args.campaign)
    except WorldError as e:
        print(f"lcp sweep: {e}", file=sys.stderr)
        return 2
    if "lcp" in camp.drivers:
        try:
            args.preset = build.resolve(args.preset, "lcp sweep")
        except build.BuildError as e:
            print(e, file=sys.stderr)
            return 1
    if not key_ok("lcp sweep", args.secoc_key):
        return 2
    out = Path(args.out) if args.out else ROOT / "out" / "sweep" / camp.name
    out.mkdir(parents=True, exist_ok=True)
    csv_path = out / "episodes.csv"
    if args.fresh and csv_path.exists():
        csv_path.unlink()
    # A rerun resumes only results of the same campaign, code and lcp-ecu build; older ones
    # are set aside (episodes.csv.stale), not mixed with new ones.
    fp = fingerprint(camp, ecu_binary(args.preset) if "lcp" in camp.drivers else None)
    fp_path = out / "fingerprint.txt"
    if csv_path.exists() and (not fp_path.exists() or fp_path.read_text().strip() != fp):
        csv_path.replace(out / "episodes.csv.stale")
        print(f"lcp sweep: {csv_path} came from another lcp-ecu build, campaign or co-simulation code: "
              f"set aside as episodes.csv.stale, running the campaign afresh", file=sys.stderr)
    fp_path.write_text(fp + "\n")
    import dataclasses
    import shutil

    keep = getattr(args, "keep", "failures")
    jobs = camp.jobs(preset=args.preset, keep_rows=True,
                     secoc_key=str(Path(args.secoc_key).resolve()) if args.secoc_key else None)
    if keep != "none":
        jobs = [dataclasses.replace(j, out=str(out / episode_dir(j)), plots=True, artifacts=True) for j in jobs]
    if getattr(args, "record_inputs", None):
        rec = Path(args.record_inputs).resolve()
        rec.mkdir(parents=True, exist_ok=True)
        jobs = [dataclasses.replace(j, record_inputs=str(rec / f"{Path(episode_dir(j)).name}.lcpin"))
                if j.driver == "lcp" else j for j in jobs]
    by_key = {j.key: j for j in jobs}
    have = {r["key"] for r in read_rows(csv_path)}
    todo = [j for j in jobs if j.key not in have]
    print(f"lcp sweep: campaign {camp.name}: {len(jobs)} episodes, {len(jobs) - len(todo)} already in {csv_path}, "
          f"{len(todo)} to run on {args.engine} ({args.jobs} workers)", file=sys.stderr)
    new_file = not csv_path.exists()
    with csv_path.open("a", newline="") as f:
        w = csv.DictWriter(f, fieldnames=CSV_COLUMNS)
        if new_file:
            w.writeheader()
        bar = tqdm(total=len(todo), desc=camp.name, unit="episode", file=sys.stderr)
        try:
            it = run_ray(todo, args.address, args.jobs) if args.engine == "ray" else run_local(todo, args.jobs)
            for m in it:
                job = by_key[m["key"]]
                m["flag"] = flag_of(m)
                m["command"] = command_of(job)
                if job.out is not None and (keep == "all" or (keep == "failures" and m["flag"])):
                    m["kept"] = episode_dir(job)
                elif job.out is not None:
                    shutil.rmtree(job.out, ignore_errors=True)
                w.writerow(to_row(m))
                f.flush()
                bar.update(1)
        except Exception as e:
            print(f"lcp sweep: {type(e).__name__}: {e} (finished episodes are kept in {csv_path}; run again to "
                  f"resume)", file=sys.stderr)
            return 1
        finally:
            bar.close()
    keys = {j.key for j in jobs}
    rows = [r for r in read_rows(csv_path) if r["key"] in keys]
    summary = summarise(rows)
    results = check_criteria(camp.criteria, summary)
    summary["criteria"] = [{"criterion": n, "ok": ok, "detail": d} for n, ok, d in results]
    (out / "summary.json").write_text(jsonio.dumps(summary, indent=2))
    (out / "summary.md").write_text(markdown(summary, camp.name) + "".join(
        f"\n- {'met' if ok else 'MISSED'}: {n}: {d}" for n, ok, d in results) + "\n")
    print(summary_table(summary))
    if not args.no_plots and rows:
        plot_summary(rows, out, camp.name)
    for n, ok, d in results:
        print(f"  {'ok  ' if ok else 'MISS'} {n}: {d}")
    missed = [n for n, ok, _ in results if not ok]
    print(f"{len(rows)} episodes; criteria: {len(results) - len(missed)} met, {len(missed)} missed (results in {out})")
    return 1 if missed else 0


def add_parser(sub: Any) -> None:
    p = sub.add_parser(
        "sweep", help="run a campaign of SUMO co-simulation episodes (local pool or Ray) and check its criteria",
        description="Run every episode of a campaign file (tools/campaigns/*.yaml: worlds x grid x seeds x "
        "drivers), append one CSV row per episode to OUT/episodes.csv (a rerun resumes), print the summary "
        "(median / worst per group, lcp vs SUMO's driver), write summary.json and a plot. Exit 1 when a "
        "criterion of the campaign is missed or an episode fails to run, 2 on a bad campaign or world file.",
        epilog=SUMMARY_LEGEND + "\n\n" + CRITERIA_LEGEND)
    p.add_argument("campaign", help="campaign file, e.g. tools/campaigns/smoke.yaml")
    p.add_argument("--engine", choices=["local", "ray"], default="local",
                   help="local: a process pool on this machine (default); ray: Ray tasks")
    p.add_argument("--address", default=None, help="Ray cluster address (ray.init(address=...)); default: a local Ray")
    p.add_argument("-j", "--jobs", type=int, default=os.cpu_count() or 1,
                   help=f"parallel episodes (pool workers / local Ray CPUs; default: the core count, {os.cpu_count() or 1})")
    p.add_argument("--out", default=None, help="results folder (default out/sweep/<campaign name>)")
    p.add_argument("--fresh", action="store_true", help="discard earlier results of this folder instead of resuming")
    build.add_preset_argument(p)
    p.add_argument("--no-plots", action="store_true", help="skip the summary plot")
    add_secoc_argument(p)
    p.add_argument("--keep", choices=KEEP, default="failures",
                   help="episodes that keep their MCAP, candump log, per-tick CSV and plots in OUT/episodes/ "
                   "(default failures: failed or flagged episodes; none, all). Every row of episodes.csv has the "
                   "`lcp sumo` command that reruns its episode (column command)")
    p.add_argument("--record-inputs", metavar="DIR", default=None,
                   help="lcp-ecu records the planner inputs of every lcp episode it runs to DIR/<episode>.lcpin "
                   "(docs/recorded-inputs.md; resumed episodes are not rerun, use --fresh)")
    p.set_defaults(func=main)
