# SPDX-License-Identifier: Apache-2.0
"""The road of a SUMO world: pieces along s, global lanes, and the Frenet frame.

Frame (the same as the scenario world's): s along the centre line of global lane 0,
d to the left of it, so the centre of global lane g is at d = g * lane_width. Global
lane 0 is the rightmost lane that exists anywhere on the road (an on-ramp's
acceleration lane, a dropping lane); a piece of road holds the global lanes lo..hi.
Every piece keeps the leftmost lane, so the road's left boundary is one line and the
SUMO edges are drawn from it with spreadType="right" (lanes flare out to the right of
the edge geometry): lane k of a SUMO edge is global lane lo + k.

The reference line is straight or one circular arc of constant curvature k (left +),
starting at (0, 0) heading +x: P(s, d) = c + (R - d) (sin(s/R), -cos(s/R)), c = (0, R),
R = 1/k. Both directions of the map are closed-form, so they are exact inverses.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property


@dataclass(frozen=True)
class Piece:
    """A stretch [s0_m, s1_m) of road holding global lanes lo..hi (one SUMO edge)."""
    edge: str
    s0_m: float
    s1_m: float
    lo: int
    hi: int

    @property
    def lanes(self) -> int:
        return self.hi - self.lo + 1


@dataclass(frozen=True)
class Road:
    pieces: tuple[Piece, ...]
    lane_width_m: float
    curvature_1pm: float
    speed_limit_mps: float
    #: Where the change must be done by (lane end, end of the acceleration lane, exit), or None.
    end_m: float | None = None
    #: The lane that ends at end_m (lane drop, on-ramp) or that must be reached (exit: 0).
    end_lane: int | None = None
    #: "lane_end" (the lane stops: passing it is an overrun) or "exit" (the exit is missed).
    end_kind: str | None = None
    #: A user's OpenDRIVE road (road.opendrive), normalised to this frame (sumo/opendrive.py):
    #: netconvert builds the net from it instead of from the pieces.
    opendrive: str | None = field(default=None, repr=False)

    @cached_property
    def n_max(self) -> int:
        return max(p.hi for p in self.pieces) + 1

    @property
    def length_m(self) -> float:
        return self.pieces[-1].s1_m

    def piece_at(self, s: float) -> Piece:
        for p in self.pieces:
            if s < p.s1_m:
                return p
        return self.pieces[-1]

    def lane_of(self, d: float) -> int:
        """The global lane whose band holds d (clamped to the road's lanes)."""
        return int(min(max(round(d / self.lane_width_m), 0), self.n_max - 1))

    def on_road(self, s: float, d: float) -> bool:
        """Whether the point (s, d) is on a lane that exists at s."""
        p = self.piece_at(s)
        w = self.lane_width_m
        return (p.lo - 0.5) * w <= d <= (p.hi + 0.5) * w

    def lane_curvature(self, d: float) -> float:
        """Curvature of the line at offset d (a lane centre): k / (1 - k d)."""
        k = self.curvature_1pm
        return k / (1.0 - k * d) if k else 0.0

    # ---- the Frenet map --------------------------------------------------------------

    def xy(self, s: float, d: float) -> tuple[float, float]:
        k = self.curvature_1pm
        if k == 0.0:
            return s, d
        r = 1.0 / k
        th = s / r
        return (r - d) * math.sin(th), r - (r - d) * math.cos(th)

    def sd(self, x: float, y: float) -> tuple[float, float]:
        k = self.curvature_1pm
        if k == 0.0:
            return x, y
        r = 1.0 / k
        ux, uy = x, y - r
        rho = math.hypot(ux, uy)
        d = r - math.copysign(rho, r)
        m = r - d
        return r * math.atan2(ux / m, -uy / m), d

    def heading(self, s: float) -> float:
        """Direction of the reference line at s [rad, from +x, counter-clockwise]."""
        return s * self.curvature_1pm

    def boundary(self, s0: float, s1: float, step_m: float = 10.0) -> list[tuple[float, float]]:
        """The road's left boundary from s0 to s1 as x, y points (SUMO edge shape)."""
        d_left = (self.n_max - 0.5) * self.lane_width_m
        n = 1 if self.curvature_1pm == 0.0 else max(1, int(math.ceil((s1 - s0) / step_m)))
        return [self.xy(s0 + (s1 - s0) * i / n, d_left) for i in range(n + 1)]
