# SPDX-License-Identifier: Apache-2.0
"""The float core against the double core, and the emulated Cortex-M4F against the host.

Differential bounds of the float build (README, "Real types"), over the whole scenario
library in closed loop over the stream transport:
- the (segment, behaviour, reason) sequence is the same, each switching instant within
  SWITCH_TOL_TICKS ticks of the double build's;
- on ticks where both are in the same state: |accel difference| <= ACCEL_TOL_MPS2 and
  |curvature difference| <= CURV_TOL_1PM (on the bus, i.e. after the DBC's scaling).
The emulated M4F must give the commands of the host build of the same real type: the
same bits in the float build (its transcendental functions are lib's own, not libm's:
test_m4_recorded.py compares every output on recorded traffic), within the same bounds
in the double build (libm's sin/atan/pow differ in the last bit between newlib and
glibc), and the instruction counter is checked against callgrind and against itself.
These builds are made by `lcp test` (dev, float, cortex-m4f, cortex-m4f-double presets).
"""

from __future__ import annotations

from concurrent.futures import ProcessPoolExecutor
import subprocess
from pathlib import Path

import pytest

from lcptools import loop, m4, scenario
from lcptools.paths import ROOT, ecu_binary
from lcptools.streambus import StreamBus

LIBRARY = sorted((ROOT / "tools" / "scenarios").glob("*.yaml"))
SWITCH_TOL_TICKS = 2
ACCEL_TOL_MPS2 = 0.05
CURV_TOL_1PM = 1e-4

State = tuple[int, int, int]


def _run(args: tuple[str, str]) -> list[tuple[int, int, int, float, float]]:
    path, exe = args
    with StreamBus(ecu=exe) as bus:
        r = loop.run(scenario.load(Path(path)), bus, transport="stream")
    return [(x["segment"], x["behaviour"], x["reason"], x["cmd_accel"], x["cmd_curvature"]) for x in r.rows]


def _need(path: Path) -> Path:
    if not path.exists():
        pytest.fail(f"{path} is not built: `tools/lcp test` builds it (or cmake --build --preset <preset>)")
    return path


def switches(states: list[State]) -> list[tuple[int, State]]:
    """(tick, new state) at every change, the first tick included."""
    return [(k, s) for k, s in enumerate(states) if k == 0 or s != states[k - 1]]


def compare(ref: list[tuple], other: list[tuple], tol_ticks: int = SWITCH_TOL_TICKS) -> list[str]:
    """Where `other` leaves the differential bounds around `ref` (empty: within)."""
    bad: list[str] = []
    if len(ref) != len(other):
        return [f"{len(other)} ticks vs {len(ref)}"]
    sr = switches([r[:3] for r in ref])
    so = switches([o[:3] for o in other])
    if [s for _, s in sr] != [s for _, s in so]:
        return [f"state sequences differ: {[s for _, s in sr][:12]} vs {[s for _, s in so][:12]}"]
    for (kr, s), (ko, _) in zip(sr, so):
        if abs(kr - ko) > tol_ticks:
            bad.append(f"switch to {s} at tick {ko} vs {kr}")
    for k, (r, o) in enumerate(zip(ref, other)):
        if r[:3] != o[:3]:
            continue
        if abs(r[3] - o[3]) > ACCEL_TOL_MPS2:
            bad.append(f"tick {k}: accel {o[3]} vs {r[3]}")
        if abs(r[4] - o[4]) > CURV_TOL_1PM:
            bad.append(f"tick {k}: curvature {o[4]} vs {r[4]}")
    return bad


def test_compare_catches_what_it_should() -> None:
    base = [(1, 1, 0, 0.5, 0.0)] * 5 + [(2, 0, 3, 0.2, 1e-3)] * 5
    assert compare(base, list(base)) == []
    late = [(1, 1, 0, 0.5, 0.0)] * 8 + [(2, 0, 3, 0.2, 1e-3)] * 2
    assert any("switch to" in b for b in compare(base, late))
    shifted = [(1, 1, 0, 0.5, 0.0)] * 6 + [(2, 0, 3, 0.2, 1e-3)] * 4
    assert compare(base, shifted) == []  # one tick late: inside the tolerance
    other_state = [(1, 1, 0, 0.5, 0.0)] * 5 + [(2, 3, 3, 0.2, 1e-3)] * 5
    assert compare(base, other_state)[0].startswith("state sequences differ")
    accel = [b if k != 7 else (2, 0, 3, 0.3, 1e-3) for k, b in enumerate(base)]
    assert compare(base, accel) == ["tick 7: accel 0.3 vs 0.2"]
    curv = [b if k != 2 else (1, 1, 0, 0.5, 2e-4) for k, b in enumerate(base)]
    assert compare(base, curv) == ["tick 2: curvature 0.0002 vs 0.0"]


