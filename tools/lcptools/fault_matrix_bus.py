# SPDX-License-Identifier: Apache-2.0
"""The bus-level input-fault matrix (run by test/py/test_fault_matrix_bus.py, tabled in
docs/faults.md by `lcp faults --write`): each input group x bus fault kind x phase of a change,
closed loop through lcp-ecu on the stream transport, with a car arriving in the target
lane (docs/faults.md). Every case: no collision, the command inside the output envelope,
and the fault shown in LCP_STATUS (Faults, or InputError for a value the planner
rejects; a delayed object list or a ghost object carry
no fault a receiver can see: for them only the first two criteria hold).

Phases come from the fault-free run of the scene: the first tick of segment 1, 5 ticks
into the lateral motion, the first motion tick past 0.6 lane widths, and the first tick
of the return. Scenes: tools/scenarios/cutin_abort.yaml (a car moves into the target
lane beside the host as it starts: the host returns) and category_a_gap_beside.yaml (a
follower in the target lane behind the gap) for the phase after the crossing."""

from __future__ import annotations

from concurrent.futures import ProcessPoolExecutor
from dataclasses import replace
from functools import lru_cache
from typing import Any, Callable, Mapping, cast

from lcptools import loop, scenario
from lcptools.dbc import data_id, database, protect
from lcptools.frames import FrameSource, Obj
from lcptools.paths import ROOT
from lcptools.streambus import StreamBus

Frames = list[tuple[int, bytes]]
Mutator = Callable[[int, Frames, FrameSource], Frames]

F_HOST, F_LANE, F_OBJECTS, F_REQUEST, F_SYNC, F_CRC, F_COUNTER, F_OBJLIST = (1 << i for i in range(8))
GROUPS = {  # group: (message name prefixes, fault bits that report it, ticks the fault lasts)
    "host motion": (("HOST_MOTION",), F_HOST | F_CRC | F_COUNTER, 10),
    "host lane": (("HOST_LANE",), F_LANE | F_CRC | F_COUNTER, 10),
    "request": (("LC_REQUEST",), F_REQUEST | F_CRC | F_COUNTER, 20),
    "object list": (("OBJ_",), F_OBJECTS | F_OBJLIST | F_CRC | F_COUNTER, 20),
}
OUT_OF_RANGE = {  # one signal beyond its DBC range, inside its raw bits
    "host motion": ("HOST_MOTION", {"Speed": 100.0}),
    "host lane": ("HOST_LANE", {"HeadingErr": 0.51}),
    "request": ("LC_REQUEST", {"HasEnd": 1, "DistToEnd": 6000.0}),
    "object list": ("OBJ_A_00", {"RelS": 300.0}),
}
KINDS = ("frames lost", "out-of-range raw value", "frozen alive counter", "bad CRC")
OBJECT_KINDS = ("object list delayed 100 ms", "object list delayed 300 ms", "ghost object 1 cycle",
                "ghost object 5 cycles")
PHASES = ("behaviour segment", "motion before the crossing", "motion after the crossing", "aborting")
SCENES = {"cutin_abort": ROOT / "tools" / "scenarios" / "cutin_abort.yaml",
          "category_a_gap_beside": ROOT / "tools" / "scenarios" / "category_a_gap_beside.yaml"}
A_MIN, A_MAX, JERK_MAX, A_LAT_MAX, TICK_S = -3.5, 2.0, 2.5, 2.0, 0.02


def _ids(prefixes: tuple[str, ...]) -> set[int]:
    return {m.frame_id for m in database().messages if m.name.startswith(prefixes)}


def _drop(prefixes: tuple[str, ...]) -> Callable[[int, Frames, FrameSource], Frames]:
    ids = _ids(prefixes)
    return lambda k, fr, src: [f for f in fr if f[0] not in ids]


def _corrupt(prefixes: tuple[str, ...]) -> Callable[[int, Frames, FrameSource], Frames]:
    ids = _ids(prefixes)
    return lambda k, fr, src: [(i, bytes([d[0] ^ 0x5A]) + d[1:]) if i in ids else (i, d) for i, d in fr]


def _freeze(prefixes: tuple[str, ...]) -> Callable[[int, Frames, FrameSource], Frames]:
    ids = _ids(prefixes)
    last: dict[int, bytes] = {}
    return lambda k, fr, src: [(i, last.setdefault(i, d)) if i in ids else (i, d) for i, d in fr]


