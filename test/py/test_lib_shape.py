# SPDX-License-Identifier: Apache-2.0
"""The shape of lib/: every source file at most 400 lines, every function body at most 80
lines (a brace-matching scan of the C and C++ sources: a function is a top-level `{`
after a `)`; comments and string literals are skipped), and no episode stories in the
comments (issue 33: a rule's comment says what it does in general terms)."""

from __future__ import annotations

import re
from pathlib import Path

from lcptools.paths import ROOT

LIB = ROOT / "lib"
MAX_FILE_LINES = 400
MAX_FUNCTION_LINES = 80
SOURCES = sorted(p for p in LIB.rglob("*") if p.suffix in (".c", ".h", ".cpp", ".hpp"))


def _blank_comments_and_strings(text: str) -> str:
    """text with comments, string and character literals replaced by spaces (newlines kept)."""
    def blank(m: re.Match[str]) -> str:
        return re.sub(r"[^\n]", " ", m.group(0))
    return re.sub(r'/\*.*?\*/|//[^\n]*|"(?:\\.|[^"\\\n])*"|\'(?:\\.|[^\'\\\n])*\'', blank, text, flags=re.S)


def functions(text: str) -> list[tuple[str, int, int]]:
    """(name, first line, lines) of each top-level brace block that follows a `)`: the
    function definitions (struct, enum and initialiser blocks follow no `)`)."""
    code = _blank_comments_and_strings(text)
    out: list[tuple[str, int, int]] = []
    depth = 0
    start = 0
    name = ""
    for i, ch in enumerate(code):
        if ch == "{":
            if depth == 0:
                head = code[:i].rstrip()
                if head.endswith(")") or re.search(r"\)\s*(const|noexcept|override)\s*$", head):
                    m = re.search(r"(\w+)\s*\([^;{}]*\)\s*[\w\s]*$", head)
                    name = m.group(1) if m else "?"
                    start = i
                else:
                    name = ""
            depth += 1
        elif ch == "}":
            depth -= 1
            if depth == 0 and name:
                first = code.count("\n", 0, start) + 1
                last = code.count("\n", 0, i) + 1
                out.append((name, first, last - first + 1))
                name = ""
    return out


def test_scan_finds_functions() -> None:
    src = "static int f(int a)\n{\n    /* } */\n    return a;\n}\nstruct s { int x; };\nint g(void) { return '}'; }\n"
    assert functions(src) == [("f", 2, 4), ("g", 7, 1)]
    assert len(SOURCES) > 40


def test_files_at_most_400_lines() -> None:
    long = {str(p.relative_to(ROOT)): n for p in SOURCES if (n := len(p.read_text().splitlines())) > MAX_FILE_LINES}
    assert not long, long


def test_functions_at_most_80_lines() -> None:
    long = {f"{p.relative_to(ROOT)}:{line} {name}": n for p in SOURCES
            for name, line, n in functions(p.read_text()) if n > MAX_FUNCTION_LINES}
    assert not long, long


def test_no_episode_stories() -> None:
    bad = [f"{p.relative_to(ROOT)}:{i}" for p in SOURCES for i, ln in enumerate(p.read_text().splitlines(), 1)
           if re.search(r"\bseed\b|veh/h|\bepisode", ln, flags=re.I)]
    assert not bad, bad
