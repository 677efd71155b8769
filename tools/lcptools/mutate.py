# SPDX-License-Identifier: Apache-2.0
"""`lcp mutate`: mutation testing of lib/ against the cmocka suite, the stream goldens and
the closed-loop scenario library.

A copy of the repository (build/mutate/src) is configured and built once (Release, in
build/mutate/src/build/dev, so the Python tests of the copy run its lcp-ecu). Each mutant
changes one operator or constant on one line of one lib/src file (.c, .cpp). Mutants are
drawn reproducibly (--seed) and stratified over the rooms of lib/src (control, decide,
math, plan, rules, segments, world and the top-level files): --count is spread evenly
over the rooms, so every room gets the same sample size. Per mutant, the copy is rebuilt
incrementally and the kill pipeline runs, stopping at the first failure:

  1. the fast cmocka tests (ctest, the ECU's own tests excluded);
  2. the slow cmocka tests (determinism O0/O2 double and float, the odometry drives,
     the float builds of the fault matrix);
  3. the stream golden (test/py/test_stream_golden.py);
  4. the closed-loop suite: the scenario library (test/py/test_scenarios.py) and the
     fault matrix over lcp-ecu (test/py/test_fault_matrix_bus.py).

A mutant is killed when a stage fails or times out (a stage gets 3x its unmutated time),
survives when every stage passes, and is stillborn when it does not compile (not counted).
A mutant listed in test/mutants-equivalent.txt (file, line text, operator, why) is
equivalent: reported, not counted. The kill rate per room and overall and every survivor
(file:line, operator, line text) are printed; --min-rate makes the exit code 1 when the
overall rate falls below it (the sample `lcp test` runs).
"""

from __future__ import annotations

import os
import filecmp
import random
import signal
import re
import shutil
import subprocess
import sys
import time
from dataclasses import dataclass, field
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
SKIP_LINE = re.compile(r"^\s*(#|/\*|\*|//)|static const|_Static_assert|LCP_STATIC_ASSERT|^\s*assert\(")
EQUIVALENT = ROOT / "test" / "mutants-equivalent.txt"
ROOMS = ("control", "decide", "math", "plan", "rules", "segments", "world", "top")

#: ctest names of the slow stage (the rest of the lib/ suite is the fast stage).
SLOW = r"determinism|odometry|_float|example_minimal"
#: never run: the ECU's own tests and the symbol check (no lib/ logic).
NOT_LIB = r"test_ecu|test_fw_edges|test_secoc|forbidden"
STAGE_NAMES = ("cmocka", "cmocka-slow", "golden", "closed-loop")
PYTEST_STAGES = (("golden", ["test/py/test_stream_golden.py"]),
                 ("closed-loop", ["test/py/test_scenarios.py", "test/py/test_fault_matrix_bus.py"]))


@dataclass
class Mutant:
    path: Path
    line: int
    col: int
    op: str
    new: str
    old: str
    text: str = ""

    def rel(self, src: Path) -> str:
        return str(self.path.relative_to(src))

    def room(self, src: Path) -> str:
        return room_of(self.rel(src))


@dataclass
class Result:
    killed: int = 0
    survived: list = field(default_factory=list)
    equivalent: list = field(default_factory=list)
    stillborn: int = 0
    by_stage: dict = field(default_factory=dict)


def room_of(rel: str) -> str:
    """lib/src/<room>/x.c -> room; lib/src/x.c -> top."""
    parts = Path(rel).parts
    return parts[2] if len(parts) > 3 else "top"


def _code_only(line: str) -> str:
    """The line with its comments blanked (same length: the columns stay), so that no
    mutant changes a comment."""
    line = re.sub(r"/\*.*?(\*/|$)", lambda m: " " * len(m.group(0)), line)
    return re.sub(r"//.*$", lambda m: " " * len(m.group(0)), line)


def sites(src_root: Path) -> list[Mutant]:
    out: list[Mutant] = []
    files = sorted(list((src_root / "lib" / "src").rglob("*.c")) + list((src_root / "lib" / "src").rglob("*.cpp")))
    for f in files:
        for i, line in enumerate(f.read_text().splitlines()):
            if SKIP_LINE.search(line):
                continue
            code = _code_only(line)
            for pat, rep, name in OPERATORS:
                for m in re.finditer(pat, code):
                    out.append(Mutant(f, i, m.start(), name, rep, m.group(0), line.strip()))
    return out


@dataclass
class Equivalent:
    file: str
    op: str
    text: str
    why: str
    lineno: int


