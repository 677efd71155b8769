# SPDX-License-Identifier: Apache-2.0
"""A user error is one line on stderr and exit 2, never a Python traceback: missing or bad
files, unknown presets, bad options, a trace that cannot be replayed."""

from __future__ import annotations

import subprocess
import sys

import pytest

from lcptools.paths import ROOT

CASES = [
    (["run", "/nonexistent/x.yaml"], None),
    (["run", "tools/scenarios/fig12a_wait.yaml", "--preset", "no-such-preset"], None),
    (["run", "tools/scenarios/fig12a_wait.yaml", "--out", "/etc/hostname"], None),
    (["decode", "/nonexistent.log"], None),
    (["decode", "-"], "this is not a candump line\n"),
    (["replay", "--stream", "/nonexistent.log"], None),
    (["replay", "--stream", "test/golden/fig12b_output.log"], None),  # outputs only: no SIM_SYNC
    (["replay", "--stream", "test/golden/fig12b_input.log", "--config", "/nonexistent.cfg"], None),
    (["sumo", "/nonexistent.yaml"], None),
    (["sumo", "tools/sumo/highway.yaml", "--set", "traffic.flow_vph_per_lane"], None),
    (["sweep", "/nonexistent.yaml"], None),
    (["human", "/nonexistent"], None),
    (["human", "--config", "/nonexistent.cfg"], None),
    (["fit", "/nonexistent"], None),
    (["deps", "no-such-command"], None),
    (["docs", "--import", "/nonexistent"], None),
]


@pytest.mark.parametrize("argv,stdin", CASES, ids=[" ".join(a) for a, _ in CASES])
def test_one_line_and_exit_2(argv: list[str], stdin: str | None) -> None:
    r = subprocess.run([sys.executable, "-m", "lcptools", *argv], input=stdin or "", capture_output=True, text=True,
                       timeout=120, cwd=ROOT)
    assert r.returncode == 2, (r.returncode, r.stdout[-500:], r.stderr[-2000:])
    assert "Traceback" not in r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("lcp"), r.stderr


def test_unknown_command_is_argparse_usage() -> None:
    r = subprocess.run([sys.executable, "-m", "lcptools", "no-such-command"], capture_output=True, text=True,
                       timeout=60, cwd=ROOT)
    assert r.returncode == 2 and "invalid choice" in r.stderr and "Traceback" not in r.stderr


def test_version_is_the_version_file() -> None:
    want = (ROOT / "VERSION").read_text().strip()
    r = subprocess.run([sys.executable, "-m", "lcptools", "--version"], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0 and r.stdout.strip() == f"lcp {want}"
    from lcptools.paths import ecu_binary

    r = subprocess.run([str(ecu_binary()), "--version"], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0 and r.stdout.strip() == f"lcp-ecu {want}"
    assert "VERSION" in (ROOT / "CMakeLists.txt").read_text()


@pytest.mark.parametrize("command,must", [("run", "min gap = "), ("demo", "a_pk = "), ("sumo", "tg_ld = new_leader_time_gap_s"),
                                          ("sweep", "tgFmin = follower_time_gap_s_min")])
def test_table_outputs_have_a_legend(command: str, must: str) -> None:
    """Every short column name a command prints is explained in its --help."""
    r = subprocess.run([sys.executable, "-m", "lcptools", command, "--help"], capture_output=True, text=True, timeout=60,
                       env={"COLUMNS": "400", **__import__("os").environ})
    assert r.returncode == 0 and must in " ".join(r.stdout.split()), r.stdout[-800:]


def test_jobs_default_to_the_core_count() -> None:
    import os

    from lcptools import cli

    ap = cli.build_parser()
    for command in ("run", "sweep"):
        args = ap.parse_args([command, "x.yaml"])
        assert args.jobs == (os.cpu_count() or 1), command
