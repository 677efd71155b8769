# SPDX-License-Identifier: Apache-2.0
"""Scripted actors: an OpenSCENARIO storyboard evaluated every tick of lcp's world.

The storyboard (parsed by lcptools.formats.xosc into the frozen spec classes below) is
run by a ScriptRun that the world creates (World.script) and calls each tick:
before_step(world) evaluates the triggers on the state at time t and starts, overrides and
completes events; move(world, n, dt) moves a scripted neighbour by its running speed and lane
change actions (others keep their speed and lane); request(world, segment) is the driver's
request from the host's lane change actions; stopped is set by the stop trigger.

Semantics (OpenSCENARIO 1.x, the subset lcp reads): an act starts when its start trigger
fires (at once without one) and its events wait in standby for theirs; an event that starts
with priority override (overwrite) stops the other running events of its maneuver, skip
does not start while one runs, parallel runs beside them; an action replaces the running
action of the same kind (speed or lane) on the same entity; an event completes when its
actions have, and runs again up to maximumExecutionCount. A condition's edge is taken
against its value at the previous tick (a condition true from the first tick has no rising
edge) and its delay shifts its result. Element state changes are seen by conditions at the
next tick.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

HOST = -1  # entity id of the host in the spec

RULES = {"greaterThan": lambda a, b: a > b, "lessThan": lambda a, b: a < b,
         "equalTo": lambda a, b: abs(a - b) < 1e-9, "greaterOrEqual": lambda a, b: a >= b,
         "lessOrEqual": lambda a, b: a <= b, "notEqualTo": lambda a, b: abs(a - b) >= 1e-9}


@dataclass(frozen=True)
class Condition:
    name: str
    kind: str  # time | state | distance | headway
    edge: str = "none"  # rising | falling | risingOrFalling | none
    delay_s: float = 0.0
    rule: str = "greaterThan"
    value: float = 0.0
    # state
    ref: str = ""
    state: str = ""
    # distance / headway
    triggering: tuple[int, ...] = ()
    all_entities: bool = False
    entity: int = 0
    dist_type: str = "longitudinal"  # longitudinal | lateral | cartesianDistance
    freespace: bool = True


@dataclass(frozen=True)
class Trigger:
    groups: tuple[tuple[Condition, ...], ...]  # any group; all conditions of a group


@dataclass(frozen=True)
class Action:
    name: str
    entity: int
    kind: str  # speed | lane
    shape: str = "step"  # step | linear | cubic | sinusoidal
    dimension: str = "time"  # time | distance | rate
    dyn_value: float = 0.0
    # speed
    speed_mps: float | None = None  # absolute target
    rel_entity: int | None = None  # relative target (speed or lane)
    rel_value: float = 0.0
    rel_factor: bool = False  # speedTargetValueType factor (else delta)
    continuous: bool = False
    # lane (lcp lane index 0 = rightmost)
    lane: int | None = None
    lane_offset_m: float = 0.0


@dataclass(frozen=True)
class Event:
    name: str
    maneuver: str
    priority: str  # override | skip | parallel
    max_count: int
    start: Trigger | None
    actions: tuple[Action, ...]


@dataclass(frozen=True)
class Act:
    name: str
    start: Trigger | None
    stop: Trigger | None
    maneuvers: tuple[tuple[str, tuple[Event, ...]], ...]  # (maneuver name, its events)


@dataclass(frozen=True)
class Storyboard:
    """What lcp.world runs: acts, the stop trigger and which entities it moves."""
    acts: tuple[Act, ...]
    stop: Trigger | None
    aliases: tuple[tuple[str, str], ...]  # action name -> the event it belongs to (its state is the event's)
    names: tuple[tuple[int, str], ...]  # entity id -> scenario name
    lengths: tuple[tuple[int, float, float], ...]  # entity id, length, width (host too)
    lane_width_m: float
    lanes: int
    initial: tuple[tuple[int, float, float], ...] = ()  # neighbour id, s, d at t = 0 (exact, off-centre)

    def start(self, world: Any) -> "ScriptRun":
        return ScriptRun(self, world)

    def moved(self) -> set[int]:
        return {a.entity for act in self.acts for _, evs in act.maneuvers for e in evs for a in e.actions} - {HOST}


@dataclass
class _Running:
    action: Action
    event: str
    t0: float
    start: float  # v0 or d0
    goal: float  # vt or d_goal
    duration_s: float
    done: bool = False


@dataclass
class _CondState:
    prev: bool | None = None
    history: list[tuple[float, bool]] = field(default_factory=list)


class ScriptRun:
    def __init__(self, sb: Storyboard, world: Any) -> None:
        self.sb = sb
        self.stopped = False
        self.moved = sb.moved()
        self.aliases = dict(sb.aliases)
        self.dims = {i: (ln, wd) for i, ln, wd in sb.lengths}
        self.state: dict[str, str] = {}  # element name -> standby | running | complete
        self.count: dict[str, int] = {}
        self.transitions: set[tuple[str, str]] = set()  # seen this tick (from the last one)
        self._new_transitions: set[tuple[str, str]] = set()
        self.cond: dict[int, _CondState] = {}
        self.long: dict[int, _Running] = {}
        self.lat: dict[int, _Running] = {}
        self.request_dir = 0
        self.request_goal: int | None = None
        self.request_event = ""
        self.segment = 0
        for eid, s0, d0 in sb.initial:
            for n in world.nbs:
                if n.id == eid:
                    n.s, n.d = s0, d0
        for act in sb.acts:
            self.state[act.name] = "standby"
            for man, evs in act.maneuvers:
                self.state[man] = "standby"
                for e in evs:
                    self.state[e.name] = "standby"
                    self.count[e.name] = 0

    # ---- bodies --------------------------------------------------------------------

    def _body(self, world: Any, eid: int) -> tuple[float, float, float, float, float]:
        """s, d, v, length, width of an entity at the current time."""
        if eid == HOST:
            h = world.host
            return h.s, h.d, h.v, world.sc.host.length_m, world.sc.host.width_m
        for n in world.nbs:
            if n.id == eid:
                return n.s, n.d, n.v, n.length, n.width
        raise KeyError(eid)

    def _lane(self, world: Any, eid: int) -> int:
        return int(world.lane_of(self._body(world, eid)[1]))

    # ---- conditions ----------------------------------------------------------------

    def _raw(self, world: Any, c: Condition) -> bool:
        rule = RULES[c.rule]
        if c.kind == "time":
            return rule(world.t, c.value)
        if c.kind == "state":
            ref = self.aliases.get(c.ref, c.ref) if c.ref not in self.state else c.ref
            st = self.state.get(ref, "standby")
            if c.state.endswith("State"):
                return st == {"standbyState": "standby", "runningState": "running",
                              "completeState": "complete"}[c.state]
            return (ref, c.state) in self.transitions
        vals = []
        rs, rd, rv, rl, rw = self._body(world, c.entity)
        for e in c.triggering:
            s, d, v, ln, wd = self._body(world, e)
            ds, dd = abs(s - rs), abs(d - rd)
            if c.freespace:
                ds, dd = max(0.0, ds - 0.5 * (ln + rl)), max(0.0, dd - 0.5 * (wd + rw))
            if c.kind == "distance":
                x = ds if c.dist_type == "longitudinal" else dd if c.dist_type == "lateral" else math.hypot(ds, dd)
            else:  # headway of the triggering entity to the reference ahead of it
                x = ds / v if rs > s and v > 0.01 else math.inf
            vals.append(rule(x, c.value))
        return all(vals) if c.all_entities else any(vals)

    def _condition(self, world: Any, c: Condition) -> bool:
        st = self.cond.setdefault(id(c), _CondState())
        now = self._raw(world, c)
        prev = st.prev
        st.prev = now
        if c.edge == "none":
            val = now
        elif prev is None:
            val = False
        elif c.edge == "rising":
            val = now and not prev
        elif c.edge == "falling":
            val = prev and not now
        else:
            val = now != prev
        if c.delay_s <= 0:
            return val
        # The result delay_s ago (edges are instants: kept until they are read once).
        st.history.append((world.t, val))
        due = [x for x in st.history if x[0] <= world.t - c.delay_s + 1e-9]
        st.history = [x for x in st.history if x[0] > world.t - c.delay_s + 1e-9]
        return any(v for _, v in due) if c.edge != "none" else (due[-1][1] if due else False)

    def _trigger(self, world: Any, tr: Trigger | None) -> bool:
        if tr is None:
            return True
        # Every condition is evaluated every tick (their edges need it).
        res = [all([self._condition(world, c) for c in g]) for g in tr.groups]
        return any(res)

    # ---- storyboard ----------------------------------------------------------------

    def _set(self, name: str, state: str, transition: str) -> None:
        self.state[name] = state
        self._new_transitions.add((name, transition))

    def before_step(self, world: Any) -> None:
        self.transitions, self._new_transitions = self._new_transitions, set()
        # Every trigger is evaluated each tick, so edges are measured tick to tick.
        fired = {}
        for act in self.sb.acts:
            fired[act.name] = self._trigger(world, act.start)
            fired[act.name + "\0stop"] = self._trigger(world, act.stop) if act.stop is not None else False
            for _, evs in act.maneuvers:
                for e in evs:
                    fired[e.name] = self._trigger(world, e.start)
        if self.sb.stop is not None and self._trigger(world, self.sb.stop):
            self.stopped = True
        self._finish_actions(world)
        for act in self.sb.acts:
            st = self.state[act.name]
            if st == "standby" and fired[act.name]:
                self._set(act.name, "running", "startTransition")
                for man, _ in act.maneuvers:
                    self._set(man, "running", "startTransition")
            if self.state[act.name] != "running":
                continue
            if fired[act.name + "\0stop"]:
                for man, evs in act.maneuvers:
                    for e in evs:
                        if self.state[e.name] == "running":
                            self._stop_event(e, "stopTransition")
                    self._set(man, "complete", "stopTransition")
                self._set(act.name, "complete", "stopTransition")
                continue
            for man, evs in act.maneuvers:
                for e in evs:
                    if self.state[e.name] == "standby" and fired[e.name]:
                        self._start_event(world, e, evs)
                if all(self.state[e.name] == "complete" for e in evs) and self.state[man] == "running":
                    self._set(man, "complete", "endTransition")
            if all(self.state[m] == "complete" for m, _ in act.maneuvers):
                self._set(act.name, "complete", "endTransition")

    def _stop_event(self, e: Event, transition: str) -> None:
        for dom in (self.long, self.lat):
            for k in [k for k, r in dom.items() if r.event == e.name]:
                del dom[k]
        if self.request_event == e.name:
            self.request_event = ""
        self._set(e.name, "complete", transition)

    def _start_event(self, world: Any, e: Event, siblings: tuple[Event, ...]) -> None:
        others = [o for o in siblings if o is not e and self.state[o.name] == "running"]
        if e.priority == "skip" and others:
            self._new_transitions.add((e.name, "skipTransition"))
            return
        if e.priority == "override":
            for o in others:
                self._stop_event(o, "stopTransition")
        self._set(e.name, "running", "startTransition")
        for a in e.actions:
            self._start_action(world, e, a)

    def _start_action(self, world: Any, e: Event, a: Action) -> None:
        s, d, v, _, _ = self._body(world, a.entity)
        w = self.sb.lane_width_m
        if a.kind == "lane":
            if a.lane is not None:
                goal = a.lane
            else:
                assert a.rel_entity is not None
                goal = self._lane(world, a.rel_entity) + int(a.rel_value)
            goal = min(max(goal, 0), self.sb.lanes - 1)
            if a.entity == HOST:
                cur = self._lane(world, HOST)
                self.request_dir = 0 if goal == cur else (1 if goal > cur else 2)
                self.request_goal = goal if goal != cur else None
                self.request_event = e.name if goal != cur else ""
                return
            d_goal = goal * w + a.lane_offset_m
            T = a.dyn_value if a.dimension == "time" else (
                a.dyn_value / max(v, 0.1) if a.dimension == "distance" else abs(d_goal - d) / max(a.dyn_value, 1e-3))
            self.lat[a.entity] = _Running(a, e.name, world.t, d, d_goal, 0.0 if a.shape == "step" else T)
            return
        vt = self._speed_target(world, a, v)
        dv = vt - v
        if a.shape == "step":
            T = 0.0
        elif a.dimension == "time":
            T = a.dyn_value
        elif a.dimension == "rate":
            T = abs(dv) / max(a.dyn_value, 1e-3)
        else:
            T = 2.0 * a.dyn_value / max(v + vt, 0.1)
        self.long[a.entity] = _Running(a, e.name, world.t, v, vt, T)

    def _speed_target(self, world: Any, a: Action, v: float) -> float:
        if a.speed_mps is not None:
            return a.speed_mps
        assert a.rel_entity is not None
        rv = self._body(world, a.rel_entity)[2]
        return max(0.0, rv * a.rel_value if a.rel_factor else rv + a.rel_value)

    def _finish_actions(self, world: Any) -> None:
        """Events whose actions have all ended complete (and return to standby to run again)."""
        if self.request_event and self.request_goal is not None and self._lane(world, HOST) == self.request_goal \
                and self.segment == 3:
            self.request_dir = 0
            self.request_goal = None
            self.request_event = ""
        active = {r.event for r in self.long.values() if not r.done} | {r.event for r in self.lat.values() if not r.done}
        if self.request_event:
            active.add(self.request_event)
        for act in self.sb.acts:
            for _, evs in act.maneuvers:
                for e in evs:
                    if self.state[e.name] == "running" and e.name not in active:
                        self.count[e.name] += 1
                        self._set(e.name, "complete" if self.count[e.name] >= e.max_count else "standby",
                                  "endTransition")

    # ---- motion --------------------------------------------------------------------

    def moves(self, nid: int) -> bool:
        return nid in self.moved

    @staticmethod
    def _shape(shape: str, u: float) -> float:
        u = min(max(u, 0.0), 1.0)
        if shape == "linear":
            return u
        if shape == "cubic":
            return u * u * (3.0 - 2.0 * u)
        if shape == "sinusoidal":
            return 0.5 * (1.0 - math.cos(math.pi * u))
        return 1.0

    def move(self, world: Any, n: Any, dt: float) -> None:
        t1 = world.t + dt
        r = self.long.get(n.id)
        v_new = n.v
        if r is not None:
            if r.action.continuous:
                r.goal = self._speed_target(world, r.action, n.v)
            u = 1.0 if r.duration_s <= 0 else (t1 - r.t0) / r.duration_s
            v_new = r.start + (r.goal - r.start) * self._shape(r.action.shape, u)
            if u >= 1.0 and not r.action.continuous:
                r.done = True
        n.a = (v_new - n.v) / dt
        n.v = max(0.0, v_new)
        n.s += n.v * dt
        q = self.lat.get(n.id)
        if q is not None and not q.done:
            u = 1.0 if q.duration_s <= 0 else (t1 - q.t0) / q.duration_s
            d_new = q.start + (q.goal - q.start) * self._shape(q.action.shape, u)
            n.vd = (d_new - n.d) / dt
            n.d = d_new
            n.lc_active, n.d_start, n.d_goal = True, q.start, q.goal
            if u >= 1.0:
                q.done = True
                n.lc_active = False
                n.vd = 0.0
        else:
            n.vd = 0.0

    def request(self, world: Any, segment: int) -> int:
        self.segment = segment  # the planner's segment: COMPLETE (3) ends a host lane change action
        return self.request_dir
