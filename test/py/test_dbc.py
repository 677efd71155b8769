"""The DBC: loads strictly, is complete, and the bus-load budget holds."""

from __future__ import annotations

from lcptools.dbc import data_id, database

BITRATE = 500_000


def worst_case_bits(n_bytes: int) -> int:
    """Classic CAN, 11-bit id, worst-case bit stuffing (Davis et al. 2007), with 3-bit IFS."""
    return 47 + 8 * n_bytes + (34 + 8 * n_bytes - 1) // 4


def nominal_bits(n_bytes: int) -> int:
    return 47 + 8 * n_bytes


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


def bus_load(bits_fn) -> float:
    db = database()
    bits_per_s = sum(bits_fn(m.length) * 1000.0 / m.cycle_time for m in db.messages)
    # LCP_PREVIEW carries 8 points and LCP_PATTERN 4 row groups per cycle.
    extra = {"LCP_PREVIEW": 7, "LCP_PATTERN": 3}
    for name, k in extra.items():
        m = db.get_message_by_name(name)
        bits_per_s += k * bits_fn(m.length) * 1000.0 / m.cycle_time
    return bits_per_s / BITRATE


def test_bus_load_budget() -> None:
    nominal = bus_load(nominal_bits)
    worst = bus_load(worst_case_bits)
    print(f"\nbus load at 500 kbit/s, 32 objects: nominal {nominal:.1%}, worst-case stuffing {worst:.1%}")
    assert worst_case_bits(8) == 135
    assert worst <= 0.40
