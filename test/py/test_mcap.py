# SPDX-License-Identifier: Apache-2.0
"""`lcp run` writes the run itself: an MCAP for Foxglove, the candump log, the per-tick CSV.

The MCAP is read back with the `mcap` reader and checked against the two other files,
which come from other code paths (the candump log from python-can's writer over the
recorded frames, the CSV from the closed loop's own rows): schemas, topics, message
counts, the status sequence, and the host's box in the scene (decoded with protobuf from
the descriptor the file carries, as Foxglove does)."""

from __future__ import annotations

import csv
import json
import os
import subprocess
import sys
from collections import Counter
from pathlib import Path
from typing import Any

import can
import pytest
from google.protobuf import descriptor_pb2, descriptor_pool, message_factory
from mcap.reader import make_reader

from lcptools.dbc import database, tick_s
from lcptools.paths import ROOT, ecu_binary

SCENARIO = ROOT / "tools" / "scenarios" / "fig12a_wait.yaml"


def lcp(*args: str, timeout: float = 600) -> subprocess.CompletedProcess[str]:
    env = dict(os.environ, PYTHONPATH=str(ROOT / "tools"))
    return subprocess.run([sys.executable, "-m", "lcptools", *args], capture_output=True, text=True, timeout=timeout,
                          env=env, cwd=ROOT)


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    assert ecu_binary().exists(), "build lcp-ecu first (cmake --build --preset dev)"
    out = tmp_path_factory.mktemp("run")
    r = lcp("run", str(SCENARIO), "--out", str(out), "--no-plots")
    assert r.returncode == 0, r.stderr
    return out


def read_mcap(path: Path) -> tuple[Any, list[tuple[Any, Any, Any]]]:
    with path.open("rb") as f:
        rd = make_reader(f)
        summary = rd.get_summary()
        msgs = list(rd.iter_messages())
    return summary, msgs


def proto_class(schema: Any) -> Any:
    fds = descriptor_pb2.FileDescriptorSet.FromString(schema.data)
    pool = descriptor_pool.DescriptorPool()
    for fd in fds.file:
        pool.Add(fd)
    return message_factory.MessageFactory(pool).GetPrototype(pool.FindMessageTypeByName(schema.name))


def test_artifacts_are_listed(run_dir: Path) -> None:
    m = json.loads((run_dir / "fig12a_wait.json").read_text())
    assert set(m["artifacts"]) == {"mcap", "candump", "csv"}
    for p in m["artifacts"].values():
        assert Path(p).is_file() and Path(p).parent == run_dir


