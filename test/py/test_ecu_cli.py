# SPDX-License-Identifier: Apache-2.0
"""lcp-ecu command line: usage errors, config files, missing interface."""

from __future__ import annotations

import subprocess
from pathlib import Path

from lcptools.paths import ecu_binary
from make_golden import INPUT


def run(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([str(ecu_binary()), *args], capture_output=True, text=True, timeout=30, input="")


def test_usage_errors() -> None:
    assert run().returncode == 64
    r = run("--stream", "-", "--out", "-", "--clock", "realtime")
    assert r.returncode == 64 and "--clock realtime" in r.stderr
    r = run("--iface", "vcan0", "--period-ms", "3")
    assert r.returncode == 64 and "5..100" in r.stderr
    assert run("--help").returncode == 0


def test_config_file_errors(tmp_path: Path) -> None:
    cfg = tmp_path / "ecu.cfg"
    cfg.write_text("# comment\nd_min_m = 8\nbogus_key = 1\n")
    r = run("--stream", "-", "--out", "-", "--config", str(cfg))
    assert r.returncode == 1
    assert f"{cfg}:3: unknown key 'bogus_key'" in r.stderr
    cfg.write_text("beta = abc\n")
    r = run("--stream", "-", "--out", "-", "--config", str(cfg))
    assert r.returncode == 1 and "'beta': 'abc' is not a finite number" in r.stderr
    cfg.write_text("beta = 0.5\n")
    r = run("--stream", "-", "--out", "-", "--config", str(cfg))
    assert r.returncode == 1 and "key 'beta' is out of its range" in r.stderr
    cfg.write_text("d_min_m = 8\nv_set_mps = 28  # trailing comment\n")
    r = run("--stream", "-", "--out", "-", "--config", str(cfg))
    assert r.returncode == 0, r.stderr
    r = run("--stream", "-", "--out", "-", "--config", str(tmp_path / "missing.cfg"))
    assert r.returncode == 1 and "cannot open" in r.stderr


def test_missing_interface_is_exit_2() -> None:
    # Natively there is either no CAN in the kernel or no such interface: both exit 2.
    r = run("--iface", "nosuch7")
    assert r.returncode == 2
    assert "nosuch7" in r.stderr or "no CAN" in r.stderr


def test_malformed_stream_lines_are_reported_and_skipped() -> None:
    text = "garbage\n(0000000001.000000) lcp0 100#00\n(0000000001.0) x 1#00\n"
    r = subprocess.run([str(ecu_binary()), "--stream", "-", "--out", "-"], input=text, capture_output=True,
                       text=True, timeout=30)
    assert r.returncode == 0
    assert r.stderr.count("malformed candump line") == 2
    assert "malformed 1" in r.stderr  # the 1-byte SIM_SYNC: wrong length


def test_trace_clock_ticks_on_timestamps() -> None:
    """--clock trace: one tick per period of the trace's own timestamps (no SIM_SYNC
    needed), for traces recorded from a car."""
    from make_golden import INPUT

    lines = [ln for ln in INPUT.read_text().splitlines() if " 100#" not in ln]  # drop the syncs
    r = subprocess.run([str(ecu_binary()), "--stream", "-", "--out", "-", "--clock", "trace"],
                       input="\n".join(lines) + "\n", capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    commands = [ln for ln in r.stdout.splitlines() if " 180#" in ln]
    assert 398 <= len(commands) <= 400  # 8 s of trace at 20 ms
    assert "400 ticks" in r.stderr or "399 ticks" in r.stderr or "398 ticks" in r.stderr
    from lcptools.dbc import decode

    segments = set()
    for ln in r.stdout.splitlines():
        if " 181#" in ln:
            _, sig = decode(0x181, bytes.fromhex(ln.split("#")[1]))
            segments.add(sig["Segment"])
    assert 2 in segments  # the planner ran the lane change (MOTION) on trace time


def test_every_usage_error_says_what(tmp_path: Path) -> None:
    """Each wrong command line exits 64 (usage) or 3 (I/O) with a line that names it."""
    cases = [
        (("--iface", "vcan0", "--stream", "-", "--out", "-"), 64, "either --iface"),
        (("--stream", "-"), 64, "either --iface"),
        (("--stream", "-", "--out", "-", "extra"), 64, "either --iface"),
        (("--stream", "-", "--out", "-", "--period-ms", "abc"), 64, "--period-ms"),
        (("--stream", "-", "--out", "-", "--period-ms", "101"), 64, "--period-ms"),
        (("--iface", "vcan0", "--clock", "trace"), 64, "--clock trace"),
        (("--stream", "-", "--out", "-", "--clock", "sometimes"), 64, "--clock sometimes"),
        (("--bogus",), 64, "usage"),
        (("--stream", str(tmp_path / "missing.log"), "--out", "-"), 3, "missing.log"),
        (("--stream", "-", "--out", str(tmp_path / "no" / "such" / "out.log")), 3, "out.log"),
        (("--stream", "-", "--out", "-", "--log", str(tmp_path / "no" / "dir" / "x.log")), 3, "x.log"),
    ]
    for args, code, text in cases:
        r = run(*args)
        assert r.returncode == code, (args, r.returncode, r.stderr)
        assert text in r.stderr, (args, r.stderr)


def test_event_log_records_segment_changes(tmp_path: Path) -> None:
    """--log writes one line per change of segment, reason or fault bits."""
    log = tmp_path / "events.log"
    r = subprocess.run([str(ecu_binary()), "--stream", str(INPUT), "--out", "/dev/null", "--log", str(log)],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    lines = log.read_text().splitlines()
    assert any("segment=behaviour" in ln for ln in lines) and any("segment=motion" in ln for ln in lines)
    assert all(" tick=" in ln and " reason=" in ln for ln in lines)


def test_output_write_error_is_reported() -> None:
    """A full output (/dev/full) is an I/O error with exit 3, not a silent loss."""
    r = subprocess.run([str(ecu_binary()), "--stream", str(INPUT), "--out", "/dev/full"], capture_output=True,
                       text=True, timeout=60)
    assert r.returncode == 3
    assert any(s in r.stderr for s in ("write error", "fflush(output)", "closing the output")), r.stderr
