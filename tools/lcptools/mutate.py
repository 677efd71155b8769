# SPDX-License-Identifier: Apache-2.0
"""`lcp mutate`: mutation testing of lib/ against its cmocka suite.

A copy of the repository (build/mutate/src) is configured once; then each mutant
changes one operator or constant on one line of one lib/src file, rebuilds
incrementally and runs the lib/ unit tests (ctest, the ECU's own tests excluded).
A mutant is killed when a test fails, survives when all pass, and is stillborn when it
does not compile (not counted). Mutants are drawn reproducibly (--seed) from every
applicable site; the kill rate and the survivors (file:line, what changed) are printed.
"""

from __future__ import annotations

import random
import re
import shutil
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

from tqdm import tqdm

from lcptools.paths import BUILD, ROOT

# (pattern, replacement, name): each applied at one occurrence on one line.
OPERATORS = [
    (r" < ", " <= ", "< to <="), (r" <= ", " < ", "<= to <"), (r" > ", " >= ", "> to >="),
    (r" >= ", " > ", ">= to >"), (r" == ", " != ", "== to !="), (r" != ", " == ", "!= to =="),
    (r" && ", " || ", "&& to ||"), (r" \|\| ", " && ", "|| to &&"), (r" \+ ", " - ", "+ to -"),
    (r" - ", " + ", "- to +"), (r" \* ", " / ", "* to /"), (r"\b0\.5\b", "0.6", "0.5 to 0.6"),
    (r"\b1\.0\b", "1.1", "1.0 to 1.1"), (r"\breturn 1;", "return 0;", "return 1 to 0"),
    (r"\breturn 0;", "return 1;", "return 0 to 1"), (r"\bfmax\(", "fmin(", "fmax to fmin"),
    (r"\bfmin\(", "fmax(", "fmin to fmax"),
]
SKIP_LINE = re.compile(r"^\s*(#|/\*|\*|//)|LCP_|static const|_Static_assert")


@dataclass
class Mutant:
    path: Path
    line: int
    col: int
    op: str
    new: str
    old: str


def sites(src_root: Path) -> list[Mutant]:
    out = []
    for f in sorted((src_root / "lib" / "src").rglob("*.c")):
        for i, line in enumerate(f.read_text().splitlines()):
            if SKIP_LINE.search(line):
                continue
            for pat, rep, name in OPERATORS:
                for m in re.finditer(pat, line):
                    out.append(Mutant(f, i, m.start(), name, rep, m.group(0)))
    return out


def _prepare(work: Path) -> Path:
    src = work / "src"
    if src.exists():
        shutil.rmtree(src)
    ignore = shutil.ignore_patterns("build", ".venv", ".git", "out", "__pycache__", ".mypy_cache")
    shutil.copytree(ROOT, src, ignore=ignore)
    build = work / "build"
    subprocess.run(["cmake", "-S", str(src), "-B", str(build), "-G", "Ninja", "-DCMAKE_BUILD_TYPE=Release",
                    f"-DLCP_PYTHON={ROOT / '.venv' / 'bin' / 'python'}", "-Wno-dev"], check=True,
                   stdout=subprocess.DEVNULL)
    subprocess.run(["cmake", "--build", str(build)], check=True, stdout=subprocess.DEVNULL)
    return build


def _tests(build: Path, timeout: float) -> bool:
    """True when every lib/ unit test passes."""
    r = subprocess.run(["ctest", "--test-dir", str(build), "-E", "test_ecu|test_fw_edges|forbidden", "--timeout",
                        str(int(timeout)), "--stop-on-failure"], capture_output=True, text=True)
    return r.returncode == 0


def main(args) -> int:
    work = BUILD / "mutate"
    print("lcp mutate: copying the tree and building it once ...", flush=True)
    build = _prepare(work)
    if not _tests(build, 120):
        print("lcp mutate: the unmutated suite fails; fix that first", file=sys.stderr)
        return 2
    all_sites = sites(work / "src")
    rng = random.Random(args.seed)
    chosen = rng.sample(all_sites, min(args.count, len(all_sites)))
    killed, survived, stillborn = 0, [], 0
    t0 = time.monotonic()
    for m in tqdm(chosen, desc="mutants", unit="mutant", file=sys.stderr):
        text = m.path.read_text()
        lines = text.splitlines(keepends=True)
        ln = lines[m.line]
        lines[m.line] = ln[:m.col] + m.new + ln[m.col + len(m.old):]
        m.path.write_text("".join(lines))
        try:
            ok_build = subprocess.run(["cmake", "--build", str(build)], capture_output=True).returncode == 0
            if not ok_build:
                stillborn += 1
            elif _tests(build, 60):
                survived.append(m)
            else:
                killed += 1
        finally:
            m.path.write_text(text)
    subprocess.run(["cmake", "--build", str(build)], capture_output=True)
    counted = killed + len(survived)
    rate = 100.0 * killed / counted if counted else 0.0
    print(f"\nmutants: {len(chosen)} drawn of {len(all_sites)} sites (seed {args.seed}), {stillborn} did not compile, "
          f"{killed} killed, {len(survived)} survived: kill rate {rate:.1f} % ({time.monotonic() - t0:.0f} s)")
    for m in survived:
        rel = m.path.relative_to(work / "src")
        print(f"  survived: {rel}:{m.line + 1}: {m.op}")
    return 0


def add_parser(sub) -> None:
    p = sub.add_parser("mutate", help="mutation testing of lib/ against the cmocka suite (kill rate)",
                       description=__doc__, formatter_class=__import__("argparse").RawDescriptionHelpFormatter)
    p.add_argument("--count", type=int, default=60, help="mutants to draw (default 60)")
    p.add_argument("--seed", type=int, default=1, help="random seed of the draw (default 1)")
    p.set_defaults(func=main)