def load_equivalent(path: Path = EQUIVALENT) -> list[Equivalent]:
    """Entries `file | operator | line text | why` (one a line, # comments)."""
    out: list[Equivalent] = []
    if not path.exists():
        return out
    for n, raw in enumerate(path.read_text().splitlines(), 1):
        if not raw.strip() or raw.lstrip().startswith("#"):
            continue
        parts = [p.strip() for p in raw.split(" | ")]
        if len(parts) != 4 or not all(parts):
            raise SystemExit(f"{path.name}:{n}: expected `file | operator | line text | why`")
        out.append(Equivalent(parts[0], parts[1], parts[2], parts[3], n))
    return out


def stale_equivalent(root: Path = ROOT, entries: list[Equivalent] | None = None) -> list[str]:
    """Entries that no longer match the code: no such file, no line with that text, or
    the operator does not apply to it. One message each (empty: all current)."""
    names = {name: pat for pat, _, name in OPERATORS}
    bad = []
    for e in entries if entries is not None else load_equivalent():
        f = root / e.file
        if e.op not in names:
            bad.append(f"line {e.lineno}: unknown operator {e.op!r}")
            continue
        if not f.exists():
            bad.append(f"line {e.lineno}: {e.file} does not exist")
            continue
        lines = [ln.strip() for ln in f.read_text().splitlines()]
        if e.text not in lines:
            bad.append(f"line {e.lineno}: {e.file} has no line `{e.text}`")
        elif not re.search(names[e.op], e.text):
            bad.append(f"line {e.lineno}: {e.op} does not apply to `{e.text}`")
    return bad


def draw(all_sites: list[Mutant], src: Path, count: int, seed: int) -> list[Mutant]:
    """count mutants spread evenly over the rooms (the first rooms take the remainder)."""
    rng = random.Random(seed)
    by_room: dict[str, list[Mutant]] = {r: [] for r in ROOMS}
    for m in all_sites:
        by_room.setdefault(m.room(src), []).append(m)
    rooms = [r for r in ROOMS if by_room[r]]
    per_room = []
    for k, r in enumerate(rooms):
        n = count // len(rooms) + (1 if k < count % len(rooms) else 0)
        per_room.append(rng.sample(by_room[r], min(n, len(by_room[r]))))
    # run order round-robin over the rooms: a partial run (the log) covers them evenly
    return [m for rnd in range(max((len(p) for p in per_room), default=0)) for p in per_room if rnd < len(p)
            for m in [p[rnd]]]


PENDING = BUILD / "mutate" / "mutant-in-place"
NO_ERROR = "-Wno-error=parentheses"


def _copy_changed(a: str, b: str) -> str:
    """Copy a file whose content changed, with a new mtime (ninja rebuilds what depends
    on it); an unchanged one is left alone (nothing rebuilt)."""
    if os.path.exists(b) and filecmp.cmp(a, b, shallow=False):
        return b
    shutil.copyfile(a, b)
    return b


def _prepare(work: Path) -> Path:
    src = work / "src"
    if src.exists():
        for p in src.iterdir():  # keep src/build: the copy keeps its mtimes, ninja rebuilds what changed
            if p.name != "build":
                shutil.rmtree(p) if p.is_dir() and not p.is_symlink() else p.unlink()
    ignore = shutil.ignore_patterns("build", ".venv", ".git", "out", "__pycache__", ".mypy_cache")
    src.mkdir(parents=True, exist_ok=True)
    shutil.copytree(ROOT, src, ignore=ignore, dirs_exist_ok=True, copy_function=_copy_changed)
    # a run stopped while a mutant was in place: that file's objects are the mutant's
    if PENDING.exists():
        stale = src / PENDING.read_text().strip()
        if stale.exists():
            stale.touch()
        PENDING.unlink()
    if (ROOT / ".venv").exists() and not (src / ".venv").exists():
        (src / ".venv").symlink_to((ROOT / ".venv").resolve())
    build = src / "build" / "dev"
    subprocess.run(["cmake", "-S", str(src), "-B", str(build), "-G", "Ninja", "-DCMAKE_BUILD_TYPE=Release",
                    "-DLCP_BUILD_TESTS=ON", f"-DLCP_PYTHON={ROOT / '.venv' / 'bin' / 'python'}", "-Wno-dev",
                    # `a || b && c` of an `||` -> `&&` mutant is legal C: only a style warning
                    f"-DCMAKE_C_FLAGS={NO_ERROR}", f"-DCMAKE_CXX_FLAGS={NO_ERROR}"],
                   check=True, stdout=subprocess.DEVNULL)
    subprocess.run(["cmake", "--build", str(build)], check=True, stdout=subprocess.DEVNULL)
    return build


