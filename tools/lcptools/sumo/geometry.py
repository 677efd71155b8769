# SPDX-License-Identifier: Apache-2.0
"""Oriented boxes in the plane and their overlap (separating axis theorem)."""

from __future__ import annotations

import math
from dataclasses import dataclass


#: Boxes closer than this to mere touching count as touching (rounding of the axes).
TOUCH_M = 1e-9


@dataclass(frozen=True)
class Box:
    """A vehicle's footprint: centre, heading [rad from +x], length along it, width across."""
    x: float
    y: float
    yaw: float
    length: float
    width: float

    def corners(self) -> list[tuple[float, float]]:
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        hl, hw = 0.5 * self.length, 0.5 * self.width
        return [(self.x + c * a - s * b, self.y + s * a + c * b) for a, b in ((hl, hw), (hl, -hw), (-hl, -hw), (-hl, hw))]


def overlap(a: Box, b: Box) -> bool:
    """True when the two boxes share interior points (touching edges do not count).

    Two convex polygons are disjoint iff one of their edge normals separates them; a
    box has two distinct normals, so four axes decide it."""
    ca, cb = a.corners(), b.corners()
    for yaw in (a.yaw, a.yaw + 0.5 * math.pi, b.yaw, b.yaw + 0.5 * math.pi):
        ux, uy = math.cos(yaw), math.sin(yaw)
        pa = [x * ux + y * uy for x, y in ca]
        pb = [x * ux + y * uy for x, y in cb]
        if max(pa) <= min(pb) + TOUCH_M or max(pb) <= min(pa) + TOUCH_M:
            return False
    return True
