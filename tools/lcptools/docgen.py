# SPDX-License-Identifier: Apache-2.0
"""`lcp docs`: the generated parts of docs/, made from their sources.

A page marks each generated block with `<!-- lcp docs: NAME -->` ... `<!-- lcp docs: end -->`:
  config     docs/configuration.md: the defaults table of lib/include/lcp/lcp_config.h;
  campaigns  docs/sumo.md: the summary table and criteria of every docs/results/*.summary.json
             (what `lcp sweep` writes as summary.json), in the form of `lcp sweep`'s summary.md.
`lcp docs` rewrites the blocks, `--check` only says which are stale (exit 1), and
`--import DIR` first copies DIR/summary.json (an `lcp sweep` result folder) to docs/results/.
"""

from __future__ import annotations

import datetime
import re
import subprocess
import sys
from pathlib import Path
from typing import Callable

from lcptools import jsonio
from lcptools.paths import ROOT

DOCS = ROOT / "docs"
RESULTS = DOCS / "results"
CONFIG_H = ROOT / "lib" / "include" / "lcp" / "lcp_config.h"
#: The shipped campaigns shown, in this order (others in docs/results/ follow by name).
CAMPAIGN_ORDER = ("highway", "mandatory")


def config_table() -> str:
    """The `| field | default | unit | range | meaning |` table of lcp_config.h as Markdown."""
    rows = []
    for ln in CONFIG_H.read_text().splitlines():
        m = re.match(r"\s*\*\s*(\|.*\|)\s*$", ln)
        if m:
            rows.append(m.group(1))
    if len(rows) < 3:
        raise SystemExit(f"lcp docs: no config table found in {CONFIG_H}")
    out = []
    for i, row in enumerate(rows):
        cells = [c.strip() for c in row.strip("|").split("|")]
        if i == 1:
            out.append("|" + "|".join("---" for _ in cells) + "|")
        elif i == 0:
            out.append("| " + " | ".join(cells) + " |")
        else:
            cells[0] = ", ".join(f"`{n.strip()}`" for n in cells[0].split(",") if n.strip())
            out.append("| " + " | ".join(cells) + " |")
    return "\n".join(out) + "\n"


def campaigns() -> str:
    from lcptools.sumo.sweep import markdown

    files = sorted(RESULTS.glob("*.summary.json"),
                   key=lambda p: (CAMPAIGN_ORDER.index(p.name.split(".")[0])
                                  if p.name.split(".")[0] in CAMPAIGN_ORDER else len(CAMPAIGN_ORDER), p.name))
    if not files:
        return "No committed results yet (docs/results/*.summary.json).\n"
    parts = []
    for f in files:
        name = f.name.split(".")[0]
        summary = jsonio.loads_strict(f.read_text())
        crit = "".join(f"\n- {'met' if c['ok'] else 'MISSED'}: {c['criterion']}: {c['detail']}"
                       for c in summary.get("criteria", []))
        src = summary.get("source", {})
        how = f"`tools/lcp sweep tools/campaigns/{name}.yaml`" + (
            f" ({', '.join(f'{k} {v}' for k, v in src.items())})" if src else "")
        parts.append(f"{how}:\n\n" + markdown(summary, name) + crit + "\n")
    return "\n".join(parts)


BLOCKS: dict[str, tuple[Path, Callable[[], str]]] = {
    "config": (DOCS / "configuration.md", config_table),
    "campaigns": (DOCS / "sumo.md", campaigns),
}


def render(text: str, name: str, body: str) -> str:
    start, end = f"<!-- lcp docs: {name} -->", "<!-- lcp docs: end -->"
    i = text.find(start)
    if i < 0:
        raise SystemExit(f"lcp docs: no '{start}' marker")
    j = text.find(end, i)
    if j < 0:
        raise SystemExit(f"lcp docs: '{start}' has no '{end}'")
    return text[: i + len(start)] + "\n" + body + text[j:]


def stale() -> list[str]:
    """Names of the generated blocks whose committed text is not what they are made of now."""
    out = []
    for name, (page, make) in BLOCKS.items():
        text = page.read_text()
        if render(text, name, make()) != text:
            out.append(f"{page.relative_to(ROOT)} ({name})")
    return out


def main(args) -> int:  # type: ignore[no-untyped-def]
    for d in args.import_dirs or []:
        src = Path(d) / "summary.json"
        if not src.is_file():
            print(f"lcp docs: {src}: no such file (an `lcp sweep` result folder has one)", file=sys.stderr)
            return 2
        summary = jsonio.loads_strict(src.read_text())  # strict JSON only
        # Provenance: the commit and day of the import (the run's own build is the working tree's).
        rev = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True, text=True)
        summary.setdefault("source", {"commit": rev.stdout.strip() or "unknown",
                                      "date": datetime.date.today().isoformat()})
        RESULTS.mkdir(parents=True, exist_ok=True)
        (RESULTS / f"{Path(d).resolve().name}.summary.json").write_text(jsonio.dumps(summary, indent=2) + "\n")
        print(f"lcp docs: imported {src} as {(RESULTS / (Path(d).resolve().name + '.summary.json')).relative_to(ROOT)}")
    if args.check:
        bad = stale()
        for b in bad:
            print(f"lcp docs: stale: {b} (run tools/lcp docs)")
        return 1 if bad else 0
    for name, (page, make) in BLOCKS.items():
        text = page.read_text()
        new = render(text, name, make())
        if new != text:
            page.write_text(new)
            print(f"lcp docs: wrote {page.relative_to(ROOT)} ({name})")
    return 0


def add_parser(sub) -> None:  # type: ignore[no-untyped-def]
    p = sub.add_parser("docs", help="regenerate the generated tables of docs/ (config defaults, campaign results)",
                       description=__doc__, formatter_class=__import__("argparse").RawDescriptionHelpFormatter)
    p.add_argument("--check", action="store_true", help="only check: exit 1 when a generated block is stale")
    p.add_argument("--import", dest="import_dirs", nargs="+", metavar="DIR",
                   help="first copy DIR/summary.json (lcp sweep results) to docs/results/<DIR name>.summary.json")
    p.set_defaults(func=main)