def test_mcap_against_the_run(run_dir: Path) -> None:
    summary, msgs = read_mcap(run_dir / "fig12a_wait.mcap")
    with (run_dir / "fig12a_wait.csv").open() as f:
        rows = list(csv.DictReader(f))
    frames = list(can.CanutilsLogReader(str(run_dir / "fig12a_wait.candump.log")))
    n_ticks = len(rows)
    assert n_ticks == round(30.0 / tick_s()) and n_ticks >= 100

    topics = {c.topic: c for c in summary.channels.values()}
    counts = {c.topic: summary.statistics.channel_message_counts[c.id] for c in summary.channels.values()}
    schema = {t: summary.schemas[c.schema_id] for t, c in topics.items()}

    # The scene: foxglove's protobuf schema, one update per tick.
    assert schema["/scene"].name == "foxglove.SceneUpdate" and schema["/scene"].encoding == "protobuf"
    assert counts["/scene"] == n_ticks
    assert schema["/tf"].name == "foxglove.FrameTransform" and counts["/tf"] == n_ticks

    # One topic per DBC message seen, its schema the message's signals, its count the log's.
    by_id = Counter(m.arbitration_id for m in frames)
    db = database()
    seen = {db.get_message_by_frame_id(i).name: n for i, n in by_id.items()}
    assert {"SIM_SYNC", "HOST_MOTION", "LC_REQUEST", "OBJ_A_00", "LCP_COMMAND", "LCP_STATUS", "LCP_PREVIEW"} <= set(seen)
    assert {t for t in topics if t.startswith("/can/") and t != "/can/raw"} == {f"/can/{n}" for n in seen}
    for name, n in seen.items():
        assert counts[f"/can/{name}"] == n, name
        js = json.loads(schema[f"/can/{name}"].data)
        assert schema[f"/can/{name}"].encoding == "jsonschema"
        assert set(js["properties"]) == {"t"} | {s.name for s in db.get_message_by_name(name).signals}
    assert counts["/can/raw"] == len(frames)
    assert seen["SIM_SYNC"] == n_ticks

    # /lcp/status: every non-E2E signal of LCP_STATUS and LCP_STATUS2 (a new one included).
    st_schema = json.loads(schema["/lcp/status"].data)["properties"]
    for mname in ("LCP_STATUS", "LCP_STATUS2"):
        for s in db.get_message_by_name(mname).signals:
            if s.name not in ("Crc", "Counter"):
                assert any(k.replace("_", "") == s.name.lower() for k in st_schema), s.name
    status = [json.loads(m.data) for _, c, m in msgs if c.topic == "/lcp/status"]
    assert len(status) == n_ticks
    assert [s["segment"] for s in status] == [int(r["segment"]) for r in rows]
    assert [s["behaviour"] for s in status] == [int(r["behaviour"]) for r in rows]
    assert {s["segment_name"] for s in status} >= {"IDLE", "MOTION"}

    # Log time = simulation time: tick k at k * dt.
    times = sorted({m.log_time for _, c, m in msgs if c.topic == "/scene"})
    assert times[0] == 0 and times[-1] == round(float(rows[-1]["t"]) * 1e9)

    # The host's box in the scene is where the run says the host was.
    cls = proto_class(schema["/scene"])
    scenes = [cls.FromString(m.data) for _, c, m in msgs if c.topic == "/scene"]
    for k in (0, n_ticks // 2, n_ticks - 1):
        ents = {e.id: e for e in scenes[k].entities}
        host = ents["host"].cubes[0]
        assert host.pose.position.x == pytest.approx(float(rows[k]["host_s"]), abs=1e-9)
        assert host.pose.position.y == pytest.approx(float(rows[k]["host_d"]), abs=1e-9)
        nbs = json.loads(rows[k]["neighbours"])
        assert {e for e in ents if e.startswith("veh/")} == {f"veh/{n[0]}" for n in nbs}
        assert "lanes" in ents and len(ents["lanes"].lines) == 4  # 3 lanes: 4 lines
        grid = ents["grid"].cubes
        assert len(grid) == 8
        occupied = sum(1 for c in grid if c.color.r > 0.5)
        assert occupied == bin(int(rows[k]["grid8"])).count("1")
    # The planned path appears once the ECU sends a preview.
    assert any("path" in {e.id for e in s.entities} for s in scenes)


def test_replay_writes_an_mcap_from_the_bus(tmp_path: Path) -> None:
    trace = ROOT / "test" / "golden" / "fig12b_input.log"
    r = lcp("replay", str(trace), "--stream", "--out", str(tmp_path / "out.log"), "--mcap", str(tmp_path / "r.mcap"))
    assert r.returncode == 0, r.stderr
    ins = list(can.LogReader(str(trace)))
    outs = list(can.LogReader(str(tmp_path / "out.log")))
    summary, msgs = read_mcap(tmp_path / "r.mcap")
    counts = {c.topic: summary.statistics.channel_message_counts[c.id] for c in summary.channels.values()}
    syncs = sum(1 for m in ins if m.arbitration_id == database().get_message_by_name("SIM_SYNC").frame_id)
    assert counts["/scene"] == syncs > 100
    assert counts["/can/raw"] == len(ins) + len(outs)
    assert counts["/lcp/status"] == sum(1 for m in outs if m.arbitration_id == 0x182)
    # The object list puts the neighbours into the bus scene.
    cls = proto_class(next(summary.schemas[c.schema_id] for c in summary.channels.values() if c.topic == "/scene"))
    last = cls.FromString([m for _, c, m in msgs if c.topic == "/scene"][-1].data)
    assert any(e.id.startswith("veh/") for e in last.entities)