def _stages(build: Path, src: Path) -> list[tuple[str, list[str], dict]]:
    env = dict(os.environ, LCP_ROOT=str(src), PYTHONDONTWRITEBYTECODE="1")
    env.pop("LCP_ECU_PRESET", None)
    ctest = ["ctest", "--test-dir", str(build), "--stop-on-failure", "-E"]
    out = [("cmocka", ctest + [f"{NOT_LIB}|{SLOW}"], env), ("cmocka-slow", ctest + [NOT_LIB, "-R", SLOW], env)]
    py = str(ROOT / ".venv" / "bin" / "python")
    for name, files in PYTEST_STAGES:
        out.append((name, [py, "-m", "pytest", "-x", "-q", "-p", "no:cacheprovider", *files], env))
    return out


def _fast_targets(build: Path) -> list[str]:
    """The executables of the fast cmocka stage (lcp_unit_test: target name = test name)."""
    r = subprocess.run(["ctest", "--test-dir", str(build), "-N", "-E", f"{NOT_LIB}|{SLOW}"], capture_output=True,
                       text=True, check=True)
    return re.findall(r"Test\s+#\d+: (\S+)", r.stdout)


def _run(cmd: list[str], env: dict, cwd: Path, timeout: float | None) -> tuple[bool, float]:
    """(passed, seconds); a timeout is a failure.

    The stage runs in its own process group and the whole group is killed on a timeout:
    a mutant that loops forever runs inside a test executable that ctest (or pytest)
    started, and killing only ctest would leave that executable spinning on a core for
    the rest of the machine's run."""
    t0 = time.monotonic()
    proc = subprocess.Popen(cmd, env=env, cwd=cwd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True)
    try:
        ok = proc.wait(timeout=timeout) == 0
    except subprocess.TimeoutExpired:
        ok = False
    finally:
        _kill_group(proc)
    return ok, time.monotonic() - t0


def _kill_group(proc: subprocess.Popen) -> None:
    """SIGKILL every process left in `proc`'s group (a finished stage's group is empty)."""
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):
        pass
    proc.wait()


def main(args) -> int:
    work = BUILD / "mutate"
    # SIGTERM / SIGHUP end the run through the finally below (the mutated file restored)
    for sig in (signal.SIGTERM, signal.SIGHUP):
        signal.signal(sig, lambda *_: sys.exit(143))
    equivalent = load_equivalent()
    stale = stale_equivalent(ROOT, equivalent)
    if stale:
        for s in stale:
            print(f"lcp mutate: {EQUIVALENT.name} {s}", file=sys.stderr)
        return 2
    print("lcp mutate: copying the tree and building it once ...", flush=True)
    build = _prepare(work)
    src = work / "src"
    stages = [st for st in _stages(build, src) if args.stages is None or st[0] in args.stages.split(",")]
    if not stages:
        print(f"lcp mutate: --stages names none of {', '.join(STAGE_NAMES)}", file=sys.stderr)
        return 2
    limits = []
    for name, cmd, env in stages:
        ok, dt = _run(cmd, env, src, None)
        if not ok:
            print(f"lcp mutate: the unmutated {name} stage fails; fix that first", file=sys.stderr)
            return 2
        limits.append(max(20.0, 3.0 * dt))
        print(f"lcp mutate: unmutated {name} stage {dt:.1f} s (a mutant's limit {limits[-1]:.0f} s)", flush=True)
    fast_targets = _fast_targets(build)
    all_sites = sites(src)
    chosen = draw(all_sites, src, args.count, args.seed)
    if args.only:
        # re-check named mutants (`file:line:operator`, e.g. the survivors of a run)
        want = {tuple(x.rsplit(":", 2)) for x in args.only.split(",")}
        chosen = [m for m in all_sites if (m.rel(src), str(m.line + 1), m.op) in want]
        missing = want - {(m.rel(src), str(m.line + 1), m.op) for m in chosen}
        if missing:
            print(f"lcp mutate: --only: no site {':'.join(sorted(missing)[0])}", file=sys.stderr)
            return 2
    eq_keys = {(e.file, e.op, e.text): e for e in equivalent}
    res: dict[str, Result] = {r: Result() for r in ROOMS}
    t0 = time.monotonic()
    for m in tqdm(chosen, desc="mutants", unit="mutant", file=sys.stderr):
        r = res[m.room(src)]
        if (m.rel(src), m.op, m.text) in eq_keys:
            r.equivalent.append((m, eq_keys[(m.rel(src), m.op, m.text)].why))
            continue
        text = m.path.read_text()
        lines = text.splitlines(keepends=True)
        ln = lines[m.line]
        lines[m.line] = ln[:m.col] + m.new + ln[m.col + len(m.old):]
        PENDING.write_text(m.rel(src))
        m.path.write_text("".join(lines))
        try:
            # the fast stage's executables first (one compile of the mutated file, relinks);
            # the rest of the tree (the slow tests' own copies of lib/, lcp-ecu) only when
            # the mutant gets past it
            if subprocess.run(["cmake", "--build", str(build), "--target", *fast_targets],
                              capture_output=True).returncode != 0:
                r.stillborn += 1
                continue
            built_all = False
            for (name, cmd, env), limit in zip(stages, limits):
                if name != "cmocka" and not built_all:
                    built_all = True
                    if subprocess.run(["cmake", "--build", str(build)], capture_output=True).returncode != 0:
                        r.stillborn += 1
                        break
                ok, _ = _run(cmd, env, src, limit)
                if not ok:
                    r.killed += 1
                    r.by_stage[name] = r.by_stage.get(name, 0) + 1
                    if args.verbose:
                        tqdm.write(f"  killed by {name}: {m.rel(src)}:{m.line + 1}: {m.op}", file=sys.stderr)
                    break
            else:
                r.survived.append(m)
                if args.verbose:
                    tqdm.write(f"  SURVIVED: {m.rel(src)}:{m.line + 1}: {m.op}: {m.text}", file=sys.stderr)
        finally:
            m.path.write_text(text)
            PENDING.unlink()
    subprocess.run(["cmake", "--build", str(build)], capture_output=True)
    return _report(res, src, len(chosen), len(all_sites), args, time.monotonic() - t0)


