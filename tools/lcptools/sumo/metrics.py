# SPDX-License-Identifier: Apache-2.0
"""Figures of one co-simulation episode, the same for lcp and for SUMO's driver.

Every figure is computed from the host's recorded truth and the recorded vehicles,
never from what lcp says about itself, so lcp and SUMO's driver are measured alike;
lcp's own segment/behaviour/reason only add the cancel/abort/switch counts.
Definitions (documented in the README's `lcp sumo` section):
  lateral start / end: the host's lateral speed (0.2 s moving average) first exceeds /
      falls back below 0.1 m/s towards the target lane, around the lane-line crossing;
  crossing: the host's centre passes the line between two lanes;
  new leader / follower: the nearest vehicle ahead / behind in the lane entered, at the
      crossing; time gap = bumper gap / the follower's speed (host for the leader);
  new follower braking (follower_brake_mps2 of a crossing gap): its most negative
      acceleration within 3 s after the crossing, 0 when it does not brake; one value per
      lane change (crossing into the target lane) that has a new follower;
  follower braking over many changes: p95 by nearest rank (the smallest value that at
      least 95 % of the changes do not exceed: sorted[ceil(0.95 n) - 1]), the max, the
      share of changes at most 2 m/s^2 and the share above 3.5 m/s^2 (also among the
      discretionary changes: worlds that are not a mandatory family);
  crossing after an abort decision: the host's centre crosses a lane line (the per-tick
      lane changes) at a tick after lcp's segment entered ABORTING while the host was
      still on the origin side (no crossing between the latest entry into MOTION, or the
      first tick when there is none, and the abort), up to the next entry into MOTION or
      the episode's end; each such crossing counts (the way over and the way back are 2);
      always 0 for SUMO's driver (no segment);
  RSS: lcptools/sumo/rss.py (the share of changes with a dangerous situation for which
      the host is responsible);
  min TTC: over vehicles overlapping the host laterally, bumper gap / closing speed;
  accel and jerk: longitudinal from the host's acceleration, lateral from the second
      derivative of d; both over a 0.1 s moving average, jerk by differences;
  behaviour switch: segment 1's behaviour changes from one tick to the next, except to
      lane_change (taking the gap, the start of the change segment 1 works towards);
      max switches per 2 s: the most in any half-open 2 s window.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

from lcptools.dbc import tick_s
from lcptools.evaluate import BEH_LANE_CHANGE, BEH_NAMES, REASONS, RULES, SEG_NAMES, crossings_after_abort, max_in_window
from lcptools.sumo.bridge import Episode

if TYPE_CHECKING:
    from lcptools.sumo.rss import RssParams

SEG_MOTION, SEG_COMPLETE, SEG_CANCELLED, SEG_ABORTING = 2, 3, 4, 5
SEG_ADJUST = 1
LAT_START_MPS = 0.1
FOLLOWER_WINDOW_S = 3.0
#: New-follower braking bounds of the campaign summary: a follower that brakes at most
#: FOLLOWER_BRAKE_OK_MPS2 accepted the cut-in (MOBIL's b_safe); above FOLLOWER_BRAKE_HARD_MPS2
#: it brakes hard.
FOLLOWER_BRAKE_OK_MPS2 = 2.0
FOLLOWER_BRAKE_HARD_MPS2 = 3.5


def p95(xs: list[float]) -> float | None:
    """The 95th percentile by nearest rank: sorted(xs)[ceil(0.95 n) - 1]; None for no values."""
    if not xs:
        return None
    return sorted(xs)[max(0, math.ceil(0.95 * len(xs)) - 1)]


def _smooth(xs: list[float], n: int) -> list[float]:
    if n <= 1 or not xs:
        return list(xs)
    out, acc = [], 0.0
    for i, x in enumerate(xs):
        acc += x
        if i >= n:
            acc -= xs[i - n]
        out.append(acc / min(i + 1, n))
    return out


def _diff(xs: list[float], dt: float) -> list[float]:
    return [0.0] + [(b - a) / dt for a, b in zip(xs, xs[1:])]


def _fmt_reason(code: int) -> str:
    return REASONS.get(code, str(code))


def _limiting_rules(rows: list[dict[str, Any]], crossings: list[int]) -> tuple[str | None, str | None]:
    """lcp's limiting rule (LCP_STATUS.LimitingRule): the one that bound the command on
    the most ticks (the first of equal counts in rule order), and the one at the first
    crossing; None for SUMO's driver (no bus)."""
    counts: dict[int, int] = {}
    for r in rows:
        code = r.get("limiting_rule", -1)
        if code >= 0:
            counts[code] = counts.get(code, 0) + 1
    if not counts:
        return None, None
    most = max(sorted(counts), key=lambda c: counts[c])
    at = rows[crossings[0]].get("limiting_rule", -1) if crossings else -1
    return RULES.get(most, str(most)), (RULES.get(at, str(at)) if at >= 0 else None)


