# SPDX-License-Identifier: Apache-2.0
"""The decision layer's rules on the bus: each rule of lib/include/lcp/lcp_rules.h has a
regression scenario that makes it bind the command (LCP_STATUS.LimitingRule, decoded
with cantools by the closed loop), a BOUND rule disabled in the configuration
(rules_disabled) no longer binds there, a SAFETY rule cannot be disabled, and the DBC's
VAL_ table is the C list."""

from __future__ import annotations

import re
import subprocess
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import can
import pytest
import yaml

from lcptools import scenario
from lcptools.dbc import choice_names, database
from lcptools.paths import ROOT, ecu_binary
from lcptools.runcmd import _worker

HEADER = ROOT / "lib" / "include" / "lcp" / "lcp_rules.h"
LIBRARY = sorted((ROOT / "tools" / "scenarios").glob("*.yaml"))
GOLDEN_INPUT = ROOT / "test" / "golden" / "fig12b_input.log"


def c_rules() -> list[tuple[str, int, str, str]]:
    """(NAME, value, name, KIND) of LCP_RULE_LIST, in order."""
    return [(n, int(v), t, k) for n, v, t, k in
            re.findall(r'X\((\w+), (\d+), "(\w+)", (\w+)\)', HEADER.read_text())]


def scenario_of(rule: str) -> Path:
    """The library scenario that names `rule` in expect.limiting_rules."""
    for p in LIBRARY:
        if rule in (scenario.load(p).expect.limiting_rules or []):
            return p
    raise AssertionError(f"no scenario in tools/scenarios names rule {rule} in expect.limiting_rules")


def test_dbc_val_table_is_the_c_list() -> None:
    assert choice_names("LCP_STATUS", "LimitingRule") == {v: t for _, v, t, _ in c_rules()}
    assert [v for _, v, _, _ in c_rules()] == list(range(len(c_rules())))


@pytest.mark.parametrize("rule", [t for _, _, t, k in c_rules() if k != "NONE" and t != "input_loss"])
def test_every_rule_has_a_regression_scenario(rule: str) -> None:
    scenario_of(rule)


def _run_with(path: Path, tmp: Path, disabled: int) -> dict:
    data = yaml.safe_load(path.read_text())
    data.setdefault("planner", {})["rules_disabled"] = disabled
    f = tmp / path.name
    f.write_text(yaml.safe_dump(data))
    return _worker((str(f), "stream", "vcan0", "dev", None))


BOUND = [(t, v) for _, v, t, k in c_rules() if k == "BOUND"]


@pytest.fixture(scope="module")
def runs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, tuple[dict, dict]]:
    """For each BOUND rule its scenario as shipped and with the rule disabled."""
    tmp = tmp_path_factory.mktemp("rules")
    jobs = []
    for rule, code in BOUND:
        d = tmp / rule
        d.mkdir()
        jobs += [(scenario_of(rule), d / "on", 0), (scenario_of(rule), d / "off", 1 << code)]
    for _, folder, _ in jobs:
        folder.mkdir()
    with ProcessPoolExecutor(max_workers=2) as ex:
        ms = list(ex.map(_run_with, [j[0] for j in jobs], [j[1] for j in jobs], [j[2] for j in jobs]))
    return {rule: (ms[2 * i], ms[2 * i + 1]) for i, (rule, _) in enumerate(BOUND)}


@pytest.mark.parametrize("rule", [r for r, _ in BOUND])
def test_rule_binds_on_the_bus_and_not_when_disabled(rule: str, runs: dict[str, tuple[dict, dict]]) -> None:
    on, off = runs[rule]
    assert on["rule_ticks"].get(rule, 0) > 0, on["rule_ticks"]
    assert off["rule_ticks"].get(rule, 0) == 0, off["rule_ticks"]
    assert on["timeline"] != off["timeline"] or on["rule_ticks"] != off["rule_ticks"]


@pytest.mark.parametrize("rule", [t for _, _, t, k in c_rules() if k in ("SAFETY", "NONE")])
def test_safety_rules_cannot_be_disabled(rule: str, tmp_path: Path) -> None:
    code = {t: v for _, v, t, _ in c_rules()}[rule]
    cfg = tmp_path / "r.cfg"
    cfg.write_text(f"rules_disabled = {1 << code}\n")
    r = subprocess.run([str(ecu_binary()), "--print-config", "--config", str(cfg)], capture_output=True, text=True,
                       timeout=30)
    assert r.returncode != 0 and "rules_disabled" in r.stderr, (r.returncode, r.stderr)


def test_input_loss_on_the_bus(tmp_path: Path) -> None:
    """The Fig. 12(b) input with the host-lane frames gone from 1 s on (in segment 1):
    once the lane times out segment 1 ends, the command ramps to the comfortable
    deceleration (envelope) and then LCP_STATUS.LimitingRule says INPUT_LOSS on every
    frame."""
    lines = GOLDEN_INPUT.read_text().splitlines()
    t0 = float(lines[0].split(")")[0][1:])
    kept = [ln for ln in lines if not (" vcan0 111#" in ln and float(ln.split(")")[0][1:]) - t0 >= 1.0)]
    assert len(kept) < len(lines)
    inp = tmp_path / "in.log"
    inp.write_text("\n".join(kept) + "\n")
    out = tmp_path / "out.log"
    r = subprocess.run([str(ecu_binary()), "--stream", str(inp), "--out", str(out)], capture_output=True, timeout=60)
    assert r.returncode == 0, r.stderr
    db = database()
    st = db.get_message_by_name("LCP_STATUS")
    rules = [st.decode(bytes(m.data))["LimitingRule"] for m in can.LogReader(str(out)) if m.arbitration_id == st.frame_id]
    names = [str(x) for x in rules]
    n1 = int(1.0 / 0.02)
    assert "INPUT_LOSS" not in names[:n1]
    # the command ramps down to input_loss_decel_mps2 within the jerk envelope, then stays
    # at that deceleration
    assert names[-200:] == ["INPUT_LOSS"] * 200, names[n1:]


#: A library scenario in which each check vetoes a start or the continuation.
CHECK_SCENES = {"follower_brake": "rule_flow_up", "follower_gap": "category_a_gap_beside",
                "follower_dmin": "fig12b_accelerate", "leader_brake": "rule_gap_leader", "same_gap": "fig12a_wait",
                "conflict": "cutin_abort", "follower_response": "closing_follower_response"}


def test_every_check_is_reported_on_the_bus() -> None:
    checks = choice_names("LCP_STATUS", "CheckRule")
    assert set(CHECK_SCENES) == set(checks.values()) - {"none"}
    paths = [str(ROOT / "tools" / "scenarios" / f"{s}.yaml") for s in CHECK_SCENES.values()]
    with ProcessPoolExecutor(max_workers=2) as ex:
        ms = list(ex.map(_worker, [(p, "stream", "vcan0", "dev", None) for p in paths]))
    for check, m in zip(CHECK_SCENES, ms):
        assert m["check_ticks"].get(check, 0) > 0, (check, m["scenario"], m["check_ticks"])
    # a continuation veto: the committed change's check turned unsafe before its abort
    cut = ms[list(CHECK_SCENES).index("conflict")]
    assert any(e["reason"] == "unsafe_confirming" and e["check"] == "conflict" for e in cut["timeline"])
