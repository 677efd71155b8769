# SPDX-License-Identifier: Apache-2.0
"""Every tracked source carries the Apache-2.0 SPDX header (tools/spdx.py decides which)."""

from __future__ import annotations

import subprocess
import sys

from lcptools.paths import ROOT


def test_every_source_has_the_spdx_header() -> None:
    r = subprocess.run([sys.executable, str(ROOT / "tools" / "spdx.py")], cwd=ROOT, capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
