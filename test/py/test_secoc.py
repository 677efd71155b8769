# SPDX-License-Identifier: Apache-2.0
"""SecOC (docs/secoc.md) on the host: the CMAC against RFC 4493 and mbedTLS, key files, and
the attacks over the stream transport (lcp-ecu on pipes): forged, replayed and stale
frames and a flood of authenticators reach no planner and start no lane change."""

from __future__ import annotations

import dataclasses
import random
import re
import subprocess
from pathlib import Path

import pytest

from lcptools import evaluate, loop, runcmd, scenario
from lcptools.dbc import database, decode
from lcptools.frames import FrameSource, Host, Request
from lcptools.paths import ROOT, ecu_binary
from lcptools.secoc import SecocError, Signer, cmac, load_key, write_key
from lcptools.secoc_attack import Forger
from lcptools.streambus import StreamBus

RFC_KEY = bytes.fromhex("2b7e151628aed2a6abf7158809cf4f3c")
RFC_MSG = bytes.fromhex("6bc1bee22e409f96e93d7e117393172aae2d8a571e03ac9c9eb76fac45af8e51"
                        "30c81c46a35ce411e5fbc1191a0a52eff69f2445df4f9b17ad2b417be66c3710")
RFC_VECTORS = [(0, "bb1d6929e95937287fa37d129b756746"), (16, "070a16b46b4d4144f79bdd9dd04a287c"),
               (40, "dfa66747de9ae63030ca32611497c827"), (64, "51f0bebf7e3b9d92fc49741779363cfe")]
SCENARIOS = ROOT / "tools" / "scenarios"


