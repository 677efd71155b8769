# SPDX-License-Identifier: Apache-2.0
"""What each command installs: tools/deps.txt (read by the bash wrapper and by `lcp deps`),
tools/apt-packages.txt, tools/requirements.txt and tools/pyproject.toml agree, and the
wrapper installs a command's packages only. The wrapper runs here against overrides
(LCP_DEPS_FILE, LCP_APT_LIST, LCP_INSTALLED_LIST: what counts as installed,
LCP_DEPS_DRY_RUN: print the plan, install nothing), never really uninstalling anything."""

from __future__ import annotations

import re
import shutil
import subprocess
import tomllib
from pathlib import Path

import pytest

from lcptools import cli, deps
from lcptools.paths import ROOT

TABLE = deps.load()
TEST_ONLY = {"clang", "libclang-rt-14-dev", "cppcheck", "valgrind", "gcc-arm-none-eabi", "libnewlib-arm-none-eabi",
             "libstdc++-arm-none-eabi-newlib", "qemu-system-arm", "qemu-user"}


def _pins(lines: list[str]) -> dict[str, str]:
    out = {}
    for ln in lines:
        ln = ln.split("#")[0].strip()
        if ln:
            name, _, ver = ln.partition("==")
            assert ver, f"{ln}: not pinned (name==version)"
            out[name.strip().lower()] = ver.strip()
    return out


def test_every_apt_package_is_in_exactly_one_group() -> None:
    apt = deps.apt_list()
    where: dict[str, list[str]] = {}
    for g, pkgs in TABLE.groups.items():
        if g != "all":
            for p in pkgs:
                where.setdefault(p, []).append(g)
    assert {p: g for p, g in where.items() if len(g) > 1} == {}
    assert sorted(set(apt) - set(where)) == [], "in tools/apt-packages.txt but in no group of tools/deps.txt"
    assert sorted(set(where) - set(apt)) == [], "in a group of tools/deps.txt but not in tools/apt-packages.txt"


def test_every_subcommand_has_a_line() -> None:
    sub = next(a for a in cli.build_parser()._actions if a.dest == "command")
    names = set(sub.choices)  # type: ignore[attr-defined]
    assert names <= set(TABLE.commands), sorted(names - set(TABLE.commands))
    assert set(TABLE.commands) - names <= {"help", "sweep-ray"}
    for c, words in TABLE.commands.items():
        for w in words:
            assert w.startswith(("@", "+")), (c, w)
            if w.startswith("@"):
                assert w[1:] in TABLE.groups, (c, w)


def test_pyproject_and_requirements_agree() -> None:
    py = tomllib.loads((ROOT / "tools" / "pyproject.toml").read_text())["project"]
    lists = {"core": py["dependencies"], **py["optional-dependencies"]}
    assert set(lists) == {"core", "sumo", "ray", "formats", "dev"}
    declared: dict[str, str] = {}
    for name, lst in lists.items():
        for k, v in _pins(lst).items():
            assert k not in declared, f"{k} in two pyproject lists"
            declared[k] = v
    reqs = _pins((ROOT / "tools" / "requirements.txt").read_text().splitlines())
    assert reqs == declared, "tools/requirements.txt (the full pinned set) and tools/pyproject.toml differ"
    for c, words in TABLE.commands.items():
        for w in words:
            if w.startswith("+"):
                assert w[1:] in lists, (c, w)
    assert py["version"] == (ROOT / "VERSION").read_text().strip()


def test_the_demo_needs_no_test_only_tools() -> None:
    pkgs, extras = deps.needs(TABLE, "demo")
    assert not set(pkgs) & TEST_ONLY, sorted(set(pkgs) & TEST_ONLY)
    for p in ("build-essential", "cmake", "libeigen3-dev", "libcmocka-dev", "can-utils", "qemu-system-x86"):
        assert p in pkgs, p
    assert extras == ["core"]
    pkgs, extras = deps.needs(TABLE, "decode")
    assert pkgs == ["python3", "python3-venv"] and extras == ["core"]
    pkgs, extras = deps.needs(TABLE, "test")
    assert pkgs == deps.apt_list() and sorted(extras) == ["core", "dev", "formats", "ray", "sumo"]


