# SPDX-License-Identifier: Apache-2.0
"""Where things are: the repository root, build folders, caches."""

from __future__ import annotations

import os
from pathlib import Path

ROOT = Path(os.environ.get("LCP_ROOT", Path(__file__).resolve().parents[2]))
BUILD = ROOT / "build"
VENV_PYTHON = ROOT / ".venv" / "bin" / "python"
DBC = ROOT / "dbc" / "lcp.dbc"


def cache_dir() -> Path:
    """Cache for downloaded artefacts (the VM kernel): $LCP_CACHE or ~/.cache/lcp."""
    base = os.environ.get("LCP_CACHE") or os.path.join(
        os.environ.get("XDG_CACHE_HOME") or os.path.expanduser("~/.cache"), "lcp"
    )
    p = Path(base)
    p.mkdir(parents=True, exist_ok=True)
    return p


def build_dir(preset: str) -> Path:
    return BUILD / preset


def ecu_binary(preset: str = "dev") -> Path:
    """lcp-ecu of a build preset. $LCP_ECU_PRESET stands in for the dev build (lcp test
    runs the Python and vcan0 tests on the coverage build, to count what they reach)."""
    if preset == "dev":
        preset = os.environ.get("LCP_ECU_PRESET") or "dev"
    return build_dir(preset) / "firmware_sim" / "lcp-ecu"