def _reencode(name: str, change: dict) -> Callable[[int, Frames, FrameSource], Frames]:
    msg = database().get_message_by_name(name)

    def f(k: int, fr: Frames, src: FrameSource) -> Frames:
        out = []
        for i, d in fr:
            if i == msg.frame_id:
                sig = dict(cast(Mapping[str, Any], msg.decode(d, decode_choices=False))) | change
                d = protect(data_id(msg) or 0, d[1] & 0x0F, bytes(msg.encode(sig, strict=False)).ljust(8, b"\0"))
            out.append((i, d))
        return out
    return f


def _delay(ticks: int) -> Callable[[int, Frames, FrameSource], Frames]:
    """The object list's frames arrive `ticks` later than sent (the rest on time)."""
    ids = _ids(("OBJ_",))
    queue: list[tuple[int, Frames]] = []

    def f(k: int, fr: Frames, src: FrameSource) -> Frames:
        queue.append((k + ticks, [x for x in fr if x[0] in ids]))
        due = [x for t, xs in queue if t <= k for x in xs]
        queue[:] = [(t, xs) for t, xs in queue if t > k]
        rest = [x for x in fr if x[0] not in ids]
        return rest[:-1] + due + rest[-1:]  # SIM_SYNC stays last
    return f


def _ghost(k0: int, cycles: int) -> Callable[[int, Frames, FrameSource], Frames]:
    """A ghost car 4 m ahead in the lane on the host's left and right (wherever the target
    is), in the next `cycles` object lists from k0: the header counts it, its slot
    frames are well formed."""
    header = database().get_message_by_name("OBJ_HEADER")
    seen = [0]

    def f(k: int, fr: Frames, src: FrameSource) -> Frames:
        if k < k0 or seen[0] >= cycles or not any(i == header.frame_id for i, _ in fr):
            return fr
        seen[0] += 1
        out: Frames = []
        for i, d in fr:
            if i == header.frame_id:
                sig = dict(cast(Mapping[str, Any], header.decode(d, decode_choices=False)))
                n = int(sig["Count"])
                sig["Count"] = n + 2
                d = protect(data_id(header) or 0, d[1] & 0x0F, bytes(header.encode(sig)).ljust(8, b"\0"))
                out.append((i, d))
                for slot, rel_d in ((n, 3.5), (n + 1, -3.5)):
                    o = Obj(id=200 + slot, rel_s=4.0, rel_d=rel_d, rel_vs=0.0)
                    out.append(src.enc.encode(f"OBJ_A_{slot:02d}", {"Id": o.id, "RelS": o.rel_s, "RelD": o.rel_d,
                                                                   "RelVs": o.rel_vs, "Behaviour": 0}))
                    out.append(src.enc.encode(f"OBJ_B_{slot:02d}", {"Id": o.id, "RelVd": 0.0, "Accel": 0.0,
                                                                   "Length": 4.5, "Width": 1.8, "Heading": 0.0}))
            else:
                out.append((i, d))
        return out
    return f


def _between(k0: int, k1: int, fn: Callable[[int, Frames, FrameSource], Frames]) -> Mutator:
    return lambda k, fr, src: fn(k, fr, src) if k0 <= k < k1 else fr


def _run(scene: str, inject: Mutator | None) -> loop.Run:
    sc = scenario.load(SCENES[scene])
    bus = StreamBus(config=None)
    try:
        return loop.run(replace(sc, planner={}), bus, transport="stream", inject=inject)
    finally:
        bus.shutdown()


@lru_cache(maxsize=None)
def _clean_rows(scene: str) -> tuple[dict, ...]:
    """The fault-free run of a scene (once per worker process)."""
    return tuple(_run(scene, None).rows)


def _phase_tick(rows: tuple[dict, ...] | list[dict], phase: str) -> int | None:
    seg = [r["segment"] for r in rows]
    d0 = rows[0]["host_d"]
    if phase == "behaviour segment":
        ks = [k for k, s in enumerate(seg) if s == 1]
    elif phase == "motion before the crossing":
        ks = [k + 5 for k, s in enumerate(seg) if s == 2]
    elif phase == "motion after the crossing":
        ks = [k for k, r in enumerate(rows) if r["segment"] == 2 and abs(r["host_d"] - d0) > 0.6 * 3.5]
    else:
        ks = [k for k, s in enumerate(seg) if s == 5]
    return ks[0] if ks else None


