# SPDX-License-Identifier: Apache-2.0
"""Lockstep over a lossy transport recovers by itself: a SIM_SYNC lost on the way to
lcp-ecu is delivered by the tool's resend, an answer lost on the way back is asked for
again (lcp-ecu answers a repeated SIM_SYNC with the same frames, no new tick). Both runs
give the rows of a clean run."""

from __future__ import annotations

from dataclasses import replace
from typing import Any

import can

from lcptools import loop, scenario
from lcptools.dbc import decode
from lcptools.paths import ROOT
from lcptools.streambus import StreamBus


class LossyBus(can.BusABC):
    """StreamBus that loses the SIM_SYNC of one tick (send side) or the LCP_STATUS2 of one
    tick's first answer (receive side)."""

    def __init__(self, lose_sync_of: int | None = None, lose_answer_of: int | None = None, **kw: Any) -> None:
        self.inner = StreamBus()
        self.lose_sync_of = lose_sync_of
        self.lose_answer_of = lose_answer_of
        self.lost = 0
        super().__init__(channel="lossy", **kw)

    def send(self, msg: can.Message, timeout: float | None = None) -> None:
        if (msg.arbitration_id == 0x100 and self.lose_sync_of is not None
                and int(decode(0x100, bytes(msg.data))[1]["Tick"]) == self.lose_sync_of):
            self.lose_sync_of = None  # only the first time
            self.lost += 1
            return
        self.inner.send(msg, timeout)

    def _recv_internal(self, timeout: float | None) -> tuple[can.Message | None, bool]:
        m = self.inner.recv(timeout)
        if m is not None and m.arbitration_id == 0x182 and self.lose_answer_of is not None:
            if int(decode(0x182, bytes(m.data))[1]["Tick"]) == self.lose_answer_of:
                self.lose_answer_of = None
                self.lost += 1
                return None, False
        return m, False

    def shutdown(self) -> None:
        self.inner.shutdown()
        super().shutdown()


def _run(bus: can.BusABC) -> loop.Run:
    sc = replace(scenario.load(ROOT / "tools" / "scenarios" / "fig12b_accelerate.yaml"), duration_s=2.0, planner={})
    try:
        return loop.run(sc, bus, transport="stream", timeout_s=30.0)
    finally:
        bus.shutdown()


def test_lost_sync_and_lost_answer_recover() -> None:
    clean = _run(StreamBus())
    lost_sync = LossyBus(lose_sync_of=17)
    a = _run(lost_sync)
    lost_answer = LossyBus(lose_answer_of=23)
    b = _run(lost_answer)
    assert lost_sync.lost == 1 and lost_answer.lost == 1
    assert a.stats.get("resends") == 1 and b.stats.get("resends") == 1
    # The resent inputs are duplicates to lcp-ecu (repeated E2E counters): the COUNTER
    # fault bit shows once (in the recovered tick when its sync was lost; in the next one
    # when the answer was lost, as the repeat is answered with the stored frames), and
    # nothing else differs from a clean run.
    for run, k in ((a, 17), (b, 24)):
        for ra, rc in zip(run.rows, clean.rows):
            fa, fc = ra.pop("faults"), rc.get("faults")
            assert ra == {key: v for key, v in rc.items() if key != "faults"}, ra["tick"]
            if ra["tick"] == k:
                assert fa == 0x40, fa
            elif ra["tick"] > k or ra["tick"] < k - 1:
                assert fa == fc, ra["tick"]
        assert len(run.rows) == len(clean.rows)
