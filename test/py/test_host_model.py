# SPDX-License-Identifier: Apache-2.0
"""One host model: the C test simulator (test/unit/sim_helper.c) and the tools' world
(lcptools.world) move the same car for the same commands."""

from __future__ import annotations

import math
import subprocess

from lcptools import scenario
from lcptools.paths import build_dir
from lcptools.world import World


def test_c_and_python_host_models_agree() -> None:
    sc = scenario.parse({"name": "host-model", "duration_s": 10,
                         "road": {"lanes": 3, "lane_width_m": 3.5, "curvature_1pm": 0.002},
                         "host": {"lane": 1, "speed_mps": 25.0},
                         "request": {"direction": "left", "at_s": 100}})
    world = World(sc)
    cmds = [(1.5 * math.sin(0.01 * k), 0.02 * math.sin(0.02 * k) + 0.0056) for k in range(500)]
    text = "25.0 1 3 0.002\n" + "".join(f"{a!r} {s!r}\n" for a, s in cmds)
    out = subprocess.run([str(build_dir("dev") / "test" / "sim_probe")], input=text, capture_output=True, text=True,
                         check=True).stdout.splitlines()
    assert len(out) == len(cmds)
    for (a, s), line in zip(cmds, out):
        world.step(a, s)
        cs, cd, cv, cpsi = (float(x) for x in line.split())
        h = world.host
        assert abs(h.s - cs) < 1e-9 and abs(h.d - cd) < 1e-9 and abs(h.v - cv) < 1e-12 and abs(h.psi - cpsi) < 1e-12
    assert world.host.s > 200.0  # the run went somewhere
