# SPDX-License-Identifier: Apache-2.0
"""docs/rules.md is generated from the rule list and tables (tools/lcptools/rules_doc.py)
and lists every rule of lib/include/lcp/lcp_rules.h: it cannot go stale."""

from __future__ import annotations

import subprocess
import sys

from lcptools import rules_doc
from lcptools.dbc import choice_names
from lcptools.paths import ROOT


def test_docs_rules_md_is_current() -> None:
    assert rules_doc.DOC.read_text() == rules_doc.render(), "run: tools/lcp rules --write docs/rules.md"


def test_every_rule_is_listed_with_its_bus_value() -> None:
    text = rules_doc.DOC.read_text()
    for v, name in choice_names("LCP_STATUS", "LimitingRule").items():
        assert f"| {v} | `{name}` |" in text


def test_fold_order_is_the_c_table() -> None:
    assert rules_doc.fold_order(ROOT / "lib" / "src" / "rules" / "seg2.c") == [
        "MOTION_PLAN", "TARGET_LEADER", "NEW_LEADER_CAP", "LEAVING_LEADER", "HOLD_BRAKE"]


def test_cli_check_fails_on_a_stale_file(tmp_path) -> None:
    f = tmp_path / "rules.md"
    f.write_text("old\n")
    r = subprocess.run([sys.executable, "-m", "lcptools", "rules", "--check", str(f)], capture_output=True, text=True,
                       cwd=ROOT / "tools", timeout=60)
    assert r.returncode == 1 and "out of date" in r.stderr
    r = subprocess.run([sys.executable, "-m", "lcptools", "rules", "--check", str(rules_doc.DOC)], capture_output=True,
                       text=True, cwd=ROOT / "tools", timeout=60)
    assert r.returncode == 0, r.stderr


def test_every_check_is_listed_with_its_bus_value() -> None:
    text = rules_doc.DOC.read_text()
    for v, name in choice_names("LCP_STATUS", "CheckRule").items():
        assert f"| {v} | `{name}` |" in text
