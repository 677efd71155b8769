# SPDX-License-Identifier: Apache-2.0
"""SecOC on a real vcan0 (docs/secoc.md): an authenticated scenario run passes as a plain
one; a forging node on the bus (its own socket) gets no lane change and its frames are
counted as authentication failures; an earlier trip's frames are rejected."""

from __future__ import annotations

import dataclasses
import time
from pathlib import Path

import can
import pytest

from lcptools import evaluate, loop, runcmd, scenario
from lcptools.dbc import decode
from lcptools.frames import FrameSource, Host, Request
from lcptools.paths import ROOT
from lcptools.secoc import Signer, load_key, write_key
from lcptools.secoc_attack import ForgingNode

FIG12A = ROOT / "tools" / "scenarios" / "fig12a_wait.yaml"


@pytest.fixture(autouse=True)
def _trip_state(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("LCP_SECOC_STATE_DIR", str(tmp_path / "trips"))


@pytest.fixture
def key_file(tmp_path: Path) -> Path:
    return write_key(tmp_path / "secoc.key")


def _summary(err: str) -> dict[str, int]:
    line = next(ln for ln in err.splitlines() if "lcp-ecu: secoc:" in ln)
    return {k: int(v) for k, v in (item.rsplit(" ", 1) for item in line.split("secoc: ", 1)[1].split(", "))}


def _run(sc: scenario.Scenario, iface: str, tmp: Path, key: Path | None) -> tuple[loop.Run, str]:
    cfg = runcmd.config_file(sc, tmp, key)
    signer = Signer.from_file(key) if key is not None else None
    with runcmd.ecu_on_iface(iface, cfg, "dev") as ecu:
        with can.Bus(interface="socketcan", channel=iface, receive_own_messages=False) as bus:
            r = loop.run(sc, bus, transport=f"socketcan:{iface}", timeout_s=30.0, signer=signer)
    assert ecu.returncode == 0
    return r, ecu.stderr.text()


def test_authenticated_scenario_passes(vcan0: str, tmp_path: Path, key_file: Path) -> None:
    m = evaluate.evaluate(runcmd.run_one(FIG12A, "socketcan", vcan0, "dev", secoc_key=str(key_file)))
    print(f"\n{m['scenario']}: {m['first_behaviour']}, start {m['lane_change_start_s']}, bus {m.get('bus')}")
    assert m["passed"], [c for c in m["criteria"] if not c["ok"]]
    # As without authentication (test/py/test_secoc.py compares every tick on the stream transport).
    assert m["first_behaviour"] == "wait" and m["bus"].get("secoc Syncs", 0) >= 25
    assert not any(k.startswith(("secoc Cycles", "secoc Frames", "secoc Auth")) for k in m["bus"])


@pytest.mark.parametrize("mac", ["none", "wrong"])
def test_forging_node_starts_no_change(vcan0: str, tmp_path: Path, key_file: Path, mac: str) -> None:
    """No request in the scenario; a forging node asks for a change left on every
    LC_REQUEST it sees. Plain E2E: it gets its change. Authenticated: none, and its frames
    are counted."""
    sc = dataclasses.replace(scenario.load(FIG12A), request=scenario.RequestSpec(direction="none"), duration_s=4.0)
    with ForgingNode(vcan0, mac=mac) as node:
        plain, _ = _run(sc, vcan0, tmp_path, None)
    assert node.sent >= 20
    assert any(int(row["active"]) for row in plain.rows), "the forged request must work without SecOC"
    with ForgingNode(vcan0, mac=mac) as node:
        auth, err = _run(sc, vcan0, tmp_path, key_file)
    s = _summary(err)
    print(f"\nforged LC_REQUEST sent {node.sent}; lcp-ecu: {s}")
    assert node.sent >= 20
    assert not any(int(row["active"]) for row in auth.rows)
    assert all(row["segment"] == 0 for row in auth.rows)
    assert s["frames dropped"] >= node.sent - 1 and s["cycles rejected"] >= node.sent - 1
    if mac == "wrong":  # every forged authenticator rejected (wrong MAC, stale, or its cycle already dropped)
        assert s["bad mac"] + s["stale"] + s["unexpected"] >= node.sent - 1


def _lockstep(bus: can.BusABC, frames: list[tuple[int, bytes]], tick: int) -> dict:
    for fid, data in frames:
        bus.send(can.Message(arbitration_id=fid, data=data, is_extended_id=False))
    deadline = time.monotonic() + 30.0
    status = None
    while time.monotonic() < deadline:
        m = bus.recv(timeout=1.0)
        if m is None:
            continue
        if m.arbitration_id == 0x181:
            status = decode(m.arbitration_id, bytes(m.data))[1]
        if m.arbitration_id == 0x182 and decode(m.arbitration_id, bytes(m.data))[1]["Tick"] == tick:
            assert status is not None
            return status
    raise AssertionError(f"no answer for tick {tick}")


def test_earlier_trip_is_rejected(vcan0: str, tmp_path: Path, key_file: Path) -> None:
    """Trip 2 in lockstep over vcan0, then trip 1's frames replayed: not one taken."""
    key = load_key(key_file)
    cfg = tmp_path / "ecu.cfg"
    cfg.write_text(f"secoc.key_file = {key_file}\nsecoc.state_file = {tmp_path / 'ecu.trip'}\n")
    srcs = {t: FrameSource(signer=Signer(key=key, trip=t)) for t in (1, 2)}
    trip1 = [srcs[1].tick_frames(k, Host(speed=30.0), Request(), []) for k in range(40)]
    with runcmd.ecu_on_iface(vcan0, cfg, "dev") as ecu:
        with can.Bus(interface="socketcan", channel=vcan0, receive_own_messages=False) as bus:
            faults = [int(_lockstep(bus, srcs[2].tick_frames(k, Host(speed=20.0), Request(), []), k)["Faults"])
                      for k in range(40)]
            # The replayed input frames (with their right MACs and trip 1's syncs) under the
            # running clock: SIM_SYNC, not authenticated, goes on from tick 40.
            replay = [int(_lockstep(bus, frames[:-1] + [srcs[2].sync_frame(40 + k)], 40 + k)["Faults"])
                      for k, frames in enumerate(trip1)]
    err = ecu.stderr.text()
    s = _summary(err)
    print(f"\nlcp-ecu: {s}")
    assert all(f & 0x01 == 0 for f in faults[1:])
    assert all(f & 0x01 for f in replay)
    assert s["syncs rejected"] == 1 and s["cycles ok"] == 40 + 8 + 8
    assert (tmp_path / "ecu.trip").read_text().strip() == "2"
