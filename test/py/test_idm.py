# SPDX-License-Identifier: Apache-2.0
"""One car-following law: the simulators' Python IDM (lcptools.idm) and lib's C
lcp_idm_accel give the same bits on random inputs (both are IEEE double with the same
operations in the same order; Python's math.pow is the C library's pow)."""

from __future__ import annotations

import random
import subprocess

from lcptools.idm import Idm
from lcptools.paths import build_dir


def test_python_idm_equals_c_idm() -> None:
    rng = random.Random(7)
    cases = []
    for _ in range(2000):
        m = Idm(rng.uniform(0.5, 3.0), rng.uniform(0.5, 3.0), rng.uniform(0.5, 2.5), rng.uniform(1.0, 5.0),
                rng.choice([4.0, 2.0, 3.5]))
        gap = rng.choice([-1.0, rng.uniform(0.0, 0.2), rng.uniform(0.0, 150.0)])
        cases.append((m, rng.uniform(0.0, 40.0), gap, rng.uniform(0.0, 40.0), rng.uniform(0.0, 40.0)))
    text = "".join(f"{m.a_max_mps2!r} {m.b_comf_mps2!r} {m.time_gap_s!r} {m.s0_m!r} {m.delta!r} "
                   f"{v!r} {g!r} {vl!r} {v0!r}\n" for m, v, g, vl, v0 in cases)
    out = subprocess.run([str(build_dir("dev") / "test" / "law_probe")], input=text, capture_output=True,
                         text=True, check=True).stdout.split()
    assert len(out) == len(cases)
    for (m, v, g, vl, v0), c in zip(cases, out):
        py = m.accel(v, g if g >= 0.0 else None, vl, v0)
        assert py == float(c), (m, v, g, vl, v0, py, c)
