# SPDX-License-Identifier: Apache-2.0
"""Regression tests of stream-input faults (issue findings F1, F4, F7 on the command line)."""

from __future__ import annotations

import signal
import subprocess

from lcptools.dbc import decode
from lcptools.frames import FrameSource, Host, Request
from lcptools.paths import ecu_binary
from lcptools.proc import StderrDrain


def _trace(ticks: int, t0: float = 0.0) -> list[str]:
    src = FrameSource()
    out = []
    for k in range(ticks):
        for fid, data in src.tick_frames(k, Host(speed=20.0), Request(), []):
            out.append(f"({t0 + 0.02 * k:.6f}) lcp0 {fid:03X}#{data.hex().upper()}\n")
    return out


def _ecu(args: list[str], text: str, timeout: float = 60.0) -> subprocess.CompletedProcess[str]:
    return subprocess.run([str(ecu_binary()), *args], input=text, capture_output=True, text=True, timeout=timeout)


def test_trace_clock_jump_is_bounded() -> None:
    """F1: a forward jump of the trace timestamps runs at most 50 catch-up ticks, whatever
    its size (an hour, or the largest timestamp the format holds)."""
    for jump_to in ("3600.000000", "9999999999.000000"):
        lines = _trace(10)
        lines.append(f"({jump_to}) lcp0 123#00\n")
        r = _ecu(["--stream", "-", "--out", "-", "--clock", "trace"], "".join(lines))
        assert r.returncode == 0, r.stderr
        n_cmd = sum(1 for ln in r.stdout.splitlines() if " 180#" in ln)
        assert n_cmd <= 10 + 50 + 1, n_cmd
        assert "trace time jumps forward" in r.stderr
    # A seconds field that would saturate strtoull is a malformed line, not a jump.
    r = _ecu(["--stream", "-", "--out", "-", "--clock", "trace"],
             "".join(_trace(3)) + "(99999999999999999999999.000000) lcp0 123#00\n")
    assert r.returncode == 0 and "malformed" in r.stderr


def test_trace_clock_honours_sigterm() -> None:
    """F1: SIGTERM stops lcp-ecu within a tick while it reads a trace from a pipe."""
    p = subprocess.Popen([str(ecu_binary()), "--stream", "-", "--out", "/dev/null", "--clock", "trace"],
                         stdin=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert p.stdin is not None
    drain = StderrDrain(p.stderr)
    p.stdin.write("".join(_trace(5)) + "(3600.000000) lcp0 123#00\n")
    p.stdin.flush()
    # Readiness: it has read the jump (it says so), and now blocks on the open pipe.
    assert drain.wait_for("trace time jumps forward", timeout_s=60.0), drain.text()
    p.send_signal(signal.SIGTERM)
    rc = p.wait(timeout=10)
    drain.join()
    assert rc == 0, drain.text()
    assert "ticks, frames in" in drain.text()


def test_overlong_line_is_one_malformed_line() -> None:
    """F4: a line over the buffer is reported once with its own line number, and a valid
    frame in its tail is not taken; later line numbers stay right."""
    lines = _trace(3)
    sync_tail = lines[-1].split(") ", 1)[1]  # "lcp0 100#..." of a valid SIM_SYNC
    long_line = "(0.100000) lcp0 123#" + "A" * 600 + " (0.100000) " + sync_tail
    bad = "(0.12) lcp0 123#00\n"  # a malformed line after it
    r = _ecu(["--stream", "-", "--out", "-"], "".join(lines) + long_line + bad)
    assert r.returncode == 0
    err = r.stderr.splitlines()
    n = len(lines) + 1
    assert any(f":{n}: line longer than" in e for e in err), r.stderr
    assert any(f":{n + 1}: malformed" in e for e in err), r.stderr
    assert sum("longer than" in e for e in err) == 1
    ticks = [int(decode(0x182, bytes.fromhex(ln.split("#")[1]))[1]["Tick"]) for ln in r.stdout.splitlines()
             if " 182#" in ln]
    assert ticks == [0, 1, 2]  # the SIM_SYNC hidden in the tail did not tick


def test_config_conflicts_with_the_bus(tmp_path) -> None:
    """F7: config values the bus cannot carry, or that conflict with the command line,
    are errors naming the key; tick_s of a file sets the period."""
    exe = str(ecu_binary())
    trace = "".join(_trace(2))
    for text, key in (("decel_max_mps2 = 8\n", "decel_max_mps2"), ("a_max_mps2 = 4\n", "a_max_mps2"),
                      ("jerk_max_mps3 = 20\n", "jerk_max_mps3"), ("jerk_max_mps3 = 0.1\n", "jerk_max_mps3")):
        f = tmp_path / "c.cfg"
        f.write_text(text)
        r = subprocess.run([exe, "--stream", "-", "--out", "-", "--config", str(f)], input=trace,
                           capture_output=True, text=True, timeout=30)
        assert r.returncode == 1 and key in r.stderr, (text, r.stderr)
    f = tmp_path / "t.cfg"
    f.write_text("tick_s = 0.05\n")
    r = subprocess.run([exe, "--stream", "-", "--out", "-", "--config", str(f), "--period-ms", "20"], input=trace,
                       capture_output=True, text=True, timeout=30)
    assert r.returncode == 1 and "conflicts with --period-ms" in r.stderr
    r = subprocess.run([exe, "--stream", "-", "--out", "-", "--config", str(f)], input=trace, capture_output=True,
                       text=True, timeout=30)
    assert r.returncode == 0, r.stderr
