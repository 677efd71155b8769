# SPDX-License-Identifier: Apache-2.0
"""The documented defaults are the defaults: the table of lib/include/lcp/lcp_config.h
against what lcp-ecu --print-config says is in effect, and a printed config reads back
to the same config."""

from __future__ import annotations

import re
import subprocess

from lcptools.paths import ROOT, ecu_binary


def _doc_defaults() -> dict[str, float]:
    out: dict[str, float] = {}
    for ln in (ROOT / "lib" / "include" / "lcp" / "lcp_config.h").read_text().splitlines():
        m = re.match(r"\s*\*\s*\|\s*([a-z_0-9, ]+?)\s*\|\s*([-0-9., ]+?)\s*\|", ln)
        if not m:
            continue
        names = [n.strip() for n in m.group(1).split(",") if n.strip()]
        vals = [v.strip() for v in m.group(2).split(",") if v.strip()]
        if len(names) == len(vals):
            out.update({n: float(v) for n, v in zip(names, vals)})
    return out


def _printed(*args: str) -> dict[str, float]:
    r = subprocess.run([str(ecu_binary()), "--print-config", *args], capture_output=True, text=True, timeout=30)
    assert r.returncode == 0, r.stderr
    out: dict[str, float] = {}
    for ln in r.stdout.splitlines():
        k, v = ln.split("=")
        if k.startswith("weights."):
            continue  # W's rows: test_printed_weights_read_back
        out[k.strip()] = float(v)
    return out


def test_printed_weights_read_back(tmp_path) -> None:
    """W (the full form lcp-ecu prints) reads back to the same W; a factored row is
    row x the default column kernel (1/2 ramp over the history, 1/6 per future column)."""
    f = tmp_path / "w.cfg"
    f.write_text("weights.tgt_back.speed = 1 -2 3 -4\n")
    r = subprocess.run([str(ecu_binary()), "--print-config", "--config", str(f)], capture_output=True, text=True,
                       timeout=30)
    assert r.returncode == 0, r.stderr
    w = {ln.split("=")[0].strip(): [float(x) for x in ln.split("=")[1].split()]
         for ln in r.stdout.splitlines() if ln.startswith("weights.")}
    assert len(w) == 4 * 28 and all(len(v) == 14 for v in w.values())
    ramp = [0.5 * (c + 1) / 66.0 for c in range(11)] + [1.0 / 6.0] * 3
    for beh, k in zip(("lc", "wait", "acc", "dec"), (1, -2, 3, -4)):
        assert w[f"weights.tgt_back.speed.{beh}"] == [k * c for c in ramp]
    g = tmp_path / "back.cfg"
    g.write_text(r.stdout)
    r2 = subprocess.run([str(ecu_binary()), "--print-config", "--config", str(g)], capture_output=True, text=True,
                        timeout=30)
    assert r2.returncode == 0, r2.stderr
    assert r2.stdout == r.stdout


def test_documented_defaults_are_in_effect() -> None:
    doc = _doc_defaults()
    got = _printed()
    assert len(doc) >= 40, sorted(doc)  # the table was found and read
    for name, value in doc.items():
        assert name in got, name
        assert got[name] == value, (name, value, got[name])


def test_printed_config_reads_back(tmp_path) -> None:
    f = tmp_path / "c.cfg"
    f.write_text("v_set_mps = 27.5\nw_time = 2\nstart_confirm_s = 0.08\n")
    first = _printed("--config", str(f))
    assert first["v_set_mps"] == 27.5 and first["start_confirm_s"] == 0.08
    g = tmp_path / "all.cfg"
    g.write_text("".join(f"{k} = {v!r}\n" for k, v in first.items() if k not in ("full_enumeration", "pattern_future"))
                 + f"full_enumeration = {int(first['full_enumeration'])}\n"
                 + f"pattern_future = {int(first['pattern_future'])}\n")
    assert _printed("--config", str(g)) == first
