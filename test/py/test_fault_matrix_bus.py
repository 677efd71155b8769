# SPDX-License-Identifier: Apache-2.0
"""The bus-level input-fault matrix (lcptools.fault_matrix_bus): each input group x bus
fault kind x phase of a change, closed loop through lcp-ecu on the stream transport, with
a car arriving in the target lane. Every case: no collision, the command inside the output
envelope, and the fault shown in LCP_STATUS (Faults, or InputError for a value the planner
rejects; a delayed object list or a ghost object carry no fault a receiver can see: for
them only the first two criteria hold). docs/faults.md holds the table of these results."""

from __future__ import annotations

import pytest

from lcptools import fault_matrix_bus as fm
from lcptools import faults


@pytest.fixture(scope="module")
def results() -> dict[tuple[str, str, str], dict]:
    return fm.run_all(workers=2)


@pytest.mark.parametrize("case", fm.cases(), ids=lambda c: "/".join(c).replace(" ", "_"))
def test_bus_fault_case(case: tuple[str, str, str], results: dict) -> None:
    m = results[case]
    assert not m["error"], m
    assert m["collisions"] == 0, m
    assert m["envelope"], m
    if m["visible"]:
        assert m["reported"], m
    assert fm.passed(m)


def test_docs_hold_this_table(results: dict) -> None:
    doc = faults.DOC.read_text()
    assert faults.splice_bus(doc, faults.bus_section(results)) == doc, \
        "docs/faults.md's bus-level table is stale: run `tools/lcp faults --write --bus`"
