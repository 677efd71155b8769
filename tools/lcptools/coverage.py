# SPDX-License-Identifier: Apache-2.0
"""Coverage of lib/ and firmware_sim/ from the coverage build (gcov, counted by gcovr),
and the gate `lcp test` applies: lib/ lines >= 95 %, branches >= 95 %; firmware_sim/
lines >= 90 %, branches >= 80 %. Everything that ran the coverage build counts: the
cmocka suite, the Python tests (lcp-ecu through $LCP_ECU_PRESET=coverage) and the
SocketCAN tests in the VM."""

from __future__ import annotations

import json
import subprocess
from dataclasses import dataclass
from pathlib import Path

from lcptools.paths import BUILD, ROOT, VENV_PYTHON

GATES = {"lib/": (95.0, 95.0), "firmware_sim/": (90.0, 80.0)}


@dataclass
class Cover:
    lines: float
    branches: float
    line_counts: tuple[int, int]
    branch_counts: tuple[int, int]


def measure(build: Path = BUILD / "coverage", out: Path | None = None) -> dict[str, Cover]:
    """Line and branch coverage per room (generated codec and tests excluded)."""
    res: dict[str, Cover] = {}
    for room in GATES:
        cmd = [str(VENV_PYTHON), "-m", "gcovr", "-r", str(ROOT), "--object-directory", str(build),
               "--filter", f"{ROOT / room}", "--exclude-unreachable-branches", "--exclude-throw-branches",
               "--gcov-ignore-parse-errors=negative_hits.warn_once_per_file",
               # the 24 h odometry drive runs hot loops ~1e10 times: real counts, above gcovr's
               # default 2^32; gcov's bogus counts (GCC bug 68080) are near 2^64
               "--gcov-suspicious-hits-threshold", "1000000000000", "--json-summary", "-"]
        r = subprocess.run(cmd, capture_output=True, text=True, check=True)
        s = json.loads(r.stdout)
        res[room] = Cover(float(s["line_percent"]), float(s["branch_percent"]),
                          (int(s["line_covered"]), int(s["line_total"])),
                          (int(s["branch_covered"]), int(s["branch_total"])))
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
        subprocess.run([str(VENV_PYTHON), "-m", "gcovr", "-r", str(ROOT), "--object-directory", str(build),
                        "--filter", str(ROOT / "lib/"), "--filter", str(ROOT / "firmware_sim/"),
                        "--exclude-unreachable-branches", "--exclude-throw-branches",
                        "--gcov-ignore-parse-errors=negative_hits.warn_once_per_file",
                        "--gcov-suspicious-hits-threshold", "1000000000000",
                        "--html-details", str(out / "index.html"), "--txt", str(out / "coverage.txt")],
                       capture_output=True, text=True, check=True)
    return res


def gate(res: dict[str, Cover]) -> list[str]:
    """The gates missed, one line each (empty: all met)."""
    bad = []
    for room, (lmin, bmin) in GATES.items():
        c = res[room]
        if c.lines < lmin:
            bad.append(f"{room} lines {c.lines:.1f} % < {lmin:.0f} %")
        if c.branches < bmin:
            bad.append(f"{room} branches {c.branches:.1f} % < {bmin:.0f} %")
    return bad


def table(res: dict[str, Cover]) -> str:
    rows = [f"{'room':<14} {'lines':>16} {'branches':>18}   gate (lines / branches)"]
    for room, c in res.items():
        lmin, bmin = GATES[room]
        rows.append(f"{room:<14} {c.lines:6.1f} % {c.line_counts[0]:4d}/{c.line_counts[1]:<4d} "
                    f"{c.branches:6.1f} % {c.branch_counts[0]:4d}/{c.branch_counts[1]:<4d}   >= {lmin:.0f} / {bmin:.0f} %")
    return "\n".join(rows)
