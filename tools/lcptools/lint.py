# SPDX-License-Identifier: Apache-2.0
"""`lcp lint`: static analysis of lib/ and firmware_sim/ with cppcheck and its MISRA
C:2012 addon. Every cppcheck warning is an error; a MISRA finding must be covered by a
justified deviation of its rule for its room in tools/misra_deviations.txt, and a
deviation that no finding needs any more is reported as stale (the list only shrinks)."""

from __future__ import annotations

import re
import subprocess
import sys
from collections import Counter
from dataclasses import dataclass
from pathlib import Path

from lcptools.paths import BUILD, ROOT

DEVIATIONS = ROOT / "tools" / "misra_deviations.txt"
ROOMS = ("lib", "firmware_sim")


@dataclass
class Lint:
    findings: Counter[tuple[str, str]]
    other: list[str]
    undeviated: list[str]
    stale: list[str]


def deviations(path: Path = DEVIATIONS) -> dict[tuple[str, str], str]:
    out: dict[tuple[str, str], str] = {}
    for n, ln in enumerate(path.read_text().splitlines(), 1):
        if not ln.strip() or ln.startswith("#"):
            continue
        m = re.match(r"(\d+\.\d+)\s+(\S+)\s+([AR]): (.+)", ln)
        if not m:
            raise SystemExit(f"{path}:{n}: expected 'RULE ROOMS A|R: justification'")
        for room in m.group(2).split(","):
            if room not in ROOMS:
                raise SystemExit(f"{path}:{n}: unknown room '{room}' (lib or firmware_sim)")
            out[(m.group(1), room)] = m.group(4)
    return out


def run(gen: Path = BUILD / "dev" / "generated") -> Lint:
    cmd = ["cppcheck", "--addon=misra", "--std=c11", "--enable=warning,style,performance,portability",
           "--inline-suppr", "-q", "--suppress=missingIncludeSystem", f"-I{ROOT / 'lib' / 'include'}",
           f"-I{ROOT / 'lib' / 'src'}", f"-I{ROOT / 'firmware_sim'}", f"-I{gen / 'ecu'}", f"-I{gen}",
           "-DLCP_MAX_OBJECTS=32", "--template={file}:{line}: {severity}: {id}: {message}",
           str(ROOT / "lib" / "src"), str(ROOT / "firmware_sim")]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise SystemExit(f"lcp lint: cppcheck failed: {r.stderr[-2000:]}")
    findings: Counter[tuple[str, str]] = Counter()
    other: list[str] = []
    for ln in r.stderr.splitlines():
        m = re.match(r"(\S+?):(\d+): (\w+): (\S+): (.*)", ln)
        if not m:
            continue
        rel = Path(m.group(1)).resolve()
        try:
            rel = rel.relative_to(ROOT)
        except ValueError:
            continue
        room = rel.parts[0]
        if room not in ROOMS:
            continue  # generated code (build/) is cantools', not ours
        rule = m.group(4)
        if rule.startswith("misra-c2012-"):
            findings[(rule.removeprefix("misra-c2012-"), room)] += 1
        else:
            other.append(f"{rel}:{m.group(2)}: {m.group(3)}: {rule}: {m.group(5)}")
    dev = deviations()
    undeviated = [f"MISRA {rule} in {room}/ ({n}x) has no deviation" for (rule, room), n in sorted(findings.items())
                  if (rule, room) not in dev]
    stale = [f"deviation {rule} for {room}/ is not needed any more" for (rule, room) in sorted(dev)
             if (rule, room) not in findings]
    return Lint(findings, other, undeviated, stale)


def main(args) -> int:
    from lcptools import build

    # cppcheck reads the generated codec headers of the dev build: built when missing.
    if not (BUILD / "dev" / "generated" / "lcp_dbc_meta.h").exists():
        try:
            build.resolve("dev", "lcp lint")
        except build.BuildError as e:
            print(e, file=sys.stderr)
            return 1
    res = run()
    dev = deviations()
    print(f"{'rule':<6} {'room':<13} {'findings':>8}  justification")
    for (rule, room), n in sorted(res.findings.items(), key=lambda kv: (tuple(int(x) for x in kv[0][0].split('.')), kv[0][1])):
        print(f"{rule:<6} {room:<13} {n:>8}  {dev.get((rule, room), 'NOT DEVIATED')}")
    for ln in res.other + res.undeviated + res.stale:
        print(f"lcp lint: {ln}", file=sys.stderr)
    bad = len(res.other) + len(res.undeviated) + len(res.stale)
    print(f"{'1 passed, 0 failed' if bad == 0 else '0 passed, 1 failed'} "
          f"(cppcheck warnings {len(res.other)}, undeviated rules {len(res.undeviated)}, stale deviations {len(res.stale)})")
    return 0 if bad == 0 else 1


def add_parser(sub) -> None:
    p = sub.add_parser("lint", help="cppcheck + MISRA C:2012 over lib/ and firmware_sim/ against the deviation list",
                       description=__doc__)
    p.set_defaults(func=main)
