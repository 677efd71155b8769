# SPDX-License-Identifier: Apache-2.0
"""The DBC: loads strictly, is complete, and the bus-load budget holds."""

from __future__ import annotations

from lcptools.dbc import data_id, database

from lcptools.dbc import bus_load, frame_bits


def test_strict_load_and_completeness() -> None:
    db = database()
    names = {m.name for m in db.messages}
    for required in ["SIM_SYNC", "HOST_MOTION", "HOST_LANE", "LC_REQUEST", "OBJ_HEADER", "LCP_COMMAND",
                     "LCP_STATUS", "LCP_STATUS2", "LCP_DIAG", "LCP_PREVIEW"]:
        assert required in names
    assert sum(1 for n in names if n.startswith("OBJ_A_")) == 32
    assert sum(1 for n in names if n.startswith("OBJ_B_")) == 32
    for m in db.messages:
        assert m.length == 8 and not m.is_extended_frame
        assert m.cycle_time and m.cycle_time > 0, f"{m.name} has no GenMsgCycleTime"
        for s in m.signals:
            assert s.minimum is not None and s.maximum is not None, f"{m.name}.{s.name} has no range"
    units = {s.name: s.unit for s in db.get_message_by_name("HOST_MOTION").signals}
    assert units["Speed"] == "m/s" and units["YawRate"] == "rad/s"
    # Every safety-relevant frame is E2E protected.
    for n in ["SIM_SYNC", "HOST_MOTION", "HOST_LANE", "LC_REQUEST", "OBJ_HEADER", "OBJ_A_07", "OBJ_B_31",
              "LCP_COMMAND", "LCP_STATUS", "LCP_STATUS2"]:
        m = db.get_message_by_name(n)
        assert data_id(m) is not None, n
        assert [s.name for s in m.signals][:2] == ["Crc", "Counter"]
    # Choices (value tables) for the enums.
    st = db.get_message_by_name("LCP_STATUS")
    assert st.get_signal_by_name("Behaviour").choices[1] == "WAIT"
    assert st.get_signal_by_name("Reason").choices[12] == "ABORT_GAP_CLOSED"


def test_bus_load_budget() -> None:
    nominal = bus_load(False)
    worst = bus_load(True)
    print(f"\nbus load at 500 kbit/s, 32 objects: nominal {nominal:.1%}, worst-case stuffing {worst:.1%}")
    assert frame_bits(8, True) == 135 and frame_bits(8, False) == 111
    # Independent count: 6 frames every 20 ms + SECOC_AUTH_HOST, 1 + 1 + 64 + 2 + 8 + 1 + 4 = 81
    # frames every 100 ms + SECOC_AUTH_REQ, SECOC_AUTH_OBJ and LCP_SECOC_DIAG, and the
    # LCP_ALIVE heartbeat and SECOC_SYNC once a second (docs/secoc.md: 32.2 %).
    assert abs(worst - ((6 + 1) * 50 + (81 + 3) * 10 + 1 + 1) * 135 / 500_000) < 1e-12
    assert abs(worst - 0.32184) < 1e-12
    assert worst <= 0.40
