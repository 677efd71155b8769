# SPDX-License-Identifier: Apache-2.0
"""Evaluation of one closed-loop run: safety, comfort, timing, and the scenario's criteria."""

from __future__ import annotations

import math
from typing import Any

from lcptools.dbc import choice_names, tick_s
from lcptools.loop import Run

# Enum names from the DBC's VAL_ tables of LCP_STATUS (the planner's X-macro lists).
BEH_NAMES = choice_names("LCP_STATUS", "Behaviour")
SEG_NAMES = choice_names("LCP_STATUS", "Segment")
BEH_LANE_CHANGE = {v: k for k, v in BEH_NAMES.items()}["lane_change"]
CAT_NAMES = {v: ("-" if n == "none" else n.upper()) for v, n in choice_names("LCP_STATUS", "Category").items()}
REASONS = choice_names("LCP_STATUS", "Reason")
RULES = choice_names("LCP_STATUS", "LimitingRule")
CHECKS = choice_names("LCP_STATUS", "CheckRule")



def max_in_window(times: list[float], window_s: float) -> int:
    """The most events of the sorted `times` in any half-open window [t, t + window_s)
    (the behaviour-switch criterion of lcp run and lcp sumo). The times are tick instants
    k * dt in floating point: two events exactly window_s apart (a behaviour kept for its
    2 s dwell) differ by 1.9999999999999996 s, so the comparison allows 1 ns."""
    best = 0
    j = 0
    for i in range(len(times)):
        while times[i] - times[j] >= window_s - 1e-9:
            j += 1
        best = max(best, i - j + 1)
    return best

def _p95(xs: list[float]) -> float:
    if not xs:
        return 0.0
    ys = sorted(xs)
    return ys[min(len(ys) - 1, int(math.ceil(0.95 * len(ys))) - 1)]


def crossings_after_abort(rows: list[dict[str, Any]]) -> int:
    """Lane-line crossings of the host's centre after an abort decided on the origin side
    (definition at the top of lcptools/sumo/metrics.py: each crossing
    from an abort decided before the centre crossed, up to the next motion, counts)."""
    n = 0
    last_motion, last_cross, abort_at = 0, -1, None
    for i in range(1, len(rows)):
        seg, prev = rows[i]["segment"], rows[i - 1]["segment"]
        if seg == 2 and prev != 2:
            last_motion, abort_at = i, None
        crossed = rows[i]["lane"] != rows[i - 1]["lane"]
        if abort_at is not None and crossed:
            n += 1
        if crossed:
            last_cross = i
        # The row's segment answers the row's host state: a crossing on the tick of the
        # decision is a crossing before it.
        if seg == 5 and prev != 5 and last_cross < last_motion:
            abort_at = i
    return n


