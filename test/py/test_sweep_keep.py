# SPDX-License-Identifier: Apache-2.0
"""`lcp sweep --keep failures`: a failed episode keeps its MCAP, candump log, CSV and plots,
and the `lcp sumo` command written in its row reproduces that row."""

from __future__ import annotations

import csv
import json
import os
import shlex
import subprocess
import sys
from pathlib import Path

from lcptools.paths import ROOT
from lcptools.sumo import sweep

HIGHWAY = ROOT / "tools" / "sumo" / "highway.yaml"
#: Columns set by the sweep itself (not by the episode) or by the machine.
NOT_EPISODE = set(sweep.TIMING) | {"flag", "kept", "command"}


def lcp(argv: list[str], timeout: float = 900) -> subprocess.CompletedProcess[str]:
    env = dict(os.environ, PYTHONPATH=str(ROOT / "tools"))
    return subprocess.run([sys.executable, "-m", "lcptools", *argv], capture_output=True, text=True, timeout=timeout,
                          env=env, cwd=ROOT)


def test_a_kept_failure_reproduces_from_its_command(tmp_path: Path) -> None:
    camp = tmp_path / "keep.yaml"
    # 4 s: the change cannot finish (failed, kept); 14 s: it does (a success, not kept).
    camp.write_text(f"name: keep\nworlds: [{HIGHWAY}]\nseeds: [5]\ndrivers: [lcp]\n"
                    "grid: {duration_s: [4, 14], traffic.flow_vph_per_lane: [700], request.at_s: [1]}\n"
                    "criteria: {collisions: 0}\n")
    out = tmp_path / "out"
    r = lcp(["sweep", str(camp), "--out", str(out), "--no-plots", "-j", "2", "--keep", "failures"])
    assert r.returncode == 0, r.stderr[-2000:]
    with (out / "episodes.csv").open() as f:
        rows = {json.loads(row["overrides"])["duration_s"]: row for row in csv.DictReader(f)}
    failed, ok = rows[4], rows[14]
    assert failed["success"] == "False" and failed["flag"].startswith("failed")
    assert ok["success"] == "True" and ok["flag"] == "" and ok["kept"] == ""
    # Only the failure keeps its files.
    kept = out / failed["kept"]
    stem = "highway_s5_lcp"
    for suffix in (".mcap", ".candump.log", ".csv", ".json", "_topdown.png", "_moments.png", "_series.png"):
        assert (kept / f"{stem}{suffix}").is_file(), suffix
    assert sorted(p.name for p in (out / "episodes").iterdir()) == [kept.name]

    # Its command, run alone, gives the same row.
    argv = shlex.split(failed["command"])
    assert argv[:2] == ["tools/lcp", "sumo"] and "--seed" in argv and "--set" in argv
    again = tmp_path / "again"
    r = lcp(argv[1:] + ["--out", str(again), "--no-plots"])
    assert r.returncode == 0, r.stderr[-2000:]
    m = json.loads((again / f"{stem}.json").read_text())
    row = sweep.to_row(m)
    for k in sweep.CSV_COLUMNS:
        if k not in NOT_EPISODE:
            assert row[k] == failed[k], k
    assert (again / f"{stem}.mcap").is_file()