def episode_metrics(ep: Episode, rss_params: RssParams | None = None) -> dict[str, Any]:
    """The figures of one episode; rss_params: the RSS judge's (rss.py; None: its defaults)."""
    from lcptools.sumo import rss

    w = ep.world
    road = w.road
    rows = ep.rows
    dt = tick_s()
    hs = w.host
    t = [r["t"] for r in rows]
    d = [r["host_d"] for r in rows]
    n5, n10 = max(1, int(round(0.1 / dt))), max(1, int(round(0.2 / dt)))
    vd = _smooth(_diff(d, dt), n10)
    lat_a = _smooth(_diff(_smooth(_diff(d, dt), n5), dt), n5)
    lon_a = _smooth([r["host_a"] for r in rows], n5)
    lat_j, lon_j = _diff(lat_a, dt), _diff(lon_a, dt)
    skip = int(round(0.5 / dt))  # the first 0.5 s: the host settles from its insertion

    # Crossings of lane lines by the host's centre.
    crossings = []
    for i in range(1, len(rows)):
        if rows[i]["lane"] != rows[i - 1]["lane"]:
            crossings.append(i)
    tgt = w.target_lane
    origin = hs.lane
    req_t = w.request_at_s if w.direction != "none" else None
    completed = 0
    cross_into_target = [i for i in crossings if rows[i]["lane"] == tgt and rows[i - 1]["lane"] == origin]
    final_lane = rows[-1]["lane"] if rows else None
    if tgt is not None and final_lane == tgt and cross_into_target:
        completed = 1
    ret_after_cross = sum(1 for i in crossings if rows[i]["lane"] == origin and rows[i - 1]["lane"] == tgt)

    # Lateral start/end around the first crossing into the target lane.
    lat_start = lat_end = None
    sign = 1.0 if w.direction == "left" else -1.0
    if cross_into_target:
        ic = cross_into_target[0]
        i0 = ic
        while i0 > 0 and sign * vd[i0 - 1] > LAT_START_MPS:
            i0 -= 1
        i1 = ic
        while i1 < len(rows) - 1 and sign * vd[i1 + 1] > LAT_START_MPS:
            i1 += 1
        lat_start, lat_end = t[i0], t[i1]

    # RSS over each change: from its lateral start (as above) to the crossing and after.
    windows = []
    for ic in cross_into_target:
        i0 = ic
        while i0 > 0 and sign * vd[i0 - 1] > LAT_START_MPS:
            i0 -= 1
        windows.append((i0, ic))
    verdicts = rss.judge_changes(rows, hs.length_m, hs.width_m, dt, windows, rss_params or rss.RssParams())

    # New leader and follower at each crossing into the target lane.
    gaps = []
    for i in cross_into_target:
        r = rows[i]
        lane_nb = [(nid, s, dd, v, a, ln, wd) for nid, s, dd, v, a, ln, wd in r["neighbours"]
                   if road.lane_of(dd) == r["lane"]]
        ahead = [n for n in lane_nb if n[1] > r["host_s"]]
        behind = [n for n in lane_nb if n[1] <= r["host_s"]]
        g: dict[str, Any] = {"t": round(t[i], 2)}
        if ahead:
            lead = min(ahead, key=lambda n: n[1])
            gap = lead[1] - r["host_s"] - 0.5 * (lead[5] + hs.length_m)
            g["leader"] = lead[0]
            g["leader_gap_m"] = gap
            g["leader_time_gap_s"] = gap / r["host_v"] if r["host_v"] > 0.5 else None
        if behind:
            fol = max(behind, key=lambda n: n[1])
            gap = r["host_s"] - fol[1] - 0.5 * (fol[5] + hs.length_m)
            g["follower"] = fol[0]
            g["follower_gap_m"] = gap
            g["follower_time_gap_s"] = gap / fol[3] if fol[3] > 0.5 else None
            brake = 0.0
            for r2 in rows[i:i + int(round(FOLLOWER_WINDOW_S / dt))]:
                for n in r2["neighbours"]:
                    if n[0] == fol[0]:
                        brake = max(brake, -n[4])
            g["follower_brake_mps2"] = brake
        gaps.append(g)

    # Minimum time to collision over laterally overlapping vehicles.
    min_ttc = math.inf
    for r in rows[skip:]:
        for nid, s, dd, v, a, ln, wd in r["neighbours"]:
            if abs(dd - r["host_d"]) >= 0.5 * (wd + hs.width_m):
                continue
            ahead = s > r["host_s"]
            gap = abs(s - r["host_s"]) - 0.5 * (ln + hs.length_m)
            closing = (r["host_v"] - v) if ahead else (v - r["host_v"])
            if gap > 0 and closing > 0.1:
                min_ttc = min(min_ttc, gap / closing)

    # lcp's own account: cancels, aborts (with reasons), behaviour switches.
    cancels: dict[str, int] = {}
    aborts: dict[str, int] = {}
    aborts_after_crossing = 0
    switches = []
    prev_seg, prev_beh = None, None
    starts = 0
    for i, r in enumerate(rows):
        seg, beh = r["segment"], r["behaviour"]
        if seg < 0:
            break
        if seg == SEG_MOTION and prev_seg != SEG_MOTION:
            starts += 1
        if seg == SEG_CANCELLED and prev_seg != SEG_CANCELLED:
            k = _fmt_reason(r["reason"])
            cancels[k] = cancels.get(k, 0) + 1
        if seg == SEG_ABORTING and prev_seg != SEG_ABORTING:
            k = _fmt_reason(r["reason"])
            aborts[k] = aborts.get(k, 0) + 1
            if r["lane"] != origin:
                aborts_after_crossing += 1
        if seg == SEG_ADJUST and prev_seg == SEG_ADJUST and beh != prev_beh and beh != BEH_LANE_CHANGE:
            switches.append(r["t"])
        prev_seg, prev_beh = seg, beh
    max_sw_2s = max_in_window(switches, 2.0)
    rule_most, rule_at_crossing = _limiting_rules(rows, cross_into_target or crossings)

    collisions = [dict(c, segment=SEG_NAMES.get(c["segment"], "-"), behaviour=BEH_NAMES.get(c["behaviour"], "-"),
                       reason=_fmt_reason(c["reason"]) if c["reason"] >= 0 else "-") for c in ep.collisions]
    overrun = ep.end in ("lane_end_overrun", "exit_missed")
    stopped_before_end = bool(w.mandatory and rows and road.end_m is not None and not overrun and completed == 0
                              and rows[-1]["host_v"] < 0.5 and rows[-1]["host_s"] < road.end_m)
    host_caused = sum(1 for c in collisions if c["collider"] == "host")
    if tgt is None:
        success = not crossings and not collisions
    else:
        success = completed == 1 and not collisions and not overrun and ep.end not in ("off_road",)

    def finite(x: float) -> float | None:
        return None if not math.isfinite(x) else x

    def worst(key: str, fn=min) -> float | None:
        vals = [g[key] for g in gaps if g.get(key) is not None]
        return fn(vals) if vals else None

    sim_s = len(rows) * dt
    return {
        "world": w.name, "family": w.family, "seed": ep.seed, "driver": ep.driver, "direction": w.direction,
        "flow_vph_per_lane": round(sum(w.traffic.flow_vph) / len(w.traffic.flow_vph), 1),
        "car_following": w.traffic.car_following, "transport": ep.transport,
        "sim_s": round(sim_s, 2), "wall_s": round(ep.wall_s, 3), "cpu_s": round(ep.cpu_s, 3),
        "x_real_time": round(sim_s / ep.wall_s, 2) if ep.wall_s > 0 else None,
        "end": ep.end, "success": bool(success),
        "collisions": len(collisions), "collisions_by_host": host_caused, "collision_list": collisions,
        "sumo_collisions": len(ep.sumo_collisions),
        "lc_requested": int(tgt is not None and req_t is not None and req_t < sim_s),
        "lc_completed": completed, "crossings": len(crossings), "returns_after_crossing": ret_after_cross,
        "request_to_lateral_s": round(lat_start - req_t, 2) if lat_start is not None and req_t is not None else None,
        "lateral_duration_s": round(lat_end - lat_start, 2) if lat_start is not None and lat_end is not None else None,
        "new_leader_time_gap_s": worst("leader_time_gap_s"), "new_follower_time_gap_s": worst("follower_time_gap_s"),
        "new_follower_brake_mps2": worst("follower_brake_mps2", max), "crossing_gaps": gaps,
        "discretionary": not w.mandatory,
        "follower_brakes_mps2": [round(g["follower_brake_mps2"], 3) for g in gaps if "follower_brake_mps2" in g],
        "crossings_after_abort": crossings_after_abort(rows),
        "rss_changes": len(verdicts), "rss_dangerous": sum(1 for v in verdicts if v["dangerous"]),
        "rss_host_responsible": sum(1 for v in verdicts if v["host_responsible"]),
        "rss_lon_ratio_min": min((v["lon_ratio_min"] for v in verdicts if v["lon_ratio_min"] is not None), default=None),
        "rss_verdicts": verdicts,
        "min_ttc_s": finite(min_ttc),
        "peak_lat_accel_mps2": max((abs(x) for x in lat_a[skip:]), default=0.0),
        "peak_lon_accel_mps2": max((abs(x) for x in lon_a[skip:]), default=0.0),
        "peak_lat_jerk_mps3": max((abs(x) for x in lat_j[skip + 1:]), default=0.0),
        "peak_lon_jerk_mps3": max((abs(x) for x in lon_j[skip + 1:]), default=0.0),
        "overrun": overrun, "off_road": ep.end == "off_road", "stopped_before_end": stopped_before_end,
        "starts": starts, "cancels": sum(cancels.values()), "cancel_reasons": cancels,
        "aborts": sum(aborts.values()), "abort_reasons": aborts, "aborts_after_crossing": aborts_after_crossing,
        "behaviour_switches": len(switches), "max_switches_per_2s": max_sw_2s,
        "limiting_rule_most": rule_most, "limiting_rule_at_crossing": rule_at_crossing,
        "placement_err_max_m": round(max(ep.placement_err_m), 3) if ep.placement_err_m else None,
        "placement_err_rms_m": round(math.sqrt(sum(e * e for e in ep.placement_err_m) / len(ep.placement_err_m)), 3)
        if ep.placement_err_m else None,
        "bus": dict(ep.stats),
        "sumo_share": round(ep.sumo_s / ep.wall_s, 3) if ep.wall_s > 0 else None,
        "ecu_share": round(ep.ecu_s / ep.wall_s, 3) if ep.wall_s > 0 else None,
    }


