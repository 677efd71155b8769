# SPDX-License-Identifier: Apache-2.0
"""Trace replay in lockstep over vcan0 gives the golden outputs; record writes traces."""

from __future__ import annotations

import signal
import subprocess
import sys
from pathlib import Path

import can

from lcptools.paths import ROOT

GOLDEN_DIR = ROOT / "test" / "golden"


def test_replay_lockstep_over_vcan_matches_golden(vcan0: str) -> None:
    r = subprocess.run([sys.executable, "-m", "lcptools", "replay", str(GOLDEN_DIR / "fig12b_input.log"),
                        "--iface", vcan0, "--golden", str(GOLDEN_DIR / "fig12b_output.log")],
                       capture_output=True, text=True, timeout=600)
    print(r.stdout, r.stderr)
    assert r.returncode == 0
    assert "outputs match the golden trace" in r.stdout


def test_record(vcan0: str, tmp_path: Path) -> None:
    out = tmp_path / "rec.asc"
    rec = subprocess.Popen([sys.executable, "-m", "lcptools", "record", str(out), "--iface", vcan0],
                           stdout=subprocess.PIPE, text=True)
    assert rec.stdout is not None
    # Readiness, not a sleep: `lcp record` says when its socket is open (the imports are
    # slow under emulation, so the wait is long but ends as soon as it is ready).
    line = rec.stdout.readline()
    assert "recording on" in line, line
    with can.Bus(interface="socketcan", channel=vcan0) as b:
        for k in range(5):
            b.send(can.Message(arbitration_id=0x300 + k, data=bytes([k]), is_extended_id=False))
    rec.send_signal(signal.SIGINT)
    assert rec.wait(timeout=120) == 0
    got = [m.arbitration_id for m in can.LogReader(str(out))]
    assert got[-5:] == [0x300, 0x301, 0x302, 0x303, 0x304]
