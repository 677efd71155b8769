# SPDX-License-Identifier: Apache-2.0
"""SocketCAN tests need a real vcan0: fail (never skip) when there is none."""

from __future__ import annotations

import subprocess

import pytest


@pytest.fixture(scope="session")
def vcan0() -> str:
    r = subprocess.run(["ip", "-details", "link", "show", "vcan0"], capture_output=True, text=True)
    if r.returncode != 0:
        pytest.fail("no vcan0 here: run through `tools/lcp test` (host vcan0 or the VM)")
    return "vcan0"
