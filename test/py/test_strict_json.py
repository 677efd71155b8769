# SPDX-License-Identifier: Apache-2.0
"""Every JSON the tools write is strict JSON (RFC 8259): no Infinity, -Infinity or NaN, which
JavaScript's JSON.parse rejects and jq turns into 1.8e308. The writers go through
lcptools.jsonio (non-finite numbers become null); the scenario library's result files and
every committed JSON file parse with a strict parser."""

from __future__ import annotations

import ast
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from lcptools import jsonio
from lcptools.paths import ROOT


def test_non_finite_numbers_become_null() -> None:
    obj = {"a": math.inf, "b": [-math.inf, math.nan, 1.5], "c": (2, {"d": np.float64("inf")}), "e": np.int64(3),
           "f": np.array([1.0, np.inf])}
    text = jsonio.dumps(obj)
    assert jsonio.loads_strict(text) == {"a": None, "b": [None, None, 1.5], "c": [2, {"d": None}], "e": 3,
                                         "f": [1.0, None]}
    with pytest.raises(ValueError):
        jsonio.loads_strict('{"x": Infinity}')
    with pytest.raises(ValueError):
        jsonio.loads_strict('[NaN]')


def test_every_writer_is_strict() -> None:
    """No json.dump/json.dumps call in tools/ outside jsonio unless it passes allow_nan=False."""
    bad = []
    for f in sorted((ROOT / "tools" / "lcptools").rglob("*.py")):
        if f.name == "jsonio.py":
            continue
        for node in ast.walk(ast.parse(f.read_text())):
            if (isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute) and node.func.attr in ("dump", "dumps")
                    and isinstance(node.func.value, ast.Name) and node.func.value.id == "json"):
                strict = any(k.arg == "allow_nan" and isinstance(k.value, ast.Constant) and k.value.value is False
                             for k in node.keywords)
                if not strict:
                    bad.append(f"{f.relative_to(ROOT)}:{node.lineno}")
    assert not bad, bad


def test_committed_json_is_strict() -> None:
    files = subprocess.run(["git", "ls-files", "*.json"], cwd=ROOT, capture_output=True, text=True).stdout.split()
    assert "CMakePresets.json" in files
    for f in files:
        jsonio.loads_strict((ROOT / f).read_text())


def test_scenario_results_are_strict(tmp_path: Path) -> None:
    """The whole scenario library's per-scenario JSON (where gaps to absent neighbours and
    times that never came are infinite inside the tools) parses strictly."""
    r = subprocess.run([sys.executable, "-m", "lcptools", "run", str(ROOT / "tools" / "scenarios"), "--no-plots",
                        "--out", str(tmp_path)], capture_output=True, text=True, timeout=1800, cwd=ROOT)
    assert r.returncode in (0, 1), r.stderr
    files = sorted(tmp_path.glob("*.json"))
    assert len(files) == len(list((ROOT / "tools" / "scenarios").glob("*.yaml")))
    nulls = 0
    for f in files:
        text = f.read_text()
        jsonio.loads_strict(text)
        nulls += text.count("null")
    assert nulls > 0  # the infinities are there, as null
