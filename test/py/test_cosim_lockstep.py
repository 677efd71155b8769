# SPDX-License-Identifier: Apache-2.0
"""The co-simulation's three lockstep paths to lcp-ecu give the same episode: lcp-ecu as
a process on pipes with candump -l lines (the reference: python-can's writer and reader,
cantools' decoding), the same process with binary records (`--format binary`), and its
core in-process (liblcp_ecu_inproc.so). Every tick's row, every collision and the
metrics are compared for equality, not closeness; and lcp-ecu answers the same frames
in binary as in candump on a recorded input stream."""

from __future__ import annotations

import struct
import subprocess
from pathlib import Path
from typing import Any

import can
import pytest

from lcptools import inproc
from lcptools.paths import ROOT, ecu_binary
from lcptools.streambus import BIN_HEADER, BIN_RECORD, StreamBus
from lcptools.sumo import bridge, metrics, worldfile
from lcptools.sumo.episode import NET_CACHE

HIGHWAY = ROOT / "tools" / "sumo" / "highway.yaml"
FAULTS = ROOT / "tools" / "sumo" / "highway_faults.yaml"
#: Short, dense, and through the lane change (request at 5 s, lateral motion ~5.5..10 s).
OVER = {"traffic.flow_vph_per_lane": 2000, "duration_s": 11}
TIMING = ("wall_s", "x_real_time", "sumo_share", "ecu_share")


def _factory(kind: str):
    def make(cfg: Path | None) -> Any:
        if kind == "inproc":
            return inproc.InprocBus(config=cfg)
        return StreamBus(ecu=ecu_binary(), config=cfg, binary=kind == "binary")
    return make


def _run(kind: str, seed: int, path: Path = HIGHWAY, key: str | None = None) -> tuple[bridge.Episode, dict[str, Any]]:
    world = worldfile.load(path, OVER)
    ep = bridge.run_episode(world, seed, driver="lcp", cache=NET_CACHE, bus_factory=_factory(kind), secoc_key=key)
    m = metrics.episode_metrics(ep)
    for k in TIMING:
        m.pop(k, None)
    return ep, m


def test_inproc_library_is_built() -> None:
    assert inproc.library().exists(), "liblcp_ecu_inproc.so is built beside lcp-ecu (firmware_sim/CMakeLists.txt)"


@pytest.mark.parametrize("seed, world, secoc", [(1, HIGHWAY, False), (2, HIGHWAY, False), (3, FAULTS, False),
                                               (4, HIGHWAY, True)])
def test_episode_identical_on_candump_binary_and_inproc(tmp_path: Path, seed: int, world: Path, secoc: bool) -> None:
    key = None
    if secoc:  # authenticated inputs: the key in lcp-ecu's config, SecOC frames on the bus
        kf = tmp_path / "secoc.key"
        kf.write_text("00112233445566778899aabbccddeeff\n")
        kf.chmod(0o600)
        key = str(kf)
    ref_ep, ref_m = _run("candump", seed, world, key)
    assert ref_m["lc_completed"] or ref_ep.rows[-1]["segment"] > 0, "the episode reaches the lane change"
    if world == FAULTS:
        assert any(k.startswith("faults") or "lost" in k or "ghost" in k for k in ref_ep.stats), ref_ep.stats
    for kind in ("binary", "inproc"):
        ep, m = _run(kind, seed, world, key)
        assert ep.stats == ref_ep.stats
        assert len(ep.rows) == len(ref_ep.rows)
        for a, b in zip(ref_ep.rows, ep.rows):
            assert a == b or _nan_equal(a, b), (kind, a["tick"])
        assert ep.collisions == ref_ep.collisions and ep.placement_err_m == ref_ep.placement_err_m
        assert m == ref_m or _nan_equal(m, ref_m), kind


def _nan_equal(a: Any, b: Any) -> bool:
    """Equality where nan equals nan (rows carry nan for signals not sent)."""
    if isinstance(a, float) and isinstance(b, float):
        return a == b or (a != a and b != b)
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(_nan_equal(a[k], b[k]) for k in a)
    if isinstance(a, (list, tuple)) and isinstance(b, (list, tuple)):
        return len(a) == len(b) and all(_nan_equal(x, y) for x, y in zip(a, b))
    return bool(a == b)


def _candump_lines(path: Path) -> list[can.Message]:
    return [m for m in can.CanutilsLogReader(str(path))]


def test_lcp_ecu_binary_format_answers_as_candump(tmp_path: Path) -> None:
    """A recorded input stream (the stream golden's) through lcp-ecu in both formats: the
    same output frames, id, payload and time, in the same order."""
    msgs = _candump_lines(ROOT / "test" / "golden" / "fig12b_input.log")
    assert len(msgs) > 100
    binp = tmp_path / "in.bin"
    binp.write_bytes(BIN_HEADER + b"".join(
        BIN_RECORD.pack(round(m.timestamp * 1e6), m.arbitration_id, m.dlc, int(m.is_extended_id), 0,
                        bytes(m.data).ljust(8, b"\0")) for m in msgs))
    txt_out, bin_out = tmp_path / "out.log", tmp_path / "out.bin"
    txt_in = tmp_path / "in.log"
    with txt_in.open("w") as f:
        w = can.CanutilsLogWriter(f, channel="vcan0")
        for m in msgs:
            w.on_message_received(m)
    exe = str(ecu_binary())
    r1 = subprocess.run([exe, "--stream", str(txt_in), "--out", str(txt_out)], capture_output=True, text=True)
    r2 = subprocess.run([exe, "--stream", str(binp), "--out", str(bin_out), "--format", "binary"], capture_output=True,
                        text=True)
    assert r1.returncode == 0 and r2.returncode == 0, (r1.stderr, r2.stderr)
    assert r1.stderr == r2.stderr  # the same summary line: ticks, frames in and out, faults
    want = [(round(m.timestamp * 1e6), m.arbitration_id, bytes(m.data)) for m in _candump_lines(txt_out)]
    raw = bin_out.read_bytes()
    assert raw[:len(BIN_HEADER)] == BIN_HEADER
    got = [(t, fid, data[:dlc]) for t, fid, dlc, _fl, _r, data in BIN_RECORD.iter_unpack(raw[len(BIN_HEADER):])]
    assert len(want) > 100 and got == want


def test_lcp_ecu_binary_rejects_a_bad_stream(tmp_path: Path) -> None:
    exe = str(ecu_binary())
    bad = tmp_path / "bad.bin"
    bad.write_bytes(b"(0.000000) vcan0 100#00\n")
    r = subprocess.run([exe, "--stream", str(bad), "--out", "-", "--format", "binary"], capture_output=True, text=True)
    assert r.returncode == 3 and "not a binary stream of version 1" in r.stderr.splitlines()[0]
    # A record with dlc 9 is skipped and counted; a partial record at the end is reported.
    rec = bytearray(BIN_RECORD.pack(0, 0x100, 8, 0, 0, bytes(8)))
    rec[12] = 9
    bad.write_bytes(BIN_HEADER + bytes(rec) + b"\x01\x02")
    r = subprocess.run([exe, "--stream", str(bad), "--out", "-", "--format", "binary"], capture_output=True)
    err = r.stderr.decode()
    assert r.returncode == 0, err
    assert "record 1: malformed" in err and "record 2: 2 of 24 bytes" in err and "rx errors 2" in err
    r = subprocess.run([exe, "--iface", "vcan0", "--format", "binary"], capture_output=True, text=True)
    assert r.returncode == 64 and "--format is for --stream only" in r.stderr
    assert struct.calcsize("<QIBBH8s") == 24