def _sandbox(tmp_path: Path) -> Path:
    """A copy of the wrapper with the project's tables and no venv: the wrapper's view of a fresh clone."""
    (tmp_path / "tools").mkdir()
    for f in ("lcp", "deps.txt", "apt-packages.txt", "requirements.txt", "requirements-nodeps.txt", "pyproject.toml"):
        shutil.copy(ROOT / "tools" / f, tmp_path / "tools" / f)
    return tmp_path / "tools" / "lcp"


def _plan(script: Path, installed: list[str], *argv: str) -> tuple[list[str], str, list[str]]:
    lst = script.parent / "installed.txt"
    lst.write_text("".join(p + "\n" for p in installed))
    r = subprocess.run([str(script), *argv], capture_output=True, text=True, timeout=60,
                       env={"PATH": "/usr/bin:/bin", "LCP_INSTALLED_LIST": str(lst), "LCP_DEPS_DRY_RUN": "1"})
    assert r.returncode == 0, r.stderr
    apt = re.search(r"^apt: (.*)$", r.stdout, re.M)
    venv = re.search(r"^venv: (.*)$", r.stdout, re.M)
    extras = re.search(r"^python extras: (.*)$", r.stdout, re.M)
    assert apt and venv and extras, r.stdout
    return apt.group(1).split(), venv.group(1), extras.group(1).split()


@pytest.mark.parametrize("argv,command", [
    (["decode", "x.log"], "decode"), (["--help"], "help"), (["run", "--help"], "help"), ([], "help"),
    (["--version"], "help"), (["demo"], "demo"), (["test", "-k", "x"], "test"), (["sweep", "c.yaml"], "sweep"),
    (["sweep", "c.yaml", "--engine", "ray"], "sweep-ray"), (["sweep", "--engine=ray", "c.yaml"], "sweep-ray"),
    (["no-such-command"], "help"), (["vm", "--", "sh", "-c", "x --help"], "vm"), (["deps", "test"], "deps"),
])
def test_wrapper_installs_what_the_command_needs(tmp_path: Path, argv: list[str], command: str) -> None:
    script = _sandbox(tmp_path)
    apt, venv, extras = _plan(script, [], *argv)
    pkgs, want_extras = deps.needs(TABLE, command)
    assert apt == pkgs, (argv, command)
    assert venv == "new"
    assert extras == [e for e in want_extras if e != "core"]


def test_wrapper_installs_only_what_is_missing(tmp_path: Path) -> None:
    script = _sandbox(tmp_path)
    pkgs, _ = deps.needs(TABLE, "demo")
    apt, _, _ = _plan(script, [p for p in pkgs if p != "cmake"], "demo")
    assert apt == ["cmake"]
    apt, _, _ = _plan(script, pkgs, "demo")
    assert apt == []


def test_lcp_deps_prints_the_same_packages() -> None:
    import sys

    r = subprocess.run([sys.executable, "-m", "lcptools", "deps", "demo", "--format", "apt"], capture_output=True,
                       text=True, timeout=60, cwd=ROOT)
    assert r.returncode == 0, r.stderr
    assert r.stdout.split() == deps.needs(TABLE, "demo")[0]
    r = subprocess.run([sys.executable, "-m", "lcptools", "deps", "nonsense"], capture_output=True, text=True,
                       timeout=60, cwd=ROOT)
    assert r.returncode == 2 and "no command 'nonsense'" in r.stderr


def test_a_tool_inside_the_vm_gets_its_own_needs_too(tmp_path: Path) -> None:
    """`lcp vm -- .venv/bin/python -m lcptools sumo ...` runs sumo in the VM: the VM's packages
    and sumo's (the sumo extra) are installed on the host, whose tree the VM shares."""
    script = _sandbox(tmp_path)
    apt, _, extras = _plan(script, [], "vm", "--", ".venv/bin/python", "-m", "lcptools", "sumo", "w.yaml", "--help")
    vm_pkgs, _ = deps.needs(TABLE, "vm")
    sumo_pkgs, _ = deps.needs(TABLE, "sumo")
    assert apt == vm_pkgs + [p for p in sumo_pkgs if p not in vm_pkgs]
    assert extras == ["sumo"]
    apt, _, extras = _plan(script, [], "vm", "--", "uname", "-r")
    assert apt == vm_pkgs and extras == []
