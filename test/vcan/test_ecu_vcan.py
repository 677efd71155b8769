# SPDX-License-Identifier: Apache-2.0
"""lcp-ecu on a real vcan0: lockstep ticks, validity faults, E2E rejection, realtime clock."""

from __future__ import annotations

import subprocess
import time
from pathlib import Path

import can
import pytest

from lcptools.dbc import check, data_id, database, decode
from lcptools.frames import FrameSource, Host, Obj, Request
from lcptools.paths import ecu_binary
from lcptools.runcmd import ecu_on_iface

FAULT_OBJECTS = 0x04
FAULT_CRC = 0x20
FAULT_COUNTER = 0x40
OUTPUTS = {0x180: "LCP_COMMAND", 0x181: "LCP_STATUS", 0x182: "LCP_STATUS2"}


@pytest.fixture()
def ecu(vcan0: str, tmp_path: Path):
    exe = ecu_binary()
    assert exe.exists(), f"{exe} not built"
    with ecu_on_iface(vcan0, None, "dev", extra=["--log", str(tmp_path / "ecu.log")]) as e:
        yield e.proc
    err = e.stderr.text()
    print(err)
    assert e.returncode == 0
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
        bad = src.enc.encode("HOST_MOTION", {"Speed": 10.0, "Accel": 0.0, "YawRate": 0.0, "SteerAngle": 0.0},
                             corrupt_crc=True)
        out = _lockstep(bus, src, k, [bad] + frames)
        assert out["LCP_STATUS"]["Faults"] & FAULT_CRC
        # 3. Skipped counter: rejected, COUNTER fault bit.
        k = 21
        skip = src.enc.encode("HOST_LANE", {"LatOffset": 0.0, "HeadingErr": 0.0, "Curvature": 0.0, "LaneWidth": 3.5,
                                            "LaneIndex": 1, "LaneCount": 3}, skip_counter=True)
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
    commands = 0
    diag = None
    with ecu_on_iface(vcan0, None, "dev", clock="realtime", extra=["--period-ms", "20"]) as e:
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
    err = e.stderr.text()
    print(f"\nrealtime: {commands} commands in 2 s (expect ~100), diag {diag}\n{err}")
    assert e.returncode == 0
    # The clock runs and never ticks faster than its period (a loaded VM may tick slower:
    # missed periods are counted as deadline misses, not asserted here).
    assert 10 <= commands <= 110
    assert diag is not None and diag["WorstTickUs"] > 0
    assert "deadline misses" in err


def test_missing_interface_exit_code() -> None:
    r = subprocess.run([str(ecu_binary()), "--iface", "nosuch9"], capture_output=True, text=True, timeout=20)
    assert r.returncode == 2
    assert "nosuch9" in r.stderr


@pytest.mark.parametrize("call,code", [("signalfd", 3), ("timerfd_create", 3), ("timerfd_settime", 3),
                                       ("epoll_create1", 3), ("epoll_ctl", 3), ("setsockopt", 2), ("bind", 2)])
def test_a_failing_system_call_is_named(vcan0: str, call: str, code: int) -> None:
    """Every system call of the SocketCAN path is checked: made to fail (LD_PRELOAD shim),
    lcp-ecu exits with its code and a line that names the call."""
    import os

    from lcptools.paths import build_dir

    shim = build_dir("dev") / "test" / "liblcp_fail_shim.so"
    assert shim.exists(), f"{shim} not built"
    env = os.environ | {"LD_PRELOAD": str(shim), "LCP_FAIL_CALL": call}
    r = subprocess.run([str(ecu_binary()), "--iface", vcan0, "--clock", "realtime"], env=env, capture_output=True,
                       text=True, timeout=60)
    assert r.returncode == code, (call, r.returncode, r.stderr)
    assert call in r.stderr, r.stderr