@pytest.fixture(autouse=True)
def _trip_state(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("LCP_SECOC_STATE_DIR", str(tmp_path / "trips"))


@pytest.fixture
def key_file(tmp_path: Path) -> Path:
    return write_key(tmp_path / "secoc.key")


def test_cmac_rfc4493() -> None:
    for n, mac in RFC_VECTORS:
        assert cmac(RFC_KEY, RFC_MSG[:n]).hex() == mac


def test_cmac_python_equals_mbedtls() -> None:
    """cryptography (OpenSSL) and lcp-ecu's mbedTLS code give the same CMAC: the RFC 4493
    vectors and 300 random keys and messages of 0..700 bytes (the object cycle is 660)."""
    probe = ecu_binary().parents[1] / "test" / "secoc_probe"  # the build lcp-ecu comes from
    rng = random.Random(40)
    cases = [(RFC_KEY, RFC_MSG[:n]) for n, _ in RFC_VECTORS]
    cases += [(rng.randbytes(16), rng.randbytes(rng.randrange(0, 701))) for _ in range(300)]
    text = "".join(f"{k.hex()} {m.hex() or '-'}\n" for k, m in cases)
    r = subprocess.run([str(probe)], input=text, capture_output=True, text=True, timeout=60, check=True)
    got = r.stdout.split()
    assert got[:4] == [mac for _, mac in RFC_VECTORS]
    assert got == [cmac(k, m).hex() for k, m in cases]


def test_key_file_rules(tmp_path: Path) -> None:
    k = tmp_path / "k"
    k.write_text("2b7e151628aed2a6abf7158809cf4f3c\n")
    k.chmod(0o600)
    assert load_key(k) == RFC_KEY
    k.chmod(0o644)
    with pytest.raises(SecocError, match="chmod 600") as e:
        load_key(k)
    assert "2b7e" not in str(e.value)
    for bad in ("2b7e151628aed2a6abf7158809cf4f3\n", "2b7e151628aed2a6abf7158809cf4f3cc\n", "zz" * 16, ""):
        k.write_text(bad)
        k.chmod(0o600)
        with pytest.raises(SecocError, match="32 hex digits"):
            load_key(k)
    with pytest.raises(SecocError, match="exists"):
        write_key(k)


def _cfg(tmp_path: Path, key: Path, extra: str = "") -> Path:
    c = tmp_path / "ecu.cfg"
    c.write_text(f"secoc.key_file = {key}\n{extra}")
    return c


def test_ecu_key_file_checks(tmp_path: Path) -> None:
    """lcp-ecu: a group-readable or malformed key file is a one-line config error (exit 1)
    that names the file and never shows the key; a relative path is the config's folder's."""
    key = tmp_path / "k.key"
    key.write_text("00112233445566778899aabbccddeeff\n")
    key.chmod(0o640)
    run = [str(ecu_binary()), "--stream", "/dev/null", "--out", "/dev/null", "--config"]
    r = subprocess.run([*run, str(_cfg(tmp_path, key))], capture_output=True, text=True, timeout=30)
    assert r.returncode == 1 and "chmod 600" in r.stderr and str(key) in r.stderr
    assert "00112233" not in r.stderr and len(r.stderr.strip().splitlines()) == 1
    key.chmod(0o600)
    r = subprocess.run([*run, str(_cfg(tmp_path, Path("k.key")))], capture_output=True, text=True, timeout=30)
    assert r.returncode == 0, r.stderr
    assert "input authentication required" in r.stderr and "00112233" not in r.stderr
    key.write_text("0011\n")
    r = subprocess.run([*run, str(_cfg(tmp_path, key))], capture_output=True, text=True, timeout=30)
    assert r.returncode == 1 and "32 hex digits" in r.stderr and "0011\n" not in r.stderr
    r = subprocess.run([*run, str(_cfg(tmp_path, key, "secoc.bogus = 1\n"))], capture_output=True, text=True,
                       timeout=30)
    assert r.returncode == 1 and "unknown key 'secoc.bogus'" in r.stderr


def _scenario(name: str, **changes) -> scenario.Scenario:
    sc = scenario.load(SCENARIOS / name)
    return dataclasses.replace(sc, **changes)


def _run(sc: scenario.Scenario, tmp: Path, key: Path | None, inject=None, signer: Signer | None = None
         ) -> tuple[loop.Run, str]:
    cfg = runcmd.config_file(sc, tmp, key)
    if key is not None and signer is None:
        signer = Signer.from_file(key)
    bus = StreamBus(ecu=ecu_binary(), config=cfg)
    try:
        r = loop.run(sc, bus, transport="stream", inject=inject, signer=signer)
    finally:
        bus.shutdown()
    return r, bus.stderr_text


def _changes_started(r: loop.Run) -> int:
    """Lane changes started: ticks where LCP_COMMAND.Active goes 0 -> 1."""
    act = [0] + [int(row["active"]) for row in r.rows]
    return sum(1 for a, b in zip(act, act[1:]) if b and not a)


def test_authenticated_run_equals_plain_run(tmp_path: Path, key_file: Path) -> None:
    sc = _scenario("fig12a_wait.yaml")
    plain, _ = _run(sc, tmp_path, None)
    auth, err = _run(sc, tmp_path, key_file)
    keys = ("tick", "behaviour", "segment", "reason", "faults", "cmd_accel", "cmd_steer", "host_s", "host_d")
    assert [[row[k] for k in keys] for row in auth.rows] == [[row[k] for k in keys] for row in plain.rows]
    s = _secoc_summary(err)
    assert s["cycles rejected"] == s["bad mac"] == s["stale"] == s["unexpected"] == s["syncs rejected"] == 0
    assert s["cycles ok"] == len(auth.rows) * 7 // 5 and s["trip"] >= 1
    assert auth.stats.get("secoc Syncs", 0) >= 25
    assert not any(k.startswith("secoc Cycles") or k.startswith("secoc Frames") for k in auth.stats)


@pytest.mark.parametrize("mac", ["none", "wrong"])
def test_forged_request_starts_no_change(tmp_path: Path, key_file: Path, mac: str) -> None:
    """A forging node (right CRC and counter, no or a wrong MAC) asks for a change left.
    Without authentication it gets its change; with it (and a false speed forged too),
    its frames are counted as authentication failures and no change starts."""
    sc = _scenario("fig12a_wait.yaml", request=scenario.RequestSpec(direction="none"), duration_s=8.0)
    plain, _ = _run(sc, tmp_path, None, inject=Forger(mac=mac))
    assert _changes_started(plain) >= 1, "the forged request must work without SecOC (else the test proves nothing)"
    forger = Forger(mac=mac, speed_mps=5.0)
    auth, err = _run(sc, tmp_path, key_file, inject=forger)
    assert forger.forged > 400
    assert _changes_started(auth) == 0
    assert all(row["segment"] == 0 for row in auth.rows)  # IDLE throughout
    # Every forged frame dropped (lcp-ecu's summary), and LCP_SECOC_DIAG said so on the bus.
    summary = _secoc_summary(err)
    assert summary["frames dropped"] >= forger.forged and summary["cycles rejected"] >= 400
    assert auth.stats["secoc CyclesRejected"] >= 400 and auth.stats["secoc FramesDropped"] >= forger.forged - 8
    if mac == "wrong":
        assert summary["bad mac"] >= 400 and auth.stats["secoc AuthRejected"] >= 400


def _secoc_summary(err: str) -> dict[str, int]:
    """The counters of lcp-ecu's 'secoc:' summary line."""
    line = next(ln for ln in err.splitlines() if "lcp-ecu: secoc:" in ln)
    return {k: int(v) for k, v in (item.rsplit(" ", 1) for item in line.split("secoc: ", 1)[1].split(", "))}


def _trace_lines(frames_per_tick: list[list[tuple[int, bytes]]], t0: float = 0.0) -> str:
    return "".join(f"({t0 + 0.02 * k:.6f}) lcp0 {fid:03X}#{data.hex().upper()}\n"
                   for k, frames in enumerate(frames_per_tick) for fid, data in frames)


def _trip(key: bytes, trip: int, ticks: int, speed: float, first: int = 0) -> list[list[tuple[int, bytes]]]:
    src = FrameSource(signer=Signer(key=key, trip=trip))
    return [src.tick_frames(k, Host(speed=speed), Request(), []) for k in range(ticks)][first:]


def _ecu_stream(cfg: Path, text: str) -> tuple[list[tuple[str, dict]], str]:
    r = subprocess.run([str(ecu_binary()), "--stream", "-", "--out", "-", "--config", str(cfg)], input=text,
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    out = []
    for ln in r.stdout.splitlines():
        fid, data = ln.split()[2].split("#")
        out.append(decode(int(fid, 16), bytes.fromhex(data)))
    return out, r.stderr


def _faults(out: list[tuple[str, dict]]) -> list[int]:
    return [int(s["Faults"]) for n, s in out if n == "LCP_STATUS"]


def test_replay_of_an_earlier_trip_is_rejected(tmp_path: Path, key_file: Path) -> None:
    """Trip 2 runs; then trip 1's frames (recorded earlier, right MACs) are replayed into the
    same ECU: none is taken, the host input is invalid from then on. With a state file, a
    restarted lcp-ecu rejects trip 1 from the start, and resynchronises to trip 2 mid-trip."""
    key = load_key(key_file)
    trip1 = _trip(key, 1, 100, speed=30.0)
    trip2 = _trip(key, 2, 100, speed=20.0)
    cfg = _cfg(tmp_path, key_file, f"secoc.state_file = {tmp_path / 'ecu.trip'}\n")
    out, err = _ecu_stream(cfg, _trace_lines(trip2 + trip1))
    faults = _faults(out)
    assert len(faults) == 200
    assert all(f & 0x01 == 0 for f in faults[1:100])     # trip 2: host valid
    assert all(f & 0x01 for f in faults[100:])           # trip 1 replayed: host invalid
    s = _secoc_summary(err)
    assert (s["cycles ok"], s["cycles rejected"], s["syncs"], s["syncs rejected"]) == (140, 140, 2, 2), s
    assert (tmp_path / "ecu.trip").read_text().strip() == "2"
    # Restart: trip 1 is refused at once (the stored trip is 2) ...
    out, err = _ecu_stream(cfg, _trace_lines(trip1))
    assert all(f & 0x01 for f in _faults(out)) and _secoc_summary(err)["cycles ok"] == 0 and "trips from 2" in err
    # ... and a restart in the middle of trip 2 (no sync seen yet) resynchronises at its next sync.
    mid = _trip(key, 2, 160, speed=20.0, first=70)
    out, err = _ecu_stream(cfg, _trace_lines(mid))
    f = _faults(out)
    assert all(x & 0x01 for x in f[:30]) and all(x & 0x01 == 0 for x in f[31:])
    assert _secoc_summary(err)["cycles rejected"] == 30 + 6 + 6, err


def test_right_mac_old_freshness_is_stale(tmp_path: Path, key_file: Path) -> None:
    """A host cycle of speed 10 m/s with its own (right) authenticator, sent again before
    each genuine cycle from tick 30 on: stale every time, never taken; the genuine cycle
    after it is (the host input stays valid)."""
    key = load_key(key_file)
    src = FrameSource(signer=Signer(key=key, trip=7))
    ticks = [src.tick_frames(k, Host(speed=10.0 if k < 5 else 20.0), Request(), []) for k in range(60)]
    names = {"HOST_MOTION", "HOST_LANE", "SECOC_AUTH_HOST"}
    old = [f for f in ticks[2] if database().get_message_by_frame_id(f[0]).name in names]
    assert len(old) == 3
    replayed = [old + t if k >= 30 else t for k, t in enumerate(ticks)]
    out, err = _ecu_stream(_cfg(tmp_path, key_file), _trace_lines(replayed))
    s = _secoc_summary(err)
    assert s["stale"] == 30 and s["cycles rejected"] == 30 and s["cycles ok"] == 60 + 12 + 12, s
    assert all(f & 0x01 == 0 for f in _faults(out)[1:])


def test_authenticator_flood(tmp_path: Path, key_file: Path) -> None:
    """200 random authenticator and sync frames per tick. Before or after the genuine
    frames of the tick: all rejected, every genuine cycle taken. Between a cycle's frames
    and its authenticator: that cycle is denied (docs/secoc.md: SecOC does not stop denial
    of service), its group invalid, and still no forged input is taken and nothing crashes."""
    key = load_key(key_file)
    ticks = _trip(key, 3, 50, speed=20.0)
    ids = [database().get_message_by_name(n).frame_id for n in
           ("SECOC_AUTH_HOST", "SECOC_AUTH_REQ", "SECOC_AUTH_OBJ", "SECOC_SYNC")]
    rng = random.Random(7)
    flood = [[(rng.choice(ids), rng.randbytes(8)) for _ in range(200)] for _ in ticks]
    for placed in ([t[:-1] + fl + t[-1:] for t, fl in zip(ticks, flood)], [fl + t for t, fl in zip(ticks, flood)]):
        out, err = _ecu_stream(_cfg(tmp_path, key_file), _trace_lines(placed))
        s = _secoc_summary(err)
        assert s["cycles ok"] == 70 and s["cycles rejected"] == 0 and s["unexpected"] + s["syncs rejected"] > 0
        assert all(f & 0x01 == 0 for f in _faults(out)[1:])
    auth_host = ids[0]
    between = []
    for t, fl in zip(ticks, flood):
        i = next(i for i, f in enumerate(t) if f[0] == auth_host)
        between.append(t[:i] + [(auth_host, d) for _, d in fl] + t[i:])
    out, err = _ecu_stream(_cfg(tmp_path, key_file), _trace_lines(between))
    f = _faults(out)
    assert len(f) == 50 and all(x & 0x01 for x in f)
    assert _secoc_summary(err)["cycles rejected"] == 50


def test_scenario_library_same_with_authentication(tmp_path: Path, key_file: Path) -> None:
    """Every scenario of the library: the same metrics with and without authentication."""
    paths = sorted(SCENARIOS.glob("*.yaml"))
    assert len(paths) >= 20
    for p in paths:
        plain = evaluate.evaluate(runcmd.run_one(p, "stream", "vcan0", "dev"))
        auth = evaluate.evaluate(runcmd.run_one(p, "stream", "vcan0", "dev", secoc_key=str(key_file)))
        for m in (plain, auth):
            m.pop("bus", None)
            m.pop("sim_s_per_wall_s", None)
            m.pop("wall_s", None)
        assert auth == plain, p.name


def test_verifier_agrees_with_lcp_ecu(tmp_path: Path, key_file: Path) -> None:
    """The bus monitor of `lcp record --secoc-key` (Python) counts what lcp-ecu (C) counts:
    a trip with forged frames (no and wrong MACs) and a replay of an earlier trip."""
    from lcptools.secoc import Verifier

    key = load_key(key_file)
    src = FrameSource(signer=Signer(key=key, trip=2))
    forgers = [Forger(mac="none", speed_mps=3.0), Forger(mac="wrong")]
    ticks = [forgers[k // 30 % 2](k, src.tick_frames(k, Host(speed=20.0), Request(), []), src) if 10 <= k < 70
             else src.tick_frames(k, Host(speed=20.0), Request(), []) for k in range(100)]
    ticks += _trip(key, 1, 20, speed=25.0)
    out, err = _ecu_stream(_cfg(tmp_path, key_file), _trace_lines(ticks))
    s = _secoc_summary(err)
    v = Verifier(key)
    for frames in ticks:
        for fid, data in frames:
            v.frame(fid, data)
    assert (v.cycles_ok, v.cycles_failed, v.syncs) == (s["cycles ok"], s["cycles rejected"], s["syncs"]), (v, s)
    assert v.cycles_failed > 60 and v.trip == 2


def test_cli_replay_and_run(tmp_path: Path, key_file: Path) -> None:
    """`lcp replay --secoc-key`: the golden trace signed afresh gives the golden outputs;
    --as-recorded (no authenticators in it) is rejected whole. `lcp run --secoc-key` with
    a world-readable key: a one-line error, exit 2."""
    import sys

    golden = ROOT / "test" / "golden"
    base = [sys.executable, "-m", "lcptools", "replay", str(golden / "fig12b_input.log"), "--stream",
            "--golden", str(golden / "fig12b_output.log"), "--secoc-key", str(key_file)]
    r = subprocess.run(base, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "outputs match the golden trace" in r.stdout and "cycles rejected 0," in r.stdout
    r = subprocess.run(base + ["--as-recorded"], capture_output=True, text=True, timeout=300)
    assert r.returncode == 1 and "cycles ok 0," in r.stdout and "differ" in r.stdout
    key_file.chmod(0o644)
    r = subprocess.run([sys.executable, "-m", "lcptools", "run", str(SCENARIOS / "fig12a_wait.yaml"), "--secoc-key",
                        str(key_file)], capture_output=True, text=True, timeout=120)
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and "chmod 600" in r.stderr