COLUMNS = [("world", "world", 14), ("driver", "drv", 4), ("seed", "seed", 4), ("flow_vph_per_lane", "flow", 5),
           ("direction", "dir", 5), ("success", "ok", 3), ("end", "end", 12), ("collisions", "coll", 4),
           ("lc_completed", "lc", 2), ("request_to_lateral_s", "t_req", 5), ("lateral_duration_s", "t_lat", 5),
           ("new_leader_time_gap_s", "tg_ld", 5), ("new_follower_time_gap_s", "tg_fl", 5),
           ("new_follower_brake_mps2", "brk", 4), ("min_ttc_s", "ttc", 5), ("peak_lat_accel_mps2", "aLat", 4),
           ("peak_lon_accel_mps2", "aLon", 4), ("aborts", "abrt", 4), ("cancels", "cncl", 4),
           ("crossings_after_abort", "xAb", 3), ("rss_host_responsible", "rssH", 4),
           ("max_switches_per_2s", "sw2s", 4), ("x_real_time", "xRT", 5)]


#: What the columns of table() mean (shown by `lcp sumo --help`): each header is short
#: for a metric of the episode JSON (definitions at the top of this file).
LEGEND = "table columns (episode JSON key; - = none): " + ", ".join(f"{h} = {k}" for k, h, _ in COLUMNS if h != k)


def _cell(v: Any, width: int) -> str:
    if v is None:
        s = "-"
    elif isinstance(v, bool):
        s = "yes" if v else "no"
    elif isinstance(v, float):
        s = f"{v:.2f}" if abs(v) < 100 else f"{v:.0f}"
    else:
        s = str(v)
    return f"{s[:width]:<{width}}"


def table(results: list[dict[str, Any]]) -> str:
    lines = [" ".join(f"{h:<{wd}}" for _, h, wd in COLUMNS)]
    for m in results:
        lines.append(" ".join(_cell(m.get(k), wd) for k, _, wd in COLUMNS))
    return "\n".join(lines)