@pytest.fixture(scope="module")
def library_runs() -> dict[str, tuple[list, list]]:
    double = str(_need(ecu_binary()))
    single = str(_need(ecu_binary("float")))
    jobs = [(str(p), exe) for p in LIBRARY for exe in (double, single)]
    with ProcessPoolExecutor(max_workers=2) as ex:
        runs = list(ex.map(_run, jobs))
    return {p.stem: (runs[2 * i], runs[2 * i + 1]) for i, p in enumerate(LIBRARY)}


@pytest.mark.parametrize("name", [p.stem for p in LIBRARY])
def test_float_core_within_the_differential_bounds(name: str, library_runs) -> None:
    ref, single = library_runs[name]
    assert compare(ref, single) == []


def test_float_core_is_float(library_runs) -> None:
    """The float lcp-ecu really runs a float core: the library's runs are not bit-identical
    everywhere on the bus (if they were, the float build would not be float). Most
    scenarios agree to the DBC's resolution; some do not."""
    differ = [name for name, (ref, single) in library_runs.items() if ref != single]
    assert differ, "every scenario bit-identical in float and double"


@pytest.mark.parametrize("real", ["float", "double"])
def test_emulated_m4_gives_the_host_commands(real: str) -> None:
    n = 300
    target = m4.trace(real, "abort", n, emulated=True)
    # The host twins lcp test builds: float, and dev for double (-O0: the same results,
    # ctest determinism_O0_vs_O2).
    host = m4.trace(real, "abort", n, emulated=False, host_preset="float" if real == "float" else "dev")
    assert {1, 2, 5} <= {t[0] for t in target}  # segment 1, the lateral motion and the abort are in it
    assert compare(host, target) == []
    if real == "float":  # round-trip digits of every command: the same bits
        assert target == host


def test_counting_plugin_agrees_with_callgrind() -> None:
    cc = m4.counting_check(seq="motion", objects=8, ticks=60, real="float", preset="float")
    assert cc["callgrind"] > 1_000_000
    assert abs(cc["rel_diff"]) < 0.001, cc


def test_counting_per_block_equals_per_instruction() -> None:
    """The default per-translation-block count is exact here: it equals the slow
    per-instruction count tick by tick on the emulated M4F."""
    args = ["--seq", "adjust", "--objects", "8", "--ticks", "20"]
    tb = m4.run(m4.image("float"), args, mode="tb")
    insn = m4.run(m4.image("float"), args, mode="insn")
    assert [s.counts for s in tb] == [s.counts for s in insn]
    assert len(tb[0].counts) == 20 and min(tb[0].counts) > 10_000


def test_m4_bench_rejects_bad_arguments() -> None:
    with pytest.raises(m4.M4Error, match="exited with 2"):
        m4.run(m4.image("float"), ["--seq", "nosuch"], count=False)
    with pytest.raises(m4.M4Error, match="exited with 2"):
        m4.run(m4.host_twin("float", "float"), ["--objects", "99"], emulated=False, count=False)


def test_linked_planner_footprint() -> None:
    """The planner as an ECU links it (footprint.c, --gc-sections): the link map's kept
    code and its alignment fill add up to the image's .text (size's text: .text + .rodata), liblcp.a's part is at most the archive's size, the
    float image computes nothing in soft-float double (the double image, the positive
    control, does), and nothing allocates or prints."""
    fp = {real: m4.footprint(real) for real in ("float", "double")}
    for real, f in fp.items():
        assert sum(f["by_archive"].values()) == f["text"], (real, f)
        assert 0 < f["by_archive"]["liblcp.a"] <= m4.lib_size(real)["text"]
        assert f["by_archive"].get("footprint.c.obj", 0) < 512
    assert fp["float"]["soft_double"] == []
    assert {"__aeabi_dadd", "__aeabi_dmul"} <= set(fp["double"]["soft_double"])
    nm = subprocess.run(["arm-none-eabi-nm", str(m4.footprint_image("float"))], capture_output=True, text=True,
                        check=True).stdout.split()
    assert not {"malloc", "_malloc_r", "free", "printf", "_printf_r", "puts", "abort", "exit"} & set(nm)
