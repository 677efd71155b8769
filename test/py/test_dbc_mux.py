# SPDX-License-Identifier: Apache-2.0
"""LCP_PREVIEW (by Point) and LCP_PATTERN (by Group) are declared as multiplexed messages, so
generic DBC tools (cantools, SavvyCAN) tell their frames apart; every signal is in every
frame (extended multiplexing), and the tools' own codec gives the same values as cantools'
multiplexer-aware decoding of the golden trace."""

from __future__ import annotations

import can
import cantools

from lcptools import dbc
from lcptools.paths import DBC, ROOT

GOLDEN = ROOT / "test" / "golden" / "fig12b_output.log"
MUX = {"LCP_PREVIEW": ("Point", 8), "LCP_PATTERN": ("Group", 4)}


def test_declared_as_multiplexed() -> None:
    db = cantools.database.load_file(str(DBC), strict=True)
    for name, (mux, n) in MUX.items():
        msg = db.get_message_by_name(name)
        assert msg.is_multiplexed()
        assert msg.get_signal_by_name(mux).is_multiplexer
        (tree,) = [t for t in msg.signal_tree if isinstance(t, dict)]
        assert sorted(tree[mux]) == list(range(n))
        others = sorted(s.name for s in msg.signals if s.name != mux)
        assert all(sorted(tree[mux][k]) == others for k in range(n))
        assert dbc.flat(msg)
    assert not any(m.is_multiplexed() for m in db.messages if m.name not in MUX)


def test_cantools_decodes_the_golden_frames_by_multiplexer() -> None:
    db = cantools.database.load_file(str(DBC), strict=True)
    seen: dict[str, set[int]] = {n: set() for n in MUX}
    count = 0
    for m in can.LogReader(str(GOLDEN)):
        try:
            msg = db.get_message_by_frame_id(m.arbitration_id)
        except KeyError:
            continue
        if msg.name not in MUX:
            continue
        mux = MUX[msg.name][0]
        ref = msg.decode(bytes(m.data), decode_choices=False)  # cantools' multiplexer decoding
        ours = dbc.decode_signals(msg, bytes(m.data))          # the tools' shift-and-mask path
        assert ref == ours, (msg.name, ref, ours)
        seen[msg.name].add(int(ref[mux]))
        # And back: cantools encodes the multiplexed frame to the same bytes.
        assert msg.encode(ref, strict=False) == bytes(m.data)[: msg.length]
        count += 1
    assert count > 100
    assert seen == {n: set(range(k)) for n, (_, k) in MUX.items()}


def test_cantools_monitor_and_plot_read_the_dbc() -> None:
    """`cantools monitor` / `cantools plot` (docs/bus.md) take the DBC as it is: the same
    loader with their options (frame ids only, no strict) accepts it."""
    db = cantools.database.load_file(str(DBC), strict=False, prune_choices=False)
    assert db.get_message_by_name("LCP_PREVIEW").signal_tree[0] == {"Point": {k: ["T", "S", "D", "V"]
                                                                              for k in range(8)}}
