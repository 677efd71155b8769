# SPDX-License-Identifier: Apache-2.0
"""docs/faults.md holds the fault matrix the cmocka binaries print now (lcp faults), and
every case of it passes."""

from __future__ import annotations

import pytest

from lcptools import faults


def test_fault_table_is_current_and_every_case_passes() -> None:
    section, ok = faults.generated_section("dev")
    doc = faults.DOC.read_text()
    assert faults.splice(doc, section) == doc, "docs/faults.md is stale: run `tools/lcp faults --write`"
    rows = [r for r in section.splitlines() if r.startswith("| ") and not r.startswith("| input group")]
    assert len(rows) == len(faults.BINARIES) * 4 * 3 * 5  # builds x groups x kinds x phases
    assert all(r.split("|")[4].strip() == "0" for r in rows)  # no collision
    assert all(r.split("|")[5].strip() == "kept" for r in rows)  # the envelope
    assert ok, "a fault-matrix case fails its criteria (run test_faults_motion)"


def test_splice_needs_the_markers() -> None:
    with pytest.raises(faults.FaultTableError):
        faults.splice("no markers here", "x")
