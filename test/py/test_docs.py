# SPDX-License-Identifier: Apache-2.0
"""The generated tables of docs/ are what `lcp docs` makes of their sources today: the
config defaults of lcp_config.h (docs/configuration.md) and the committed campaign results
docs/results/*.summary.json (docs/sumo.md). An edit by hand, or a source changed without
`tools/lcp docs`, fails here."""

from __future__ import annotations

import re

from lcptools import docgen, jsonio
from lcptools.paths import ROOT


def test_generated_blocks_are_current() -> None:
    assert docgen.stale() == [], "run tools/lcp docs"


def test_a_hand_edit_is_caught() -> None:
    page = ROOT / "docs" / "configuration.md"
    text = page.read_text()
    edited = text.replace("| `tick_s` | 0.02 |", "| `tick_s` | 0.03 |")
    assert edited != text
    assert docgen.render(edited, "config", docgen.config_table()) == text


def test_config_table_has_every_documented_field() -> None:
    table = docgen.config_table()
    for name in ("tick_s", "w_time", "follower_min_gap_s", "pattern_future", "weights"):
        assert f"`{name}`" in table, name
    assert len(table.splitlines()) >= 55


def test_campaign_tables_are_the_committed_summaries() -> None:
    files = sorted((ROOT / "docs" / "results").glob("*.summary.json"))
    assert {f.name.split(".")[0] for f in files} >= {"highway", "mandatory"}
    text = (ROOT / "docs" / "sumo.md").read_text()
    for f in files:
        s = jsonio.loads_strict(f.read_text())
        name = f.name.split(".")[0]
        assert f"Campaign `{name}`:" in text
        for d, st in s["total"].items():
            row = re.search(rf"^\| \*\*total\*\* \| {d} \| (\d+) \| ([0-9.]+) \|", text.split(f"Campaign `{name}`:")[1],
                            re.M)
            assert row and int(row.group(1)) == st["episodes"] and float(row.group(2)) == round(st["success"], 2)
