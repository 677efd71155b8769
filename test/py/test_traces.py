# SPDX-License-Identifier: Apache-2.0
"""Trace tools: replay to golden, readable diffs, formats by suffix, decoded view."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import can
import pytest

from lcptools import traces
from make_golden import GOLDEN, INPUT


def lcp(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "lcptools", *args], capture_output=True, text=True, timeout=120)


def test_replay_stream_matches_golden() -> None:
    r = lcp("replay", "--stream", str(INPUT), "--golden", str(GOLDEN))
    assert r.returncode == 0, r.stdout + r.stderr
    assert "outputs match the golden trace" in r.stdout


def test_replay_reports_readable_diff(tmp_path: Path) -> None:
    msgs = list(can.LogReader(str(GOLDEN)))
    for m in msgs:
        if m.arbitration_id == 0x181:  # LCP_STATUS: flip the behaviour field of one frame
            m.data = bytearray(m.data)
            m.data[1] ^= 0x10
            break
    bad = tmp_path / "golden_tampered.log"
    with can.Logger(str(bad)) as log:
        for m in msgs:
            log.on_message_received(m)
    r = lcp("replay", "--stream", str(INPUT), "--golden", str(bad))
    assert r.returncode == 1
    assert "tick 0 LCP_STATUS.Behaviour: golden" in r.stdout


@pytest.mark.parametrize("suffix", [".asc", ".blf", ".csv"])
def test_formats_by_suffix(tmp_path: Path, suffix: str) -> None:
    conv = tmp_path / f"input{suffix}"
    with can.Logger(str(conv)) as log:
        for m in can.LogReader(str(INPUT)):
            log.on_message_received(m)
    out = tmp_path / f"out{suffix}"
    r = lcp("replay", "--stream", str(conv), "--golden", str(GOLDEN), "--out", str(out))
    assert r.returncode == 0, r.stdout + r.stderr
    assert len(list(can.LogReader(str(out)))) == 2400


def test_decode_view() -> None:
    r = lcp("decode", str(GOLDEN), "--only", "LCP_STATUS")
    assert r.returncode == 0
    lines = r.stdout.splitlines()
    assert len(lines) == 400
    assert "Behaviour=ACCELERATE" in r.stdout and "Segment=MOTION" in r.stdout


def test_replay_needs_sync(tmp_path: Path) -> None:
    t = tmp_path / "nosync.log"
    t.write_text("(0.000000) vcan0 110#0000000000000000\n")
    r = lcp("replay", "--stream", str(t))
    assert r.returncode == 2 and "SIM_SYNC" in r.stderr


def test_diff_function_counts_missing_frames() -> None:
    g = list(can.LogReader(str(GOLDEN)))
    lines = traces.diff(g, g[:-30])
    assert lines and "missing in the replay" in lines[0]