def evaluate(run: Run) -> dict[str, Any]:
    sc = run.scenario
    rows = run.rows
    dt = tick_s()
    w = sc.road.lane_width_m
    hl = sc.host.length_m
    lengths = {n.id: n.length_m for n in sc.neighbours}
    widths = {n.id: n.width_m for n in sc.neighbours}
    # Comfort.
    lon_a = [r["host_a"] for r in rows]
    lat_a = [r["host_v"] ** 2 * r["host_kappa"] for r in rows]
    lon_j = [(b - a) / dt for a, b in zip(lon_a, lon_a[1:])]
    lat_j = [(b - a) / dt for a, b in zip(lat_a, lat_a[1:])]
    # Gaps, TTC and headway to every neighbour sharing the host's lane (by body overlap).
    per: dict[int, dict[str, float]] = {}
    for r in rows:
        for nid, s, d, v, _a in r["neighbours"]:
            if abs(d - r["host_d"]) >= 0.5 * (widths[nid] + sc.host.width_m):
                continue
            gap = abs(s - r["host_s"]) - 0.5 * (lengths[nid] + hl)
            ahead = s > r["host_s"]
            closing = (r["host_v"] - v) if ahead else (v - r["host_v"])
            e = per.setdefault(nid, {"min_gap_m": math.inf, "min_ttc_s": math.inf, "min_headway_s": math.inf})
            e["min_gap_m"] = min(e["min_gap_m"], gap)
            if closing > 0.1 and gap > 0:
                e["min_ttc_s"] = min(e["min_ttc_s"], gap / closing)
            follower_v = r["host_v"] if ahead else v
            if follower_v > 0.5 and gap > 0:
                e["min_headway_s"] = min(e["min_headway_s"], gap / follower_v)
    # Timeline of segment / behaviour / reason changes (with the limiting rule there), and
    # how many ticks each rule bound the command.
    timeline = []
    last = None
    rule_ticks: dict[str, int] = {}
    check_ticks: dict[str, int] = {}
    for r in rows:
        rule = RULES.get(r["limiting_rule"], "?")
        rule_ticks[rule] = rule_ticks.get(rule, 0) + 1
        check = CHECKS.get(r["check_rule"], "?")
        if check != "none":
            check_ticks[check] = check_ticks.get(check, 0) + 1
        key = (r["segment"], r["behaviour"], r["reason"])
        if key != last:
            timeline.append({"t": round(r["t"], 2), "segment": SEG_NAMES.get(r["segment"], "?"),
                             "behaviour": BEH_NAMES.get(r["behaviour"], "?"),
                             "reason": REASONS.get(r["reason"], "?"), "rule": rule, "check": check})
            last = key
    seg1 = [r for r in rows if r["segment"] == 1]
    first_behaviour = BEH_NAMES.get(seg1[0]["behaviour"]) if seg1 else None
    motion = [r for r in rows if r["segment"] == 2]
    t_start = motion[0]["t"] if motion else None
    complete = [r for r in rows if r["segment"] == 3]
    t_complete = complete[0]["t"] if complete else None
    s_complete = complete[0]["host_s"] if complete else None
    aborted = any(r["segment"] == 5 for r in rows)
    cancelled = any(r["segment"] == 4 and REASONS.get(r["reason"], "").startswith("cancel") for r in rows)
    categories = sorted({CAT_NAMES[r["category"]] for r in seg1 if r["category"]})
    # Braking imposed on the new follower: the lowest acceleration of any neighbour that
    # ends behind the host in its final lane, from the start of the motion on.
    follower_brake = 0.0
    if t_start is not None:
        final = rows[-1]
        behind = {nid for nid, s, d, v, a in final["neighbours"]
                  if s < final["host_s"] and round(d / w) == final["lane"]}
        for r in rows:
            if r["t"] >= t_start:
                for nid, s, d, v, a in r["neighbours"]:
                    if nid in behind:
                        follower_brake = max(follower_brake, -a)
    end_ok = None
    if sc.road.end_m is not None:
        end_ok = s_complete is not None and s_complete < sc.road.end_m
    collisions = rows[-1]["collisions"] if rows else []
    # Segment-1 behaviour switches (the most in any 2 s), the front bumper's furthest s
    # while the host is in the lane it started in,
    # and returns to the origin lane after the host's centre had crossed into the target.
    # Taking the gap (a switch to lane_change: the start of the change, which segment 1
    # exists to reach) is not a behaviour switch; leaving lane_change again is.
    switches = [b["t"] for a, b in zip(rows, rows[1:])
                if a["segment"] == 1 and b["segment"] == 1 and a["behaviour"] != b["behaviour"]
                and b["behaviour"] != BEH_LANE_CHANGE]
    max_sw = max_in_window(switches, 2.0)
    max_front = max((r["host_s"] for r in rows if r["lane"] == sc.host.lane), default=0.0) + 0.5 * hl
    origin = sc.host.lane
    crossed = False
    returns = 0
    for a, b in zip(rows, rows[1:]):
        if a["lane"] == origin and b["lane"] != origin:
            crossed = True
        elif crossed and a["lane"] != origin and b["lane"] == origin:
            returns += 1
    m = {
        "scenario": sc.name, "transport": run.transport, "ticks": len(rows),
        "collision": bool(collisions), "collided_with": collisions,
        "first_behaviour": first_behaviour, "categories": categories,
        "lane_change_start_s": t_start, "lateral_duration_s": motion[0]["t_lateral"] if motion else None,
        "complete_s": t_complete, "complete_distance_m": s_complete,
        "aborted": aborted, "cancelled": cancelled, "final_lane": rows[-1]["lane"] if rows else None,
        "end_constraint_met": end_ok,
        "peak_lon_accel_mps2": max((abs(x) for x in lon_a), default=0.0), "p95_lon_accel_mps2": _p95([abs(x) for x in lon_a]),
        "peak_lat_accel_mps2": max((abs(x) for x in lat_a), default=0.0), "p95_lat_accel_mps2": _p95([abs(x) for x in lat_a]),
        "peak_lon_jerk_mps3": max((abs(x) for x in lon_j), default=0.0), "p95_lon_jerk_mps3": _p95([abs(x) for x in lon_j]),
        "peak_lat_jerk_mps3": max((abs(x) for x in lat_j), default=0.0), "p95_lat_jerk_mps3": _p95([abs(x) for x in lat_j]),
        "neighbours": {str(k): v for k, v in per.items()},
        "follower_brake_mps2": follower_brake,
        "max_switches_per_2s": max_sw, "max_front_m": max_front, "returns_after_crossing": returns,
        "crossings_after_abort": crossings_after_abort(rows),
        "timeline": timeline,
        "rule_ticks": dict(sorted(rule_ticks.items())),
        "check_ticks": dict(sorted(check_ticks.items())),
        "sim_s_per_wall_s": (len(rows) * dt / run.wall_s) if run.wall_s > 0 else None,
        # What the bus could not carry as asked (saturated to the DBC range, objects beyond
        # the slots) and the lockstep resends: a run that needed them says so.
        "bus": dict(run.stats),
    }
    m["criteria"] = criteria(run, m)
    m["passed"] = all(c["ok"] for c in m["criteria"])
    return m


