"""lcp-ecu command line: usage errors, config files, missing interface."""

from __future__ import annotations

import subprocess
from pathlib import Path

from lcptools.paths import ecu_binary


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
