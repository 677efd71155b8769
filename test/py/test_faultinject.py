# SPDX-License-Identifier: Apache-2.0
"""Sensor faults of SUMO world files (lcptools.faultinject): the `faults:` block is
checked like every key, and the injector does what the block says, reproducibly."""

from __future__ import annotations

import pytest

from lcptools import faultinject
from lcptools.dbc import database
from lcptools.frames import FrameSource, Host, Obj, Request
from lcptools.paths import ROOT
from lcptools.sumo import worldfile


def _frames(n: int, inject: faultinject.Injector) -> list[list[tuple[int, bytes]]]:
    src = FrameSource()
    objs = [Obj(id=1, rel_s=30.0, rel_d=0.0, rel_vs=0.0)]
    return [inject(k, src.tick_frames(k, Host(speed=25.0), Request(), objs), src) for k in range(n)]


def test_world_file_faults_block_is_checked() -> None:
    w = worldfile.load(ROOT / "tools" / "sumo" / "highway_faults.yaml")
    assert not w.faults.empty and w.faults.ghost_cycles == 3 and w.faults.objects_delay_s == pytest.approx(0.1)
    assert worldfile.load(ROOT / "tools" / "sumo" / "highway.yaml").faults.empty
    for bad in ({"ghost": {}}, {"lane_lost": {"rate_per_s": -1}}, {"objects_delay_s": 0.5},
                {"ghosts": {"cycles": 9}}, {"motion_lost": 3}):
        with pytest.raises(worldfile.WorldError, match="faults"):
            worldfile.parse({"faults": bad}, "w.yaml")


def test_lane_loss_drops_host_lane_frames_for_its_duration() -> None:
    spec = faultinject.parse({"lane_lost": {"rate_per_s": 1.0, "duration_s": 0.2}})
    stats: dict = {}
    ticks = _frames(1500, faultinject.Injector(spec, seed=3, counts=stats))
    lane_id = database().get_message_by_name("HOST_LANE").frame_id
    missing = [k for k, fr in enumerate(ticks) if all(i != lane_id for i, _ in fr)]
    events = stats["injected lane_lost events"]
    assert 15 <= events <= 45  # 1 per second over 30 s
    assert len(missing) == 10 * events  # 200 ms each
    again = _frames(1500, faultinject.Injector(spec, seed=3))
    assert again == ticks  # reproducible from the seed


def test_ghost_adds_a_well_formed_slot_and_delay_shifts_the_list() -> None:
    header = database().get_message_by_name("OBJ_HEADER")
    g = _frames(200, faultinject.Injector(faultinject.parse({"ghosts": {"rate_per_s": 5.0, "cycles": 1}}), seed=1))
    counts = [int(header.decode(d)["Count"]) for fr in g for i, d in fr if i == header.frame_id]
    assert 1 in counts and 2 in counts
    d = _frames(50, faultinject.Injector(faultinject.parse({"objects_delay_s": 0.1}), seed=1))
    with_list = [k for k, fr in enumerate(d) if any(i == header.frame_id for i, _ in fr)]
    assert with_list[:3] == [5, 10, 15]  # sent at 0, 5, 10: each 5 ticks late
    assert all(fr[-1][0] == 0x100 for fr in d)  # SIM_SYNC stays last
