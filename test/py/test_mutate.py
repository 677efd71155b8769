# SPDX-License-Identifier: Apache-2.0
"""`lcp mutate`: the equivalent-mutant file matches the code (it goes stale like the
MISRA deviations), the draw is stratified over every lib/ room, and a sample of mutants
keeps the kill rate above a threshold (docs/testing.md has the full figure)."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

from lcptools import mutate
from lcptools.paths import ROOT

#: the sample `lcp test` runs: one mutant a room (seed fixed) through the cmocka and golden
#: stages (the closed-loop stage is the full figure's, docs/testing.md), and the rate it
#: must keep
SAMPLE_COUNT = 8
SAMPLE_SEED = 7
SAMPLE_STAGES = "cmocka,cmocka-slow,golden"
SAMPLE_MIN_RATE = 62.5


def test_equivalent_entries_match_the_code() -> None:
    entries = mutate.load_equivalent()
    assert mutate.stale_equivalent(ROOT, entries) == []


def test_stale_equivalent_entry_is_reported(tmp_path: Path) -> None:
    f = tmp_path / "eq.txt"
    f.write_text("lib/src/config.c | < to <= | if (no such line < 1) { | test\n"
                 "lib/src/nope.c | < to <= | a < b | test\n"
                 "lib/src/config.c | ?? | x | test\n")
    bad = mutate.stale_equivalent(ROOT, mutate.load_equivalent(f))
    assert len(bad) == 3
    assert "has no line" in bad[0] and "does not exist" in bad[1] and "unknown operator" in bad[2]


def test_draw_is_stratified_over_every_room() -> None:
    src = ROOT
    all_sites = mutate.sites(src)
    rooms = {m.room(src) for m in all_sites}
    assert rooms == set(mutate.ROOMS)
    chosen = mutate.draw(all_sites, src, 16, 3)
    per_room: dict[str, int] = {}
    for m in chosen:
        per_room[m.room(src)] = per_room.get(m.room(src), 0) + 1
    assert per_room == {r: 2 for r in mutate.ROOMS}
    assert [(m.path, m.line, m.col, m.op) for m in chosen] == \
        [(m.path, m.line, m.col, m.op) for m in mutate.draw(all_sites, src, 16, 3)]
    assert mutate.room_of("lib/src/config.c") == "top" and mutate.room_of("lib/src/world/tracks.c") == "world"


def test_sample_keeps_the_kill_rate() -> None:
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(ROOT / "tools"), os.environ.get("PYTHONPATH", "")]))
    env.pop("LCP_ECU_PRESET", None)
    argv = [sys.executable, "-m", "lcptools", "mutate", "--count", str(SAMPLE_COUNT), "--seed", str(SAMPLE_SEED),
            "--stages", SAMPLE_STAGES, "--min-rate", str(SAMPLE_MIN_RATE)]
    r = subprocess.run(argv, cwd=ROOT, capture_output=True, text=True, timeout=3600, env=env)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-2000:]
    m = re.search(r"overall: (\d+) killed, (\d+) survived: kill rate ([\d.]+) %", r.stdout)
    assert m, r.stdout[-2000:]
    assert int(m.group(1)) + int(m.group(2)) >= SAMPLE_COUNT - 2  # stillborn / equivalent ones aside
    assert float(m.group(3)) >= SAMPLE_MIN_RATE


def _alive(pid: int) -> bool:
    """True while `pid` runs (a killed process that nobody reaped yet is a zombie: not alive)."""
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except (FileNotFoundError, IndexError):
        return False
    return state not in ("Z", "X")


def test_a_timed_out_stage_leaves_no_process(tmp_path: Path) -> None:
    """A mutant that loops runs in a test executable started by ctest: on the stage's time
    limit everything the stage started is killed, not only its first process (an orphaned
    loop would hold a core for the rest of the run)."""
    import time

    pid_file = tmp_path / "pid"
    cmd = ["sh", "-c", f"sh -c 'while :; do :; done' & echo $! > {pid_file}; wait"]
    ok, dt = mutate._run(cmd, dict(os.environ), tmp_path, 1.0)
    assert not ok and dt >= 1.0
    pid = int(pid_file.read_text())
    deadline = time.monotonic() + 10.0
    while _alive(pid) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert not _alive(pid), f"the looping grandchild {pid} outlived its stage"


def test_a_passing_and_a_failing_stage() -> None:
    assert mutate._run(["true"], dict(os.environ), ROOT, 10.0)[0]
    assert not mutate._run(["false"], dict(os.environ), ROOT, 10.0)[0]
