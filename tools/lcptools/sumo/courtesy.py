# SPDX-License-Identifier: Apache-2.0
"""Cars that see lcp's indicator: SUMO's cooperation for a host that SUMO only places.

SUMO's lane-change model (SL2015) tells the car that blocks its driver's change of the
wish, and a cooperative car (lcCooperative > 0) slows to let the changer in. lcp's host is
placed by the bridge with its own lane-change model off, so no car ever learns of its wish:
in the same traffic SUMO's driver is helped and lcp is not, and a car that keeps pace beside
lcp's host (SL2015's ban on overtaking on the right caps it at the host's speed) never falls
back. A driver sees an indicator instead. While lcp works on a change (LCP_STATUS Segment
BEHAVIOUR or MOTION, with its Side) this module tells the car that would become the host's
follower in the target lane to open a gap behind the host - the nearest car there that is not
wholly ahead of the host (its rear behind the host's front: a car alongside is asked to fall
back, as a driver alongside an indicating car does), or, while lcp aims for the gap behind
(LCP_STATUS Gap BEHIND: it falls back itself), the nearest car whose front is behind the
host's front - with SUMO's own gap controller (vehicle.openGap, the host as
the reference vehicle): its time headway to the host grows to COURTESY_TIME_GAP_S within
1 / COURTESY_CHANGE_RATE_PER_S seconds and it brakes for that at most traffic.cooperation x
COURTESY_DECEL_MPS2 (the comfortable bound of docs/sumo.md, not an emergency). The car is
released when the indicator goes off or another car becomes the would-be follower; with
traffic.cooperation 0 (the uncooperative campaigns) no car is asked.
"""

from __future__ import annotations

from typing import Any, Mapping, Protocol

from lcptools.dbc import choice_names
from lcptools.evaluate import SEG_NAMES

#: The time headway a courteous car opens behind the host [s] (above SUMO's default tau
#: 1 s, as openGap only lengthens headways) and how fast it gets there [1/s].
COURTESY_TIME_GAP_S = 1.5
COURTESY_CHANGE_RATE_PER_S = 1.0
#: The most a fully cooperative car brakes to open the gap [m/s^2].
COURTESY_DECEL_MPS2 = 1.0
#: Cars farther behind the host than this are not asked (they are not blocking) [m].
COURTESY_RANGE_M = 80.0
#: LCP_STATUS Segment codes during which lcp's indicator is on, and its Side codes (the DBC's
#: VAL_ tables, as every other tool reads them).
INDICATING_SEGMENTS = frozenset(k for k, n in SEG_NAMES.items() if n in ("behaviour", "motion"))
_SIDES = {n: k for k, n in choice_names("LCP_STATUS", "Side").items()}
SIDE_LEFT, SIDE_RIGHT = _SIDES["left"], _SIDES["right"]
GAP_BEHIND = {n: k for k, n in choice_names("LCP_STATUS", "Gap").items()}["behind"]


class _Veh(Protocol):
    id: str
    s: float
    d: float
    length: float


class Courtesy:
    """The gap requests of one episode (one per lcp-ecu tick: `update`)."""

    def __init__(self, cooperation: float, lane_of: Any, host_length_m: float, duration_s: float) -> None:
        self.decel_mps2 = max(0.0, min(1.0, cooperation)) * COURTESY_DECEL_MPS2
        self.lane_of = lane_of
        self.host_half_m = 0.5 * host_length_m
        self.duration_s = duration_s
        self.target_lane: int | None = None
        self.asked: str | None = None
        #: How many cars were asked in the episode.
        self.requests = 0

    def update(self, ls: Any, host_s: float, host_d: float, vehs: Mapping[str, _Veh], segment: int,
               side: int, gap: int = 0) -> None:
        """Ask the would-be follower for room while lcp indicates, release it otherwise."""
        if self.decel_mps2 <= 0.0:
            return
        if segment not in INDICATING_SEGMENTS or side not in (SIDE_LEFT, SIDE_RIGHT):
            self.target_lane = None
            self._ask(ls, None)
            return
        if self.target_lane is None:  # fixed for the change: the host straddles later
            self.target_lane = self.lane_of(host_d) + (1 if side == SIDE_LEFT else -1)
        self._ask(ls, self._follower(host_s, vehs, alongside=gap != GAP_BEHIND))

    def _follower(self, host_s: float, vehs: Mapping[str, _Veh], alongside: bool) -> str | None:
        front = host_s + self.host_half_m
        best: tuple[float, str] | None = None
        for v in vehs.values():
            if v.id == "host" or self.lane_of(v.d) != self.target_lane:
                continue
            car_front = v.s + 0.5 * v.length
            behind = v.s - 0.5 * v.length < front if alongside else car_front < front
            if car_front >= front - COURTESY_RANGE_M and behind and (best is None or car_front > best[0]):
                best = (car_front, v.id)
        return None if best is None else best[1]

    def _ask(self, ls: Any, vid: str | None) -> None:
        if vid == self.asked:
            return
        if self.asked is not None:
            try:
                ls.vehicle.deactivateGapControl(self.asked)
            except ls.TraCIException:  # the car left the simulation
                pass
        self.asked = vid
        if vid is not None:
            tau = max(COURTESY_TIME_GAP_S, ls.vehicle.getTau(vid))
            ls.vehicle.openGap(vid, tau, 0.0, self.duration_s, COURTESY_CHANGE_RATE_PER_S, self.decel_mps2, "host")
            self.requests += 1
