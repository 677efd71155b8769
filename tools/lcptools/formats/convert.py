# SPDX-License-Identifier: Apache-2.0
"""`lcp convert IN OUT`: lcp YAML -> OpenSCENARIO (+ its OpenDRIVE road) and OpenSCENARIO ->
lcp YAML."""

from __future__ import annotations

import dataclasses
import sys
from pathlib import Path
from typing import Any

import yaml

from lcptools import formats, scenario
from lcptools.formats import script as sp


class ConvertError(scenario.ScenarioError):
    pass


def _storyboard_request(sc: scenario.Scenario, src: Path) -> dict[str, Any] | None:
    """The request of a storyboard that YAML can say: host lane changes at simulation times,
    nothing else moving. Error naming the first thing YAML cannot say."""
    sb = sc.script
    if sb is None:
        return None
    assert isinstance(sb, sp.Storyboard)
    hint = "; run the .xosc itself with `lcp run`"
    lanes = {n.id: n.lane for n in sc.neighbours}
    if any(abs(d - lanes[i] * sc.road.lane_width_m) > 1e-9 for i, _, d in sb.initial):
        raise ConvertError(f"{src}: a vehicle starts off its lane centre, which lcp YAML cannot say{hint}")
    out: dict[str, Any] = {"direction": "none"}
    for act in sb.acts:
        if act.stop is not None or (act.start is not None and not _at_zero(act.start)):
            raise ConvertError(f"{src}: act {act.name}: a start or stop trigger lcp YAML cannot say{hint}")
        for _, evs in act.maneuvers:
            for e in evs:
                for a in e.actions:
                    if a.entity != sp.HOST:
                        name = dict(sb.names).get(a.entity, a.entity)
                        raise ConvertError(f"{src}: event {e.name}: an action on {name}, which lcp YAML says only "
                                           f"for files lcp wrote (lcp.behaviour){hint}")
                    t = _time_of(e.start)
                    if t is None:
                        raise ConvertError(f"{src}: event {e.name}: a trigger other than a simulation time, which "
                                           f"lcp YAML cannot say{hint}")
                    if a.lane is None and a.rel_entity != sp.HOST:
                        raise ConvertError(f"{src}: event {e.name}: a host lane change relative to another "
                                           f"vehicle{hint}")
                    step = (a.lane - sc.host.lane) if a.lane is not None else int(a.rel_value)
                    if step == 0:
                        out["withdraw_at_s"] = t
                    elif out["direction"] != "none":
                        raise ConvertError(f"{src}: event {e.name}: a second request, which lcp YAML cannot "
                                           f"say{hint}")
                    else:
                        out.update(direction="left" if step > 0 else "right", at_s=t)
    return out


def _at_zero(tr: sp.Trigger) -> bool:
    t = _time_of(tr)
    return t is not None and t <= 0.0


def _time_of(tr: sp.Trigger | None) -> float | None:
    if tr is None:
        return 0.0
    if len(tr.groups) == 1 and len(tr.groups[0]) == 1:
        c = tr.groups[0][0]
        if c.kind == "time" and c.rule in ("greaterThan", "greaterOrEqual") and c.delay_s == 0:
            return c.value
    return None


def to_yaml(sc: scenario.Scenario, src: Path | None = None) -> dict[str, Any]:
    """The lcp YAML mapping of a scenario (scenario.parse gives it back)."""
    src = src or sc.path or Path("<scenario>")
    if sc.road.curvature_points:
        raise ConvertError(f"{src}: the road's curvature varies (a spiral), which lcp YAML cannot say; run the "
                           "file itself with `lcp run`")
    req = dataclasses.asdict(sc.request)
    scripted = _storyboard_request(sc, src)
    if scripted is not None:
        req = {**req, **scripted}
    expect = {k: v for k, v in dataclasses.asdict(sc.expect).items() if v is not None}
    road = {k: v for k, v in dataclasses.asdict(sc.road).items() if k != "curvature_points"}

    def beh(b: dict[str, Any]) -> Any:
        if b["type"] == "constant":
            return "constant"
        return {k: ([list(p) for p in v] if k == "points" else v) for k, v in b.items()
                if not (b["type"] == "lane_change" and k == "speed_mps" and v is None)}

    return {"name": sc.name, "description": sc.description, "duration_s": sc.duration_s, "road": road,
            "host": dataclasses.asdict(sc.host), "request": req, "planner": dict(sc.planner),
            "neighbours": [{"id": n.id, "lane": n.lane, "gap_m": n.gap_m, "speed_mps": n.speed_mps,
                            "length_m": n.length_m, "width_m": n.width_m, "behaviour": beh(n.behaviour)}
                           for n in sc.neighbours],
            "expect": expect}


def convert(src: Path, dst: Path, host: str | None = None) -> list[Path]:
    a, b = src.suffix.lower(), dst.suffix.lower()
    try:
        return _convert(src, dst, a, b, host)
    except OSError as e:
        raise ConvertError(f"{dst}: cannot write: {e.strerror}") from None


def _convert(src: Path, dst: Path, a: str, b: str, host: str | None) -> list[Path]:
    if (a, b) in ((".yaml", ".xosc"), (".yml", ".xosc"), (".xosc", ".yaml"), (".xosc", ".yml")):
        dst.parent.mkdir(parents=True, exist_ok=True)
    if a in (".yaml", ".yml") and b == ".xosc":
        from lcptools.formats import xosc_write

        sc = formats.load(src)
        return list(xosc_write.write(sc, dst))
    if a == ".xosc" and b in (".yaml", ".yml"):
        sc = formats.load(src, host=host)
        data = to_yaml(sc, src)
        scenario.parse(data, str(dst))  # what is written must load
        dst.write_text(yaml.safe_dump(data, sort_keys=False, width=110))
        return [dst]
    raise ConvertError(f"{src} -> {dst}: lcp converts .yaml -> .xosc and .xosc -> .yaml")


def main(args: Any) -> int:
    try:
        files = convert(Path(args.src), Path(args.dst), host=args.host)
    except (scenario.ScenarioError, ValueError) as e:
        print(f"lcp convert: {e}", file=sys.stderr)
        return 2
    print("wrote " + ", ".join(str(f) for f in files))
    return 0


def add_parser(sub: Any) -> None:
    p = sub.add_parser("convert", help="convert scenarios: lcp YAML <-> OpenSCENARIO (.xosc + .xodr)",
                       description="Convert an lcp YAML scenario to OpenSCENARIO 1.2 (OUT.xosc and its road "
                       "OUT.xodr beside it), or an OpenSCENARIO file to lcp YAML (what YAML can say: files lcp "
                       "wrote, and storyboards whose only actions are host lane changes at simulation times). "
                       "See docs/scenario-formats.md.")
    p.add_argument("src", help="input file (.yaml or .xosc)")
    p.add_argument("dst", help="output file (.xosc or .yaml)")
    p.add_argument("--host", default=None, help="OpenSCENARIO input: the host entity (default Ego or hero)")
    p.set_defaults(func=main)
