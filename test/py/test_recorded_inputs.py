# SPDX-License-Identifier: Apache-2.0
"""Recorded planner inputs (lcp-ecu --record-inputs, docs/recorded-inputs.md).

Independent references: the C compiler's offsetof/sizeof for the Python layout; for the
recorded values, the co-simulation's own per-tick log of the same episode (the host
speed SUMO moved the host at, its lane and the request the world file scripts), the
world file's planner override in the recorded config, and the tick period.
"""

from __future__ import annotations

import csv
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from lcptools import recorded_inputs
from lcptools.paths import ROOT, ecu_binary

INCLUDE = ROOT / "lib" / "include"
FIRMWARE = ROOT / "firmware_sim"
HIGHWAY = ROOT / "tools" / "sumo" / "highway.yaml"
#: LCP_SIGNALS' Speed resolution (dbc/lcp.dbc): the bus carries the host speed in 0.01 m/s.
SPEED_STEP_MPS = 0.01
#: The CLI of this checkout (not whichever lcptools the venv has installed).
ENV = dict(os.environ, PYTHONPATH=str(ROOT / "tools"))


def _probe(tmp: Path, real_float: int) -> dict[str, tuple[int, int]]:
    """offsetof/sizeof of every FIELDS entry, and the header's sizes, from gcc."""
    lines = ["#include <stdio.h>", "#include <stddef.h>", '#include "input_record.h"', "int main(void) {"]
    for s, fields in recorded_inputs.FIELDS.items():
        lines.append(f'    printf("{s} 0 %zu\\n", sizeof({s}));')
        for f in fields:
            lines.append(f'    printf("{s}.{f[0]} %zu %zu\\n", offsetof({s}, {f[0]}), sizeof((({s} *)0)->{f[0]}));')
    lines += ['    printf("lcp_config_t 0 %zu\\n", sizeof(lcp_config_t));',
              '    printf("lcp_inrec_header_t 0 %zu\\n", sizeof(lcp_inrec_header_t));', "    return 0;", "}"]
    src = tmp / "probe.c"
    src.write_text("\n".join(lines) + "\n")
    exe = tmp / f"probe{real_float}"
    subprocess.run(["gcc", "-std=c11", "-Wall", "-Werror", f"-DLCP_REAL_FLOAT={real_float}", f"-I{INCLUDE}",
                    f"-I{FIRMWARE}", str(src), "-o", str(exe)], check=True, capture_output=True, text=True)
    out = {}
    for ln in subprocess.run([str(exe)], check=True, capture_output=True, text=True).stdout.splitlines():
        k, a, b = ln.split()
        out[k] = (int(a), int(b))
    return out


@pytest.mark.parametrize("real_float", [0, 1], ids=["double", "float"])
def test_python_layout_is_the_c_layout(tmp_path: Path, real_float: int) -> None:
    c = _probe(tmp_path, real_float)
    real_bytes = 4 if real_float else 8
    for s, fields in recorded_inputs.FIELDS.items():
        dt = recorded_inputs.struct_dtype(s, real_bytes, 32)
        assert dt.itemsize == c[s][1], s
        for f in fields:
            off = dt.fields[f[0]][1]
            assert (off, dt.fields[f[0]][0].itemsize) == c[f"{s}.{f[0]}"], (s, f[0])
    assert c["lcp_inrec_header_t"][1] == recorded_inputs.HEADER.itemsize == 32
    assert recorded_inputs.record_dtype(real_bytes, 32).itemsize == 8 + c["lcp_inputs_t"][1]


@pytest.fixture(scope="module")
def episode(tmp_path_factory) -> tuple[recorded_inputs.Recording, list[dict[str, str]]]:
    """An 8 s episode of the highway world driven by lcp, recorded through `lcp sumo`."""
    out = tmp_path_factory.mktemp("sumo")
    rec = out / "rec" / "highway.lcpin"  # the folder does not exist yet: lcp sumo makes it
    r = subprocess.run([sys.executable, "-m", "lcptools", "sumo", str(HIGHWAY), "--driver", "lcp", "--set",
                        "duration_s=8", "--out", str(out), "--no-plots", "--record-inputs", str(rec)],
                       capture_output=True, text=True, timeout=600, env=ENV)
    assert r.returncode == 0, r.stderr[-2000:]
    rows = list(csv.DictReader((out / "highway_s1_lcp.csv").open()))
    return recorded_inputs.read(rec), rows


