# SPDX-License-Identifier: Apache-2.0
"""A user's OpenDRIVE road as the road of a SUMO world (`road.opendrive: FILE`).

The road is read with lcptools.formats.xodr (one road, equal lanes along s); a SUMO world's
frame is one line or arc of lane 0's centre from (0, 0) heading +x (lcptools.sumo.road), so the
road must have one curvature (lines, or arcs of one curvature) and right-hand traffic. The file
is normalised for netconvert: moved and turned so that lane 0's centre starts at (0, 0) heading
+x, and each driving lane given the world's speed limit; `netconvert --opendrive-files` then
builds the net (lcptools.sumo.net.build_net), whose one edge is named `-<road id>`.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from pathlib import Path

from lcptools.formats import xodr
from lcptools.scenario import ScenarioError
from lcptools.sumo.road import Piece, Road


def read(path: Path, speed_limit_mps: float, where: str) -> Road:
    """The SUMO world road of an OpenDRIVE file (ScenarioError naming the element)."""
    r = xodr.read(path)
    ks = {round(k, 12) for seg in r.segments for k in (seg.k0, seg.k1)}
    if len(ks) != 1:
        seg = next(i for i, g in enumerate(r.segments) if g.k0 != g.k1 or g.k0 != r.segments[0].k0)
        raise ScenarioError(f"{path}: /OpenDRIVE/road[@id={r.road_id}]/planView/geometry[{seg}]: a change of curvature "
                            f"(spiral or arcs of different curvature); a SUMO world's road has one curvature "
                            f"(`lcp run FILE.xosc` reads it)")
    if r.side != "right":
        raise ScenarioError(f"{path}: /OpenDRIVE/road[@id={r.road_id}]@rule: LHT; SUMO worlds are right-hand traffic")
    k0 = r.curvature0(0.0)
    length = r.s0(r.length_m)
    if abs(k0) > 0.005 or abs(k0) * length > 3.0:
        raise ScenarioError(f"{where}: the road's curvature {k0:.6f} 1/m over {length:.0f} m; a SUMO world's road has "
                            "|k| <= 0.005 and turns < 172 deg")
    if not 500.0 <= length <= 20000.0:
        raise ScenarioError(f"{where}: the road is {length:.0f} m long; a SUMO world's road is 500..20000 m")
    return Road(pieces=(Piece(f"-{r.road_id}", 0.0, length, 0, r.lanes - 1),), lane_width_m=r.lane_width_m,
                curvature_1pm=k0, speed_limit_mps=speed_limit_mps,
                opendrive=normalised(path, r, speed_limit_mps))


def normalised(path: Path, r: xodr.XodrRoad, speed_limit_mps: float) -> str:
    """The file's text, moved so that lane 0's centre starts at (0, 0) heading +x, every
    driving lane with the speed limit."""
    tree = ET.parse(path)
    x0, y0, h0 = r.pose(0.0, r.t0_m)
    c, s = math.cos(-h0), math.sin(-h0)
    for g in tree.getroot().iter("geometry"):
        x, y = float(g.get("x", "0")) - x0, float(g.get("y", "0")) - y0
        g.set("x", repr(c * x - s * y))
        g.set("y", repr(s * x + c * y))
        g.set("hdg", repr(float(g.get("hdg", "0")) - h0))
    for lane in tree.getroot().iter("lane"):
        if lane.get("type") == "driving":
            for old in lane.findall("speed"):
                lane.remove(old)
            ET.SubElement(lane, "speed", {"sOffset": "0", "max": repr(speed_limit_mps), "unit": "m/s"})
    return ET.tostring(tree.getroot(), encoding="unicode")
