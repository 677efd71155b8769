# SPDX-License-Identifier: Apache-2.0
"""Regenerate the committed golden traces of test_stream_golden.py:

    .venv/bin/python test/py/make_golden.py

input: an open-loop candump trace (the paper's Fig. 12(b) traffic, request to the right
at 0.2 s, 8 s, one SIM_SYNC per 20 ms tick); golden: what lcp-ecu --stream answers.
Only rerun after a deliberate change of planner or bus behaviour, and review the diff.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tools"))

from lcptools.frames import FrameSource, Host, Obj, Request  # noqa: E402
from lcptools.paths import ecu_binary  # noqa: E402

INPUT = ROOT / "test" / "golden" / "fig12b_input.log"
GOLDEN = ROOT / "test" / "golden" / "fig12b_output.log"


def make_input() -> str:
    src = FrameSource()
    lines = []
    host = Host(speed=25.0, lane_index=1, lane_count=3)
    for k in range(400):
        t = k * 0.02
        req = Request(direction=2 if k >= 10 else 0)
        objs = [Obj(id=1, rel_s=0.0 - 5.0 * t, rel_d=-3.5, rel_vs=-5.0),
                Obj(id=2, rel_s=-25.0 - 5.0 * t, rel_d=-3.5, rel_vs=-5.0),
                Obj(id=3, rel_s=60.0, rel_d=0.0)]
        for fid, data in src.tick_frames(k, host, req, objs):
            t_us = 1_700_000_000_000_000 + k * 20_000
            lines.append(f"({t_us // 1_000_000:010d}.{t_us % 1_000_000:06d}) vcan0 {fid:03X}#{data.hex().upper()}")
    return "\n".join(lines) + "\n"


def run_ecu(inp: Path) -> bytes:
    exe = ecu_binary()
    return subprocess.run([str(exe), "--stream", str(inp), "--out", "-"], capture_output=True, check=True).stdout


if __name__ == "__main__":
    INPUT.write_text(make_input())
    GOLDEN.write_bytes(run_ecu(INPUT))
    print(f"wrote {INPUT} and {GOLDEN}")
