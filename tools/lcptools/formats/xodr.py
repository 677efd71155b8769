# SPDX-License-Identifier: Apache-2.0
"""OpenDRIVE roads: read the part lcp's world can represent, write lcp roads.

lcp's world is one road in the Frenet frame of its rightmost lane's centre line: a number of
equally wide lanes in one direction, a curvature that may vary along s (lines, arcs and
spirals give a piecewise-linear curvature), flat. Reading takes one road of the file; every
element that this world cannot represent (junctions, several roads, paramPoly3, lane counts
or widths that change, lanes against the reference line where traffic is, slopes) is a
one-line error naming the element's path.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

from lcptools.scenario import ScenarioError

#: Lane types that carry traffic; other types (shoulder, border, ...) may only lie outside them.
DRIVING = {"driving"}
#: Lane types that may flank the driving lanes (nobody drives there in lcp's world).
OUTSIDE = {"shoulder", "border", "none", "sidewalk", "curb", "biking", "restricted", "median", "parking"}


class XodrError(ScenarioError):
    """An OpenDRIVE file lcp cannot represent: names the file and the element."""


@dataclass(frozen=True)
class Segment:
    """One planView geometry: start s, pose, length and curvature at both ends (linear)."""
    s: float
    x: float
    y: float
    hdg: float
    length: float
    k0: float
    k1: float

    def curvature(self, u: float) -> float:
        return self.k0 + (self.k1 - self.k0) * (u / self.length if self.length > 0 else 0.0)

    def heading(self, u: float) -> float:
        return self.hdg + self.k0 * u + 0.5 * (self.k1 - self.k0) * u * u / self.length

    def pose(self, u: float, step_m: float = 0.5) -> tuple[float, float, float]:
        """x, y, heading at u along the segment (arcs and lines exactly, spirals by Simpson's rule)."""
        if self.k0 == self.k1:
            k = self.k0
            if abs(k) < 1e-12:
                return self.x + u * math.cos(self.hdg), self.y + u * math.sin(self.hdg), self.hdg
            h = self.hdg + k * u
            return (self.x + (math.sin(h) - math.sin(self.hdg)) / k,
                    self.y - (math.cos(h) - math.cos(self.hdg)) / k, h)
        n = max(2, int(math.ceil(u / step_m)))
        n += n % 2
        du = u / n
        sx = sy = 0.0
        for i in range(n + 1):
            wgt = 1 if i in (0, n) else (4 if i % 2 else 2)
            h = self.heading(i * du)
            sx += wgt * math.cos(h)
            sy += wgt * math.sin(h)
        return self.x + sx * du / 3, self.y + sy * du / 3, self.heading(u)


@dataclass(frozen=True)
class XodrRoad:
    """One road as lcp's world sees it. Lane i (0 = rightmost in the driving direction) has
    its centre at t = t0_m + i * lane_width_m (t to the left of the reference line)."""
    path: str
    road_id: str
    length_m: float
    lanes: int
    lane_width_m: float
    side: str  # "right": lanes -1..-n drive along s (RHT); "left": lanes 1..n (LHT)
    t0_m: float
    segments: tuple[Segment, ...]

    @property
    def traffic_side(self) -> str:
        return "right" if self.side == "right" else "left"

    def lane_index(self, lane_id: int, where: str) -> int:
        """lcp lane of an OpenDRIVE lane id (error if it is not a driving lane of the road)."""
        idx = self.lanes + lane_id if self.side == "right" else lane_id - 1
        if (lane_id < 0) != (self.side == "right") or not 0 <= idx < self.lanes:
            ids = [-(self.lanes - i) if self.side == "right" else i + 1 for i in range(self.lanes)]
            raise XodrError(f"{where}: lane {lane_id} is not a driving lane of road {self.road_id} "
                            f"(driving lanes {ids})")
        return idx

    def lane_id(self, index: int) -> int:
        return -(self.lanes - index) if self.side == "right" else index + 1

    def ref_curvature(self, s: float) -> float:
        seg = self._segment(s)
        return seg.curvature(s - seg.s)

    def _segment(self, s: float) -> Segment:
        for seg in reversed(self.segments):
            if s >= seg.s:
                return seg
        return self.segments[0]

    def s0(self, s: float) -> float:
        """Arc length of lane 0's centre line from the road start to reference s (exact for
        linear curvature: ds0 = (1 - k t0) ds)."""
        total = 0.0
        for seg in self.segments:
            if s <= seg.s:
                break
            u = min(s, seg.s + seg.length) - seg.s if seg is not self.segments[-1] else s - seg.s
            total += u - self.t0_m * (seg.k0 * u + 0.5 * (seg.k1 - seg.k0) * u * u / seg.length)
        return total

    def curvature0(self, s: float) -> float:
        """Curvature of lane 0's centre line at reference s."""
        k = self.ref_curvature(s)
        return k / (1.0 - k * self.t0_m)

    def curvature_profile(self, s_host: float) -> tuple[float, tuple[tuple[float, float], ...]]:
        """(constant curvature, ()) for a road of one curvature, else (curvature at the host,
        points (s0 from the host, curvature) at every segment end) for Road.curvature_points."""
        ks = {round(seg.k0, 12) for seg in self.segments} | {round(seg.k1, 12) for seg in self.segments}
        base = self.s0(s_host)
        if len(ks) == 1:
            return self.curvature0(s_host), ()
        pts: list[tuple[float, float]] = []
        for seg in self.segments:
            for s in (seg.s, seg.s + seg.length):
                k0 = seg.curvature(s - seg.s)
                pts.append((self.s0(s) - base, k0 / (1.0 - k0 * self.t0_m)))
        return self.curvature0(s_host), tuple(pts)

    def pose(self, s: float, t: float = 0.0) -> tuple[float, float, float]:
        seg = self._segment(s)
        x, y, h = seg.pose(s - seg.s)
        return x - t * math.sin(h), y + t * math.cos(h), h

    def project(self, x: float, y: float, where: str) -> tuple[float, float, float]:
        """(s, t, heading of the road there) of a world point: the nearest reference point,
        refined on the local tangent. Error if it is farther than 50 m from the road."""
        best: tuple[float, float, float, float] | None = None
        step = 1.0
        s = 0.0
        while s <= self.length_m + 1e-9:
            px, py, h = self.pose(s)
            dd = (x - px) ** 2 + (y - py) ** 2
            if best is None or dd < best[0]:
                best = (dd, s, px, py)
            s += step
        assert best is not None
        s = best[1]
        for _ in range(3):
            px, py, h = self.pose(s)
            ds = (x - px) * math.cos(h) + (y - py) * math.sin(h)
            s = min(max(s + ds, 0.0), self.length_m)
        px, py, h = self.pose(s)
        t = -(x - px) * math.sin(h) + (y - py) * math.cos(h)
        if abs((x - px) * math.cos(h) + (y - py) * math.sin(h)) > 0.5 or abs(t) > 50.0:
            raise XodrError(f"{where}: the point ({x:g}, {y:g}) is not on road {self.road_id}")
        return s, t, h


def _num(el: ET.Element, key: str, where: str, default: float | None = None) -> float:
    v = el.get(key)
    if v is None:
        if default is not None:
            return default
        raise XodrError(f"{where}: attribute {key} missing")
    try:
        return float(v)
    except ValueError:
        raise XodrError(f"{where}: attribute {key}={v!r} is not a number") from None


def _const_poly(el: ET.Element, where: str, what: str) -> float:
    """The a of an a + b ds + c ds^2 + d ds^3 record that must be constant."""
    for k in ("b", "c", "d"):
        if abs(_num(el, k, where, 0.0)) > 1e-9:
            raise XodrError(f"{where}: {what} changes along the road ({k}={el.get(k)}); lcp's world has a constant {what}")
    return _num(el, "a", where, 0.0)


def _segments(road: ET.Element, where: str) -> list[Segment]:
    pv = road.find("planView")
    if pv is None:
        raise XodrError(f"{where}/planView: missing")
    out = []
    for i, g in enumerate(pv.findall("geometry")):
        w = f"{where}/planView/geometry[{i}]"
        kids = list(g)
        if len(kids) != 1:
            raise XodrError(f"{w}: expected one of line, arc, spiral")
        kind = kids[0]
        s, x, y, hdg, length = (_num(g, k, w) for k in ("s", "x", "y", "hdg", "length"))
        if kind.tag == "line":
            k0 = k1 = 0.0
        elif kind.tag == "arc":
            k0 = k1 = _num(kind, "curvature", f"{w}/arc")
        elif kind.tag == "spiral":
            k0, k1 = _num(kind, "curvStart", f"{w}/spiral"), _num(kind, "curvEnd", f"{w}/spiral")
        else:
            raise XodrError(f"{w}/{kind.tag}: geometry not supported (lcp reads line, arc and spiral)")
        out.append(Segment(s, x, y, hdg, length, k0, k1))
    if not out:
        raise XodrError(f"{where}/planView: no geometry")
    return out


def _side_lanes(side: ET.Element | None, sign: int, where: str) -> tuple[int, float, float] | None:
    """(driving lanes, width, t of the innermost driving lane's centre from the lane-section
    centre line, signed) of one side, None without driving lanes."""
    if side is None:
        return None
    lanes = sorted(side.findall("lane"), key=lambda ln: abs(int(ln.get("id", "0"))))
    offset = 0.0
    driving: list[tuple[float, float]] = []  # (width, centre |t|)
    state = "inner"
    typ_prev = ""
    for ln in lanes:
        lid = ln.get("id")
        typ = ln.get("type", "none")
        w = f"{where}/lane[@id={lid}]"
        widths = ln.findall("width")
        if ln.findall("border"):
            raise XodrError(f"{w}/border: lane borders not supported (lcp reads lane widths)")
        if not widths:
            raise XodrError(f"{w}: no width")
        first = _const_poly(widths[0], f"{w}/width[0]", "lane width")
        for j, wd in enumerate(widths[1:], 1):
            if abs(_const_poly(wd, f"{w}/width[{j}]", "lane width") - first) > 1e-6:
                raise XodrError(f"{w}/width[{j}]: lane width changes along the road; lcp's world has one lane width")
        if typ in DRIVING:
            if state == "outer":
                raise XodrError(f"{w}: a driving lane outside a {typ_prev} lane; lcp's lanes are side by side")
            state = "driving"
            driving.append((first, offset + 0.5 * first))
        elif typ in OUTSIDE:
            if state == "driving":
                state = "outer"
            typ_prev = typ
        else:
            raise XodrError(f"{w}: lane type {typ!r} not supported (lcp reads driving lanes, flanked by "
                            f"{', '.join(sorted(OUTSIDE))})")
        typ_prev = typ
        offset += first
    if not driving:
        return None
    ws = {round(x[0], 6) for x in driving}
    if len(ws) > 1:
        raise XodrError(f"{where}: driving lanes of different widths {sorted(ws)}; lcp's world has one lane width")
    return len(driving), driving[0][0], sign * driving[0][1]


def read(path: str | Path) -> XodrRoad:
    p = Path(path)
    try:
        root = ET.parse(p).getroot()
    except OSError as e:
        raise XodrError(f"{p}: cannot read: {e.strerror}") from None
    except ET.ParseError as e:
        raise XodrError(f"{p}: not valid XML: {e}") from None
    if root.tag != "OpenDRIVE":
        raise XodrError(f"{p}: /{root.tag}: not an OpenDRIVE file")
    where0 = f"{p}: /OpenDRIVE"
    if root.find("junction") is not None:
        raise XodrError(f"{where0}/junction: junctions not supported (lcp's world is one road)")
    roads = root.findall("road")
    if len(roads) != 1:
        raise XodrError(f"{where0}/road: {len(roads)} roads; lcp's world is one road")
    road = roads[0]
    rid = road.get("id", "?")
    where = f"{where0}/road[@id={rid}]"
    for prof, el in (("elevationProfile", "elevation"), ("lateralProfile", "superelevation")):
        for i, rec in enumerate(road.findall(f"{prof}/{el}")):
            for k in ("a", "b", "c", "d") if el == "superelevation" else ("b", "c", "d"):
                if abs(_num(rec, k, f"{where}/{prof}/{el}[{i}]", 0.0)) > 1e-9:
                    raise XodrError(f"{where}/{prof}/{el}[{i}]: a slope or banking; lcp's world is flat")
    if road.find("lateralProfile/shape") is not None:
        raise XodrError(f"{where}/lateralProfile/shape: lateral shapes not supported; lcp's world is flat")
    segs = _segments(road, where)
    lanes_el = road.find("lanes")
    if lanes_el is None:
        raise XodrError(f"{where}/lanes: missing")
    offsets = lanes_el.findall("laneOffset")
    lane_offset = 0.0
    for i, lo in enumerate(offsets):
        a = _const_poly(lo, f"{where}/lanes/laneOffset[{i}]", "lane offset")
        if i and abs(a - lane_offset) > 1e-9:
            raise XodrError(f"{where}/lanes/laneOffset[{i}]: the lane offset changes along the road")
        lane_offset = a
    rule = road.get("rule", "RHT")
    layout = None
    for i, sec in enumerate(lanes_el.findall("laneSection")):
        w = f"{where}/lanes/laneSection[{i}]"
        right = _side_lanes(sec.find("right"), -1, f"{w}/right")
        left = _side_lanes(sec.find("left"), 1, f"{w}/left")
        if rule == "LHT":
            side, got = "left", left
        else:
            side, got = "right", right
        if got is None:
            raise XodrError(f"{w}: no driving lanes along the reference line ({'left' if rule == 'LHT' else 'right'} "
                            f"lanes of a {rule} road); lcp's world needs lanes in the direction of s")
        n, width, t_inner = got
        t0 = lane_offset + (t_inner - (n - 1) * width if side == "right" else t_inner)
        this = (side, n, round(width, 6), round(t0, 6))
        if layout is None:
            layout = this
        elif this != layout:
            raise XodrError(f"{w}: {n} driving lanes of {width:g} m where the road starts with {layout[1]} of "
                            f"{layout[2]:g} m; lcp's world has a constant lane count and width")
    if layout is None:
        raise XodrError(f"{where}/lanes/laneSection: missing")
    side, n, width, t0 = layout
    if not 1 <= n <= 8 or not 2.5 <= width <= 5.5:
        raise XodrError(f"{where}/lanes: {n} lanes of {width:g} m; lcp's world has 1..8 lanes of 2.5..5.5 m")
    return XodrRoad(path=str(p), road_id=rid, length_m=_num(road, "length", where), lanes=n,
                    lane_width_m=float(width), side=side, t0_m=float(t0), segments=tuple(segs))


def write(path: str | Path, *, lanes: int, lane_width_m: float, curvature_1pm: float, length_m: float,
          traffic_side: str = "right", name: str = "lcp") -> None:
    """An lcp road as OpenDRIVE (scenariogeneration's writer): one road, one line or arc whose
    reference line is lane 0's centre (a constant laneOffset places the lanes), lanes in the
    direction of s: right lanes of an RHT road, or left lanes of an LHT road."""
    from scenariogeneration import xodr  # noqa: local import keeps --help fast

    geom = xodr.Arc(curvature_1pm, length_m) if curvature_1pm != 0.0 else xodr.Line(length_m)
    if traffic_side == "right":
        road = xodr.create_road(geom, id=1, left_lanes=0, right_lanes=lanes, lane_width=lane_width_m)
        road.lanes.add_laneoffset(xodr.LaneOffset(0, (lanes - 0.5) * lane_width_m, 0, 0, 0))
    else:
        road = xodr.create_road(geom, id=1, left_lanes=lanes, right_lanes=0, lane_width=lane_width_m)
        road.lanes.add_laneoffset(xodr.LaneOffset(0, -0.5 * lane_width_m, 0, 0, 0))
        road.rule = xodr.TrafficRule.LHT
    odr = xodr.OpenDrive(name)
    odr.add_road(road)
    odr.adjust_roads_and_lanes()
    odr.write_xml(str(path))
