# SPDX-License-Identifier: Apache-2.0
"""`lcp fuzz`: the libFuzzer targets of test/fuzz (clang, ASan + UBSan, preset `fuzz`).

  fuzz_stream   candump text -> parser -> rx (E2E, validity, object list) -> tick -> tx
  fuzz_planner  the planner with adversarial inputs (raw bytes as every input field)
  fuzz_config   the config file parser
Each output frame is decoded with the DBC's codec and checked against the envelope
(test/fuzz/fuzz_check.h). Seeds: test/fuzz/corpus/<target>/ (committed; the planner's
are written by the build's seed_planner, they depend on struct layout). New inputs go
to build/fuzz-corpus/<target>/. A crash is copied to test/fuzz/regressions/<target>/:
every run replays those first, so a crash found once stays a regression test.
"""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

from lcptools.paths import BUILD, ROOT

TARGETS = ("stream", "planner", "config")
FUZZ_BUILD = BUILD / "fuzz"
SEEDS = ROOT / "test" / "fuzz" / "corpus"
REGRESSIONS = ROOT / "test" / "fuzz" / "regressions"


@dataclass
class Result:
    target: str
    ok: bool
    runs: int
    seconds: float
    detail: str


def build() -> bool:
    for argv in (["cmake", "--preset", "fuzz", "-Wno-dev"], ["cmake", "--build", "--preset", "fuzz"]):
        if subprocess.run(argv, cwd=ROOT, stdout=subprocess.DEVNULL).returncode != 0:
            print(f"lcp fuzz: `{' '.join(argv)}` failed", file=sys.stderr)
            return False
    return True


def _seed_dirs(target: str) -> list[Path]:
    dirs = []
    if target == "planner":
        gen = BUILD / "fuzz-seeds" / "planner"
        gen.mkdir(parents=True, exist_ok=True)
        subprocess.run([str(FUZZ_BUILD / "test" / "fuzz" / "seed_planner"), str(gen)], check=True)
        dirs.append(gen)
    elif (SEEDS / target).is_dir():
        dirs.append(SEEDS / target)
    return dirs


def run_target(target: str, seconds: float) -> Result:
    exe = FUZZ_BUILD / "test" / "fuzz" / f"fuzz_{target}"
    work = BUILD / "fuzz-corpus" / target
    work.mkdir(parents=True, exist_ok=True)
    crashes = BUILD / "fuzz-crashes"
    crashes.mkdir(parents=True, exist_ok=True)
    t0 = time.monotonic()
    # Regressions first: each saved crash input must now pass.
    reg = sorted((REGRESSIONS / target).glob("*")) if (REGRESSIONS / target).is_dir() else []
    if reg:
        r = subprocess.run([str(exe), *map(str, reg)], capture_output=True, text=True)
        if r.returncode != 0:
            return Result(target, False, 0, time.monotonic() - t0, "a saved regression input fails again:\n" +
                          r.stderr[-3000:])
    argv = [str(exe), f"-max_total_time={int(seconds)}", "-print_final_stats=1", "-timeout=10", "-rss_limit_mb=2048",
            f"-artifact_prefix={crashes}/{target}-", str(work), *map(str, _seed_dirs(target))]
    r = subprocess.run(argv, capture_output=True, text=True)
    m = re.search(r"stat::number_of_executed_units:\s*(\d+)", r.stderr)
    runs = int(m.group(1)) if m else 0
    took = time.monotonic() - t0
    if r.returncode != 0:
        found = sorted(crashes.glob(f"{target}-*"), key=lambda p: p.stat().st_mtime)
        saved = ""
        if found:
            dest = REGRESSIONS / target
            dest.mkdir(parents=True, exist_ok=True)
            shutil.copy(found[-1], dest / found[-1].name)
            saved = f" (saved as {dest / found[-1].name}: commit it with the fix)"
        tail = "\n".join(r.stderr.splitlines()[-25:])
        return Result(target, False, runs, took, f"crash or check failure{saved}:\n{tail}")
    return Result(target, True, runs, took, f"{runs} runs, {runs / max(took, 1e-9):.0f}/s")


def run_all(seconds: float, targets: tuple[str, ...] = TARGETS) -> list[Result]:
    return [run_target(t, seconds) for t in targets]


def main(args) -> int:
    if not build():
        return 2
    seconds = args.minutes * 60.0
    results = run_all(seconds, tuple(args.target) if args.target else TARGETS)
    for r in results:
        print(f"fuzz_{r.target}: {'ok' if r.ok else 'FAILED'} in {r.seconds:.0f} s - {r.detail}")
    failed = sum(not r.ok for r in results)
    print(f"{len(results) - failed} passed, {failed} failed")
    return 1 if failed else 0


def add_parser(sub) -> None:
    p = sub.add_parser("fuzz", help="run the libFuzzer targets (stream + rx + tick, planner, config parser)",
                       description=__doc__, formatter_class=__import__("argparse").RawDescriptionHelpFormatter)
    p.add_argument("--minutes", type=float, default=1.0, help="time per target (default 1)")
    p.add_argument("--target", action="append", choices=TARGETS, help="only this target (repeatable)")
    p.set_defaults(func=main)
