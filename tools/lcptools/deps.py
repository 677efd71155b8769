# SPDX-License-Identifier: Apache-2.0
"""`lcp deps COMMAND`: the Debian packages and Python extras a command needs.

The table is tools/deps.txt, the same file tools/lcp (bash) reads before Python exists:
`@GROUP = package ...` lines and `COMMAND: @GROUP ... +EXTRA ...` lines; `@all` is every
package of tools/apt-packages.txt.
"""

from __future__ import annotations

import subprocess
import sys
from dataclasses import dataclass, field
from pathlib import Path

from lcptools.paths import ROOT

DEPS = ROOT / "tools" / "deps.txt"
APT_LIST = ROOT / "tools" / "apt-packages.txt"


@dataclass
class Table:
    groups: dict[str, list[str]] = field(default_factory=dict)
    commands: dict[str, list[str]] = field(default_factory=dict)


def apt_list(path: Path = APT_LIST) -> list[str]:
    return [ln.strip() for ln in path.read_text().splitlines() if ln.strip() and not ln.strip().startswith("#")]


def load(path: Path = DEPS, apt: Path = APT_LIST) -> Table:
    t = Table()
    for n, raw in enumerate(path.read_text().splitlines(), 1):
        ln = raw.strip()
        if not ln or ln.startswith("#"):
            continue
        if ln.startswith("@"):
            name, eq, pkgs = ln[1:].partition("=")
            if not eq:
                raise ValueError(f"{path}:{n}: expected '@GROUP = package ...'")
            t.groups[name.strip()] = pkgs.split()
        else:
            name, colon, words = ln.partition(":")
            if not colon:
                raise ValueError(f"{path}:{n}: expected 'COMMAND: @group ... +extra ...'")
            t.commands[name.strip()] = words.split()
    t.groups["all"] = apt_list(apt)
    return t


def needs(t: Table, command: str) -> tuple[list[str], list[str]]:
    """(Debian packages, Python extras) of a command; an unknown one needs what `help` does."""
    words = t.commands.get(command, t.commands["help"])
    pkgs: list[str] = []
    for w in words:
        if w.startswith("@"):
            pkgs += [p for p in t.groups[w[1:]] if p not in pkgs]
    extras = [w[1:] for w in words if w.startswith("+")]
    return pkgs, extras


def installed(pkg: str) -> bool:
    r = subprocess.run(["dpkg-query", "-W", "-f=${Status}", pkg], capture_output=True, text=True)
    return "install ok installed" in r.stdout


def main(args) -> int:  # type: ignore[no-untyped-def]
    t = load()
    if args.command_name not in t.commands:
        print(f"lcp deps: no command {args.command_name!r} (one of: {', '.join(sorted(t.commands))})",
              file=sys.stderr)
        return 2
    pkgs, extras = needs(t, args.command_name)
    if args.format == "apt":
        print(" ".join(pkgs))
        return 0
    print(f"lcp {args.command_name} needs")
    print(f"  Debian packages: {' '.join(pkgs) or '-'}")
    missing = [p for p in pkgs if not installed(p)]
    print(f"  missing here:    {' '.join(missing) or 'none'}")
    print(f"  Python extras:   {' '.join(extras)} (tools/pyproject.toml; +core = its dependencies)")
    print("tools/lcp installs them when missing (as root; otherwise it prints the apt-get command).")
    return 0


def add_parser(sub) -> None:  # type: ignore[no-untyped-def]
    p = sub.add_parser("deps", help="print the Debian packages and Python extras a command needs",
                       description=__doc__, formatter_class=__import__("argparse").RawDescriptionHelpFormatter)
    p.add_argument("command_name", metavar="COMMAND", help="a subcommand, e.g. demo, run, test")
    p.add_argument("--format", choices=["text", "apt"], default="text",
                   help="text (default) or apt: the package names on one line")
    p.set_defaults(func=main)
