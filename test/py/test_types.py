# SPDX-License-Identifier: Apache-2.0
"""The lcptools package type-checks (mypy)."""

from __future__ import annotations

import subprocess
import sys

from lcptools.paths import ROOT


def test_mypy_clean() -> None:
    r = subprocess.run([sys.executable, "-m", "mypy", "--ignore-missing-imports", "--no-error-summary",
                        str(ROOT / "tools" / "lcptools")], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr
