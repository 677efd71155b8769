# SPDX-License-Identifier: Apache-2.0
"""Stream mode: a committed input trace replays to identical bytes, twice, and to the
committed golden output; the outputs decode and carry valid E2E."""

from __future__ import annotations

import subprocess

import can

from lcptools.dbc import check, data_id, database
from lcptools.paths import ecu_binary
from make_golden import GOLDEN, INPUT, run_ecu


def test_replay_twice_identical_and_golden() -> None:
    a = run_ecu(INPUT)
    b = run_ecu(INPUT)
    assert a == b
    assert a == GOLDEN.read_bytes(), "output differs from test/golden/fig12b_output.log (see make_golden.py)"


def test_outputs_decode_with_valid_e2e() -> None:
    db = database()
    seen = {}
    behaviours = set()
    for msg in can.LogReader(str(GOLDEN)):
        m = db.get_message_by_frame_id(msg.arbitration_id)
        did = data_id(m)
        if did is not None:
            assert check(did, bytes(msg.data)), m.name
        sig = m.decode(bytes(msg.data), decode_choices=False)
        seen[m.name] = seen.get(m.name, 0) + 1
        if m.name == "LCP_STATUS":
            behaviours.add(sig["Behaviour"])
    assert seen["LCP_COMMAND"] == 400 and seen["LCP_STATUS2"] == 400
    assert seen["LCP_PREVIEW"] == 8 * 80
    assert 2 in behaviours  # ACCELERATE: the Fig. 12(b) answer, also open loop


def test_input_same_as_generator() -> None:
    """The committed input is what make_golden.py makes (guards against hand edits)."""
    from make_golden import make_input

    assert INPUT.read_text() == make_input()


def test_stream_from_stdin_pipe() -> None:
    exe = ecu_binary()
    r = subprocess.run([str(exe), "--stream", "-", "--out", "-"], input=INPUT.read_bytes(), capture_output=True)
    assert r.returncode == 0
    assert r.stdout == GOLDEN.read_bytes()
