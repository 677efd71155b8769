# SPDX-License-Identifier: Apache-2.0
"""README.md is a guide that tells the truth: at most 250 lines, its links lead somewhere,
its C example is docs/examples/minimal.c (built and run by ctest as example_minimal), and
every shell command in its ```sh blocks runs as pasted, from the repository root, exit 0.

A few long commands are run elsewhere in CI and not here; NOT_HERE names them and where
they run, and a test keeps that list honest (each entry must still be in the README).
"""

from __future__ import annotations

import os
import re
import subprocess
from pathlib import Path

import pytest

from lcptools.paths import ROOT

README = ROOT / "README.md"

#: Command prefix -> where CI runs it instead (no skip: these are simply not collected).
NOT_HERE = {
    "tools/lcp test": "CI itself: .ci/run runs `tools/lcp test`, this test is part of it",
    "tools/lcp sweep tools/campaigns/smoke.yaml": "the 'SUMO smoke campaign' stage of `tools/lcp test`",
    "tools/lcp vm -- uname -r": "test/py/test_vm_cli.py::test_vm_returns_the_commands_exit_code (uname -r in the VM)",
    "tools/lcp vm -- .venv/bin/python -m lcptools record": "test/vcan/test_traces_vcan.py::test_record (on vcan0)",
    "tools/lcp fuzz": "the 'libFuzzer' stage of `tools/lcp test` (every target, 60 s each)",
    "tools/lcp lint": "the 'static analysis' stage of `tools/lcp test`",
}

#: Generous limits per command (seconds): a loaded 2-core machine, builds included.
TIMEOUT_S = {"tools/lcp demo": 1800, "tools/lcp bench": 1800, "tools/lcp mutate": 1800, "tools/lcp human": 900,
             "tools/lcp fit": 900}


def _text() -> str:
    return README.read_text()


def blocks(lang: str) -> list[str]:
    return re.findall(rf"^```{lang}\n(.*?)^```$", _text(), flags=re.S | re.M)


def commands() -> list[str]:
    """The README's shell commands: one per line of its ```sh blocks (a trailing backslash
    continues a line), in order."""
    out: list[str] = []
    for b in blocks("sh"):
        cur = ""
        for ln in b.splitlines():
            if not ln.strip():
                continue
            cur += ln.rstrip("\\").rstrip() + " " if ln.endswith("\\") else ln
            if not ln.endswith("\\"):
                out.append(cur.strip())
                cur = ""
    return out


def _here(cmd: str) -> bool:
    return not any(cmd.startswith(p) for p in NOT_HERE)


def test_readme_is_a_short_guide() -> None:
    n = len(_text().splitlines())
    assert n <= 250, f"README.md has {n} lines (at most 250: put the rest in docs/)"
    for must in ("tools/lcp demo", "tools/lcp test", "--stream", "lcp_planner_init", "lcp_planner_tick"):
        assert must in _text(), must


def test_readme_links_exist() -> None:
    """Every relative link of README.md and docs/*.md leads to a file, except the pages other
    work adds (listed: the coordinator checks them at merge)."""
    pending: set[str] = set()
    pages = [README, *sorted((ROOT / "docs").glob("*.md")), ROOT / "CHANGELOG.md"]
    missing = []
    for page in pages:
        for target in re.findall(r"\]\(([^)#\s]+)(?:#[^)]*)?\)", page.read_text()):
            if re.match(r"[a-z]+://", target):
                continue
            path = (page.parent / target).resolve()
            rel = os.path.relpath(path, ROOT)
            if not path.exists() and rel not in pending:
                missing.append(f"{page.relative_to(ROOT)} -> {target}")
    assert not missing, missing


def test_docs_pages() -> None:
    for name in ("model", "bus", "configuration", "sumo", "human", "targets", "development"):
        page = ROOT / "docs" / f"{name}.md"
        assert page.is_file() and len(page.read_text().splitlines()) > 20, page
        assert f"docs/{name}.md" in _text(), f"README.md does not link docs/{name}.md"
    assert (ROOT / "CHANGELOG.md").is_file() and "tried" in (ROOT / "CHANGELOG.md").read_text()
    lic = (ROOT / "LICENSE").read_text()
    assert "Apache License" in lic and "Version 2.0, January 2004" in lic


def test_c_example_is_the_tested_file() -> None:
    (c,) = blocks("c")
    assert c == (ROOT / "docs" / "examples" / "minimal.c").read_text()
    assert "example_minimal" in (ROOT / "test" / "CMakeLists.txt").read_text()


def test_c_example_runs_as_the_readme_says() -> None:
    presets = [p for p in (os.environ.get("LCP_ECU_PRESET"), "dev", "release") if p]
    exe = next((e for e in (ROOT / "build" / p / "test" / "example_minimal" for p in presets) if e.exists()), None)
    assert exe is not None, "example_minimal is not built (cmake --build --preset dev)"
    r = subprocess.run([str(exe)], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    said = re.search(r"It prints `([^`]+)`", _text())
    assert said and r.stdout.strip() == said.group(1), (r.stdout, said)


def test_every_subcommand_has_an_example() -> None:
    from lcptools import cli

    sub = next(a for a in cli.build_parser()._actions if a.dest == "command")
    cmds = commands()
    for name in sub.choices:  # type: ignore[attr-defined]
        assert any(c.startswith(f"tools/lcp {name} ") or c == f"tools/lcp {name}" or
                   f"lcptools {name} " in c for c in cmds), f"no example of `lcp {name}` in README.md"


def test_not_here_list_is_current() -> None:
    cmds = commands()
    for prefix, where in NOT_HERE.items():
        assert any(c.startswith(prefix) for c in cmds), f"{prefix!r} is no longer in README.md: drop it from NOT_HERE"
        assert where


@pytest.mark.parametrize("cmd", [c for c in commands() if _here(c)])
def test_readme_command_runs_as_pasted(cmd: str) -> None:
    limit = next((t for p, t in TIMEOUT_S.items() if cmd.startswith(p)), 600)
    r = subprocess.run(["bash", "-c", "set -o pipefail; " + cmd], cwd=ROOT, capture_output=True, text=True,
                       timeout=limit)
    assert r.returncode == 0, f"{cmd}\nexit {r.returncode}\n{r.stdout[-3000:]}\n{r.stderr[-3000:]}"
    assert "Traceback" not in r.stderr, r.stderr[-3000:]