def _report(res: dict[str, Result], src: Path, drawn: int, n_sites: int, args, seconds: float) -> int:
    print(f"\nmutants: {drawn} drawn of {n_sites} sites (seed {args.seed}, stratified over {len(ROOMS)} rooms), "
          f"stages {args.stages or ','.join(STAGE_NAMES)}, {seconds:.0f} s")
    print(f"{'room':<10} {'killed':>6} {'survived':>8} {'equiv':>5} {'stillborn':>9} {'kill rate':>9}   killed by stage")
    tk = ts = 0
    for room, r in res.items():
        counted = r.killed + len(r.survived)
        tk += r.killed
        ts += len(r.survived)
        rate = f"{100.0 * r.killed / counted:.1f} %" if counted else "-"
        stages = ", ".join(f"{k} {v}" for k, v in r.by_stage.items())
        print(f"{room:<10} {r.killed:6d} {len(r.survived):8d} {len(r.equivalent):5d} {r.stillborn:9d} {rate:>9}   {stages}")
    total = 100.0 * tk / (tk + ts) if tk + ts else 0.0
    print(f"overall: {tk} killed, {ts} survived: kill rate {total:.1f} %")
    for r in res.values():
        for m in r.survived:
            print(f"  survived: {m.rel(src)}:{m.line + 1}: {m.op}: {m.text}")
        for m, why in r.equivalent:
            print(f"  equivalent: {m.rel(src)}:{m.line + 1}: {m.op}: {why}")
    if args.min_rate is not None and total < args.min_rate:
        print(f"lcp mutate: kill rate {total:.1f} % is below --min-rate {args.min_rate:g} %", file=sys.stderr)
        return 1
    return 0


def add_parser(sub) -> None:
    p = sub.add_parser("mutate", help="mutation testing of lib/ (every room) against cmocka, goldens, scenarios",
                       description=__doc__, formatter_class=__import__("argparse").RawDescriptionHelpFormatter)
    p.add_argument("--count", type=int, default=48,
                   help="mutants to draw, spread evenly over the 8 rooms (default 48: 6 a room)")
    p.add_argument("--seed", type=int, default=1, help="random seed of the draw (default 1)")
    p.add_argument("--min-rate", type=float, default=None,
                   help="exit 1 when the overall kill rate is below this percentage")
    p.add_argument("--stages", default=None,
                   help="comma-separated subset of the kill pipeline (cmocka,cmocka-slow,golden,closed-loop; "
                        "default all: the figure of docs/testing.md)")
    p.add_argument("--only", default=None,
                   help="comma-separated mutants FILE:LINE:OPERATOR to run instead of a draw (a re-check of survivors)")
    p.add_argument("-v", "--verbose", action="store_true", help="print each mutant's fate as it is known")
    p.set_defaults(func=main)
