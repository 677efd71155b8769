# SPDX-License-Identifier: Apache-2.0
"""The float build on recorded SUMO inputs: the emulated Cortex-M4F and its host twin.

Dense episodes (2000 veh/h/lane) of the three families of `lcp bench --target m4` are
driven by the float lcp-ecu, which records its planner inputs. References: the episode's
own per-tick log (segment, behaviour and reason lcp-ecu put on the bus in closed loop) for
the replay, and the host twin's replay for the emulated M4F's, bit for bit on every
output field of every tick. Builds: dev, float and cortex-m4f (`lcp test` makes them).
"""

from __future__ import annotations

import csv
from pathlib import Path

import pytest

from lcptools import m4, m4_recorded, recorded_inputs
from lcptools.paths import BUILD

DURATION_S = 16.0
TICKS = int(DURATION_S / 0.02)


@pytest.fixture(scope="module")
def recordings(tmp_path_factory) -> tuple[dict[m4_recorded.Episode, Path], Path]:
    for exe in (m4.image("float"), m4.host_twin("float", "float")):
        if not exe.exists():
            pytest.fail(f"{exe} is not built: `tools/lcp test` builds it (cmake --build --preset float / cortex-m4f)")
    art = tmp_path_factory.mktemp("episodes")
    paths = m4_recorded.record(1, folder=tmp_path_factory.mktemp("rec"), duration_s=DURATION_S, artifacts=art)
    return paths, art


def test_every_family_recorded_at_the_dense_flow(recordings) -> None:
    paths, _ = recordings
    assert sorted(e.family for e in paths) == ["lane_drop", "left", "right"]
    for e, p in paths.items():
        rec = recorded_inputs.read(p)
        assert rec.header["real_bytes"] == 4 and rec.ticks == TICKS
        # dense traffic: many objects around the host on every tick
        assert rec.records["inputs"]["object_count"].mean() > 8, e


def test_replay_gives_the_closed_loop_decisions(recordings) -> None:
    """The host twin on the recorded inputs decides what lcp-ecu decided in the episode."""
    paths, art = recordings
    for e, p in paths.items():
        rows, _ = m4.replay(p, "float", emulated=False, count=False, host_preset="float")
        log = list(csv.DictReader((art / e.name / f"{Path(m4_recorded.FAMILIES[e.family][0]).stem}_s{e.seed}_lcp.csv").open()))
        assert len(rows) == len(log) == TICKS
        got = [(r["segment"], r["behaviour"], r["reason"]) for r in rows]
        want = [(int(r["segment"]), int(r["behaviour"]), int(r["reason"])) for r in log]
        assert got == want, e
        assert len(set(got)) > 1, e  # the episode goes through more than one state


def test_m4f_and_host_twin_are_bit_identical(recordings) -> None:
    """Every output field of every tick (hash and command bits) equal on the emulated M4F
    and on the host twin, and the bench's figures from the same replays."""
    paths, _ = recordings
    res = m4_recorded.measure(paths)
    assert res["ticks_differing"] == 0, res["first_differences"][:3]
    assert res["bit_identical"] and res["ticks"] == 3 * TICKS
    for r in res["rows"]:
        assert r["ticks"] == TICKS
        assert 10_000 < r["median_insns"] <= r["p99_insns"] <= r["p999_insns"] <= r["max_insns"]
        assert r["worst"][0]["insns"] == r["max_insns"] and r["worst"][0]["objects"] > 0
    # the hashes do see the outputs: another tick's outputs hash differently
    rows, _ = m4.replay(next(iter(paths.values())), "float", emulated=False, count=False, host_preset="float")
    assert len({r["hash"] for r in rows}) > TICKS // 2


def test_a_recording_of_the_other_real_type_is_refused(tmp_path: Path, recordings) -> None:
    paths, _ = recordings
    data = bytearray(next(iter(paths.values())).read_bytes())
    data[16] = 8  # real_bytes 8: a double recording
    bad = tmp_path / "double.lcpin"
    bad.write_bytes(bytes(data))
    with pytest.raises(m4.M4Error, match="8-byte reals and 32 objects, this build has 4-byte reals"):
        m4.replay(bad, "float", emulated=True, count=False)
