# SPDX-License-Identifier: Apache-2.0
"""lcptools: the Python side of lcp (build/test runner, VM with a real vcan0, bus tools)."""

from pathlib import Path as _Path


def _version() -> str:
    """The repository's VERSION file: the one version source (CMake reads it too)."""
    try:
        return (_Path(__file__).resolve().parents[2] / "VERSION").read_text().strip()
    except OSError:
        return "unknown"


__version__ = _version()
