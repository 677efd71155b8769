#!/usr/bin/env python3
"""SPDX licence headers: check (default) or add (--apply) `SPDX-License-Identifier: Apache-2.0`.

Covers the tracked sources: C/C++ (.c .h .cpp .hpp: `/* SPDX-... */` as the first line),
Python, shell, CMake, YAML and the wrapper tools/lcp (`# SPDX-...`, after a shebang line).
Data, generated text, JSON and Markdown are left alone. `--check` exits 1 and names every
file without the header; `--apply` adds it where it is missing (idempotent).

    python3 tools/spdx.py            # check
    python3 tools/spdx.py --apply    # add the missing headers
"""

from __future__ import annotations

import argparse
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
ID = "SPDX-License-Identifier: Apache-2.0"
C_LIKE = {".c", ".h", ".cpp", ".hpp"}
HASH = {".py", ".sh", ".cmake", ".yaml", ".yml", ".toml"}
HASH_NAMES = {"CMakeLists.txt", "lcp", "run"}  # tools/lcp, .ci/run
SKIP_PARTS = {"golden", "fixtures", "corpus", "regressions", "data"}


def targets() -> list[Path]:
    files = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True, check=True).stdout.split()
    out = []
    for f in files:
        p = Path(f)
        if SKIP_PARTS & set(p.parts):
            continue
        if p.suffix in C_LIKE or p.suffix in HASH or p.name in HASH_NAMES:
            out.append(ROOT / p)
    return out


def has_header(path: Path) -> bool:
    head = path.read_text(errors="replace").splitlines()[:3]
    return any(ID in ln for ln in head)


def add_header(path: Path) -> None:
    text = path.read_text()
    if path.suffix in C_LIKE:
        path.write_text(f"/* {ID} */\n" + text)
        return
    lines = text.splitlines(keepends=True)
    at = 1 if lines and lines[0].startswith("#!") else 0
    lines.insert(at, f"# {ID}\n")
    path.write_text("".join(lines))


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--apply", action="store_true", help="add the missing headers (default: only check)")
    args = ap.parse_args()
    missing = [p for p in targets() if not has_header(p)]
    if args.apply:
        for p in missing:
            add_header(p)
        print(f"spdx: added the header to {len(missing)} files")
        return 0
    for p in missing:
        print(f"spdx: no '{ID}' in {p.relative_to(ROOT)}")
    print(f"spdx: {len(missing)} of {len(targets())} files without the header")
    return 1 if missing else 0


if __name__ == "__main__":
    sys.exit(main())
