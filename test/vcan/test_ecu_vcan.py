"""lcp-ecu on a real vcan0: lockstep ticks, validity faults, E2E rejection, realtime clock."""

from __future__ import annotations

import signal
import subprocess
import time
from pathlib import Path

import can
import pytest

from lcptools.dbc import check, data_id, database, decode
from lcptools.frames import FrameSource, Host, Obj, Request
from lcptools.paths import ecu_binary

FAULT_OBJECTS = 0x04
FAULT_CRC = 0x20
FAULT_COUNTER = 0x40
OUTPUTS = {0x180: "LCP_COMMAND", 0x181: "LCP_STATUS", 0x182: "LCP_STATUS2"}


@pytest.fixture()
def ecu(vcan0: str, tmp_path: Path):
    exe = ecu_binary()
    assert exe.exists(), f"{exe} not built"
    proc = subprocess.Popen([str(exe), "--iface", vcan0, "--clock", "bus", "--log", str(tmp_path / "ecu.log")],
                            stderr=subprocess.PIPE, text=True)
    time.sleep(0.3)
    assert proc.poll() is None, proc.stderr.read() if proc.stderr else "lcp-ecu exited"
    yield proc
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=20)
    print(err)
    assert proc.returncode == 0
    assert "ticks, frames in" in err


def _lockstep(bus: can.BusABC, src: FrameSource, tick: int, frames) -> dict[str, dict]:
    """Send one tick's frames, wait for the three per-tick outputs of that tick."""
    for fid, data in frames:
        bus.send(can.Message(arbitration_id=fid, data=data, is_extended_id=False))
    got: dict[str, dict] = {}
    deadline = time.monotonic() + 10.0
    while len(got) < 3 and time.monotonic() < deadline:
        m = bus.recv(timeout=1.0)
        if m is None or m.arbitration_id not in OUTPUTS:
            continue
        msg = database().get_message_by_frame_id(m.arbitration_id)
        assert check(data_id(msg), bytes(m.data)), f"bad CRC from the ECU on {msg.name}"
        name, sig = decode(m.arbitration_id, bytes(m.data))
        if name == "LCP_STATUS2" and sig["Tick"] != tick:
            continue
        got[name] = sig
    assert len(got) == 3, f"tick {tick}: outputs missing: {set(OUTPUTS.values()) - set(got)}"
    return got


def test_lockstep_and_faults(vcan0: str, ecu) -> None:
    src = FrameSource()
    host = Host(speed=25.0)
    objs = [Obj(id=1, rel_s=8.0, rel_d=0.0), Obj(id=2, rel_s=-20.0, rel_d=-3.5, rel_vs=2.0)]
    with can.Bus(interface="socketcan", channel=vcan0) as bus:
        # 1. Lockstep: outputs of tick k carry k.
        for k in range(20):
            out = _lockstep(bus, src, k, src.tick_frames(k, host, Request(), objs))
            assert out["LCP_STATUS2"]["Tick"] == k
            assert out["LCP_COMMAND"]["Tick"] == k % 1024
        assert out["LCP_STATUS"]["Faults"] == 0, out
        assert out["LCP_STATUS"]["Grid8"] & 0x02  # own-lane front cell occupied by object 1
        # 2. Corrupted CRC on HOST_MOTION: rejected, CRC fault bit in that tick.
        k = 20
        frames = src.tick_frames(k, host, Request(), objs)
        bad = src.enc.encode("HOST_MOTION", {"Speed": 10.0}, corrupt_crc=True)
        out = _lockstep(bus, src, k, [bad] + frames)
        assert out["LCP_STATUS"]["Faults"] & FAULT_CRC
        # 3. Skipped counter: rejected, COUNTER fault bit.
        k = 21
        skip = src.enc.encode("HOST_LANE", {"LaneWidth": 3.5, "LaneIndex": 1, "LaneCount": 3}, skip_counter=True)
        out = _lockstep(bus, src, k, [skip] + src.tick_frames(k, host, Request(), objs))
        assert out["LCP_STATUS"]["Faults"] & FAULT_COUNTER
        # 4. An unknown id is ignored: no fault next tick.
        k = 22
        unknown = (0x555, bytes(8))
        out = _lockstep(bus, src, k, [unknown] + src.tick_frames(k, host, Request(), objs))
        assert out["LCP_STATUS"]["Faults"] & (FAULT_CRC | FAULT_COUNTER) == 0
        # 5. Stale object list: stop sending objects; after 3 cycles (300 ms) the fault
        # is set, and a lane-change request made then does not start a change.
        for k in range(23, 40):
            out = _lockstep(bus, src, k, src.tick_frames(k, host, Request(), objs, send_objects=False))
        assert out["LCP_STATUS"]["Faults"] & FAULT_OBJECTS
        req = Request(direction=1)
        for k in range(40, 45):
            out = _lockstep(bus, src, k, src.tick_frames(k, host, req, objs, send_objects=False))
        assert out["LCP_STATUS"]["Segment"] == 0  # IDLE
        assert out["LCP_STATUS"]["Reason"] == 2   # INPUT_INVALID
        assert out["LCP_COMMAND"]["TargetAccel"] <= 0.0  # never speeding up blind
        # 6. Objects back: the request is acted on.
        for k in range(45, 60):
            out = _lockstep(bus, src, k, src.tick_frames(k, host, req, objs))
        assert out["LCP_STATUS"]["Faults"] & FAULT_OBJECTS == 0
        assert out["LCP_STATUS"]["Segment"] in (1, 2)  # BEHAVIOUR or MOTION


def test_realtime_clock_reports_timing(vcan0: str, tmp_path: Path) -> None:
    exe = ecu_binary()
    proc = subprocess.Popen([str(exe), "--iface", vcan0, "--clock", "realtime", "--period-ms", "20"],
                            stderr=subprocess.PIPE, text=True)
    try:
        commands = 0
        diag = None
        with can.Bus(interface="socketcan", channel=vcan0) as bus:
            t_end = time.monotonic() + 2.0
            while time.monotonic() < t_end:
                m = bus.recv(timeout=0.5)
                if m is None:
                    continue
                if m.arbitration_id == 0x180:
                    commands += 1
                elif m.arbitration_id == 0x190:
                    diag = decode(0x190, bytes(m.data))[1]
    finally:
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=20)
    print(f"\nrealtime: {commands} commands in 2 s (expect ~100), diag {diag}\n{err}")
    assert proc.returncode == 0
    assert 40 <= commands <= 110
    assert diag is not None and diag["WorstTickUs"] > 0
    assert "deadline misses" in err


def test_missing_interface_exit_code() -> None:
    r = subprocess.run([str(ecu_binary()), "--iface", "nosuch9"], capture_output=True, text=True, timeout=20)
    assert r.returncode == 2
    assert "nosuch9" in r.stderr
