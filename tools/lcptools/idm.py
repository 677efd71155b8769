# SPDX-License-Identifier: Apache-2.0
"""The Intelligent Driver Model exactly as lib/ computes it (lcp_idm_accel in
lib/src/control/control.c): one law for the planner, the C test simulator and this
simulator. test/py/test_idm.py checks the two implementations agree bit for bit."""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class Idm:
    a_max_mps2: float
    b_comf_mps2: float
    time_gap_s: float
    s0_m: float
    delta: float = 4.0

    def accel(self, v: float, gap: float | None, v_lead: float, v_desired: float) -> float:
        """Unclamped IDM acceleration; gap None (or < 0) means no leader."""
        v0 = max(v_desired, 0.1)
        free = 1.0 - math.pow(max(v, 0.0) / v0, self.delta)
        inter = 0.0
        if gap is not None and gap >= 0.0:
            s_star = self.s0_m + v * self.time_gap_s + v * (v - v_lead) / (2.0 * math.sqrt(self.a_max_mps2 * self.b_comf_mps2))
            s_star = max(s_star, self.s0_m)
            g = max(gap, 0.1)
            inter = (s_star / g) * (s_star / g)
        return self.a_max_mps2 * (free - inter)