def test_recording_has_every_tick_at_the_tick_period(episode) -> None:
    rec, rows = episode
    assert rec.header == {"version": 1, "header_bytes": 32, "real_bytes": 8, "max_objects": 32,
                          "config_bytes": rec.header["config_bytes"], "inputs_bytes": (15 + 320) * 8}
    assert rec.ticks == len(rows) == 400
    assert rec.config_tick_s == pytest.approx(0.02, abs=1e-12)
    t = rec.records["now_us"].astype(np.int64)
    assert np.all(np.diff(t) == 20000)
    # the world file's planner override is in the recorded config (v_set_mps: field 9 of lcp_config_t)
    v_set = float(np.frombuffer(rec.config[9 * 8:10 * 8], "<f8")[0])
    assert v_set == pytest.approx(yaml.safe_load(HIGHWAY.read_text())["planner"]["v_set_mps"], abs=1e-12)


def test_recorded_host_is_the_simulated_host(episode) -> None:
    rec, rows = episode
    inp = rec.records["inputs"]
    v_sim = np.array([float(r["host_v"]) for r in rows])
    v_rec = inp["host"]["speed_mps"]
    # the speed on the bus is the simulated one rounded to the DBC's step
    assert np.max(np.abs(v_rec - v_sim)) <= SPEED_STEP_MPS / 2 + 1e-9
    assert np.ptp(v_sim) > 0.5  # the host's speed changed: a real comparison, not a constant
    assert list(inp["host"]["lane_index"]) == [int(r["lane"]) for r in rows]
    assert set(inp["host"]["lane_count"]) == {3}
    assert list(inp["request"]["direction"]) == [int(r["request"]) for r in rows]
    assert {0, 1} <= set(inp["request"]["direction"])  # no request, then left at 5 s
    assert set(inp["valid"]) == {0x0F}
    n = inp["object_count"]
    assert n.min() >= 1 and n.max() <= 32
    # objects beyond the count are zero, those within have their box
    k = int(n[0])
    assert np.all(inp["objects"][0][k:]["length_m"] == 0.0)
    assert np.all(inp["objects"][0][:k]["length_m"] > 0.0)


def test_a_bad_recording_is_refused_in_one_line(tmp_path: Path, episode) -> None:
    rec, _ = episode
    bad = tmp_path / "bad.lcpin"
    bad.write_bytes(b"not a recording at all" * 4)
    with pytest.raises(recorded_inputs.RecordingError, match="no LCPINREC magic"):
        recorded_inputs.read(bad)
    good = recorded_inputs.HEADER.itemsize + rec.header["config_bytes"] + rec.ticks * (8 + rec.header["inputs_bytes"])
    cut = tmp_path / "cut.lcpin"
    src = np.zeros(1, recorded_inputs.HEADER)
    src[0] = (b"LCPINREC", 1, 32, 8, 32, rec.header["config_bytes"], rec.header["inputs_bytes"])
    cut.write_bytes(src.tobytes() + rec.config + rec.records.tobytes()[:-5])
    assert cut.stat().st_size == good - 5
    with pytest.raises(recorded_inputs.RecordingError, match="cut inside a record"):
        recorded_inputs.read(cut)


def test_lcp_ecu_reports_an_unwritable_recording() -> None:
    r = subprocess.run([str(ecu_binary()), "--stream", "/dev/null", "--out", "/dev/null", "--record-inputs",
                        "/nonexistent/dir/rec.lcpin"], capture_output=True, text=True, timeout=30)
    assert r.returncode == 3
    assert r.stderr.strip().splitlines() == ["lcp-ecu: cannot write --record-inputs /nonexistent/dir/rec.lcpin: "
                                             "No such file or directory"]


def test_sweep_records_every_lcp_episode(tmp_path: Path) -> None:
    camp = tmp_path / "tiny.yaml"
    camp.write_text(yaml.safe_dump({"name": "tiny", "worlds": [str(HIGHWAY)], "seeds": [3], "drivers": ["lcp", "sumo"],
                                    "grid": {"duration_s": [3]}, "criteria": {"collisions": 0}}))
    rec = tmp_path / "rec"
    r = subprocess.run([sys.executable, "-m", "lcptools", "sweep", str(camp), "-j", "2", "--out", str(tmp_path / "out"),
                        "--no-plots", "--keep", "none", "--record-inputs", str(rec)],
                       capture_output=True, text=True, timeout=600, env=ENV)
    assert r.returncode == 0, r.stderr[-2000:]
    files = sorted(rec.glob("*.lcpin"))
    assert len(files) == 1 and "_lcp_" in files[0].name  # the lcp episode only, not SUMO's driver
    assert recorded_inputs.read(files[0]).ticks == 150
