# SPDX-License-Identifier: Apache-2.0
"""The build a tool runs: pick the preset's lcp-ecu and build it when it is missing.

Every command that runs lcp-ecu takes `--preset`. Without it, a tool uses the dev build
when it exists, else the release build (the one `lcp demo` makes), else it builds
release; `$LCP_ECU_PRESET` (set by `lcp test`) stands in for the default. What it builds
or falls back to is said on stderr, so nothing happens silently.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

from lcptools.paths import ROOT, build_dir

#: Tried in this order when no --preset is given.
DEFAULT_PRESETS = ("dev", "release")


class BuildError(Exception):
    """The preset could not be configured or built (the message says which and why)."""


def ecu_path(preset: str) -> Path:
    return build_dir(preset) / "firmware_sim" / "lcp-ecu"


def build(preset: str, tool: str = "lcp") -> None:
    """cmake --preset PRESET && cmake --build --preset PRESET (a no-op when current)."""
    for argv in (["cmake", "--preset", preset, "-Wno-dev"], ["cmake", "--build", "--preset", preset]):
        try:
            r = subprocess.run(argv, cwd=ROOT, capture_output=True, text=True)
        except FileNotFoundError:
            raise BuildError(f"{tool}: cmake is not installed (tools/lcp deps {tool.split()[-1]} lists what is needed)")
        if r.returncode != 0:
            tail = (r.stdout[-1500:] + r.stderr[-1500:]).strip()
            raise BuildError(f"{tool}: `{' '.join(argv)}` failed:\n{tail}")


def presets() -> list[str]:
    """The configure presets of CMakePresets.json."""
    data = json.loads((ROOT / "CMakePresets.json").read_text())
    return [p["name"] for p in data["configurePresets"] if not p.get("hidden")]


def resolve(preset: str | None, tool: str) -> str:
    """The preset whose lcp-ecu the tool runs, built first when it is missing.
    An unknown preset is a user error (SystemExit with one line: exit 2)."""
    env = os.environ.get("LCP_ECU_PRESET")
    if env and preset in (None, "dev"):  # as lcptools.paths.ecu_binary: it stands in for dev
        preset = env
    if preset is not None and preset not in presets():
        raise SystemExit(f"{tool}: no preset {preset!r} in CMakePresets.json (one of: {', '.join(presets())})")
    if preset is None:
        for p in DEFAULT_PRESETS:
            if ecu_path(p).exists():
                if p != DEFAULT_PRESETS[0]:
                    print(f"{tool}: using the {p} build ({ecu_path(DEFAULT_PRESETS[0]).relative_to(ROOT)} is not "
                          f"built; --preset chooses)", file=sys.stderr)
                return p
        preset = "release"
    if not ecu_path(preset).exists():
        print(f"{tool}: {ecu_path(preset).relative_to(ROOT)} is not built: building the {preset} preset "
              f"(cmake --preset {preset} && cmake --build --preset {preset}; ~2 min on 2 cores)",
              file=sys.stderr, flush=True)
        build(preset, tool)
        print(f"{tool}: built {ecu_path(preset).relative_to(ROOT)}", file=sys.stderr)
    return preset


def add_preset_argument(p, what: str = "lcp-ecu") -> None:  # type: ignore[no-untyped-def]
    p.add_argument("--preset", default=None,
                   help=f"which build's {what}: a CMake preset (default: dev if built, else release; "
                   "built when missing)")
