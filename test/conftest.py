# SPDX-License-Identifier: Apache-2.0
"""Shared pytest setup: paths and the built binaries."""

from __future__ import annotations

import os
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tools"))
os.environ.setdefault("LCP_ROOT", str(ROOT))