def _scene_of(phase: str) -> str:
    return "category_a_gap_beside" if phase == "motion after the crossing" else "cutin_abort"


def _mutator(group: str, kind: str, k0: int) -> tuple[Mutator, int, bool]:
    """The injector, the fault's length in ticks, and whether a receiver can see it."""
    prefixes, _, n = GROUPS[group]
    if kind == "frames lost":
        return _between(k0, k0 + n, _drop(prefixes)), n, True
    if kind == "out-of-range raw value":
        name, change = OUT_OF_RANGE[group]
        return _between(k0, k0 + n, _reencode(name, change)), n, True
    if kind == "frozen alive counter":
        return _between(k0, k0 + n, _freeze(prefixes)), n, True
    if kind == "bad CRC":
        return _between(k0, k0 + n, _corrupt(prefixes)), n, True
    if kind.startswith("object list delayed"):
        ticks = int(kind.split()[-2]) // 20
        return _between(k0, k0 + 50, _delay(ticks)), 50, False
    cycles = int(kind.split()[2])
    return _ghost(k0, cycles), 5 * cycles, False


def cases() -> list[tuple[str, str, str]]:
    """Every (group, fault kind, phase) of the matrix."""
    out = [(g, k, p) for g in GROUPS for k in KINDS for p in PHASES]
    out += [("object list", k, p) for k in OBJECT_KINDS for p in PHASES]
    return out


def run_case(args: tuple[str, str, str]) -> dict:
    """One case closed loop: collisions, envelope kept, fault visible and reported."""
    group, kind, phase = args
    scene = _scene_of(phase)
    k0 = _phase_tick(_clean_rows(scene), phase)
    if k0 is None:
        return {"case": args, "error": "phase not reached in the clean run"}
    mut, n, visible = _mutator(group, kind, k0)
    rows = _run(scene, mut).rows
    bits = GROUPS[group][1]
    reported = any(r["faults"] & bits or r["input_error"] for r in rows[k0:k0 + n + 10])
    a = [r["cmd_accel"] for r in rows]
    jerk_ok = all(abs(a[i] - a[i - 1]) <= JERK_MAX * TICK_S + 0.011 for i in range(1, len(a)))
    lat_ok = all(abs(r["cmd_curvature"]) * max(r["host_v"], 5.0) ** 2 <= A_LAT_MAX + 0.05 for r in rows)
    return {"case": args, "scene": scene, "collisions": sum(bool(r["collisions"]) for r in rows),
            "envelope": jerk_ok and lat_ok and all(A_MIN - 0.011 <= x <= A_MAX + 0.011 for x in a),
            "visible": visible, "reported": reported, "error": ""}


def run_all(workers: int = 2) -> dict[tuple[str, str, str], dict]:
    """Every case, on `workers` processes (each runs lcp-ecu on the stream transport)."""
    with ProcessPoolExecutor(max_workers=workers) as ex:
        return {m["case"]: m for m in ex.map(run_case, cases())}


def passed(m: dict[str, Any]) -> bool:
    """A case passes: it ran, no collision, the envelope kept, a visible fault reported."""
    return not m["error"] and m["collisions"] == 0 and m["envelope"] and (m["reported"] or not m["visible"])


def _cell(m: dict[str, Any]) -> str:
    if m["error"]:
        return "FAIL: " + m["error"]
    if not passed(m):
        what = [w for w, bad in (("collision", m["collisions"]), ("envelope", not m["envelope"]),
                                 ("not reported", m["visible"] and not m["reported"])) if bad]
        return "FAIL: " + ", ".join(what)
    return "pass, reported" if m["visible"] else "pass"


def table(results: dict[tuple[str, str, str], dict]) -> str:
    """The matrix as a Markdown table: a row per input group and fault kind, a column per phase."""
    lines = ["| input group | fault | " + " | ".join(PHASES) + " |", "|---|---|" + "---|" * len(PHASES)]
    rows: list[tuple[str, str]] = []
    for g, k, _ in cases():
        if (g, k) not in rows:
            rows.append((g, k))
    for g, k in rows:
        lines.append(f"| {g} | {k} | " + " | ".join(_cell(results[(g, k, p)]) for p in PHASES) + " |")
    return "\n".join(lines)