def criteria(run: Run, m: dict[str, Any]) -> list[dict[str, Any]]:
    e = run.scenario.expect
    out: list[dict[str, Any]] = []

    def add(name: str, ok: bool, detail: str) -> None:
        out.append({"criterion": name, "ok": bool(ok), "detail": detail})

    if e.no_collision:
        add("no_collision", not m["collision"], f"collided with {m['collided_with']}" if m["collision"] else "none")
    if e.behaviours is not None:
        add("behaviours", m["first_behaviour"] in e.behaviours, f"first {m['first_behaviour']}, expected {e.behaviours}")
    if e.final_lane is not None:
        add("final_lane", m["final_lane"] == e.final_lane, f"lane {m['final_lane']}, expected {e.final_lane}")
    if e.complete_before_s is not None:
        ok = m["complete_s"] is not None and m["complete_s"] <= e.complete_before_s
        add("complete_before_s", ok, f"completed at {m['complete_s']}, limit {e.complete_before_s}")
    if e.aborted is not None:
        add("aborted", m["aborted"] == e.aborted, f"aborted={m['aborted']}")
    if e.cancelled is not None:
        add("cancelled", m["cancelled"] == e.cancelled, f"cancelled={m['cancelled']}")
    if e.categories is not None:
        missing = [c for c in e.categories if c not in m["categories"]]
        add("categories", not missing, f"seen {m['categories']}, expected {e.categories}")
    if e.max_abs_accel_mps2 is not None:
        add("max_abs_accel", m["peak_lon_accel_mps2"] <= e.max_abs_accel_mps2 + 1e-6,
            f"peak {m['peak_lon_accel_mps2']:.2f} <= {e.max_abs_accel_mps2}")
    if e.max_abs_jerk_mps3 is not None:
        add("max_abs_jerk", m["peak_lon_jerk_mps3"] <= e.max_abs_jerk_mps3 + 1e-6,
            f"peak {m['peak_lon_jerk_mps3']:.2f} <= {e.max_abs_jerk_mps3}")
    if e.never_past_m is not None:
        add("never_past_m", m["max_front_m"] <= e.never_past_m, f"front bumper at most {m['max_front_m']:.1f} m, "
            f"limit {e.never_past_m}")
    if e.max_switches_per_2s is not None:
        add("max_switches_per_2s", m["max_switches_per_2s"] <= e.max_switches_per_2s,
            f"{m['max_switches_per_2s']} switches in 2 s, limit {e.max_switches_per_2s}")
    if e.no_return_after_crossing is not None:
        add("no_return_after_crossing", (m["returns_after_crossing"] == 0) == e.no_return_after_crossing,
            f"{m['returns_after_crossing']} returns after the crossing")
    if e.no_crossing_after_abort is not None:
        add("no_crossing_after_abort", (m["crossings_after_abort"] == 0) == e.no_crossing_after_abort,
            f"{m['crossings_after_abort']} lane-line crossings after an abort decided on the origin side")
    if e.limiting_rules is not None:
        missing = [x for x in e.limiting_rules if not m["rule_ticks"].get(x)]
        add("limiting_rules", not missing, f"bound the command: {m['rule_ticks']}, expected {e.limiting_rules}")
    if e.before_end is not None:
        add("before_end", bool(m["end_constraint_met"]) == e.before_end,
            f"completed at s={m['complete_distance_m']}, end at {run.scenario.road.end_m}")
    return out


#: What the columns of table() mean (shown by `lcp run --help` and `lcp demo --help`).
LEGEND = ("table columns: pass = all criteria met; first = the first segment-1 behaviour; cat = state "
          "categories seen (A-D); start / done = time of the lateral start / of completion [s]; lane = final "
          "lane; abort = the change was aborted; min gap = the smallest bumper gap to any neighbour [m]; "
          "a_pk = peak longitudinal acceleration [m/s^2]; aLat = peak lateral acceleration [m/s^2]; "
          "j_pk = peak longitudinal jerk [m/s^3]; - = did not happen.")


def table(results: list[dict[str, Any]]) -> str:
    """A fixed-width summary table of several evaluations (columns: LEGEND)."""
    cols = [("scenario", 24), ("pass", 5), ("first", 11), ("cat", 7), ("start", 6), ("done", 6), ("lane", 4),
            ("abort", 5), ("min gap", 7), ("a_pk", 5), ("aLat", 5), ("j_pk", 5)]
    lines = [" ".join(f"{n:<{w}}" for n, w in cols)]
    for m in results:
        gaps = [v["min_gap_m"] for v in m["neighbours"].values() if math.isfinite(v["min_gap_m"])]

        def f(x: Any, nd: int = 1) -> str:
            return "-" if x is None else (f"{x:.{nd}f}" if isinstance(x, float) else str(x))

        vals = [m["scenario"], "PASS" if m["passed"] else "FAIL", f(m["first_behaviour"]), ",".join(m["categories"]) or "-",
                f(m["lane_change_start_s"]), f(m["complete_s"]), f(m["final_lane"]), "yes" if m["aborted"] else "no",
                f(min(gaps)) if gaps else "-", f(m["peak_lon_accel_mps2"]), f(m["peak_lat_accel_mps2"]),
                f(m["peak_lon_jerk_mps3"])]
        lines.append(" ".join(f"{str(v)[:w]:<{w}}" for v, (_, w) in zip(vals, cols)))
    return "\n".join(lines)
